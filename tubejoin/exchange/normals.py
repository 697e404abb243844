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


def vertex_normals(vertices: ArrayLike, faces: ArrayLike) -> FloatArray:
    r"""Angle-weighted vertex normals of a triangle mesh.

    .. math::

        n_v = \operatorname{normalize} \sum_{f \ni v} \alpha_{f,v}\, \hat n_f

    over the faces :math:`f` using vertex :math:`v`, with :math:`\hat n_f` the unit face normal
    and :math:`\alpha_{f,v}` the face's interior angle at :math:`v` (so the triangulation's
    diagonal does not tilt them).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    (n, 3) float
        Unit normals; zero for vertices no face uses.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    corners = vertices[faces]  # (m, 3 corners, 3)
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
                faces.ravel(), weights=weighted[..., axis].ravel(), minlength=len(vertices)
            )
            for axis in range(3)
        ],
        axis=1,
    )
    return normalize(sums)


def split_by_groups(
    vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike | None
) -> tuple[FloatArray, IntArray, FloatArray]:
    """Split vertices between smoothing groups and give each copy its group's normal
    (:func:`vertex_normals` of the group's faces).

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
    from .texture import shade

    shaded = shade(np.asarray(vertices), np.asarray(faces), groups)
    return shaded.vertices, shaded.faces, shaded.normals
