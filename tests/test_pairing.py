"""The staircase DP against brute force, and each cost rule on cases worked out by hand."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tubejoin.geometry.pairing import (
    RULES,
    arclength_costs,
    complete_fans,
    distance_costs,
    normal_costs,
    pair,
    staircase,
)
from tubejoin.geometry.profiles import make_profile, sampling, to_ring


def assert_cyclic_staircase(path: np.ndarray, n0: int, n1: int) -> None:
    assert path[0].tolist() == [0, 0]
    assert max(n0, n1) <= len(path) <= n0 + n1
    closed = np.concatenate([path, [[n0, n1]]])
    # unrolled coordinates: a monotone lattice path of unit steps
    unrolled = np.stack(
        [
            np.concatenate([[0], np.cumsum(np.diff(closed[:, k]) % s)])
            for k, s in ((0, n0), (1, n1))
        ],
        axis=1,
    )
    steps = np.diff(unrolled, axis=0)
    assert {tuple(s) for s in steps.tolist()} <= {(1, 0), (0, 1), (1, 1)}
    assert unrolled[-1].tolist() == [n0, n1]


def all_paths(n0: int, n1: int) -> list[list[tuple[int, int]]]:
    """Every monotone path from (0, 0) to (n0, n1) by unit steps, without the closing cell."""

    @functools.cache
    def tails(i: int, j: int) -> tuple[tuple[tuple[int, int], ...], ...]:
        if (i, j) == (n0, n1):
            return ((),)
        return tuple(
            ((i, j), *tail)
            for di, dj in ((1, 1), (1, 0), (0, 1))
            if i + di <= n0 and j + dj <= n1
            for tail in tails(i + di, j + dj)
        )

    return [list(p) for p in tails(0, 0)]


def brute_force(costs: np.ndarray, keys: tuple[tuple[int, int], ...] = ()) -> float:
    """Least cost over every monotone path (through every key), by enumeration."""
    n0, n1 = costs.shape
    return min(
        sum(costs[i % n0, j % n1] for i, j in path)
        for path in all_paths(n0, n1)
        if all(key in path for key in keys)
    )


def path_cost(costs: np.ndarray, path: np.ndarray) -> float:
    return float(costs[path[:, 0], path[:, 1]].sum())


@settings(max_examples=150, deadline=None, derandomize=True)
@given(
    st.integers(2, 5).flatmap(
        lambda n0: st.integers(2, 5).flatmap(
            lambda n1: st.lists(st.integers(0, 9), min_size=n0 * n1, max_size=n0 * n1).map(
                lambda values: np.array(values, dtype=float).reshape(n0, n1)
            )
        )
    )
)
def test_staircase_is_optimal_against_brute_force(costs: np.ndarray) -> None:
    path = staircase(costs)
    assert_cyclic_staircase(path, *costs.shape)
    assert path_cost(costs, path) == brute_force(costs)


@settings(max_examples=80, deadline=None, derandomize=True)
@given(st.integers(2, 5), st.integers(2, 5), st.integers(0, 2**32 - 1))
def test_keys_are_honoured_at_least_cost(n0: int, n1: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    costs = rng.integers(0, 9, size=(n0, n1)).astype(float)
    key = (int(rng.integers(0, n0)), int(rng.integers(0, n1)))
    path = staircase(costs, keys=[key])
    assert_cyclic_staircase(path, n0, n1)
    assert key in {tuple(p) for p in path.tolist()}
    assert path_cost(costs, path) == brute_force(costs, (key,))


def test_keys_force_a_detour() -> None:
    costs = arclength_costs(np.arange(8) / 8, np.arange(8) / 8)
    assert staircase(costs).tolist() == [[k, k] for k in range(8)]
    path = staircase(costs, keys=[[5, 2], [6, 6]])
    assert_cyclic_staircase(path, 8, 8)
    cells = {tuple(p) for p in path.tolist()}
    assert (5, 2) in cells and (6, 6) in cells


def test_crossing_keys_are_an_error() -> None:
    with pytest.raises(ValueError, match=r"keys: \[2, 5\] and \[3, 1\] cross"):
        staircase(np.ones((6, 6)), keys=[[3, 1], [2, 5]])
    with pytest.raises(ValueError, match=r"keys\[0\]: \[6, 0\] is outside the rings"):
        staircase(np.ones((6, 6)), keys=[[6, 0]])


def circle(count: int, radius: float = 10.0):
    return sampling(make_profile("circle", {"radius": radius}), count)


def test_equal_circles_pair_one_to_one_under_every_rule() -> None:
    s = circle(24)
    ring = to_ring(s.points, [0, 0, 0], [0, 0, 1], [1, 0, 0])
    for rule in RULES:
        path = pair(rule, s, s, ring, ring + np.array([0, 0, 50]))
        assert path.tolist() == [[k, k] for k in range(24)], rule


def test_equal_rectangles_pair_one_to_one_under_every_rule() -> None:
    s = sampling(make_profile("rectangle", {"width": 40, "height": 24, "corner": 3}), 48)
    ring = to_ring(s.points, [0, 0, 0], [0, 0, 1], [1, 0, 0])
    for rule in RULES:
        assert pair(rule, s, s, ring, ring + np.array([0, 0, 80])).tolist() == [
            [k, k] for k in range(48)
        ]


def test_sixteen_to_twenty_four_staircase() -> None:
    path = pair("arclength", circle(16), circle(24), np.zeros((16, 3)), np.zeros((24, 3)))
    assert_cyclic_staircase(path, 16, 24)
    assert 24 <= len(path) <= 40
    # every slice joins vertices less than one end-ring step apart in arc length
    gap = np.abs(path[:, 0] / 16 - path[:, 1] / 24)
    assert gap.max() <= 1 / 24 + 1e-12
    # 2 start steps for every 3 end steps: the pattern repeats every 1/8 turn
    assert path[:4].tolist() == [[0, 0], [1, 1], [1, 2], [2, 3]]
    assert len(path) == 24


def test_normal_pairing_fans_square_sides_and_corners_to_the_circle() -> None:
    # sharp 20 × 20 square, 16 vertices: seam (10, 0), corners at 2, 6, 10, 14, sides between
    square = sampling(make_profile("rectangle", {"width": 20, "height": 20}), 16)
    assert square.corners.nonzero()[0].tolist() == [2, 6, 10, 14]
    round_ = circle(24)  # 24 points: one faces each side (j = 0, 6, 12, 18)
    path = pair("normal", square, round_, np.zeros((16, 3)), np.zeros((24, 3)))
    assert_cyclic_staircase(path, 16, 24)
    partners: dict[int, set[int]] = {}
    for i, j in path.tolist():
        partners.setdefault(i, set()).add(j)
    for side, facing in enumerate([0, 6, 12, 18]):
        # every vertex strictly inside a side pairs only with the circle point facing that side
        for i in ((np.arange(-1, 2) + 4 * side) % 16).tolist():
            assert partners[i] == {facing}, (i, partners[i])
        # each corner fans to its closed quarter arc, from one facing point to the next
        corner = 4 * side + 2
        arc = {j % 24 for j in range(facing, facing + 7)}
        assert partners[corner] == arc, (corner, partners[corner])
    # so every slice is a triangle's edge: no step advances both rings
    assert len(path) == 16 + 24


def test_normal_costs_of_cones() -> None:
    root = math.sqrt(0.5)
    costs = normal_costs([[1, 0], [root, root]], [[1, 0], [0, 1], [-1, 0]], [0.0, math.pi / 4])
    np.testing.assert_allclose(costs, [[0, math.pi / 2, math.pi], [0, 0, math.pi / 2]], atol=1e-15)


def test_distance_and_arclength_costs() -> None:
    a = np.array([[0.0, 0, 0], [1, 0, 0]])
    b = np.array([[0.0, 3, 4], [1, 0, 0], [4, 4, 0]])
    np.testing.assert_allclose(distance_costs(a, b, chunk=1), [[5, 1, math.sqrt(32)],
                               [math.sqrt(26), 0, 5]])  # fmt: skip
    np.testing.assert_allclose(arclength_costs([0.0, 0.9], [0.1, 0.5]), [[0.1, 0.5], [0.2, 0.4]])


def test_distance_pairing_shortest_edges_on_a_shifted_ring() -> None:
    # the end ring is the start ring turned by 3 steps of 16: distance pairing follows the turn
    start, end = circle(16), circle(16)
    a = to_ring(start.points, [0, 0, 0], [0, 0, 1], [1, 0, 0])
    turned = np.array([math.cos(3 * math.pi / 8), math.sin(3 * math.pi / 8), 0])
    b = to_ring(end.points, [0, 0, 1], [0, 0, 1], turned)
    path = pair("distance", start, end, a, b)
    assert_cyclic_staircase(path, 16, 16)
    assert [(i - j) % 16 for i, j in path.tolist()].count(3) >= 16 - 3


def frozen(array) -> np.ndarray:
    array = np.array(array)
    array.flags.writeable = False
    return array


def test_pairing_functions_do_not_mutate_their_inputs() -> None:
    s = circle(12)
    ring = frozen(to_ring(s.points, [0, 0, 0], [0, 0, 1], [1, 0, 0]))
    normals, spread, fractions = frozen(s.normals), frozen(s.normal_spread), frozen(s.fractions)
    arclength_costs(fractions, fractions)
    normal_costs(normals, normals, spread, spread)
    costs = frozen(distance_costs(ring, ring))
    staircase(costs, keys=frozen([[3, 3]]))
    pairs = frozen(staircase(costs))
    corners = frozen(np.arange(12) % 3 == 0)
    complete_fans(pairs, costs, corners, frozen(np.zeros(12, dtype=bool)))


def test_fans_are_completed_only_at_lone_corners() -> None:
    costs = np.array([[0.0, 1.0, 2.0], [0.5, 0.0, 1.0], [2.0, 1.0, 0.0]])
    identity = np.array([[0, 0], [1, 1], [2, 2]])
    none = np.zeros(3, dtype=bool)
    assert complete_fans(identity, costs, none, none).tolist() == identity.tolist()
    both = np.array([False, True, False])  # a corner on each ring at vertex 1: left as quads
    assert complete_fans(identity, costs, both, both).tolist() == identity.tolist()
    # a corner only at start vertex 1: steps (0,0)→(1,1) and (1,1)→(2,2) split via the cheaper
    # middle pair — (1, 0) costs 0.5 < (0, 1) 1.0; (2, 1) and (1, 2) tie at 1.0: along i first
    split = complete_fans(identity, costs, both, none)
    assert split.tolist() == [[0, 0], [1, 0], [1, 1], [2, 1], [2, 2]]
