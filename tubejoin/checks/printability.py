r"""What a slicer would complain about, measured on the mesh: the thinnest wall, the steepest
overhang.

**Thinnest wall.** At a vertex :math:`p` with unit normal :math:`n_p` (the area-weighted mean of
its faces' normals), the wall is the distance to the nearest point :math:`q` of a face that
looks back across the material: its normal :math:`n_f` has :math:`n_f \cdot n_p \le -\tfrac12`
(more than 120° from :math:`n_p`) and :math:`q` lies behind :math:`p`,
:math:`(q - p) \cdot n_p < 0`. In a tube's wall that is the distance from the inner surface to
the outer one (and back); across the bore, or between two tubes that face each other through
air, it is not a wall. The thinnest wall is the least of these over all vertices.

The search is exact: faces are hashed into cubic cells of side :math:`h` by their bounding
boxes, and each vertex is measured against the faces of the 27 cells around its own, which hold
every face within :math:`h` of it (measured nearest-bound first, until the bounds pass the least
distance found). A least distance :math:`\le h` is therefore the true one;
otherwise the search repeats with :math:`h` the least distance found (an upper bound of the
thinnest wall), or fourfold where none was found (at worst over all faces).

**Steepest overhang.** Standing on a plane with ``up`` the unit upward direction, a face whose
normal has :math:`n_f \cdot u < 0` faces down, at :math:`\arcsin(-n_f \cdot u)` from vertical
(0° a vertical wall, 90° a ceiling); faces lying on the bed (every corner at the lowest height,
within :data:`BED` of the mesh's size) are left out. The steepest is the largest.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..typed import FloatArray, IntArray

BACK = -0.5
"""A face looks back across the material when :math:`n_f \\cdot n_p` is at most this."""
BED = 1e-7
"""Faces within this fraction of the mesh's size of its lowest height lie on the bed."""
PAIR_CHUNK = 1 << 21
"""Vertex–face candidate pairs gathered at once."""
BATCH = 1 << 14
"""Candidate pairs measured exactly at once, in order of their lower bounds."""


@dataclass(frozen=True)
class Printability:
    """The thinnest wall and the steepest overhang of a mesh (see the module docstring).

    Attributes
    ----------
    thinnest_wall : float or None
        Spec units; ``None`` when no face looks back (a solid without walls facing).
    wall_at : (3,) float or None
        The vertex where it is.
    overhang : float
        Degrees from vertical of the steepest downward face (0 when none).
    overhang_at : (3,) float or None
        That face's centroid.
    """

    thinnest_wall: float | None
    wall_at: FloatArray | None
    overhang: float
    overhang_at: FloatArray | None

    def to_dict(self) -> dict[str, Any]:
        """``thinnest_wall``, ``wall_at``, ``overhang``, ``overhang_at`` (lists of floats)."""

        def point(value: FloatArray | None) -> list[float] | None:
            return None if value is None else [float(x) for x in value]

        return {
            "thinnest_wall": self.thinnest_wall,
            "wall_at": point(self.wall_at),
            "overhang": self.overhang,
            "overhang_at": point(self.overhang_at),
        }


def face_normals(vertices: FloatArray, faces: IntArray) -> tuple[FloatArray, FloatArray]:
    """Unit normals ``(m, 3)`` and areas ``(m,)`` of the faces (zero normal for zero area)."""
    corners = vertices[faces]
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    double = np.linalg.norm(cross, axis=1)
    safe = np.where(double > 0, double, 1.0)
    return cross / safe[:, None], 0.5 * double


def vertex_normals(vertices: FloatArray, faces: IntArray) -> FloatArray:
    """Area-weighted unit vertex normals ``(n, 3)``."""
    normals, areas = face_normals(vertices, faces)
    summed = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(summed, faces[:, corner], normals * areas[:, None])
    length = np.linalg.norm(summed, axis=1)
    return summed / np.where(length > 0, length, 1.0)[:, None]


def closest_points(points: FloatArray, triangles: FloatArray) -> FloatArray:
    """The closest point of each triangle to each point, pairwise (Ericson's regions).

    Parameters
    ----------
    points : (k, 3) float
    triangles : (k, 3, 3) float

    Returns
    -------
    (k, 3) float
    """
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    ab, ac, ap = b - a, c - a, points - a
    bp, cp = points - b, points - c

    def dot(x: FloatArray, y: FloatArray) -> FloatArray:
        return np.einsum("ij,ij->i", x, y)

    d1, d2 = dot(ab, ap), dot(ac, ap)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = np.where(denom != 0, vb / denom, 0.0)
        w = np.where(denom != 0, vc / denom, 0.0)
        result = a + ab * v[:, None] + ac * w[:, None]  # inside the face
        edge_ab = a + ab * np.clip(d1 / (d1 - d3), 0, 1)[:, None]
        edge_ac = a + ac * np.clip(d2 / (d2 - d6), 0, 1)[:, None]
        edge_bc = b + (c - b) * np.clip((d4 - d3) / ((d4 - d3) + (d5 - d6)), 0, 1)[:, None]
    regions = [
        ((d1 <= 0) & (d2 <= 0), a),
        ((d3 >= 0) & (d4 <= d3), b),
        ((d6 >= 0) & (d5 <= d6), c),
        ((vc <= 0) & (d1 >= 0) & (d3 <= 0), edge_ab),
        ((vb <= 0) & (d2 >= 0) & (d6 <= 0), edge_ac),
        ((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), edge_bc),
    ]
    chosen = np.zeros(len(points), dtype=bool)
    for where, value in regions:
        take = where & ~chosen
        result = np.where(take[:, None], value, result)
        chosen |= take
    return result


def _cells(low: IntArray, high: IntArray) -> tuple[IntArray, IntArray]:
    """Every cell of each box ``[low, high]`` (inclusive, ``(m, 3)`` int): box index and cell."""
    span = high - low + 1
    total = span.prod(axis=1)
    box = np.repeat(np.arange(len(low)), total)
    local = np.arange(int(total.sum())) - np.repeat(np.cumsum(total) - total, total)
    nx, ny = span[box, 0], span[box, 1]
    offset = np.stack([local % nx, (local // nx) % ny, local // (nx * ny)], axis=1)
    return box, low[box] + offset


def _keys(cells: IntArray) -> IntArray:
    """One int64 per cell (cells offset to be non-negative, below :math:`2^{20}` each)."""
    return (cells[:, 0] << 42) | (cells[:, 1] << 21) | cells[:, 2]


def _thinnest(
    vertices: FloatArray,
    faces: IntArray,
    normals: FloatArray,
    at: FloatArray,
    size: float,
) -> tuple[float, int]:
    r"""The least wall over the vertices, measured against the looking-back faces of the 27
    cells of side ``size`` around each, and its vertex (``inf, -1`` when there are none).

    Candidate pairs are measured in order of their lower bound :math:`\lVert p - c_f \rVert -
    \rho_f` (:math:`c_f` a face's centroid, :math:`\rho_f` its farthest corner from it), until
    the next bound reaches the least distance found: branch and bound, in batches.
    """
    origin = vertices.min(axis=0)
    corners = vertices[faces]
    centres = corners.mean(axis=1)
    reach = np.linalg.norm(corners - centres[:, None], axis=2).max(axis=1)
    low = np.floor((corners.min(axis=1) - origin) / size).astype(np.int64) + 1
    high = np.floor((corners.max(axis=1) - origin) / size).astype(np.int64) + 1
    box, cells = _cells(low, high)
    keys = _keys(cells)
    order = np.argsort(keys, kind="stable")
    keys, box = keys[order], box[order]
    home = np.floor((vertices - origin) / size).astype(np.int64) + 1
    around = np.stack(np.meshgrid(*[np.arange(-1, 2)] * 3, indexing="ij"), -1).reshape(-1, 3)
    owners, candidates, bounds = [], [], []
    step = max(1, PAIR_CHUNK // (27 * 8))
    for first in range(0, len(vertices), step):
        mine = np.arange(first, min(first + step, len(vertices)))
        query = _keys((home[mine][:, None, :] + around[None]).reshape(-1, 3))
        left = np.searchsorted(keys, query, side="left")
        count = np.searchsorted(keys, query, side="right") - left
        owner = np.repeat(np.repeat(mine, 27), count)
        slot = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        face = box[np.repeat(left, count) + slot]
        looks_back = np.einsum("ij,ij->i", normals[face], at[owner]) <= BACK
        owner, face = owner[looks_back], face[looks_back]
        owners.append(owner)
        candidates.append(face)
        bounds.append(np.linalg.norm(vertices[owner] - centres[face], axis=1) - reach[face])
    owner, face, bound = (np.concatenate(x) for x in (owners, candidates, bounds))
    order = np.argsort(bound, kind="stable")
    best, vertex = np.inf, -1
    for start in range(0, len(order), BATCH):
        batch = order[start : start + BATCH]
        if bound[batch[0]] >= best:
            break
        o, f = owner[batch], face[batch]
        q = closest_points(vertices[o], corners[f])
        behind = np.einsum("ij,ij->i", q - vertices[o], at[o]) < 0
        distance = np.where(behind, np.linalg.norm(q - vertices[o], axis=1), np.inf)
        k = int(np.argmin(distance))
        if distance[k] < best:
            best, vertex = float(distance[k]), int(o[k])
    return best, vertex


def thinnest_wall(vertices: FloatArray, faces: IntArray) -> tuple[float | None, int | None]:
    """The thinnest wall and the vertex it is at (see the module docstring).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int

    Returns
    -------
    wall : float or None
    vertex : int or None
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    normals, _ = face_normals(vertices, faces)
    at = vertex_normals(vertices, faces)
    extent = float(np.ptp(vertices, axis=0).max()) if len(vertices) else 0.0
    edges = vertices[faces] - vertices[np.roll(faces, 1, axis=1)]
    size = float(np.median(np.linalg.norm(edges, axis=2))) if len(faces) else 0.0
    if extent == 0 or size == 0:
        return None, None
    size = max(size, extent / 2.0**18)  # cells stay below 2**20 per axis (:func:`_keys`)
    while True:
        size = min(size, 2.0 * extent)
        wall, best = _thinnest(vertices, faces, normals, at, size)
        if wall <= size or size >= 2.0 * extent:
            break
        # a wall found is an upper bound: cells that large hold the thinnest for certain
        size = wall if np.isfinite(wall) else 4.0 * size
    if not np.isfinite(wall):
        return None, None
    return wall, best


def steepest_overhang(
    vertices: FloatArray, faces: IntArray, up: FloatArray
) -> tuple[float, int | None]:
    """The steepest overhang in degrees and its face, standing with ``up`` upward.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    up : (3,) float, unit

    Returns
    -------
    degrees : float
    face : int or None
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    normals, areas = face_normals(vertices, faces)
    height = vertices @ np.asarray(up, dtype=np.float64)
    extent = float(np.ptp(vertices, axis=0).max())
    on_bed = (height[faces] <= height.min() + BED * extent).all(axis=1)
    down = -(normals @ up)
    down = np.where(on_bed | (areas <= 0), -1.0, down)
    face = int(np.argmax(down))
    if down[face] <= 0:
        return 0.0, None
    return float(np.degrees(np.arcsin(min(1.0, down[face])))), face


def printability(vertices: FloatArray, faces: IntArray, up: FloatArray) -> Printability:
    """:class:`Printability` of a mesh standing with ``up`` upward (see the module docstring).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    up : (3,) float, unit

    Returns
    -------
    Printability
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    wall, vertex = thinnest_wall(vertices, faces)
    degrees, face = steepest_overhang(vertices, faces, up)
    return Printability(
        wall,
        None if vertex is None else vertices[vertex].copy(),
        degrees,
        None if face is None else vertices[faces[face]].mean(axis=0),
    )
