r"""Profile shapes: closed 2-D curves in a ring's frame, and how ring vertices are placed on them.

A profile lives in the ring frame :math:`(u, v)`: :math:`u` is the ring's seam and
:math:`v = t \times u`, so counter-clockwise in :math:`(u, v)` is counter-clockwise about the
travel direction :math:`t`. Every shape is centred on the origin (the ring's centre); ``points``
are taken as given. The shapes:

``circle {radius}``
    :math:`(r\cos\varphi, r\sin\varphi)`.
``ellipse {width, height}``
    :math:`(a\cos\tau, b\sin\tau)`, :math:`a = \text{width}/2` along :math:`u`,
    :math:`b = \text{height}/2`.
``rectangle {width, height, corner}``
    Axis-aligned, ``corner`` :math:`c` the radius of the four corner arcs,
    :math:`0 \le c \le \min(w, h)/2` (:math:`c = 0`: four sharp corners).
``polygon {sides, radius}``
    Regular, circumradius :math:`R`, vertex :math:`k` at :math:`R(\cos 2\pi k/n, \sin 2\pi k/n)`
    (a vertex on :math:`+u`).
``points {points}``
    A closed simple polygon through the given :math:`(u, v)` points, either orientation
    (normalised to counter-clockwise, keeping the first point first), at least 3 distinct points;
    a repeated closing point (last = first) is dropped.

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

**Errors.** Invalid parameters raise :class:`ProfileError` (a :class:`ValueError`) whose ``field``
is the parameter's path inside the profile (``"corner"``, ``"points[3]"``, ``"segments"``) and
whose ``message`` is one line; a spec reader prefixes its own path (``end.profile.corner``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..typed import FloatArray, IntArray

TWO_PI = 2.0 * math.pi


class ProfileError(ValueError):
    """A profile parameter is wrong.

    Attributes
    ----------
    field : str
        The parameter's path inside the profile, e.g. ``"corner"`` or ``"points[3]"``
        (``""`` for the profile as a whole).
    message : str
        One line: what is wrong, with the value found.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


@dataclass(frozen=True)
class ShapeParameter:
    """One parameter of a profile shape, described once for the validator and the JSON Schema.

    ``kind`` is ``"number"``, ``"integer"`` or ``"points"`` (a list of ``[u, v]`` pairs).
    ``diameter`` names an alternative spelling giving twice the value (``radius`` ↔
    ``diameter``); giving both is an error for the spec reader to report.
    """

    description: str
    kind: Literal["number", "integer", "points"] = "number"
    required: bool = True
    default: float | None = None
    minimum: float | None = None
    exclusive_minimum: float | None = None
    diameter: str | None = None


# --- the outline: what every shape reduces to -------------------------------------------------


@dataclass(frozen=True)
class _Outline:
    """A closed counter-clockwise curve as a function of the placement measure.

    ``pinned`` are the measures of the seam (0) and of every sharp corner, increasing, in
    ``[0, total)``; ``pinned_turn`` the signed turning of the tangent there (0 at a smooth seam).
    ``evaluate(m)`` gives points, outward unit normals and arc length from the seam at measures
    ``m`` (``(k,)`` → ``(k, 2)``, ``(k, 2)``, ``(k,)``), the normal at a pinned corner being that
    of the piece that starts there. ``curved`` lists the curved stretches as rows
    ``[measure, turning θ, curvature radius ρ]`` (``(S, 3)``; an ellipse's in short pieces).
    ``arc_nodes`` / ``measure_nodes`` are matching increasing tables (arc length is piecewise
    linear in the measure between them), used to find the measure of an arc length.
    """

    total: float
    perimeter: float
    pinned: FloatArray
    pinned_turn: FloatArray
    evaluate: Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]
    curved: FloatArray
    arc_nodes: FloatArray
    measure_nodes: FloatArray


def _pieces_outline(
    starts: FloatArray,
    ends: FloatArray,
    centres: FloatArray,
    sweeps: FloatArray,
    *,
    pin_all: bool = False,
) -> _Outline:
    """Outline of a chain of straight pieces (``sweep == 0``) and counter-clockwise arcs.

    Piece ``p`` runs from ``starts[p]`` to ``ends[p]``; an arc turns by ``sweeps[p] > 0`` about
    ``centres[p]``. Piece 0 starts at the seam. A corner is pinned where the tangent jumps (and
    every piece's start with ``pin_all``).
    """
    is_arc = sweeps > 0
    chord = ends - starts
    radius = np.where(is_arc, np.linalg.norm(starts - centres, axis=1), 0.0)
    length = np.where(is_arc, radius * sweeps, np.linalg.norm(chord, axis=1))
    angle0 = np.arctan2(starts[:, 1] - centres[:, 1], starts[:, 0] - centres[:, 0])
    # tangent directions at each piece's start and end
    line_dir = np.arctan2(chord[:, 1], chord[:, 0])
    dir_start = np.where(is_arc, angle0 + np.pi / 2, line_dir)
    dir_end = np.where(is_arc, angle0 + sweeps + np.pi / 2, line_dir)
    turn = _wrap(dir_start - np.roll(dir_end, 1))  # at the start of each piece
    sharp = np.abs(turn) > 1e-12
    sharp[0] = True  # the seam is always pinned
    sharp |= pin_all
    perimeter = float(length.sum())
    measure = length / perimeter + sweeps / TWO_PI
    cumulative = np.concatenate([[0.0], np.cumsum(measure)])
    arc_before = np.concatenate([[0.0], np.cumsum(length)])
    total = float(cumulative[-1])

    def evaluate(m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        p = np.clip(np.searchsorted(cumulative, m, side="right") - 1, 0, len(measure) - 1)
        t = (m - cumulative[p]) / measure[p]
        angle = angle0[p] + t * sweeps[p]
        radial = np.stack([np.cos(angle), np.sin(angle)], axis=1)
        on_line = starts[p] + t[:, None] * chord[p]
        on_arc = centres[p] + radius[p, None] * radial
        line_normal = np.stack([np.sin(line_dir[p]), -np.cos(line_dir[p])], axis=1)
        arc = is_arc[p, None]
        points = np.where(arc, on_arc, on_line)
        normals = np.where(arc, radial, line_normal)
        return points, normals, arc_before[p] + t * length[p]

    curved = np.stack([measure, sweeps, radius], axis=1)[is_arc]
    return _Outline(
        total,
        perimeter,
        cumulative[:-1][sharp],
        turn[sharp],
        evaluate,
        curved,
        arc_before,
        cumulative,
    )


def _polygon_outline(vertices: FloatArray) -> _Outline:
    """Outline of a counter-clockwise polygon, every vertex pinned (vertex 0 is the seam)."""
    vertices = np.asarray(vertices, dtype=np.float64)
    ends = np.roll(vertices, -1, axis=0)
    return _pieces_outline(vertices, ends, vertices, np.zeros(len(vertices)), pin_all=True)


def _wrap(angle: FloatArray) -> FloatArray:
    """Angles wrapped into :math:`(-\\pi, \\pi]`."""
    return np.pi - np.mod(np.pi - angle, TWO_PI)


SHARP_CORNER = 1e-9
"""A rectangle corner radius below this share of the smaller half-side is placed as sharp."""


# --- the shapes --------------------------------------------------------------------------------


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

    def _outline(self) -> _Outline:
        r = self.radius

        def evaluate(m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
            phi = np.pi * m  # total measure 2: one for the length, one for the turn
            normals = np.stack([np.cos(phi), np.sin(phi)], axis=1)
            return r * normals, normals, r * phi

        curved = np.array([[2.0, TWO_PI, r]])
        ends = np.array([0.0, 2.0])
        return _Outline(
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

    def _outline(self) -> _Outline:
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
        corner_turn = _wrap(normal_angle[first] - np.roll(normal_angle[np.roll(first, -1)], 1))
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
        return _Outline(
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

    def _outline(self) -> _Outline:
        x, y, c = self.width / 2.0, self.height / 2.0, self.corner
        if c <= SHARP_CORNER * min(x, y):  # too small to place vertices on: sharp
            corners = np.array([[x, y], [-x, y], [-x, -y], [x, -y]])
            return _polygon_outline(np.concatenate([[[x, 0.0]], corners]))
        # arc centres, counter-clockwise from the (+u, +v) corner
        centres = np.array([[x - c, y - c], [-x + c, y - c], [-x + c, -y + c], [x - c, -y + c]])
        out = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])  # side normals
        starts, ends, pivots, sweeps = [], [], [], []
        for k in range(4):  # four sides and four arcs; not a per-vertex loop
            side_start = centres[k - 1] + c * out[k]
            side_end = centres[k] + c * out[k]
            if k == 0:  # the +u side starts at the seam point
                side_start = np.array([x, 0.0])
            starts += [side_start, side_end]
            ends += [side_end, centres[k] + c * out[(k + 1) % 4]]
            pivots += [side_start, centres[k]]
            sweeps += [0.0, np.pi / 2]
        starts.append(centres[3] + c * out[0])
        ends.append(np.array([x, 0.0]))
        pivots.append(starts[-1])
        sweeps.append(0.0)
        arrays = [np.array(a, dtype=np.float64) for a in (starts, ends, pivots, sweeps)]
        keep = (arrays[3] > 0) | (np.linalg.norm(arrays[1] - arrays[0], axis=1) > 0)
        return _pieces_outline(*(a[keep] for a in arrays))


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

    def _outline(self) -> _Outline:
        return _polygon_outline(self.vertices())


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
        return _signed_area(self.vertices())

    def perimeter(self) -> float:
        v = self.vertices()
        return float(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1).sum())

    def _outline(self) -> _Outline:
        return _polygon_outline(self.vertices())


Profile = Circle | Ellipse | Rectangle | Polygon | Points
"""Any profile shape."""


@dataclass(frozen=True)
class Shape:
    """A named shape: its parameters (for validators and the JSON Schema) and its constructor."""

    name: str
    summary: str
    parameters: Mapping[str, ShapeParameter]
    make: Callable[[Mapping[str, Any]], Profile] = field(repr=False)


def _signed_area(vertices: FloatArray) -> float:
    x, y = vertices[:, 0], vertices[:, 1]
    return float(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _positive(params: Mapping[str, Any], name: str) -> float:
    value = params[name]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ProfileError(name, f"must be a finite number, got {value!r}")
    if value <= 0:
        raise ProfileError(name, f"must be > 0, got {value:g}")
    return float(value)


def _make_circle(params: Mapping[str, Any]) -> Circle:
    return Circle(_positive(params, "radius"))


def _make_ellipse(params: Mapping[str, Any]) -> Ellipse:
    return Ellipse(_positive(params, "width"), _positive(params, "height"))


def _make_rectangle(params: Mapping[str, Any]) -> Rectangle:
    width, height = _positive(params, "width"), _positive(params, "height")
    corner = params.get("corner", 0.0)
    if isinstance(corner, bool) or not isinstance(corner, (int, float)):
        raise ProfileError("corner", f"must be a number, got {corner!r}")
    if not 0 <= corner <= min(width, height) / 2:
        raise ProfileError(
            "corner",
            f"must be between 0 and half the smaller side ({min(width, height) / 2:g}), "
            f"got {corner:g}",
        )
    return Rectangle(width, height, float(corner))


def _make_polygon(params: Mapping[str, Any]) -> Polygon:
    sides = params["sides"]
    if isinstance(sides, bool) or not isinstance(sides, int) or sides < 3:
        raise ProfileError("sides", f"must be an integer ≥ 3, got {sides!r}")
    return Polygon(sides, _positive(params, "radius"))


def _make_points(params: Mapping[str, Any]) -> Points:
    raw = params["points"]
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise ProfileError("points", f"must be a list of [u, v] pairs, got {raw!r}")
    for k, point in enumerate(raw):
        if (
            not isinstance(point, Sequence)
            or isinstance(point, str)
            or len(point) != 2
            or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                for x in point
            )
        ):
            raise ProfileError(f"points[{k}]", f"must be a pair of finite numbers, got {point!r}")
    vertices = np.array(raw, dtype=np.float64).reshape(-1, 2)
    if len(vertices) > 3 and np.array_equal(vertices[0], vertices[-1]):
        vertices = vertices[:-1]  # an explicitly closed list
    if len(vertices) < 3:
        raise ProfileError("points", f"needs at least 3 distinct points, got {len(vertices)}")
    step = np.linalg.norm(np.roll(vertices, -1, axis=0) - vertices, axis=1)
    if np.any(step == 0):
        k = int(np.argmax(step == 0))
        raise ProfileError(
            f"points[{(k + 1) % len(vertices)}]", f"repeats points[{k}] {vertices[k].tolist()}"
        )
    crossing = _first_crossing(vertices)
    if crossing is not None:
        a, b = crossing
        raise ProfileError(
            "points",
            f"the polygon intersects itself: edge points[{a}]–points[{(a + 1) % len(vertices)}] "
            f"meets edge points[{b}]–points[{(b + 1) % len(vertices)}]",
        )
    area = _signed_area(vertices)
    scale = float(np.ptp(vertices, axis=0).max())
    if abs(area) <= 1e-12 * scale * scale:
        raise ProfileError("points", "the polygon has zero area")
    if area < 0:  # clockwise: reverse, keeping the first point first
        vertices = np.concatenate([vertices[:1], vertices[:0:-1]])
    return Points(tuple((float(x), float(y)) for x, y in vertices))


def _first_crossing(vertices: FloatArray, block: int = 1 << 21) -> tuple[int, int] | None:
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


_RADIUS = ShapeParameter("radius", exclusive_minimum=0.0, diameter="diameter")

SHAPES: dict[str, Shape] = {
    "circle": Shape("circle", "a circle", {"radius": _RADIUS}, _make_circle),
    "ellipse": Shape(
        "ellipse",
        "an ellipse, width along u",
        {
            "width": ShapeParameter("full extent along u", exclusive_minimum=0.0),
            "height": ShapeParameter("full extent along v", exclusive_minimum=0.0),
        },
        _make_ellipse,
    ),
    "rectangle": Shape(
        "rectangle",
        "a rectangle, width along u, optional rounded corners",
        {
            "width": ShapeParameter("full extent along u", exclusive_minimum=0.0),
            "height": ShapeParameter("full extent along v", exclusive_minimum=0.0),
            "corner": ShapeParameter(
                "corner radius, at most half the smaller side; 0 = sharp",
                required=False,
                default=0.0,
                minimum=0.0,
            ),
        },
        _make_rectangle,
    ),
    "polygon": Shape(
        "polygon",
        "a regular polygon with a vertex on u",
        {
            "sides": ShapeParameter("number of sides", kind="integer", minimum=3),
            "radius": ShapeParameter(
                "circumradius (centre to vertex)", exclusive_minimum=0.0, diameter="diameter"
            ),
        },
        _make_polygon,
    ),
    "points": Shape(
        "points",
        "a closed simple polygon through [u, v] points, either orientation",
        {"points": ShapeParameter("the polygon's vertices [[u, v], ...], ≥ 3", kind="points")},
        _make_points,
    ),
}
"""The profile shapes by name. Adding a shape touches only this table and its class."""


def make_profile(shape: str, params: Mapping[str, Any]) -> Profile:
    """Validate ``params`` for ``shape`` and build the profile.

    Parameters
    ----------
    shape : str
        A key of :data:`SHAPES`.
    params : mapping
        The shape's parameters (``diameter`` spellings already turned into ``radius``); missing
        optional ones take their defaults.

    Raises
    ------
    ProfileError
        ``field`` ``"shape"`` for an unknown shape, else the offending parameter's path.
    """
    if shape not in SHAPES:
        raise ProfileError("shape", f"must be one of {', '.join(SHAPES)}, got {shape!r}")
    entry = SHAPES[shape]
    unknown = sorted(set(params) - set(entry.parameters))
    if unknown:
        raise ProfileError(unknown[0], f"is not a parameter of a {shape}")
    for name, parameter in entry.parameters.items():
        if parameter.required and params.get(name) is None:
            raise ProfileError(name, f"is required for a {shape}")
    filled = {
        name: params[name] if params.get(name) is not None else parameter.default
        for name, parameter in entry.parameters.items()
    }
    return entry.make(filled)


# --- sampling ----------------------------------------------------------------------------------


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
def _outline_of(profile: Profile) -> _Outline:
    """The profile's outline, built once per profile value."""
    return profile._outline()


def corner_count(profile: Profile) -> int:
    """The number of sharp corners, each of which gets a vertex exactly.

    0 for a circle, an ellipse and a rounded rectangle; 4 for a sharp rectangle; ``sides`` for a
    polygon; the number of points for ``points``.
    """
    if isinstance(profile, Points):
        return len(profile.points)
    return int(np.count_nonzero(np.abs(_outline_of(profile).pinned_turn) > 1e-12))


def _pins(outline: _Outline, count: int) -> tuple[FloatArray, FloatArray]:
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
    outline = _outline_of(profile)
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


def _placement(outline: _Outline, count: int) -> tuple[FloatArray, FloatArray]:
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
    outline = _outline_of(profile)
    measure, step = _placement(outline, count)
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
    outline = _outline_of(profile)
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


# --- chord error and resolution by tolerance ---------------------------------------------------

CHORD_PROBES = 32
"""Points per interval at which :func:`chord_error` measures the curve's distance from the
polygon's edge (the largest sagitta of an arc interval is found to about 0.1 %)."""


def chord_error(profile: Profile, count: int) -> float:
    r"""The largest distance of the profile from the ``count``-vertex polygon :func:`sample` gives.

    Measured: :data:`CHORD_PROBES` points of the exact curve inside every interval, each one's
    distance to that interval's chord. A circle's is :math:`r(1 - \cos(\pi/N))`.
    """
    if isinstance(profile, Circle):
        return profile.radius * (1.0 - math.cos(math.pi / count))
    check_segments(profile, count)
    outline = _outline_of(profile)
    measure, _ = _placement(outline, count)
    end = np.append(measure[1:], outline.total)
    fraction = (np.arange(CHORD_PROBES) + 0.5) / CHORD_PROBES
    probes = measure[:, None] + (end - measure)[:, None] * fraction[None, :]
    curve = outline.evaluate(probes.ravel())[0].reshape(count, CHORD_PROBES, 2)
    a = outline.evaluate(measure)[0]
    b = np.roll(a, -1, axis=0)
    return float(_segment_distance(curve, a[:, None, :], b[:, None, :]).max())


def _segment_distance(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance of ``points`` from the segments ``a``–``b`` (broadcast, last axis 2)."""
    edge = b - a
    length2 = np.maximum(np.sum(edge * edge, axis=-1), 1e-300)
    t = np.clip(np.sum((points - a) * edge, axis=-1) / length2, 0.0, 1.0)
    return np.linalg.norm(points - a - t[..., None] * edge, axis=-1)


def segments_for_tolerance(profile: Profile, tolerance: float) -> int:
    r"""The fewest ring vertices whose polygon is within ``tolerance`` of the profile.

    Each curved stretch of curvature radius :math:`\rho` and turning :math:`\theta` needs
    :math:`q = \lceil \theta / (2\arccos(1 - \mathrm{tol}/\rho)) \rceil` intervals (equal chords of
    sagitta :math:`\mathrm{tol}`); flat stretches need only their corners. A circle's count is
    that formula, :math:`\lceil \pi / \arccos(1 - \mathrm{tol}/r) \rceil` (at least 3). For other
    shapes the placement rule spreads vertices by length and turning, so the starting estimate
    is the count giving every curved stretch its :math:`q` at that rule's spacing,
    :math:`\max_s q_s\,\mu_{\text{total}} / \mu_s`; it is raised until the measured
    :func:`chord_error` is within ``tolerance`` and then lowered by bisection to the least count
    that still is.

    Parameters
    ----------
    profile : Profile
    tolerance : float
        > 0, in the profile's units.

    Returns
    -------
    int
        At least :func:`minimum_segments`.
    """
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise ProfileError("tolerance", f"must be > 0, got {tolerance!r}")
    base = minimum_segments(profile)
    if isinstance(profile, Circle):
        cosine = 1.0 - tolerance / profile.radius
        if cosine <= -1.0:
            return base
        return max(base, math.ceil(math.pi / math.acos(cosine) - 1e-9))
    outline = _outline_of(profile)
    if len(outline.curved) == 0:
        return base
    share, turning, radius = outline.curved.T
    half_angle = np.arccos(np.clip(1.0 - tolerance / radius, -1.0, 1.0))
    needed = np.ceil(turning / (2.0 * half_angle) - 1e-9)
    high = max(base, math.ceil(float(np.max(needed * outline.total / share))))
    while (error := chord_error(profile, high)) > tolerance:  # a few passes: error ∝ 1/N²
        high = max(high + 1, math.ceil(high * math.sqrt(error / tolerance)))
    # the equal-chord count of all curved stretches together bounds the count from below
    low = min(max(base, math.floor(float(np.sum(turning / (2.0 * half_angle))))) - 1, high - 1)
    while high - low > 1:  # bisection on the measured error
        middle = (low + high) // 2
        if chord_error(profile, middle) <= tolerance:
            high = middle
        else:
            low = middle
    return high


# --- inward offset (the inner profile of a hollow wall) ---------------------------------------


def offset(profile: Profile, wall: float) -> Profile:
    r"""The profile moved inward by ``wall`` along its normals (the inner profile of a wall).

    ``circle``: :math:`r - w`. ``rectangle``: :math:`w - 2\,\text{wall}`,
    :math:`h - 2\,\text{wall}`, corner :math:`\max(c - \text{wall}, 0)` (a corner arc smaller than
    the wall becomes a sharp mitre). ``polygon``: circumradius :math:`R - \text{wall}/\cos(\pi/n)`
    (the apothem shrinks by the wall). ``ellipse``: the exact parallel curve
    :math:`p(\tau) - \text{wall}\,n(\tau)` (not an ellipse), its swallowtails cut off at two
    corners when the wall exceeds the smallest curvature radius (see :class:`Ellipse`): the
    points at distance :math:`\ge` ``wall`` from the outside. ``points``: every edge moved
    inward by ``wall``, joined with mitres, vertex :math:`k` at

    .. math:: q_k = p_k - \text{wall}\,\frac{n_{k-1} + n_k}{1 + n_{k-1} \cdot n_k}

    for the outward unit normals :math:`n` of the edges before and after it — so vertex 0 (the
    seam) and every given point keep their index, except that an edge between two convex corners
    which the wall uses up is dropped and its neighbours meet (convex corners are then exactly
    the points at distance :math:`\ge` ``wall``; a reflex corner's mitre lies a little farther
    in than the rounded set). The seam stays on the same ray for the centred shapes; for
    ``points``, vertex 0 is the offset of the first point (or of the corner it merged into).

    Raises
    ------
    ProfileError
        Field ``"wall"`` if ``wall`` is not > 0, or the offset vanishes (a side, the radius, the
        apothem or the ellipse's smaller semi-axis used up) or splits / turns inside out (an
        edge reverses, or the offset polygon intersects itself).
    """
    if not (isinstance(wall, (int, float)) and math.isfinite(wall) and wall > 0):
        raise ProfileError("wall", f"must be > 0, got {wall!r}")

    def vanishes(what: str, size: float) -> ProfileError:
        return ProfileError(
            "wall", f"{wall:g} leaves no inside: the {profile.shape}'s {what} is {size:g}"
        )

    if isinstance(profile, Circle):
        if wall >= profile.radius:
            raise vanishes("radius", profile.radius)
        return Circle(profile.radius - wall)
    if isinstance(profile, Rectangle):
        if 2 * wall >= min(profile.width, profile.height):
            raise vanishes("smaller side", min(profile.width, profile.height))
        return Rectangle(
            profile.width - 2 * wall, profile.height - 2 * wall, max(profile.corner - wall, 0.0)
        )
    if isinstance(profile, Polygon):
        apothem = profile.radius * math.cos(math.pi / profile.sides)
        if wall >= apothem:
            raise vanishes("apothem (centre to side)", apothem)
        return Polygon(profile.sides, profile.radius - wall / math.cos(math.pi / profile.sides))
    if isinstance(profile, Ellipse):
        smallest = min(profile.width, profile.height) / 2.0 - profile.inset
        if wall >= smallest:
            raise vanishes("smaller semi-axis", smallest)
        return Ellipse(profile.width, profile.height, profile.inset + wall)
    return _offset_points(profile, wall)


def _mitres(p: FloatArray, wall: float) -> tuple[FloatArray, FloatArray]:
    """Mitred offset vertices of polygon ``p`` by ``wall``, and each edge's signed length along
    its own direction after the offset (``(n, 2)``, ``(n,)``; edge ``k`` starts at vertex
    ``k``)."""
    edge = np.roll(p, -1, axis=0) - p
    length = np.linalg.norm(edge, axis=1)
    normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / length[:, None]
    before = np.roll(normal, 1, axis=0)
    q = p - wall * (before + normal) / (1.0 + np.sum(before * normal, axis=1))[:, None]
    moved = np.roll(q, -1, axis=0) - q
    return q, np.sum(moved * edge, axis=1) / length


def _offset_points(profile: Points, wall: float) -> Points:
    """Mitred inward offset of a ``points`` polygon (see :func:`offset`).

    An edge between two convex corners that the wall uses up is dropped and its neighbours
    meet (the edge event of the straight skeleton): its two vertices are replaced by the point
    where the neighbours' lines cross, whose offset is the inner polygon's corner. One event is
    taken at a time, the edge used up at the smallest wall first (a loop over the dropped
    edges, at most a few). An edge used up next to a reflex corner, or an offset that crosses
    itself, is a split; nothing left (three edges, or parallel neighbours) vanishes.
    """
    p = profile.vertices()
    names = np.arange(len(p))  # the given point each vertex came from, for messages
    while True:
        q, remaining = _mitres(p, wall)
        if (remaining > 0).all():
            break
        edge = np.roll(p, -1, axis=0) - p
        length = np.linalg.norm(edge, axis=1)
        rate = length - _mitres(p, 1.0)[1]  # how fast each edge shortens per unit wall
        used_up = np.where(remaining <= 0, length / np.maximum(rate, 1e-300), np.inf)
        k = int(np.argmin(used_up))
        n = len(p)
        prior = np.roll(edge, 1, axis=0)
        convex = prior[:, 0] * edge[:, 1] - prior[:, 1] * edge[:, 0] >= 0  # turns left
        a, b = names[k], names[(k + 1) % n]
        if n == 3 or not (convex[k] and convex[(k + 1) % n]):
            raise ProfileError(
                "wall",
                f"{wall:g} is too thick for the points profile: the inward offset of edge "
                f"points[{a}]–points[{b}] vanishes",
            )
        before, after = edge[k - 1], edge[(k + 1) % n]
        cross = before[0] * after[1] - before[1] * after[0]
        gap = p[(k + 1) % n] - p[k - 1]
        reach = (gap[0] * after[1] - gap[1] * after[0]) / cross if cross > 0 else np.inf
        meet = p[k - 1] + before * min(reach, 1e300)
        outward = np.array([edge[k, 1], -edge[k, 0]])
        if cross <= 1e-12 * float(length.max()) ** 2 or np.dot(meet - p[k], outward) < 0:
            # the neighbours are parallel or part behind the edge: nothing left between them
            raise ProfileError(
                "wall", f"{wall:g} leaves no inside: the points profile is thinner than that"
            )
        keep = np.ones(n, dtype=bool)
        keep[(k + 1) % n] = False
        p = p.copy()
        p[k] = meet
        if (k + 1) % n == 0:  # the seam's vertex merged: the meeting point comes first
            p, names = np.roll(p[keep], 1, axis=0), np.roll(names[keep], 1)
        else:
            p, names = p[keep], names[keep]
    crossing = _first_crossing(q)
    if crossing is not None or _signed_area(q) <= 0:
        raise ProfileError(
            "wall", f"{wall:g} is too thick for the points profile: its inward offset splits"
        )
    return Points(tuple((float(x), float(y)) for x, y in q))
