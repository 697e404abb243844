"""Wang's count against measured chord errors, and the measured deviation against exact distances
from a cylinder and a sphere."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tubejoin.geometry.hermite import hermite_points
from tubejoin.geometry.pairing import pair
from tubejoin.geometry.profiles import make_profile, sampling, to_ring
from tubejoin.geometry.tolerance import (
    Placement,
    measured_deviation,
    probe_points,
    segment_parameters,
    slice_samples,
    staircase_surface,
    wang_bound,
)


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


def cylinder_mesh(radius: float, length: float, segments: int, rows: int):
    """A quad-split open cylinder grid, its vertex parameters, and the exact surface."""
    phi = 2 * math.pi * np.arange(segments) / segments
    z = np.linspace(0, length, rows)
    vertices = np.stack(
        np.broadcast_arrays(
            radius * np.cos(phi)[None, :], radius * np.sin(phi)[None, :], z[:, None]
        ),
        axis=-1,
    ).reshape(-1, 3)
    r, k = np.meshgrid(np.arange(rows - 1), np.arange(segments), indexing="ij")
    a, b = r * segments + k, r * segments + (k + 1) % segments
    c, d = b + segments, a + segments
    faces = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
    sigma, t = np.meshgrid(np.arange(segments) / segments, z / length)
    parameters = np.stack([sigma.ravel(), t.ravel()], axis=1)

    def surface(p: np.ndarray) -> np.ndarray:
        angle = 2 * math.pi * p[:, 0]
        return np.stack([radius * np.cos(angle), radius * np.sin(angle), length * p[:, 1]], 1)

    return vertices, faces, parameters, surface


def test_measured_deviation_of_a_cylinder_is_the_exact_one() -> None:
    vertices, faces, parameters, surface = cylinder_mesh(10.0, 30.0, 24, 4)
    deviation = measured_deviation(vertices, faces, parameters, surface)
    # exact distance from the cylinder: r - sqrt(x² + y²), for each probe point
    points, _, kind = probe_points(vertices, faces, parameters)
    exact = 10.0 - np.hypot(points[:, 0], points[:, 1])
    assert deviation.vertices == pytest.approx(0.0, abs=1e-12)
    assert deviation.edges == pytest.approx(exact[kind == 1].max(), rel=1e-9)
    assert deviation.faces == pytest.approx(exact[kind == 2].max(), rel=1e-9)
    assert deviation.edges == pytest.approx(10 * (1 - math.cos(math.pi / 24)), rel=1e-9)
    assert deviation.maximum == max(deviation.edges, deviation.faces)


def test_measured_deviation_projects_onto_a_curved_surface() -> None:
    # a hemisphere-like patch: σ around, t from the pole; exact distance |‖p‖ - R|
    radius = 5.0

    def sphere(p: np.ndarray) -> np.ndarray:
        angle, polar = 2 * math.pi * p[:, 0], 0.2 + 1.2 * p[:, 1]
        return radius * np.stack(
            [np.sin(polar) * np.cos(angle), np.sin(polar) * np.sin(angle), np.cos(polar)], 1
        )

    sigma, t = np.meshgrid(np.arange(16) / 16, np.linspace(0, 1, 7))
    parameters = np.stack([sigma.ravel(), t.ravel()], axis=1)
    vertices = sphere(parameters)
    r, k = np.meshgrid(np.arange(6), np.arange(16), indexing="ij")
    a, b = r * 16 + k, r * 16 + (k + 1) % 16
    faces = np.concatenate([np.stack([a, b, b + 16], -1), np.stack([a, b + 16, a + 16], -1)])
    faces = faces.reshape(-1, 3)
    deviation = measured_deviation(vertices, faces, parameters, sphere)
    points, _, _ = probe_points(vertices, faces, parameters)
    exact = np.abs(np.linalg.norm(points, axis=1) - radius)
    assert deviation.maximum == pytest.approx(exact.max(), rel=1e-6)


def test_edges_across_the_seam_average_the_short_way() -> None:
    vertices = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    parameters = np.array([[0.95, 0.0], [0.05, 0.0], [0.95, 1.0]])
    _, guesses, kind = probe_points(vertices, np.array([[0, 1, 2]]), parameters)
    edge_sigmas = guesses[kind == 1][:, 0]
    seam_distance = np.sort(np.minimum(edge_sigmas, 1 - edge_sigmas))
    np.testing.assert_allclose(seam_distance, [0, 0, 0.05], atol=1e-12)
    assert guesses[kind == 2][0, 0] == pytest.approx(2.95 / 3)


def test_staircase_surface_passes_through_the_slices_and_lies_on_both_profiles() -> None:
    start = make_profile("circle", {"radius": 10})
    end = make_profile("ellipse", {"width": 30, "height": 14})
    s0, s1 = sampling(start, 16), sampling(end, 24)
    here = Placement(np.zeros(3), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]))
    there = Placement(np.array([0.0, 0, 40]), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]))
    a = to_ring(s0.points, here.center, here.tangent, here.seam)
    b = to_ring(s1.points, there.center, there.tangent, there.seam)
    pairs = pair("arclength", s0, s1, a, b)
    surface = staircase_surface(
        start, end, here, there, pairs, s0.fractions, s1.fractions, "linear", {"scale": 1.0}
    )
    params = segment_parameters(pairs, 16, 24, 5)
    assert params.shape == (16 + 3 * len(pairs) + 24, 2)
    on = surface(params)
    np.testing.assert_allclose(on[:16], a, atol=1e-12)  # row 0 is the start ring
    np.testing.assert_allclose(on[-24:], b, atol=1e-12)  # the last row is the end ring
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

    vertices, faces, parameters, surface = cylinder_mesh(2.0, 3.0, 8, 3)
    vertices, faces, parameters = frozen(vertices), frozen(faces), frozen(parameters)
    measured_deviation(vertices, faces, parameters, surface)
    a, m = frozen([[0.0, 0, 0]]), frozen([[0.0, 1, 1]])
    wang_bound(a, m, frozen([[1.0, 0, 0]]), m)
    segment_parameters(frozen([[0, 0], [1, 1], [1, 2]]), 2, 3, 4)
