r"""The rolling-ball fillet between two tubes of circular section.

A ball of radius :math:`R` touching two tubes :math:`A` and :math:`B` has its centre :math:`c` on
both tubes offset outward by :math:`R`: at distance :math:`r_A + R` from :math:`A`'s axis and
:math:`r_B + R` from :math:`B`'s. The centres form the *ball-centre curve* :math:`\Gamma`, the
intersection of the two offset surfaces. Each tube is described by its rings (an
:class:`Axis`): the centre curve is the polyline of the ring centres, the radius interpolated
linearly along it.

:math:`\Gamma` is found column by column round :math:`B`: column :math:`j` is the line of
ring vertex :math:`j` along :math:`B`, pushed out by :math:`R`,

.. math:: c_j(s) = C(s) + (r(s) + R)\,u_j(s),

(:math:`C, r, u_j` interpolated between rings), and its ball centres are the roots of
:math:`g_j(s) = \operatorname{dist}_A(c_j(s)) - R`, with :math:`\operatorname{dist}_A` the
distance from :math:`A`'s surface (:func:`surface_distance`): bracketed between rings by a
sign change, refined by bisection and a last secant step. The :math:`\ell`-th root of every
column is loop :math:`\ell` of the crease (one round a tee's branch, two round a cross's
thinner run).

At each ball centre the contact points are its projections on the tubes,
:math:`P_A = c - R\,n_A` and :math:`P_B = c - R\,n_B`, with :math:`n_A` the unit vector from
:math:`A`'s axis to :math:`c` and :math:`n_B = u_j`. Both lie on the ball's great circle
perpendicular to :math:`\Gamma` (:math:`\Gamma' \perp n_A, n_B`), which is where the ball
touches the envelope; the fillet's cross-section is its shorter arc, of angle
:math:`\gamma = \angle(n_A, n_B)`. That arc is made as **one biased hermite**
(:func:`fillet_slices`): from :math:`P_A` to :math:`P_B`, its tangents along the surfaces,

.. math:: t_A = \widehat{n_B - (n_A\cdot n_B)\,n_A}, \qquad
          t_B = \widehat{n_A - (n_A\cdot n_B)\,n_B}

(each pointing away from the crease), :math:`m_0 = -\beta\,t_A`, :math:`m_1 = \beta\,t_B`, with
the ``arc`` bias of :mod:`.bias`, :math:`\beta = d\,2\tan(\gamma/4)/\sin(\gamma/2) =
4R\tan(\gamma/4)`: the standard cubic approximation of a circular arc, whose largest radial
error is :math:`2.7\times10^{-4}R` at :math:`\gamma = 90°` and :math:`3.1\times10^{-3}R` at
:math:`135°`; the ``linear`` bias, :math:`\beta = d`, is off by :math:`4.3\times10^{-2}R` and
:math:`0.19R`, which is why ``arc`` is used (``tests/test_blends.py`` measures all four).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .hermite import hermite_points

BISECTIONS = 20
"""Bisection steps of each ball centre, then one secant step: the bracket (one ring interval,
a quarter of the ball's radius) shrinks by :math:`2^{-20}`, and the secant on a smooth
:math:`g` squares that relative error, below float64's resolution of any coordinate."""


@dataclass(frozen=True, eq=False)
class Axis:
    """A tube of circular rings.

    Attributes
    ----------
    centers : (k, 3) float
        Ring centres, in order along the tube.
    radii : (k,) float
    directions : (k, n, 3) float
        Unit vectors from each centre to the ring's vertices (column ``j`` is vertex ``j``).
    closed : bool
        A closed loop: the last ring is followed by the first.
    """

    centers: FloatArray
    radii: FloatArray
    directions: FloatArray
    closed: bool = False

    @property
    def lengths(self) -> FloatArray:
        """``(k,)`` arc length of each ring centre from the first."""
        steps = np.linalg.norm(np.diff(self.centers, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(steps)])


def axis_of_rings(rings: list[FloatArray], *, closed: bool = False) -> Axis:
    """An :class:`Axis` from rings ``(n, 3)`` of equally spaced vertices on circles: centre the
    vertices' mean, radius their mean distance from it."""
    points = np.stack(rings)
    centers = points.mean(axis=1)
    offsets = points - centers[:, None, :]
    distance = np.linalg.norm(offsets, axis=2)
    return Axis(centers, distance.mean(axis=1), offsets / distance[..., None], closed)


def _segments(axis: Axis) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    centers, radii = axis.centers, axis.radii
    if axis.closed:
        centers = np.vstack([centers, centers[:1]])
        radii = np.concatenate([radii, radii[:1]])
    return centers[:-1], centers[1:] - centers[:-1], radii[:-1], radii[1:] - radii[:-1]


def surface_distance(points: FloatArray, axis: Axis) -> tuple[FloatArray, FloatArray, FloatArray]:
    r"""Signed distance of points from a tube's surface, and where on its axis they are nearest.

    For each axis segment :math:`i` (from :math:`C_i` along :math:`D_i`), the foot
    :math:`f = \operatorname{clip}((p - C_i)\cdot D_i / |D_i|^2, 0, 1)` and the distance
    :math:`|p - C_i - f D_i| - (r_i + f\,\Delta r_i)`; the least over the segments.

    Parameters
    ----------
    points : (..., 3) float
    axis : Axis

    Returns
    -------
    distance : (...) float
        Positive outside the tube.
    foot : (..., 3) float
        The nearest point of the axis.
    place : (...) float
        Where the foot is, in rings from the first (segment index plus ``f``).
    """
    points = np.asarray(points, dtype=np.float64)
    flat = points.reshape(-1, 3)
    starts, steps, radii, slopes = _segments(axis)
    relative = flat[:, None, :] - starts[None]
    fraction = np.clip(
        np.einsum("nkc,kc->nk", relative, steps) / np.einsum("kc,kc->k", steps, steps), 0, 1
    )
    feet = starts[None] + fraction[..., None] * steps[None]
    distance = np.linalg.norm(flat[:, None, :] - feet, axis=2) - (radii + fraction * slopes)
    best = np.argmin(distance, axis=1)
    rows = np.arange(len(flat))
    shape = points.shape[:-1]
    return (
        distance[rows, best].reshape(shape),
        feet[rows, best].reshape(*shape, 3),
        (best + fraction[rows, best]).reshape(shape),
    )


@dataclass(frozen=True, eq=False)
class Crease:
    """The ball-centre curve of one crease loop and its contacts, one row per column of ``B``.

    Attributes
    ----------
    centers : (m, 3) float
        Ball centres :math:`c_j`, in the order of :math:`B`'s ring vertices (a closed loop).
    normal_a, normal_b : (m, 3) float
        Unit outward normals :math:`n_A, n_B` of the tubes at the contact points.
    place_a, place_b : (m,) float
        Where the contacts are along each axis, in rings from its first.
    radius : float
        The ball's radius :math:`R`.
    inward : (m,) int
        Which way along ``B`` (``-1`` or ``+1`` rings) leads into ``A``.
    """

    centers: FloatArray
    normal_a: FloatArray
    normal_b: FloatArray
    place_a: FloatArray
    place_b: FloatArray
    radius: float
    inward: IntArray

    @property
    def contact_a(self) -> FloatArray:
        """``(m, 3)`` :math:`P_A = c - R n_A`."""
        return self.centers - self.radius * self.normal_a

    @property
    def contact_b(self) -> FloatArray:
        """``(m, 3)`` :math:`P_B = c - R n_B`."""
        return self.centers - self.radius * self.normal_b

    @property
    def angle(self) -> FloatArray:
        r"""``(m,)`` :math:`\gamma = \angle(n_A, n_B)`, the arc's angle (radians)."""
        cross = np.linalg.norm(np.cross(self.normal_a, self.normal_b), axis=1)
        return np.arctan2(cross, np.einsum("mc,mc->m", self.normal_a, self.normal_b))

    def taken(self, columns: IntArray) -> Crease:
        """The crease at ``columns`` only (indices, in order): a piece of the loop."""
        return Crease(
            self.centers[columns],
            self.normal_a[columns],
            self.normal_b[columns],
            self.place_a[columns],
            self.place_b[columns],
            self.radius,
            self.inward[columns],
        )


def loop_pieces(sharp: BoolArray, joined: BoolArray) -> list[IntArray]:
    """The pieces of a closed loop of columns: maximal runs of ``sharp`` ``(m,)`` columns, a
    column and the next (cyclically) in one run only where ``joined`` ``(m,)`` says so; each
    the indices of one run, in order round the loop (a run may wrap past the last column);
    ``[]`` when no column is ``sharp``."""
    link = sharp & np.roll(sharp, -1) & joined  # column j runs on into j + 1
    if not sharp.any():
        return []
    if link.all():
        return [np.arange(len(sharp))]
    start = (int(np.flatnonzero(~link)[-1]) + 1) % len(sharp)  # a run starts after a break
    order = (start + np.arange(len(sharp))) % len(sharp)
    runs = np.split(order, np.flatnonzero(~link[order][:-1]) + 1)
    return [run for run in runs if sharp[run[0]]]


def fine_axis(b: Axis, radius: float) -> Axis:
    """``b`` refined (:func:`refined`) to rings a quarter of the ball's radius apart (at most a
    quarter of the tube's radius, at least a fortieth)."""
    thinnest = float(b.radii.min())
    return refined(b, 0.25 * min(max(radius, 0.1 * thinnest), thinnest))


def inner_points(a: Axis, b: Axis, crease: Crease, depth: float) -> FloatArray | None:
    r"""``(m, 3)`` points deep inside both tubes, one per column: on column :math:`j`'s line
    half way out from ``b``'s axis, :math:`C(s) + \tfrac12 r(s)\,u_j(s)`, at the ring nearest
    the crease on the inward side that lies at least ``depth`` inside ``a``; ``None`` when a
    column has none."""
    points = b.centers[:, None] + 0.5 * b.radii[:, None, None] * b.directions
    deep = surface_distance(points, a)[0] < -depth  # (k, m)
    rings = np.arange(len(b.centers))[:, None]
    ahead = (rings - crease.place_b[None]) * crease.inward[None]
    score = np.where(deep & (ahead >= 0), ahead, np.inf)
    best = np.argmin(score, axis=0)
    columns = np.arange(points.shape[1])
    if not np.isfinite(score[best, columns]).all():
        return None
    return points[best, columns]


def _turn(vectors: FloatArray) -> FloatArray:
    """``(m,)`` angle between each unit vector of ``(m, 3)`` and the next (cyclically)."""
    after = np.roll(vectors, -1, axis=0)
    cross = np.linalg.norm(np.cross(vectors, after), axis=1)
    return np.arctan2(cross, np.einsum("mc,mc->m", vectors, after))


def column_places(loops: list[Crease], turn: float, least: IntArray | None = None) -> FloatArray:
    r"""Columns round ``B`` (in ring vertices, fractional) so that neither tube's normal turns by
    more than ``turn`` between neighbours on any loop: interval :math:`j` of the loops' own
    columns is cut into :math:`\lceil \max(\Delta n_A, \Delta n_B) / \text{turn} \rceil`,
    and into at least ``least[j]`` (``(m,)``, optional: where two tubes touch, the crease
    angle falls to 0 inside one interval, as :math:`\sqrt2\,|\varphi - \varphi_0|` round an
    equal tee's branch).

    Returns
    -------
    (m',) float
        Increasing, in :math:`[0, m)`.
    """
    turns = np.max([np.maximum(_turn(c.normal_a), _turn(c.normal_b)) for c in loops], axis=0)
    pieces = np.maximum(1, np.ceil(turns / turn).astype(np.int64))
    if least is not None:
        pieces = np.maximum(pieces, least)
    start = np.repeat(np.arange(len(pieces)), pieces)
    return start + np.concatenate([np.arange(p) / p for p in pieces.tolist()])


def with_columns(axis: Axis, places: FloatArray) -> Axis:
    """``axis`` with its ring directions at fractional vertex ``places`` (linear between
    neighbouring vertices, normalised): the same circles, other columns."""
    low = np.floor(places).astype(np.int64)
    high = (low + 1) % axis.directions.shape[1]
    f = (places - low)[None, :, None]
    directions = axis.directions[:, low] * (1 - f) + axis.directions[:, high] * f
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    return Axis(axis.centers, axis.radii, directions, axis.closed)


def refined(axis: Axis, step: float) -> Axis:
    """``axis`` with rings interpolated between its own, at most ``step`` apart (centres and
    radii linearly, directions linearly then normalised): the same polyline, finer brackets."""
    centers = axis.centers if not axis.closed else np.vstack([axis.centers, axis.centers[:1]])
    lengths = np.linalg.norm(np.diff(centers, axis=0), axis=1)
    pieces = np.maximum(1, np.ceil(lengths / step).astype(np.int64))
    ring = np.repeat(np.arange(len(pieces)), pieces)
    fraction = np.concatenate([np.arange(p) / p for p in pieces.tolist()])
    if not axis.closed:
        ring, fraction = np.append(ring, len(pieces) - 1), np.append(fraction, 1.0)
    after = (ring + 1) % len(axis.centers)
    f = fraction[:, None]
    directions = axis.directions[ring] * (1 - f[..., None]) + axis.directions[after] * f[..., None]
    return Axis(
        axis.centers[ring] * (1 - f) + axis.centers[after] * f,
        axis.radii[ring] * (1 - fraction) + axis.radii[after] * fraction,
        directions / np.linalg.norm(directions, axis=2, keepdims=True),
        axis.closed,
    )


def _crossings(a: Axis, b: Axis, radius: float) -> tuple[FloatArray, BoolArray]:
    """:math:`g_j` at ``b``'s rings ``(k (+ 1 closed), m)`` and where it changes sign between
    them ``(intervals, m)``."""
    points = b.centers[:, None] + (b.radii[:, None, None] + radius) * b.directions
    if b.closed:
        points = np.concatenate([points, points[:1]])
    g = surface_distance(points, a)[0] - radius
    return g, (g[:-1] < 0) != (g[1:] < 0)


def usual_columns(a: Axis, b: Axis, radius: float) -> BoolArray:
    """``(m,)`` which columns of ``b`` cross the crease as often as most columns do (where two
    tubes of one radius touch, a column may only graze it, or cross it twice where a bore
    lengthened past its part's end pokes out)."""
    counts = _crossings(a, b, radius)[1].sum(axis=0)
    values, seen = np.unique(counts, return_counts=True)
    return counts == values[np.argmax(seen)]


def crease_loops(a: Axis, b: Axis, radius: float) -> list[Crease] | str:
    """The crease loops where tube ``b`` leaves tube ``a``, for a ball of ``radius`` (``b``
    with rings close enough to bracket every crossing: :func:`fine_axis`).

    Returns
    -------
    list of Crease, or str
        The loops, ordered along ``b`` (none when the tubes do not meet), or why the ball cannot
        roll: a column of ``b`` that crosses ``a``'s offset surface a different number of times
        than the others (one that stays inside it all along: ``b`` ends before the ball).
    """
    g, crossing = _crossings(a, b, radius)
    counts = crossing.sum(axis=0)
    if counts.max() == 0:
        return []
    if counts.min() != counts.max():
        if ((counts == 0) & (g < 0).all(axis=0)).any():
            return "the blend would reach the end of a part"
        return (
            "the crease is not one closed loop round the thinner part: "
            "equal radii or tangent tubes"
        )
    loops_count, columns = int(counts[0]), len(counts)
    cumulative = np.cumsum(crossing, axis=0)
    ring = np.concatenate([np.argmax(cumulative > ell, axis=0) for ell in range(loops_count)])
    column = np.tile(np.arange(columns), loops_count)
    low, high = np.zeros(len(ring)), np.ones(len(ring))
    g_low, g_high = g[ring, column], g[ring + 1, column]
    for _ in range(BISECTIONS):
        middle = 0.5 * (low + high)
        value = surface_distance(_diagonal(b, ring, column, middle, radius)[0], a)[0] - radius
        lower = (value < 0) == (g_low < 0)
        low, g_low = np.where(lower, middle, low), np.where(lower, value, g_low)
        high, g_high = np.where(lower, high, middle), np.where(lower, g_high, value)
    fraction = low - g_low * (high - low) / np.where(g_high != g_low, g_high - g_low, 1.0)
    center, u = _diagonal(b, ring, column, np.clip(fraction, low, high), radius)
    _, foot, place_a = surface_distance(center, a)
    away = center - foot
    normal_a = away / np.linalg.norm(away, axis=1, keepdims=True)
    inward = np.where(g[ring, column] < 0, -1, 1)
    place_b = ring + fraction
    loops = []
    for ell in range(loops_count):
        mine = slice(ell * columns, (ell + 1) * columns)
        loops.append(
            Crease(
                center[mine],
                normal_a[mine],
                u[mine],
                place_a[mine],
                place_b[mine],
                radius,
                inward[mine],
            )
        )
    return loops


def _diagonal(
    b: Axis, ring: IntArray, column: IntArray, fraction: FloatArray, radius: float
) -> tuple[FloatArray, FloatArray]:
    """Points :math:`C + (r + R) u` of ``column`` at ``ring + fraction`` along ``b``:
    ``(p,)`` each → ``(p, 3)`` points and their ``u``."""
    after = (ring + 1) % len(b.centers)
    f = fraction[:, None]
    center = b.centers[ring] * (1 - f) + b.centers[after] * f
    r = b.radii[ring] * (1 - fraction) + b.radii[after] * fraction
    u = b.directions[ring, column] * (1 - f) + b.directions[after, column] * f
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return center + (r + radius)[:, None] * u, u


def surface_tangents(crease: Crease) -> tuple[FloatArray, FloatArray]:
    r"""``(m, 3)`` unit :math:`t_A, t_B`: along each surface, in the plane of the normals, away
    from the crease (module docstring)."""
    a, b = crease.normal_a, crease.normal_b
    cosine = np.einsum("mc,mc->m", a, b)[:, None]
    t_a, t_b = b - cosine * a, a - cosine * b
    return (
        t_a / np.linalg.norm(t_a, axis=1, keepdims=True),
        t_b / np.linalg.norm(t_b, axis=1, keepdims=True),
    )


def fillet_slices(crease: Crease, rows: int) -> FloatArray:
    r"""The fillet's hermite slices, ``rows + 1`` points each from :math:`P_A` to :math:`P_B`.

    :math:`m_0 = -\beta t_A`, :math:`m_1 = \beta t_B`, :math:`\beta` the ``arc`` bias of the
    chord :math:`|P_B - P_A|` and the angle :math:`\gamma` between the travel directions
    :math:`-t_A` and :math:`t_B` (which is :math:`\angle(n_A, n_B)`).

    Returns
    -------
    (m, rows + 1, 3) float
    """
    t_a, t_b = surface_tangents(crease)
    p0, p1 = crease.contact_a, crease.contact_b
    chord = np.linalg.norm(p1 - p0, axis=1)
    bias = arc_biases(chord, crease.angle)[:, None]
    points = hermite_points(p0, -t_a * bias, p1, t_b * bias, np.linspace(0.0, 1.0, rows + 1))
    return points.transpose(1, 0, 2)


def arc_biases(chord: FloatArray, angle: FloatArray) -> FloatArray:
    r""":func:`~.bias.arc_bias` slice by slice, :math:`\beta_k = d_k\,2\tan(\gamma_k/4) /
    \sin(\gamma_k/2)` (:math:`d_k` as :math:`\gamma_k \to 0`). ``(m,)`` each → ``(m,)``."""
    angle = np.asarray(angle, dtype=np.float64)
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    return np.asarray(chord) * np.where(small, 1.0, 2.0 * np.tan(safe / 4.0) / np.sin(safe / 2.0))
