"""Wang's count against measured chord errors, and the measured deviation (the product's,
:func:`tubejoin.mesh.deviation.segment_deviation`) against exact distances from a cylinder and
a torus."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import sample_data, wall_probes, with_changes
from hypothesis import given, settings
from hypothesis import strategies as st

import tubejoin
from tubejoin.geometry.bias import LINEAR
from tubejoin.geometry.hermite import hermite_points
from tubejoin.geometry.pairing import pair
from tubejoin.geometry.profiles import make_profile, sampling, to_ring
from tubejoin.geometry.tolerance import (
    Placement,
    slice_samples,
    staircase_surface,
    surface_distance,
    wang_bound,
)
from tubejoin.mesh.deviation import segment_deviation
from tubejoin.spec import parse_spec


def polyline_error(a, m0, b, m1, rows: int) -> float:
    """Largest distance of the dense curve from the ``rows``-point polyline, independently."""
    dense = hermite_points(a, m0, b, m1, np.linspace(0, 1, 4001))
    knots = hermite_points(a, m0, b, m1, np.linspace(0, 1, rows))
    p, q = knots[:-1], knots[1:]
    edge = q - p
    t = np.clip(
        np.einsum("dkc,kc->dk", dense[:, None, :] - p[None], edge)
        / np.maximum(np.sum(edge * edge, axis=1), 1e-300),
        0,
        1,
    )
    nearest = p[None] + t[..., None] * edge[None]
    return float(np.linalg.norm(dense[:, None, :] - nearest, axis=2).min(axis=1).max())


def test_wang_bound_by_hand() -> None:
    a, b = np.zeros(3), np.array([1.0, 0, 0])
    m0, m1 = np.array([0.0, 3, 0]), np.array([0.0, -3, 0])  # controls (0,0) (0,1) (1,1) (1,0)
    assert wang_bound(a, m0, b, m1) == pytest.approx(math.sqrt(2))
    assert (
        slice_samples(a, m0, b, m1, 0.01) == math.ceil(math.sqrt(0.75 * math.sqrt(2) / 0.01)) + 1
    )


def test_straight_slices_need_only_their_ends() -> None:
    a = np.array([[0.0, 0, 0], [1, 0, 0]])
    b = a + np.array([0, 0, 6])
    m = np.array([0.0, 0, 6])
    assert slice_samples(a, m, b, m, 1e-6) == 2


@settings(max_examples=40, deadline=None, derandomize=True)
@given(
    st.lists(st.floats(-5, 5), min_size=12, max_size=12),
    st.sampled_from([0.1, 0.01, 0.001]),
)
def test_wang_count_meets_the_tolerance(values: list[float], tolerance: float) -> None:
    a, m0, b, m1 = np.array(values).reshape(4, 3)
    rows = slice_samples(a, m0, b, m1, tolerance)
    assert polyline_error(a, m0, b, m1, rows) <= tolerance


def built_segment(data: dict):
    """The outer segment of the joint ``data`` describes: what the product measures."""
    return tubejoin.build(parse_spec(data), check_mesh=False).layout.outer


STRAIGHT = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [0, 0, 30], "direction": [0, 0, -1], "radius": 10},
    "segments": 24,
    "samples": 4,
}


def test_measured_deviation_of_a_straight_tube_is_the_exact_one() -> None:
    # a cylinder: straight slices between equal circles; the chord midpoints of the rings are
    # the farthest points, r (1 − cos(π/n)) inside, and the midpoints along the slices lie on it
    deviation = segment_deviation(built_segment(STRAIGHT))
    sagitta = 10 * (1 - math.cos(math.pi / 24))
    assert deviation.maximum == pytest.approx(sagitta, rel=1e-9)
    assert deviation.start_ring == deviation.end_ring == pytest.approx(sagitta, rel=1e-9)
    assert deviation.along == pytest.approx(0.0, abs=1e-9)


def test_quads_across_the_seam_take_their_parameters_the_short_way() -> None:
    # without steps the distance is to the surface point of each probe's own parameters: a quad
    # across the seam averaged the long way round (σ near 0.5) would be a diameter off
    upper = segment_deviation(built_segment(STRAIGHT), iterations=0)
    assert upper.maximum == pytest.approx(10 * (1 - math.cos(math.pi / 24)), rel=1e-9)


@pytest.mark.parametrize(("segments", "samples"), [(16, 6), (24, 8)])
def test_measured_deviation_projects_onto_a_curved_surface(segments: int, samples: int) -> None:
    # the arc elbow is a torus section (bend radius 40, tube radius 10) up to the arc rule's own
    # error, 2.7e-4 × the slice's bend radius (at most 50): the measured deviation is the
    # largest distance of the wall's vertices, edge midpoints and centroids from the torus
    data = with_changes(sample_data("arc-elbow"), segments=segments, samples=samples)
    joint = tubejoin.build(parse_spec(data), check_mesh=False)
    points = wall_probes(joint)
    axis = np.hypot(points[:, 0] - 40, points[:, 2])
    off_torus = np.abs(np.hypot(axis - 40, points[:, 1]) - 10)
    deviation = segment_deviation(joint.layout.outer)
    assert deviation.maximum == pytest.approx(off_torus.max(), abs=2.75e-4 * 50)
    assert deviation.start_ring == pytest.approx(10 * (1 - math.cos(math.pi / segments)))
    # the Gauss–Newton steps move each probe to its nearest surface point: below the distance
    # to the surface point of its own parameters
    assert deviation.maximum < segment_deviation(joint.layout.outer, iterations=0).maximum


def test_staircase_surface_passes_through_the_slices_and_lies_on_both_profiles() -> None:
    start = make_profile("circle", {"radius": 10})
    end = make_profile("ellipse", {"width": 30, "height": 14})
    s0, s1 = sampling(start, 16), sampling(end, 24)
    here = Placement(np.zeros(3), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]))
    there = Placement(np.array([0.0, 0, 40]), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]))
    a = to_ring(s0.points, here.center, here.tangent, here.seam)
    b = to_ring(s1.points, there.center, there.tangent, there.seam)
    pairs = pair("arclength", s0, s1, a, b)
    surface = staircase_surface(start, end, here, there, pairs, s0.fractions, s1.fractions, LINEAR)
    # slice k sits at σ = k/K: from start vertex i_k (t = 0) to end vertex j_k (t = 1)
    at_slices = np.arange(len(pairs)) / len(pairs)
    first = surface(np.stack([at_slices, np.zeros_like(at_slices)], 1))
    last = surface(np.stack([at_slices, np.ones_like(at_slices)], 1))
    np.testing.assert_allclose(first, a[pairs[:, 0]], atol=1e-12)
    np.testing.assert_allclose(last, b[pairs[:, 1]], atol=1e-12)
    # between slices, the surface's ends run along the exact circle and ellipse
    sigma = np.linspace(0, 1, 301, endpoint=False)
    low = surface(np.stack([sigma, np.zeros_like(sigma)], 1))
    high = surface(np.stack([sigma, np.ones_like(sigma)], 1))
    np.testing.assert_allclose(np.hypot(low[:, 0], low[:, 1]), 10.0, rtol=1e-12)
    np.testing.assert_allclose((high[:, 0] / 15) ** 2 + (high[:, 1] / 7) ** 2, 1.0, rtol=1e-9)
    # a straight linear-bias slice is the straight line between its ends
    middle = surface(np.stack([sigma, np.full_like(sigma, 0.5)], 1))
    np.testing.assert_allclose(middle, (low + high) / 2, atol=1e-12)


def test_tolerance_functions_do_not_mutate_their_inputs() -> None:
    def frozen(array) -> np.ndarray:
        array = np.array(array)
        array.flags.writeable = False
        return array

    def cylinder(p: np.ndarray) -> np.ndarray:
        angle = 2 * math.pi * p[:, 0]
        return np.stack([2 * np.cos(angle), 2 * np.sin(angle), 3 * p[:, 1]], 1)

    points, guesses = (
        frozen([[1.9, 0.1, 1.0], [0.0, 1.8, 2.0]]),
        frozen([[0.01, 0.3], [0.26, 0.7]]),
    )
    surface_distance(points, guesses, cylinder)
    a, m = frozen([[0.0, 0, 0]]), frozen([[0.0, 1, 1]])
    wang_bound(a, m, frozen([[1.0, 0, 0]]), m)
