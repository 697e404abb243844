r"""Pairing: which start-ring vertex each slice joins to which end-ring vertex.

With :math:`n_0` start vertices and :math:`n_1` end vertices the slices form a **monotone cyclic
staircase** of pairs :math:`(i, j)`: it starts at the seam pair :math:`(0, 0)`, each step
advances :math:`i`, :math:`j` or both by one, and it ends back at :math:`(0, 0)` — so it has
between :math:`\max(n_0, n_1)` and :math:`n_0 + n_1` pairs. Unrolled, it is a monotone lattice
path from :math:`(0, 0)` to :math:`(n_0, n_1)` whose cell :math:`(i, j)` stands for the pair
:math:`(i \bmod n_0, j \bmod n_1)`; the last cell is the first one again and is not repeated.

The staircase is the path of least total cost :math:`\sum_{(i,j)} c_{ij}` (:func:`staircase`), by
dynamic programming over the unrolled grid:

.. math:: D_{ij} = c_{i \bmod n_0,\, j \bmod n_1}
          + \min(D_{i-1,j-1},\; D_{i-1,j},\; D_{i,j-1}), \qquad D_{00} = c_{00},

ties going to the diagonal step, then to advancing :math:`i`. Row :math:`i` depends on row
:math:`i - 1` through :math:`E_j = \min(D_{i-1,j-1}, D_{i-1,j})` and on itself only through
:math:`D_{i,j-1}`, so with the prefix sums :math:`C_j = \sum_{l \le j} c_{il}`

.. math:: D_{ij} = \min_{k \le j} \bigl(E_k + C_j - C_{k-1}\bigr)
          = C_j + \min_{k \le j} \bigl(E_k - C_{k-1}\bigr),

a running minimum: each row is a handful of vectorised numpy operations (:math:`n_0` of them,
:math:`O(n_0 n_1)` work, one byte per cell for the choices; exact for integer costs, otherwise
equal to the cell-by-cell recurrence up to rounding of the prefix sums). The path is then read
back from :math:`(n_0, n_1)`.

The cost rules (:data:`RULES`), for start vertex :math:`i` and end vertex :math:`j`:

``arclength`` (default)
    :math:`c_{ij} = \min(\lvert s_i - s_j\rvert,\, 1 - \lvert s_i - s_j\rvert)`, the cyclic
    difference of the arc-length fractions from the seam. Equal counts on equal shapes give
    :math:`c_{ii} = 0` and the identity pairing exactly. (The builders sample both rings at the
    union of their fractions first, :func:`tubejoin.mesh.sections.matched_sections`, so this
    staircase is the identity there; it pairs the rings as they are with ``keys``.)
``normal``
    :math:`c_{ij} = \max\bigl(0,\ \angle(n_i, n_j) - \sigma_i - \sigma_j\bigr)
    + 10^{-6} c^{\text{arclength}}_{ij}`: the angle between the outward profile normals, each in
    its own ring frame, less the half-angles :math:`\sigma` of the normal cones of sharp corners
    (0 on smooth points) — a corner faces every direction between its two sides' normals. The
    tiny arc-length term only settles ties, so equal profiles still pair one to one. Then every
    diagonal step whose four vertices include exactly one sharp corner (a corner against a smooth
    or flat stretch) is split into two single steps through the cheaper of its two intermediate
    pairs (:func:`complete_fans`), so a corner's fan reaches the vertices where its neighbouring
    sides' fans begin. For a rectangle into a circle this is the sheet-metal square-to-round:
    each flat side fans to the circle point facing it, each corner to the closed quarter arc
    between those points, and the flat faces stay (nearly) developable.
``distance``
    :math:`c_{ij} = \lVert A_i - B_j\rVert`, the 3-D distance (shortest connecting edges).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray, IntArray
from .profiles import ProfileSamples

CostFunction = Callable[[ProfileSamples, ProfileSamples, FloatArray, FloatArray], FloatArray]


@dataclass(frozen=True)
class PairingRule:
    """A named cost rule: ``costs(start, end, start_points, end_points)`` → ``(n0, n1)``;
    ``fans``: split diagonal steps at lone corners afterwards (:func:`complete_fans`)."""

    name: str
    summary: str
    costs: CostFunction
    fans: bool = False


def arclength_costs(start_fractions: ArrayLike, end_fractions: ArrayLike) -> FloatArray:
    r"""Cyclic arc-length differences :math:`\min(\lvert\Delta s\rvert, 1 - \lvert\Delta s\rvert)`.

    Parameters
    ----------
    start_fractions : (n0,) float
    end_fractions : (n1,) float
        Arc-length fractions from the seam, in :math:`[0, 1)`.

    Returns
    -------
    (n0, n1) float
    """
    difference = np.abs(
        np.asarray(start_fractions, dtype=np.float64)[:, None]
        - np.asarray(end_fractions, dtype=np.float64)[None, :]
    )
    return np.minimum(difference, 1.0 - difference)


def normal_costs(
    start_normals: ArrayLike,
    end_normals: ArrayLike,
    start_spread: ArrayLike | None = None,
    end_spread: ArrayLike | None = None,
) -> FloatArray:
    r"""Angles between normal cones, :math:`\max(0, \angle(n_i, n_j) - \sigma_i - \sigma_j)`.

    Parameters
    ----------
    start_normals : (n0, 2) float
    end_normals : (n1, 2) float
        Outward unit normals in each ring's own :math:`(u, v)` frame.
    start_spread, end_spread : (n0,) and (n1,) float, optional
        Half-angles :math:`\sigma` of the normal cones (0, the default, on smooth points).

    Returns
    -------
    (n0, n1) float
        Radians in :math:`[0, \pi]`.
    """
    a = np.asarray(start_normals, dtype=np.float64)
    b = np.asarray(end_normals, dtype=np.float64)
    alpha = np.arctan2(a[:, 1], a[:, 0])[:, None]
    beta = np.arctan2(b[:, 1], b[:, 0])[None, :]
    angle = np.abs(np.pi - np.mod(np.pi - (alpha - beta), 2.0 * np.pi))
    spread = np.zeros(1) if start_spread is None else np.asarray(start_spread, dtype=np.float64)
    spread_end = np.zeros(1) if end_spread is None else np.asarray(end_spread, dtype=np.float64)
    return np.maximum(angle - spread[:, None] - spread_end[None, :], 0.0)


def distance_costs(start_points: ArrayLike, end_points: ArrayLike, chunk: int = 256) -> FloatArray:
    r""":math:`\lVert A_i - B_j \rVert`, exactly (``chunk`` start vertices at a time).

    Parameters
    ----------
    start_points : (n0, 3) float
    end_points : (n1, 3) float

    Returns
    -------
    (n0, n1) float
    """
    a = np.asarray(start_points, dtype=np.float64)
    b = np.asarray(end_points, dtype=np.float64)
    out = np.empty((len(a), len(b)))
    for first in range(0, len(a), chunk):  # row blocks bound the (chunk, n1, 3) temporary
        block = a[first : first + chunk, None, :] - b[None, :, :]
        out[first : first + chunk] = np.sqrt(np.einsum("ijk,ijk->ij", block, block))
    return out


NORMAL_TIE_BREAK = 1e-6
"""Weight of the arc-length cost added to the ``normal`` rule to settle exact ties."""

RULES: dict[str, PairingRule] = {
    "arclength": PairingRule(
        "arclength",
        "|s_i − s_j|, arc-length fractions from the seam (identity for equal shapes)",
        lambda start, end, a, b: arclength_costs(start.fractions, end.fractions),
    ),
    "normal": PairingRule(
        "normal",
        "angle between outward profile normals (sheet-metal fans, e.g. square-to-round)",
        lambda start, end, a, b: (
            normal_costs(start.normals, end.normals, start.normal_spread, end.normal_spread)
            + NORMAL_TIE_BREAK * arclength_costs(start.fractions, end.fractions)
        ),
        fans=True,
    ),
    "distance": PairingRule(
        "distance",
        "‖A_i − B_j‖, shortest connecting edges",
        lambda start, end, a, b: distance_costs(a, b),
    ),
}
"""The pairing rules by name. Adding a rule touches only this table."""


def pair(
    rule: str,
    start: ProfileSamples,
    end: ProfileSamples,
    start_points: ArrayLike,
    end_points: ArrayLike,
    *,
    keys: ArrayLike | None = None,
) -> IntArray:
    """The staircase of ``rule`` between two sampled rings.

    Parameters
    ----------
    rule : str
        A key of :data:`RULES`.
    start, end : ProfileSamples
        The two rings' profile samples (:func:`~.profiles.sampling`).
    start_points : (n0, 3) float
    end_points : (n1, 3) float
        The same vertices placed in space (used by ``distance``).
    keys : (m, 2) int, optional
        Pairs the staircase must pass through (see :func:`staircase`).

    Returns
    -------
    (k, 2) int
    """
    chosen = RULES[rule]
    costs = chosen.costs(
        start, end, np.asarray(start_points, np.float64), np.asarray(end_points, np.float64)
    )
    pairs = staircase(costs, keys=keys)
    if chosen.fans:
        pairs = complete_fans(pairs, costs, start.corners, end.corners)
    return pairs


def complete_fans(
    pairs: ArrayLike, costs: ArrayLike, start_corners: ArrayLike, end_corners: ArrayLike
) -> IntArray:
    r"""Split each diagonal step with exactly one sharp corner among its four vertices.

    The step from :math:`(i, j)` to :math:`(i', j')` (both advanced) becomes
    :math:`(i, j), (i', j), (i', j')` if :math:`c_{i'j} \le c_{ij'}`, else
    :math:`(i, j), (i, j'), (i', j')`; the closing step back to :math:`(0, 0)` likewise. The
    result is still a monotone cyclic staircase through every original pair (so through every
    key), with at most :math:`n_0 + n_1` pairs.

    Parameters
    ----------
    pairs : (k, 2) int
    costs : (n0, n1) float
    start_corners : (n0,) bool
    end_corners : (n1,) bool

    Returns
    -------
    (k', 2) int
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    costs = np.asarray(costs, dtype=np.float64)
    start_corners = np.asarray(start_corners, dtype=bool)
    end_corners = np.asarray(end_corners, dtype=bool)
    i, j = pairs[:, 0], pairs[:, 1]
    i_next, j_next = np.roll(i, -1), np.roll(j, -1)
    corners = (
        start_corners[i].astype(int) + start_corners[i_next] + end_corners[j] + end_corners[j_next]
    )
    split = np.flatnonzero((i != i_next) & (j != j_next) & (corners == 1))
    if split.size == 0:
        return pairs
    along_i = costs[i_next[split], j[split]] <= costs[i[split], j_next[split]]
    middle = np.where(
        along_i[:, None],
        np.stack([i_next[split], j[split]], axis=1),
        np.stack([i[split], j_next[split]], axis=1),
    )
    return np.insert(pairs, split + 1, middle, axis=0)


def _checked_keys(keys: ArrayLike | None, n0: int, n1: int) -> IntArray:
    """Keys as ``(m, 2)`` int sorted along the staircase; ``ValueError`` if they cannot all lie
    on one."""
    if keys is None:
        return np.zeros((0, 2), dtype=np.int64)
    raw = np.asarray(keys)
    if raw.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if raw.ndim != 2 or raw.shape[1] != 2 or not np.issubdtype(raw.dtype, np.integer):
        raise ValueError(f"keys: must be a list of [i, j] integer pairs, got {raw.tolist()!r}")
    raw = raw.astype(np.int64)
    outside = (raw[:, 0] < 0) | (raw[:, 0] >= n0) | (raw[:, 1] < 0) | (raw[:, 1] >= n1)
    if outside.any():
        k = int(np.argmax(outside))
        raise ValueError(f"keys[{k}]: {raw[k].tolist()} is outside the rings (i < {n0}, j < {n1})")
    order = np.lexsort((raw[:, 1], raw[:, 0]))
    ordered = np.unique(raw[order], axis=0)
    back = np.flatnonzero(np.diff(ordered[:, 1]) < 0)
    if back.size:
        first, second = ordered[back[0]].tolist(), ordered[back[0] + 1].tolist()
        raise ValueError(
            f"keys: {first} and {second} cross: one monotone staircase cannot pass through both"
        )
    return ordered


def staircase(costs: ArrayLike, *, keys: ArrayLike | None = None) -> IntArray:
    """The minimum-cost monotone cyclic staircase through a cost matrix.

    Parameters
    ----------
    costs : (n0, n1) float
        :math:`c_{ij} \\ge 0` (any finite values work), the cost of pairing start vertex ``i``
        with end vertex ``j``.
    keys : (m, 2) int, optional
        Pairs ``[i, j]`` the staircase must pass through, in any order; they must be monotone
        (sorted by ``i``, their ``j`` never decreases), else ``ValueError``.

    Returns
    -------
    (k, 2) int
        The pairs in order, starting with ``(0, 0)``; ``max(n0, n1) <= k <= n0 + n1``; each row
        advances ``i``, ``j`` or both by one from the previous (mod ``n0``, ``n1``), and the step
        from the last row back to ``(0, 0)`` does too.
    """
    costs = np.asarray(costs, dtype=np.float64)
    if costs.ndim != 2 or min(costs.shape) < 1:
        raise ValueError(f"costs: must be an (n0, n1) array, got shape {costs.shape}")
    n0, n1 = costs.shape
    waypoints = np.concatenate([[[0, 0]], _checked_keys(keys, n0, n1), [[n0, n1]]]).astype(
        np.int64
    )
    waypoints = waypoints[np.concatenate([[True], np.any(np.diff(waypoints, axis=0), axis=1)])]
    legs = [
        _cheapest_path(costs, waypoints[k], waypoints[k + 1])[1:]
        for k in range(len(waypoints) - 1)  # one leg per key: a few, not per vertex
    ]
    path = np.concatenate([waypoints[:1], *legs])[:-1]
    return path % np.array([n0, n1])


_ALONG_J_CODE = 2


def _cheapest_path(costs: FloatArray, start: IntArray, stop: IntArray) -> IntArray:
    """Cells of the cheapest monotone path from ``start`` to ``stop`` (unrolled coordinates,
    both included), by the row sweep of the module docstring.

    Returns
    -------
    (k, 2) int
    """
    n0, n1 = costs.shape
    rows, cols = int(stop[0] - start[0]), int(stop[1] - start[1])
    columns = (start[1] + np.arange(cols + 1)) % n1
    choice = np.empty((rows + 1, cols + 1), dtype=np.int8)
    choice[0] = _ALONG_J_CODE
    total = np.cumsum(costs[start[0] % n0].take(columns))  # row 0: steps along j only
    diagonal = np.empty(cols + 1)  # D[r-1, j-1], then reused as E_k − C_{k-1}
    before = np.zeros(cols + 1)  # C_{j-1}
    from_diagonal = np.empty(cols + 1, dtype=bool)
    along_j = np.empty(cols + 1, dtype=bool)
    for r in range(1, rows + 1):  # rows, each one a few vectorised operations
        cell = costs[(start[0] + r) % n0].take(columns)
        diagonal[0] = np.inf
        diagonal[1:] = total[:-1]
        np.less_equal(diagonal, total, out=from_diagonal)  # ties to the diagonal
        np.minimum(diagonal, total, out=diagonal)  # E_j = min(D[r-1, j-1], D[r-1, j])
        np.cumsum(cell[:-1], out=before[1:])
        lead = np.subtract(diagonal, before, out=diagonal)  # E_k − C_{k-1}
        best = np.minimum.accumulate(lead)
        np.less(best, lead, out=along_j)
        total = before + cell + best  # C_j + min_{k<=j}(E_k − C_{k-1})
        row = choice[r]  # 2·along_j + from_diagonal: 0 along i, 1 diagonal, 2 or 3 along j
        np.multiply(along_j, 2, out=row, casting="unsafe")
        np.add(row, from_diagonal, out=row, casting="unsafe")
    path = np.empty((rows + cols + 1, 2), dtype=np.int64)
    steps = ((1, 0), (1, 1), (0, 1), (0, 1))  # by choice code
    r, c, k = rows, cols, rows + cols
    while r or c:  # the walk back is scalar: one step per slice, O(n0 + n1)
        path[k] = r, c
        dr, dc = steps[choice.item(r, c)]
        r, c, k = r - dr, c - dc, k - 1
    path[k] = 0, 0
    return path[k:] + start
