"""The hermite basis, Catmull–Rom tangents and the biased tangent."""

from __future__ import annotations

import numpy as np
import pytest
from reference import catmull_rom_tangents

from tubejoin.geometry.hermite import (
    biased_tangent,
    hermite_basis,
    hermite_basis_derivative,
    hermite_derivatives,
    hermite_points,
    normalize,
)


def test_basis_matches_the_published_polynomials() -> None:
    t = np.linspace(0, 1, 11)
    expected = np.stack(
        [2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2], axis=1
    )
    np.testing.assert_allclose(hermite_basis(t), expected, atol=1e-15)


def test_basis_derivative_is_the_derivative() -> None:
    t = np.linspace(0.05, 0.95, 7)
    h = 1e-6
    numeric = (hermite_basis(t + h) - hermite_basis(t - h)) / (2 * h)
    np.testing.assert_allclose(hermite_basis_derivative(t), numeric, atol=1e-8)


def test_segment_interpolates_ends_and_tangents() -> None:
    p0, m0 = np.array([1.0, 2, 3]), np.array([0.0, 0, 5])
    p1, m1 = np.array([4.0, -1, 0]), np.array([-3.0, 1, 0])
    points = hermite_points(p0, m0, p1, m1, [0.0, 1.0])
    np.testing.assert_allclose(points, [p0, p1])
    derivatives = hermite_derivatives(p0, m0, p1, m1, [0.0, 1.0])
    np.testing.assert_allclose(derivatives, [m0, m1])


def test_many_segments_at_once_have_shape_samples_by_segments() -> None:
    rng = np.random.default_rng(1)
    controls = rng.normal(size=(4, 5, 3))
    out = hermite_points(*controls, np.linspace(0, 1, 7))
    assert out.shape == (7, 5, 3)
    single = hermite_points(*(c[2] for c in controls), np.linspace(0, 1, 7))
    np.testing.assert_allclose(out[:, 2], single)


def test_biased_tangent_keeps_direction_and_takes_length() -> None:
    m = biased_tangent([[0.0, 3.0, 4.0]], [10.0])
    np.testing.assert_allclose(m, [[0.0, 6.0, 8.0]])


def test_bias_of_half_the_span_reproduces_catmull_rom_exactly() -> None:
    rng = np.random.default_rng(7)
    points = rng.normal(size=(12, 3)) * 10
    span = points[2:] - points[:-2]
    beta = 0.5 * np.linalg.norm(span, axis=1)
    np.testing.assert_allclose(
        biased_tangent(span, beta), catmull_rom_tangents(points), atol=1e-12
    )
    np.testing.assert_allclose(catmull_rom_tangents(points), span / 2)


def test_normalize_leaves_zero_vectors_zero() -> None:
    np.testing.assert_array_equal(normalize([[0.0, 0.0, 0.0]]), [[0.0, 0.0, 0.0]])
    np.testing.assert_allclose(np.linalg.norm(normalize([[1.0, 2, 2]]), axis=1), [1.0])


@pytest.mark.parametrize("t", [0.25, 0.5, 0.75])
def test_basis_is_a_partition_of_unity_for_points(t: float) -> None:
    h = hermite_basis([t])[0]
    assert h[0] + h[2] == pytest.approx(1.0)
