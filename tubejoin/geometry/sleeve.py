r"""The wall profile of a fitted sleeve: radius against axial position, outer and inner.

A *fitted sleeve* (a tube end's ``fit``) is a surface of revolution behind the ring where the
transition starts. Its wall is given in the half-plane :math:`(s, r)`: :math:`s \ge 0` the
distance behind the ring (the mouth at :math:`s = L`, the sleeve's ``depth``), :math:`r` the
radius. Each surface is a polyline from the mouth to the ring, so every sharp corner of the
profile (a chamfer's ends, a barb's crest and step, a stop) is a vertex and becomes an exact
ring of the mesh.

Socket of pipe diameter :math:`D` (the pipe goes in), clearance :math:`c`, wall :math:`w`, stop
:math:`\sigma`, chamfer :math:`h`, taper half-angle :math:`\alpha`:

.. math:: b(s) = \tfrac12 (D + c) - (L - s)\tan\alpha, \qquad
          \text{inner: } (L, b(L) + h) \to (L - h, b(L - h)) \to (0, b(0)) \to (0, b(0) - \sigma),
          \qquad \text{outer: } r = b(s) + w.

Spigot of hose diameter :math:`D` (it goes into the hose): the outer base
:math:`o(s) = \tfrac12 (D - c) + (L - s)\tan\alpha`, chamfered at the mouth on the outside
(:math:`(L, o(L) - h) \to (L - h, o(L - h))`), with :math:`n` barbs of height :math:`\eta` and
length :math:`\ell` at pitch :math:`p = (L - h)/n` from the chamfer's end: barb :math:`k` rises
from :math:`(s_k, o(s_k))` to :math:`(s_k - \ell, o(s_k - \ell) + \eta)` and steps back to
:math:`(s_k - \ell, o(s_k - \ell))`, :math:`s_k = L - h - k p`; the inner surface is
:math:`r = o(s) - w`.

The ring itself is each polyline's last point: radii :math:`b(0) + w` and :math:`b(0) - \sigma`
for a socket, :math:`o(0)` and :math:`o(0) - w` for a spigot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..typed import FloatArray

KINDS = ("socket", "spigot")
"""The fits: a pipe goes into a socket; a spigot goes into a hose or pipe."""


@dataclass(frozen=True)
class SleeveProfile:
    """The two polylines of a sleeve's wall, from the mouth to the ring.

    Attributes
    ----------
    outer, inner : (m, 2) float
        Points :math:`(s, r)`; the first at :math:`s = L` (the mouth), the last at
        :math:`s = 0` (the ring); consecutive points distinct.
    """

    outer: FloatArray
    inner: FloatArray

    @property
    def depth(self) -> float:
        """:math:`L`, the mouth's distance behind the ring."""
        return float(self.outer[0, 0])

    @property
    def ring(self) -> tuple[float, float]:
        """The ring's outer and inner radius (each polyline's last point)."""
        return float(self.outer[-1, 1]), float(self.inner[-1, 1])


def _distinct(points: list[tuple[float, float]]) -> FloatArray:
    """``(m, 2)`` points with consecutive repeats (within 1e-12 of the size) dropped."""
    array = np.asarray(points, dtype=np.float64)
    scale = max(1.0, float(np.abs(array).max()))
    step = np.abs(np.diff(array, axis=0)).max(axis=1) > 1e-12 * scale
    return array[np.concatenate([[True], step])]


def socket_profile(
    diameter: float,
    *,
    clearance: float,
    depth: float,
    wall: float,
    stop: float = 0.0,
    chamfer: float = 0.0,
    taper: float = 0.0,
) -> SleeveProfile:
    """The wall of a socket (see the module docstring); ``taper`` in degrees."""
    slope = math.tan(math.radians(taper))

    def bore(s: float) -> float:
        return 0.5 * (diameter + clearance) - (depth - s) * slope

    inner = [(depth, bore(depth) + chamfer), (depth - chamfer, bore(depth - chamfer))]
    inner += [(0.0, bore(0.0)), (0.0, bore(0.0) - stop)]
    outer = [(depth, bore(depth) + wall), (0.0, bore(0.0) + wall)]
    return SleeveProfile(_distinct(outer), _distinct(inner))


def spigot_profile(
    diameter: float,
    *,
    clearance: float,
    depth: float,
    wall: float,
    chamfer: float = 0.0,
    taper: float = 0.0,
    barbs: tuple[int, float, float] = (0, 0.0, 0.0),
) -> SleeveProfile:
    """The wall of a spigot (see the module docstring); ``barbs`` is ``(count, height,
    length)``, ``taper`` in degrees."""
    slope = math.tan(math.radians(taper))

    def base(s: float | FloatArray) -> float | FloatArray:
        return 0.5 * (diameter - clearance) + (depth - s) * slope

    count, height, length = barbs
    start = depth - chamfer
    outer = [(depth, base(depth) - chamfer), (start, base(start))]
    if count:
        pitch = start / count
        crest = start - np.arange(count) * pitch - length  # (n,) each barb's crest and step
        rise = np.stack([crest + length, crest, crest], axis=1)
        lift = np.array([0.0, height, 0.0])
        radii = base(rise) + lift
        outer += list(zip(rise.ravel().tolist(), radii.ravel().tolist(), strict=True))
    outer.append((0.0, base(0.0)))
    inner = [(depth, base(depth) - wall), (0.0, base(0.0) - wall)]
    return SleeveProfile(_distinct(outer), _distinct(inner))


def revolved_volume(profile: FloatArray, sides: int | None = None) -> float:
    r"""The volume between the axis and the surface of revolution of one polyline.

    Each piece from :math:`(s_0, r_0)` to :math:`(s_1, r_1)` sweeps a frustum of volume
    :math:`\tfrac{k}{3} |s_1 - s_0| (r_0^2 + r_0 r_1 + r_1^2)`, :math:`k = \pi` for a circle
    and :math:`k = \tfrac{N}{2} \sin(2\pi / N)` for the regular :math:`N`-gon inscribed in it
    (the mesh's rings); a radial step adds nothing. The wall's volume is the outer's minus the
    inner's (Pappus: the wall profile's area times :math:`2\pi` times its centroid's radius).

    Parameters
    ----------
    profile : (m, 2) float
        Points :math:`(s, r)`, :math:`s` monotone.
    sides : int, optional
        :math:`N`; ``None`` for the circle.

    Returns
    -------
    float
    """
    k = math.pi if sides is None else 0.5 * sides * math.sin(2.0 * math.pi / sides)
    s, r = profile[:, 0], profile[:, 1]
    frusta = np.abs(np.diff(s)) * (r[:-1] ** 2 + r[:-1] * r[1:] + r[1:] ** 2)
    return float(np.sum(frusta)) * k / 3.0
