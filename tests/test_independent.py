"""The independent check used as an oracle (:mod:`independent`) finds what it claims to."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from conftest import box
from independent import Exact, crossings, verdict


def test_a_box_is_valid_and_its_reflection_inside_out() -> None:
    vertices, faces = box([0, 0, 0], [1, 2, 3])
    found = verdict(vertices, faces, genus=0)
    assert found.valid and found.volume == 6.0 and found.bodies == 1
    assert "volume -6.0 is not positive" in verdict(vertices, faces[:, ::-1], genus=0).problems
    assert verdict(vertices, faces, genus=1).problems == ["genus 0, not 1"]


def test_two_overlapping_boxes_cross_and_two_touching_boxes_touch() -> None:
    for high, pairs in ((1.5, 8), (1.0, 8)):  # a face of one inside the other, or coplanar
        second, faces = box([high - 0.5, 0.25, 0.25], [high + 1, 0.75, 0.75])
        first, _ = box([0, 0, 0], [1, 1, 1])
        vertices = np.concatenate([first, second])
        both = np.concatenate([faces, faces + 8])
        found = verdict(vertices, both, genus=None)
        assert "2 bodies" in found.problems
        assert len(found.crossing) >= pairs, found.crossing


def test_faces_sharing_a_vertex_may_meet_only_there() -> None:
    # face 0 lies in z = 0; face 1 shares vertex 0, and its edge 3–4 passes through face 0
    vertices = np.array([[0, 0, 0], [4, 0, 0], [0, 4, 0], [1, 1, 1], [1, 1, -1]], float)
    apart, one, folds = crossings(vertices, np.array([[0, 1, 2], [0, 3, 4]]))
    assert (len(apart), one.tolist(), folds) == (0, [[0, 1]], 0)
    # ... and one that leaves the vertex upward does not meet it
    vertices[4] = [1, 2, 1]
    assert crossings(vertices, np.array([[0, 1, 2], [0, 3, 4]]))[1].size == 0


def test_a_flat_fold_and_a_repeated_face_are_found() -> None:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 2, 0], [0, -1, 0]], float)
    assert crossings(vertices, np.array([[0, 1, 2], [1, 0, 3]]))[2] == 1  # apexes on one side
    assert crossings(vertices, np.array([[0, 1, 2], [1, 0, 4]]))[2] == 0  # a flat hinge
    assert crossings(vertices, np.array([[0, 1, 2], [0, 2, 1]]))[2] == 1


def test_orientation_agrees_with_fractions_on_nearly_coplanar_float32_points() -> None:
    rng = np.random.default_rng(25)
    a, b, c = (rng.uniform(-100, 100, (2000, 3)).astype(np.float32) for _ in range(3))
    s, t = rng.uniform(0, 1, (2, 2000, 1))
    d = (a + s * (b - a) + t * (c - a)).astype(np.float32)  # in the plane, up to rounding
    # the first 1000 rows exactly coplanar, d = a + 2(b − a) + 3(c − a) in 24-bit integers
    # (times 2⁻¹⁶): float64 gets 0 wrong on about 40 % of them
    p, u, w = (rng.integers(-(2**20), 2**20, (3, 1000, 3)) * 2.0**-16).astype(np.float32)
    a[:1000], b[:1000], c[:1000], d[:1000] = p, p + u, p + w, p + 2 * u + 3 * w
    points = np.concatenate([a, b, c, d]).astype(np.float64)
    rows = [np.arange(2000) + k * 2000 for k in range(4)]
    found = Exact(points).orient(*rows)

    def sign(row: int) -> int:
        p, q, r, o = (
            [Fraction(float(x)) for x in points[i[row]]] for i in rows
        )  # exact rationals
        u, v, w = ([x - y for x, y in zip(e, o, strict=True)] for e in (p, q, r))
        det = (
            u[0] * (v[1] * w[2] - v[2] * w[1])
            - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0])
        )
        return (det > 0) - (det < 0)

    expected = np.array([sign(k) for k in range(2000)])
    np.testing.assert_array_equal(found, expected)
    assert (
        (expected == 0).sum() == 1000 and (expected > 0).sum() > 300 and (expected < 0).sum() > 300
    )
