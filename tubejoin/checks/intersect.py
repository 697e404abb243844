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

**Exact test.** Every decision is the sign of an orientation determinant
(:mod:`~tubejoin.checks.predicates`: float filter with a proven bound, integer fallback), so the
answer is the one for the coordinates exactly as given — touching counts as intersecting, and
touching means exactly touching. For triangles :math:`P, Q` with
:math:`s^Q_i = \operatorname{orient3d}(p_0, p_1, p_2, q_i)` and :math:`s^P_i` likewise:

* if all :math:`s^Q_i` have one strict sign (or all :math:`s^P_i`), they are apart;
* unless all twelve signs are zero, :math:`P \cap Q \neq \emptyset` iff some edge of one meets the
  other: an edge :math:`ab` whose end signs are not both zero and not of one strict sign crosses
  the other's plane at one point, which lies in triangle :math:`cde` iff
  :math:`\operatorname{orient3d}(a, b, c, d)`, :math:`(a, b, d, e)`, :math:`(a, b, e, c)` are all
  :math:`\ge 0` or all :math:`\le 0`. (Edges lying in the other's plane can be skipped: the
  intersection's end points are then found on the other edges.) The nine determinants
  :math:`\operatorname{orient3d}(p_i, p_j, q_k, q_l)` serve all six edges;
* when all are zero the triangles are coplanar (or degenerate): they meet iff they do in each of
  the three coordinate projections (at least one of which is one-to-one on their common plane),
  where 2-D triangles meet iff two edges meet or a corner of one lies in the other. Two
  degenerate (collinear) triangles must also be coplanar: all nine mixed determinants zero.

**Neighbours.** Faces that share vertex ids are tested too (a sliver rounded to float32 can pass
through the face beside it): two sharing one vertex :math:`w` meet elsewhere iff the edge of one
opposite :math:`w` meets the other (:meth:`TriangleTests.share_vertex_meet`), after exact
proofs that most are apart (boxes; their angles at :math:`w` disjoint in a coordinate
projection); two sharing an edge only by a coplanar fold (:func:`share_edge_fold`); two with the
same three vertices always.
"""

from __future__ import annotations

import itertools
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..typed import BoolArray, FloatArray, IntArray
from .broad import CHUNK_PAIRS, box_pairs
from .predicates import normals_and_minors, orient2d, orient3d, plane_sides

if TYPE_CHECKING:
    from .structured import MeshStructure

_EDGES = ((0, 1), (1, 2), (2, 0))
_OPPOSITE = np.array([1, 2, 2])
"""Steps from a shared corner to the opposite edge's ends, as a flat triangle (the last twice)."""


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
    if structure is None:
        pieces = box_pairs(tests.lower, tests.upper, chunk=chunk)
    else:
        from .structured import certify

        certificate = certify(vertices, faces, structure)
        pieces = certificate.far_pairs(chunk)
        if certificate.uncleared.any():
            uncleared = box_pairs(
                tests.lower, tests.upper, active=certificate.uncleared, chunk=chunk
            )
            pieces = itertools.chain(pieces, uncleared)
    if limit is None:
        return _sorted_unique([tests.intersecting(pairs) for pairs in pieces], len(faces))
    found = np.zeros((0, 2), dtype=np.int64)
    for piece in pieces:
        for start in range(0, len(piece), LIMITED_PIECE):
            hits = tests.intersecting(piece[start : start + LIMITED_PIECE])
            found = _sorted_unique([found, hits], len(faces))
            if len(found) >= limit:
                return found
    return found


LIMITED_PIECE = 1 << 14
"""Candidate pairs tested at a time when :func:`self_intersections` has a ``limit`` (it stops
after the piece that reaches it)."""


def candidate_count(vertices: ArrayLike, faces: ArrayLike, *, chunk: int = CHUNK_PAIRS) -> int:
    """How many box-overlapping pairs the broad phase hands on (for benchmarks and tests).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    int
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    triangles = vertices[np.asarray(faces, dtype=np.int64)]
    return sum(
        len(pairs)
        for pairs in box_pairs(triangles.min(axis=1), triangles.max(axis=1), chunk=chunk)
    )


def _sorted_unique(found: list[IntArray], count: int) -> IntArray:
    found = [pairs for pairs in found if len(pairs)]
    if not found:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = np.concatenate(found)
    low, high = pairs.min(axis=1), pairs.max(axis=1)
    key = np.sort(low * count + high)
    key = key[np.r_[True, key[1:] != key[:-1]]]
    return np.stack([key // count, key % count], axis=1)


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
        a, b = pairs[:, 0], pairs[:, 1]
        distinct = a != b
        if not distinct.all():
            a, b = a[distinct], b[distinct]
        fa, fb = self.faces[a], self.faces[b]
        common = _corners_in(fa, fb)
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
            hit[rows] = self.share_vertex_meet(
                a[rows], b[rows], common[rows], _corners_in(fb[rows], fa[rows])
            )
        if edge.any():
            rows = np.flatnonzero(edge)
            own_a = np.take_along_axis(fa[rows], np.argmin(common[rows], axis=1)[:, None], 1)
            other = _corners_in(fb[rows], fa[rows])
            own_b = np.take_along_axis(fb[rows], np.argmin(other, axis=1)[:, None], 1)
            ends = np.sort(np.where(common[rows], fa[rows], -1), axis=1)[:, 1:]  # the shared two
            v = self.vertices
            hit[rows] = share_edge_fold(
                v[ends[:, 0]], v[ends[:, 1]], v[own_a[:, 0]], v[own_b[:, 0]]
            )
        return np.stack([a[hit], b[hit]], axis=1)

    def share_vertex_meet(
        self, a: IntArray, b: IntArray, common_a: BoolArray, common_b: BoolArray
    ) -> BoolArray:
        r"""Exactly whether faces ``a[i]``, ``b[i]`` sharing one vertex :math:`w` meet elsewhere.

        With :math:`P = w p_1 p_2` and :math:`Q = w q_1 q_2`: :math:`P \cap Q \neq \{w\}` iff
        the opposite edge :math:`p_1 p_2` meets :math:`Q` or :math:`q_1 q_2` meets :math:`P`
        (touching included). Out of one plane, each triangle meets the planes' common line
        :math:`L \ni w` in a segment :math:`[w, x]` with :math:`x` on its opposite edge; two such
        segments overlap beyond :math:`w` iff the shorter one's end lies in the other triangle. In
        one plane, :math:`P \cap Q` is a convex polygon whose corners are corners of one triangle
        in the other or crossings of their edges; the edges from :math:`w` only cross beyond
        :math:`w` by overlapping, when an end of one lies in the other. Each segment is tested as
        the degenerate triangle :math:`(p_1, p_2, p_2)` by :func:`triangle_pairs_intersect`. (A
        collinear face whose opposite edge passes through :math:`w` counts as meeting: it touches
        the other face at a point that is not its corner :math:`w`.)

        Parameters
        ----------
        a, b : (k,) int
            Faces sharing exactly one vertex id.
        common_a, common_b : (k, 3) bool
            Which corners of ``faces[a]`` (of ``faces[b]``) are the shared one.

        Returns
        -------
        (k,) bool
        """
        v, fa, fb = self.vertices, self.faces[a], self.faces[b]
        shared = np.argmax(common_a, axis=1)[:, None]
        # the corners after the shared one, in order: the opposite edge, as a flat triangle
        ends_a = np.take_along_axis(fa, (shared + _OPPOSITE) % 3, axis=1)
        ends_b = np.take_along_axis(fb, (np.argmax(common_b, axis=1)[:, None] + _OPPOSITE) % 3, 1)
        w = v[np.take_along_axis(fa, shared, axis=1)[:, 0]]
        edge_p, edge_q = v[ends_a[:, :2]], v[ends_b[:, :2]]
        # exact comparisons: an opposite edge outside the other's box cannot meet it
        near = _edge_box_meets(edge_p, self.lower[b], self.upper[b])
        near |= _edge_box_meets(edge_q, self.lower[a], self.upper[a])
        rows = np.flatnonzero(near)
        p, q = v[fa[rows]], v[fb[rows]]
        unsure = ~_apart_in_projection(w[rows], p, q, edge_p[rows], edge_q[rows])
        rows, p, q = rows[unsure], p[unsure], q[unsure]
        hit = np.zeros(len(a), dtype=bool)
        hit[rows] = triangle_pairs_intersect(v[ends_a[rows]], q) | triangle_pairs_intersect(
            v[ends_b[rows]], p
        )
        return hit

    def _apart(self, a: IntArray, b: IntArray) -> IntArray:
        """The pairs sharing no vertex that meet."""
        if 4 * len(a) < len(self.faces) and "triangles" not in self.__dict__:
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
        near = ~_one_side(side_q)
        a, b, p, q, side_q = a[near], b[near], p[near], q[near], side_q[near]
        normal_b, minors_b = normals_and_minors(q)
        side_p = plane_sides(normal_b, minors_b, q[:, 0], q[:, 1], q[:, 2], p)
        near = ~_one_side(side_p)
        a, b = a[near], b[near]
        hit = _meet(p[near], q[near], side_p[near], side_q[near])
        return np.stack([a[hit], b[hit]], axis=1)


def _corners_in(faces: IntArray, others: IntArray) -> BoolArray:
    """``(k, 3)``: which corners of ``faces`` are corners of ``others``."""
    return (faces == others[:, :1]) | (faces == others[:, 1:2]) | (faces == others[:, 2:])


def _edge_box_meets(edge: FloatArray, lower: FloatArray, upper: FloatArray) -> BoolArray:
    """Whether segments ``edge`` ``(k, 2, 3)`` have boxes meeting boxes ``lower``–``upper``."""
    low, high = np.minimum(edge[:, 0], edge[:, 1]), np.maximum(edge[:, 0], edge[:, 1])
    return ((low <= upper) & (lower <= high)).all(axis=1)


def _apart_in_projection(
    w: FloatArray, p: FloatArray, q: FloatArray, edge_p: FloatArray, edge_q: FloatArray
) -> BoolArray:
    """A proof that triangles sharing one vertex ``w`` meet only there, from one projection.

    If ``p`` and ``q`` both project to non-degenerate triangles whose angles at ``w`` (convex
    cones, under 180°) meet only at their apex, the projections meet only at ``w`` and the
    projection is one-to-one on each triangle. Two such angles overlap iff a side of one lies in
    the other (arcs of the circle). The axis dropped is where ``p``'s float normal is largest (a
    choice, not a decision: every step after it is exact); False where this proves nothing.
    """
    normal, _ = normals_and_minors(p)
    drop = np.argmax(np.abs(normal), axis=1)
    keep = np.stack([(drop + 1) % 3, (drop + 2) % 3], axis=1)

    def flat(points: FloatArray) -> FloatArray:
        return np.take_along_axis(points, keep, axis=1)

    centre = flat(w)
    p1, p2, q1, q2 = (flat(x) for x in (edge_p[:, 0], edge_p[:, 1], edge_q[:, 0], edge_q[:, 1]))
    turn_p, turn_q = orient2d(centre, p1, p2), orient2d(centre, q1, q2)
    proper = (turn_p != 0) & (turn_q != 0)
    # sides of each angle, anticlockwise
    p1, p2 = np.where((turn_p > 0)[:, None], p1, p2), np.where((turn_p > 0)[:, None], p2, p1)
    q1, q2 = np.where((turn_q > 0)[:, None], q1, q2), np.where((turn_q > 0)[:, None], q2, q1)

    def within(side: FloatArray, first: FloatArray, last: FloatArray) -> BoolArray:
        return (orient2d(centre, first, side) >= 0) & (orient2d(centre, side, last) >= 0)

    meet = within(q1, p1, p2) | within(q2, p1, p2) | within(p1, q1, q2) | within(p2, q1, q2)
    return proper & ~meet


def share_edge_fold(u: FloatArray, v: FloatArray, p: FloatArray, q: FloatArray) -> BoolArray:
    r"""Exactly whether triangles :math:`uvp` and :math:`uvq` sharing edge :math:`uv` overlap.

    Out of one plane they meet only in :math:`uv` (each meets the planes' common line in its
    edge). In one plane (:math:`\operatorname{orient3d}(u, v, p, q) = 0`) they overlap — a fold
    — iff :math:`p` and :math:`q` lie strictly on one side of the line :math:`uv`: the same
    nonzero :math:`\operatorname{orient2d}` sign in a coordinate projection (one is one-to-one
    on the plane; degenerate ones give zeros). A collinear :math:`p` or :math:`q` makes a
    segment on the line, which meets the other triangle in :math:`uv` only.

    Parameters
    ----------
    u, v, p, q : (k, 3) float

    Returns
    -------
    (k,) bool
    """
    fold = np.zeros(len(u), dtype=bool)
    # opposite strict sides in any projection: that projection is one-to-one on the common plane
    # if there is one, so no fold (2-D signs, cheap where 3-D ones are near zero)
    opposite = np.zeros(len(u), dtype=bool)
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        uu, vv, pp, qq = (x[:, keep] for x in (u, v, p, q))
        opposite |= orient2d(uu, vv, pp).astype(np.int16) * orient2d(uu, vv, qq) < 0
    rows = np.flatnonzero(~opposite)
    flat = rows[orient3d(u[rows], v[rows], p[rows], q[rows]) == 0]
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        uu, vv, pp, qq = (x[flat][:, keep] for x in (u, v, p, q))
        fold[flat] |= orient2d(uu, vv, pp).astype(np.int16) * orient2d(uu, vv, qq) > 0
    return fold


def triangle_pairs_intersect(p: ArrayLike, q: ArrayLike) -> BoolArray:
    """Exactly whether triangle ``p[i]`` and triangle ``q[i]`` share a point, for every ``i``.

    Parameters
    ----------
    p, q : (k, 3, 3) float
        Corner coordinates of the two triangles of each pair.

    Returns
    -------
    (k,) bool
        True where they share at least one point (touching included).
    """
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    result = np.zeros(len(p), dtype=bool)
    if not len(p):
        return result
    normal_p, minors_p = normals_and_minors(p)
    normal_q, minors_q = normals_and_minors(q)
    side_q = plane_sides(normal_p, minors_p, p[:, 0], p[:, 1], p[:, 2], q)
    side_p = plane_sides(normal_q, minors_q, q[:, 0], q[:, 1], q[:, 2], p)
    near = ~_one_side(side_q) & ~_one_side(side_p)
    result[near] = _meet(p[near], q[near], side_p[near], side_q[near])
    return result


def _one_side(sides: np.ndarray) -> BoolArray:
    return (sides > 0).all(axis=1) | (sides < 0).all(axis=1)


def _meet(p: FloatArray, q: FloatArray, side_p: np.ndarray, side_q: np.ndarray) -> BoolArray:
    """Pairs not separated by a plane: do they meet? (``side_p``: signs of ``p`` against ``q``.)"""
    hit = np.zeros(len(p), dtype=bool)
    if not len(p):
        return hit
    # mixed[:, e, f] = orient3d(p_i, p_j, q_k, q_l) for edge e = (i, j) of p, f = (k, l) of q
    mixed = np.empty((len(p), 3, 3), dtype=np.int8)
    for e, (i, j) in enumerate(_EDGES):
        for f, (k, m) in enumerate(_EDGES):
            mixed[:, e, f] = orient3d(p[:, i], p[:, j], q[:, k], q[:, m])
    for sides, lines in ((side_p, mixed), (side_q, mixed.transpose(0, 2, 1))):
        for e, (i, j) in enumerate(_EDGES):
            si, sj = sides[:, i], sides[:, j]
            crosses = (si * sj <= 0) & ((si != 0) | (sj != 0))
            through = (lines[:, e] >= 0).all(axis=1) | (lines[:, e] <= 0).all(axis=1)
            hit |= crosses & through
    flat = ~hit & (side_p == 0).all(axis=1) & (side_q == 0).all(axis=1)
    if flat.any():
        index = np.flatnonzero(flat)
        hit[index] = _coplanar_meet(p[index], q[index], mixed[index])
    return hit


def _coplanar_meet(p: FloatArray, q: FloatArray, mixed: np.ndarray) -> BoolArray:
    """Pairs with every plane sign zero: coplanar (or degenerate) triangles."""
    degenerate_p = _degenerate(p)
    degenerate_q = _degenerate(q)
    # two collinear triangles may lie on skew lines: coplanar iff every mixed sign is zero
    coplanar = ~(degenerate_p & degenerate_q) | (mixed == 0).all(axis=(1, 2))
    hit = coplanar.copy()
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        index = np.flatnonzero(hit)
        if not len(index):
            break
        hit[index] = _planar_meet(p[index][:, :, keep], q[index][:, :, keep])
    return hit


def _degenerate(triangles: FloatArray) -> BoolArray:
    """Exactly collinear (or coincident) corners: every coordinate projection has zero area."""
    flat = np.ones(len(triangles), dtype=bool)
    for drop in range(3):
        keep = [axis for axis in range(3) if axis != drop]
        t = triangles[:, :, keep]
        flat &= orient2d(t[:, 0], t[:, 1], t[:, 2]) == 0
    return flat


def _planar_meet(p: FloatArray, q: FloatArray) -> BoolArray:
    """Whether 2-D triangles ``p``, ``q`` ``(k, 3, 2)`` (possibly degenerate) share a point."""
    # side[:, e, v]: orient2d of p's edge e and q's corner v; and the other way round
    side_of_q = np.stack(
        [np.stack([orient2d(p[:, i], p[:, j], q[:, v]) for v in range(3)], 1) for i, j in _EDGES],
        axis=1,
    )
    side_of_p = np.stack(
        [np.stack([orient2d(q[:, i], q[:, j], p[:, v]) for v in range(3)], 1) for i, j in _EDGES],
        axis=1,
    )
    hit = np.zeros(len(p), dtype=bool)
    for e, (i, j) in enumerate(_EDGES):
        for f, (k, m) in enumerate(_EDGES):
            s1, s2 = side_of_q[:, e, k], side_of_q[:, e, m]
            s3, s4 = side_of_p[:, f, i], side_of_p[:, f, j]
            proper = (s1 * s2 < 0) & (s3 * s4 < 0)
            touch = (
                ((s1 == 0) & _within(q[:, k], p[:, i], p[:, j]))
                | ((s2 == 0) & _within(q[:, m], p[:, i], p[:, j]))
                | ((s3 == 0) & _within(p[:, i], q[:, k], q[:, m]))
                | ((s4 == 0) & _within(p[:, j], q[:, k], q[:, m]))
            )
            hit |= proper | touch
    for sides, other in ((side_of_p, q), (side_of_q, p)):
        # corner 0 of one inside the other (a non-degenerate triangle), boundary included
        area = orient2d(other[:, 0], other[:, 1], other[:, 2])
        corner = sides[:, :, 0].astype(np.int16) * area[:, None]
        hit |= (area != 0) & (corner >= 0).all(axis=1)
    return hit


def _within(point: FloatArray, a: FloatArray, b: FloatArray) -> BoolArray:
    """Whether ``point`` lies in the box of segment ``ab`` (exact comparisons)."""
    return ((np.minimum(a, b) <= point) & (point <= np.maximum(a, b))).all(axis=1)
