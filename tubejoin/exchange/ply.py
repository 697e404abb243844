"""Binary little-endian PLY with vertex normals: float32 coordinates, or float64 on request.

PLY has one normal per vertex and the vertices stay shared (a PLY reader sees the closed mesh), so
each vertex gets the angle-weighted normal of all its faces
(:func:`~tubejoin.exchange.normals.vertex_normals`): smooth over walls, halfway between wall and
cap on the rings where they meet. Written from numpy records (one header, two record arrays):
trimesh's exporter writes float32 coordinates only, and ``bridge`` keeps a double-precision
input's coordinates bit for bit.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .normals import vertex_normals

if TYPE_CHECKING:
    from .surface import Surface


def export_ply(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """Binary PLY bytes: ``x y z`` (``float``, or ``double`` when ``surface.double``) and
    ``nx ny nz`` (``float``) per vertex, triangles as ``uchar``-counted ``int`` lists.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` and ``units`` go into a header comment (PLY has no standard place for units).
    """
    coordinate = ("double", "<f8") if surface.double else ("float", "<f4")
    vertex = np.empty(
        len(surface.vertices), dtype=[("position", coordinate[1], (3,)), ("normal", "<f4", (3,))]
    )
    vertex["position"] = surface.vertices
    vertex["normal"] = vertex_normals(surface.vertices, surface.faces)
    face = np.empty(len(surface.faces), dtype=[("count", "u1"), ("corners", "<i4", (3,))])
    face["count"] = 3
    face["corners"] = surface.faces
    name = str(metadata.get("name") or "")
    header = "\n".join(
        [
            "ply",
            "format binary_little_endian 1.0",
            f"comment tubejoin {name} units={metadata.get('units', 'mm')}".replace("\n", " "),
            f"element vertex {len(vertex)}",
            *(f"property {coordinate[0]} {axis}" for axis in "xyz"),
            *(f"property float n{axis}" for axis in "xyz"),
            f"element face {len(face)}",
            "property list uchar int vertex_indices",
            "end_header\n",
        ]
    )
    return header.encode("ascii", "replace") + vertex.tobytes() + face.tobytes()
