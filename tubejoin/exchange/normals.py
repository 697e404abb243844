"""Vertex normals for shading: smooth within a smoothing group, split between groups.

A joint's wall is smooth while its caps and rims are flat; sharing vertices between them would
average their normals into a dark band along the rim. Exporters that carry normals split every
vertex used by several groups into one copy per group, then sum area-weighted face normals within
each group, weighted by the corner angles (so the triangulation's diagonal does not tilt them).

Where a mesh's groups do not follow its creases — a fitting's union, whose walls meet at the
junction in one group — :func:`crease_fans` splits a group's vertex further wherever two of its
faces meet at more than a crease angle, as modelling tools' auto-smooth does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.hermite import normalize
from ..typed import FloatArray, IntArray

CREASE_DEGREES = 10.0
"""The smallest crease angle a fitting's normals split at
(:attr:`tubejoin.mesh.parts.Assembly.crease` widens it for coarse parts). Lower than modelling
tools' usual 30°: a tee's junction fades from 90° at its sides to 0° on top, and every face
beside it whose vertex also touches a gentler part of the crease is averaged across it
(measured on ``samples/tee.yaml``: up to 6.7° between a junction face's exported normals and
its own at 10°, 14° at 20–30°)."""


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


def half_edge_twins(
    vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike
) -> tuple[IntArray, IntArray, FloatArray]:
    r"""Each half-edge's opposite in a face of the same group, and the angle across them.

    Half-edge :math:`3f + k` of face :math:`f` runs from its corner :math:`k` to corner
    :math:`(k + 1) \bmod 3`; its twin runs the other way along the same edge.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Consistently wound triangles (an edge used by more than two faces pairs with one).
    groups : (m,) int

    Returns
    -------
    end : (3m,) int
        The corner each half-edge runs to.
    twin : (3m,) int
        Its twin, or −1 for a boundary edge or one whose twin lies in another group.
    cosine : (3m,) float
        :math:`\hat n_f \cdot \hat n_g` of the unit normals of the two faces (1 without a
        twin; 0 where a face is degenerate, so it counts as a crease).
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    groups = np.asarray(groups, dtype=np.int64)
    count, corners = len(vertices), faces.size
    if not corners:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, np.zeros(0)
    points = vertices[faces]
    normals = normalize(np.cross(points[:, 1] - points[:, 0], points[:, 2] - points[:, 0]))
    start = np.arange(corners)
    end = (start // 3) * 3 + (start + 1) % 3
    tail, head = faces.ravel(), faces.ravel()[end]
    order = np.argsort(tail * count + head, kind="stable")
    keys = (tail * count + head)[order]
    wanted = head * count + tail
    found = np.minimum(np.searchsorted(keys, wanted), corners - 1)
    twin = np.where(keys[found] == wanted, order[found], -1)
    face, other = start // 3, np.maximum(twin, 0) // 3
    twin = np.where(groups[face] == groups[other], twin, -1)
    cosine = np.where(twin >= 0, np.einsum("ij,ij->i", normals[face], normals[other]), 1.0)
    return end, twin, cosine


def largest_smooth_angle(vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike) -> float:
    """The largest angle, in degrees, between the normals of two faces of one group that
    share an edge: how sharply a mesh's smooth surfaces turn from face to face (0 for none)."""
    cosine = half_edge_twins(vertices, faces, groups)[2]
    return float(np.degrees(np.arccos(np.clip(cosine.min(initial=1.0), -1.0, 1.0))))


def crease_fans(
    vertices: ArrayLike, faces: ArrayLike, groups: ArrayLike, crease: float
) -> IntArray:
    r"""Which smooth fan of its (group, vertex) each face corner belongs to.

    Two faces of one group that share an edge are smooth across it when their unit normals
    meet at no more than ``crease``: :math:`\hat n_1 \cdot \hat n_2 \ge \cos \theta_c`. The
    corners round a vertex joined by smooth edges form a fan (connected components of the
    corner graph, found by min-label propagation with pointer jumping, each round vectorised;
    the rounds are bounded by the longest fan). Fans are numbered 0, 1, … per (group, vertex)
    in order of their first corner, so a mesh without creases numbers every corner 0.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward-wound triangles sharing vertices (an edge used by more than two faces pairs
        with one of them).
    groups : (m,) int
        Smoothing group of each face; faces of different groups are never smooth together.
    crease : float
        Crease angle :math:`\theta_c` in degrees.

    Returns
    -------
    (m, 3) int
        The fan of each corner.
    """
    faces = np.asarray(faces, dtype=np.int64)
    groups = np.asarray(groups, dtype=np.int64)
    count, corners = len(np.asarray(vertices)), faces.size
    if not corners:
        return np.zeros(faces.shape, dtype=np.int64)
    start = np.arange(corners)
    end, twin, cosine = half_edge_twins(vertices, faces, groups)
    smooth = (twin >= 0) & (cosine >= np.cos(np.radians(crease)))
    # across a smooth half-edge a -> b: this corner at a meets the twin's corner at a (its end),
    # and this corner at b (end) meets the twin's corner at b (its start)
    links = np.concatenate(
        [
            np.stack([start[smooth], end[twin[smooth]]], axis=1),
            np.stack([end[smooth], twin[smooth]], axis=1),
        ]
    )
    label = np.arange(corners)
    while True:
        lowest = np.minimum(label[links[:, 0]], label[links[:, 1]])
        updated = label.copy()
        np.minimum.at(updated, links[:, 0], lowest)
        np.minimum.at(updated, links[:, 1], lowest)
        updated = updated[updated]  # pointer jumping
        if np.array_equal(updated, label):
            break
        label = updated
    # number the fans of each (group, vertex) 0, 1, ... in order of their first corner
    owner = groups[start // 3] * count + faces.ravel()
    pairs, inverse = np.unique(np.stack([owner, label], axis=1), axis=0, return_inverse=True)
    first = np.concatenate([[True], pairs[1:, 0] != pairs[:-1, 0]])
    rank = np.arange(len(pairs)) - np.maximum.accumulate(np.where(first, np.arange(len(pairs)), 0))
    return rank[inverse.reshape(-1)].reshape(faces.shape)
