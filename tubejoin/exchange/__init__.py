"""Stage 6: file formats behind one registry, and atomic writes.

Each format is a function ``(surface, metadata, options) -> bytes`` registered under the file
extension it owns; adding a format touches only this registry and its own module. The format
modules import :class:`~tubejoin.exchange.surface.Surface` from :mod:`.surface` and this
registry imports them when a format is asked for, so the imports run one way; atomic writes are
in :mod:`.files`. Both are re-exported here.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import SpecError
from .files import missing_folder, partial_files, write_atomic
from .surface import DOUBLE_FORMATS, Surface

__all__ = [
    "DOUBLE_FORMATS",
    "EXPORTERS",
    "GLTF_FRAMES",
    "TEXTURED_FORMATS",
    "TEXT_FORMATS",
    "ExportOptions",
    "Exporter",
    "Surface",
    "encode",
    "format_of",
    "missing_folder",
    "partial_files",
    "write_atomic",
]


def __dir__() -> list[str]:
    """The documented names (:data:`__all__`), for ``dir()`` and completion: not the typing
    and ``__future__`` names this module imports."""
    return sorted(__all__)


GLTF_FRAMES = ("metres", "raw")
"""How glTF files place the mesh: ``metres`` (default) puts a root node on it that scales the
spec's units to metres and turns +Z up into glTF's +Y up; ``raw`` writes the numbers as given."""


@dataclass(frozen=True)
class ExportOptions:
    """Choices an exporter may honour; formats ignore the ones that do not concern them.

    Attributes
    ----------
    gltf_frame : str
        One of :data:`GLTF_FRAMES`.
    """

    gltf_frame: str = "metres"

    def __post_init__(self) -> None:
        if self.gltf_frame not in GLTF_FRAMES:
            raise SpecError(
                "gltf_frame",
                f"must be one of {', '.join(GLTF_FRAMES)}, got {self.gltf_frame!r}",
            )


Exporter = Callable[[Surface, Mapping[str, Any], ExportOptions], bytes]


def _stl(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .stl import export_stl

    return export_stl(surface, metadata)


def _glb(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .gltf import export_glb

    return export_glb(surface, metadata, frame=options.gltf_frame)


def _gltf(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .gltf import export_gltf

    return export_gltf(surface, metadata, frame=options.gltf_frame)


def _obj(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .obj import export_obj

    return export_obj(surface, metadata)


def _ply(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .ply import export_ply

    return export_ply(surface, metadata)


def _3mf(surface: Surface, metadata: Mapping[str, Any], options: ExportOptions) -> bytes:
    from .threemf import export_3mf

    return export_3mf(surface, metadata)


EXPORTERS: dict[str, Exporter] = {
    "stl": _stl,
    "glb": _glb,
    "gltf": _gltf,
    "obj": _obj,
    "ply": _ply,
    "3mf": _3mf,
}
"""Format name (the file extension, lower case) → exporter."""

TEXTURED_FORMATS = frozenset({"glb", "gltf", "obj"})
"""Formats that carry texture coordinates (their surface needs a texture layout)."""

TEXT_FORMATS = frozenset({"gltf", "obj"})
"""Formats whose files are text (safe to print on a terminal); the others are binary."""


def format_of(path: str | os.PathLike[str], explicit: str | None = None) -> str:
    """The format name for ``path``: ``explicit`` if given, else the extension.

    Parameters
    ----------
    path : str or os.PathLike
        The output path.
    explicit : str or None
        A format named by ``--format``, which wins.

    Raises
    ------
    SpecError
        For an unknown format (exit code 2: a usage error): ``format: unknown format 'xyz'; …``
        for an unknown ``explicit``, ``output: unknown format 'xyz' for out.xyz; …`` for an
        unknown extension.
    """
    if explicit and explicit.lower() not in EXPORTERS:
        raise SpecError(
            "format", f"unknown format {explicit!r}; expected one of: {', '.join(EXPORTERS)}"
        )
    name = (explicit or Path(path).suffix.lstrip(".")).lower()
    if name not in EXPORTERS:
        raise SpecError(
            "output",
            f"unknown format {name or '(no extension)'!r} for {os.fspath(path)}; "
            f"expected one of: {', '.join('.' + f for f in EXPORTERS)}",
        )
    return name


def encode(
    surface: Surface,
    fmt: str,
    metadata: Mapping[str, Any],
    options: ExportOptions | None = None,
) -> bytes:
    """The file contents of ``surface`` in format ``fmt`` (a key of :data:`EXPORTERS`).

    Parameters
    ----------
    surface : Surface
    fmt : str
    metadata : mapping
        ``name`` and ``units`` (one of :data:`tubejoin.spec.UNITS`), recorded where the format
        has room for them.
    options : ExportOptions, optional
    """
    return EXPORTERS[fmt](surface, metadata, options or ExportOptions())
