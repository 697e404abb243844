r"""A structured certificate: most of a lofted mesh proved free of self-intersection, untested.

A mesh builder that knows its layout declares it as a :class:`MeshStructure`: quad grids of vertex
indices (:class:`Grid`) and, per quad, the ids of the faces that tile it. :func:`certify` proves
most face pairs of the grids apart without testing them; :func:`~.intersect.self_intersections`
sends everything else to the exact test, so the answer is always the full exact test's. A layout
that declares nothing, or declares it wrongly, is only slower — never wrong.

**What a layout must declare to get the fast path.** One :class:`Grid` per quad grid:

* ``vertices`` ``(R, C)``: vertex ids, row ``i`` a ring or strip, columns periodic around it
  (``periodic_columns``) and rows optionally periodic (``periodic_rows``, e.g. a hollow wall's
  inner rows, rim, outer rows, rim). A row may be *collapsed* — one vertex repeated, a cap's centre
  — but two adjacent rows may not, and every other vertex id appears once in the grid.
* ``faces`` ``(Q, C', 2)``: the face ids of quad ``(i, j)`` with corners ``V[i, j], V[i, j+1],
  V[i+1, j+1], V[i+1, j]`` (``Q = R`` rows when periodic, else ``R - 1``; ``C' = C`` columns when
  periodic, else ``C - 1``), ``-1`` for none. A full quad holds two faces split along a diagonal,
  a quad with a collapsed side one face; every face wound like the corners as listed
  (anticlockwise in (column, row) order, seen from the side its normal points to).
* ``bands``: quad rows where a new patch row must start (caps, rims, sleeves, segment joins): rows
  whose normals turn sharply from the row before.

Everything is checked once per grid object (:func:`verify`); a grid that does not match the faces
warns (``RuntimeWarning``) and is treated as undeclared. Faces in no valid grid go to the general
broad phase with every partner. Staircase strips between rings of different vertex counts and
triangulated caps of non-circular profiles are not quad grids: they are simply not declared.

**The argument.** Each grid is cut into patches (blocks of quads: :data:`PATCH_COLUMNS` patch
columns, rows about as long as the columns are wide, cut at ``bands``). Any two faces either lie in
patches at grid distance :math:`\le 1` — then in one *window* of 2 × 2 patches — or farther apart.

1. A window is a topological disk. It cannot intersect itself if some direction :math:`v` has
   :math:`n \cdot v > 0` for every triangle and the window's boundary projected along :math:`v` is
   a simple closed curve: the projection is then one-to-one (at a point inside, its degree is the
   number of triangles over the point, each counted +1, and equals the boundary's winding number,
   1; two faces touching beyond the vertices they share would make a point covered twice or a
   boundary point visited twice). :math:`n \cdot v > 0` follows from per-patch normal cones
   (axis :math:`a`, half-angle :math:`\theta` widened by each normal's rounding bound) with
   :math:`\angle(a, v) + \theta < 90°`; simplicity from a star test: seen from the boundary's mean
   point every boundary edge turns strictly counter-clockwise, and the boundary winds once.
   Sectors far apart around a collapsed row's vertex (a cap's centre) share it and lie in no
   common window: each fan is proved one-to-one by its own exact sweep test
   (:func:`_unproven_fans`), or its faces are left uncleared.
2. Farther patch pairs (and pairs of patches of different grids) are apart if their axis-aligned
   boxes are (:func:`~.broad.box_pairs`), or else their oriented boxes (axes: cone axis, along the
   rows, their cross product; 15-axis separating-axis test). The face pairs of the rest are tested
   exactly.

The faces of every window that fails (1) become *uncleared*: they are tested exactly with every
face whose box they touch. Margins (cone :data:`CONE_MARGIN`, star :data:`STAR_MARGIN` relative,
boxes grown by :data:`BOX_PAD` of the coordinate scale) are far above float64 rounding of the
quantities they bound, so an uncertain case costs time, never correctness.
"""

from __future__ import annotations

import itertools
import math
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .broad import box_pairs
from .predicates import orient2d

PATCH_COLUMNS = 8
"""Patch columns per periodic grid (at least 3, so that a window of two is a disk)."""

PATCH_COLUMNS_LARGE = 16
"""Patch columns of grids with more than :data:`LARGE_QUADS` quads."""

LARGE_QUADS = 10_000

MAX_TURN = math.radians(40.0)
"""Most turning of the rows' direction across a window's two patch rows (sets patch heights)."""

CONE_MARGIN = 1e-6
"""Radians kept between a window's cone bound and 90°."""

NORMAL_ROUNDING = 1e-13
"""Bound on a computed unit normal's direction error, times :math:`|e_1| |e_2| / |n|`."""

STAR_MARGIN = 1e-9
"""Least sine of each boundary edge's turn about the window's centre."""

CENTRE_GAP = 1e-5
"""Least distance of boundary points from the centre, as a fraction of the window's size."""

BOX_PAD = 1e-9
"""Boxes grow by this fraction of the largest coordinate (covers rounding of projections)."""


@dataclass(frozen=True, eq=False)
class Grid:
    """A quad grid of a mesh (see the module docstring for the exact contract).

    Attributes
    ----------
    vertices : (R, C) int
        Vertex ids.
    faces : (Q, C', 2) int
        Face ids of each quad, ``-1`` for none.
    periodic_rows, periodic_columns : bool
    bands : tuple of int
        Quad rows where a patch row must start.
    """

    vertices: IntArray
    faces: IntArray
    periodic_rows: bool = False
    periodic_columns: bool = True
    bands: tuple[int, ...] = ()


@dataclass(frozen=True, eq=False)
class MeshStructure:
    """The grids a mesh is made of; faces in none of them are tested in general."""

    grids: tuple[Grid, ...]


@dataclass
class Certificate:
    """What :func:`certify` could not clear.

    Attributes
    ----------
    uncleared : (m,) bool
        Faces to test exactly against every face whose box they touch.
    """

    uncleared: BoolArray
    _pairs: list[IntArray] = field(default_factory=list)

    def far_pairs(self, chunk: int) -> Iterator[IntArray]:
        """Face pairs of far blocks that no box separates, in pieces of at most ``chunk``."""
        for pairs in self._pairs:
            for start in range(0, len(pairs), chunk):
                yield pairs[start : start + chunk]


# ---------------------------------------------------------------------------------------------
# verification, once per grid object


_VERIFIED: dict[int, tuple[Grid, int, bool]] = {}


def verify(grid: Grid, faces: IntArray) -> bool:
    """Whether ``grid`` matches ``faces`` as the module docstring requires (cached per grid).

    Warns (``RuntimeWarning``) when it does not: the grid's faces are then tested in general.
    """
    known = _VERIFIED.get(id(grid))
    if known is not None and known[0] is grid and known[1] == len(faces):
        return known[2]
    problem = _problem(grid, faces)
    if problem:
        warnings.warn(
            f"a declared mesh grid does not match its faces ({problem}); testing them in general",
            RuntimeWarning,
            stacklevel=3,
        )
    if len(_VERIFIED) > 64:
        _VERIFIED.clear()
    _VERIFIED[id(grid)] = (grid, len(faces), not problem)
    return not problem


def _problem(grid: Grid, faces: IntArray) -> str:
    v, f = np.asarray(grid.vertices), np.asarray(grid.faces)
    if v.ndim != 2 or f.ndim != 3 or f.shape[2] != 2:
        return "shapes"
    rows, columns = v.shape
    quad_rows = rows if grid.periodic_rows else rows - 1
    quad_columns = columns if grid.periodic_columns else columns - 1
    if f.shape[:2] != (quad_rows, quad_columns) or quad_rows < 1 or quad_columns < 1:
        return f"faces {f.shape[:2]} for vertices {v.shape}"
    if v.min() < 0 or f.max() >= len(faces) or f.min() < -1:
        return "ids out of range"
    collapsed = (v == v[:, :1]).all(axis=1)
    after = np.roll(collapsed, -1) if grid.periodic_rows else np.r_[collapsed[1:], False]
    if (collapsed & after).any():
        return "two adjacent collapsed rows"
    ids = np.concatenate([v[~collapsed].ravel(), v[collapsed, 0]])
    if len(np.bincount(ids)) and np.bincount(ids).max() > 1:
        return "a vertex appears twice"
    used = f[f >= 0]
    if len(used) and np.bincount(used).max() > 1:
        return "a face is declared twice"
    # corners c_0..c_3 of each quad; a face must be a corner triangle (c_k, c_k+1, c_k+2)
    below = v[:quad_rows]
    above = np.roll(v, -1, axis=0)[:quad_rows]
    corners = [
        below[:, :quad_columns],
        np.roll(below, -1, axis=1)[:, :quad_columns],
        np.roll(above, -1, axis=1)[:, :quad_columns],
        above[:, :quad_columns],
    ]
    corners = [x.reshape(-1) for x in corners]
    quads = f.reshape(-1, 2)
    distinct = sum((corners[k] != corners[(k + 1) % 4]).astype(np.int64) for k in range(4))
    count = (quads >= 0).sum(axis=1)
    if ((distinct == 4) & (count != 2)).any() or ((distinct == 3) & (count != 1)).any():
        return "a quad not tiled by its faces"
    if (distinct < 3).any():
        return "a degenerate quad"
    wrong = "a face not wound like its quad's corners, or not one of its corner triangles"
    full = distinct == 4
    corner_of = []
    for side in range(2):
        face = faces[np.maximum(quads[:, side], 0)]
        position, found = [], []
        for i in range(3):
            x = face[:, i]
            hits = [x == corner for corner in corners]
            found.append(hits[0] | hits[1] | hits[2] | hits[3])
            position.append(hits[1] * 1 + hits[2] * 2 + hits[3] * 3)
        # a rotation of (k, k+1, k+2): steps around the quad of 1, 1 and 2 in some rotation
        steps = [(position[(i + 1) % 3] - position[i]) % 4 for i in range(3)]
        good = found[0] & found[1] & found[2]
        good &= (steps[0] > 0) & (steps[1] > 0) & (steps[2] > 0)
        good &= (steps[0] + steps[1] + steps[2]) == 4
        if not good[full].all():
            return wrong
        corner_of.append(6 - position[0] - position[1] - position[2])  # the corner it misses
    # the two faces of a full quad split it along a diagonal: they miss opposite corners
    if not ((corner_of[0] - corner_of[1]) % 4 == 2)[full].all():
        return wrong
    # quads with a collapsed side: their one face, up to rotation, is the corner triangle
    # (or either one) with three distinct corners
    degenerate = np.flatnonzero(~full)
    if len(degenerate):
        cs = np.stack([corner[degenerate] for corner in corners], axis=1)
        face = _canonical(faces[quads[degenerate].max(axis=1)])
        ok = np.zeros(len(degenerate), dtype=bool)
        for k in range(4):
            t = cs[:, [k, (k + 1) % 4, (k + 2) % 4]]
            proper = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 0] != t[:, 2])
            ok |= proper & (_canonical(t) == face).all(axis=1)
        if not ok.all():
            return wrong
    return ""


def _canonical(triangles: IntArray) -> IntArray:
    """Triangles ``(k, 3)`` rotated (orientation kept) to start at their smallest id."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    at_a = (a <= b) & (a <= c)
    at_b = ~at_a & (b <= c)
    return np.stack(
        [
            np.where(at_a, a, np.where(at_b, b, c)),
            np.where(at_a, b, np.where(at_b, c, a)),
            np.where(at_a, c, np.where(at_b, a, b)),
        ],
        axis=1,
    )


# ---------------------------------------------------------------------------------------------
# the certificate


LEAF_QUADS = 4
"""Far blocks are split until both have at most this many quads; their face pairs are tested."""

REFINE_WORK = 4
"""Refining far blocks stops (their faces become uncleared) past this many times the grids'
vertex count of box work, or node pairs, in one level."""


@dataclass
class _Patches:
    """One grid cut into patches, with its coordinates."""

    grid: Grid
    points: FloatArray  # (R, C, 3) coordinates of grid.vertices
    row_bounds: IntArray  # (Rp + 1,) quad rows
    column_bounds: IntArray  # (Cp + 1,) quad columns

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.row_bounds) - 1, len(self.column_bounds) - 1


def certify(vertices: FloatArray, faces: IntArray, structure: MeshStructure) -> Certificate:
    """Prove what can be proved of ``structure``'s grids; the rest is left for the exact test.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    structure : MeshStructure

    Returns
    -------
    Certificate
        Every intersecting pair of faces has a face marked ``uncleared`` or is among
        :meth:`Certificate.far_pairs`.
    """
    uncleared = np.ones(len(faces), dtype=bool)
    scale = float(np.abs(vertices).max()) + 1.0 if len(vertices) else 1.0
    pad = BOX_PAD * scale
    cut: list[_Patches] = []
    parts: list[tuple[FloatArray, ...]] = []
    for grid in structure.grids:
        if not verify(grid, faces):
            continue
        patches = _cut(vertices, grid)
        if patches is None:
            continue
        declared = grid.faces[grid.faces >= 0]
        uncleared[declared] = False
        uncleared[_unproven_fans(vertices, grid)] = True
        axis, cos_theta, lower, upper = _cones_and_boxes(patches)
        failed = _failed_windows(vertices, patches, axis, cos_theta)
        if failed.any():
            rp, cp = patches.shape
            quads = np.repeat(
                np.repeat(failed.reshape(rp, cp), np.diff(patches.row_bounds), axis=0),
                np.diff(patches.column_bounds),
                axis=1,
            )
            sent = grid.faces[quads]
            uncleared[sent[sent >= 0]] = True
        cut.append(patches)
        parts.append((axis, lower - pad, upper + pad, failed, *_patch_coordinates(patches)))
    certificate = Certificate(uncleared)
    if not cut:
        return certificate
    axis, lower, upper, failed, row, column, rows, columns, apex = (
        np.concatenate(x) for x in zip(*parts, strict=True)
    )
    owner = np.repeat(np.arange(len(cut)), [len(part[0]) for part in parts])
    first_patch = np.concatenate([[0], np.cumsum([len(part[0]) for part in parts])])
    found_first, found_second = [], []
    if len(owner) <= ALL_PAIRS_PATCHES:
        i, j = _far_candidates(tuple(cut), len(owner))
        keep = ~failed[i] & ~failed[j]
        keep &= ((lower[i] <= upper[j]) & (lower[j] <= upper[i])).all(axis=1)
        found_first.append(i[keep])
        found_second.append(j[keep])
        candidates = []
    else:
        candidates = box_pairs(lower, upper, active=~failed)
    for pairs in candidates:
        i, j = pairs[:, 0], pairs[:, 1]
        keep = ~failed[i] & ~failed[j] & _far(i, j, owner, row, column, rows, columns, apex, cut)
        found_first.append(i[keep])
        found_second.append(j[keep])
    if not found_first:
        return certificate
    i, j = np.concatenate(found_first), np.concatenate(found_second)
    if not len(i):
        return certificate
    nodes = np.stack(
        [owner, *(_patch_quads(cut, first_patch, owner, np.arange(len(owner))))], axis=1
    )
    need = np.zeros(len(owner), dtype=bool)
    need[i] = need[j] = True
    frame, centre, half = _oriented_boxes(cut, nodes, axis, need, pad)
    apart = _separated(frame[i], half[i], centre[i], frame[j], half[j], centre[j])
    i, j = i[~apart], j[~apart]
    if len(i):
        _refine(certificate, cut, nodes[i], nodes[j], pad)
    return certificate


ALL_PAIRS_PATCHES = 512
"""Up to this many patches, every far pair is listed once per layout (cached) and their boxes
compared directly, instead of the tree of :func:`~.broad.box_pairs`."""


def _far(
    i: IntArray,
    j: IntArray,
    owner: IntArray,
    row: IntArray,
    column: IntArray,
    rows: IntArray,
    columns: IntArray,
    apex: IntArray,
    cut: list[_Patches] | tuple[_Patches, ...],
) -> BoolArray:
    """Patch pairs not in a common window, nor two sectors around one collapsed vertex."""
    periodic_rows = np.array([p.grid.periodic_rows for p in cut])[owner[i]]
    periodic_columns = np.array([p.grid.periodic_columns for p in cut])[owner[i]]
    same = owner[i] == owner[j]
    dr = np.abs(row[i] - row[j])
    dr = np.where(same & periodic_rows, np.minimum(dr, rows[i] - dr), dr)
    dc = np.abs(column[i] - column[j])
    dc = np.where(same & periodic_columns, np.minimum(dc, columns[i] - dc), dc)
    keep = ~same | (np.maximum(dr, dc) >= 2)
    # two sectors around one collapsed vertex: every face pair shares it, and
    # :func:`_unproven_fans` proved (or uncleared) the fan
    return keep & ((apex[i] < 0) | (apex[i] != apex[j]))


_FAR_CACHE: dict[tuple, tuple[tuple[_Patches, ...], IntArray, IntArray]] = {}


def _far_candidates(cut: tuple[_Patches, ...], count: int) -> tuple[IntArray, IntArray]:
    """Every far patch pair of a small layout (cached per grids and patch bounds)."""
    key = tuple((id(p.grid), p.row_bounds.tobytes(), p.column_bounds.tobytes()) for p in cut)
    known = _FAR_CACHE.get(key)
    if known is not None and all(a.grid is b.grid for a, b in zip(known[0], cut, strict=True)):
        return known[1], known[2]
    coordinates = [_patch_coordinates(p) for p in cut]
    row, column, rows, columns, apex = (np.concatenate(x) for x in zip(*coordinates, strict=True))
    owner = np.repeat(np.arange(len(cut)), [len(c[0]) for c in coordinates])
    i, j = np.triu_indices(count, k=1)
    keep = _far(i, j, owner, row, column, rows, columns, apex, cut)
    if len(_FAR_CACHE) > 32:
        _FAR_CACHE.clear()
    _FAR_CACHE[key] = (cut, i[keep], j[keep])
    return i[keep], j[keep]


def _unproven_fans(vertices: FloatArray, grid: Grid) -> IntArray:
    r"""Faces of the fans around a grid's collapsed rows that are not proved embedded.

    A fan's faces :math:`(w, r_j, r_{j+1})` all share the apex :math:`w`, so sectors far apart
    around it are in no common window. In one coordinate projection (dropping the axis where
    the fan's summed float normal is largest: a choice; the signs are exact), the fan is
    one-to-one when every sector turns the same way, :math:`\operatorname{orient2d}(w, r_j,
    r_{j+1}) \ne 0` of one sign, and no sector but the first and (closed fans) the last
    contains the ray :math:`w r_0`: the sectors then sweep once, without overlap, around
    :math:`w`, so two faces meet only in their shared vertex or edge.

    Returns
    -------
    (k,) int
        Face ids of the fans that fail (to be tested exactly with every partner).
    """
    ids, quads = np.asarray(grid.vertices), np.asarray(grid.faces)
    rows = len(ids)
    collapsed = np.flatnonzero((ids == ids[:, :1]).all(axis=1))
    failed: list[IntArray] = []
    for row in collapsed:
        for quad_row, rim in ((row, row + 1), (row - 1, row - 1)):
            if grid.periodic_rows:
                quad_row, rim = quad_row % rows, rim % rows
            elif not (0 <= quad_row < len(quads) and 0 <= rim < rows):
                continue
            ring = ids[rim]
            following = np.roll(ring, -1) if grid.periodic_columns else ring[1:]
            ring = ring[: len(following)]
            apex = vertices[ids[row, 0]]
            corners, ahead = vertices[ring], vertices[following]
            normal = np.cross(corners - apex, ahead - apex).sum(axis=0)
            drop = int(np.argmax(np.abs(normal)))
            keep = [axis for axis in range(3) if axis != drop]
            centre = np.broadcast_to(apex[keep], (len(ring), 2))
            first, last = corners[:, keep], ahead[:, keep]
            turn = orient2d(centre, first, last).astype(np.int64)
            sense = turn[0]
            good = bool(sense != 0 and (turn == sense).all())
            if good:
                start = np.broadcast_to(first[0], first.shape)
                inside = (orient2d(centre, first, start) * sense >= 0) & (
                    orient2d(centre, start, last) * sense >= 0
                )
                end = len(ring) - 1 if grid.periodic_columns else len(ring)
                good = not inside[1:end].any()
            if not good:
                fan = quads[quad_row]
                failed.append(fan[fan >= 0])
    return np.concatenate(failed) if failed else np.zeros(0, dtype=np.int64)


def _patch_coordinates(patches: _Patches) -> tuple[np.ndarray, ...]:
    """Per patch: row, column, the grid's patch rows and columns, and its apex vertex (or -1)."""
    rp, cp = patches.shape
    r, c = np.divmod(np.arange(rp * cp), cp)
    vertex_ids = patches.grid.vertices
    collapsed = (vertex_ids == vertex_ids[:, :1]).all(axis=1)
    rb = patches.row_bounds
    low, high = rb[:-1] % len(vertex_ids), rb[1:] % len(vertex_ids)
    single = np.diff(rb) == 1
    apex_row = np.where(
        single & collapsed[low],
        vertex_ids[low, 0],
        np.where(single & collapsed[high], vertex_ids[high, 0], -1),
    )
    return r, c, np.full(rp * cp, rp), np.full(rp * cp, cp), apex_row[r]


def _patch_quads(
    cut: list[_Patches], first_patch: IntArray, owner: IntArray, index: IntArray
) -> tuple[IntArray, IntArray, IntArray, IntArray]:
    """Quad ranges ``r0, r1, c0, c1`` of global patches ``index``."""
    r0, r1, c0, c1 = (np.zeros(len(index), dtype=np.int64) for _ in range(4))
    for number, patches in enumerate(cut):
        mine = owner[index] == number
        local = index[mine] - first_patch[number]
        pr, pc = np.divmod(local, patches.shape[1])
        r0[mine], r1[mine] = patches.row_bounds[pr], patches.row_bounds[pr + 1]
        c0[mine], c1[mine] = patches.column_bounds[pc], patches.column_bounds[pc + 1]
    return r0, r1, c0, c1


def _cut(vertices: FloatArray, grid: Grid) -> _Patches | None:
    """Patch boundaries of a grid; ``None`` when it is too small for disk-shaped windows."""
    f = grid.faces
    quad_rows, quad_columns = f.shape[:2]
    columns = PATCH_COLUMNS_LARGE if quad_rows * quad_columns > LARGE_QUADS else PATCH_COLUMNS
    columns = min(columns, quad_columns)
    if (grid.periodic_columns and columns < 3) or columns < 1:
        return None
    column_bounds = np.round(np.arange(columns + 1) * quad_columns / columns).astype(np.int64)
    width = quad_columns / columns
    points = vertices[grid.vertices]  # (R, C, 3)
    bands = sorted({0, *[b for b in grid.bands if 0 < b < quad_rows], quad_rows})
    row_bounds: list[int] = []
    for low, high in itertools.pairwise(bands):
        height = _patch_height(points, low, high, width)
        count = max(1, round((high - low) / height))
        row_bounds.extend(np.round(low + np.arange(count) * (high - low) / count).astype(int))
    row_bounds.append(quad_rows)
    row_bounds_array = np.array(row_bounds, dtype=np.int64)
    if grid.periodic_rows and len(row_bounds_array) - 1 < 3:
        return None
    return _Patches(grid, points, row_bounds_array, column_bounds)


def _patch_height(points: FloatArray, low: int, high: int, width: float) -> float:
    """Quad rows per patch in band ``low:high``: about square, and turning at most MAX_TURN."""
    rows, columns = points.shape[:2]
    if high - low <= 1:
        return 1.0
    sample = np.array(sorted({0, columns // 4, columns // 2, (3 * columns) // 4}))
    band = points[np.arange(low, high + 1) % rows][:, sample]
    step = np.diff(band, axis=0)
    length = np.sqrt((step * step).sum(-1))
    middle = (low + high) // 2 % rows
    around = float(np.sqrt(((points[middle, 1 % columns] - points[middle, 0]) ** 2).sum()))
    along = float(length.mean())
    height = max(1.0, width * around / along) if along > 0 else 1.0
    if len(step) > 1:
        unit = step / np.maximum(length, 1e-300)[..., None]
        turn = float(np.arccos(np.clip((unit[1:] * unit[:-1]).sum(-1), -1.0, 1.0)).max())
        if turn > 0:
            height = min(height, MAX_TURN / (2 * turn))
    return max(1.0, height)


def _cross(u: FloatArray, v: FloatArray) -> FloatArray:
    out = np.empty(np.broadcast_shapes(u.shape, v.shape))
    np.multiply(u[..., 1], v[..., 2], out=out[..., 0])
    out[..., 0] -= u[..., 2] * v[..., 1]
    np.multiply(u[..., 2], v[..., 0], out=out[..., 1])
    out[..., 1] -= u[..., 0] * v[..., 2]
    np.multiply(u[..., 0], v[..., 1], out=out[..., 2])
    out[..., 2] -= u[..., 1] * v[..., 0]
    return out


CHUNK_QUADS = 1 << 16
"""Quads of the patch rows handled at a time by :func:`_cones_and_boxes` (bounds temporaries)."""


def _cones_and_boxes(patches: _Patches) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    r"""Per patch: normal cone axis, cosine of its half-angle, and axis-aligned box.

    Every face of a quad is one of its four corner triangles :math:`(c_k, c_{k+1}, c_{k+2})`,
    whose normal is the cross product of two consecutive quad sides; the cone covers all four
    (those with three distinct corners), so it covers the faces whatever the diagonal. Computed
    a few patch rows at a time from the grid's coordinates (no per-face gathers).
    """
    rb = patches.row_bounds
    rp, cp = patches.shape
    quad_columns = int(patches.column_bounds[-1])
    out = (np.zeros((rp, cp, 3)), np.zeros((rp, cp)), np.zeros((rp, cp, 3)), np.zeros((rp, cp, 3)))
    begin = 0
    while begin < rp:
        end = begin + 1
        while end < rp and (rb[end + 1] - rb[begin]) * quad_columns <= CHUNK_QUADS:
            end += 1
        for target, value in zip(out, _cone_rows(patches, begin, end), strict=True):
            target[begin:end] = value
        begin = end
    axis, cos_theta, lower, upper = out
    return (
        axis.reshape(-1, 3),
        np.minimum(cos_theta.reshape(-1), 1.0),
        lower.reshape(-1, 3),
        upper.reshape(-1, 3),
    )


def _cone_rows(patches: _Patches, begin: int, end: int) -> tuple[np.ndarray, ...]:
    """:func:`_cones_and_boxes` for patch rows ``begin:end`` (coordinates component by
    component: contiguous ``(rows, columns)`` planes)."""
    grid, points = patches.grid, patches.points
    rows, columns = points.shape[:2]
    rb, cb = patches.row_bounds, patches.column_bounds
    quad_columns = int(cb[-1])
    starts = rb[begin:end] - rb[begin]  # patch rows within the slab, in quad rows
    column_owner = np.repeat(np.arange(len(cb) - 1), np.diff(cb))
    row_owner = np.repeat(np.arange(end - begin), np.diff(rb[begin : end + 1]))
    vertex_rows = np.arange(rb[begin], rb[end] + 1) % rows
    slab = np.moveaxis(points[vertex_rows], -1, 0)  # (3, h + 1, C)
    slab_ids = grid.vertices[vertex_rows]
    right = (np.arange(quad_columns) + 1) % columns
    ahead = slab[:, :, right]
    here = slab[:, :, :quad_columns]
    along = ahead - here  # (3, h + 1, Cq): quad sides along the rows
    left = here[:, 1:] - here[:, :-1]  # (3, h, Cq): sides across
    right_side = ahead[:, 1:] - ahead[:, :-1]
    bottom, top = along[:, :-1], along[:, 1:]
    corner_ids = (
        slab_ids[:-1, :quad_columns],
        slab_ids[:-1, right],
        slab_ids[1:, right],
        slab_ids[1:, :quad_columns],
    )
    total = np.zeros(bottom.shape)
    normals = []
    for k, (first, second) in enumerate(
        ((bottom, right_side), (top, right_side), (top, left), (bottom, left))
    ):
        n = np.stack(
            [
                first[1] * second[2] - first[2] * second[1],
                first[2] * second[0] - first[0] * second[2],
                first[0] * second[1] - first[1] * second[0],
            ]
        )
        length = np.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        a, b, c = corner_ids[k], corner_ids[(k + 1) % 4], corner_ids[(k + 2) % 4]
        used = (a != b) & (b != c) & (a != c)
        l1_first = np.abs(first[0]) + np.abs(first[1]) + np.abs(first[2])
        l1_second = np.abs(second[0]) + np.abs(second[1]) + np.abs(second[2])
        with np.errstate(divide="ignore", invalid="ignore"):
            n /= length
            bound = NORMAL_ROUNDING * l1_first * l1_second / length
        bad = used & ~(bound < 0.1)
        n[:, ~used | bad] = 0.0
        bound[bad] = np.inf
        total += n
        normals.append((n, bound, used))
    summed = np.add.reduceat(np.add.reduceat(total, starts, axis=1), cb[:-1], axis=2)
    size = np.sqrt(summed[0] ** 2 + summed[1] ** 2 + summed[2] ** 2)  # (p, cp)
    with np.errstate(divide="ignore", invalid="ignore"):
        axis = summed / size
    axis[:, ~(size > 0)] = 0.0
    per_quad = axis[:, row_owner][:, :, column_owner]  # (3, h, Cq)
    spread = np.full(bottom.shape[1:], np.inf)
    for n, bound, used in normals:
        cosine = n[0] * per_quad[0] + n[1] * per_quad[1] + n[2] * per_quad[2] - bound
        np.minimum(spread, np.where(used, cosine, np.inf), out=spread)
    cos_theta = np.minimum.reduceat(np.minimum.reduceat(spread, starts, axis=0), cb[:-1], axis=1)
    cos_theta = np.where(size > 0, cos_theta, -1.0)
    boundary = cb[1:] % columns
    ends = starts + np.diff(rb[begin : end + 1])
    boxes = []
    for reduce, ufunc in ((np.minimum.reduceat, np.minimum), (np.maximum.reduceat, np.maximum)):
        per_column = ufunc(reduce(here, cb[:-1], axis=2), slab[:, :, boundary])
        boxes.append(
            np.moveaxis(ufunc(reduce(per_column, starts, axis=1), per_column[:, ends]), 0, -1)
        )
    return np.moveaxis(axis, 0, -1), cos_theta, boxes[0], boxes[1]


def _windows(patches: _Patches) -> tuple[IntArray, IntArray]:
    """Lower-left patch (row, column) of every window."""
    rp, cp = patches.shape
    grid = patches.grid
    rows = np.arange(rp if grid.periodic_rows else max(rp - 1, 1))
    columns = np.arange(cp if grid.periodic_columns else max(cp - 1, 1))
    r, c = np.meshgrid(rows, columns, indexing="ij")
    return r.ravel(), c.ravel()


def _failed_windows(
    vertices: FloatArray, patches: _Patches, axis: FloatArray, cos_theta: FloatArray
) -> BoolArray:
    """Per patch: whether it belongs to a window that is not proved embedded."""
    rp, cp = patches.shape
    r, c = _windows(patches)
    r1 = (r + 1) % rp if rp > 1 else r
    c1 = (c + 1) % cp if cp > 1 else c
    members = np.stack([r * cp + c, r1 * cp + c, r * cp + c1, r1 * cp + c1], axis=1)
    a = axis[members]  # (W, 4, 3)
    direction = a.sum(axis=1)
    length = np.sqrt((direction * direction).sum(-1))
    with np.errstate(divide="ignore", invalid="ignore"):
        direction = direction / length[:, None]
    direction[~(length > 0)] = [0.0, 0.0, 1.0]
    cos_a = np.clip(np.einsum("wki,wi->wk", a, direction), -1.0, 1.0)
    ct = cos_theta[members]
    spread = np.arccos(cos_a) + np.arccos(np.clip(ct, -1.0, 1.0))
    ok = (length > 0) & (ct > 0).all(axis=1) & (spread < np.pi / 2 - CONE_MARGIN).all(axis=1)
    index = np.flatnonzero(ok)
    if len(index):
        ok[index] = _star(vertices, _loops(patches), index, direction[index])
    failed = np.zeros(rp * cp, dtype=bool)
    failed[members[~ok].ravel()] = True
    return failed


def _boundary(patches: _Patches, r: IntArray, c: IntArray) -> tuple[IntArray, BoolArray]:
    """Vertex ids of each window's boundary loop, padded; and which entries are padding."""
    grid = patches.grid
    rows, columns = grid.vertices.shape
    rb, cb = patches.row_bounds, patches.column_bounds
    rp, cp = patches.shape
    r0 = rb[r]
    r2 = np.where(r + 2 <= rp, rb[np.minimum(r + 2, rp)], rb[(r + 2) % rp] + rb[-1])
    c0 = cb[c]
    c2 = np.where(c + 2 <= cp, cb[np.minimum(c + 2, cp)], cb[(c + 2) % cp] + cb[-1])
    h, w = r2 - r0, c2 - c0
    length = 2 * (h + w)
    size = int(length.max())
    k = np.arange(size)[None, :]
    hh, ww = h[:, None], w[:, None]
    # bottom (row 0, columns 0..w), right (column w, rows 0..h), top, left — counter-clockwise
    # in (column, row) order, which is the grid's face winding
    row = np.select(
        [k < ww, k < ww + hh, k < 2 * ww + hh], [0, k - ww, hh], hh - (k - 2 * ww - hh)
    )
    col = np.select([k < ww, k < ww + hh, k < 2 * ww + hh], [k, ww, ww - (k - ww - hh)], 0)
    pad = k >= length[:, None]
    row = np.where(pad, 0, row)
    col = np.where(pad, 0, col)
    ids = grid.vertices[(r0[:, None] + row) % rows, (c0[:, None] + col) % columns]
    return ids, pad


_LOOPS: dict[tuple, tuple] = {}


def _loops(patches: _Patches) -> tuple[Grid, IntArray, IntArray, BoolArray]:
    """Every window's boundary: vertex ids, each one's successor, and the entries to skip
    (padding, repeats of a collapsed row) — layout only, cached per grid and patch bounds."""
    key = (id(patches.grid), patches.row_bounds.tobytes(), patches.column_bounds.tobytes())
    known = _LOOPS.get(key)
    if known is not None and known[0] is patches.grid:
        return known
    r, c = _windows(patches)
    ids, pad = _boundary(patches, r, c)
    following = np.roll(ids, -1, axis=1)
    last = (~pad).sum(axis=1) - 1
    following[np.arange(len(ids)), last] = ids[:, 0]  # close each loop
    skip = pad | (ids == following)
    if len(_LOOPS) > 32:
        _LOOPS.clear()
    _LOOPS[key] = (patches.grid, ids, following, skip)
    return _LOOPS[key]


def _star(vertices: FloatArray, loops: tuple, index: IntArray, direction: FloatArray) -> BoolArray:
    """Windows ``index`` whose boundary, projected along ``direction``, is star-shaped and
    winds once (else simple, :func:`_simple`)."""
    _, ids, following, skip = loops
    ids, following, skip = ids[index], following[index], skip[index]
    reference = np.where(np.abs(direction[:, :1]) < 0.6, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(direction, reference)
    e1 /= np.sqrt((e1 * e1).sum(axis=1))[:, None]
    e2 = np.cross(direction, e1)  # e1 × e2 = direction: faces with n · v > 0 turn anticlockwise
    basis = np.stack([e1, e2], axis=2)  # (W, 3, 2)
    origin = vertices[ids[:, 0]][:, None, :]

    def plane(which: IntArray) -> FloatArray:
        return (vertices[which] - origin) @ basis

    xy = plane(ids)
    ok = _star_about(xy, plane(following), skip)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        ok[bad] = _simple(xy[bad], skip[bad])
    return ok


def _star_about(xy: FloatArray, following: FloatArray, skip: BoolArray) -> BoolArray:
    """Loops (points ``xy`` and their successors) star-shaped about their mean, winding once."""
    weight = (~skip).astype(float)
    centre = (xy * weight[..., None]).sum(axis=1) / weight.sum(axis=1)[:, None]
    a = xy - centre[:, None, :]
    b = following - centre[:, None, :]
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    ra = np.sqrt((a * a).sum(-1))
    rb = np.sqrt((b * b).sum(-1))
    size = np.where(skip, 0.0, ra).max(axis=1)
    good = skip | (
        (cross > STAR_MARGIN * ra * rb)
        & (ra > CENTRE_GAP * size[:, None])
        & (rb > CENTRE_GAP * size[:, None])
    )
    up = ~skip & (a[..., 1] < 0) & (b[..., 1] >= 0)
    return good.all(axis=1) & (up.sum(axis=1) == 1)


SIMPLE_PAIRS = 4_000_000
"""Edge pairs the simplicity test of windows that are not star-shaped may take in one call."""

SIMPLE_MARGIN = 1e-9
"""Relative margin (of the squared window size) of the simplicity test's orientations."""


def _simple(xy: FloatArray, skip: BoolArray) -> BoolArray:
    """Whether each projected loop is a simple polygon wound anticlockwise.

    ``xy`` ``(W, L, 2)``; ``skip`` marks entries that are not vertices of the loop (padding,
    repeats). Non-adjacent edges must be apart and adjacent ones must not fold back, each by
    orientations beyond :data:`SIMPLE_MARGIN` (anything closer counts as meeting), and the
    signed area must be positive.
    """
    ok = np.zeros(len(xy), dtype=bool)
    count = (~skip).sum(axis=1)
    order = np.argsort(skip, axis=1, kind="stable")  # the loop's vertices first, in order
    longest = int(count.max()) if len(count) else 0
    step = max(1, SIMPLE_PAIRS // max(1, longest * longest))
    for start in range(0, len(xy), step):
        part = slice(start, start + step)
        points = np.take_along_axis(xy[part], order[part][..., None], axis=1)[:, :longest]
        ok[part] = _simple_compact(points, count[part])
    return ok


def _simple_compact(points: FloatArray, count: IntArray) -> BoolArray:
    """:func:`_simple` of loops whose first ``count`` points are the vertices."""
    longest = points.shape[1]
    k = np.arange(longest)
    real = k[None, :] < count[:, None]
    after = np.where(k[None, :] + 1 < count[:, None], k[None, :] + 1, 0)
    start, end = points, np.take_along_axis(points, after[..., None], axis=1)
    centre = (points * real[..., None]).sum(axis=1) / count[:, None]
    scale = np.where(real, np.abs(points - centre[:, None, :]).max(axis=2), 0.0).max(axis=1)
    margin = (SIMPLE_MARGIN * scale * scale)[:, None]
    ax, ay = start[..., 0] - centre[:, None, 0], start[..., 1] - centre[:, None, 1]
    bx, by = end[..., 0] - centre[:, None, 0], end[..., 1] - centre[:, None, 1]
    area = np.where(real, ax * by - ay * bx, 0.0).sum(axis=1)
    ok = area > margin[:, 0] * count
    edge = end - start
    following_edge = np.take_along_axis(edge, after[..., None], axis=1)
    turn = edge[..., 0] * following_edge[..., 1] - edge[..., 1] * following_edge[..., 0]
    folds = real & (np.abs(turn) <= margin) & ((edge * following_edge).sum(-1) < 0)
    ok &= ~folds.any(axis=1)
    i, j = np.triu_indices(longest, k=2)
    valid = (j[None, :] < count[:, None]) & ~(
        (i[None, :] == 0) & (j[None, :] == count[:, None] - 1)
    )
    p, q, r, t = start[:, i], end[:, i], start[:, j], end[:, j]

    def orient(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
            c[..., 0] - a[..., 0]
        )

    tolerance = (SIMPLE_MARGIN * scale)[:, None, None]
    boxes = (
        (np.minimum(p, q) <= np.maximum(r, t) + tolerance)
        & (np.minimum(r, t) <= np.maximum(p, q) + tolerance)
    ).all(axis=-1)
    o1, o2 = orient(p, q, r), orient(p, q, t)
    o3, o4 = orient(r, t, p), orient(r, t, q)
    apart = ((o1 > margin) & (o2 > margin)) | ((o1 < -margin) & (o2 < -margin))
    apart |= ((o3 > margin) & (o4 > margin)) | ((o3 < -margin) & (o4 < -margin))
    meet = valid & boxes & ~apart
    return ok & ~meet.any(axis=1)


def _node_points(cut: list[_Patches], nodes: IntArray) -> FloatArray:
    """Coordinates ``(n, K, 3)`` of the vertices of quad blocks ``(grid, r0, r1, c0, c1)``
    (padded by repeating the last)."""
    g, r0, r1, c0, c1 = nodes.T
    h, w = r1 - r0 + 1, c1 - c0 + 1
    size = int((h * w).max())
    k = np.minimum(np.arange(size)[None, :], (h * w)[:, None] - 1)
    out = np.empty((len(nodes), size, 3))
    for number, patches in enumerate(cut):
        mine = np.flatnonzero(g == number)
        if not len(mine):
            continue
        rows, columns = patches.points.shape[:2]
        kk, ww = k[mine], w[mine][:, None]
        out[mine] = patches.points[
            (r0[mine][:, None] + kk // ww) % rows, (c0[mine][:, None] + kk % ww) % columns
        ]
    return out


def _oriented_boxes(
    cut: list[_Patches], nodes: IntArray, axis: FloatArray, need: BoolArray, pad: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Oriented boxes of the patches ``need``: frames (rows u, v, w), centres, half sizes."""
    count = len(nodes)
    frame = np.tile(np.eye(3), (count, 1, 1))
    centre = np.zeros((count, 3))
    half = np.full((count, 3), np.inf)
    index = np.flatnonzero(need)
    points = _node_points(cut, nodes[index])  # (k, P, 3)
    w = axis[index].copy()
    missing = ~(np.abs(w).sum(axis=1) > 0)
    w[missing] = [0.0, 0.0, 1.0]
    u = points[:, -1] - points[:, 0]
    u -= (u * w).sum(-1)[:, None] * w
    small = ~(np.sqrt((u * u).sum(-1)) > 0)
    if small.any():
        alternative = np.where(np.abs(w[:, :1]) < 0.6, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        u[small] = (alternative - (alternative * w).sum(-1)[:, None] * w)[small]
    u /= np.sqrt((u * u).sum(-1))[:, None]
    f = np.stack([u, _cross(w, u), w], axis=1)  # (k, 3, 3)
    projected = points @ f.transpose(0, 2, 1)  # (k, P, 3)
    low, high = projected.min(axis=1), projected.max(axis=1)
    frame[index] = f
    centre[index] = np.einsum("kj,kji->ki", (low + high) / 2, f)
    half[index] = (high - low) / 2 + pad
    return frame, centre, half


def _split(nodes: IntArray) -> IntArray:
    """Each block's 2 × 2 (or 2 × 1, 1 × 2, 1 × 1) children ``(n, 4, 5)``; empty ones have
    ``r1 == r0``."""
    g, r0, r1, c0, c1 = nodes.T
    rm = np.where(r1 - r0 >= 2, (r0 + r1) // 2, r1)
    cm = np.where(c1 - c0 >= 2, (c0 + c1) // 2, c1)
    children = np.stack(
        [
            np.stack([g, r0, rm, c0, cm], 1),
            np.stack([g, rm, r1, c0, cm], 1),
            np.stack([g, r0, rm, cm, c1], 1),
            np.stack([g, rm, r1, cm, c1], 1),
        ],
        axis=1,
    )
    empty = (children[..., 2] <= children[..., 1]) | (children[..., 4] <= children[..., 3])
    children[empty, 2] = children[empty, 1]
    return children


def _block_faces(cut: list[_Patches], nodes: IntArray) -> IntArray:
    """Face ids ``(n, 2 LEAF_QUADS)`` of small blocks, padded with -1."""
    g, r0, r1, c0, c1 = nodes.T
    w = c1 - c0
    k = np.arange(2 * LEAF_QUADS)[None, :]
    quad, side = k // 2, k % 2
    valid = quad < ((r1 - r0) * w)[:, None]
    out = np.full((len(nodes), 2 * LEAF_QUADS), -1, dtype=np.int64)
    for number, patches in enumerate(cut):
        mine = np.flatnonzero(g == number)
        if not len(mine):
            continue
        ww = np.maximum(w[mine], 1)[:, None]
        row = np.where(valid[mine], r0[mine][:, None] + quad // ww, 0)
        column = np.where(valid[mine], c0[mine][:, None] + quad % ww, 0)
        ids = patches.grid.faces[row, column, np.broadcast_to(side, row.shape)]
        out[mine] = np.where(valid[mine], ids, -1)
    return out


def _refine(
    certificate: Certificate, cut: list[_Patches], first: IntArray, second: IntArray, pad: float
) -> None:
    """Far blocks whose boxes overlap: split both into 2 × 2 blocks, keep the pairs whose boxes
    overlap, down to blocks of :data:`LEAF_QUADS` quads, whose face pairs are listed for the
    exact test. Past :data:`REFINE_WORK`, the blocks left have their faces marked uncleared."""
    budget = REFINE_WORK * sum(p.points.shape[0] * p.points.shape[1] for p in cut) + 100_000
    while len(first):
        area_first = (first[:, 2] - first[:, 1]) * (first[:, 4] - first[:, 3])
        area_second = (second[:, 2] - second[:, 1]) * (second[:, 4] - second[:, 3])
        leaf = (area_first <= LEAF_QUADS) & (area_second <= LEAF_QUADS)
        if leaf.any():
            a = _block_faces(cut, first[leaf])[:, :, None]
            b = _block_faces(cut, second[leaf])[:, None, :]
            a, b = np.broadcast_arrays(a, b)
            keep = (a >= 0) & (b >= 0)
            certificate._pairs.append(np.stack([a[keep], b[keep]], axis=1))
            first, second = first[~leaf], second[~leaf]
            if not len(first):
                return
        children_a = np.where(
            ((first[:, 2] - first[:, 1]) * (first[:, 4] - first[:, 3]) <= LEAF_QUADS)[
                :, None, None
            ],
            _only(first),
            _split(first),
        )
        children_b = np.where(
            ((second[:, 2] - second[:, 1]) * (second[:, 4] - second[:, 3]) <= LEAF_QUADS)[
                :, None, None
            ],
            _only(second),
            _split(second),
        )
        a = np.repeat(children_a, 4, axis=1).reshape(-1, 5)
        b = np.tile(children_b, (1, 4, 1)).reshape(-1, 5)
        real = (a[:, 2] > a[:, 1]) & (b[:, 2] > b[:, 1])
        a, b = a[real], b[real]
        if len(a) > budget:
            _give_up(certificate, cut, a, b)
            return
        distinct, which = _distinct(np.concatenate([a, b]))
        sizes = (distinct[:, 2] - distinct[:, 1] + 1) * (distinct[:, 4] - distinct[:, 3] + 1)
        if int(sizes.sum()) > budget:
            _give_up(certificate, cut, a, b)
            return
        points = _node_points(cut, distinct)
        low, high = points.min(axis=1) - pad, points.max(axis=1) + pad
        wa, wb = which[: len(a)], which[len(a) :]
        keep = ((low[wa] <= high[wb]) & (low[wb] <= high[wa])).all(axis=1)
        first, second = a[keep], b[keep]


def _distinct(nodes: IntArray) -> tuple[IntArray, IntArray]:
    """The distinct rows of ``nodes`` ``(n, 5)`` and each row's index among them (by sorting;
    ``np.unique``'s first call costs milliseconds)."""
    span = nodes.max(axis=0) + 1
    key = nodes[:, 0]
    for column in range(1, 5):
        key = key * span[column] + nodes[:, column]
    order = np.argsort(key, kind="stable")
    ordered = key[order]
    first = np.r_[True, ordered[1:] != ordered[:-1]]
    which = np.empty(len(nodes), dtype=np.int64)
    which[order] = np.cumsum(first) - 1
    return nodes[order[first]], which


def _only(nodes: IntArray) -> IntArray:
    """A block as its own single child ``(n, 4, 5)`` (three empty ones beside it)."""
    children = np.repeat(nodes[:, None], 4, axis=1).copy()
    children[:, 1:, 2] = children[:, 1:, 1]
    return children


def _give_up(certificate: Certificate, cut: list[_Patches], a: IntArray, b: IntArray) -> None:
    for nodes in (a, b):
        for number, patches in enumerate(cut):
            mine = nodes[nodes[:, 0] == number]
            if not len(mine):
                continue
            _, r0, r1, c0, c1 = mine.T
            h, w = r1 - r0, c1 - c0
            count = h * w
            block = np.repeat(np.arange(len(mine)), count)
            local = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
            mask = np.zeros(patches.grid.faces.shape[:2], dtype=bool)
            mask[r0[block] + local // w[block], c0[block] + local % w[block]] = True
            ids = patches.grid.faces[mask]
            certificate.uncleared[ids[ids >= 0]] = True


_I1 = np.array([1, 2, 0])
_I2 = np.array([2, 0, 1])


def _separated(
    frame_a: FloatArray,
    half_a: FloatArray,
    centre_a: FloatArray,
    frame_b: FloatArray,
    half_b: FloatArray,
    centre_b: FloatArray,
) -> BoolArray:
    """15-axis separating-axis test of oriented boxes; True where surely apart."""
    rotation = frame_a @ frame_b.transpose(0, 2, 1)
    absolute = np.abs(rotation) + 1e-12
    t = (frame_a @ (centre_b - centre_a)[:, :, None])[:, :, 0]
    apart = (np.abs(t) > half_a + (absolute @ half_b[:, :, None])[:, :, 0]).any(axis=1)
    t_b = (rotation.transpose(0, 2, 1) @ t[:, :, None])[:, :, 0]
    reach = half_b + (absolute.transpose(0, 2, 1) @ half_a[:, :, None])[:, :, 0]
    apart |= (np.abs(t_b) > reach).any(axis=1)
    if apart.all():
        return apart
    ra = half_a[:, _I1, None] * absolute[:, _I2, :] + half_a[:, _I2, None] * absolute[:, _I1, :]
    rb = half_b[:, None, _I1] * absolute[:, :, _I2] + half_b[:, None, _I2] * absolute[:, :, _I1]
    tt = np.abs(t[:, _I2, None] * rotation[:, _I1, :] - t[:, _I1, None] * rotation[:, _I2, :])
    return apart | (tt > ra + rb).any(axis=(1, 2))
