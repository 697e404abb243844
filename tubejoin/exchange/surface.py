"""What every exporter takes: one triangle mesh with its smoothing groups and texture layout.

The format modules import :class:`Surface` from here and the registry in
:mod:`tubejoin.exchange` imports the format modules, so the imports run one way.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..typed import FloatArray, IntArray

if TYPE_CHECKING:
    from .texture import TextureLayout


@dataclass(frozen=True)
class Surface:
    """What an exporter writes.

    Attributes
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward-wound triangles sharing vertices.
    groups : (m,) int or None
        Smoothing group of each face, for formats that carry vertex normals.
    texture : TextureLayout or None
        Where each vertex lies round and along the surface, for formats that carry texture
        coordinates (:mod:`~tubejoin.exchange.texture`); none are written without it.
    double : bool
        Store vertex coordinates as float64 where the format can (:data:`DOUBLE_FORMATS`); the
        others store float32 whatever this says.
    crease : float or None
        For formats that carry split normals (glTF, OBJ): also split them where faces of one
        group meet at more than this angle, in degrees
        (:func:`~tubejoin.exchange.normals.crease_fans`); ``None``: by groups alone.
    """

    vertices: FloatArray
    faces: IntArray
    groups: IntArray | None = None
    texture: TextureLayout | None = None
    double: bool = False
    crease: float | None = None


DOUBLE_FORMATS = ("ply", "obj")
"""Formats that store float64 vertex coordinates when :attr:`Surface.double` is set (PLY as
``double`` properties, OBJ as 17 significant digits)."""
