"""Stage 6: file formats behind one registry, and atomic writes.

Each format is a function ``(surface, metadata, options) -> bytes`` registered under the file
extension it owns; adding a format touches only this registry and its own module.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import OutputError, OutputExists, SpecError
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


def _read_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _read_umask()
"""The process's umask, read once at import (reading it means setting it, which is not safe
while other threads create files); written files get the permissions ``0o666 & ~umask``."""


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

    Raises
    ------
    SpecError
        For an unknown format (exit code 2: a usage error).
    """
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


_PARTIAL_SUFFIX = ".part"
"""Temporary files of :func:`write_atomic` are ``.<name>.<8 random characters>.part``."""


def missing_folder(folder: Path) -> str:
    """Why ``folder``, which is not a directory, cannot hold an output: ``folder out does not
    exist``, or ``hose.stl is a file, not a folder`` when it or the first of its parents that
    exists is a file."""
    existing = next((p for p in (folder, *folder.parents) if p.exists()), None)
    if existing is not None and not existing.is_dir():
        return f"{os.fspath(existing)} is a file, not a folder"
    return f"folder {os.fspath(folder)} does not exist"


def write_atomic(path: str | os.PathLike[str], data: bytes, *, overwrite: bool = False) -> None:
    """Write ``data`` to ``path`` so that no reader ever sees a partial file.

    The bytes go to a temporary file in the same folder, are flushed to disk and then renamed
    into place. Without ``overwrite`` the final step is a hard link, which fails rather than
    replace a file that appeared meanwhile.

    Raises
    ------
    OutputExists
        When ``path`` exists and ``overwrite`` is false; ``path`` is left untouched.
    OutputError
        When the folder of ``path`` does not exist (:func:`missing_folder`).
    """
    target = Path(path)
    if not overwrite and target.exists():
        raise OutputExists(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{os.fspath(path)}: {missing_folder(folder)}")
    handle, temporary = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=_PARTIAL_SUFFIX, dir=folder
    )
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, 0o666 & ~_UMASK)
        if overwrite:
            os.replace(temporary, target)
        else:
            try:
                os.link(temporary, target)
            except FileExistsError:
                raise OutputExists(os.fspath(path)) from None
            except OSError:  # file systems without hard links
                if target.exists():
                    raise OutputExists(os.fspath(path)) from None
                os.replace(temporary, target)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)


def partial_files(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The temporary files that :func:`write_atomic` left beside ``paths``, sorted.

    A writer killed between creating its temporary file and renaming it into place leaves
    ``.<name>.<8 random characters>.part`` in the folder of ``<name>``; one listing per folder.
    """
    wanted: dict[Path, set[str]] = {}
    for path in map(Path, paths):
        wanted.setdefault(path.parent, set()).add(path.name)
    found: list[Path] = []
    for folder, names in wanted.items():
        with contextlib.suppress(FileNotFoundError), os.scandir(folder) as entries:
            for entry in entries:
                stem = entry.name.removesuffix(_PARTIAL_SUFFIX)
                name, _, random = stem[1:].rpartition(".")
                partial = stem != entry.name and stem.startswith(".") and len(random) == 8
                if partial and name in names:
                    found.append(folder / entry.name)
    return sorted(found)
