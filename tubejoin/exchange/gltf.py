r"""glTF 2.0: ``.glb`` and ``.gltf`` (buffers embedded), in metres and +Y up by default.

glTF's unit is the metre and its up axis +Y (glTF 2.0 §3.4), while specs — like CAD and printers —
are in millimetres (or ``units``) with +Z up. The mesh data stays in the spec's units, exact; with
``frame="metres"`` (default) a root node converts for viewers: scale :data:`METRES_PER_UNIT` of
the units and the rotation of −90° about x (:math:`(x, y, z) \mapsto (x, z, -y)`, quaternion
:data:`Z_UP_TO_Y_UP`). ``frame="raw"`` leaves the root node without a transform. The mesh node
is the root's only child in both.

Each primitive has ``POSITION``, ``NORMAL`` (smooth over walls, flat over caps and rims:
:func:`~tubejoin.exchange.texture.split_for_shading`) and, when the surface has a texture layout,
``TEXCOORD_0`` with the seam duplicated; its material is core metallic-roughness (no extensions)
with a 1×1 white base-colour texture, so the texture coordinates are in use (the Khronos
validator reports unused ones) and a user can swap in an image. ``asset.extras`` records
``units`` (of the mesh data), ``name`` and ``frame``.

Written here rather than through trimesh's exporter: that needed three post-processing passes
(buffer-view targets, the node hierarchy, asset extras) and Pillow to embed a texture; this
writer is one pass over numpy buffers.
"""

from __future__ import annotations

import base64
import json
import math
import struct
import zlib
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .._version import __version__
from .texture import split_for_shading

if TYPE_CHECKING:
    from .surface import Surface

METRES_PER_UNIT = {"mm": 0.001, "cm": 0.01, "m": 1.0, "in": 0.0254}
"""Scale of the root node for each spec unit."""

Z_UP_TO_Y_UP = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))
"""Unit quaternion ``(x, y, z, w)`` of −90° about x: +Z up becomes +Y up, +Y becomes −Z."""

BASE_COLOR = (0.8, 0.8, 0.8, 1.0)
METALLIC, ROUGHNESS = 0.0, 0.5

_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_FLOAT, _UNSIGNED_INT = 5126, 5125
_LINEAR, _LINEAR_MIPMAP_LINEAR, _REPEAT = 9729, 9987, 10497


def _png_white_pixel() -> bytes:
    """A 1×1 opaque white RGB PNG, built byte for byte (no image library, no timestamps)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data))
            + kind
            + data
            + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
        )

    header = struct.pack(">IIBBBBB", 1, 1, 8, 2, 0, 0, 0)  # 1×1, 8-bit, RGB
    pixels = zlib.compress(b"\x00\xff\xff\xff", 9)  # filter byte 0, one white pixel
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", pixels)
        + chunk(b"IEND", b"")
    )


WHITE_PIXEL_PNG = _png_white_pixel()


class _Buffer:
    """One binary buffer of 4-byte-aligned views, with their accessors."""

    def __init__(self) -> None:
        self.parts: list[bytes] = []
        self.views: list[dict[str, Any]] = []
        self.accessors: list[dict[str, Any]] = []
        self.length = 0

    def view(self, data: bytes, target: int | None = None) -> int:
        padding = (-self.length) % 4
        self.parts.append(b"\x00" * padding)
        self.length += padding
        view: dict[str, Any] = {"buffer": 0, "byteOffset": self.length, "byteLength": len(data)}
        if target is not None:
            view["target"] = target
        self.parts.append(data)
        self.length += len(data)
        self.views.append(view)
        return len(self.views) - 1

    def accessor(self, array: np.ndarray, kind: str, target: int, *, bounds: bool = False) -> int:
        accessor: dict[str, Any] = {
            "bufferView": self.view(array.tobytes(), target),
            "componentType": _FLOAT if array.dtype == np.float32 else _UNSIGNED_INT,
            "count": len(array) if kind != "SCALAR" else array.size,
            "type": kind,
        }
        if bounds:
            accessor["min"] = [float(x) for x in array.min(axis=0)]
            accessor["max"] = [float(x) for x in array.max(axis=0)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def data(self) -> bytes:
        return b"".join(self.parts) + b"\x00" * ((-self.length) % 4)


def gltf_document(
    surface: Surface, metadata: Mapping[str, Any], *, frame: str = "metres"
) -> tuple[dict[str, Any], bytes]:
    """The glTF JSON tree and its one binary buffer.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` and ``units``.
    frame : {"metres", "raw"}

    Returns
    -------
    tree : dict
        ``buffers[0]`` has its ``byteLength`` but no ``uri``.
    buffer : bytes
        4-byte aligned.
    """
    name = str(metadata.get("name") or "joint")
    units = str(metadata.get("units", "mm"))
    shaded = split_for_shading(
        surface.vertices, surface.faces, surface.groups, surface.texture, surface.crease
    )
    buffer = _Buffer()
    indices = buffer.accessor(
        np.ascontiguousarray(shaded.faces, dtype="<u4").ravel(), "SCALAR", _ELEMENT_ARRAY_BUFFER
    )
    attributes = {
        "POSITION": buffer.accessor(
            shaded.vertices.astype("<f4"), "VEC3", _ARRAY_BUFFER, bounds=True
        ),
        "NORMAL": buffer.accessor(shaded.normals.astype("<f4"), "VEC3", _ARRAY_BUFFER),
    }
    primitive: dict[str, Any] = {"attributes": attributes, "indices": indices, "material": 0}
    pbr: dict[str, Any] = {
        "baseColorFactor": list(BASE_COLOR),
        "metallicFactor": METALLIC,
        "roughnessFactor": ROUGHNESS,
    }
    tree: dict[str, Any] = {
        "asset": {
            "version": "2.0",
            "generator": f"tubejoin {__version__}",
            "extras": {"units": units, "name": metadata.get("name"), "frame": frame},
        },
        "scene": 0,
        "scenes": [{"name": name, "nodes": [0]}],
        "nodes": [{"name": name, "children": [1]}, {"name": f"{name}-mesh", "mesh": 0}],
        "meshes": [{"name": name, "primitives": [primitive]}],
        "materials": [{"name": "tubejoin-default", "pbrMetallicRoughness": pbr}],
    }
    if frame == "metres":
        scale = METRES_PER_UNIT[units]
        tree["nodes"][0].update(rotation=list(Z_UP_TO_Y_UP), scale=[scale, scale, scale])
    if shaded.uv is not None:
        uv = np.column_stack([shaded.uv[:, 0], 1.0 - shaded.uv[:, 1]])  # glTF's v runs down
        attributes["TEXCOORD_0"] = buffer.accessor(uv.astype("<f4"), "VEC2", _ARRAY_BUFFER)
        pbr["baseColorTexture"] = {"index": 0, "texCoord": 0}
        tree["samplers"] = [
            {
                "magFilter": _LINEAR,
                "minFilter": _LINEAR_MIPMAP_LINEAR,
                "wrapS": _REPEAT,
                "wrapT": _REPEAT,
            }
        ]
        tree["images"] = [{"bufferView": buffer.view(WHITE_PIXEL_PNG), "mimeType": "image/png"}]
        tree["textures"] = [{"sampler": 0, "source": 0}]
    data = buffer.data()
    tree.update(
        accessors=buffer.accessors, bufferViews=buffer.views, buffers=[{"byteLength": len(data)}]
    )
    return tree, data


def _json(tree: dict[str, Any]) -> bytes:
    return json.dumps(tree, separators=(",", ":")).encode("utf-8")


def export_glb(surface: Surface, metadata: Mapping[str, Any], *, frame: str = "metres") -> bytes:
    """GLB bytes: a 12-byte header, the JSON chunk (space-padded) and the binary chunk.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` and ``units``.
    frame : {"metres", "raw"}
        See the module docstring.
    """
    tree, data = gltf_document(surface, metadata, frame=frame)
    text = _json(tree)
    text += b" " * ((-len(text)) % 4)
    length = 12 + 8 + len(text) + 8 + len(data)
    return b"".join(
        [
            struct.pack("<4sII", b"glTF", 2, length),
            struct.pack("<I4s", len(text), b"JSON"),
            text,
            struct.pack("<I4s", len(data), b"BIN\x00"),
            data,
        ]
    )


def export_gltf(surface: Surface, metadata: Mapping[str, Any], *, frame: str = "metres") -> bytes:
    """A self-contained ``.gltf`` (JSON, the buffer embedded as base64); see :func:`export_glb`."""
    tree, data = gltf_document(surface, metadata, frame=frame)
    tree["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(
        data
    ).decode("ascii")
    return _json(tree)
