"""The profile shapes: closed 2-D curves in a ring's frame, each with its exact area, perimeter
and outline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ...typed import FloatArray
from ..polygon2d import signed_area
from .outline import TWO_PI, Outline, pieces_outline, polygon_outline, wrap_angle

SHARP_CORNER = 1e-9
"""A rectangle corner radius below this share of the smaller half-side is placed as sharp."""


@dataclass(frozen=True)
class Circle:
    r"""``circle``: :math:`(r\cos\varphi, r\sin\varphi)`; area :math:`\pi r^2`, perimeter
    :math:`2\pi r`."""

    radius: float
    shape: ClassVar[str] = "circle"

    def area(self) -> float:
        return math.pi * self.radius**2

    def perimeter(self) -> float:
        return TWO_PI * self.radius

    def _outline(self) -> Outline:
        r = self.radius

        def evaluate(m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
            phi = np.pi * m  # total measure 2: one for the length, one for the turn
            normals = np.stack([np.cos(phi), np.sin(phi)], axis=1)
            return r * normals, normals, r * phi

        curved = np.array([[2.0, TWO_PI, r]])
        ends = np.array([0.0, 2.0])
        return Outline(
            2.0,
            self.perimeter(),
            np.zeros(1),
            np.zeros(1),
            evaluate,
            curved,
            ends * np.pi * r,
            ends,
        )


@dataclass(frozen=True)
class Ellipse:
    r"""``ellipse``: :math:`(a\cos\tau, b\sin\tau)`, :math:`a` = width/2 along :math:`u`.

    ``inset`` :math:`w` (internal; made by :func:`offset`) is the inward offset: the points at
    distance :math:`\ge w` from the outside, :math:`0 \le w < \min(a, b)`. Its boundary is the
    parallel curve :math:`p(\tau) - w\,n(\tau)`. Below the smallest curvature radius
    :math:`\rho_0 = \min(a, b)^2 / \max(a, b)` that is the whole curve, with area
    :math:`\pi ab - wP_0 + \pi w^2` and perimeter :math:`P_0 - 2\pi w` (Steiner), where
    :math:`P_0 = 4a\,E(e)` is the ellipse's perimeter, computed exactly with the
    arithmetic–geometric mean:

    .. math:: P_0 = \frac{2\pi}{\mathrm{AGM}(a, b)}
              \Bigl(\frac{a^2 + b^2}{2} - \sum_{n \ge 1} 2^{n-1} c_n^2\Bigr),
              \qquad c_{n+1} = \tfrac12 (a_n - b_n).

    Above :math:`\rho_0` the parallel curve folds into a swallowtail at both ends of the major
    axis; the offset is the curve with the swallowtails cut off, two sharp (pinned) corners on
    the major axis where its two branches cross. For :math:`a > b` they cross at
    :math:`\pm\tau^*`, :math:`\sqrt{Q(\tau^*)} = wa/b` with :math:`Q = a^2\sin^2\tau +
    b^2\cos^2\tau`, i.e.

    .. math:: \sin^2\tau^* = \frac{w^2a^2/b^2 - b^2}{a^2 - b^2}, \qquad
              x^* = \cos\tau^*\,\frac{a^2 - b^2}{a},

    (and the same with :math:`a, b` and :math:`\sin, \cos` exchanged for :math:`b > a`). Area
    and perimeter are then :math:`\tfrac12\oint x\,dy - y\,dx` and :math:`\oint ds` over the
    kept arcs, by Gauss–Legendre quadrature.
    """

    width: float
    height: float
    inset: float = 0.0
    shape: ClassVar[str] = "ellipse"

    DENSE: ClassVar[int] = 8192
    """Samples of :math:`\\tau` on which the placement measure is tabulated and inverted; the
    vertices themselves are exact points of the curve."""

    PIECE: ClassVar[int] = 16
    """Dense samples per curved stretch of the tolerance estimate (``DENSE / PIECE`` stretches
    over a whole turn)."""

    def _ellipse_perimeter(self) -> float:
        a, b = self.width / 2.0, self.height / 2.0
        total = (a * a + b * b) / 2.0
        power = 1.0
        while abs(a - b) > 1e-15 * a:
            a, b, c = (a + b) / 2.0, math.sqrt(a * b), (a - b) / 2.0
            total -= power * c * c
            power *= 2.0
        return TWO_PI * total / a

    def _arcs(self) -> FloatArray:
        r"""The kept ranges of :math:`\tau`, ``(K, 2)``: increasing, the first starting at the
        seam (:math:`\tau = 0`, or the corner :math:`\tau^*` on :math:`+u`); ``[[0, 2π]]`` when
        nothing is cut off."""
        a, b, w = self.width / 2.0, self.height / 2.0, self.inset
        if a == b or w <= min(a, b) ** 2 / max(a, b):
            return np.array([[0.0, TWO_PI]])
        big, small = max(a, b) ** 2, min(a, b) ** 2
        share = math.sqrt(min(1.0, (w * w * big / small - small) / (big - small)))
        if a > b:  # the corners on ±u: sin τ* = share
            cut = math.asin(share)
            return np.array([[cut, np.pi - cut], [np.pi + cut, TWO_PI - cut]])
        cut = math.acos(share)  # on ±v: cos τ* = share
        return np.array(
            [[0.0, cut], [np.pi - cut, np.pi + cut], [TWO_PI - cut, TWO_PI]], dtype=np.float64
        )

    def _quadrature(self) -> tuple[float, float]:
        """Area and perimeter of the kept arcs, by composite Gauss–Legendre quadrature."""
        a, b, w = self.width / 2.0, self.height / 2.0, self.inset
        nodes, weights = np.polynomial.legendre.leggauss(16)
        arcs = self._arcs()
        edges = arcs[:, :1] + (arcs[:, 1:] - arcs[:, :1]) * np.linspace(0.0, 1.0, 257)
        low, high = edges[:, :-1].ravel(), edges[:, 1:].ravel()
        half = (high - low)[:, None] / 2.0
        tau = ((low + high)[:, None] / 2.0 + half * nodes).ravel()
        q = a * a * np.sin(tau) ** 2 + b * b * np.cos(tau) ** 2
        points, _ = self._curve(tau)
        stretch = 1.0 - w * a * b / q**1.5  # |p_w'| / |p'|
        dx, dy = -a * np.sin(tau) * stretch, b * np.cos(tau) * stretch
        weight = (half * weights).ravel()
        area = 0.5 * np.sum(weight * (points[:, 0] * dy - points[:, 1] * dx))
        return float(area), float(np.sum(weight * np.sqrt(q) * stretch))

    def _trimmed(self) -> bool:
        return len(self._arcs()) > 1

    def area(self) -> float:
        if self._trimmed():
            return self._quadrature()[0]
        w = self.inset
        return (
            math.pi * self.width * self.height / 4.0
            - w * self._ellipse_perimeter()
            + (math.pi * w * w)
        )

    def perimeter(self) -> float:
        if self._trimmed():
            return self._quadrature()[1]
        return self._ellipse_perimeter() - TWO_PI * self.inset

    def _curve(self, tau: FloatArray) -> tuple[FloatArray, FloatArray]:
        a, b = self.width / 2.0, self.height / 2.0
        cos, sin = np.cos(tau), np.sin(tau)
        normal = np.stack([b * cos, a * sin], axis=1)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        points = np.stack([a * cos, b * sin], axis=1) - self.inset * normal
        return points, normal

    def _outline(self) -> Outline:
        a, b, w = self.width / 2.0, self.height / 2.0, self.inset
        arcs = self._arcs()
        # each kept arc tabulated on whole stretches of PIECE samples, DENSE over a full turn
        stretches = np.maximum(
            1, np.round((arcs[:, 1] - arcs[:, 0]) / TWO_PI * self.DENSE / self.PIECE)
        ).astype(np.int64)
        steps = stretches * self.PIECE
        arc_id = np.repeat(np.arange(len(arcs)), steps + 1)
        local = np.arange(len(arc_id)) - np.repeat(np.cumsum(steps + 1) - steps - 1, steps + 1)
        tau = arcs[arc_id, 0] + (arcs[arc_id, 1] - arcs[arc_id, 0]) * local / steps[arc_id]
        if len(arcs) == 1:  # exactly the historical table
            tau = np.linspace(0.0, TWO_PI, self.DENSE + 1)
        first = local == 0
        q = a * a * np.sin(tau) ** 2 + b * b * np.cos(tau) ** 2
        turning = a * b / q  # dθ/dτ
        speed = np.sqrt(q) - w * turning  # |p'(τ)| of the parallel curve
        piece = (speed[1:] + speed[:-1]) / 2 * np.diff(tau)
        arc = np.concatenate([[0.0], np.cumsum(np.where(first[1:], 0.0, piece))])
        # the turning angle integrates exactly: θ(τ) = atan2(a sin τ, b cos τ), unwrapped
        normal_angle = np.unwrap(np.arctan2(a * np.sin(tau), b * np.cos(tau)))
        jump = np.where(first[1:], np.diff(normal_angle), 0.0)  # a corner's turn is not smooth
        theta = normal_angle - normal_angle[0] - np.concatenate([[0.0], np.cumsum(jump)])
        perimeter = self.perimeter()
        arc *= perimeter / arc[-1]
        measure = arc / perimeter + theta / TWO_PI
        starts = measure[first]
        corner_turn = wrap_angle(
            normal_angle[first] - np.roll(normal_angle[np.roll(first, -1)], 1)
        )
        corner_turn = np.where(np.abs(corner_turn) > 1e-12, corner_turn, 0.0)
        key = measure + 4.0 * arc_id  # strictly increasing: each arc its own range of keys

        def evaluate(m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
            at = np.clip(np.searchsorted(starts, m, side="right") - 1, 0, len(starts) - 1)
            where = m + 4.0 * at
            points, normals = self._curve(np.interp(where, key, tau))
            return points, normals, np.interp(where, key, arc)

        # curved stretches for the tolerance estimate, ρ at each one's middle
        owner = np.repeat(np.arange(len(arcs)), stretches)
        within = np.arange(len(owner)) - np.repeat(np.cumsum(stretches) - stretches, stretches)
        lower = np.flatnonzero(first)[owner] + self.PIECE * within
        upper = lower + self.PIECE
        middle = (lower + upper) // 2
        curved = np.stack(
            [measure[upper] - measure[lower], theta[upper] - theta[lower],
             q[middle] ** 1.5 / (a * b) - w],
            axis=1,
        )  # fmt: skip
        pinned = np.flatnonzero((corner_turn != 0) | (np.arange(len(starts)) == 0))
        return Outline(
            2.0 if len(arcs) == 1 else float(measure[-1]),
            perimeter,
            starts[pinned],
            corner_turn[pinned],
            evaluate,
            curved,
            arc,
            measure,
        )


@dataclass(frozen=True)
class Rectangle:
    r"""``rectangle``: :math:`w \times h`, corner arcs of radius :math:`c`.

    Area :math:`wh - (4 - \pi)c^2`, perimeter :math:`2(w + h) - (8 - 2\pi)c`. The seam point is
    :math:`(w/2, 0)`, the middle of the :math:`+u` side; with :math:`c = 0` the four corners are
    pinned (as they are for a corner below :data:`SHARP_CORNER` of the smaller half-side, too
    small to carry vertices of its own).
    """

    width: float
    height: float
    corner: float = 0.0
    shape: ClassVar[str] = "rectangle"

    def area(self) -> float:
        return self.width * self.height - (4.0 - math.pi) * self.corner**2

    def perimeter(self) -> float:
        return 2.0 * (self.width + self.height) - (8.0 - TWO_PI) * self.corner

    def _outline(self) -> Outline:
        x, y, c = self.width / 2.0, self.height / 2.0, self.corner
        if c <= SHARP_CORNER * min(x, y):  # too small to place vertices on: sharp
            corners = np.array([[x, y], [-x, y], [-x, -y], [x, -y]])
            return polygon_outline(np.concatenate([[[x, 0.0]], corners]))
        # arc centres, counter-clockwise from the (+u, +v) corner
        centers = np.array([[x - c, y - c], [-x + c, y - c], [-x + c, -y + c], [x - c, -y + c]])
        out = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])  # side normals
        starts, ends, pivots, sweeps = [], [], [], []
        for k in range(4):  # four sides and four arcs; not a per-vertex loop
            side_start = centers[k - 1] + c * out[k]
            side_end = centers[k] + c * out[k]
            if k == 0:  # the +u side starts at the seam point
                side_start = np.array([x, 0.0])
            starts += [side_start, side_end]
            ends += [side_end, centers[k] + c * out[(k + 1) % 4]]
            pivots += [side_start, centers[k]]
            sweeps += [0.0, np.pi / 2]
        starts.append(centers[3] + c * out[0])
        ends.append(np.array([x, 0.0]))
        pivots.append(starts[-1])
        sweeps.append(0.0)
        arrays = [np.array(a, dtype=np.float64) for a in (starts, ends, pivots, sweeps)]
        keep = (arrays[3] > 0) | (np.linalg.norm(arrays[1] - arrays[0], axis=1) > 0)
        return pieces_outline(*(a[keep] for a in arrays))


@dataclass(frozen=True)
class Polygon:
    r"""``polygon``: regular, :math:`n` sides, circumradius :math:`R`, a vertex on :math:`+u`.

    Area :math:`\tfrac{n}{2}R^2\sin(2\pi/n)`, perimeter :math:`2nR\sin(\pi/n)`.
    """

    sides: int
    radius: float
    shape: ClassVar[str] = "polygon"

    def vertices(self) -> FloatArray:
        """``(sides, 2)`` float: :math:`R(\\cos 2\\pi k/n, \\sin 2\\pi k/n)`."""
        angles = TWO_PI * np.arange(self.sides) / self.sides
        return self.radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)

    def area(self) -> float:
        return self.sides / 2.0 * self.radius**2 * math.sin(TWO_PI / self.sides)

    def perimeter(self) -> float:
        return 2.0 * self.sides * self.radius * math.sin(math.pi / self.sides)

    def _outline(self) -> Outline:
        return polygon_outline(self.vertices())


@dataclass(frozen=True)
class Points:
    r"""``points``: a simple polygon through the given points, counter-clockwise.

    Area by the shoelace formula :math:`\tfrac12\sum (x_k y_{k+1} - x_{k+1} y_k)`, perimeter the
    sum of edge lengths. Build it with :func:`make_profile` (which validates and normalises).
    """

    points: tuple[tuple[float, float], ...]
    shape: ClassVar[str] = "points"

    def vertices(self) -> FloatArray:
        """``(n, 2)`` float, counter-clockwise, as normalised."""
        return np.array(self.points, dtype=np.float64)

    def area(self) -> float:
        return signed_area(self.vertices())

    def perimeter(self) -> float:
        v = self.vertices()
        return float(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1).sum())

    def _outline(self) -> Outline:
        return polygon_outline(self.vertices())


Profile = Circle | Ellipse | Rectangle | Polygon | Points
"""Any profile shape."""
