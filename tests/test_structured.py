"""The structured certificate: same pairs as the plain exact test, and its layout contract."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tubejoin.checks.intersect import self_intersections
from tubejoin.checks.structured import Grid, MeshStructure, certify, verify
from tubejoin.errors import SpecError
from tubejoin.mesh.build import build
from tubejoin.spec import parse_spec

coordinate = st.floats(-40, 40, allow_nan=False)
vector = st.lists(coordinate, min_size=3, max_size=3)
direction = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)


@st.composite
def joints(draw):
    """Random joints: crowded and overlapping tubes, twists, thin and very thin walls."""
    radius = draw(st.floats(2, 15))
    end_radius = draw(st.floats(2, 15))
    data = {
        "start": {"center": draw(vector), "direction": draw(direction), "radius": radius},
        "end": {"center": draw(vector), "direction": draw(direction), "radius": end_radius},
        "segments": draw(st.integers(8, 32)),
        "samples": draw(st.integers(3, 20)),
        "bias": draw(
            st.one_of(
                st.sampled_from(["linear", "exponential", "arc"]).map(lambda k: {"kind": k}),
                st.floats(1, 150).map(lambda length: {"kind": "constant", "length": length}),
            )
        ),
        "twist": draw(st.floats(-120, 120)),
    }
    wall = draw(st.sampled_from([None, 0.5, 0.05, 0.002]))
    if wall is not None:
        data["wall"] = wall * min(radius, end_radius)
    if draw(st.booleans()):
        data["start"]["extend"] = draw(st.floats(0.5, 60))
    return data


def _pairs_both_ways(data):
    try:
        joint = build(parse_spec(data, default_name="prop"), check_mesh=False)
    except SpecError:
        return None
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    structure = joint.layout.tube.structure()
    fast = self_intersections(vertices, joint.faces, structure=structure)
    plain = self_intersections(vertices, joint.faces)
    return fast, plain


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(joints())
def test_structured_and_plain_tests_find_the_same_pairs(data):
    result = _pairs_both_ways(data)
    if result is None:
        return
    fast, plain = result
    assert fast.tolist() == plain.tolist()


def _elbow(**changes):
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
        "segments": 48,
        "samples": 24,
        **changes,
    }
    return build(parse_spec(data, default_name="elbow"), check_mesh=False)


@pytest.mark.parametrize("wall", [None, 2.0, 0.05])
def test_a_valid_joint_is_certified_without_testing_pairs(wall):
    joint = _elbow(**({} if wall is None else {"wall": wall}))
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    structure = joint.layout.tube.structure()
    certificate = certify(vertices, joint.faces, structure)
    assert not certificate.uncleared.any()
    # every face is declared: an undeclared one would be marked uncleared
    declared = np.concatenate([g.faces[g.faces >= 0] for g in structure.grids])
    assert np.array_equal(np.sort(declared), np.arange(len(joint.faces)))


def test_intersecting_joint_same_pairs_and_message():
    joint = _elbow(bias={"kind": "constant", "length": 400})
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    fast = self_intersections(vertices, joint.faces, structure=joint.layout.tube.structure())
    plain = self_intersections(vertices, joint.faces)
    assert len(fast) > 0 and fast.tolist() == plain.tolist()


def test_a_wrong_declaration_warns_and_costs_only_time():
    joint = _elbow()
    grid = joint.layout.tube.structure().grids[0]
    # shift the face ids by one row: the declaration no longer matches the faces
    wrong = Grid(grid.vertices, np.roll(grid.faces, 1, axis=0), grid.periodic_rows)
    with pytest.warns(RuntimeWarning, match="does not match its faces"):
        assert not verify(wrong, joint.faces)
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        certificate = certify(vertices, joint.faces, MeshStructure((wrong,)))
    assert certificate.uncleared.all()  # tested in general, not skipped


def test_undeclared_faces_are_tested_in_general():
    # declare only the wall: the caps' faces stay uncleared
    joint = _elbow()
    grid = joint.layout.tube.structure().grids[0]
    wall = Grid(grid.vertices[1:-1], grid.faces[1:-1])
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    certificate = certify(vertices, joint.faces, MeshStructure((wall,)))
    caps = np.concatenate([grid.faces[0, :, 0], grid.faces[-1, :, 0]])
    assert certificate.uncleared[caps].all()
    assert certificate.uncleared.sum() == len(caps)


def test_long_sleeved_thin_joint_builds_and_passes():
    # radius 3 with 300-long sleeves: slender sleeve quads, once refused by a budget
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 3, "extend": 300},
        "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 3, "extend": 300},
        "segments": 64,
        "samples": 32,
    }
    joint = build(parse_spec(data, default_name="sleeved"))
    assert joint.report.passed, joint.report.failures
    assert joint.report.intersections == 0


def test_star_test_about_a_corner_proves_an_l_shaped_window():
    """An L-shaped loop (as a window beside a rim projects) is not star-shaped about its mean
    vertex, which lies outside it, but is about a point in its inner corner; a point outside
    the loop, or on it, proves nothing."""
    from tubejoin.checks.windows import _star_about

    loop = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], dtype=float)[None]
    ahead, skip = np.roll(loop, -1, axis=1), np.zeros((1, 6), dtype=bool)
    assert not _star_about(loop, ahead, skip)[0]
    assert _star_about(loop, ahead, skip, np.array([[0.5, 0.5]]))[0]
    assert not _star_about(loop, ahead, skip, np.array([[2.0, 2.0]]))[0]
    assert not _star_about(loop, ahead, skip, np.array([[1.0, 1.0]]))[0]
