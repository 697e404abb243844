"""Wavefront OBJ and binary PLY through trimesh's exporters (shared vertices, no normals)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from . import Surface


def _mesh(surface: Surface) -> Any:
    import trimesh

    return trimesh.Trimesh(
        vertices=surface.vertices, faces=surface.faces, process=False, validate=False
    )


def export_obj(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """OBJ text as UTF-8 bytes, with the joint's name and units in a header comment."""
    import trimesh

    text = trimesh.exchange.obj.export_obj(
        _mesh(surface),
        include_normals=False,
        include_color=False,
        include_texture=False,
        write_texture=False,
        header=f"tubejoin {metadata.get('name', '')} units={metadata.get('units', 'mm')}",
    )
    return text.encode("utf-8")


def export_ply(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """Binary little-endian PLY: float32 vertices, or float64 when ``surface.double``."""
    import trimesh

    if surface.double:
        return _double_ply(surface)
    return bytes(trimesh.exchange.ply.export_ply(_mesh(surface), encoding="binary"))


def _double_ply(surface: Surface) -> bytes:
    """Binary little-endian PLY with ``double`` x, y, z (trimesh's exporter writes float32)."""
    import numpy as np

    vertices = np.ascontiguousarray(surface.vertices, dtype="<f8")
    records = np.empty(len(surface.faces), dtype=[("count", "u1"), ("corners", "<i4", (3,))])
    records["count"] = 3
    records["corners"] = surface.faces
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        "property double x\nproperty double y\nproperty double z\n"
        f"element face {len(records)}\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    return header.encode("ascii") + vertices.tobytes() + records.tobytes()
