r"""A *section*: a closed profile placed in 3D at one end of a segment.

A profile is a closed curve in its ring frame :math:`(u, v)`, sampled counter-clockwise into
``n`` vertices :math:`(x_k, y_k)` (:mod:`tubejoin.geometry.profiles`). Placing it at ``center``
:math:`c` with travel tangent :math:`t` and seam :math:`u \perp t` gives the ring vertices

.. math:: P_k = c + x_k\,u + y_k\,v, \qquad v = t \times u,

counter-clockwise about :math:`t`, vertex 0 in the direction of the seam. A circle keeps the
historical placement exactly (:func:`tubejoin.geometry.frames.ring_points`), so circle joints
build byte-identically.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.frames import ring_points
from ..typed import FloatArray


def place_profile(
    points: ArrayLike, center: ArrayLike, tangent: ArrayLike, seam: ArrayLike
) -> FloatArray:
    r"""Profile points in the ring frame → 3D ring vertices :math:`c + x\,u + y\,v`.

    Parameters
    ----------
    points : (n, 2) float
        :math:`(x_k, y_k)` in :math:`(u, v)`.
    center : (3,) float
    tangent : (3,) float, unit
        :math:`t`, the travel direction through the ring.
    seam : (3,) float, unit, perpendicular to ``tangent``
        :math:`u`.

    Returns
    -------
    (n, 3) float
    """
    points = np.asarray(points, dtype=np.float64)
    u = np.asarray(seam, dtype=np.float64)
    v = np.cross(np.asarray(tangent, dtype=np.float64), u)
    return (
        np.asarray(center, dtype=np.float64)
        + points[:, 0][:, None] * u
        + points[:, 1][:, None] * v
    )


@dataclass(frozen=True, eq=False)
class Section:
    """A sampled closed profile placed in 3D.

    Attributes
    ----------
    points : (n, 2) float
        Vertices in the ring frame :math:`(u, v)`, counter-clockwise, vertex 0 on the seam ray.
    fractions : (n,) float
        Arc-length fraction of each vertex from vertex 0, in :math:`[0, 1)`.
    normals : (n, 2) float
        Unit outward profile normals at the vertices (at a sharp corner: the bisector).
    center : (3,) float
    tangent : (3,) float
        Unit travel direction :math:`t`.
    seam : (3,) float
        Unit :math:`u \\perp t`.
    radius : float or None
        Set for a circle: its vertices are placed as :func:`ring_points` places them and its
        cap is a centre fan.
    """

    points: FloatArray
    fractions: FloatArray
    normals: FloatArray
    center: FloatArray
    tangent: FloatArray
    seam: FloatArray
    radius: float | None = None

    @property
    def count(self) -> int:
        return len(self.points)

    @property
    def circle(self) -> bool:
        return self.radius is not None

    @cached_property
    def area(self) -> float:
        """Area enclosed by the *sampled* polygon (what the mesh encloses)."""
        return polygon_area(self.points)

    @property
    def v(self) -> FloatArray:
        """:math:`v = t \\times u`, ``(3,)``."""
        return np.cross(self.tangent, self.seam)

    @cached_property
    def vertices(self) -> FloatArray:
        """``(n, 3)`` ring vertices (see the module docstring)."""
        if self.radius is not None:
            return ring_points(self.center, self.tangent, self.seam, self.radius, self.count)
        return place_profile(self.points, self.center, self.tangent, self.seam)

    def moved(self, distance: float) -> FloatArray:
        """Vertices moved by ``distance`` along :math:`t`, ``(n, 3)`` (a sleeve's far row)."""
        return self.vertices + self.tangent * distance


def polygon_area(points: ArrayLike) -> float:
    r"""Signed area of a closed polygon by the shoelace formula,
    :math:`\tfrac12 \sum_k x_k y_{k+1} - x_{k+1} y_k`. ``points``: (n, 2) float."""
    points = np.asarray(points, dtype=np.float64)
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def circle_section(
    radius: float, segments: int, center: ArrayLike, tangent: ArrayLike, seam: ArrayLike
) -> Section:
    r"""A circle of ``segments`` vertices at equal angles :math:`\varphi_k = 2\pi k / N` from
    the seam (the historical ring)."""
    angles = 2.0 * np.pi * np.arange(segments) / segments
    directions = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    points = radius * directions
    return Section(
        points=points,
        fractions=np.arange(segments) / segments,
        normals=directions,
        center=np.asarray(center, dtype=np.float64),
        tangent=np.asarray(tangent, dtype=np.float64),
        seam=np.asarray(seam, dtype=np.float64),
        radius=float(radius),
    )


def profile_section(
    points: ArrayLike,
    fractions: ArrayLike,
    normals: ArrayLike,
    center: ArrayLike,
    tangent: ArrayLike,
    seam: ArrayLike,
) -> Section:
    """A section from sampled profile points (any closed, counter-clockwise polygon)."""
    points = np.asarray(points, dtype=np.float64)
    return Section(
        points=points,
        fractions=np.asarray(fractions, dtype=np.float64),
        normals=np.asarray(normals, dtype=np.float64),
        center=np.asarray(center, dtype=np.float64),
        tangent=np.asarray(tangent, dtype=np.float64),
        seam=np.asarray(seam, dtype=np.float64),
    )
