r"""Texture coordinates and declared grids of a bridged mesh.

**Tubes.** Each tube is textured as a joint's wall (:mod:`tubejoin.exchange.texture`): ``around``
of a ring vertex is its arc-length fraction round its loop from the ring's seam vertex (vertex 0
of the ring), and slice :math:`k` of an interior row :math:`r` of :math:`S` takes

.. math:: a = a_{i_k} + \tfrac{r}{S - 1}\,\big((a_{j_k} - a_{i_k} + \tfrac12) \bmod 1 -
   \tfrac12\big) \pmod 1,

its start and end vertices' fractions blended the short way round; ``along`` is the arc length of
the rows' centroids from the start loop; one texture unit spans the mean of the two loops'
perimeters, so texels are square. A tube between bores, wound inward, has ``around`` mirrored,
:math:`a \mapsto -a \bmod 1`, so its texture is not mirrored seen from inside.

**The input's faces** keep their positions only (bridging reads no texture from the input): they
are projected at the same density onto the coordinate plane of the input's two longest
bounding-box sides :math:`b < c`, :math:`(u, v) = (p_b - \min p_b,\ p_c - \min p_c) / \ell`,
one coordinate per vertex, so the input's vertices are not split and stay first and in order in
every file.

**Grids.** A tube's interior rows are joined by identity strips of one size: a quad grid
periodic round the rows (:func:`~tubejoin.mesh.structure.shape_grids`), declared to the
structured certificate so that only the strips at the loops (staircases onto the input's own
vertices) and the input's faces are tested in general.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ...exchange.texture import CornerTexture, TextureLayout, split_for_shading
from ...typed import FloatArray, IntArray
from ..loft import TubeShape
from ..segment import segment_staircases
from ..structure import shape_grids
from .tubes import Tube


def tube_shape(tube: Tube) -> TubeShape:
    """The tube's rows: its start loop, ``S − 2`` interior rows of one vertex per slice, its end
    loop, with the staircases between (:func:`~tubejoin.mesh.segment.segment_staircases`)."""
    start, end, samples = len(tube.start.ring), len(tube.end.ring), tube.spec.samples
    staircases = segment_staircases(tube.pairs, start, end, samples)
    return TubeShape.of([start, *[tube.slices] * (samples - 2), end], staircases)


def ring_fractions(points: FloatArray) -> tuple[FloatArray, float]:
    """``(n,)`` arc-length fraction of each vertex of a closed ring ``(n, 3)`` from vertex 0,
    and the ring's perimeter."""
    edges = np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1)
    perimeter = float(edges.sum())
    return np.concatenate([[0.0], np.cumsum(edges)[:-1]]) / perimeter, perimeter


def tube_texture(vertices: FloatArray, tube: Tube, index: IntArray) -> TextureLayout:
    """The texture layout of one tube's own vertices ``vertices[index]`` (start ring, interior
    rows, end ring; formulas in the module docstring)."""
    points = vertices[index]
    start_count, end_count = len(tube.start.ring), len(tube.end.ring)
    start_points, end_points = points[:start_count], points[len(points) - end_count :]
    (start_around, start_perimeter), (end_around, end_perimeter) = (
        ring_fractions(start_points),
        ring_fractions(end_points),
    )
    samples, slices = tube.spec.samples, tube.slices
    first, last = start_around[tube.pairs[:, 0]], end_around[tube.pairs[:, 1]]
    turn = (last - first + 0.5) % 1.0 - 0.5
    rows = np.arange(1, samples - 1)[:, None] / (samples - 1)
    interior = ((first + rows * turn) % 1.0).reshape(-1)
    around = np.concatenate([start_around, interior, end_around])
    interior_points = points[start_count : len(points) - end_count].reshape(-1, slices, 3)
    centroids = np.concatenate(
        [start_points.mean(0)[None], interior_points.mean(1), end_points.mean(0)[None]]
    )
    row_along = np.concatenate(
        [[0.0], np.cumsum(np.linalg.norm(np.diff(centroids, axis=0), axis=1))]
    )
    along = np.concatenate(
        [
            np.full(start_count, row_along[0]),
            np.repeat(row_along[1:-1], slices),
            np.full(end_count, row_along[-1]),
        ]
    )
    if tube.inward:
        around = (-around) % 1.0
    tile = (start_perimeter + end_perimeter) / 2.0  # the loops' mean perimeter
    return TextureLayout(around=around, along=along, tile=np.array([tile]))


def plane_texture(vertices: FloatArray, faces: IntArray, tile: float) -> FloatArray:
    """``(m, 3, 2)`` coordinates of the input's faces (see the module docstring)."""
    used = vertices[np.unique(faces)]
    low, extent = used.min(axis=0), np.ptp(used, axis=0)
    axes = np.sort(np.argsort(extent, kind="stable")[1:])
    return ((vertices[faces] - low)[..., axes]) / tile


def bridged_texture(
    vertices: FloatArray,
    faces: IntArray,
    groups: IntArray,
    tubes: Sequence[Tube],
    indices: Sequence[IntArray],
) -> CornerTexture:
    """Per-corner texture coordinates of a bridged mesh: its tubes' walls and its input's faces
    (group 0) projected at the first tube's density.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int
        0 for the input's faces, ``1 + t`` for tube ``t``'s (one block each, in order).
    tubes : sequence of Tube
    indices : sequence of (n_t,) int
        Each tube's vertices in its own order (start ring, interior rows, end ring).
    """
    uv = np.empty((len(faces), 3, 2))
    tiles = []
    for number, (tube, index) in enumerate(zip(tubes, indices, strict=True)):
        block = np.flatnonzero(groups == number + 1)
        layout = tube_texture(vertices, tube, index)
        tiles.append(float(layout.tile[0]))
        local = np.full(len(vertices), -1, dtype=np.int64)
        local[index] = np.arange(len(index))
        shaded = split_for_shading(vertices[index], local[faces[block]], None, layout)
        assert shaded.uv is not None
        uv[block] = shaded.uv[shaded.faces]
    original = np.flatnonzero(groups == 0)
    if len(original):
        uv[original] = plane_texture(vertices, faces[original], tiles[0] if tiles else 1.0)
    return CornerTexture(uv)


def bridged_grids(
    tubes: Sequence[Tube], indices: Sequence[IntArray], offsets: Sequence[int]
) -> Any:
    """The quad grids of every tube's interior rows, in the bridged mesh's numbering
    (:class:`~tubejoin.checks.structured.MeshStructure`).

    Parameters
    ----------
    tubes : sequence of Tube
    indices : sequence of (n_t,) int
        Each tube's vertices in its own order.
    offsets : sequence of int
        Index of each tube's first face.
    """
    from ...checks.structured import MeshStructure

    grids = []
    for tube, index, offset in zip(tubes, indices, offsets, strict=True):
        grids.extend(shape_grids(tube_shape(tube), index, offset, reverse=tube.inward))
    return MeshStructure(tuple(grids))
