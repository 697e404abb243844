r"""The exact test of two triangles: do they share a point (touching included)?

**Exact test.** Every decision is the sign of an orientation determinant
(:mod:`~tubejoin.checks.predicates`: float filter with a proven bound, integer fallback), so the
answer is the one for the coordinates exactly as given — touching counts as intersecting, and
touching means exactly touching. For triangles :math:`P, Q` with
:math:`s^Q_i = \operatorname{orient3d}(p_0, p_1, p_2, q_i)` and :math:`s^P_i` likewise:

* if all :math:`s^Q_i` have one strict sign (or all :math:`s^P_i`), they are apart;
* unless all twelve signs are zero, :math:`P \cap Q \neq \emptyset` iff some edge of one meets the
  other: an edge :math:`ab` whose end signs are not both zero and not of one strict sign crosses
  the other's plane at one point, which lies in triangle :math:`cde` iff
  :math:`\operatorname{orient3d}(a, b, c, d)`, :math:`(a, b, d, e)`, :math:`(a, b, e, c)` are all
  :math:`\ge 0` or all :math:`\le 0`. (Edges lying in the other's plane can be skipped: the
  intersection's end points are then found on the other edges.) The nine determinants
  :math:`\operatorname{orient3d}(p_i, p_j, q_k, q_l)` serve all six edges;
* when all are zero the triangles are coplanar (or degenerate): they meet iff they do in each of
  the three coordinate projections (at least one of which is one-to-one on their common plane),
  where 2-D triangles meet iff two edges meet or a corner of one lies in the other. Two
  degenerate (collinear) triangles must also be coplanar: all nine mixed determinants zero.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..typed import BoolArray, FloatArray
from .predicates import normals_and_minors, orient2d, orient3d, plane_sides

_EDGES = ((0, 1), (1, 2), (2, 0))


def triangle_pairs_intersect(p: ArrayLike, q: ArrayLike) -> BoolArray:
    """Exactly whether triangle ``p[i]`` and triangle ``q[i]`` share a point, for every ``i``.

    Parameters
    ----------
    p, q : (k, 3, 3) float
        Corner coordinates of the two triangles of each pair.

    Returns
    -------
    (k,) bool
        True where they share at least one point (touching included).
    """
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    result = np.zeros(len(p), dtype=bool)
    if not len(p):
        return result
    normal_p, minors_p = normals_and_minors(p)
    normal_q, minors_q = normals_and_minors(q)
    side_q = plane_sides(normal_p, minors_p, p[:, 0], p[:, 1], p[:, 2], q)
    side_p = plane_sides(normal_q, minors_q, q[:, 0], q[:, 1], q[:, 2], p)
    near = ~one_side(side_q) & ~one_side(side_p)
    result[near] = meet(p[near], q[near], side_p[near], side_q[near])
    return result


def one_side(sides: np.ndarray) -> BoolArray:
    return (sides > 0).all(axis=1) | (sides < 0).all(axis=1)


def meet(p: FloatArray, q: FloatArray, side_p: np.ndarray, side_q: np.ndarray) -> BoolArray:
    """Pairs not separated by a plane: do they meet? (``side_p``: signs of ``p`` against ``q``.)"""
    hit = np.zeros(len(p), dtype=bool)
    if not len(p):
        return hit
    # mixed[:, e, f] = orient3d(p_i, p_j, q_k, q_l) for edge e = (i, j) of p, f = (k, l) of q
    mixed = np.empty((len(p), 3, 3), dtype=np.int8)
    for e, (i, j) in enumerate(_EDGES):
        for f, (k, m) in enumerate(_EDGES):
            mixed[:, e, f] = orient3d(p[:, i], p[:, j], q[:, k], q[:, m])
    for sides, lines in ((side_p, mixed), (side_q, mixed.transpose(0, 2, 1))):
        for e, (i, j) in enumerate(_EDGES):
            si, sj = sides[:, i], sides[:, j]
            crosses = (si * sj <= 0) & ((si != 0) | (sj != 0))
            through = (lines[:, e] >= 0).all(axis=1) | (lines[:, e] <= 0).all(axis=1)
            hit |= crosses & through
    flat = ~hit & (side_p == 0).all(axis=1) & (side_q == 0).all(axis=1)
    if flat.any():
        index = np.flatnonzero(flat)
        hit[index] = _coplanar_meet(p[index], q[index], mixed[index])
    return hit


def _coplanar_meet(p: FloatArray, q: FloatArray, mixed: np.ndarray) -> BoolArray:
    """Pairs with every plane sign zero: coplanar (or degenerate) triangles."""
    degenerate_p = _degenerate(p)
    degenerate_q = _degenerate(q)
    # two collinear triangles may lie on skew lines: coplanar iff every mixed sign is zero
    coplanar = ~(degenerate_p & degenerate_q) | (mixed == 0).all(axis=(1, 2))
    hit = coplanar.copy()
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        index = np.flatnonzero(hit)
        if not len(index):
            break
        hit[index] = _planar_meet(p[index][:, :, keep], q[index][:, :, keep])
    return hit


def _degenerate(triangles: FloatArray) -> BoolArray:
    """Exactly collinear (or coincident) corners: every coordinate projection has zero area."""
    flat = np.ones(len(triangles), dtype=bool)
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        t = triangles[:, :, keep]
        flat &= orient2d(t[:, 0], t[:, 1], t[:, 2]) == 0
    return flat


def _planar_meet(p: FloatArray, q: FloatArray) -> BoolArray:
    """Whether 2-D triangles ``p``, ``q`` ``(k, 3, 2)`` (possibly degenerate) share a point."""
    # side[:, e, v]: orient2d of p's edge e and q's corner v; and the other way round
    side_of_q = np.stack(
        [np.stack([orient2d(p[:, i], p[:, j], q[:, v]) for v in range(3)], 1) for i, j in _EDGES],
        axis=1,
    )
    side_of_p = np.stack(
        [np.stack([orient2d(q[:, i], q[:, j], p[:, v]) for v in range(3)], 1) for i, j in _EDGES],
        axis=1,
    )
    hit = np.zeros(len(p), dtype=bool)
    for e, (i, j) in enumerate(_EDGES):
        for f, (k, m) in enumerate(_EDGES):
            s1, s2 = side_of_q[:, e, k], side_of_q[:, e, m]
            s3, s4 = side_of_p[:, f, i], side_of_p[:, f, j]
            proper = (s1 * s2 < 0) & (s3 * s4 < 0)
            touch = (
                ((s1 == 0) & _within(q[:, k], p[:, i], p[:, j]))
                | ((s2 == 0) & _within(q[:, m], p[:, i], p[:, j]))
                | ((s3 == 0) & _within(p[:, i], q[:, k], q[:, m]))
                | ((s4 == 0) & _within(p[:, j], q[:, k], q[:, m]))
            )
            hit |= proper | touch
    for sides, other in ((side_of_p, q), (side_of_q, p)):
        # corner 0 of one inside the other (a non-degenerate triangle), boundary included
        area = orient2d(other[:, 0], other[:, 1], other[:, 2])
        corner = sides[:, :, 0].astype(np.int16) * area[:, None]
        hit |= (area != 0) & (corner >= 0).all(axis=1)
    return hit


def _within(point: FloatArray, a: FloatArray, b: FloatArray) -> BoolArray:
    """Whether ``point`` lies in the box of segment ``ab`` (exact comparisons)."""
    return ((np.minimum(a, b) <= point) & (point <= np.maximum(a, b))).all(axis=1)
