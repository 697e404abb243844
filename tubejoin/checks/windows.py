r"""The near field of the structured certificate: windows of 2 × 2 patches proved embedded.

A window is proved one-to-one onto a plane when its patches' normal cones share a direction
:math:`v` with :math:`n \cdot v > 0` (:data:`CONE_MARGIN` short of 90°) and its boundary,
projected along :math:`v`, is star-shaped about its mean point and winds once, or about the
vertex its four patches share (a window beside a hollow tube's rim, whose projection bends round
that corner), else a simple anticlockwise polygon (:func:`_simple`). Any centre serves: a
closed polygon whose every edge turns strictly anticlockwise about a point and which winds once
round it is simple. Fans around a collapsed row's vertex, whose sectors
far apart lie in no common window, are proved by their own sweep test (:func:`unproven_fans`).
See :mod:`~tubejoin.checks.structured` for the argument.
"""

from __future__ import annotations

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .patches import Patches
from .predicates import orient2d
from .structure import Grid

CONE_MARGIN = 1e-6
"""Radians kept between a window's cone bound and 90°."""

STAR_MARGIN = 1e-9
"""Least sine of each boundary edge's turn about the window's centre."""

CENTRE_GAP = 1e-5
"""Least distance of boundary points from the centre, as a fraction of the window's size."""


def unproven_fans(vertices: FloatArray, grid: Grid) -> IntArray:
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
            center = np.broadcast_to(apex[keep], (len(ring), 2))
            first, last = corners[:, keep], ahead[:, keep]
            turn = orient2d(center, first, last).astype(np.int64)
            sense = turn[0]
            good = bool(sense != 0 and (turn == sense).all())
            end = len(ring) - 1 if grid.periodic_columns else len(ring)
            if good and end > 1:
                # only sectors 1 … end - 1 are asked (sector 0 starts on the ray, a closed
                # fan's last ends on it: their exact zeros would send them to the slow path)
                inner, ahead_of = first[1:end], last[1:end]
                start = np.broadcast_to(first[0], inner.shape)
                middle = center[1:end]
                inside = (orient2d(middle, inner, start) * sense >= 0) & (
                    orient2d(middle, start, ahead_of) * sense >= 0
                )
                good = not inside.any()
            if not good:
                fan = quads[quad_row]
                failed.append(fan[fan >= 0])
    return np.concatenate(failed) if failed else np.zeros(0, dtype=np.int64)


def _windows(patches: Patches) -> tuple[IntArray, IntArray]:
    """Lower-left patch (row, column) of every window."""
    rp, cp = patches.shape
    grid = patches.grid
    rows = np.arange(rp if grid.periodic_rows else max(rp - 1, 1))
    columns = np.arange(cp if grid.periodic_columns else max(cp - 1, 1))
    r, c = np.meshgrid(rows, columns, indexing="ij")
    return r.ravel(), c.ravel()


def failed_windows(
    vertices: FloatArray,
    patches: Patches,
    axis: FloatArray,
    cos_theta: FloatArray,
    *,
    middle: bool = True,
) -> BoolArray:
    """Per patch: whether it belongs to a window that is not proved embedded (``middle``:
    trying the star test about the window's middle vertex too)."""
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
        ok[index] = _star(vertices, _loops(patches), index, direction[index], middle)
    failed = np.zeros(rp * cp, dtype=bool)
    failed[members[~ok].ravel()] = True
    return failed


def _boundary(patches: Patches, r: IntArray, c: IntArray) -> tuple[IntArray, BoolArray]:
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


def _loops(patches: Patches) -> tuple[Grid, IntArray, IntArray, BoolArray, IntArray]:
    """Every window's boundary: vertex ids, each one's successor, the entries to skip
    (padding, repeats of a collapsed row), and the vertex its four patches share (its middle;
    on the boundary of a window one patch tall) — layout only, cached per grid and patch
    bounds."""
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
    rows, columns = patches.grid.vertices.shape
    middle = patches.grid.vertices[
        patches.row_bounds[r + 1] % rows, patches.column_bounds[c + 1] % columns
    ]
    if len(_LOOPS) > 32:
        _LOOPS.clear()
    _LOOPS[key] = (patches.grid, ids, following, skip, middle)
    return _LOOPS[key]


def _star(
    vertices: FloatArray,
    loops: tuple,
    index: IntArray,
    direction: FloatArray,
    middle_too: bool = True,
) -> BoolArray:
    """Windows ``index`` whose boundary, projected along ``direction``, is star-shaped about its
    mean or its middle vertex and winds once (else simple, :func:`_simple`)."""
    _, ids, following, skip, middle = loops
    ids, following, skip, middle = ids[index], following[index], skip[index], middle[index]
    reference = np.where(np.abs(direction[:, :1]) < 0.6, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(direction, reference)
    e1 /= np.sqrt((e1 * e1).sum(axis=1))[:, None]
    e2 = np.cross(direction, e1)  # e1 × e2 = direction: faces with n · v > 0 turn anticlockwise
    basis = np.stack([e1, e2], axis=2)  # (W, 3, 2)
    origin = vertices[ids[:, 0]][:, None, :]

    def plane(which: IntArray) -> FloatArray:
        return (vertices[which] - origin) @ basis

    xy, ahead = plane(ids), plane(following)
    ok = _star_about(xy, ahead, skip)
    if middle_too and not ok.all():
        bad = np.flatnonzero(~ok)
        center = (vertices[middle[bad]][:, None, :] - origin[bad]) @ basis[bad]
        ok[bad] = _star_about(xy[bad], ahead[bad], skip[bad], center[:, 0])
    if not ok.all():
        bad = np.flatnonzero(~ok)
        ok[bad] = _simple(xy[bad], skip[bad])
    return ok


def _star_about(
    xy: FloatArray, following: FloatArray, skip: BoolArray, center: FloatArray | None = None
) -> BoolArray:
    """Loops (points ``xy`` and their successors) star-shaped about ``center`` ``(W, 2)``
    (default: their mean), winding once; a centre closer to a boundary point than
    :data:`CENTRE_GAP` of the window's size proves nothing."""
    if center is None:
        weight = (~skip).astype(float)
        center = (xy * weight[..., None]).sum(axis=1) / weight.sum(axis=1)[:, None]
    a = xy - center[:, None, :]
    b = following - center[:, None, :]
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
    center = (points * real[..., None]).sum(axis=1) / count[:, None]
    scale = np.where(real, np.abs(points - center[:, None, :]).max(axis=2), 0.0).max(axis=1)
    margin = (SIMPLE_MARGIN * scale * scale)[:, None]
    ax, ay = start[..., 0] - center[:, None, 0], start[..., 1] - center[:, None, 1]
    bx, by = end[..., 0] - center[:, None, 0], end[..., 1] - center[:, None, 1]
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
