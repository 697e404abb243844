"""Atomic writes: no reader ever sees a partial file, and an existing file is kept unless asked.

Temporary files are named so that :func:`partial_files` finds what a killed writer left.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from ..errors import OutputError, OutputExists


def _read_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _read_umask()
"""The process's umask, read once at import (reading it means setting it, which is not safe
while other threads create files); written files get the permissions ``0o666 & ~umask``."""


_PARTIAL_SUFFIX = ".part"
"""Temporary files of :func:`write_atomic` are ``.<name>.<8 random characters>.part``."""


def missing_folder(folder: Path) -> str:
    """Why ``folder``, which is not a directory, cannot hold an output: ``folder out does not
    exist``, or ``hose.stl is a file, not a folder`` when it or the first of its parents that
    exists is a file.

    Parameters
    ----------
    folder : Path
        The folder an output was to be written in.
    """
    existing = next((p for p in (folder, *folder.parents) if p.exists()), None)
    if existing is not None and not existing.is_dir():
        return f"{os.fspath(existing)} is a file, not a folder"
    return f"folder {os.fspath(folder)} does not exist"


def write_atomic(path: str | os.PathLike[str], data: bytes, *, overwrite: bool = False) -> None:
    """Write ``data`` to ``path`` so that no reader ever sees a partial file.

    The bytes go to a temporary file in the same folder, are flushed to disk and then renamed
    into place. Without ``overwrite`` the final step is a hard link, which fails rather than
    replace a file that appeared meanwhile.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    data : bytes
        Its whole contents.
    overwrite : bool
        Replace ``path`` if it exists.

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

    Parameters
    ----------
    paths : iterable of str or os.PathLike
        The outputs whose folders are searched.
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
