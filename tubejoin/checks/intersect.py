r"""Self-intersection of a triangle mesh: which pairs of faces cross each other.

manifold3d's status accepts a closed, oriented mesh that passes through itself (an over-long
tangent looping a joint through its own wall, an inner wall crossing the outer one, slices folding
at a tight bend). :func:`self_intersections` finds such faces in two phases.

**Broad phase.** Space is cut into cubic cells whose edge is the median of :math:`\sqrt{2A}` over
the faces (:func:`cell_size`). A face whose box is longer than :data:`SPLIT_CELLS` cells — a
long, thin hermite triangle, or a cap's fan triangle — is covered by several smaller boxes
(:func:`cover_boxes`); cells are doubled while that would make more than :data:`MAX_PIECES`
boxes per face. Every ``(cell, box)`` entry is sorted by cell, and every pair within a run of
equal cells is a candidate. A pair of unsplit faces is kept only in its *reference cell* — the
cell of the lower corner of the two boxes' intersection, :math:`\max(\mathrm{first}_a,
\mathrm{first}_b)` per axis — so it is produced exactly once without a global de-duplication
(pairs involving a split face are de-duplicated at the end). Pairs whose boxes do not overlap
or whose faces share a vertex (neighbours on a closed surface always touch) are dropped.
Candidates are generated in chunks of at most ``chunk`` pairs, which bounds memory.

**Narrow phase.** The interval-overlap test of T. Möller (1997), "A fast triangle–triangle
intersection test", *Journal of Graphics Tools* 2(2), vectorised over pairs. With the plane of
triangle :math:`P` through :math:`p_0` with normal :math:`n_P = (p_1 - p_0) \times (p_2 - p_0)`,
the signed distances of :math:`Q`'s vertices are

.. math:: d_{Q,i} = n_P \cdot (q_i - p_0),

snapped to zero within a relative tolerance. If all three have the same strict sign the
triangles are apart; likewise with the roles swapped. Otherwise both triangles cross the line
:math:`L` of the two planes, :math:`D = n_P \times n_Q`; each one's crossing is an interval of
:math:`D \cdot x` whose ends are where its edges pass through the other plane,

.. math:: t = \pi_i + (\pi_j - \pi_i)\,\frac{d_i}{d_i - d_j}, \qquad \pi_i = D \cdot v_i,

and the triangles intersect iff the two intervals overlap. Coplanar pairs are tested in the plane
of the axis the normal is least aligned with dropped: an edge of one crossing an edge of the other,
or a vertex of one inside the other. Touching counts as intersecting.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from ..errors import CheckTooLarge
from ..typed import FloatArray, IntArray

SPLIT_CELLS = 2.0
"""Faces whose box is longer than this many cells are binned as pieces (:func:`cover_boxes`)."""

MAX_PIECES = 16
"""Cells are doubled while splitting would make more than this many pieces per face ..."""

MAX_BOXES = 16_000_000
"""... or more than this many boxes in all (about 2 GB while they are made)."""

CHUNK_PAIRS = 1 << 21
"""Candidate pairs generated and tested at a time (about 2 million); bounds memory."""

ENTRIES_PER_FACE = 16
"""Budget of ``(cell, box)`` entries per face (a smooth 1M-triangle joint needs about 7)."""

PAIRS_PER_FACE = 128
"""Budget of same-cell candidate pairs per face (a smooth 1M-triangle joint needs about 30)."""

BUDGET_FLOOR = 1_000_000
"""Entries and pairs always allowed, whatever the face count."""

MAX_ENTRIES = 64_000_000
"""Most ``(cell, box)`` entries in all (about 3 GB of working arrays), whatever the face count."""

MAX_PAIRS = 500_000_000
"""Most same-cell candidate pairs in all (about two minutes on one core)."""

TOLERANCE = 1e-10
"""Distances to a plane below this fraction of the pair's size count as on the plane."""

_EDGES = ((0, 1), (1, 2), (2, 0))
_ROLL = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1]])


def self_intersections(
    vertices: ArrayLike, faces: ArrayLike, *, chunk: int = CHUNK_PAIRS
) -> IntArray:
    """Pairs of faces that intersect each other and share no vertex.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Indices into ``vertices``; faces that share a vertex index are never reported (on a
        closed surface neighbours always touch).
    chunk : int
        Candidate pairs tested at a time.

    Returns
    -------
    (k, 2) int
        Face indices ``a < b`` of each intersecting pair, sorted.

    Raises
    ------
    CheckTooLarge
        When the broad phase would exceed :data:`ENTRIES_PER_FACE` or :data:`PAIRS_PER_FACE`.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    triangles = vertices[faces]
    found = [
        pairs[triangle_pairs_intersect(triangles[pairs[:, 0]], triangles[pairs[:, 1]])]
        for pairs in candidate_pairs(triangles, faces, chunk=chunk)
    ]
    if not found:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = np.concatenate(found)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def count_candidates(vertices: ArrayLike, faces: ArrayLike, *, chunk: int = CHUNK_PAIRS) -> int:
    """How many pairs the broad phase hands to the exact test (for benchmarks).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    int
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) < 2:
        return 0
    triangles = vertices[faces]
    return sum(len(pairs) for pairs in candidate_pairs(triangles, faces, chunk=chunk))


def cell_size(triangles: FloatArray) -> float:
    """The edge length of the grid's cubic cells: the median of :math:`\\sqrt{2A}` over faces.

    Parameters
    ----------
    triangles : (m, 3, 3) float

    Returns
    -------
    float
        Positive, at least a millionth of the mesh's extent.
    """
    area = np.linalg.norm(
        np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]), axis=1
    )
    span = float(np.ptp(triangles.reshape(-1, 3), axis=0).max())
    return max(float(np.median(np.sqrt(area))), span * 1e-6, np.finfo(np.float64).tiny)


def cover_boxes(
    triangles: FloatArray, size: float, pieces: Pieces | None = None
) -> tuple[FloatArray, FloatArray, IntArray]:
    r"""Boxes whose union covers every triangle, none much longer than ``size``.

    A triangle whose box is at most ``size`` long is its own box. A larger one, with :math:`A`
    the corner opposite its shortest edge :math:`BC`, is cut into the pieces
    :math:`P(s, u) = A + s\,(B - A + u\,(C - B))` over an :math:`n_s \times n_u` grid of
    :math:`(s, u) \in [0, 1]^2` with :math:`n_s = \lceil \max(|AB|, |AC|) / \text{size} \rceil`
    and :math:`n_u = \lceil |BC| / \text{size} \rceil`; each piece is convex, so the box of its
    four corners covers it. A long, thin triangle gives :math:`n_s` pieces, not
    :math:`n_s^2`.

    Parameters
    ----------
    triangles : (m, 3, 3) float
    size : float
    pieces : optional
        :func:`_pieces` of the same triangles and size, when the caller has it already.

    Returns
    -------
    lower, upper : (p, 3) float
        The boxes: the unsplit triangles' first, in order, then the pieces.
    parent : (p,) int
        The triangle each box covers part of.
    """
    lower, upper = triangles.min(axis=1), triangles.max(axis=1)
    large, small, (apex, b, c), n_s, n_u = pieces or _pieces(triangles, size)
    count = n_s * n_u
    which = np.repeat(np.arange(len(large)), count)
    local = np.arange(len(which)) - np.repeat(np.cumsum(count) - count, count)
    i, j = local // n_u[which], local % n_u[which]
    s0, s1 = i / n_s[which], (i + 1) / n_s[which]
    u0, u1 = j / n_u[which], (j + 1) / n_u[which]
    base, side = (b - apex)[which], (c - b)[which]
    quad = np.stack(
        [
            apex[which] + s[:, None] * (base + u[:, None] * side)
            for s, u in ((s0, u0), (s0, u1), (s1, u0), (s1, u1))
        ],
        axis=1,
    )
    return (
        np.concatenate([lower[small], quad.min(axis=1)]),
        np.concatenate([upper[small], quad.max(axis=1)]),
        np.concatenate([small, large[which]]),
    )


Pieces = tuple[IntArray, IntArray, tuple[FloatArray, FloatArray, FloatArray], IntArray, IntArray]
"""What :func:`_pieces` returns."""


def _pieces(triangles: FloatArray, size: float) -> Pieces:
    """How :func:`cover_boxes` cuts the faces longer than ``size``, without cutting them.

    Returns
    -------
    large, small : int arrays
        Indices of the faces to cut and of those kept whole.
    corners : three (len(large), 3) float
        The cut faces' corners rolled so that the shortest edge runs from the second to the
        third (apex :math:`A`, then :math:`B`, :math:`C`).
    n_s, n_u : (len(large),) int
        Pieces along and across each cut face; ``len(small) + sum(n_s n_u)`` boxes in all.
    """
    lower, upper = triangles.min(axis=1), triangles.max(axis=1)
    long = (upper - lower).max(axis=1) > size
    large, small = np.flatnonzero(long), np.flatnonzero(~long)
    corners = triangles[large]
    lengths = np.linalg.norm(corners[:, _ROLL[:, 1]] - corners[:, _ROLL[:, 0]], axis=2)
    shortest = lengths.argmin(axis=1)
    # Roll so that the shortest edge is B → C: edge e runs from corner e to corner e + 1.
    corners = np.take_along_axis(corners, _ROLL[(shortest + 2) % 3][:, :, None], axis=1)
    apex, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    n_s = np.ceil(np.maximum(_norm(b - apex), _norm(c - apex)) / size).astype(np.int64)
    n_u = np.ceil(_norm(c - b) / size).astype(np.int64).clip(min=1)
    return large, small, (apex, b, c), n_s, n_u


def _norm(vectors: FloatArray) -> FloatArray:
    return np.linalg.norm(vectors, axis=-1)


def candidate_pairs(
    triangles: FloatArray, faces: IntArray, *, chunk: int = CHUNK_PAIRS
) -> Iterator[IntArray]:
    """Broad phase: pairs of triangles whose boxes overlap and which share no vertex.

    Parameters
    ----------
    triangles : (m, 3, 3) float
        Corner coordinates of every face.
    faces : (m, 3) int
        Vertex indices, used to skip pairs sharing a vertex.
    chunk : int
        Largest number of raw (same-cell) pairs expanded at once.

    Yields
    ------
    (k, 2) int
        Face indices ``a < b``; every candidate pair is yielded exactly once (pairs involving a
        split face are collected, de-duplicated and yielded last).
    """
    lower = triangles.min(axis=1)
    upper = triangles.max(axis=1)
    origin = lower.min(axis=0)
    size = cell_size(triangles)
    shifted = triangles - origin
    while True:
        pieces = _pieces(shifted, SPLIT_CELLS * size)
        _, small, _, n_s, n_u = pieces
        boxes = len(small) + int((n_s * n_u).sum())
        dims = np.floor((upper - origin).max(axis=0) / size) + 1
        if boxes <= min(MAX_PIECES * len(triangles), MAX_BOXES) and dims.prod() < 2.0**62:
            break
        size *= 2.0
    # every box takes at least one cell entry: refuse before the boxes are made
    _within_budget("cell entries", boxes, ENTRIES_PER_FACE, len(triangles))
    box_lower, box_upper, parent = cover_boxes(shifted, SPLIT_CELLS * size, pieces)
    del shifted, pieces
    split = np.bincount(parent, minlength=len(triangles)) > 1
    first = np.floor(box_lower / size).astype(np.int64)
    span = np.floor(box_upper / size).astype(np.int64) - first + 1
    dims = dims.astype(np.int64)
    del box_lower, box_upper

    # One (cell, piece) entry per cell each piece's box covers, sorted by cell. ``lowest`` marks
    # the axes along which the cell is the first its box covers: a pair of unsplit faces is in
    # its reference cell (the cell of the lower corner of the two boxes' overlap) exactly when,
    # along every axis, the cell is the first of one of the two boxes.
    count = span.prod(axis=1)
    _within_budget("cell entries", int(count.sum()), ENTRIES_PER_FACE, len(triangles))
    piece = np.repeat(np.arange(len(first)), count)
    local = np.arange(len(piece)) - np.repeat(np.cumsum(count) - count, count)
    sy, sz = span[piece, 1], span[piece, 2]
    step = np.stack([local // (sy * sz), (local // sz) % sy, local % sz], axis=1)
    del local, sy, sz
    cell = first[piece] + step
    key = (cell[:, 0] * dims[1] + cell[:, 1]) * dims[2] + cell[:, 2]
    lowest = ((step == 0) * np.array([1, 2, 4], dtype=np.uint8)).sum(axis=1, dtype=np.uint8)
    lowest[split[parent[piece]]] = 8
    del cell, step
    order = np.argsort(key, kind="stable")
    key, owner, lowest = key[order], parent[piece[order]], lowest[order]
    del order, piece

    # Entry e, j-th of a run of c equal cells, pairs with the c - 1 - j entries after it.
    starts = np.flatnonzero(np.r_[True, key[1:] != key[:-1]])
    sizes = np.diff(np.r_[starts, len(key)])
    run = np.repeat(np.arange(len(starts)), sizes)
    after = sizes[run] - 1 - (np.arange(len(key)) - starts[run])
    del run, key
    total = np.cumsum(after)
    _within_budget(
        "candidate pairs", int(total[-1]) if len(total) else 0, PAIRS_PER_FACE, len(triangles)
    )

    begin, pending = 0, []
    while begin < len(owner):
        done = total[begin - 1] if begin else 0
        end = max(int(np.searchsorted(total, done + chunk, side="right")), begin + 1)
        counts = after[begin:end]
        left = np.repeat(np.arange(begin, end), counts)
        right = left + 1 + np.arange(len(left)) - np.repeat(np.cumsum(counts) - counts, counts)
        flags = lowest[left] | lowest[right]
        keep = (flags == 7) | (flags >= 8)
        left, right, repeated = left[keep], right[keep], flags[keep] >= 8
        pairs = _filter(owner[left], owner[right], faces, lower, upper)
        once = pairs[~repeated[pairs[:, 2]], :2] if len(pairs) else pairs[:, :2]
        if len(once):
            yield once
        if len(pairs):
            twice = pairs[repeated[pairs[:, 2]]]
            pending.append(np.unique(twice[:, 0] * len(faces) + twice[:, 1]))
        begin = end
    if pending:
        keys = np.unique(np.concatenate(pending))
        if len(keys):
            yield np.stack([keys // len(faces), keys % len(faces)], axis=1)


def _within_budget(what: str, needed: int, per_face: int, faces: int) -> None:
    """Raise :class:`CheckTooLarge` when the broad phase would exceed its budget.

    Very slender triangles (many segments around a joint, few samples along it) or crowded ones
    (an inner wall of almost zero radius) make a uniform grid either very fine or very full; the
    budget keeps the test's time and memory bounded.
    """
    allowed = min(
        per_face * faces + BUDGET_FLOOR, MAX_ENTRIES if what == "cell entries" else MAX_PAIRS
    )
    if needed > allowed:
        raise CheckTooLarge(
            f"the self-intersection test would need {needed:,} {what} for {faces:,} triangles "
            f"(budget {allowed:,}): the triangles are too slender or too crowded (e.g. a nearly "
            "collapsed inner wall); use fewer segments, more samples or a thinner wall, or skip "
            "the test with --no-self-check (unsafe)"
        )


def _filter(
    a: IntArray, b: IntArray, faces: IntArray, lower: FloatArray, upper: FloatArray
) -> IntArray:
    """Pairs ``(min, max, position)`` of distinct faces, no shared vertex, boxes overlapping."""
    position = np.arange(len(a))
    corners_a, corners_b = faces[a].T, faces[b].T
    shared = a == b
    for i in range(3):
        for j in range(3):
            shared |= corners_a[i] == corners_b[j]
    keep = ~shared
    a, b, position = a[keep], b[keep], position[keep]
    keep = np.ones(len(a), dtype=bool)
    for axis in range(3):
        keep &= np.maximum(lower[a, axis], lower[b, axis]) <= np.minimum(
            upper[a, axis], upper[b, axis]
        )
    a, b, position = a[keep], b[keep], position[keep]
    return np.stack([np.minimum(a, b), np.maximum(a, b), position], axis=1)


def triangle_pairs_intersect(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Narrow phase: whether triangle ``p[i]`` intersects triangle ``q[i]``, for every ``i``.

    Parameters
    ----------
    p, q : (k, 3, 3) float
        Corner coordinates of the two triangles of each pair.

    Returns
    -------
    (k,) bool
        True where they share at least one point (touching included).
    """
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    result = np.zeros(len(p), dtype=bool)
    if not len(p):
        return result
    normal_p = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normal_q = np.cross(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0])
    scale = np.maximum(np.ptp(p, axis=1).max(axis=1), np.ptp(q, axis=1).max(axis=1))
    dist_q = _plane_distances(normal_p, p[:, 0], q, scale)
    dist_p = _plane_distances(normal_q, q[:, 0], p, scale)
    apart = _one_side(dist_q) | _one_side(dist_p)
    coplanar = ~apart & ((dist_q == 0).all(axis=1) | (dist_p == 0).all(axis=1))
    crossing = ~apart & ~coplanar

    index = np.flatnonzero(crossing)
    if len(index):
        direction = np.cross(normal_p[index], normal_q[index])
        low_p, high_p = _interval(p[index], dist_p[index], direction)
        low_q, high_q = _interval(q[index], dist_q[index], direction)
        result[index] = np.maximum(low_p, low_q) <= np.minimum(high_p, high_q)
    index = np.flatnonzero(coplanar)
    if len(index):
        result[index] = _coplanar_intersect(p[index], q[index], normal_p[index])
    return result


def _plane_distances(
    normal: FloatArray, point: FloatArray, triangles: FloatArray, scale: FloatArray
) -> FloatArray:
    """Signed distances (times ``|normal|``) of ``triangles``' corners, near-zero snapped."""
    distance = np.einsum("kj,kij->ki", normal, triangles - point[:, None, :])
    tolerance = TOLERANCE * np.linalg.norm(normal, axis=1) * scale
    return np.where(np.abs(distance) <= tolerance[:, None], 0.0, distance)


def _one_side(distance: FloatArray) -> np.ndarray:
    return (distance > 0).all(axis=1) | (distance < 0).all(axis=1)


def _interval(
    triangles: FloatArray, distance: FloatArray, direction: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The interval of ``direction · x`` where each triangle crosses the other's plane."""
    projected = np.einsum("kij,kj->ki", triangles, direction)
    on_plane = distance == 0
    candidates = [np.where(on_plane[:, i], projected[:, i], np.nan) for i in range(3)]
    for i, j in _EDGES:
        di, dj = distance[:, i], distance[:, j]
        crosses = di * dj < 0
        denominator = np.where(crosses, di - dj, 1.0)
        t = projected[:, i] + (projected[:, j] - projected[:, i]) * (di / denominator)
        candidates.append(np.where(crosses, t, np.nan))
    stacked = np.stack(candidates, axis=1)
    low = np.where(np.isnan(stacked), np.inf, stacked).min(axis=1)
    high = np.where(np.isnan(stacked), -np.inf, stacked).max(axis=1)
    return low, high


def _coplanar_intersect(p: FloatArray, q: FloatArray, normal: FloatArray) -> np.ndarray:
    """Coplanar pairs: an edge crossing an edge, or a corner of one inside the other."""
    drop = np.abs(normal).argmax(axis=1)
    keep = np.array([[1, 2], [0, 2], [0, 1]])[drop]
    p2 = np.take_along_axis(p, keep[:, None, :], axis=2)
    q2 = np.take_along_axis(q, keep[:, None, :], axis=2)
    hit = _inside(p2[:, 0], q2) | _inside(q2[:, 0], p2)
    for i, j in _EDGES:
        for k, m in _EDGES:
            hit |= _segments_meet(p2[:, i], p2[:, j], q2[:, k], q2[:, m])
    return hit


def _orient(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """Twice the signed area of the 2-D triangles ``a, b, c``, each ``(k, 2)``."""
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def _inside(point: FloatArray, triangle: FloatArray) -> np.ndarray:
    """Whether 2-D ``point`` ``(k, 2)`` lies in (or on) 2-D ``triangle`` ``(k, 3, 2)``."""
    signs = np.stack([_orient(triangle[:, i], triangle[:, j], point) for i, j in _EDGES], axis=1)
    return (signs >= 0).all(axis=1) | (signs <= 0).all(axis=1)


def _segments_meet(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> np.ndarray:
    """Whether 2-D segments ``ab`` and ``cd`` share a point (collinear overlap included)."""
    boxes = ((np.minimum(a, b) <= np.maximum(c, d)) & (np.minimum(c, d) <= np.maximum(a, b))).all(
        axis=1
    )
    straddle_cd = _orient(a, b, c) * _orient(a, b, d) <= 0
    straddle_ab = _orient(c, d, a) * _orient(c, d, b) <= 0
    return boxes & straddle_cd & straddle_ab
