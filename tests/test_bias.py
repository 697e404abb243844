"""Each bias rule against its formula, on a slice whose numbers are worked out by hand."""

from __future__ import annotations

import math

import numpy as np

from tubejoin.geometry.bias import RULES, resolve_bias, slice_tangents

# Two slices of a 90° bend: A on the start ring (t_s = +z), B on the end ring (t_e = +x).
A = np.array([[10.0, 0.0, 0.0], [-10.0, 0.0, 0.0]])
B = np.array([[40.0, 0.0, 30.0], [40.0, 0.0, 50.0]])
T_S = np.array([0.0, 0.0, 1.0])
T_E = np.array([1.0, 0.0, 0.0])
D = np.array([30 * math.sqrt(2), 50 * math.sqrt(2)])  # |B - A| per slice


def tangents(kind: str, **given: float) -> tuple[np.ndarray, np.ndarray]:
    params = resolve_bias(kind, given, mean_radius=10.0).params
    return slice_tangents(kind, A, B, T_S, T_E, params)


def test_linear_bias_is_each_slices_own_length() -> None:
    m0, m1 = tangents("linear")
    np.testing.assert_allclose(m0, T_S * D[:, None])
    np.testing.assert_allclose(m1, T_E * D[:, None])


def test_tangents_point_the_way_of_travel() -> None:
    m0, m1 = tangents("linear")
    assert np.all(m0 @ T_S > 0)  # leaves the start tube along +start.direction
    assert np.all(m1 @ T_E > 0)  # enters the end tube along -end.direction


def test_scale_multiplies_every_rule() -> None:
    for kind, extra in [("linear", {}), ("arc", {}), ("constant", {"length": 7.0})]:
        m0, _ = tangents(kind, **extra)
        m0_scaled, _ = tangents(kind, scale=2.5, **extra)
        np.testing.assert_allclose(m0_scaled, 2.5 * m0)


def test_exponential_defaults_give_d_squared_over_thirty_for_radius_ten() -> None:
    m0, m1 = tangents("exponential")
    np.testing.assert_allclose(np.linalg.norm(m0, axis=1), D**2 / 30)
    np.testing.assert_allclose(m1, T_E * (D**2 / 30)[:, None])


def test_exponential_mix_and_power() -> None:
    m0, _ = tangents("exponential", mix=0.25, power=3.0, reference_length=20.0)
    expected = 0.25 * D + 0.75 * 20.0 * (D / 20.0) ** 3
    np.testing.assert_allclose(np.linalg.norm(m0, axis=1), expected)


def test_exponential_gives_outer_slices_relatively_longer_tangents() -> None:
    m0, _ = tangents("exponential")
    ratio = np.linalg.norm(m0, axis=1) / D
    assert ratio[1] > ratio[0]


def test_catmull_rom_on_the_four_point_set() -> None:
    m0, m1 = tangents("catmull-rom")
    p0 = A - T_S * D[:, None]
    p3 = B + T_E * D[:, None]
    np.testing.assert_allclose(m0, (B - p0) / 2)
    np.testing.assert_allclose(m1, (p3 - A) / 2)
    # first slice, by hand: p0 = (10, 0, -42.43), B - p0 = (30, 0, 72.43)
    np.testing.assert_allclose(m0[0], [15.0, 0.0, (30 + 30 * math.sqrt(2)) / 2])


def test_catmull_rom_with_a_given_reach() -> None:
    m0, m1 = tangents("catmull-rom", reach=5.0)
    np.testing.assert_allclose(m0, (B - (A - T_S * 5.0)) / 2)
    np.testing.assert_allclose(m1, ((B + T_E * 5.0) - A) / 2)


def test_constant_bias() -> None:
    m0, m1 = tangents("constant", length=12.0)
    np.testing.assert_allclose(m0, np.tile(T_S * 12.0, (2, 1)))
    np.testing.assert_allclose(m1, np.tile(T_E * 12.0, (2, 1)))


def test_arc_bias_at_ninety_degrees() -> None:
    m0, _ = tangents("arc")
    factor = 4 * (math.sqrt(2) - 1) / math.sqrt(2)  # 2 tan(22.5°) / sin(45°) = 1.17157
    np.testing.assert_allclose(np.linalg.norm(m0, axis=1), D * factor)


def test_arc_bias_is_linear_for_a_straight_joint_and_doubles_for_a_u_turn() -> None:
    straight = slice_tangents("arc", A, A + np.array([0.0, 0, 9]), T_S, T_S, {"scale": 1.0})[0]
    np.testing.assert_allclose(np.linalg.norm(straight, axis=1), [9.0, 9.0])
    u_turn = slice_tangents("arc", A, A + np.array([20.0, 0, 0]), T_S, -T_S, {"scale": 1.0})[0]
    np.testing.assert_allclose(np.linalg.norm(u_turn, axis=1), [40.0, 40.0])


def test_arc_slices_are_near_circular() -> None:
    # a quarter circle of radius 30 about (40, 0, 0): every sample at distance ~30
    from tubejoin.geometry.hermite import hermite_points

    start, end = np.array([[10.0, 0, 0]]), np.array([[40.0, 0, 30]])
    m0, m1 = slice_tangents("arc", start, end, T_S, T_E, {"scale": 1.0})
    points = hermite_points(start, m0, end, m1, np.linspace(0, 1, 101))[:, 0]
    radii = np.linalg.norm(points - [40.0, 0, 0], axis=1)
    assert np.max(np.abs(radii / 30 - 1)) < 3e-4  # the cubic's known 0.027% error


def test_every_rule_is_registered_with_scale() -> None:
    assert set(RULES) == {"linear", "exponential", "catmull-rom", "constant", "arc"}
    for rule in RULES.values():
        assert rule.parameters["scale"].default == 1.0
