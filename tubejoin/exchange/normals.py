"""Vertex normals for shading: smooth within a smoothing group, split between groups.

A joint's wall is smooth while its caps and rims are flat; sharing vertices between them would
average their normals into a dark band along the rim. Exporters that carry normals split every
vertex used by several groups into one copy per group, then sum area-weighted face normals within
each group.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..hermite import normalize
from ..typed import FloatArray, IntArray


def split_by_groups(
    vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike | None
) -> tuple[FloatArray, IntArray, FloatArray]:
    r"""Split vertices between smoothing groups and give each copy its group's normal.

    The normal of vertex copy :math:`v` is :math:`\operatorname{normalize}\sum_f (b_f - a_f)
    \times (c_f - a_f)` over the faces :math:`f` of its group that use it (area weighted).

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
    corners = split_vertices[split_faces]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    sums = np.zeros_like(split_vertices)
    for corner in range(3):
        for axis in range(3):
            sums[:, axis] += np.bincount(
                split_faces[:, corner], weights=face_normals[:, axis], minlength=len(sums)
            )
    return split_vertices, split_faces, normalize(sums)
