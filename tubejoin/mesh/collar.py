r"""Collars: the closed solid round one crease loop that carries a rolling-ball fillet.

The crease loops and their fillet slices come from :mod:`tubejoin.geometry.fillet` (one biased
hermite per column of the thinner tube, ``B``; the columns half way between ``B``'s vertex
lines, so that no contact point lies on an edge of ``B``'s mesh, which the boolean would meet
edge on). Each loop becomes a closed *collar* solid, a torus: its cross-section is the fillet
slice :math:`P_A \to P_B`, then

- a *skirt* on each side: :math:`S = P + e\,t - d\,n`, one ring step :math:`e = 2\pi r/N`
  further along the surface and :math:`d = 2\delta + e^2/(2r)` inside it, with
  :math:`\delta = r(1 - \cos(\pi/N))` the tube's chordal error, so that the skirt's far edge is
  inside the tube's faceted mesh while its near edge is the contact point;
- the closure, inside the tubes: :math:`C_B = P_B - h\,n_B`, then :math:`C_Q` inside both
  (:func:`~tubejoin.geometry.fillet.inner_points`: half way out from ``B``'s axis, at the ring
  nearest the crease that is at least :math:`h` inside ``A``), then :math:`C_A = P_A - h\,n_A`,
  with :math:`h = 0.3\min(r_A, r_B)`.

Where the tubes touch (an equal tee: the branch's first ring meets the main tube at two points,
where both share a tangent plane) the crease angle falls to 0 and the fillet with it:
the columns there (which only graze the crease) are left out, the crease is cut into two
pieces where its angle falls below :data:`FLAT` ring steps, each piece's collar is closed at
its ends by fans, and its end sections are sunk under both tubes' facets
(:func:`_sunk_slices`), so the fillet dives under the surface over its last column.
:func:`pair_collars` gives one pair's collars, or why the ball cannot roll there
(:func:`collar_problem`, :func:`collars_apart`). Everything here works on the tubes'
:class:`~tubejoin.geometry.fillet.Axis`; a fitting's parts, radii and tolerances are
:mod:`.blend`'s.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..geometry.arcs import chord_step
from ..geometry.fillet import (
    Axis,
    Crease,
    column_places,
    crease_loops,
    fillet_slices,
    fine_axis,
    inner_points,
    loop_pieces,
    surface_distance,
    surface_tangents,
    usual_columns,
    with_columns,
)
from ..typed import FloatArray, IntArray

DEPTH = 0.3
"""The closure's depth :math:`h` inside the tubes, in units of the thinner tube's radius."""

TANGENT_ANGLE = np.radians(2.0)
r"""Tubes meeting at less than this (:math:`\gamma`, or :math:`\pi - \gamma`) are too nearly
tangent for a ball to roll between them."""

COLUMN_TURN = 0.8
"""Most the tubes' normals may turn between neighbouring columns of a fillet, in ring angular
steps: columns are added round ``B`` where the crease turns faster
(:func:`~tubejoin.geometry.fillet.column_places`)."""

FLAT = 0.25
r"""Where two tubes touch (an equal tee's sides), the fillet stops where the crease angle falls
below this many ring angular steps :math:`\Delta`: the crease left there, at most
:math:`\Delta/2` between the surfaces and :math:`\Delta/2` more between their facets, is
within the mesh's own turn between rings (:math:`\Delta`) and the blend's
:math:`2\Delta`."""

TOUCH_COLUMNS = 8
"""Where two tubes touch, each ring interval round the touching point is cut into this many
columns, so that the fillet's pieces end within :data:`FLAT` of it."""

TOUCHING = 4.0
"""Columns that cross a crease more or fewer times than the others are left out where the crease
angle beside them is below this many ring steps (:func:`_touch_at_gaps`): there the tubes
touch."""

BURIED = 1e-6
"""A part's end ring within this (relative to its radius) outside the other tube counts as
buried in it (:func:`_ends_problem`): an equal tee's branch, starting on the main tube's axis,
touches the main tube's surface at two points of its first ring."""


@dataclass(frozen=True, eq=False)
class Collar:
    """One crease loop's collar solid.

    Attributes
    ----------
    names : (str, str)
        The parts ``A`` and ``B`` (the ball is rolled round ``B``).
    crease : Crease
    slices : (m, q + 1, 3) float
        The fillet's hermite slices, :math:`P_A` to :math:`P_B`.
    polygons : (m, q + 6, 3) float
        Each column's closed cross-section: the slice, :math:`S_B, C_B, C_Q, C_A, S_A`.
    closed : bool
        The collar goes all round the crease (a torus); else it is one piece of it, between
        two flat stretches (:func:`~tubejoin.geometry.fillet.loop_pieces`), its two end sections
        closed by fans from :math:`C_Q`.
    loop : int
        Which crease loop of the pair it lies on (the pieces of one loop meet only where the
        tubes touch, and are not kept apart by :func:`collars_apart`).
    """

    names: tuple[str, str]
    crease: Crease
    slices: FloatArray
    polygons: FloatArray
    closed: bool = True
    loop: int = 0

    @cached_property
    def _closed(self) -> tuple[FloatArray, IntArray, float]:
        """The solid's vertices, outward faces and enclosed volume, by the divergence theorem
        :math:`\tfrac16 \\sum_f a_f \\cdot (b_f \times c_f)` (whose sign picks the winding)."""
        columns, count = self.polygons.shape[:2]
        vertices = self.polygons.reshape(-1, 3)
        bands = columns if self.closed else columns - 1
        j, i = np.meshgrid(np.arange(bands), np.arange(count), indexing="ij")
        a = j * count + i
        b = ((j + 1) % columns) * count + i
        c = ((j + 1) % columns) * count + (i + 1) % count
        d = j * count + (i + 1) % count
        faces = np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)]).reshape(-1, 3)
        if not self.closed:
            hub = count - 3  # C_Q
            rim = (hub + 1 + np.arange(count - 1)) % count  # C_A, S_A, the slice, S_B, C_B
            first = np.stack([np.full(count - 2, hub), rim[:-1], rim[1:]], axis=1)
            last = (columns - 1) * count + first[:, [0, 2, 1]]
            faces = np.concatenate([faces, first, last])
        corners = vertices[faces]
        signed = float(
            np.einsum("mc,mc->", corners[:, 0], np.cross(corners[:, 1], corners[:, 2])) / 6.0
        )
        return vertices, faces if signed > 0 else faces[:, ::-1], abs(signed)

    def mesh(self) -> tuple[FloatArray, IntArray]:
        """Vertices ``(m (q + 6), 3)`` and outward faces of the closed torus."""
        vertices, faces, _ = self._closed
        return vertices, faces

    @property
    def volume(self) -> float:
        """The volume the collar encloses."""
        return self._closed[2]


def _sagitta(axis: Axis) -> float:
    r"""A tube's chordal error :math:`\delta = r (1 - \cos(\pi/N))`: its facets lie within
    it of its circles."""
    return float(axis.radii.mean()) * (1 - np.cos(np.pi / axis.directions.shape[1]))


def _chordal(axis: Axis) -> tuple[float, float, float]:
    """Radius :math:`r`, skirt length :math:`e` and depth :math:`d` of a tube."""
    radius = float(axis.radii.mean())
    count = axis.directions.shape[1]
    sagitta = radius * (1 - np.cos(np.pi / count))
    step = 2 * np.pi * radius / count
    return radius, step, 2 * sagitta + step**2 / (2 * radius)


def fillet_steps(
    angle_step: float, radius: float, reach: float, tolerance: float | None
) -> tuple[float, float]:
    r"""The largest angle between neighbouring rows of a fillet slice (along the ball's arc)
    and between neighbouring columns (round the crease).

    Without a tolerance both follow the tubes' rings: the ring angular step
    :math:`\Delta = 2\pi/N` between rows, :data:`COLUMN_TURN` of it between columns. With a
    tolerance :math:`\varepsilon` each direction also keeps its chords within
    :math:`\varepsilon/2` (the two add inside a quad, as for the tubes,
    :mod:`~.resolution`): rows :func:`~tubejoin.geometry.arcs.chord_step` of the ball's radius
    :math:`R`, columns of
    ``reach``, the farthest the fillet gets from the thinner tube's axis (:func:`fillet_reach`).
    """
    rows, columns = angle_step, COLUMN_TURN * angle_step
    if tolerance is not None:
        rows = min(rows, float(chord_step(radius, tolerance / 2)))
        columns = min(columns, float(chord_step(reach, tolerance / 2)))
    return rows, columns


def fillet_reach(thinner: float, radius: float, angles: FloatArray) -> float:
    r"""The farthest a fillet gets from the thinner tube's axis,
    :math:`r_B + R\,\max(1, 1 - \cos\gamma_{\max})` (``angles``: the crease's angles
    :math:`\gamma`): the ball's centre is :math:`r_B + R` from it, and past a right angle the
    contact on ``A`` lies farther out (the 45° wye's acute side, :math:`\gamma = 135°`:
    :math:`8 + 3 \cdot 1.71 = 13.1`, as measured on its mesh)."""
    return thinner + radius * max(1.0, 1.0 - float(np.cos(np.max(angles))))


def _collars(
    a: Axis, b: Axis, radius: float, names: tuple[str, str], tolerance: float | None = None
) -> list[Collar] | str:
    r_a, e_a, d_a = _chordal(a)
    r_b, e_b, d_b = _chordal(b)
    depth = DEPTH * min(r_a, r_b)
    sagitta_a, sagitta_b = _sagitta(a), _sagitta(b)
    angle_step = 2 * np.pi / min(a.directions.shape[1], b.directions.shape[1])
    columns = b.directions.shape[1]
    b = with_columns(b, np.arange(columns) + 0.5)  # off B's own vertex lines
    flat = FLAT * angle_step
    kept = np.arange(columns)
    loops = crease_loops(a, b, radius)
    if isinstance(loops, str):  # columns cross unequally: the tubes may touch there
        kept = np.flatnonzero(usual_columns(a, b, radius))
        touched = crease_loops(a, with_columns(b, kept.astype(np.float64)), radius)
        if (
            isinstance(touched, str)
            or not touched
            or not _touch_at_gaps(touched, kept, columns, angle_step)
        ):
            return loops  # why the ball cannot roll
        loops = touched
    elif not loops:
        return loops
    reach = fillet_reach(r_b, radius, np.concatenate([crease.angle for crease in loops]))
    row_step, column_turn = fillet_steps(angle_step, radius, reach, tolerance)
    touching = len(kept) < columns or min(float(c.angle.min()) for c in loops) < angle_step
    spans = np.diff(np.append(kept, kept[0] + columns))  # > 1 across left-out columns
    if touching:  # columns close round where the tubes touch, none where no crease crosses
        first = np.min([crease.angle for crease in loops], axis=0)
        low = np.minimum(first, np.roll(first, -1)) < angle_step
        least = np.where(low | (spans > 1), TOUCH_COLUMNS * spans, 1)
        places = column_places(loops, column_turn, least)  # in kept columns
        at = np.floor(places).astype(np.int64)
        places = np.mod(kept[at] + (places - at) * spans[at], columns)
        chosen = np.flatnonzero(usual_columns(a, with_columns(b, places), radius))
        joined = (np.roll(chosen, -1) - chosen) % len(places) == 1  # no column left out between
        places = places[chosen]
    else:
        places = column_places(loops, column_turn)
    b = with_columns(b, places)
    loops = crease_loops(a, b, radius)
    if isinstance(loops, str):
        return loops
    collars = []
    for loop, crease in enumerate(loops):
        gamma = crease.angle
        pieces = loop_pieces(gamma >= flat, joined) if touching else [np.arange(len(gamma))]
        if (
            gamma.max() > np.pi - TANGENT_ANGLE
            or not pieces
            or (gamma.min() < TANGENT_ANGLE and not touching)
        ):
            return "the parts are nearly tangent where they meet"
        below = inner_points(a, b, crease, depth + 2 * d_a)
        if below is None:
            return "the crease is tighter than the ball"
        for taken in pieces:
            piece = crease.taken(taken) if touching else crease
            if touching and len(taken) < 2:
                continue
            rows = max(2, int(np.ceil(piece.angle.max() / row_step)))
            slices = fillet_slices(piece, rows)
            t_a, t_b = surface_tangents(piece)
            n_a, n_b = piece.normal_a, piece.normal_b
            p_a, p_b = piece.contact_a, piece.contact_b
            closure = [
                p_b + e_b * t_b - d_b * n_b,
                p_b - depth * n_b,
                below[taken],
                p_a - depth * n_a,
                p_a + e_a * t_a - d_a * n_a,
            ]
            polygons = np.concatenate([slices, np.stack(closure, axis=1)], axis=1)
            if touching:
                ends = [0, -1]
                sunk = _sunk_slices(piece, rows, 2 * sagitta_a, 2 * sagitta_b)
                polygons[ends, : rows + 1] = sunk[ends]
            collars.append(Collar(names, piece, slices, polygons, not touching, loop))
    return collars


def _sunk_slices(crease: Crease, rows: int, sink_a: float, sink_b: float) -> FloatArray:
    r"""``(m, rows + 1, 3)`` paths under each fillet slice, buried in the tubes: from
    :math:`P_A - s_A n_A` to the crease's corner sunk by the deeper of the two,
    :math:`X' = c - (R + \max(s_A, s_B)) / \cos(\gamma/2)\,\hat n` (:math:`\hat n` the
    unit bisector of :math:`n_A, n_B`), to :math:`P_B - s_B n_B`; half the rows on each leg.
    A piece of a collar ends on one, so its end sections, and the fans closing them, lie
    inside the tubes (each leg inside one tube, a convex solid), and the fillet dives under
    the surface over its last column."""
    n_a, n_b = crease.normal_a, crease.normal_b
    bisector = n_a + n_b
    bisector /= np.linalg.norm(bisector, axis=1, keepdims=True)
    half = np.cos(0.5 * crease.angle)[:, None]
    corner = crease.centers - (crease.radius + max(sink_a, sink_b)) / half * bisector
    start = crease.contact_a - sink_a * n_a
    end = crease.contact_b - sink_b * n_b
    t = np.linspace(0.0, 2.0, rows + 1)[None, :, None]
    first = start[:, None] + np.minimum(t, 1.0) * (corner - start)[:, None]
    return first + np.maximum(t - 1.0, 0.0) * (end - corner)[:, None]


def _touch_at_gaps(loops: list[Crease], kept: IntArray, columns: int, step: float) -> bool:
    r"""Whether the tubes nearly touch beside every column left out of ``loops`` (``kept``: the
    columns of ``columns`` kept, in order): a crease angle below :data:`TOUCHING` ring steps
    there (two columns a ring step each side of the touching point leave about
    :math:`2\sqrt2` steps)."""
    after = np.diff(np.append(kept, kept[0] + columns)) > 1  # a gap after kept column k
    beside = after | np.roll(after, 1)
    return all(bool((crease.angle[beside] < TOUCHING * step).all()) for crease in loops)


def _ends_problem(points: FloatArray, axis: Axis, margin: float, other: Axis) -> bool:
    """Whether any of ``points (k, 3)`` is nearest an open axis within ``margin`` of an end that
    is not buried in the ``other`` tube (an end whose ring lies within ``other``'s surface, as a
    tee's branch starting on the main tube's axis: no port, and no surface to reach)."""
    if axis.closed:
        return False
    place = surface_distance(points, axis)[2]
    lengths = axis.lengths
    along = np.interp(place, np.arange(len(lengths)), lengths)
    ends = axis.centers[[0, -1], None] + axis.radii[[0, -1], None, None] * axis.directions[[0, -1]]
    reach = surface_distance(ends.reshape(-1, 3), other)[0].reshape(2, -1).max(axis=1)
    buried = reach <= BURIED * float(axis.radii.max())
    return bool(
        (not buried[0] and (along < margin).any())
        or (not buried[1] and (along > lengths[-1] - margin).any())
    )


def collar_problem(collars: list[Collar] | str, a: Axis, b: Axis) -> str | None:
    """Why the collars of one pair cannot be made, or ``None``."""
    if isinstance(collars, str):
        return collars
    _, e_a, d_a = _chordal(a)
    _, e_b, d_b = _chordal(b)
    for collar in collars:
        skirt_b, inner_b, below, inner_a, skirt_a = np.moveaxis(collar.polygons[:, -5:], 1, 0)
        if _ends_problem(np.vstack([skirt_a, collar.slices[:, 0]]), a, e_a, b) or _ends_problem(
            np.vstack([skirt_b, collar.slices[:, -1]]), b, e_b, a
        ):
            return "the blend would reach the end of a part"
        inside_a = surface_distance(np.vstack([inner_a, below]), a)[0]
        inside_b = surface_distance(np.vstack([inner_b, below]), b)[0]
        if inside_a.max() > -2 * d_a or inside_b.max() > -2 * d_b:
            return "the crease is tighter than the ball"
        along = np.roll(collar.slices, -1, axis=0) - collar.slices
        heading = np.roll(collar.crease.centers, -1, axis=0) - collar.crease.centers
        folds = np.einsum("mqc,mc->mq", along, heading) <= 0
        if (folds if collar.closed else folds[:-1]).any():
            return "the crease is tighter than the ball: the fillet folds"
    return None


def collars_apart(collars: list[Collar]) -> bool:
    """Whether no two collars come within one column spacing of each other, measured on their
    outlines: the skirts' far edges, the contact curves and the fillets' middle rows."""
    outlines = []
    for collar in collars:
        middle = collar.slices.shape[1] // 2
        rows = [
            collar.polygons[:, -5],
            collar.polygons[:, -1],
            *collar.slices[:, [0, middle, -1]].transpose(1, 0, 2),
        ]
        outlines.append(np.vstack(rows))
    for first in range(len(outlines)):
        spacing = np.linalg.norm(np.diff(collars[first].slices, axis=0), axis=2).max()
        for second in range(first + 1, len(outlines)):
            one, other = collars[first], collars[second]
            if not one.closed and (one.names, one.loop) == (other.names, other.loop):
                continue
            gap = np.linalg.norm(outlines[first][:, None] - outlines[second][None], axis=2).min()
            if gap < spacing:
                return False
    return True


def pair_collars(
    a: Axis, b: Axis, radius: float, names: tuple[str, str], tolerance: float | None = None
) -> list[Collar] | str:
    """The collars of one pair, ``b`` the thinner tube, or why the ball cannot roll
    (``tolerance``: see :func:`fillet_steps`)."""
    b = fine_axis(b, radius)
    collars = _collars(a, b, radius, names, tolerance)
    problem = collar_problem(collars, a, b)
    if problem is not None:
        return problem
    assert not isinstance(collars, str)
    if not collars_apart(collars):
        return "the blend would reach another blend"
    return collars
