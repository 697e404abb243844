r"""Exact circular slices, and how many pieces a bend needs for a tolerance.

**The cubic's error.** An ``arc`` slice turning :math:`\theta` on a circle of radius
:math:`\rho` is the cubic with control points :math:`b_1 = A + \tfrac43\rho\tan(\theta/4)\,t_s`,
:math:`b_2 = B - \tfrac43\rho\tan(\theta/4)\,t_e` (:func:`~tubejoin.geometry.bias.arc_bias`).
Its largest radial distance from the circle is

.. math:: e(\theta) \approx c\,\rho\,\theta^6, \qquad c = \frac{1}{2^{11}\cdot 27}
          = 1.8084\cdot 10^{-5} \quad (\theta \to 0),

measured (dense sampling of the cubic) as :math:`c(90°) = 1.8142\cdot 10^{-5}`: :math:`c` rises
with :math:`\theta`, so :data:`CUBIC_ERROR` (:math:`1.82\cdot 10^{-5}`) bounds it up to a quarter
turn. A bend of :math:`\Theta` split into :math:`k` exact pieces (rings on the circle) has error
:math:`c\rho(\Theta/k)^6`, so :func:`bend_pieces` takes
:math:`k = \lceil \Theta\,(c\rho/\varepsilon)^{1/6} \rceil`.

**The exact slice** (:func:`circular_slices`). A slice from :math:`A` (tangent :math:`t_s`) to
:math:`B` (tangent :math:`t_e`) lies on one circle when, with :math:`\hat q = (B - A)/\lVert B -
A\rVert` and :math:`\theta = \angle(t_s, t_e)`, the three are coplanar and :math:`t_s \cdot \hat q
= t_e \cdot \hat q = \cos(\theta/2)`. Then :math:`\rho = \lVert B - A\rVert / (2\sin(\theta/2))`,
:math:`n` is the unit part of :math:`\hat q` perpendicular to :math:`t_s`, and the slice at
parameter :math:`t` is the point at angle :math:`t\theta`,

.. math:: C(t) = A + \rho\,\bigl(\sin(t\theta)\,t_s + (1 - \cos(t\theta))\,n\bigr),

the same formula as :func:`~tubejoin.geometry.path.bend_points`. Every slice of an ``arc``
bend between equal circles on a planar circular centre line is such a circle (the torus's
parallels).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .bias import ResolvedBias
from .profiles import points_at

CUBIC_ERROR = 1.82e-5
r""":math:`c` bounding the ``arc`` cubic's radial error :math:`c\rho\theta^6` for
:math:`\theta \le 90°` (measured :math:`1.8142\cdot 10^{-5}` at 90°, see the module docstring)."""

CUBIC_SHARE = 0.01
"""The share of a tolerance a split bend's cubics may take from their circles: pieces cost
no vertices, so they take little (:math:`\varepsilon/100` needs :math:`100^{1/6} = 2.15`
times the pieces of :math:`\varepsilon`), and the rings and samples keep the rest."""

CIRCLE_TOLERANCE = 1e-8
"""How far (unit vectors, dimensionless) a slice may be from the circle test and still be one."""


def stands_for_circles(bias: ResolvedBias) -> bool:
    """Whether a resolved bias's slices stand for circular arcs: a rule marked
    :attr:`~tubejoin.geometry.bias.BiasRule.circular`, its tangents not scaled.

    Parameters
    ----------
    bias : ResolvedBias
    """
    return bias.circular and bias.params.get("scale", 1.0) in (None, 1.0)


def exact_slices(
    start_points: ArrayLike,
    end_points: ArrayLike,
    t_s: ArrayLike,
    t_e: ArrayLike,
    t: ArrayLike,
    cubic: FloatArray,
) -> FloatArray:
    """The intended point of each slice at ``t``: on its circle where it lies on one
    (:func:`circular_slices`), else the given ``cubic`` point.

    Parameters
    ----------
    start_points, end_points : (k, 3) float
    t_s, t_e : (3,) float
    t : (k,) float
    cubic : (k, 3) float
        The slices' hermite points at ``t``.

    Returns
    -------
    (k, 3) float
    """
    circular, theta, radius, toward = circular_slices(start_points, end_points, t_s, t_e)
    if not circular.any():
        return cubic
    exact = arc_points(start_points, t_s, toward, radius, np.asarray(t) * theta)
    return np.where(circular[:, None], exact, cubic)


def bend_pieces(theta: float, radius: float, tolerance: float) -> int:
    r"""The fewest exact pieces of a bend turning ``theta`` radians whose ``arc`` cubics, on
    slices of radius up to ``radius``, are within ``tolerance`` of their circles:
    :math:`\lceil \theta\,(c\rho/\varepsilon)^{1/6} \rceil`, at least
    :math:`\lceil\theta/90°\rceil` and at least 1.

    Parameters
    ----------
    theta : float
    radius : float
        The largest slice radius :math:`\rho` (bend radius plus the section's reach).
    tolerance : float
        > 0.

    Returns
    -------
    int
    """
    quarter = math.ceil(theta / (math.pi / 2.0) - 1e-9)
    needed = math.ceil(theta * (CUBIC_ERROR * radius / tolerance) ** (1.0 / 6.0) - 1e-9)
    return max(1, quarter, needed)


def chord_step(radius: ArrayLike, tolerance: float) -> FloatArray:
    r"""The largest angle step :math:`h` whose chord stays within ``tolerance`` of a circle of
    ``radius``: :math:`2\arccos(1 - \varepsilon/\rho)` from the sagitta
    :math:`\rho(1 - \cos(h/2)) \le \varepsilon`, :math:`\pi` once :math:`\varepsilon \ge
    \rho`. ``radius``: any shape; the result has its shape."""
    radius = np.asarray(radius, dtype=np.float64)
    return 2.0 * np.arccos(np.clip(1.0 - tolerance / np.maximum(radius, tolerance), -1.0, 1.0))


def arc_intervals(theta: ArrayLike, radius: ArrayLike, tolerance: float) -> int:
    r"""Equal-angle steps along circular slices for a chord error within ``tolerance``: the
    largest over the slices of :math:`\lceil \theta / (2\arccos(1 - \varepsilon/\rho)) \rceil`
    (sagitta :math:`\rho(1 - \cos(h/2)) \le \varepsilon` for a step :math:`h`), at least 1.

    Parameters
    ----------
    theta, radius : (k,) float
        Each slice's turning angle and radius.
    tolerance : float
        > 0.

    Returns
    -------
    int
    """
    theta = np.asarray(theta, dtype=np.float64)
    step = chord_step(radius, tolerance)
    return max(1, math.ceil(float(np.max(theta / step, initial=0.0)) - 1e-9))


def tolerance_pieces(fewest: int, intervals: int) -> int:
    """Pieces of a bend needing at least ``fewest`` whose ``intervals`` rows are shared out:
    the smallest count up to ``2 × fewest`` dividing ``intervals`` (equal pieces, equal steps),
    else ``fewest``; never more than ``intervals``."""
    for pieces in range(fewest, min(2 * fewest, intervals) + 1):
        if intervals % pieces == 0:
            return pieces
    return min(fewest, intervals)


def profile_reach(outline: Any) -> float:
    """The largest distance of a profile's points from its centre, on 1,024 points."""
    flat, _ = points_at(outline, np.arange(1024) / 1024.0)
    return float(np.hypot(flat[:, 0], flat[:, 1]).max())


def circular_slices(
    start_points: ArrayLike,
    end_points: ArrayLike,
    t_s: ArrayLike,
    t_e: ArrayLike,
    *,
    tolerance: float = CIRCLE_TOLERANCE,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    r"""Which slices lie on one circle, and its angle, radius and inward unit :math:`n`.

    Parameters
    ----------
    start_points, end_points : (k, 3) float
        :math:`A` and :math:`B`.
    t_s, t_e : (3,) float, unit
        The tangents every slice shares (a segment's two travel directions).
    tolerance : float
        On the coplanarity determinant and the two cosines (see the module docstring).

    Returns
    -------
    circular : (k,) bool
        ``False`` also for straight slices (:math:`\theta` below ``tolerance``).
    theta, radius : (k,) float
    toward : (k, 3) float
    """
    a = np.asarray(start_points, dtype=np.float64)
    gap = np.asarray(end_points, dtype=np.float64) - a
    t_s = np.asarray(t_s, dtype=np.float64)
    t_e = np.asarray(t_e, dtype=np.float64)
    normal = np.cross(t_s, t_e)
    theta = float(np.arctan2(np.linalg.norm(normal), np.dot(t_s, t_e)))
    chord = np.sqrt(np.einsum("ki,ki->k", gap, gap))
    q = gap / np.where(chord > 0, chord, 1.0)[:, None]
    half = np.cos(theta / 2.0)
    cos_s, cos_e = q @ t_s, q @ t_e
    toward = q - cos_s[:, None] * t_s
    length = np.sqrt(np.einsum("ki,ki->k", toward, toward))
    circular = (
        (np.abs(q @ normal) <= tolerance)
        & (np.abs(cos_s - half) <= tolerance)
        & (np.abs(cos_e - half) <= tolerance)
        & (length > tolerance)
        & (chord > 0)
    )
    if theta <= tolerance:
        circular[:] = False
    toward = toward / np.where(length > 0, length, 1.0)[:, None]
    radius = chord / (2.0 * max(np.sin(theta / 2.0), 1e-300))
    theta = np.full(len(a), theta)
    return circular, theta, radius, toward


def arc_points(
    start_points: ArrayLike,
    t_s: ArrayLike,
    toward: ArrayLike,
    radius: ArrayLike,
    angles: ArrayLike,
) -> FloatArray:
    r"""Points :math:`A + \rho(\sin\varphi\,t_s + (1 - \cos\varphi)\,n)`, one per row.

    Parameters
    ----------
    start_points : (k, 3) float
    t_s : (3,) or (k, 3) float
    toward : (k, 3) float
    radius, angles : (k,) float

    Returns
    -------
    (k, 3) float
    """
    phi = np.asarray(angles, dtype=np.float64)[:, None]
    rho = np.asarray(radius, dtype=np.float64)[:, None]
    return np.asarray(start_points, dtype=np.float64) + rho * (
        np.sin(phi) * np.asarray(t_s, dtype=np.float64)
        + (1.0 - np.cos(phi)) * np.asarray(toward, dtype=np.float64)
    )


def torus_distance(
    points: ArrayLike,
    start_center: ArrayLike,
    start_tangent: ArrayLike,
    toward: ArrayLike,
    bend_radius: float,
    theta: float,
    tube_radius: float,
) -> FloatArray:
    r"""Distance of each point from the wall of a torus section: a tube of radius :math:`r`
    along the bend of radius :math:`R` from ``start_center`` (travel :math:`t_0`, bend centre
    :math:`C = c_0 + R\,n` with :math:`n` = ``toward``) turning :math:`\theta` about
    :math:`z = t_0 \times n`.

    Closed form: with :math:`x = -n`, :math:`y = t_0` and a point's height :math:`h`, distance
    :math:`\rho` from the axis and angle :math:`\varphi` about it (from :math:`x` toward
    :math:`y`), the distance is :math:`\bigl|\sqrt{(\rho - R)^2 + h^2} - r\bigr|` for
    :math:`0 \le \varphi \le \theta` (the nearest point of the whole torus lies in the point's
    meridian plane); outside the bend, the distance from the nearer end circle.

    Parameters
    ----------
    points : (k, 3) float
    start_center, start_tangent, toward : (3,) float
        :math:`c_0`, unit :math:`t_0`, unit :math:`n \perp t_0`.
    bend_radius, theta, tube_radius : float
        :math:`R`, :math:`\theta` (radians, :math:`0 < \theta < 2\pi`), :math:`r`.

    Returns
    -------
    (k,) float
    """
    n = np.asarray(toward, dtype=np.float64)
    y = np.asarray(start_tangent, dtype=np.float64)
    z = np.cross(y, n)
    p = np.asarray(points, dtype=np.float64) - (np.asarray(start_center) + bend_radius * n)
    px, py, h = -(p @ n), p @ y, p @ z
    rho = np.hypot(px, py)
    phi = np.mod(np.arctan2(py, px), 2.0 * np.pi)
    inside = phi <= theta
    wall = np.abs(np.hypot(rho - bend_radius, h) - tube_radius)
    nearer_end = np.where(phi - theta < 2.0 * np.pi - phi, theta, 0.0)  # outside: which end
    along = px * np.cos(nearer_end) + py * np.sin(nearer_end)
    off = py * np.cos(nearer_end) - px * np.sin(nearer_end)
    ring = np.hypot(off, np.abs(np.hypot(along - bend_radius, h) - tube_radius))
    return np.where(inside, wall, ring)
