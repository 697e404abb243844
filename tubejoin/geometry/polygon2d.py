"""Plane polygons: signed area and the test for a simple (non-self-intersecting) polygon."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..typed import FloatArray, IntArray

__all__ = ["first_crossing", "signed_area"]


def signed_area(vertices: FloatArray) -> float:
    r"""Signed area of the closed polygon ``vertices`` ``(n, 2)`` by the shoelace formula,
    :math:`\tfrac12 \sum_k x_k y_{k+1} - x_{k+1} y_k` (positive when counter-clockwise)."""
    x, y = vertices[:, 0], vertices[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def first_crossing(vertices: FloatArray, block: int = 1 << 21) -> tuple[int, int] | None:
    """A pair of edges ``(a, b)``, ``a < b``, of a closed polygon that touch or cross, other than
    neighbours meeting at their shared vertex; ``None`` if the polygon is simple.

    Candidates are the pairs whose bounding boxes overlap, found by a sweep over the edges sorted
    by their smallest :math:`x` (each edge against the later ones starting before it ends), about
    ``block`` pairs at a time. Two segments meet iff each one's end points are not strictly on
    the same side of the other, the collinear case decided by overlap of their extents.
    """
    n = len(vertices)
    p, q = vertices, np.roll(vertices, -1, axis=0)
    scale = float(np.abs(vertices).max()) or 1.0
    eps = 1e-12 * scale * scale
    slack = 1e-12 * scale
    low, high = np.minimum(p, q) - slack, np.maximum(p, q) + slack
    order = np.argsort(low[:, 0], kind="stable")
    starts = low[order, 0]
    reach = np.searchsorted(starts, high[order, 0], side="right")  # later edges starting in time
    counts = np.maximum(reach - np.arange(n) - 1, 0)
    ends = np.cumsum(counts)
    first = 0
    while first < n:  # blocks of edges with about `block` candidate pairs each
        last = int(np.searchsorted(ends, (ends[first - 1] if first else 0) + block, "right"))
        last = min(max(last, first + 1), n)
        rank = np.arange(first, last)
        a = np.repeat(rank, counts[first:last])
        offset = np.arange(len(a)) - np.repeat(np.cumsum(counts[first:last]) - counts[first:last],
                                               counts[first:last])  # fmt: skip
        a, b = order[a], order[a + 1 + offset]
        overlap = (low[a, 1] <= high[b, 1]) & (low[b, 1] <= high[a, 1])
        a, b = np.minimum(a, b)[overlap], np.maximum(a, b)[overlap]
        bad = _segments_meet(p, q, a, b, eps, slack)
        if bad.any():
            k = np.flatnonzero(bad)
            pick = k[np.lexsort((b[k], a[k]))[0]]
            return int(a[pick]), int(b[pick])
        first = last
    return None


def _segments_meet(
    p: FloatArray, q: FloatArray, a: IntArray, b: IntArray, eps: float, slack: float
) -> NDArray[np.bool_]:
    """Whether edges ``a`` and ``b`` (``p → q``, ``(m,)`` index pairs) touch or cross; edges that
    are neighbours only if they fold back onto each other."""
    n = len(p)
    p1, q1, p2, q2 = p[a], q[a], p[b], q[b]

    def orient(o: FloatArray, s: FloatArray, t: FloatArray) -> FloatArray:
        return (s[:, 0] - o[:, 0]) * (t[:, 1] - o[:, 1]) - (s[:, 1] - o[:, 1]) * (
            t[:, 0] - o[:, 0]
        )

    d1, d2 = orient(p2, q2, p1), orient(p2, q2, q1)
    d3, d4 = orient(p1, q1, p2), orient(p1, q1, q2)
    meet = (d1 * d2 < -eps * eps) & (d3 * d4 < -eps * eps)
    for d, point, s, t in ((d1, p1, p2, q2), (d2, q1, p2, q2), (d3, p2, p1, q1), (d4, q2, p1, q1)):
        lo, hi = np.minimum(s, t) - slack, np.maximum(s, t) + slack
        meet |= (np.abs(d) <= eps) & np.all((point >= lo) & (point <= hi), axis=1)
    neighbours = (b == (a + 1) % n) | (a == (b + 1) % n)
    e1, e2 = q1 - p1, q2 - p2
    fold = (np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) <= eps) & (
        np.sum(e1 * e2, axis=1) < 0
    )
    return np.where(neighbours, fold, meet) & (a != b)
