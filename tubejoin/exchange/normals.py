"""Vertex normals for shading: smooth within a smoothing group, split between groups.

A joint's wall is smooth while its caps and rims are flat; sharing vertices between them would
average their normals into a dark band along the rim. Exporters that carry normals split every
vertex used by several groups into one copy per group, then sum area-weighted face normals within
each group, weighted by the corner angles (so the triangulation's diagonal does not tilt them).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.hermite import normalize
from ..typed import FloatArray, IntArray


def split_by_groups(
    vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike | None
) -> tuple[FloatArray, IntArray, FloatArray]:
    r"""Split vertices between smoothing groups and give each copy its group's normal.

    The normal of vertex copy :math:`v` is :math:`\operatorname{normalize}\sum_f \alpha_{f,v}
    \hat n_f` over the faces :math:`f` of its group that use it, with :math:`\hat n_f` the unit
    face normal and :math:`\alpha_{f,v}` the face's interior angle at :math:`v`.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int or None
        Smoothing group of each face; ``None`` puts every face in one group.

    Returns
    -------
    vertices : (n', 3) float
        ``n' >= n`` copies, in order of (group, original index).
    faces : (m, 3) int
        Same triangles, indexing the copies.
    normals : (n', 3) float
        Unit vertex normals.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if groups is None:
        keys = faces
    else:
        keys = np.asarray(groups, dtype=np.int64)[:, None] * len(vertices) + faces
    unique_keys, inverse = np.unique(keys.ravel(), return_inverse=True)
    split_faces = inverse.reshape(faces.shape)
    split_vertices = vertices[unique_keys % len(vertices)]
    corners = split_vertices[split_faces]  # (m, 3 corners, 3)
    face_normals = normalize(
        np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    )
    outgoing = normalize(np.roll(corners, -1, axis=1) - corners)
    incoming = normalize(np.roll(corners, 1, axis=1) - corners)
    angles = np.arccos(np.clip(np.einsum("fcj,fcj->fc", outgoing, incoming), -1.0, 1.0))
    weighted = angles[:, :, None] * face_normals[:, None, :]  # (m, 3 corners, 3)
    sums = np.stack(
        [
            np.bincount(
                split_faces.ravel(),
                weights=weighted[..., axis].ravel(),
                minlength=len(split_vertices),
            )
            for axis in range(3)
        ],
        axis=1,
    )
    return split_vertices, split_faces, normalize(sums)
