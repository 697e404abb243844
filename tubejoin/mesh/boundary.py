r"""The open ends of a triangle mesh: boundary half-edges, boundary loops and their shape.

A *half-edge* is a face's directed edge :math:`(a, b)`; a *boundary half-edge* is one whose edge
:math:`\{a, b\}` belongs to no other face. On an oriented surface the boundary half-edges around
a hole join head to tail into a closed *loop*, so each loop's order and orientation come from the
mesh's own winding: for an outward-wound mesh a loop runs clockwise seen from outside the hole,
and its reverse runs counter-clockwise about the normal of the cap that would close the hole.

Everything here is vectorised: loops are traced by pointer jumping over the successor map
(:math:`\lceil \log_2 n \rceil` passes over arrays), not by walking vertex by vertex.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import MeshError
from ..typed import FloatArray, IntArray


def half_edges(faces: ArrayLike) -> IntArray:
    """Every directed edge of every face.

    Parameters
    ----------
    faces : (m, 3) int

    Returns
    -------
    (3 m, 2) int
        Face ``f``'s edges are rows ``f``, ``m + f`` and ``2 m + f``: :math:`(v_0, v_1)`,
        :math:`(v_1, v_2)`, :math:`(v_2, v_0)`.
    """
    faces = np.asarray(faces, dtype=np.int64)
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


def _edge_keys(edges: IntArray, size: int) -> tuple[IntArray, IntArray]:
    r"""Undirected and directed int64 keys :math:`\min \cdot s + \max` and :math:`a s + b` of
    edges :math:`(a, b)` over vertex indices below ``size``."""
    low, high = edges.min(axis=1), edges.max(axis=1)
    return low * size + high, edges[:, 0] * size + edges[:, 1]


def boundary_half_edges(faces: ArrayLike) -> tuple[IntArray, IntArray]:
    """The half-edges whose edge belongs to one face only, in their face's direction.

    Parameters
    ----------
    faces : (m, 3) int

    Returns
    -------
    edges : (k, 2) int
        Sorted by start vertex.
    owners : (k,) int
        The face each belongs to.

    Raises
    ------
    MeshError
        For an edge shared by more than two faces (not a surface there) or by two faces that
        run it the same way (inconsistent winding), naming the edge.
    """
    faces = np.asarray(faces, dtype=np.int64)
    edges = half_edges(faces)
    undirected, directed = _edge_keys(edges, int(edges.max(initial=0)) + 1)
    order = np.argsort(undirected, kind="stable")
    ordered = undirected[order]
    starts = np.flatnonzero(np.concatenate([[True], ordered[1:] != ordered[:-1]]))
    counts = np.diff(np.append(starts, len(ordered)))
    if (counts > 2).any():
        run = int(np.argmax(counts > 2))
        a, b = edges[order[starts[run]]]
        raise MeshError(
            f"edge ({a}, {b}) is shared by {counts[run]} faces (the mesh is not a surface there)"
        )
    by_direction = np.sort(directed, kind="stable")
    same = np.flatnonzero(by_direction[1:] == by_direction[:-1])
    if len(same):
        a, b = edges[np.argmax(directed == by_direction[same[0]])]
        raise MeshError(
            f"edge ({a}, {b}) is run the same way by two faces (inconsistent winding: some "
            "faces are flipped)"
        )
    lone = order[starts[counts == 1]]
    lone = lone[np.argsort(edges[lone, 0], kind="stable")]
    return edges[lone], lone % len(faces)


def _jump(successor: IntArray, values: IntArray, combine: np.ufunc) -> IntArray:
    """Combine ``values`` over whole cycles of ``successor`` by pointer doubling.

    After pass :math:`p`, ``values[i]`` combines positions :math:`i \\dots i + 2^p - 1` along
    the cycle, so :math:`\\lceil \\log_2 n \\rceil` passes cover every cycle.
    """
    passes = max(1, int(np.ceil(np.log2(max(len(successor), 2)))))
    jump = successor.copy()
    for _ in range(passes):
        values = combine(values, values[jump])
        jump = jump[jump]
    return values


def boundary_loops(faces: ArrayLike) -> list[IntArray]:
    """The boundary loops of a mesh, each in its half-edges' direction.

    Parameters
    ----------
    faces : (m, 3) int
        Indices into a vertex array whose exactly equal vertices are already merged.

    Returns
    -------
    list of (n_i,) int
        See :func:`trace_loops`.

    Raises
    ------
    MeshError
        See :func:`boundary_half_edges` and :func:`trace_loops`.
    """
    return trace_loops(boundary_half_edges(faces)[0])


def trace_loops(edges: IntArray) -> list[IntArray]:
    """Join boundary half-edges head to tail into loops.

    Parameters
    ----------
    edges : (k, 2) int
        Boundary half-edges sorted by start vertex (:func:`boundary_half_edges`).

    Returns
    -------
    list of (n_i,) int
        Vertex indices of each loop; loop ``i`` runs ``loop[0] → loop[1] → … → loop[0]`` along
        its boundary half-edges and starts at its smallest vertex index. Loops are sorted by
        that index, so the numbering depends on the mesh alone. Empty for a closed mesh.

    Raises
    ------
    MeshError
        For a vertex where two holes touch (two boundary half-edges leave it), naming it.
    """
    if not len(edges):
        return []
    starts, ends = edges[:, 0], edges[:, 1]
    repeated = np.flatnonzero(starts[1:] == starts[:-1])
    if len(repeated):
        raise MeshError(
            f"vertex {starts[repeated[0]]} is where two holes touch (it has "
            f"{int((starts == starts[repeated[0]]).sum())} boundary edges leaving it); "
            "separate them first"
        )
    successor = np.searchsorted(starts, ends)
    if not np.array_equal(np.sort(ends), starts):
        lone = np.setdiff1d(ends, starts)
        lone = lone if len(lone) else np.setdiff1d(starts, ends)
        raise MeshError(f"vertex {lone[0]} is where two holes touch; separate them first")
    # each half-edge is a node (starts are sorted, so the smallest node index is the smallest
    # vertex index); label every node with the smallest node of its cycle
    nodes = np.arange(len(edges))
    label = _jump(successor, nodes, np.minimum)
    root = label == nodes
    # steps from each node forward to its cycle's root, the root being made a sink
    pointer = np.where(root, nodes, successor)
    steps = (~root).astype(np.int64)
    for _ in range(max(1, int(np.ceil(np.log2(max(len(edges), 2)))))):
        steps = steps + steps[pointer]
        pointer = pointer[pointer]
    sizes = np.bincount(label, minlength=len(edges))[label]
    position = (sizes - steps) % sizes
    order = np.lexsort((position, label))
    boundaries = np.flatnonzero(np.diff(label[order])) + 1
    return [starts[part] for part in np.split(order, boundaries)]


def euler_characteristic(faces: ArrayLike) -> int:
    """:math:`\\chi = V - E + F` of the vertices used, the distinct edges and the faces.

    Bridging two loops with a tube (an annulus, :math:`\\chi = 0`) glued along two circles
    (:math:`\\chi = 0`) leaves :math:`\\chi` unchanged, so a closed, connected result has genus
    :math:`g = 1 - \\chi / 2`.
    """
    faces = np.asarray(faces, dtype=np.int64)
    vertices = np.count_nonzero(np.bincount(faces.ravel()))
    undirected, _ = _edge_keys(half_edges(faces), int(faces.max(initial=0)) + 1)
    undirected = np.sort(undirected, kind="stable")  # radix sort for integers: 6× np.unique's
    edges = 1 + np.count_nonzero(undirected[1:] != undirected[:-1]) if len(undirected) else 0
    return int(vertices - edges + len(faces))


@dataclass(frozen=True)
class LoopShape:
    """What a boundary loop looks like.

    Attributes
    ----------
    center : (3,) float
        Length-weighted mean of the edge midpoints.
    normal : (3,) float
        Unit Newell normal of the *reversed* loop: the normal the cap closing the hole would
        have (outward, for an outward-wound mesh).
    area : float
        The Newell area :math:`\\lVert N \\rVert` of the loop.
    radius : float
        Equal-area radius :math:`\\sqrt{A / \\pi}`.
    length : float
        Perimeter :math:`L`.
    circularity : float
        :math:`4 \\pi A / L^2`: 1 for a circle, about 0.9984 for a regular 64-gon, 0.785 for a
        square.
    planarity : float
        Largest distance of a vertex from the plane through ``center`` normal to ``normal``,
        over ``radius``: 0 for a planar loop.
    facing : float
        Length-weighted mean of :math:`\\hat n_f \\cdot \\hat r_e` over the loop's edges, with
        :math:`\\hat n_f` the unit normal of the face owning edge :math:`e` and :math:`\\hat r_e`
        the unit direction from ``center`` to the edge's midpoint within the loop's plane:
        near +1 where the faces around the loop face away from its axis (the outside of a
        tube), near −1 where they face it (a bore), near 0 for a hole in a flat sheet.
    """

    center: FloatArray
    normal: FloatArray
    area: float
    radius: float
    length: float
    circularity: float
    planarity: float
    facing: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready data."""
        return {
            "center": self.center.tolist(),
            "normal": (self.normal + 0.0).tolist(),
            "radius": self.radius,
            "area": self.area,
            "length": self.length,
            "circularity": self.circularity,
            "planarity": self.planarity,
            "facing": self.facing,
        }


def newell_vector(points: ArrayLike) -> FloatArray:
    r"""Area vector of a closed polygon (Newell's method).

    .. math:: N = \tfrac12 \sum_i (p_i - \bar p) \times (p_{i+1} - \bar p)

    (:math:`\bar p` the vertex mean, subtracted for accuracy far from the origin). ``N`` points
    the way the polygon turns counter-clockwise about; :math:`\lVert N \rVert` is its area when
    planar.

    Parameters
    ----------
    points : (n, 3) float

    Returns
    -------
    (3,) float
    """
    points = np.asarray(points, dtype=np.float64)
    local = points - points.mean(axis=0)
    return 0.5 * np.cross(local, np.roll(local, -1, axis=0)).sum(axis=0)


def loop_shape(vertices: ArrayLike, loop: ArrayLike, edge_faces: ArrayLike) -> LoopShape:
    r"""Centre, cap normal, equal-area radius and quality measures of one loop.

    Parameters
    ----------
    vertices : (n, 3) float
    loop : (k,) int
        As returned by :func:`boundary_loops`.
    edge_faces : (k, 3) int
        The face owning each loop edge ``loop[i] → loop[i + 1]`` (for ``facing``).

    Returns
    -------
    LoopShape
        ``center`` :math:`c = \sum_e \ell_e\,m_e / \sum_e \ell_e` over edges with lengths
        :math:`\ell_e` and midpoints :math:`m_e`; ``normal`` :math:`-N / \lVert N \rVert` with
        :math:`N` the :func:`newell_vector` of the loop in its own order; see
        :class:`LoopShape` for the rest.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    loop = np.asarray(loop, dtype=np.int64)
    points = vertices[loop]
    following = np.roll(points, -1, axis=0)
    lengths = np.linalg.norm(following - points, axis=1)
    midpoints = (points + following) / 2.0
    length = float(lengths.sum())
    center = (lengths[:, None] * midpoints).sum(axis=0) / length
    area_vector = -newell_vector(points)
    area = float(np.linalg.norm(area_vector))
    normal = area_vector / area if area > 0 else np.zeros(3)
    radius = float(np.sqrt(area / np.pi))
    height = np.abs((points - center) @ normal)
    planarity = float(height.max() / radius) if radius > 0 else float("inf")
    circularity = 4.0 * np.pi * area / length**2
    return LoopShape(
        center=center,
        normal=normal,
        area=area,
        radius=radius,
        length=length,
        circularity=float(circularity),
        planarity=planarity,
        facing=_facing(vertices, np.asarray(edge_faces), loop, center, normal, lengths),
    )


def _facing(
    vertices: FloatArray,
    edge_faces: IntArray,
    loop: IntArray,
    center: FloatArray,
    normal: FloatArray,
    lengths: FloatArray,
) -> float:
    """:attr:`LoopShape.facing` (see there)."""
    triangles = vertices[edge_faces]
    face_normals = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    face_normals /= np.maximum(np.linalg.norm(face_normals, axis=1, keepdims=True), 1e-300)
    midpoints = (vertices[loop] + vertices[np.roll(loop, -1)]) / 2.0 - center
    radial = midpoints - np.outer(midpoints @ normal, normal)
    radial /= np.maximum(np.linalg.norm(radial, axis=1, keepdims=True), 1e-300)
    facing = np.einsum("ij,ij->i", face_normals, radial)
    return float((lengths * facing).sum() / lengths.sum())
