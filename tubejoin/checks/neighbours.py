r"""Faces that share vertex ids: whether they meet beyond what they share, exactly.

:func:`~.intersect.self_intersections` tests faces that share vertex ids too (a sliver rounded
to float32 can pass through the face beside it): two sharing one vertex :math:`w` meet elsewhere
iff the edge of one opposite :math:`w` meets the other (:func:`share_vertex_meet`), after exact
proofs that most are apart (boxes; their angles at :math:`w` disjoint in a coordinate
projection); two sharing an edge only by a coplanar fold (:func:`share_edge_fold`); two with the
same three vertices always. Before any of these, :func:`beside_plane` clears most pairs at once,
neighbours or not, by proven float signs alone.
"""

from __future__ import annotations

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .predicates import normals_and_minors, orient2d, orient3d, plane_sides_proven
from .triangles import triangle_pairs_intersect

_OPPOSITE = np.array([1, 2, 2])
"""Steps from a shared corner to the opposite edge's ends, as a flat triangle (the last twice)."""


def corners_in(faces: IntArray, others: IntArray) -> BoolArray:
    """``(k, 3)``: which corners of ``faces`` are corners of ``others``."""
    return (faces == others[:, :1]) | (faces == others[:, 1:2]) | (faces == others[:, 2:])


def beside_plane(
    normal: FloatArray, minors: FloatArray, corner: FloatArray, points: FloatArray, own: BoolArray
) -> BoolArray:
    r"""A proof that a face :math:`Q` meets a face :math:`P` in nothing but shared vertices.

    If every corner of :math:`Q` that is not a corner of :math:`P` lies strictly on one side of
    :math:`P`'s plane (and at least one is not), every point of :math:`Q` but its shared
    corners is a convex combination giving one of those a positive weight, so lies strictly on
    that side too: :math:`P \cap Q` is the shared corners. Sharing none, they are apart; one
    vertex :math:`w`, they meet only at :math:`w`; an edge, they are not coplanar, so no fold.
    The signs are :func:`~.predicates.plane_sides_proven` (a float filter with its error
    bound; rows it cannot prove are simply not cleared and go on to the exact tests).

    Parameters
    ----------
    normal, minors : (k, 3) float
        :math:`P`'s plane (:func:`~.predicates.normals_and_minors`).
    corner : (k, 3) float
        :math:`P`'s first corner.
    points : (k, 3, 3) float
        :math:`Q`'s corners.
    own : (k, 3) bool
        Which corners of :math:`Q` are corners of :math:`P` (left out).

    Returns
    -------
    (k,) bool
        True where proven; False proves nothing.
    """
    sides = plane_sides_proven(normal, minors, corner, points)
    above, below = (sides > 0) | own, (sides < 0) | own
    # column by column: numpy's reductions over a length-3 axis are slow
    above = above[:, 0] & above[:, 1] & above[:, 2]
    below = below[:, 0] & below[:, 1] & below[:, 2]
    return (above | below) & ~(own[:, 0] & own[:, 1] & own[:, 2])


def edge_box_meets(edge: FloatArray, lower: FloatArray, upper: FloatArray) -> BoolArray:
    """Whether segments ``edge`` ``(k, 2, 3)`` have boxes meeting boxes ``lower``–``upper``."""
    low, high = np.minimum(edge[:, 0], edge[:, 1]), np.maximum(edge[:, 0], edge[:, 1])
    return ((low <= upper) & (lower <= high)).all(axis=1)


def apart_in_projection(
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

    center = flat(w)
    p1, p2, q1, q2 = (flat(x) for x in (edge_p[:, 0], edge_p[:, 1], edge_q[:, 0], edge_q[:, 1]))
    turn_p, turn_q = orient2d(center, p1, p2), orient2d(center, q1, q2)
    proper = (turn_p != 0) & (turn_q != 0)
    # sides of each angle, anticlockwise
    p1, p2 = np.where((turn_p > 0)[:, None], p1, p2), np.where((turn_p > 0)[:, None], p2, p1)
    q1, q2 = np.where((turn_q > 0)[:, None], q1, q2), np.where((turn_q > 0)[:, None], q2, q1)

    def within(side: FloatArray, first: FloatArray, last: FloatArray) -> BoolArray:
        return (orient2d(center, first, side) >= 0) & (orient2d(center, side, last) >= 0)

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


def share_vertex_meet(
    vertices: FloatArray,
    faces: IntArray,
    lower: FloatArray,
    upper: FloatArray,
    a: IntArray,
    b: IntArray,
    common_a: BoolArray,
    common_b: BoolArray,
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
    vertices : (n, 3) float
    faces : (m, 3) int
    lower, upper : (m, 3) float
        Every face's box.
    a, b : (k,) int
        Faces sharing exactly one vertex id.
    common_a, common_b : (k, 3) bool
        Which corners of ``faces[a]`` (of ``faces[b]``) are the shared one.

    Returns
    -------
    (k,) bool
    """
    v, fa, fb = vertices, faces[a], faces[b]
    shared = np.argmax(common_a, axis=1)[:, None]
    # the corners after the shared one, in order: the opposite edge, as a flat triangle
    ends_a = np.take_along_axis(fa, (shared + _OPPOSITE) % 3, axis=1)
    ends_b = np.take_along_axis(fb, (np.argmax(common_b, axis=1)[:, None] + _OPPOSITE) % 3, 1)
    w = v[np.take_along_axis(fa, shared, axis=1)[:, 0]]
    edge_p, edge_q = v[ends_a[:, :2]], v[ends_b[:, :2]]
    # exact comparisons: an opposite edge outside the other's box cannot meet it
    near = edge_box_meets(edge_p, lower[b], upper[b])
    near |= edge_box_meets(edge_q, lower[a], upper[a])
    rows = np.flatnonzero(near)
    p, q = v[fa[rows]], v[fb[rows]]
    unsure = ~apart_in_projection(w[rows], p, q, edge_p[rows], edge_q[rows])
    rows, p, q = rows[unsure], p[unsure], q[unsure]
    hit = np.zeros(len(a), dtype=bool)
    hit[rows] = triangle_pairs_intersect(v[ends_a[rows]], q) | triangle_pairs_intersect(
        v[ends_b[rows]], p
    )
    return hit
