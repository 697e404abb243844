r"""Ring vertices on a profile: where they go, with their normals and arc-length fractions.

**Vertex placement** (:func:`sample`). Vertex 0 is the *seam point*, where the ray from the centre
along :math:`+u` meets the profile (``points``: the first point). Walking counter-clockwise from
it, the curve carries the *placement measure*

.. math:: d\mu = \frac{ds}{P} + \frac{\lvert d\theta\rvert}{2\pi},

arc length :math:`s` over the perimeter :math:`P` plus smooth turning :math:`\theta` of the
tangent over a full turn — so a flat stretch gets vertices by its length, a curved stretch by its
length *and* its turning (a rounded corner of a 40 × 24 rectangle with ``corner: 3`` carries about
0.14 of the measure, a long flat side 0.14 as well), and a circle gets equal angles. The turning
at a sharp corner is not part of :math:`\mu`: the seam point and every sharp corner (a
rectangle's four with ``corner: 0``, a polygon's vertices, every given point) are *pinned* and get
a vertex exactly. Between consecutive pinned points (a *run* of measure :math:`M_r`) the run gets
:math:`k_r \ge 1` equal-measure intervals, with :math:`\sum k_r = N` chosen to minimise the
largest interval :math:`\max_r M_r / k_r` (Adams' apportionment:
:math:`k_r = \lceil M_r/\lambda \rceil` for the smallest feasible :math:`\lambda`, ties to the
earlier run). A circle is special only in being exact: :math:`\varphi_k = 2\pi k/N` computed as
:func:`tubejoin.geometry.frames.ring_points` does, so :func:`to_ring` reproduces today's rings bit
for bit.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...typed import FloatArray
from .outline import Outline
from .registry import ProfileError
from .shapes import Circle, Points, Profile


@dataclass(frozen=True)
class ProfileSamples:
    """The ``N`` vertices of a ring placed on a profile, and what pairing rules need of them.

    Attributes
    ----------
    points : (N, 2) float
        Counter-clockwise in :math:`(u, v)`; ``points[0]`` is the seam point.
    normals : (N, 2) float
        Outward unit normals. At a sharp corner: the bisector of the two sides' normals.
    normal_spread : (N,) float
        Half the angle of the corner's normal cone, :math:`\\lvert\\Delta\\theta\\rvert / 2` for a
        corner turning by :math:`\\Delta\\theta`; 0 on smooth points. The outward directions of a
        corner are the normals within ``normal_spread`` of ``normals``.
    fractions : (N,) float
        Arc length from the seam over the perimeter, :math:`s_k \\in [0, 1)`, increasing.
    corners : (N,) bool
        The vertex is a sharp corner (or a given point of a ``points`` profile).
    """

    points: FloatArray
    normals: FloatArray
    normal_spread: FloatArray
    fractions: FloatArray
    corners: NDArray[np.bool_]


@functools.lru_cache(maxsize=64)
def outline_of(profile: Profile) -> Outline:
    """The profile's outline, built once per profile value."""
    return profile._outline()


def corner_count(profile: Profile) -> int:
    """The number of sharp corners, each of which gets a vertex exactly.

    0 for a circle, an ellipse and a rounded rectangle; 4 for a sharp rectangle; ``sides`` for a
    polygon; the number of points for ``points``.
    """
    if isinstance(profile, Points):
        return len(profile.points)
    return int(np.count_nonzero(np.abs(outline_of(profile).pinned_turn) > 1e-12))


def _pins(outline: Outline, count: int) -> tuple[FloatArray, FloatArray]:
    """The pinned measures and turns :func:`sample` keeps for ``count`` vertices: all of them,
    or without a smooth seam when only the sharp corners fit (a sharp rectangle with four
    vertices: vertex 0 is then the first corner after the seam)."""
    pinned, turn = outline.pinned, outline.pinned_turn
    if count < len(pinned) and len(pinned) > 1 and turn[0] == 0:
        return pinned[1:], turn[1:]
    return pinned, turn


def minimum_segments(profile: Profile) -> int:
    """The fewest vertices :func:`sample` accepts: every sharp corner (and the seam point, when
    it is not one, as soon as there is room for it), and at least 3."""
    outline = outline_of(profile)
    return max(3, len(_pins(outline, len(outline.pinned) - 1)[0]))


def check_segments(profile: Profile, count: int) -> None:
    """Raise :class:`ProfileError` (field ``"segments"``) if ``count`` cannot hold the corners."""
    needed = minimum_segments(profile)
    if count < needed:
        corners = corner_count(profile)
        raise ProfileError(
            "segments",
            f"{count} is fewer than the {needed} vertices a {profile.shape} with {corners} sharp "
            f"corner{'s' if corners != 1 else ''} needs",
        )


def _apportion(measures: FloatArray, count: int) -> FloatArray:
    """Intervals per run: ``k_r ≥ 1``, ``Σ k_r = count``, minimising ``max M_r / k_r``.

    Adams' method, :math:`k_r = \\lceil M_r / \\lambda \\rceil` with :math:`\\lambda` found by
    bisection; intervals left over by ties go to the runs with the largest :math:`M_r/k_r`,
    earlier runs first. Returns ``(R,)`` int.
    """
    runs = len(measures)
    if runs == count:
        return np.ones(runs, dtype=np.int64)
    lo, hi = 0.0, float(measures.max())  # count(hi) = runs ≤ count; count(lo⁺) = ∞
    for _ in range(200):
        mid = (lo + hi) / 2.0
        if mid <= lo or mid >= hi:
            break
        if np.ceil(measures / mid).sum() <= count:
            hi = mid
        else:
            lo = mid
    intervals = np.ceil(measures / hi).astype(np.int64)
    while (left := count - int(intervals.sum())) > 0:  # at most a couple of passes
        order = np.argsort(-(measures / intervals), kind="stable")
        intervals[order[:left]] += 1
    return intervals


def sample(profile: Profile, count: int) -> FloatArray:
    """The ``count`` ring vertices on ``profile``, by the placement rule of the module docstring.

    Parameters
    ----------
    profile : Profile
    count : int
        :math:`N \\ge` :func:`minimum_segments`.

    Returns
    -------
    (N, 2) float
        Counter-clockwise in :math:`(u, v)`, vertex 0 the seam point, every sharp corner exactly
        present. A circle gives :math:`r(\\cos 2\\pi k/N, \\sin 2\\pi k/N)` exactly as
        :func:`~tubejoin.geometry.frames.ring_points`.
    """
    return sampling(profile, count).points


def vertex_measures(outline: Outline, count: int) -> tuple[FloatArray, FloatArray]:
    """Measures of the ``count`` vertices, and each one's index within its run (0 = pinned)."""
    pinned = _pins(outline, count)[0]
    runs = np.diff(np.append(pinned, outline.total + pinned[0]))
    intervals = _apportion(runs, count)
    run = np.repeat(np.arange(len(runs)), intervals)
    first = np.repeat(np.cumsum(intervals) - intervals, intervals)
    step = np.arange(count) - first
    return np.mod(pinned[run] + runs[run] * step / intervals[run], outline.total), step


def sampling(profile: Profile, count: int) -> ProfileSamples:
    """:func:`sample` with the normals, corner spreads and arc-length fractions of each vertex.

    Returns
    -------
    ProfileSamples
    """
    check_segments(profile, count)
    if isinstance(profile, Circle):  # exactly today's ring
        angles = 2.0 * np.pi * np.arange(count) / count
        cos, sin = np.cos(angles), np.sin(angles)
        return ProfileSamples(
            points=np.stack([profile.radius * cos, profile.radius * sin], axis=1),
            normals=np.stack([cos, sin], axis=1),
            normal_spread=np.zeros(count),
            fractions=np.arange(count) / count,
            corners=np.zeros(count, dtype=bool),
        )
    outline = outline_of(profile)
    measure, step = vertex_measures(outline, count)
    points, normals, arc = outline.evaluate(measure)
    at_pin = step == 0
    turn = np.zeros(count)
    turn[at_pin] = _pins(outline, count)[1]
    # at a corner, the piece that starts there gave its normal; turn it back by half the corner
    half = -turn / 2.0
    cos, sin = np.cos(half), np.sin(half)
    normals = np.stack(
        [cos * normals[:, 0] - sin * normals[:, 1], sin * normals[:, 0] + cos * normals[:, 1]],
        axis=1,
    )
    corners = np.abs(turn) > 1e-12
    if isinstance(profile, Points):
        corners = at_pin.copy()
    return ProfileSamples(
        points=points,
        normals=normals,
        normal_spread=np.abs(turn) / 2.0,
        fractions=arc / outline.perimeter,
        corners=corners,
    )


def points_at(profile: Profile, fractions: ArrayLike) -> tuple[FloatArray, FloatArray]:
    r"""Exact points and outward normals of the profile at arc-length fractions from the seam.

    Parameters
    ----------
    profile : Profile
    fractions : (k,) float
        :math:`s \in [0, 1]` (taken modulo 1), as in :attr:`ProfileSamples.fractions`.

    Returns
    -------
    points, normals : (k, 2) float
        At a sharp corner the normal is that of the side after it.
    """
    outline = outline_of(profile)
    s = np.mod(np.asarray(fractions, dtype=np.float64).ravel(), 1.0)
    measure = np.interp(s * outline.perimeter, outline.arc_nodes, outline.measure_nodes)
    points, normals, _ = outline.evaluate(measure)
    return points, normals


def to_ring(
    points: ArrayLike, center: ArrayLike, tangent: ArrayLike, seam: ArrayLike
) -> FloatArray:
    r"""Place profile points in space: :math:`c + x\,u + y\,v`, :math:`v = t \times u`.

    Evaluated as ``center + x[:, None] * u + y[:, None] * v``, the same operations as
    :func:`~tubejoin.geometry.frames.ring_points`, so a circle's ring is bit-identical to it.

    Parameters
    ----------
    points : (N, 2) float
    center : (3,) float
    tangent : (3,) float, unit
    seam : (3,) float, unit, perpendicular to ``tangent``

    Returns
    -------
    (N, 3) float
    """
    points = np.asarray(points, dtype=np.float64)
    u = np.asarray(seam, dtype=np.float64)
    v = np.cross(np.asarray(tangent, dtype=np.float64), u)
    return np.asarray(center, dtype=np.float64) + points[:, 0, None] * u + points[:, 1, None] * v


MATCH_TOLERANCE = 1e-9
"""Arc-length fractions closer than this are one point of a matched correspondence."""


def matched_samplings(samplings: Sequence[ProfileSamples]) -> list[ProfileSamples]:
    r"""Rings of several profiles at one shared set of arc-length fractions.

    The continuous ``arclength`` correspondence joins the point at fraction :math:`s` of one
    ring to the point at the same fraction of the next. Sampling every ring at the union
    :math:`F` of all the rings' own fractions (:func:`sampling`) makes every ring's vertex
    :math:`k` its point at :math:`F_k`: the slices are one to one and each is a curve of that
    correspondence, whatever the counts.

    Each ring stays its own polygon: it keeps every one of its vertices, and a fraction it does
    not have gets a vertex on its side between its vertices :math:`i` and :math:`i + 1` around
    it, :math:`P = (1 - w) P_i + w P_{i+1}` with :math:`w = (s - s_i)/(s_{i+1} - s_i)` (its
    normal the side's, no corner). So a 16-gon stays the 16-gon the user asked for, an end ring
    still meets its sleeve, and the ring's distance from its exact profile is its own
    sampling's; the surface converges to the exact correspondence as the counts grow.

    Fractions within :data:`MATCH_TOLERANCE` of each other (cyclically) are one; a group's
    fraction is a sharp corner's when it holds one.

    Parameters
    ----------
    samplings : sequence of ProfileSamples
        Each ring's own sampling, ``(n_i,)`` fractions increasing in :math:`[0, 1)`.

    Returns
    -------
    list of ProfileSamples
        Each with ``N = len(F)`` vertices and ``fractions`` :math:`F`, vertex 0 at the smallest
        fraction (the seam's, 0, whenever a ring has its seam point).
    """
    fractions = np.concatenate([ring.fractions for ring in samplings])
    fractions = np.where(fractions > 1.0 - MATCH_TOLERANCE, fractions - 1.0, fractions)
    corners = np.concatenate([ring.corners for ring in samplings])
    owner = np.repeat(np.arange(len(samplings)), [len(ring.fractions) for ring in samplings])
    own_index = np.concatenate([np.arange(len(ring.fractions)) for ring in samplings])
    order = np.argsort(fractions, kind="stable")
    sorted_fractions = fractions[order]
    is_start = np.concatenate([[True], np.diff(sorted_fractions) > MATCH_TOLERANCE])
    starts = np.flatnonzero(is_start)
    group = np.cumsum(is_start) - 1
    # the group's fraction: its first corner's, else its first member's
    position = np.arange(len(order))
    key = np.where(corners[order], position, position + len(order))
    chosen = np.minimum.reduceat(key, starts) % len(order)
    shared = sorted_fractions[chosen]
    shared = np.where(shared < 0.0, 0.0, shared)
    rings = []
    for index, ring in enumerate(samplings):
        count = len(ring.fractions)
        mine = owner[order] == index
        take = np.full(len(shared), -1)
        take[group[mine]] = own_index[order][mine]
        have = take >= 0
        if have.all() and len(shared) == count:
            rings.append(replace(ring, fractions=shared))
            continue
        # the side each missing fraction falls on, and how far along it
        own = ring.fractions
        own = np.where(own > 1.0 - MATCH_TOLERANCE, own - 1.0, own)
        raw = np.searchsorted(own, shared, side="right") - 1  # -1: before the first vertex
        side, after = np.mod(raw, count), np.mod(raw + 1, count)
        low = np.where(raw < 0, own[-1] - 1.0, own[side])
        high = np.where(raw == count - 1, own[0] + 1.0, own[after])
        weight = ((shared - low) / (high - low))[:, None]
        points = (1.0 - weight) * ring.points[side] + weight * ring.points[after]
        chord = ring.points[after] - ring.points[side]
        normals = np.stack([chord[:, 1], -chord[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        spread, flags = np.zeros(len(shared)), np.zeros(len(shared), dtype=bool)
        points[have], normals[have] = ring.points[take[have]], ring.normals[take[have]]
        spread[have], flags[have] = ring.normal_spread[take[have]], ring.corners[take[have]]
        rings.append(ProfileSamples(points, normals, spread, shared, flags))
    return rings
