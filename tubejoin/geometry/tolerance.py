r"""Resolution by tolerance: how many rows the slices need, and how far a mesh is from its surface.

**Along the slices** (:func:`slice_samples`). A slice is the cubic hermite :math:`A, m_0, B, m_1`,
i.e. the Bézier curve with control points

.. math:: b_0 = A, \quad b_1 = A + m_0/3, \quad b_2 = B - m_1/3, \quad b_3 = B .

Sampled at :math:`n` equal parameter steps, its polyline is within :math:`\mathrm{tol}` of the
curve when (Wang's formula for degree 3, :math:`\tfrac{d(d-1)}{8} = \tfrac34`)

.. math:: n = \Bigl\lceil \sqrt{\tfrac34\, M / \mathrm{tol}} \Bigr\rceil, \qquad
          M = \max\bigl(\lVert b_2 - 2b_1 + b_0 \rVert,\ \lVert b_3 - 2b_2 + b_1 \rVert\bigr)
            = \max\bigl(\lVert B - A - (2m_0 + m_1)/3 \rVert,\
                        \lVert A - B + (m_0 + 2m_1)/3 \rVert\bigr),

the largest over all slices; the rows are :math:`n + 1` (the end row included).

**Measured.** The contract is the measured distance of the mesh from the smooth surface the spec
means (:func:`staircase_surface`; for ``arc`` slices on one circle, that circle, so a bend between
equal circles is measured against the exact torus): mesh points are carried onto the surface from
their own surface parameters :math:`(\sigma, t)` by Gauss–Newton steps to the nearest surface point
(:func:`surface_distance`). Which mesh points are measured, and how the counts are raised while the
measurement is over, is :mod:`tubejoin.mesh.resolution`'s
(:func:`~tubejoin.mesh.deviation.segment_deviation`), the one measuring path. """

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .arcs import exact_slices, stands_for_circles
from .bias import ResolvedBias
from .hermite import hermite_basis
from .profiles import Profile, points_at, to_ring

Surface = Callable[[FloatArray], FloatArray]
"""A smooth surface: ``(k, 2)`` parameters :math:`(\\sigma, t)` → ``(k, 3)`` points."""


def wang_bound(
    start_points: ArrayLike, m0: ArrayLike, end_points: ArrayLike, m1: ArrayLike
) -> FloatArray:
    r"""Each slice's :math:`M`, the largest second difference of its Bézier control points.

    Parameters
    ----------
    start_points, m0, end_points, m1 : (k, 3) float
        :math:`A, m_0, B, m_1` of every slice.

    Returns
    -------
    (k,) float
    """
    a, b = np.asarray(start_points, np.float64), np.asarray(end_points, np.float64)
    m0, m1 = np.asarray(m0, np.float64), np.asarray(m1, np.float64)
    first = np.linalg.norm(b - a - (2.0 * m0 + m1) / 3.0, axis=-1)
    second = np.linalg.norm(a - b + (m0 + 2.0 * m1) / 3.0, axis=-1)
    return np.maximum(first, second)


def slice_samples(
    start_points: ArrayLike,
    m0: ArrayLike,
    end_points: ArrayLike,
    m1: ArrayLike,
    tolerance: float,
) -> int:
    r"""Rows along the slices for a chord error within ``tolerance``: :math:`n + 1`, with
    :math:`n = \lceil\sqrt{0.75\,\max_k M_k / \mathrm{tol}}\rceil \ge 1`.

    Parameters
    ----------
    start_points, m0, end_points, m1 : (k, 3) float
    tolerance : float
        > 0.

    Returns
    -------
    int
        At least 2.
    """
    if not tolerance > 0:
        raise ValueError(f"tolerance: must be > 0, got {tolerance!r}")
    worst = float(np.max(wang_bound(start_points, m0, end_points, m1), initial=0.0))
    return max(1, math.ceil(math.sqrt(0.75 * worst / tolerance) - 1e-12)) + 1


# --- the smooth surface of a segment ------------------------------------------------------------


@dataclass(frozen=True)
class Placement:
    """Where a profile sits: ring centre, unit travel tangent :math:`t`, unit seam :math:`u`."""

    center: FloatArray
    tangent: FloatArray
    seam: FloatArray


def staircase_surface(
    start: Profile,
    end: Profile,
    start_placement: Placement,
    end_placement: Placement,
    pairs: ArrayLike,
    start_fractions: ArrayLike,
    end_fractions: ArrayLike,
    bias: ResolvedBias,
) -> Surface:
    r"""The smooth surface a segment's mesh approximates, :math:`S(\sigma, t)`.

    Slice :math:`k` of :math:`K` sits at :math:`\sigma = k/K`. Between slices :math:`k` and
    :math:`k + 1` the slice's ends move along the *exact* profiles: with :math:`f = K\sigma - k`,
    the start end is at arc-length fraction :math:`s_{i_k} + f\,((s_{i_{k+1}} - s_{i_k}) \bmod 1)`
    (it stays put where the staircase does not advance :math:`i`), likewise the end end, and the
    slice is the biased hermite between those two points with the bias rule's tangents for its
    own chord, evaluated at :math:`t`. At :math:`\sigma = k/K` this is slice :math:`k` exactly.
    Under a rule whose slices stand for circles (``arc``,
    :func:`~tubejoin.geometry.arcs.stands_for_circles`), a slice whose ends and tangents lie on
    one circle is that circle instead (:func:`~tubejoin.geometry.arcs.exact_slices`): for a bend
    between equal circles the surface is the exact torus, and the mesh's cubic slices are
    measured against it.

    Parameters
    ----------
    start, end : Profile
    start_placement, end_placement : Placement
    pairs : (K, 2) int
    start_fractions : (n0,) float
    end_fractions : (n1,) float
        Arc-length fractions of the sampled ring vertices (:attr:`ProfileSamples.fractions`).
    bias : ResolvedBias
        The bias rule with its parameters resolved.

    Returns
    -------
    callable
        ``(k, 2)`` :math:`(\sigma, t)` → ``(k, 3)``.
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    count = len(pairs)
    circles = stands_for_circles(bias)
    ends = []
    for column, fractions in ((0, start_fractions), (1, end_fractions)):
        s = np.asarray(fractions, dtype=np.float64)[pairs[:, column]]
        ends.append((s, np.mod(np.roll(s, -1) - s, 1.0)))

    def surface(parameters: FloatArray) -> FloatArray:
        parameters = np.asarray(parameters, dtype=np.float64)
        position = np.mod(parameters[:, 0], 1.0) * count
        k = np.minimum(np.floor(position).astype(np.int64), count - 1)
        f = position - k
        placed = []
        for (s, step), profile, where in (
            (ends[0], start, start_placement),
            (ends[1], end, end_placement),
        ):
            flat, _ = points_at(profile, s[k] + f * step[k])
            placed.append(to_ring(flat, where.center, where.tangent, where.seam))
        t_s, t_e = start_placement.tangent, end_placement.tangent
        m0, m1 = bias.tangents(placed[0], placed[1], t_s, t_e)
        basis = hermite_basis(parameters[:, 1])  # (k, 4)
        controls = np.stack([placed[0], m0, placed[1], m1], axis=1)  # (k, 4, 3)
        cubic = np.einsum("kj,kjc->kc", basis, controls)
        if not circles:
            return cubic
        return exact_slices(placed[0], placed[1], t_s, t_e, parameters[:, 1], cubic)

    return surface


# --- measuring -----------------------------------------------------------------------------------


def surface_distance(
    points: ArrayLike,
    guesses: ArrayLike,
    surface: Surface,
    *,
    periodic: bool = True,
    iterations: int = 8,
    step: float = 1e-7,
) -> FloatArray:
    r"""Distance of each point from the nearest point of ``surface`` near its guessed parameters.

    Gauss–Newton on :math:`\min_{\sigma, t}\lVert S(\sigma, t) - P\rVert^2` with a
    forward-difference Jacobian (``step`` in parameter units, backward at the upper end),
    :math:`t` clamped to :math:`[0, 1]`, :math:`\sigma` wrapped with ``periodic`` else clamped. A
    step is kept only where it brings the point closer, so the result never exceeds the distance
    at the guess; points stop iterating once a step gains less than :math:`10^{-12}` relative, and
    points within :math:`10^{-12}` of the surface at their guess take no step.
    Three surface evaluations per step, over the points still moving. ``iterations=0`` gives the
    distance to the surface point of the guessed parameters, an upper bound.

    Parameters
    ----------
    points : (k, 3) float
    guesses : (k, 2) float
    surface : callable
        ``(k, 2)`` → ``(k, 3)``, vectorised.

    Returns
    -------
    (k,) float
    """
    points = np.asarray(points, dtype=np.float64)
    params = np.array(guesses, dtype=np.float64)
    here = surface(params)
    distance = np.linalg.norm(here - points, axis=1)
    # a point already on the surface (a vertex of a hermite slice) cannot gain what the stopping
    # rule below asks for: it takes no steps
    active = np.flatnonzero(distance > 1e-12)
    for _ in range(iterations):  # a few Gauss–Newton steps, each vectorised over all points
        p, on, target = params[active], here[active], points[active]
        columns = []
        for axis in (0, 1):
            signed = np.full(len(p), step)
            if axis == 1 or not periodic:
                signed[p[:, axis] + step > 1.0] = -step
            shifted = p.copy()
            shifted[:, axis] += signed
            columns.append((surface(shifted) - on) / signed[:, None])
        jacobian = np.stack(columns, axis=2)  # (k, 3, 2)
        normal = np.einsum("kia,kib->kab", jacobian, jacobian)
        gradient = np.einsum("kia,ki->ka", jacobian, on - target)
        determinant = normal[:, 0, 0] * normal[:, 1, 1] - normal[:, 0, 1] * normal[:, 1, 0]
        safe = np.abs(determinant) > 1e-300
        det = np.where(safe, determinant, 1.0)
        delta = np.stack(
            [
                (normal[:, 1, 1] * gradient[:, 0] - normal[:, 0, 1] * gradient[:, 1]) / det,
                (normal[:, 0, 0] * gradient[:, 1] - normal[:, 1, 0] * gradient[:, 0]) / det,
            ],
            axis=1,
        )
        candidate = p - np.where(safe[:, None], delta, 0.0)
        candidate[:, 1] = np.clip(candidate[:, 1], 0.0, 1.0)
        candidate[:, 0] = (
            np.mod(candidate[:, 0], 1.0) if periodic else np.clip(candidate[:, 0], 0.0, 1.0)
        )
        moved_to = surface(candidate)
        moved = np.linalg.norm(moved_to - target, axis=1)
        gain = distance[active] - moved
        better = gain > 0
        chosen = active[better]
        params[chosen], here[chosen], distance[chosen] = (
            candidate[better],
            moved_to[better],
            moved[better],
        )
        active = active[gain > 1e-12 * (1.0 + distance[active])]
        if active.size == 0:
            break
    return distance


def largest_distances(
    points: ArrayLike,
    guesses: ArrayLike,
    surface: Surface,
    groups: ArrayLike,
    *,
    iterations: int = 8,
    chunk: int = 512,
) -> FloatArray:
    r"""The largest :func:`surface_distance` within each group of points, refining only the
    points that can be largest.

    The distance to the surface point of a point's own parameters is an upper bound
    :math:`u_i` on its refined distance :math:`d_i \le u_i` (:func:`surface_distance` keeps a
    step only where it brings the point closer). A group's largest refined distance so far,
    :math:`M_g`, therefore already is the group's largest once no unrefined point of it has
    :math:`u_i > M_g`: points are refined, those of largest :math:`u_i` first and ``chunk`` at
    a time, until none is left that could raise a group's maximum. The result equals the
    maxima over every point refined; on a tube whose points are all about as far as their
    bound (a straight or bent tube between equal rings) only the points near the maximum are.

    Parameters
    ----------
    points : (k, 3) float
    guesses : (k, 2) float
    surface : callable
        ``(k, 2)`` → ``(k, 3)``, vectorised.
    groups : (g, k) bool
        Membership of each point in each group; every group non-empty.
    iterations : int
        Gauss–Newton steps of each refined point.
    chunk : int
        Points refined at a time (> 0); changes only the work done, not the result.

    Returns
    -------
    (g,) float
        Each group's largest distance.
    """
    points = np.asarray(points, dtype=np.float64)
    guesses = np.asarray(guesses, dtype=np.float64)
    groups = np.asarray(groups, dtype=bool)
    upper = surface_distance(points, guesses, surface, iterations=0)
    if iterations == 0:
        return np.array([upper[g].max() for g in groups])
    distance = upper.copy()
    refined = np.zeros(len(points), dtype=bool)
    while True:
        known = [distance[g & refined].max(initial=-np.inf) for g in groups]
        needed = np.zeros(len(points), dtype=bool)
        for group, largest in zip(groups, known, strict=True):
            needed |= group & ~refined & (upper > largest)
        candidates = np.flatnonzero(needed)
        if candidates.size == 0:
            return np.array(known)
        if candidates.size > chunk:
            candidates = candidates[np.argpartition(-upper[candidates], chunk - 1)[:chunk]]
        distance[candidates] = surface_distance(
            points[candidates], guesses[candidates], surface, iterations=iterations
        )
        refined[candidates] = True
