r"""Paths through many rings: port tangents, circular bends and where to split them.

**Centripetal Catmull–Rom direction** (Yuksel, Schaefer & Keyser 2011, "Parameterization and
applications of Catmull–Rom curves"). With :math:`\Delta_0 = \lVert p_1 - p_0 \rVert^{1/2}` and
:math:`\Delta_1 = \lVert p_2 - p_1 \rVert^{1/2}`, the tangent at :math:`p_1` is along

.. math:: \frac{p_1 - p_0}{\Delta_0} - \frac{p_2 - p_0}{\Delta_0 + \Delta_1}
          + \frac{p_2 - p_1}{\Delta_1},

the only member of the family without cusps or self-intersections within a segment. An open
path's end points take the chord to their neighbour.

**Planar circular bend.** Two rings :math:`(c_0, t_0)` and :math:`(c_1, t_1)` lie on one circle
when the tangents and the chord :math:`\hat q = (c_1 - c_0) / \lVert c_1 - c_0 \rVert` are in
one plane, :math:`|\det(t_0, t_1, \hat q)| \le \varepsilon`, and make equal angles with the chord,
:math:`|t_0 \cdot \hat q - t_1 \cdot \hat q| \le \varepsilon`. Then with the bend angle
:math:`\theta = \angle(t_0, t_1)`, the radius :math:`R = \lVert c_1 - c_0 \rVert / (2
\sin(\theta/2))` and :math:`n` the unit part of :math:`\hat q` perpendicular to :math:`t_0` (toward
the centre of curvature), the point and tangent at angle :math:`\varphi` are

.. math:: c(\varphi) = c_0 + R\,(\sin\varphi\, t_0 + (1 - \cos\varphi)\, n), \qquad
          t(\varphi) = \cos\varphi\, t_0 + \sin\varphi\, n .
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .hermite import normalize

BEND_TOLERANCE = 1e-9
r""":math:`\varepsilon` of the planar circular bend test (unit vectors, so dimensionless)."""

QUARTER_TURN = math.pi / 2.0
"""Largest angle one ``arc`` segment turns; a bigger turn is split (one cubic per slice is poor
past 90°)."""


def centripetal_tangents(
    points: ArrayLike, given: ArrayLike, *, closed: bool = False
) -> FloatArray:
    """Unit tangents of a path, the given ones kept and the missing ones filled in.

    Parameters
    ----------
    points : (n, 3) float
        Port centres, consecutive ones distinct.
    given : (n, 3) float
        Tangents given by the spec; a row of NaN marks a missing one.
    closed : bool
        Whether the last point joins back to the first (every point is then interior).

    Returns
    -------
    (n, 3) float
        Unit tangents: the given ones normalised, interior missing ones the centripetal
        Catmull–Rom direction, an open path's missing end tangents the chord to the neighbour.
    """
    points = np.asarray(points, dtype=np.float64)
    given = np.asarray(given, dtype=np.float64)
    before, after = np.roll(points, 1, axis=0), np.roll(points, -1, axis=0)
    delta0 = np.linalg.norm(points - before, axis=1, keepdims=True) ** 0.5
    delta1 = np.linalg.norm(after - points, axis=1, keepdims=True) ** 0.5
    with np.errstate(divide="ignore", invalid="ignore"):
        interior = (
            (points - before) / delta0
            - (after - before) / (delta0 + delta1)
            + (after - points) / delta1
        )
    if not closed:
        interior[0] = points[1] - points[0]
        interior[-1] = points[-1] - points[-2]
    missing = np.isnan(given).any(axis=1)
    return normalize(np.where(missing[:, None], interior, given))


def circular_bend(
    start_center: ArrayLike,
    start_tangent: ArrayLike,
    end_center: ArrayLike,
    end_tangent: ArrayLike,
    *,
    tolerance: float = BEND_TOLERANCE,
) -> tuple[float, float, FloatArray] | None:
    r"""The circle through two rings, when they form a planar circular bend.

    Parameters
    ----------
    start_center, end_center : (3,) float
    start_tangent, end_tangent : (3,) float, unit
    tolerance : float
        :math:`\varepsilon` (see the module docstring).

    Returns
    -------
    (theta, radius, toward) or None
        Bend angle :math:`\theta` in radians, radius :math:`R` and the unit :math:`n`; ``None``
        when the rings are not on one circle or the bend is straight.
    """
    t0 = np.asarray(start_tangent, dtype=np.float64)
    t1 = np.asarray(end_tangent, dtype=np.float64)
    gap = np.asarray(end_center, dtype=np.float64) - np.asarray(start_center, dtype=np.float64)
    chord = float(np.linalg.norm(gap))
    q = gap / chord
    theta = float(np.arctan2(np.linalg.norm(np.cross(t0, t1)), np.dot(t0, t1)))
    if theta < tolerance:
        return None
    planar = abs(float(np.linalg.det(np.stack([t0, t1, q])))) <= tolerance
    symmetric = abs(float(np.dot(t0, q) - np.dot(t1, q))) <= tolerance
    toward = q - np.dot(q, t0) * t0
    if not (planar and symmetric) or np.linalg.norm(toward) < tolerance:
        return None
    return theta, chord / (2.0 * math.sin(theta / 2.0)), normalize(toward)


def bend_points(
    start_center: ArrayLike,
    start_tangent: ArrayLike,
    toward: ArrayLike,
    radius: float,
    angles: ArrayLike,
) -> tuple[FloatArray, FloatArray]:
    r"""Points and unit tangents of a circular bend at the angles ``angles`` (radians).

    :math:`c(\varphi) = c_0 + R(\sin\varphi\,t_0 + (1 - \cos\varphi)\,n)`,
    :math:`t(\varphi) = \cos\varphi\,t_0 + \sin\varphi\,n`.

    Parameters
    ----------
    start_center, start_tangent, toward : (3,) float
        :math:`c_0`, unit :math:`t_0` and unit :math:`n \perp t_0`.
    radius : float
    angles : (k,) float

    Returns
    -------
    points, tangents : (k, 3) float
    """
    phi = np.asarray(angles, dtype=np.float64)[:, None]
    t0 = np.asarray(start_tangent, dtype=np.float64)
    n = np.asarray(toward, dtype=np.float64)
    points = np.asarray(start_center, dtype=np.float64) + radius * (
        np.sin(phi) * t0 + (1.0 - np.cos(phi)) * n
    )
    return points, np.cos(phi) * t0 + np.sin(phi) * n


def split_count(theta: float) -> int:
    r""":math:`\lceil \theta / 90° \rceil` pieces for an ``arc`` segment turning :math:`\theta`
    radians (at least 1; a hair over 90° from rounding is not split)."""
    return max(1, math.ceil(theta / QUARTER_TURN - 1e-9))
