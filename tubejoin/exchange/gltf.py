"""glTF 2.0 (``.gltf`` with embedded buffers, ``.glb``) through trimesh's exporter.

Vertex normals are included: smooth over each wall, flat over caps and rims (vertices are split
between smoothing groups, :func:`~tubejoin.exchange.normals.split_by_groups`). The joint's
``name`` and ``units`` go into ``asset.extras``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from .._version import __version__
from .normals import split_by_groups

if TYPE_CHECKING:
    from . import Surface


def _scene(surface: Surface, metadata: Mapping[str, Any]) -> Any:
    import trimesh

    vertices, faces, normals = split_by_groups(surface.vertices, surface.faces, surface.groups)
    mesh = trimesh.Trimesh(
        vertices=vertices, faces=faces, vertex_normals=normals, process=False, validate=False
    )
    scene = trimesh.Scene()
    scene.add_geometry(mesh, geom_name=str(metadata.get("name") or "joint"))
    return scene


_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963


def _set_buffer_view_targets(tree: dict[str, Any]) -> None:
    """Mark vertex and index buffer views with their ``target`` (the validator hints at it)."""
    views = tree.get("bufferViews")
    if not views:
        return
    accessors = tree["accessors"]
    for mesh in tree.get("meshes", []):
        for primitive in mesh.get("primitives", []):
            for accessor in primitive.get("attributes", {}).values():
                views[accessors[accessor]["bufferView"]]["target"] = _ARRAY_BUFFER
            if "indices" in primitive:
                views[accessors[primitive["indices"]]["bufferView"]]["target"] = (
                    _ELEMENT_ARRAY_BUFFER
                )


def _asset(metadata: Mapping[str, Any]) -> Any:
    def postprocess(tree: dict[str, Any]) -> None:
        tree["asset"] = {
            "version": "2.0",
            "generator": f"tubejoin {__version__}",
            "extras": {"units": metadata.get("units", "mm"), "name": metadata.get("name")},
        }
        _set_buffer_view_targets(tree)

    return postprocess


def export_glb(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """GLB bytes of a mesh with vertex normals and units in ``asset.extras``.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` and ``units``.
    """
    from trimesh.exchange.gltf import export_glb as trimesh_glb

    return bytes(
        trimesh_glb(
            _scene(surface, metadata), include_normals=True, tree_postprocessor=_asset(metadata)
        )
    )


def export_gltf(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """A self-contained ``.gltf`` (JSON, buffers embedded as base64); see :func:`export_glb`."""
    from trimesh.exchange.gltf import export_gltf as trimesh_gltf

    files = trimesh_gltf(
        _scene(surface, metadata),
        include_normals=True,
        merge_buffers=True,
        embed_buffers=True,
        tree_postprocessor=_asset(metadata),
    )
    tree = json.loads(files["model.gltf"])
    _set_buffer_view_targets(tree)  # trimesh adds the buffer views after its postprocessor
    return json.dumps(tree, separators=(",", ":")).encode("utf-8")
