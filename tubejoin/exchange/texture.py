r"""Texture coordinates and shading vertices: what the mesh stage hands over, and the split.

The mesh stage describes its surface with a :class:`TextureLayout` — per vertex, how far round its
ring and how far along the centre curve it lies; per smoothing group, the length one texture unit
spans and, for flat groups (caps, rims), the plane to project onto. Exporters turn that into
texture coordinates with :func:`split_for_shading`, which also splits vertices where shading or
texture coordinates differ:

* **walls** (groups not in ``planes``): :math:`u = a + w`, :math:`v = s / \ell_g`, with :math:`a
  \in [0, 1)` the vertex's fraction of the way round, :math:`s` its arc length along the centre
  curve and :math:`\ell_g` its group's tile length (the surface's mean circumference, so texels
  are square). :math:`w = 1` for a corner with :math:`a < \tfrac12` of a face whose corners span
  more than half a turn — a face across the seam — so the seam column is duplicated at
  :math:`u = 1` and the texture does not smear backwards across one column of faces;
* **flat groups**: :math:`(u, v) = ((p - o) \cdot \hat a, (p - o) \cdot \hat b) / \ell_g` in the
  group's plane (origin :math:`o`, axes :math:`\hat a, \hat b` with :math:`\hat a \times \hat b`
  the outward normal, so the texture is not mirrored), at the same texel density as the walls.

A closed surface (a loop, whose last ring is its first) also repeats along: its layout gives the
``period`` :math:`L` of ``along`` and, for each vertex of the first ring, the ``around`` it takes
as a corner of the closing ring. A wall face whose corners' ``along`` span more than :math:`L/2`
crosses the closing ring; its corners with ``along`` :math:`< L/2` take :math:`s + L` and their
closing ``around`` (then the seam rule above), so the closing ring is duplicated at
:math:`v = L / \ell_g` and no face stretches back across the loop.

The coordinates follow the OpenGL convention (:math:`v` up, as OBJ's ``vt``); glTF stores
:math:`1 - v` (its origin is the image's top left).

A new mesh layout (other profiles, runs, staircase strips between rings of different vertex
counts) provides ``around`` and ``along`` for every vertex, a tile length for every group and a
plane for every flat group; nothing here assumes rings of equal size. ``around`` must increase in
the direction that makes :math:`\partial p/\partial u \times \partial p/\partial v` point out of
the solid (counter-clockwise about the travel direction on an outer wall, the other way on an
inner one), and faces must span less than half a turn.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..typed import FloatArray, IntArray
from .normals import crease_fans, vertex_normals


@dataclass(frozen=True)
class TextureLayout:
    """What a mesh stage provides for texture coordinates (see the module docstring).

    Attributes
    ----------
    around : (n,) float
        Fraction of the way round the vertex's ring from the seam, in ``[0, 1)``; ignored for
        vertices used only by flat groups.
    along : (n,) float
        Arc length along the centre curve from the mesh's first ring to the vertex's ring, in the
        mesh's units.
    tile : (g,) float
        Length one texture unit spans on each smoothing group ``0 … g - 1``.
    planes : mapping of int to (3, 3) float
        For each flat group, the rows origin :math:`o`, axis :math:`\\hat a` and axis
        :math:`\\hat b` (unit, orthogonal, :math:`\\hat a \\times \\hat b` outward).
    period : float
        For a closed surface, the ``along`` after which its walls repeat (a loop's length); 0
        for an open one.
    closing : (n,) float or None
        With ``period``: the ``around`` each vertex takes as a corner of the closing ring (used
        for the first ring's vertices only).
    """

    around: FloatArray
    along: FloatArray
    tile: FloatArray
    planes: Mapping[int, FloatArray] = field(default_factory=dict)
    period: float = 0.0
    closing: FloatArray | None = None


@dataclass(frozen=True, eq=False)
class CornerTexture:
    """Texture coordinates given per face corner, used as they are: a fitting's union, whose
    faces carry their parts' coordinates through the boolean (:mod:`tubejoin.mesh.union`).

    :func:`split_for_shading` splits a vertex wherever the corners meeting there differ in
    :math:`(u, v)` (a part's seam, a cap's edge), as well as by group and crease.

    Attributes
    ----------
    uv : (m, 3, 2) float
        Each face's corners' :math:`(u, v)` (OpenGL convention).
    """

    uv: FloatArray


@dataclass(frozen=True)
class ShadedMesh:
    """A mesh with one normal and one texture coordinate per vertex copy.

    Attributes
    ----------
    vertices : (n', 3) float
        Copies of the original vertices, one per (group, vertex, seam side) in use.
    faces : (m, 3) int
        The original triangles, indexing the copies.
    normals : (n', 3) float
        Unit vertex normals: smooth within a group (both sides of the seam share theirs).
    uv : (n', 2) float or None
        Texture coordinates (OpenGL convention); ``None`` without a layout.
    source : (n',) int
        The original vertex of each copy.
    """

    vertices: FloatArray
    faces: IntArray
    normals: FloatArray
    uv: FloatArray | None
    source: IntArray


def seam_corners(corner_around: FloatArray, wall: np.ndarray) -> np.ndarray:
    """Corners that take :math:`u = a + 1`: those with :math:`a < 1/2` of wall faces crossing the
    seam.

    Parameters
    ----------
    corner_around : (m, 3) float
        ``around`` of each face's corners.
    wall : (m,) bool
        Faces of wall groups.

    Returns
    -------
    (m, 3) bool
    """
    crossing = wall & (np.ptp(corner_around, axis=1) > 0.5)
    return crossing[:, None] & (corner_around < 0.5)


def closing_corners(layout: TextureLayout, faces: IntArray, wall: np.ndarray) -> np.ndarray:
    """Corners that take :math:`s + L` and their closing ``around``: those with ``along``
    :math:`< L/2` of wall faces crossing a closed surface's closing ring (none when open).

    Parameters
    ----------
    layout : TextureLayout
    faces : (m, 3) int
    wall : (m,) bool
        Faces of wall groups.

    Returns
    -------
    (m, 3) bool
    """
    if layout.period <= 0:
        return np.zeros(faces.shape, dtype=bool)
    corner_along = np.asarray(layout.along, dtype=np.float64)[faces]
    crossing = wall & (np.ptp(corner_along, axis=1) > layout.period / 2.0)
    return crossing[:, None] & (corner_along < layout.period / 2.0)


def corner_around(layout: TextureLayout, faces: IntArray, closing: np.ndarray) -> FloatArray:
    """``around`` of each face's corners ``(m, 3)``: the closing ring's where ``closing``."""
    around = np.asarray(layout.around, dtype=np.float64)[faces]
    if layout.closing is None:
        return around
    return np.where(closing, np.asarray(layout.closing, dtype=np.float64)[faces], around)


def split_for_shading(
    vertices: FloatArray,
    faces: IntArray,
    groups: IntArray | None,
    layout: TextureLayout | CornerTexture | None = None,
    crease: float | None = None,
) -> ShadedMesh:
    """Split vertices between smoothing groups (and across the seam, and creases) and give each
    copy its normal and texture coordinate.

    Normals are :func:`~tubejoin.exchange.normals.vertex_normals` of each group's faces, so a
    wall is smooth and a cap flat; the copies of a seam vertex (round and, on a loop, along)
    share one normal. With
    ``crease``, a group's vertex is split further into its smooth fans
    (:func:`~tubejoin.exchange.normals.crease_fans`), each with the normal of its own faces; a
    mesh without creases sharper than that is split as without it.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int or None
        Smoothing group of each face; ``None`` puts every face in group 0.
    layout : TextureLayout or CornerTexture, optional
        Without it no texture coordinates are made and only groups split vertices.
    crease : float, optional
        Crease angle in degrees; ``None`` splits by groups alone.

    Returns
    -------
    ShadedMesh
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    count = len(vertices)
    face_groups = (
        np.zeros(len(faces), dtype=np.int64)
        if groups is None
        else np.asarray(groups, dtype=np.int64)
    )
    group_vertex = face_groups[:, None] * count + faces  # (m, 3): one key per (group, vertex)
    fans = 1
    if crease is not None:  # one key per (group, vertex, smooth fan)
        fan = crease_fans(vertices, faces, face_groups, crease)
        fans = int(fan.max(initial=0)) + 1
        group_vertex = group_vertex * fans + fan
    if isinstance(layout, CornerTexture):
        return _shade_corners(vertices, faces, group_vertex, fans, layout)
    if layout is None:
        closing = wrapped = np.zeros(faces.shape, dtype=bool)
    else:
        if len(layout.around) != count or len(layout.along) != count:
            raise ValueError(
                f"texture layout of {len(layout.around)} vertices for a mesh of {count}"
            )
        wall = ~np.isin(face_groups, np.fromiter(layout.planes, dtype=np.int64))
        closing = closing_corners(layout, faces, wall)
        wrapped = seam_corners(corner_around(layout, faces, closing), wall)
    sides = closing * 2 + wrapped  # (m, 3): which side of the closing ring and of the seam
    split = split_copies(vertices, faces, group_vertex, sides, 4, fans)
    uv = (
        None
        if layout is None
        else texture_coordinates(
            vertices, layout, split.source, split.group, split.side % 2, split.side // 2 % 2
        )
    )
    return ShadedMesh(vertices[split.source], split.faces, split.normals, uv, split.source)


@dataclass(frozen=True, eq=False)
class VertexCopies:
    faces: IntArray
    source: IntArray
    group: IntArray
    side: IntArray
    normals: FloatArray


def split_copies(
    vertices: FloatArray,
    faces: IntArray,
    group_vertex: IntArray,
    side: IntArray,
    sides: int,
    fans: int,
) -> VertexCopies:
    """One vertex copy per (group, vertex, fan, side) in use, its normal shared by every side.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    group_vertex : (m, 3) int
        Each corner's key :math:`(g n + v) f + \text{fan}` (``fans`` = :math:`f`).
    side : (m, 3) int
        Each corner's side, in ``[0, sides)``.
    sides, fans : int

    Returns
    -------
    VertexCopies
        ``faces`` into the copies; each copy's ``source`` vertex, ``group``, ``side`` and
        ``normals``.
    """
    count = len(vertices)
    keys, inverse = np.unique(group_vertex * sides + side, return_inverse=True)
    split_faces = inverse.reshape(faces.shape)
    owned = keys // sides  # sorted, as ``keys`` is: copies of one (group, vertex) are adjacent
    first = np.concatenate([[True], owned[1:] != owned[:-1]])
    pairs, pair_of_copy = owned[first], np.cumsum(first) - 1
    owners = pairs // fans  # (group, vertex) of each pair
    source = owners[pair_of_copy] % count
    normals = vertex_normals(vertices[owners % count], pair_of_copy[split_faces])[pair_of_copy]
    return VertexCopies(split_faces, source, owners[pair_of_copy] // count, keys % sides, normals)


def _shade_corners(
    vertices: FloatArray,
    faces: IntArray,
    group_vertex: IntArray,
    fans: int,
    layout: CornerTexture,
) -> ShadedMesh:
    """:func:`split_for_shading` of a mesh with per-corner texture coordinates: one copy per
    (group, vertex, fan, :math:`(u, v)`)."""
    uv = np.asarray(layout.uv, dtype=np.float64).reshape(-1, 2)
    if len(uv) != faces.size:
        raise ValueError(f"texture of {len(uv) // 3} faces for a mesh of {len(faces)}")
    corner_uv, uv_of_corner = np.unique(uv, axis=0, return_inverse=True)
    side = uv_of_corner.reshape(faces.shape)
    split = split_copies(vertices, faces, group_vertex, side, len(corner_uv), fans)
    uv_of_copy = corner_uv[split.side]
    return ShadedMesh(vertices[split.source], split.faces, split.normals, uv_of_copy, split.source)


def texture_coordinates(
    vertices: FloatArray,
    layout: TextureLayout,
    source: IntArray,
    group: IntArray,
    wrapped: IntArray,
    closing: IntArray | None = None,
) -> FloatArray:
    """Texture coordinates of vertex copies (formulas in the module docstring).

    Parameters
    ----------
    vertices : (n, 3) float
        The original vertices.
    layout : TextureLayout
    source, group, wrapped : (n',) int
        Each copy's original vertex, smoothing group and seam side (1 for :math:`u = a + 1`).
    closing : (n',) int, optional
        Each copy's side of a closed surface's closing ring (1 for :math:`s + L`).

    Returns
    -------
    (n', 2) float
    """
    tile = np.asarray(layout.tile, dtype=np.float64)[group]
    around = np.asarray(layout.around)[source]
    along = np.asarray(layout.along)[source]
    if layout.closing is not None and closing is not None:
        far = closing.astype(bool)
        around = np.where(far, np.asarray(layout.closing)[source], around)
        along = np.where(far, along + layout.period, along)
    uv = np.stack([around + wrapped, along / tile], axis=1)
    for number, plane in layout.planes.items():
        which = group == number
        origin, axes = np.asarray(plane[0]), np.asarray(plane[1:])
        uv[which] = (vertices[source[which]] - origin) @ axes.T / tile[which, None]
    return uv
