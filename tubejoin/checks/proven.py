"""Meshes this process's checker found free of self-intersection, and the faces of a later mesh
that are theirs unchanged.

A fitting's union keeps most of its parts' faces as they were: the same three stored vertex
positions. Two such faces of one part were tested against each other when the part was checked,
on exactly those coordinates, so the union's test need not test them again. A builder names the
meshes its faces come from (:attr:`~.structure.MeshStructure.parts`); the checker uses only
those it has itself found free of self-intersection in this process (:func:`remember`, called by
:func:`~.intersect.self_intersections`), recognised by a digest of their stored vertices and
faces. A part named wrongly, changed since, or never checked is only slower — never wrong.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict
from collections.abc import Sequence

import numpy as np

from ..typed import FloatArray, IntArray

CAPACITY = 1024
"""How many proven meshes are remembered (the oldest forgotten first): a batch's workers check
one fitting's parts just before its union."""

MAX_KEYED = 2_000_000
"""Largest mesh (vertices) whose faces are keyed as one int64 (:func:`_face_keys`:
:math:`n^3 < 2^{63}`); a larger one is not used."""

_PROVEN: OrderedDict[bytes, None] = OrderedDict()


def digest(vertices: FloatArray, faces: IntArray) -> bytes:
    """A digest of a mesh's float64 vertices ``(n, 3)`` and int64 faces ``(m, 3)``, shapes
    included."""
    hasher = hashlib.blake2b(digest_size=20)
    arrays = (np.ascontiguousarray(vertices, np.float64), np.ascontiguousarray(faces, np.int64))
    for array in arrays:
        hasher.update(repr(array.shape).encode())
        hasher.update(array.tobytes())
    return hasher.digest()


def remember(vertices: FloatArray, faces: IntArray) -> None:
    """Record that the mesh ``vertices (n, 3)``, ``faces (m, 3)`` has no two faces that meet
    beyond the vertices they share."""
    key = digest(vertices, faces)
    _PROVEN[key] = None
    _PROVEN.move_to_end(key)
    while len(_PROVEN) > CAPACITY:
        _PROVEN.popitem(last=False)


def is_proven(vertices: FloatArray, faces: IntArray) -> bool:
    """Whether :func:`remember` recorded this very mesh."""
    return digest(vertices, faces) in _PROVEN


def _row_ids(points: FloatArray) -> IntArray:
    """``(k,)`` one id per distinct row of ``points (k, 3)`` (equal coordinates, equal id)."""
    rows = np.ascontiguousarray(points, dtype=np.float64).view(np.dtype((np.void, 24)))
    return np.unique(rows.ravel(), return_inverse=True)[1].ravel()


def proven_clusters(
    vertices: FloatArray, faces: IntArray, parts: Sequence[tuple[FloatArray, IntArray]]
) -> IntArray:
    """Per face of ``vertices (n, 3)``, ``faces (m, 3)``: the index of the proven mesh of
    ``parts`` it is a face of unchanged (its three vertices at that face's positions), or -1.

    Faces with one index ``k >= 0`` are pairwise apart: they are faces of mesh ``k``, which was
    found free of self-intersection on these coordinates (two of its faces share a vertex in
    it exactly when they do here, vertices being merged by position on both sides).

    Returns
    -------
    (m,) int
    """
    clusters = np.full(len(faces), -1, dtype=np.int64)
    for index, (part_vertices, part_faces) in enumerate(parts):
        if not len(part_faces) or len(part_vertices) > MAX_KEYED:
            continue
        if not is_proven(part_vertices, part_faces):
            continue
        ids = _row_ids(np.concatenate([part_vertices, vertices]))
        count = len(part_vertices)
        own = np.full(int(ids.max()) + 1, -1, dtype=np.int64)
        own[ids[:count]] = np.arange(count)
        mapped = own[ids[count:]][faces]  # (m, 3): the part's vertex at each corner, or -1
        whole = (mapped >= 0).all(axis=1) & (clusters < 0)
        keys = _face_keys(np.asarray(part_faces, np.int64), count)
        found = np.zeros(len(faces), dtype=bool)
        found[whole] = np.isin(_face_keys(mapped[whole], count), keys)
        clusters[found] = index
    return clusters


def _face_keys(faces: IntArray, count: int) -> IntArray:
    """``(m,)`` one int64 per face of vertex ids below ``count``, the same for any order of its
    corners."""
    ordered = np.sort(faces, axis=1)
    return (ordered[:, 0] * count + ordered[:, 1]) * count + ordered[:, 2]
