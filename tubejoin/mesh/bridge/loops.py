"""The first two stages of bridging: a mesh's boundary loops with their shapes
(:func:`find_loops`) and which loop joins which (:func:`choose_pairs`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ...errors import MeshError
from ...text import counted
from ...typed import FloatArray, IntArray
from ..boundary import LoopShape, boundary_half_edges, loop_shape, trace_loops

BORE_FACING = -0.5
"""A loop whose :attr:`~tubejoin.mesh.boundary.LoopShape.facing` is below this is a bore (its
faces face the loop's axis); above it, the outside of a tube or a hole in a sheet."""


@dataclass(frozen=True)
class Loop:
    """A boundary loop of the input mesh.

    Attributes
    ----------
    index : int
        Its number in :func:`find_loops`'s list (what ``--loops`` names).
    vertices : (n,) int
        Vertex indices in the boundary half-edges' direction, from the smallest index.
    shape : LoopShape
    """

    index: int
    vertices: IntArray
    shape: LoopShape

    @property
    def bore(self) -> bool:
        """Whether the faces around the loop face its axis (the inside of a hollow stub)."""
        return self.shape.facing < BORE_FACING

    def describe(self) -> str:
        """One line: index, vertex count, center, normal, radius, circularity, planarity."""
        shape = self.shape
        # rounding noise far below the loop's size is shown as 0
        noise = 1e-12 * (shape.radius + float(np.abs(shape.center).max()))
        center = ", ".join(
            f"{x:.6g}" for x in np.where(np.abs(shape.center) < noise, 0.0, shape.center)
        )
        normal = ", ".join(f"{x:.4f}" for x in shape.normal + 0.0)
        return (
            f"loop {self.index}: {len(self.vertices)} vertices, center [{center}], normal "
            f"[{normal}], radius {shape.radius:.6g}, circularity {shape.circularity:.4f}, "
            f"planarity {shape.planarity:.3g}" + (", bore" if self.bore else "")
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data."""
        return {
            "index": self.index,
            "vertices": len(self.vertices),
            "bore": self.bore,
            **self.shape.to_dict(),
        }


def find_loops(vertices: ArrayLike, faces: ArrayLike) -> list[Loop]:
    """Every boundary loop of a mesh with its shape.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Exactly equal vertices already merged.

    Returns
    -------
    list of Loop

    Raises
    ------
    MeshError
        See :func:`~tubejoin.mesh.boundary.boundary_half_edges` and
        :func:`~tubejoin.mesh.boundary.trace_loops`.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    edges, owners = boundary_half_edges(faces)
    loops = trace_loops(edges)
    return [
        Loop(
            number,
            loop,
            loop_shape(vertices, loop, faces[owners[np.searchsorted(edges[:, 0], loop)]]),
        )
        for number, loop in enumerate(loops)
    ]


def _listing(loops: Sequence[Loop]) -> str:
    return "; ".join(loop.describe() for loop in loops) if loops else "none"


def choose_pairs(
    loops: Sequence[Loop], requested: Sequence[int] | Sequence[Sequence[int]] | None = None
) -> list[tuple[int, int]]:
    """Which loop joins which.

    Parameters
    ----------
    loops : sequence of Loop
    requested : sequence of int, or of pairs, optional
        Loop indices, taken two by two (``[0, 1]``, ``[0, 2, 1, 3]`` or ``[[0, 2], [1, 3]]``).
        Without it, a mesh with two loops bridges them, and a mesh with four loops forming two
        annular openings (each bore inside one outer loop) bridges outer to outer and bore to
        bore.

    Returns
    -------
    list of (start, end)
        Loop indices.

    Raises
    ------
    MeshError
        For any other count of loops, an index out of range or repeated, or loops that would
        stay open; the message lists the loops.
    """
    if not loops:
        raise MeshError("the mesh is closed (no boundary loops): nothing to bridge")
    if requested is None:
        if len(loops) == 2:
            return [(0, 1)]
        annuli = _annular_pairs(loops) if len(loops) == 4 else None
        if annuli is not None:
            return annuli
        raise MeshError(
            f"the mesh has {counted(len(loops), 'boundary loop')}; bridging needs 2 (or two "
            f"annular openings of 2 each); name them with --loops I,J: {_listing(loops)}"
        )
    flat = [int(i) for i in np.asarray(requested, dtype=np.int64).ravel()]
    if not flat or len(flat) % 2:
        raise MeshError(f"--loops needs an even number of loop indices, got {flat}")
    unknown = [i for i in flat if not 0 <= i < len(loops)]
    if unknown:
        raise MeshError(
            f"--loops: no loop {unknown[0]}; the mesh has {len(loops)}: {_listing(loops)}"
        )
    if len(set(flat)) != len(flat):
        raise MeshError(f"--loops names a loop twice: {flat}")
    left = [loop for loop in loops if loop.index not in flat]
    if left:
        raise MeshError(
            f"bridging loops {', '.join(map(str, flat))} leaves "
            f"{'loop' if len(left) == 1 else 'loops'} {', '.join(str(x.index) for x in left)} "
            f"open, so the result would not be closed: {_listing(loops)}"
        )
    return [(flat[i], flat[i + 1]) for i in range(0, len(flat), 2)]


def _annular_pairs(loops: Sequence[Loop]) -> list[tuple[int, int]] | None:
    """Outer-to-outer and bore-to-bore pairs of two annular openings, or ``None`` if the four
    loops are not unambiguously two annuli (two outer loops, each with one bore whose centre is
    within its radius)."""
    outer = [loop for loop in loops if not loop.bore]
    bores = [loop for loop in loops if loop.bore]
    if len(outer) != 2 or len(bores) != 2:
        return None
    owners = []
    for bore in bores:
        inside = [
            o
            for o in outer
            if np.linalg.norm(bore.shape.center - o.shape.center) < o.shape.radius
            and bore.shape.radius < o.shape.radius
        ]
        if len(inside) != 1:
            return None
        owners.append(inside[0].index)
    if owners[0] == owners[1]:
        return None
    first = bores[0] if owners[0] == outer[0].index else bores[1]
    second = bores[1] if first is bores[0] else bores[0]
    return [(outer[0].index, outer[1].index), (first.index, second.index)]


def mesh_arrays(vertices: ArrayLike, faces: ArrayLike) -> tuple[FloatArray, IntArray]:
    """``vertices`` as ``(n, 3)`` float64 and ``faces`` as ``(m, 3)`` int64 indices into them.

    Raises
    ------
    MeshError
        For no triangles, arrays of other shapes, or an index out of range.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if faces.ndim != 2 or faces.shape[1:] != (3,) or not len(faces):
        raise MeshError("the mesh holds no triangles")
    if vertices.ndim != 2 or vertices.shape[1:] != (3,) or faces.min() < 0:
        raise MeshError("vertices must be (n, 3) and faces (m, 3) indices into them")
    if faces.max() >= len(vertices):
        raise MeshError(f"a face uses vertex {faces.max()}, but there are {len(vertices)}")
    return vertices, faces
