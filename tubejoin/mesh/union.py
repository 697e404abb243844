r"""The boolean union of a fitting's textured solids, its texture coordinates carried through.

Each solid goes to manifold3d with five properties per vertex copy, :math:`(x, y, z, u, v)`: the
copies are those :func:`~tubejoin.exchange.texture.split_for_shading` makes of the part's texture
layout (a vertex on a seam, a cap's edge or a loop's closing ring has one copy per side), tied
to one position by manifold3d's merge vectors, so the solid is the same closed manifold as
without them. A boolean keeps the properties of every surviving corner and interpolates them
barycentrically, within the face it cuts, at every new vertex; so each face of the union has the
texture coordinates of the part surface it lies on, and the faces the union cuts interpolate
them. Properties change neither positions nor triangles: the union's triangles are those of the
same boolean without them, in the same order (measured on every fitting of the digest corpus).

The union's vertices are the property copies merged back by the merge vectors (one per
position, in the order of their first copy); its texture is the per-corner :math:`(u, v)` of each
face (a :class:`~tubejoin.exchange.texture.CornerTexture`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..checks import as_stored
from ..exchange.texture import TextureLayout, split_for_shading
from ..typed import FloatArray, IntArray

PROPERTIES = 5
"""Properties per vertex copy: position and texture coordinate."""


@dataclass(frozen=True, eq=False)
class UnionMesh:
    """A boolean's result.

    Attributes
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    ids : (m,) int
        Face ids carried through (the parts' smoothing groups, offset per part).
    uv : (m, 3, 2) float
        Texture coordinate of each face's corners.
    """

    vertices: FloatArray
    faces: IntArray
    ids: IntArray
    uv: FloatArray


def textured_solid(
    vertices: FloatArray,
    faces: IntArray,
    groups: IntArray,
    texture: TextureLayout,
    *,
    face_ids: IntArray | None = None,
) -> Any:
    """A ``manifold3d.Manifold`` whose vertex copies carry :math:`(u, v)`.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int
        Smoothing groups, as ``texture`` numbers them.
    texture : TextureLayout
    face_ids : (m,) int, optional
        Carried through booleans; default ``groups``.

    Raises
    ------
    ValueError
        When manifold3d does not take the mesh as an oriented 2-manifold: a caller's bug.
    """
    shaded = split_for_shading(vertices, faces, groups, texture)
    assert shaded.uv is not None
    properties = np.hstack([np.asarray(vertices, dtype=np.float64)[shaded.source], shaded.uv])
    ids = groups if face_ids is None else face_ids
    return property_solid(properties, shaded.faces, shaded.source, ids)


def property_solid(
    properties: FloatArray, faces: IntArray, source: IntArray, face_ids: IntArray
) -> Any:
    """A ``manifold3d.Manifold`` of vertex copies ``properties (p, 5)`` and ``faces (m, 3)`` into
    them, copy ``i`` at the position of vertex ``source[i]`` (merged to that vertex's first
    copy)."""
    import manifold3d

    first = np.full(int(source.max(initial=-1)) + 1, len(source), dtype=np.int64)
    np.minimum.at(first, source, np.arange(len(source)))
    merged = np.flatnonzero(first[source] != np.arange(len(source)))
    mesh = manifold3d.Mesh64(
        vert_properties=np.ascontiguousarray(properties, dtype=np.float64),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint64),
        merge_from_vert=merged.astype(np.uint64),
        merge_to_vert=first[source[merged]].astype(np.uint64),
        face_id=np.ascontiguousarray(face_ids, dtype=np.uint64),
    )
    solid = manifold3d.Manifold(mesh)
    if solid.status() != manifold3d.Error.NoError:
        raise ValueError(f"not a valid manifold: manifold3d status {solid.status().name}")
    return solid


def union_mesh(solids: list[Any], bores: list[Any]) -> UnionMesh:
    """``∪ solids − ∪ bores`` (each made by :func:`textured_solid`), merged back to positions."""
    import manifold3d

    union = manifold3d.Manifold.batch_boolean(solids, manifold3d.OpType.Add)
    if bores:
        union = union - manifold3d.Manifold.batch_boolean(bores, manifold3d.OpType.Add)
    return unpack(union)


def unpack(solid: Any) -> UnionMesh:
    """A manifold's vertex copies merged back to one vertex per position (merge vectors), each
    face's corners keeping their copy's :math:`(u, v)`."""
    mesh = solid.to_mesh64()
    properties = np.array(mesh.vert_properties, dtype=np.float64).reshape(-1, PROPERTIES)
    corners = np.array(mesh.tri_verts, dtype=np.int64).reshape(-1, 3)
    target = np.arange(len(properties))
    merged_from = np.array(mesh.merge_from_vert, dtype=np.int64)
    target[merged_from] = np.array(mesh.merge_to_vert, dtype=np.int64)
    kept, vertex_of = np.unique(target, return_inverse=True)
    ids = np.array(mesh.face_id, dtype=np.int64) if mesh.face_id is not None else None
    if ids is None or len(ids) != len(corners):
        ids = np.zeros(len(corners), dtype=np.int64)
    return UnionMesh(
        properties[kept, :3],
        vertex_of.reshape(-1)[corners],
        ids,
        properties[corners, 3:],
    )


SLIVER_TOLERANCES = (0.125, 1.0, 8.0, 64.0)
"""Tolerances tried by :func:`sliver_repairs`, in float32 spacings at the mesh's largest
coordinate: the least change that makes the stored mesh pass its check is kept."""


def sliver_repairs(union: UnionMesh) -> Iterator[UnionMesh]:
    """The union as stored (float32), its slivers collapsed ever more boldly: candidates to check.

    A boolean's sliver triangles can meet their neighbours only at a shared vertex in float64
    and pass through them once rounded to float32 (the stored precision). The rounded mesh is
    simplified by manifold3d (edge collapses that keep it a closed manifold, each moving the
    surface by at most the tolerance), for each tolerance of :data:`SLIVER_TOLERANCES` in turn;
    the caller checks each candidate and keeps the first that passes. Texture coordinates are
    carried as in :func:`union_mesh`.

    Yields
    ------
    UnionMesh
        A simplified mesh (float32 values).
    """
    stored = as_stored(union.vertices)
    spacing = float(np.spacing(np.float32(np.abs(stored).max())))
    corner_keys = np.column_stack([union.faces.reshape(-1), union.uv.reshape(-1, 2)])
    keys, copy_of_corner = np.unique(corner_keys, axis=0, return_inverse=True)
    source = keys[:, 0].astype(np.int64)  # one copy per (vertex, uv) in use
    properties = np.hstack([stored[source], keys[:, 1:]])
    try:
        solid = property_solid(
            properties, copy_of_corner.reshape(union.faces.shape), source, union.ids
        )
    except ValueError:
        return
    if not hasattr(solid, "simplify"):  # manifold3d 3.1 has none: no candidates, the check stands
        return
    for tolerance in SLIVER_TOLERANCES:
        repaired = unpack(solid.simplify(tolerance * spacing))
        if len(repaired.faces):
            yield UnionMesh(
                as_stored(repaired.vertices), repaired.faces, repaired.ids, repaired.uv
            )
