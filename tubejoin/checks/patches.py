"""A declared grid cut into patches, and each patch's normal cone and axis-aligned box.

Patches are blocks of quads: :data:`PATCH_COLUMNS` patch columns, rows about as long as the
columns are wide and turning at most :data:`MAX_TURN` across two of them, cut at the grid's
``bands`` (:func:`cut_patches`). The cones bound the normals of every face a quad may hold,
widened by each normal's rounding bound (:data:`NORMAL_ROUNDING`); see
:mod:`~tubejoin.checks.structured` for the argument they serve.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..typed import FloatArray, IntArray
from .structure import Grid

PATCH_COLUMNS = 8
"""Patch columns per periodic grid (at least 3, so that a window of two is a disk)."""

PATCH_COLUMNS_LARGE = 16
"""Patch columns of grids with more than :data:`LARGE_QUADS` quads."""

LARGE_QUADS = 10_000

MAX_TURN = math.radians(40.0)
"""Most turning of the rows' direction across a window's two patch rows (sets patch heights)."""

NORMAL_ROUNDING = 1e-13
"""Bound on a computed unit normal's direction error, times :math:`|e_1| |e_2| / |n|`."""


@dataclass
class Patches:
    """One grid cut into patches, with its coordinates."""

    grid: Grid
    points: FloatArray  # (R, C, 3) coordinates of grid.vertices
    row_bounds: IntArray  # (Rp + 1,) quad rows
    column_bounds: IntArray  # (Cp + 1,) quad columns

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.row_bounds) - 1, len(self.column_bounds) - 1


def patch_coordinates(patches: Patches) -> tuple[np.ndarray, ...]:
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


def patch_quads(
    cut: list[Patches], first_patch: IntArray, owner: IntArray, index: IntArray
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


def cut_patches(vertices: FloatArray, grid: Grid) -> Patches | None:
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
    return Patches(grid, points, row_bounds_array, column_bounds)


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


CHUNK_QUADS = 1 << 16
"""Quads of the patch rows handled at a time by :func:`cones_and_boxes` (bounds temporaries)."""


def cones_and_boxes(patches: Patches) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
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


def _cone_rows(patches: Patches, begin: int, end: int) -> tuple[np.ndarray, ...]:
    """:func:`cones_and_boxes` for patch rows ``begin:end`` (coordinates component by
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
