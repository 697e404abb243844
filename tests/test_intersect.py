"""Self-intersection: the broad and narrow phases against brute force and known meshes."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import box, brute_force_intersections

from tubejoin.checks.intersect import (
    count_candidates,
    cover_boxes,
    self_intersections,
    triangle_pairs_intersect,
)
from tubejoin.mesh.joint import build, locate_faces
from tubejoin.spec import parse_spec

ELBOW = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    "segments": 24,
    "samples": 16,
}


def joint(**changes):
    return build(parse_spec({**ELBOW, **changes}, default_name="joint"))


def test_crossing_and_apart_triangles():
    p = np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]]] * 4, float)
    q = np.array(
        [
            [[0.5, 0.5, -1], [0.5, 0.5, 1], [1.5, 0.5, 1]],  # pierces p
            [[0.5, 0.5, 0.1], [0.5, 0.5, 1], [1.5, 0.5, 1]],  # above p
            [[0.2, 0.2, 0], [0.5, 0.2, 0], [0.2, 0.5, 0]],  # coplanar, inside p
            [[3, 3, 0], [4, 3, 0], [3, 4, 0]],  # coplanar, apart
        ]
    )
    assert triangle_pairs_intersect(p, q).tolist() == [True, False, True, False]


def test_two_interpenetrating_boxes():
    v1, f1 = box([0, 0, 0], [2, 2, 2])
    v2, f2 = box([1, 1.2, 1.3], [3, 3.1, 3.3])
    vertices, faces = np.concatenate([v1, v2]), np.concatenate([f1, f2 + 8])
    pairs = self_intersections(vertices, faces)
    expected = brute_force_intersections(vertices, faces)
    assert len(pairs) > 0
    assert sorted(map(tuple, pairs.tolist())) == sorted(map(tuple, expected.tolist()))


def test_a_good_joint_has_none():
    built = joint()
    assert len(self_intersections(built.vertices, built.faces)) == 0
    assert built.report.intersections == 0


def test_a_looping_joint_matches_brute_force():
    built = joint(bias={"kind": "constant", "length": 400})
    # jitter: the symmetric loop has pairs that only touch, where the two tests may differ
    vertices = built.vertices + np.random.default_rng(0).normal(
        scale=1e-6, size=built.vertices.shape
    )
    pairs = self_intersections(vertices, built.faces)
    expected = brute_force_intersections(vertices, built.faces)
    assert len(pairs) > 0
    assert sorted(map(tuple, pairs.tolist())) == sorted(map(tuple, expected.tolist()))
    assert not built.report.passed
    assert any("self-intersection" in failure for failure in built.report.failures)
    with pytest.raises(Exception, match="self-intersection"):
        built.export("never.stl")


def test_location_names_surface_slices_and_samples():
    spec = parse_spec({**ELBOW, "wall": 2}, default_name="joint")
    wall = 2 * (spec.samples - 1) * spec.segments
    text = locate_faces(spec, np.array([2 * (3 * 24 + 5), wall + 2 * (7 * 24 + 9)]))
    assert text == "outer wall slices 5–5, samples 3–4; inner wall slices 9–9, samples 7–8"


def test_cover_boxes_cover_every_triangle():
    rng = np.random.default_rng(1)
    triangles = rng.normal(size=(50, 3, 3)) * [10, 0.1, 3]
    lower, upper, parent = cover_boxes(triangles, 0.5)
    # random points of each triangle lie in one of its boxes
    weights = rng.dirichlet([1, 1, 1], size=(50, 40))
    points = np.einsum("tpk,tkc->tpc", weights, triangles)
    for index in range(50):
        mine = parent == index
        inside = (
            (points[index][:, None] >= lower[mine] - 1e-12)
            & (points[index][:, None] <= upper[mine] + 1e-12)
        ).all(axis=2)
        assert inside.any(axis=1).all()


def test_slender_triangles_keep_candidates_bounded():
    built = joint(segments=256, samples=4)
    assert count_candidates(built.vertices, built.faces) < 20 * len(built.faces)


def test_inputs_are_not_mutated():
    built = joint()
    vertices, faces = built.vertices.copy(), np.array(built.faces)
    vertices.flags.writeable = False
    faces.flags.writeable = False
    self_intersections(vertices, faces)
    np.testing.assert_array_equal(vertices, built.vertices)


def test_slender_meshes_are_refused_within_a_budget_not_run_out_of_memory():
    import pytest

    from tubejoin.checks.intersect import self_intersections
    from tubejoin.errors import CheckTooLarge

    # 3000 segments × 3 samples: triangles 0.02 wide and 30 long
    spec = parse_spec({**ELBOW, "segments": 3000, "samples": 3}, default_name="slender")
    built = build(spec, check_mesh=False)
    with pytest.raises(CheckTooLarge, match=r"too slender or too crowded .* --no-self-check"):
        self_intersections(built.vertices, built.faces)
