r"""Self-intersection of a triangle mesh: which pairs of faces meet beyond what they share.

manifold3d's status accepts a closed, oriented mesh that passes through itself (an over-long
tangent looping a joint through its own wall, an inner wall crossing the outer one, slices folding
at a tight bend). :func:`self_intersections` finds every such pair, exactly.

**Which pairs are tested.** With a :class:`~tubejoin.checks.structured.MeshStructure` (the grids
a loft declares), the structured certificate (:mod:`~tubejoin.checks.structured`) proves most
pairs apart without testing them; the faces it cannot clear, and every face no grid declares, go
with all their box-overlapping partners to the exact test, and so do the few far patch pairs it
cannot separate. Without a structure, every pair of faces whose boxes overlap
(:func:`~tubejoin.checks.broad.box_pairs`, a BVH that never refuses a mesh) is tested. Either way
the answer — the pairs, their count — is the full exact test's.

**Exact test**: every decision is the sign of an orientation determinant
(:mod:`~tubejoin.checks.triangles`), so the answer is the one for the coordinates exactly as
given. **Neighbours**: faces that share vertex ids are tested too
(:mod:`~tubejoin.checks.neighbours`). **First**, every pair whose unshared corners of one face
lie strictly on one side of the other's plane, by float signs the error bound proves
(:func:`~tubejoin.checks.neighbours.beside_plane`), is cleared at once: most neighbours of a
smooth surface, and most separated pairs. Pairs it cannot prove go on to the exact tests.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..typed import BoolArray, FloatArray, IntArray
from .broad import CHUNK_PAIRS, box_pairs
from .neighbours import beside_plane, corners_in, share_edge_fold, share_vertex_meet
from .predicates import normals_and_minors, plane_sides
from .proven import proven_clusters, remember
from .triangles import meet, one_side, triangle_pairs_intersect

if TYPE_CHECKING:
    from .structured import MeshStructure

__all__ = [
    "TriangleTests",
    "self_intersections",
    "share_edge_fold",
    "triangle_pairs_intersect",
]


def self_intersections(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    structure: MeshStructure | None = None,
    chunk: int = CHUNK_PAIRS,
    limit: int | None = None,
) -> IntArray:
    """Pairs of faces that meet beyond the vertices they share.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Indices into ``vertices``; faces sharing vertex ids are reported when they meet
        elsewhere too (one shared vertex: the opposite edge meets the other face; a shared
        edge: they fold onto each other).
    structure : MeshStructure, optional
        The grids the mesh is made of (declared by the loft); only speeds the test up.
    chunk : int
        Candidate pairs tested at a time (bounds memory).
    limit : int, optional
        Stop once this many pairs are found (then at least ``limit`` are returned, some of
        all the pairs); default: find every one.

    Returns
    -------
    (k, 2) int
        Face indices ``a < b`` of each intersecting pair, sorted.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if len(faces) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    tests = TriangleTests(vertices, faces)
    if limit is None:
        pieces = _candidates(tests, vertices, faces, structure, chunk)
        found = _sorted_unique([tests.intersecting(pairs) for pairs in pieces], len(faces))
    else:
        found = _limited(tests, _candidates(tests, vertices, faces, structure, chunk), limit)
        if len(found) >= limit and structure is not None:
            # stopped at the limit: count as before the certificate's extra proofs and the
            # proven parts (which only drop pairs that are apart, but move where a limited
            # search stops), so that "at least N pairs" stays the number it was
            plain = _candidates(tests, vertices, faces, structure, chunk, extra=False)
            found = _limited(tests, plain, limit)
    if not len(found) and len(faces) <= REMEMBERED_FACES:
        remember(vertices, faces)
    return found


REMEMBERED_FACES = 1 << 18
"""Largest mesh whose freedom from self-intersection :func:`self_intersections` remembers
(:mod:`.proven`; hashing it costs at most a few milliseconds)."""


def _candidates(
    tests: TriangleTests,
    vertices: FloatArray,
    faces: IntArray,
    structure: MeshStructure | None,
    chunk: int,
    *,
    extra: bool = True,
) -> Iterator[IntArray]:
    """The candidate pairs, in pieces: every box-overlapping pair without a structure; else
    the certificate's far pairs, then the pairs of its uncleared faces."""
    if structure is None or not (structure.grids or (extra and structure.parts)):
        return box_pairs(tests.lower, tests.upper, chunk=chunk)
    pieces: Iterator[IntArray]
    if structure.grids:
        from .structured import certify

        certificate = certify(vertices, faces, structure, extra=extra)
        pieces = certificate.far_pairs(chunk)
        if certificate.uncleared.any():
            uncleared = box_pairs(
                tests.lower, tests.upper, active=certificate.uncleared, chunk=chunk
            )
            pieces = itertools.chain(pieces, uncleared)
    else:
        pieces = box_pairs(tests.lower, tests.upper, chunk=chunk)
    if extra and structure.parts:
        clusters = proven_clusters(vertices, faces, structure.parts)
        if (clusters >= 0).any():
            pieces = _across(pieces, clusters)
    return pieces


def _across(pieces: Iterable[IntArray], clusters: IntArray) -> Iterator[IntArray]:
    """``pieces`` without the pairs of two faces of one proven part (:mod:`.proven`)."""
    for pairs in pieces:
        first, second = clusters[pairs[:, 0]], clusters[pairs[:, 1]]
        yield pairs[(first < 0) | (first != second)]


def _limited(tests: TriangleTests, pieces: Iterable[IntArray], limit: int) -> IntArray:
    """The pairs found in ``pieces`` up to the piece of :data:`LIMITED_PIECE` that reaches
    ``limit``."""
    found = np.zeros((0, 2), dtype=np.int64)
    for piece in pieces:
        for start in range(0, len(piece), LIMITED_PIECE):
            hits = tests.intersecting(piece[start : start + LIMITED_PIECE])
            found = _sorted_unique([found, hits], len(tests.faces))
            if len(found) >= limit:
                return found
    return found


LIMITED_PIECE = 1 << 14
"""Candidate pairs tested at a time when :func:`self_intersections` has a ``limit`` (it stops
after the piece that reaches it)."""


def _sorted_unique(found: list[IntArray], count: int) -> IntArray:
    found = [pairs for pairs in found if len(pairs)]
    if not found:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = np.concatenate(found)
    low, high = pairs.min(axis=1), pairs.max(axis=1)
    key = np.sort(low * count + high)
    key = key[np.r_[True, key[1:] != key[:-1]]]
    return np.stack([key // count, key % count], axis=1)


BLOCK_PAIRS = 1 << 17
"""Pairs :meth:`TriangleTests.intersecting` tests at a time: their temporaries (a few MB each)
stay in cache and are reused, where a million pairs' would be fresh pages every time."""


class TriangleTests:
    """The exact test on pairs of one mesh's faces, with per-face data computed once.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    """

    def __init__(self, vertices: FloatArray, faces: IntArray) -> None:
        self.vertices = vertices
        self.faces = faces
        self._normals: tuple[FloatArray, FloatArray] | None = None

    @cached_property
    def triangles(self) -> FloatArray:
        return self.vertices[self.faces]

    @cached_property
    def lower(self) -> FloatArray:
        return self.triangles.min(axis=1)

    @cached_property
    def upper(self) -> FloatArray:
        return self.triangles.max(axis=1)

    @property
    def normals(self) -> tuple[FloatArray, FloatArray]:
        if self._normals is None:
            self._normals = normals_and_minors(self.triangles)
        return self._normals

    def intersecting(self, pairs: IntArray) -> IntArray:
        """The pairs ``(k, 2)`` among ``pairs`` whose faces meet beyond the vertices they share."""
        if len(pairs) <= BLOCK_PAIRS:
            return self._block(pairs)
        found = [
            self._block(pairs[at : at + BLOCK_PAIRS]) for at in range(0, len(pairs), BLOCK_PAIRS)
        ]
        return np.concatenate(found)

    def _block(self, pairs: IntArray) -> IntArray:
        a, b = pairs[:, 0], pairs[:, 1]
        distinct = a != b
        if not distinct.all():
            a, b = a[distinct], b[distinct]
        fa, fb = self.faces[a], self.faces[b]
        if not self._few(len(a)):
            # most pairs, neighbours or not, are cleared by one plane (see beside_plane)
            normal, minors = self.normals
            t = self.triangles
            for _ in range(2):
                keep = ~beside_plane(normal[a], minors[a], t[a, 0], t[b], corners_in(fb, fa))
                a, b, fa, fb = b[keep], a[keep], fb[keep], fa[keep]  # then the other way
        common = corners_in(fa, fb)
        shared = common.sum(axis=1)
        found = []
        if shared.any():
            near = shared > 0
            found.append(self._neighbours(a[near], b[near], common[near], shared[near]))
            a, b = a[~near], b[~near]
        found.append(self._apart(a, b))
        return np.concatenate(found) if len(found) > 1 else found[0]

    def _neighbours(
        self, a: IntArray, b: IntArray, common: BoolArray, shared: IntArray
    ) -> IntArray:
        """Pairs sharing vertices (``common``: which corners of ``a`` are ``b``'s) that meet
        beyond them: see :func:`share_vertex_meet` and :func:`share_edge_fold`."""
        hit = shared == 3
        fa, fb = self.faces[a], self.faces[b]
        vertex, edge = shared == 1, shared == 2
        if vertex.any():
            rows = np.flatnonzero(vertex)
            hit[rows] = share_vertex_meet(
                self.vertices,
                self.faces,
                self.lower,
                self.upper,
                a[rows],
                b[rows],
                common[rows],
                corners_in(fb[rows], fa[rows]),
            )
        if edge.any():
            rows = np.flatnonzero(edge)
            own_a = np.take_along_axis(fa[rows], np.argmin(common[rows], axis=1)[:, None], 1)
            other = corners_in(fb[rows], fa[rows])
            own_b = np.take_along_axis(fb[rows], np.argmin(other, axis=1)[:, None], 1)
            ends = np.sort(np.where(common[rows], fa[rows], -1), axis=1)[:, 1:]  # the shared two
            v = self.vertices
            hit[rows] = share_edge_fold(
                v[ends[:, 0]], v[ends[:, 1]], v[own_a[:, 0]], v[own_b[:, 0]]
            )
        return np.stack([a[hit], b[hit]], axis=1)

    def _few(self, count: int) -> bool:
        """Whether ``count`` pairs are few for this mesh: gather their triangles, not all."""
        return 4 * count < len(self.faces) and "triangles" not in self.__dict__

    def _apart(self, a: IntArray, b: IntArray) -> IntArray:
        """The pairs sharing no vertex that meet."""
        if self._few(len(a)):
            # a few pairs of a large mesh: gather just their triangles
            p, q = self.vertices[self.faces[a]], self.vertices[self.faces[b]]
            keep = (p.min(axis=1) <= q.max(axis=1)).all(axis=1)
            keep &= (q.min(axis=1) <= p.max(axis=1)).all(axis=1)
            a, b, p, q = a[keep], b[keep], p[keep], q[keep]
            normal_a, minors_a = normals_and_minors(p)
        else:
            keep = np.ones(len(a), dtype=bool)
            for axis in range(3):
                low, high = self.lower[:, axis], self.upper[:, axis]
                keep &= (low[a] <= high[b]) & (low[b] <= high[a])
            a, b = a[keep], b[keep]
            normal, minors = self.normals
            p, q = self.triangles[a], self.triangles[b]
            normal_a, minors_a = normal[a], minors[a]
        if not len(a):
            return np.zeros((0, 2), dtype=np.int64)
        side_q = plane_sides(normal_a, minors_a, p[:, 0], p[:, 1], p[:, 2], q)
        near = ~one_side(side_q)
        a, b, p, q, side_q = a[near], b[near], p[near], q[near], side_q[near]
        normal_b, minors_b = normals_and_minors(q)
        side_p = plane_sides(normal_b, minors_b, q[:, 0], q[:, 1], q[:, 2], p)
        near = ~one_side(side_p)
        a, b = a[near], b[near]
        hit = meet(p[near], q[near], side_p[near], side_q[near])
        return np.stack([a[hit], b[hit]], axis=1)
