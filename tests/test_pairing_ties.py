"""The staircase's ties go to the diagonal step, then to advancing i (pairing module docstring),
against a cell-by-cell dynamic programme written here."""

from __future__ import annotations

import numpy as np
import pytest

from tubejoin.geometry.pairing import staircase


def reference_staircase(costs: np.ndarray) -> list[tuple[int, int]]:
    """The cheapest monotone path over the unrolled grid, one cell at a time: predecessors
    tried in the order diagonal, along i, along j, a later one taken only if strictly
    cheaper."""
    n0, n1 = costs.shape
    total = np.full((n0 + 1, n1 + 1), np.inf)
    step = np.zeros((n0 + 1, n1 + 1, 2), dtype=int)
    for i in range(n0 + 1):
        for j in range(n1 + 1):
            cost = costs[i % n0, j % n1]
            if i == j == 0:
                total[i, j] = cost
                continue
            for di, dj in ((1, 1), (1, 0), (0, 1)):
                if i >= di and j >= dj and total[i - di, j - dj] + cost < total[i, j]:
                    total[i, j] = total[i - di, j - dj] + cost
                    step[i, j] = di, dj
    path, i, j = [], n0, n1
    while i or j:
        path.append((i, j))
        i, j = i - step[i, j, 0], j - step[i, j, 1]
    path.append((0, 0))
    return [(i % n0, j % n1) for i, j in reversed(path[1:])]


def test_zero_costs_pair_equal_rings_one_to_one() -> None:
    # every path costs the same per cell: the fewest cells, all diagonal
    assert staircase(np.zeros((4, 4))).tolist() == [[0, 0], [1, 1], [2, 2], [3, 3]]
    # 3 against 5: read back from (3, 5), every tie is a diagonal step until row 0, so the two
    # steps along j come first
    assert staircase(np.zeros((3, 5))).tolist() == [[0, 0], [0, 1], [0, 2], [1, 3], [2, 4]]


@pytest.mark.parametrize("seed", range(12))
def test_integer_costs_full_of_ties_follow_the_documented_order(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n0, n1 = rng.integers(2, 9, size=2)
    costs = rng.integers(0, 3, size=(n0, n1)).astype(float)  # exact sums: ties are real
    assert [tuple(p) for p in staircase(costs).tolist()] == reference_staircase(costs)
