"""The far field of the structured certificate: patch pairs not in a common window.

Far patch pairs (and pairs of patches of different grids) are apart if their axis-aligned boxes
are, or else their oriented boxes (axes: cone axis, along the rows, their cross product;
15-axis separating-axis test, :func:`separated`). The rest are split into smaller blocks until
their boxes part or they hold at most :data:`LEAF_QUADS` quads, whose face pairs go to the exact
test (:func:`refine`). See :mod:`~tubejoin.checks.structured` for the argument.
"""

from __future__ import annotations

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .patches import Patches, patch_coordinates

LEAF_QUADS = 4
"""Far blocks are split until both have at most this many quads; their face pairs are tested."""

REFINE_WORK = 4
"""Refining far blocks stops (their faces become uncleared) past this many times the grids'
vertex count of box work, or node pairs, in one level."""

ALL_PAIRS_PATCHES = 512
"""Up to this many patches, every far pair is listed once per layout (cached) and their boxes
compared directly, instead of the tree of :func:`~.broad.box_pairs`."""


def are_far(
    i: IntArray,
    j: IntArray,
    owner: IntArray,
    row: IntArray,
    column: IntArray,
    rows: IntArray,
    columns: IntArray,
    apex: IntArray,
    cut: list[Patches] | tuple[Patches, ...],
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
    # :func:`unproven_fans` proved (or uncleared) the fan
    return keep & ((apex[i] < 0) | (apex[i] != apex[j]))


_FAR_CACHE: dict[tuple, tuple[tuple[Patches, ...], IntArray, IntArray]] = {}


def far_candidates(cut: tuple[Patches, ...], count: int) -> tuple[IntArray, IntArray]:
    """Every far patch pair of a small layout (cached per grids and patch bounds)."""
    key = tuple((id(p.grid), p.row_bounds.tobytes(), p.column_bounds.tobytes()) for p in cut)
    known = _FAR_CACHE.get(key)
    if known is not None and all(a.grid is b.grid for a, b in zip(known[0], cut, strict=True)):
        return known[1], known[2]
    coordinates = [patch_coordinates(p) for p in cut]
    row, column, rows, columns, apex = (np.concatenate(x) for x in zip(*coordinates, strict=True))
    owner = np.repeat(np.arange(len(cut)), [len(c[0]) for c in coordinates])
    i, j = np.triu_indices(count, k=1)
    keep = are_far(i, j, owner, row, column, rows, columns, apex, cut)
    if len(_FAR_CACHE) > 32:
        _FAR_CACHE.clear()
    _FAR_CACHE[key] = (cut, i[keep], j[keep])
    return i[keep], j[keep]


def _cross(u: FloatArray, v: FloatArray) -> FloatArray:
    out = np.empty(np.broadcast_shapes(u.shape, v.shape))
    np.multiply(u[..., 1], v[..., 2], out=out[..., 0])
    out[..., 0] -= u[..., 2] * v[..., 1]
    np.multiply(u[..., 2], v[..., 0], out=out[..., 1])
    out[..., 1] -= u[..., 0] * v[..., 2]
    np.multiply(u[..., 0], v[..., 1], out=out[..., 2])
    out[..., 2] -= u[..., 1] * v[..., 0]
    return out


def _node_points(cut: list[Patches], nodes: IntArray) -> FloatArray:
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


def oriented_boxes(
    cut: list[Patches], nodes: IntArray, axis: FloatArray, need: BoolArray, pad: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Oriented boxes of the patches ``need``: frames (rows u, v, w), centres, half sizes."""
    count = len(nodes)
    frame = np.tile(np.eye(3), (count, 1, 1))
    center = np.zeros((count, 3))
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
    center[index] = np.einsum("kj,kji->ki", (low + high) / 2, f)
    half[index] = (high - low) / 2 + pad
    return frame, center, half


def apart_along_axes(
    cut: list[Patches], nodes: IntArray, axis: FloatArray, i: IntArray, j: IntArray, pad: float
) -> BoolArray:
    r"""Patch pairs ``(i, j)`` whose vertices, projected on the cone axis of either patch, fill
    intervals more than ``2 pad`` apart: every face of a patch lies in the convex hull of its
    vertices, so those pairs are apart.

    The oriented boxes of :func:`separated` are loose across a hollow tube's wall: an outer and
    an inner patch a column apart touch one plane through the tube's axis, and no box face
    parts them, while on the outer patch's axis :math:`a` the outer wall is at
    :math:`\ge R \cos(\phi/2)` and the inner one at :math:`\le r \cos(\phi/2)` (:math:`\phi`
    a patch column's angle). The projections' rounding (a few ulps of the coordinates) is far
    below ``pad``.

    Parameters
    ----------
    cut : list of Patches
    nodes : (p, 5) int
        Every patch as a block ``(grid, r0, r1, c0, c1)``.
    axis : (p, 3) float
        Unit cone axes (zero where a patch has none: such a pair is never apart here).
    i, j : (k,) int
        The pairs.
    pad : float

    Returns
    -------
    (k,) bool
    """
    used = np.zeros(len(nodes), dtype=bool)
    used[i] = used[j] = True
    need = np.flatnonzero(used)
    where = np.zeros(len(nodes), dtype=np.int64)
    where[need] = np.arange(len(need))
    points = _node_points(cut, nodes[need])  # (n, P, 3), padded by repeating a vertex
    first, second = points[where[i]], points[where[j]]
    apart = np.zeros(len(i), dtype=bool)
    for direction in (axis[i], axis[j]):
        a = np.einsum("kpc,kc->kp", first, direction)
        b = np.einsum("kpc,kc->kp", second, direction)
        apart |= (a.max(axis=1) + 2 * pad < b.min(axis=1)) | (
            b.max(axis=1) + 2 * pad < a.min(axis=1)
        )
    return apart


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


def _block_faces(cut: list[Patches], nodes: IntArray) -> IntArray:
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


def refine(
    pairs: list[IntArray],
    uncleared: BoolArray,
    cut: list[Patches],
    first: IntArray,
    second: IntArray,
    pad: float,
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
            pairs.append(np.stack([a[keep], b[keep]], axis=1))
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
            _give_up(uncleared, cut, a, b)
            return
        distinct, which = _distinct(np.concatenate([a, b]))
        sizes = (distinct[:, 2] - distinct[:, 1] + 1) * (distinct[:, 4] - distinct[:, 3] + 1)
        if int(sizes.sum()) > budget:
            _give_up(uncleared, cut, a, b)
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


def _give_up(uncleared: BoolArray, cut: list[Patches], a: IntArray, b: IntArray) -> None:
    """Mark the faces of blocks ``a`` and ``b`` ``(n, 5)`` uncleared."""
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
            uncleared[ids[ids >= 0]] = True


_I1 = np.array([1, 2, 0])
_I2 = np.array([2, 0, 1])


def separated(
    frame_a: FloatArray,
    half_a: FloatArray,
    center_a: FloatArray,
    frame_b: FloatArray,
    half_b: FloatArray,
    center_b: FloatArray,
) -> BoolArray:
    """15-axis separating-axis test of oriented boxes; True where surely apart."""
    rotation = frame_a @ frame_b.transpose(0, 2, 1)
    absolute = np.abs(rotation) + 1e-12
    t = (frame_a @ (center_b - center_a)[:, :, None])[:, :, 0]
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
