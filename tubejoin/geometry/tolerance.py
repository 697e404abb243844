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

**Measured** (:func:`measured_deviation`). The contract is the measured distance of the mesh from
the smooth surface: every vertex, edge midpoint and face centroid, each carried onto the surface
from its own surface parameters (the mean of its vertices' :math:`(\sigma, t)`) by Gauss–Newton
steps to the nearest surface point. Start each direction at ``tol / 2`` (the two errors add at
a quad's centre) and raise the count of a direction while the measurement is over.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray, IntArray
from .bias import slice_tangents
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
    bias_kind: str,
    bias_params: dict,
) -> Surface:
    r"""The smooth surface a segment's mesh approximates, :math:`S(\sigma, t)`.

    Slice :math:`k` of :math:`K` sits at :math:`\sigma = k/K`. Between slices :math:`k` and
    :math:`k + 1` the slice's ends move along the *exact* profiles: with :math:`f = K\sigma - k`,
    the start end is at arc-length fraction :math:`s_{i_k} + f\,((s_{i_{k+1}} - s_{i_k}) \bmod 1)`
    (it stays put where the staircase does not advance :math:`i`), likewise the end end, and the
    slice is the biased hermite between those two points with the bias rule's tangents for its
    own chord, evaluated at :math:`t`. At :math:`\sigma = k/K` this is slice :math:`k` exactly.

    Parameters
    ----------
    start, end : Profile
    start_placement, end_placement : Placement
    pairs : (K, 2) int
    start_fractions : (n0,) float
    end_fractions : (n1,) float
        Arc-length fractions of the sampled ring vertices (:attr:`ProfileSamples.fractions`).
    bias_kind : str
    bias_params : mapping
        Resolved bias parameters.

    Returns
    -------
    callable
        ``(k, 2)`` :math:`(\sigma, t)` → ``(k, 3)``.
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    count = len(pairs)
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
        m0, m1 = slice_tangents(bias_kind, placed[0], placed[1], t_s, t_e, bias_params)
        basis = hermite_basis(parameters[:, 1])  # (k, 4)
        controls = np.stack([placed[0], m0, placed[1], m1], axis=1)  # (k, 4, 3)
        return np.einsum("kj,kjc->kc", basis, controls)

    return surface


def segment_parameters(
    pairs: ArrayLike, start_count: int, end_count: int, samples: int
) -> FloatArray:
    r"""Surface parameters :math:`(\sigma, t)` of a segment's mesh vertices, row after row.

    The layout of :mod:`tubejoin.mesh.segment`: row 0 the ``start_count`` start-ring vertices,
    rows :math:`1 \dots S-2` one vertex per slice, row :math:`S - 1` the ``end_count`` end-ring
    vertices. Slice :math:`k` has :math:`\sigma = k/K`, row :math:`r` has :math:`t = r/(S-1)`; a
    ring vertex takes the :math:`\sigma` of the first slice that starts (ends) there.

    Returns
    -------
    (start_count + (S - 2) K + end_count, 2) float
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    count = len(pairs)
    sigma = np.arange(count) / count
    rows = [
        np.column_stack([_first_sigma(pairs[:, 0], start_count, sigma), np.zeros(start_count)])
    ]
    for r in range(1, samples - 1):  # rows, not vertices
        rows.append(np.column_stack([sigma, np.full(count, r / (samples - 1))]))
    rows.append(np.column_stack([_first_sigma(pairs[:, 1], end_count, sigma), np.ones(end_count)]))
    return np.concatenate(rows)


def _first_sigma(indices: IntArray, size: int, sigma: FloatArray) -> FloatArray:
    """For each ring vertex, the σ of the first slice using it."""
    first = np.full(size, np.inf)
    np.minimum.at(first, indices, sigma)
    return first


# --- measuring -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Deviation:
    """How far a mesh is from its smooth surface.

    Attributes
    ----------
    maximum : float
        The largest distance found.
    vertices, edges, faces : float
        The largest distance of the vertices, of the edge midpoints, of the face centroids.
    worst : (3,) float
        The mesh point where ``maximum`` occurs.
    """

    maximum: float
    vertices: float
    edges: float
    faces: float
    worst: FloatArray


def probe_points(
    vertices: ArrayLike, faces: ArrayLike, parameters: ArrayLike, *, periodic: bool = True
) -> tuple[FloatArray, FloatArray, IntArray]:
    r"""The mesh points that are measured, with surface parameters for each.

    Parameters
    ----------
    vertices : (V, 3) float
    faces : (F, 3) int
    parameters : (V, 2) float
        :math:`(\sigma, t)` of each vertex on the surface; with ``periodic`` :math:`\sigma` is
        taken modulo 1 and averaged the short way round (an edge across the seam has
        :math:`\sigma` near 0 or 1, not 0.5).

    Returns
    -------
    points : (V + E + F, 3) float
        The vertices, the midpoints of the ``E`` distinct edges, the face centroids.
    guesses : (V + E + F, 2) float
        Their parameters.
    kind : (V + E + F,) int
        0 vertex, 1 edge midpoint, 2 face centroid.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    parameters = np.asarray(parameters, dtype=np.float64)
    edges = np.unique(np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)

    def mean_parameters(groups: IntArray) -> FloatArray:
        p = parameters[groups]  # (k, m, 2)
        sigma = p[..., 0]
        if periodic:  # unwrap each group about its first member before averaging
            sigma = sigma - np.round(sigma - sigma[:, :1])
        return np.stack([sigma.mean(axis=1), p[..., 1].mean(axis=1)], axis=1)

    points = np.concatenate([vertices, vertices[edges].mean(axis=1), vertices[faces].mean(axis=1)])
    guesses = np.concatenate([parameters, mean_parameters(edges), mean_parameters(faces)])
    if periodic:
        guesses[:, 0] = np.mod(guesses[:, 0], 1.0)
    kind = np.repeat(np.arange(3), [len(vertices), len(edges), len(faces)])
    return points, guesses, kind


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
    at the guess; points stop iterating once a step gains less than :math:`10^{-12}` relative.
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
    active = np.arange(len(points))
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


def measured_deviation(
    vertices: ArrayLike,
    faces: ArrayLike,
    parameters: ArrayLike,
    surface: Surface,
    *,
    periodic: bool = True,
) -> Deviation:
    r"""The largest distance of the mesh's vertices, edge midpoints and face centroids from the
    smooth ``surface`` (see :func:`probe_points` and :func:`surface_distance`).

    Parameters
    ----------
    vertices : (V, 3) float
    faces : (F, 3) int
        The part of the mesh that approximates ``surface`` (not caps or stubs).
    parameters : (V, 2) float
        :math:`(\sigma, t)` of each vertex; vertices not on ``faces`` are measured too, so pass
        only the lofted part.
    surface : callable
        ``(k, 2)`` parameters → ``(k, 3)`` points.
    periodic : bool
        :math:`\sigma` wraps around (a closed tube).

    Returns
    -------
    Deviation
    """
    points, guesses, kind = probe_points(vertices, faces, parameters, periodic=periodic)
    distance = surface_distance(points, guesses, surface, periodic=periodic)
    worst = int(np.argmax(distance))

    def largest(k: int) -> float:
        return float(distance[kind == k].max(initial=0.0))

    return Deviation(
        maximum=float(distance[worst]),
        vertices=largest(0),
        edges=largest(1),
        faces=largest(2),
        worst=points[worst],
    )
