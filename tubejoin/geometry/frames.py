r"""Ring frames, rotation-minimizing frame transport and ring vertices.

A ring of ``segments`` vertices lies in the plane through ``center`` perpendicular to its travel
tangent :math:`t`. With the frame :math:`u` (the seam, unit, :math:`u \perp t`) and
:math:`v = t \times u`, vertex :math:`k` is

.. math:: c + r\,(\cos\varphi_k\, u + \sin\varphi_k\, v), \qquad \varphi_k = 2\pi k / N,

i.e. counter-clockwise about :math:`t` (right-handed), starting at the seam.

The end ring's :math:`u` is the start ring's :math:`u` carried along the centre curve by a
rotation-minimizing frame (double reflection, Wang, Jüttler, Zheng & Liu 2008, "Computation of
rotation minimizing frames"), then turned by ``twist`` about the end tangent. Carrying the frame
by the single rotation that maps :math:`t_s` onto :math:`t_e` instead is undefined for U-turns
and visibly more twisted for skewed, non-planar joints.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .hermite import normalize

_WORLD_AXES = np.eye(3)
_WORLD_AXES.flags.writeable = False


def default_seam(direction: ArrayLike) -> FloatArray:
    """The seam used when the spec gives none.

    The world axis (x, then y, then z on ties) least aligned with ``direction``, projected into
    the plane perpendicular to it. For ``direction = +z`` this is ``+x``.

    Parameters
    ----------
    direction : (3,) float

    Returns
    -------
    (3,) float
        A unit vector perpendicular to ``direction``.
    """
    t = normalize(direction)
    axis = _WORLD_AXES[int(np.argmin(np.abs(t)))]
    return project_to_plane(axis, t)


def project_to_plane(vector: ArrayLike, normal: ArrayLike) -> FloatArray:
    r"""Unit vector along :math:`w - (w \cdot n) n` (zero if ``vector`` is parallel to ``normal``).

    Parameters
    ----------
    vector : (..., 3) float
    normal : (..., 3) float, unit

    Returns
    -------
    (..., 3) float
    """
    vector = np.asarray(vector, dtype=np.float64)
    normal = np.asarray(normal, dtype=np.float64)
    return normalize(vector - np.sum(vector * normal, axis=-1, keepdims=True) * normal)


def rotate_about(vectors: ArrayLike, axis: ArrayLike, angle: float) -> FloatArray:
    r"""Rotate ``vectors`` by ``angle`` radians counter-clockwise about the unit ``axis``.

    Rodrigues: :math:`v\cos\alpha + (a \times v)\sin\alpha + a (a \cdot v)(1 - \cos\alpha)`.

    Parameters
    ----------
    vectors : (..., 3) float
    axis : (3,) float, unit
    angle : float

    Returns
    -------
    (..., 3) float
    """
    v = np.asarray(vectors, dtype=np.float64)
    a = np.asarray(axis, dtype=np.float64)
    cos, sin = np.cos(angle), np.sin(angle)
    return v * cos + np.cross(a, v) * sin + a * (v @ a)[..., None] * (1.0 - cos)


def minimal_rotation(source: ArrayLike, target: ArrayLike) -> FloatArray:
    """The smallest rotation matrix taking unit ``source`` onto unit ``target``.

    For antiparallel vectors (where it is not unique) a half turn about an axis perpendicular
    to ``source`` (:func:`default_seam`) is returned.

    Parameters
    ----------
    source, target : (3,) float, unit

    Returns
    -------
    (3, 3) float
    """
    a, b = normalize(source), normalize(target)
    axis = np.cross(a, b)
    sin, cos = np.linalg.norm(axis), float(np.dot(a, b))
    if sin < 1e-12:
        if cos > 0:
            return np.eye(3)
        axis = default_seam(a)
    else:
        axis = axis / sin
    angle = np.arctan2(sin, cos)
    return rotate_about(np.eye(3), axis, angle).T


def _reflections(normals: FloatArray) -> FloatArray:
    r"""Householder matrices :math:`I - 2 n n^T / (n \cdot n)`; identity where :math:`n = 0`.

    ``normals``: (n, 3) float → (n, 3, 3) float.
    """
    lengths = np.einsum("ij,ij->i", normals, normals)
    safe = np.where(lengths > 1e-300, lengths, 1.0)
    outer = np.einsum("ij,ik->ijk", normals, normals) * (2.0 / safe)[:, None, None]
    outer[lengths <= 1e-300] = 0.0
    return np.eye(3) - outer


def _cumulative_products(matrices: FloatArray) -> FloatArray:
    """``out[j] = matrices[j] @ … @ matrices[0]`` by a parallel prefix scan (log₂ n steps).

    ``matrices``: (n, 3, 3) float → (n, 3, 3) float.
    """
    scan = matrices.copy()
    shift = 1
    while shift < len(scan):
        scan[shift:] = scan[shift:] @ scan[:-shift]
        shift *= 2
    return scan


def rotation_minimizing_frames(
    points: ArrayLike, tangents: ArrayLike, reference: ArrayLike
) -> FloatArray:
    r"""Carry ``reference`` along a sampled curve by double reflection (Wang et al. 2008).

    For each step :math:`i \to i+1`, with :math:`v_1 = x_{i+1} - x_i`:

    .. math::
        H_1 = I - 2\frac{v_1 v_1^T}{v_1 \cdot v_1}, \quad t_L = H_1 t_i, \quad
        v_2 = t_{i+1} - t_L, \quad H_2 = I - 2\frac{v_2 v_2^T}{v_2 \cdot v_2}, \quad
        r_{i+1} = H_2 H_1 r_i .

    The step matrices are built at once and chained by a prefix scan, so there is no Python
    loop over samples.

    Parameters
    ----------
    points : (n, 3) float
        Curve samples :math:`x_i`.
    tangents : (n, 3) float
        Unit tangents :math:`t_i` at the samples.
    reference : (3,) float
        Unit :math:`r_0 \perp t_0`.

    Returns
    -------
    (n, 3) float
        :math:`r_i`, unit and perpendicular to :math:`t_i`.
    """
    points = np.asarray(points, dtype=np.float64)
    tangents = np.asarray(tangents, dtype=np.float64)
    reference = np.asarray(reference, dtype=np.float64)
    first = _reflections(points[1:] - points[:-1])
    reflected_tangents = np.einsum("ijk,ik->ij", first, tangents[:-1])
    steps = _reflections(tangents[1:] - reflected_tangents) @ first
    carried = np.einsum("ijk,k->ij", _cumulative_products(steps), reference)
    frames = np.concatenate([reference[None], carried])
    return project_to_plane(frames, tangents)


def ring_points(
    center: ArrayLike, tangent: ArrayLike, seam: ArrayLike, radius: float, segments: int
) -> FloatArray:
    r"""The ``segments`` vertices of a ring, counter-clockwise about ``tangent`` from ``seam``.

    Parameters
    ----------
    center : (3,) float
    tangent : (3,) float, unit
        The travel direction through the ring.
    seam : (3,) float, unit, perpendicular to ``tangent``
        Direction of vertex 0 from the centre.
    radius : float
    segments : int

    Returns
    -------
    (segments, 3) float
        ``center + radius (cos φ_k u + sin φ_k v)``, :math:`v = t \times u`,
        :math:`\varphi_k = 2\pi k/N`.
    """
    u = np.asarray(seam, dtype=np.float64)
    v = np.cross(np.asarray(tangent, dtype=np.float64), u)
    angles = 2.0 * np.pi * np.arange(segments) / segments
    return (
        np.asarray(center, dtype=np.float64)
        + radius * np.cos(angles)[:, None] * u
        + radius * np.sin(angles)[:, None] * v
    )
