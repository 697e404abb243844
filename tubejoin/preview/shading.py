r"""The view and the lighting of a preview: orthographic view matrices, crease-aware corner
normals and the intensity of each corner.

The intensity at a corner, interpolated across its face, is

.. math:: I = a + k_h \max(0, n \cdot v) + k_k \max(0, n \cdot \ell)
          + k_s \max(0, n \cdot h)^{p},

with :math:`v` the view direction (toward the viewer), :math:`\ell` the key light (upper left,
in front), :math:`h` the key light's half vector and :math:`n` the corner's normal: the area
weighted vertex normal where it is within :data:`CREASE_DEGREES` of the face normal, else the face
normal (so caps and rims stay flat and walls look smooth).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..geometry.hermite import normalize
from ..typed import FloatArray

MESH_COLOR = (0.55, 0.66, 0.80)
"""Base colour of the surface (a light steel blue), lit by :func:`lighting`."""
CREASE_DEGREES = 35.0
"""Corners whose smoothed normal is further than this from the face normal are shaded flat."""
_SHADING = {"ambient": 0.22, "head": 0.48, "key": 0.38, "specular": 0.18, "shininess": 24.0}

VIEWS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "iso": ((1.0, -1.0, 1.0), (0.0, 0.0, 1.0)),
    "front": ((0.0, -1.0, 0.0), (0.0, 0.0, 1.0)),
    "side": ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0)),
    "top": ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0)),
}
"""View name → (direction toward the viewer, world up hint). ``+z`` is up except from the top."""


def view_matrix(view: str) -> FloatArray:
    """The orthographic view of name ``view``.

    Parameters
    ----------
    view : str
        ``iso``, ``front``, ``side`` or ``top`` (:data:`VIEWS`).

    Returns
    -------
    (3, 3) float
        Rows: screen right, screen up and the direction toward the viewer, so ``points @ M.T``
        gives screen ``x``, ``y`` and a depth that grows toward the viewer.

    Raises
    ------
    ValueError
        For a name not in :data:`VIEWS`.
    """
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r}; expected one of: {', '.join(VIEWS)}")
    toward, up = (np.asarray(v, dtype=np.float64) for v in VIEWS[view])
    toward = normalize(toward)
    right = normalize(np.cross(up, toward))
    return np.stack([right, np.cross(toward, right), toward])


def face_normals(vertices: FloatArray, faces: NDArray[np.integer]) -> FloatArray:
    """Area-weighted (unnormalised) face normals ``(m, 3)`` of outward-wound triangles.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    """
    a, b, c = (vertices[faces[:, i]] for i in range(3))
    return np.cross(b - a, c - a)


def corner_normals(
    vertices: FloatArray, faces: NDArray[np.integer], *, crease_degrees: float = CREASE_DEGREES
) -> FloatArray:
    """Unit shading normal of each face corner.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    crease_degrees : float
        Corners whose vertex normal is more than this off the face normal take the face normal.

    Returns
    -------
    (m, 3, 3) float
        ``[f, i]`` is the normal at corner ``i`` of face ``f``: the area-weighted vertex normal,
        or the face normal where they differ by more than ``crease_degrees``.
    """
    weighted = face_normals(vertices, faces)
    flat = normalize(weighted)
    summed = np.zeros_like(vertices)
    for i in range(3):
        np.add.at(summed, faces[:, i], weighted)
    smooth = normalize(summed)[faces]
    keep = np.einsum("fij,fj->fi", smooth, flat) >= np.cos(np.radians(crease_degrees))
    return np.where(keep[..., None], smooth, flat[:, None, :])


def lighting(normals: FloatArray, matrix: FloatArray) -> FloatArray:
    """Light intensity of unit ``normals`` ``(..., 3)`` seen through view ``matrix`` ``(3, 3)``.

    Parameters
    ----------
    normals : (..., 3) float
        Unit normals.
    matrix : (3, 3) float
        The view (:func:`view_matrix`).

    Returns
    -------
    (...) float
        In ``[0, 1]``; see the module docstring for the formula.
    """
    toward = matrix[2]
    key = normalize(-0.45 * matrix[0] + 0.65 * matrix[1] + 0.6 * toward)
    half = normalize(key + toward)
    s = _SHADING
    head = np.clip(normals @ toward, 0.0, None)
    lit = np.clip(normals @ key, 0.0, None)
    gloss = np.clip(normals @ half, 0.0, None) ** s["shininess"]
    intensity = s["ambient"] + s["head"] * head + s["key"] * lit + s["specular"] * gloss
    return np.clip(intensity, 0.0, 1.0)


def project(points: FloatArray, matrix: FloatArray) -> FloatArray:
    """Screen ``x, y`` ``(k, 2)`` of world ``points`` ``(k, 3)``."""
    return np.reshape(points, (-1, 3)) @ matrix[:2].T


shade = lighting
"""The old name of :func:`lighting`, kept for importers."""
