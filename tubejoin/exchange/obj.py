"""Wavefront OBJ: shared positions, with texture coordinates (``vt``) and normals (``vn``).

OBJ indexes positions, texture coordinates and normals separately (``f v/vt/vn``), so the positions
stay shared — a reader that ignores ``vt``/``vn`` still sees a closed mesh — while each corner gets
the normal and texture coordinate of its smoothing group and seam side
(:func:`~tubejoin.exchange.texture.split_for_shading`). trimesh's exporter writes one ``vt``/``vn``
per position, which would need the vertices split (cracks at every seam for such a reader); this
writer formats the numpy arrays directly. Coordinates are the float32 values the other formats
store (``%.9g`` round-trips them), or with ``Surface.double`` the float64 values (``%.17g``
round-trips those); ``vt`` follows OBJ's convention (``v`` up).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .texture import split_for_shading

if TYPE_CHECKING:
    from .surface import Surface


def format_lines(line: str, values: np.ndarray) -> str:
    """One printf-formatted ``line`` per row of ``values``, in one formatting operation.

    Parameters
    ----------
    line : str
        e.g. ``"v %.9g %.9g %.9g\\n"``: as many placeholders as ``values`` has columns.
    values : (k, c) array
    """
    return (line * len(values)) % tuple(values.ravel().tolist())


def export_obj(surface: Surface, metadata: Mapping[str, Any]) -> bytes:
    """OBJ text as UTF-8 bytes, with the joint's name and units in a header comment.

    Parameters
    ----------
    surface : Surface
    metadata : mapping
        ``name`` and ``units``.
    """
    shaded = split_for_shading(
        surface.vertices, surface.faces, surface.groups, surface.texture, surface.crease
    )
    if surface.double:
        positions, position_line = (
            np.asarray(surface.vertices, np.float64),
            "v %.17g %.17g %.17g\n",
        )
    else:
        positions = np.asarray(surface.vertices, dtype=np.float32).astype(np.float64)
        position_line = "v %.9g %.9g %.9g\n"
    position_index = shaded.source[shaded.faces] + 1  # (m, 3), 1-based
    corner_index = shaded.faces + 1
    parts = [
        f"# tubejoin {metadata.get('name', '')} units={metadata.get('units', 'mm')}\n",
        f"o {metadata.get('name') or 'joint'}\n",
        format_lines(position_line, positions),
    ]
    if shaded.uv is not None:
        uv = shaded.uv.astype(np.float32).astype(np.float64)
        parts.append(format_lines("vt %.9g %.9g\n", uv))
        corners = np.stack([position_index, corner_index, corner_index], axis=-1)
        face_line = "f" + " %d/%d/%d" * 3 + "\n"
    else:
        corners = np.stack([position_index, corner_index], axis=-1)
        face_line = "f" + " %d//%d" * 3 + "\n"
    normals = shaded.normals.astype(np.float32).astype(np.float64)
    parts.append(format_lines("vn %.9g %.9g %.9g\n", normals))
    parts.append(format_lines(face_line, corners.reshape(len(corners), -1)))
    return "".join(parts).encode("utf-8")
