r"""A cut-away: the half of a solid nearer the viewer removed, so the wall profile shows.

The cutting plane holds the point :math:`o` and the axis :math:`a` (a part's standing axis,
:func:`tubejoin.mesh.printing.standing_up`); its normal is the view's direction toward the viewer
:math:`d` made perpendicular to the axis, :math:`n = (d - (d \cdot a)\,a) / \lVert\cdot\rVert`
(the view's right vector when :math:`d \parallel a`). manifold3d keeps
:math:`\{x : n \cdot x \le n \cdot o\}` and closes the cut with flat faces, which are the wall
profile.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray, IntArray
from .shading import view_matrix


def section_normal(axis: ArrayLike, view: str) -> FloatArray:
    """``(3,)`` the unit normal of the cut for ``view`` (see the module docstring)."""
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    right, _, toward = view_matrix(view)
    normal = toward - (toward @ axis) * axis
    if np.linalg.norm(normal) < 1e-6:
        normal = right - (right @ axis) * axis
    return normal / np.linalg.norm(normal)


def cut_away(
    vertices: ArrayLike, faces: ArrayLike, origin: ArrayLike, axis: ArrayLike, view: str
) -> tuple[FloatArray, IntArray]:
    """The solid less its half toward the viewer.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        A closed, outward-wound mesh.
    origin : (3,) float
    axis : (3,) float
    view : str

    Returns
    -------
    vertices : (n', 3) float
    faces : (m', 3) int
    """
    import manifold3d

    normal = section_normal(axis, view)
    mesh = manifold3d.Mesh(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float32),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint32),
    )
    offset = float(-normal @ np.asarray(origin, dtype=np.float64))
    kept = manifold3d.Manifold(mesh).trim_by_plane(tuple(-normal), offset).to_mesh()
    return (
        np.asarray(kept.vert_properties, dtype=np.float64)[:, :3],
        np.asarray(kept.tri_verts, dtype=np.int64).reshape(-1, 3),
    )


def cut_built(built: Any, view: str) -> tuple[FloatArray, IntArray]:
    """A built joint, run or fitting cut away through its start ring's centre along its
    standing axis (:func:`tubejoin.mesh.printing.standing`)."""
    from ..mesh.printing import standing

    origin, axis = standing(built.spec)
    return cut_away(built.vertices, built.faces, origin, axis, view)


def cut_mesh(vertices: ArrayLike, faces: ArrayLike, view: str) -> tuple[FloatArray, IntArray]:
    """A mesh cut away through its bounding box's centre along :math:`+z`."""
    vertices = np.asarray(vertices, dtype=np.float64)
    centre = 0.5 * (vertices.min(axis=0) + vertices.max(axis=0))
    return cut_away(vertices, faces, centre, (0.0, 0.0, 1.0), view)
