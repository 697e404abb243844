"""Self-intersection: the broad and narrow phases against brute force and known meshes."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import box, brute_force_intersections

from tubejoin.checks.intersect import (
    self_intersections,
    triangle_pairs_intersect,
)
from tubejoin.mesh.build import build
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
    built = build(spec, check_mesh=False)
    text = built.layout.locate(np.array([2 * (3 * 24 + 5), wall + 2 * (7 * 24 + 9)]), built.groups)
    assert text == "outer wall slices 5–5, samples 3–4; inner wall slices 9–9, samples 7–8"


def test_inputs_are_not_mutated():
    built = joint()
    vertices, faces = built.vertices.copy(), np.array(built.faces)
    vertices.flags.writeable = False
    faces.flags.writeable = False
    self_intersections(vertices, faces)
    np.testing.assert_array_equal(vertices, built.vertices)


def test_slender_meshes_are_checked_not_refused():
    # 3000 segments × 3 samples: triangles 0.02 wide and 30 long (once refused by a budget)
    built = joint(segments=3000, samples=3)
    assert built.report.passed and built.report.intersections == 0


@pytest.mark.parametrize("with_active", [False, True])
def test_box_pairs_match_all_pairs_touching_included(with_active):
    from tubejoin.checks.broad import box_pairs

    rng = np.random.default_rng(5)
    for count in (2, 3, 17, 300):
        # integer boxes: many overlap only by touching (lower == upper on some axis)
        lower = rng.integers(0, 12, size=(count, 3)).astype(float)
        upper = lower + rng.integers(0, 4, size=(count, 3))
        active = rng.random(count) < 0.3 if with_active else None
        found = list(box_pairs(lower, upper, active=active, chunk=64))
        got = sorted(map(tuple, np.concatenate(found).tolist())) if found else []
        i, j = np.triu_indices(count, k=1)
        overlap = ((lower[i] <= upper[j]) & (lower[j] <= upper[i])).all(axis=1)
        if active is not None:
            overlap &= active[i] | active[j]
        assert got == sorted(zip(i[overlap].tolist(), j[overlap].tolist(), strict=False))
