r"""Texture coordinates and declared grids of a bridged mesh.

**Tubes.** Each tube is textured by its layout (:meth:`~tubejoin.mesh.tube.TubeLayout.texture`,
:func:`~tubejoin.mesh.texturing.given_texture`): ``around`` its loops' arc-length fractions from
their seam vertices, blended the short way round along each slice, ``along`` the arc length of
the rows' centroids, one texture unit the loops' mean perimeter, mirrored between bores.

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

from ...exchange.texture import CornerTexture, split_for_shading
from ...typed import FloatArray, IntArray
from ..structure import shape_grids
from ..tube import TubeLayout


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
    layouts: Sequence[TubeLayout],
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
    layouts : sequence of TubeLayout
        Each tube's (:func:`~.tubes.tube_layout`), whose texture is its wall's
        (:func:`~tubejoin.mesh.texturing.given_texture`).
    indices : sequence of (n_t,) int
        Each tube's vertices in its own order (start ring, interior rows, end ring).
    """
    uv = np.empty((len(faces), 3, 2))
    tiles = []
    for number, (tube, index) in enumerate(zip(layouts, indices, strict=True)):
        block = np.flatnonzero(groups == number + 1)
        layout = tube.texture()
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
    layouts: Sequence[TubeLayout], indices: Sequence[IntArray], offsets: Sequence[int]
) -> Any:
    """The quad grids of every tube's interior rows, in the bridged mesh's numbering
    (:class:`~tubejoin.checks.structured.MeshStructure`).

    Parameters
    ----------
    layouts : sequence of TubeLayout
        Each tube's (:func:`~.tubes.tube_layout`).
    indices : sequence of (n_t,) int
        Each tube's vertices in its own order.
    offsets : sequence of int
        Index of each tube's first face.
    """
    from ...checks.structured import MeshStructure

    grids = []
    for layout, index, offset in zip(layouts, indices, offsets, strict=True):
        shape = layout.outer_tube[1]
        grids.extend(shape_grids(shape, index, offset, reverse=layout.inward))
    return MeshStructure(tuple(grids))
