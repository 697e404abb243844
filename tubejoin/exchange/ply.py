"""Binary little-endian PLY with vertex normals, through trimesh's exporter.

PLY has one normal per vertex and the vertices stay shared (a PLY reader sees the closed mesh), so
each vertex gets the angle-weighted normal of all its faces
(:func:`~tubejoin.exchange.normals.vertex_normals`): smooth over walls, halfway between wall and
cap on the rings where they meet.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from .normals import vertex_normals

if TYPE_CHECKING:
    from . import Surface


def export_ply(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """Binary PLY bytes: ``x y z nx ny nz`` per vertex (float32), triangles as vertex lists.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        Unused: PLY has no standard place for units.
    """
    import trimesh

    mesh = trimesh.Trimesh(
        vertices=surface.vertices,
        faces=surface.faces,
        vertex_normals=vertex_normals(surface.vertices, surface.faces),
        process=False,
        validate=False,
    )
    return bytes(trimesh.exchange.ply.export_ply(mesh, encoding="binary", vertex_normal=True))
