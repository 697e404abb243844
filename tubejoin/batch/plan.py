"""Planning a batch: inputs to a deterministic list of validated joints, names, outputs, shards.

Inputs are spec files, folders (searched recursively for ``*.yaml`` and ``*.yml``; hidden files
and folders are skipped), multi-document YAML files (``---`` between joints) and *fittings files*:
a single mapping with ``joints:`` (a list of specs) and optionally ``defaults:``, deep-merged
under each joint.

Shards. :func:`shard_of` puts a joint in shard :math:`(\\operatorname{crc32}(name) \\bmod N) + 1`.
The rule depends on the name alone, so every machine agrees on it without coordination, the
``N`` shards cover every joint exactly once, and adding or removing a joint never moves the
others to another shard (a resumed run finds its earlier outputs where it left them). Shard sizes
are even only on average.
"""

from __future__ import annotations

import os
import zlib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..spec import NAME_PATTERN, default_name, parse_spec, read_yaml_documents
from .items import BatchItem

SPEC_SUFFIXES = (".yaml", ".yml")
"""File name endings a folder walk picks up."""

_FITTINGS_KEYS = frozenset({"defaults", "joints"})


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``override`` laid over ``base``: mappings merge recursively, anything else replaces.

    Neither argument is modified.

    Parameters
    ----------
    base : mapping
        The defaults (a fittings file's ``defaults:``).
    override : mapping
        One joint's own fields, which win.

    >>> deep_merge({"start": {"radius": 10, "extend": 5}}, {"start": {"radius": 8}})
    {'start': {'radius': 8, 'extend': 5}}
    """
    merged = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def spec_files(inputs: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The spec files named by ``inputs``, each once, in a deterministic order.

    A file is taken as it is, whatever its name; a folder is walked recursively in sorted order
    for ``*.yaml`` and ``*.yml``, skipping hidden files and folders and not following symbolic
    links to folders.

    Parameters
    ----------
    inputs : iterable of str or os.PathLike
        Spec files and folders, as given on the command line.

    Raises
    ------
    SpecError
        For an input that does not exist.
    """
    found: list[Path] = []
    for entry in map(Path, inputs):
        if entry.is_dir():
            found.extend(_walk(entry))
        elif entry.exists():
            found.append(entry)
        else:
            raise SpecError("", "no such file or folder", os.fspath(entry))
    unique: dict[Path, Path] = {}
    for path in found:
        unique.setdefault(path.resolve(), path)
    return list(unique.values())


def _walk(folder: Path) -> Iterator[Path]:
    for root, folders, files in os.walk(folder):
        folders[:] = sorted(name for name in folders if not name.startswith("."))
        for name in sorted(files):
            if not name.startswith(".") and name.lower().endswith(SPEC_SUFFIXES):
                yield Path(root, name)


def is_fittings(documents: Sequence[Any]) -> bool:
    """Whether parsed YAML documents are a fittings file: one mapping whose keys are
    ``joints`` and optionally ``defaults``.

    Parameters
    ----------
    documents : sequence
        The parsed YAML documents of one file (:func:`tubejoin.spec.read_yaml_documents`).
    """
    if len(documents) != 1 or not isinstance(documents[0], Mapping):
        return False
    keys = set(documents[0])
    return "joints" in keys and keys <= _FITTINGS_KEYS


def file_items(
    path: str | os.PathLike[str], outdir: str | os.PathLike[str], formats: Sequence[str]
) -> list[BatchItem]:
    """Every joint of one spec file, validated, with its output paths under ``outdir``.

    A problem with one joint makes that joint invalid; a problem with the whole file (unreadable,
    malformed YAML, a bad ``defaults:``) makes one invalid item named ``"<file>#1"``.

    Parameters
    ----------
    path : str or os.PathLike
        A spec file, a multi-document file or a fittings file.
    outdir : str or os.PathLike
        The folder the outputs go to.
    formats : sequence of str
        The output formats, each a key of :data:`tubejoin.exchange.EXPORTERS` or ``"png"``.
    """
    source = os.fspath(path)
    try:
        documents = read_yaml_documents(source)
        joints, defaults = _joints_of(documents)
    except SpecError as error:
        return [BatchItem(f"{source}#1", source, 1, error=_message(error))]
    if len(documents) == 1 and not is_fittings(documents):
        return [_item(joints[0], source, None, default_name(source), outdir, formats)]
    merged = [deep_merge(defaults, d) if isinstance(d, Mapping) else d for d in joints]
    return [
        _item(data, source, index, None, outdir, formats)
        for index, data in enumerate(merged, start=1)
    ]


def _joints_of(documents: list[Any]) -> tuple[list[Any], Mapping[str, Any]]:
    if not documents:
        raise SpecError("", "holds no YAML documents")
    if not is_fittings(documents):
        return documents, {}
    fittings = documents[0]
    joints, defaults = fittings["joints"], fittings.get("defaults") or {}
    if not isinstance(joints, list) or not joints:
        raise SpecError("joints", "must be a non-empty list of joint specs")
    if not isinstance(defaults, Mapping):
        raise SpecError("defaults", "must be a mapping of spec fields")
    return joints, defaults


def _item(
    data: Any,
    source: str,
    index: int | None,
    fallback: str | None,
    outdir: str | os.PathLike[str],
    formats: Sequence[str],
) -> BatchItem:
    where = source if index is None else f"{source}#{index}"
    name = _declared_name(data) or (None if _has_name(data) else fallback) or where
    try:
        if fallback is None and not _has_name(data):
            raise SpecError("name", "is required for each joint of a file holding several")
        spec = parse_spec(data, source=where, default_name=fallback)
        outputs = output_paths(outdir, spec.name, formats)
    except SpecError as error:
        return BatchItem(name, source, index, error=_message(error))
    return BatchItem(spec.name, source, index, spec=spec, outputs=outputs)


def _has_name(data: Any) -> bool:
    return isinstance(data, Mapping) and "name" in data


def _declared_name(data: Any) -> str | None:
    """The spec's own ``name`` when it is usable as a file name, else ``None``."""
    name = data.get("name") if isinstance(data, Mapping) else None
    if isinstance(name, str) and NAME_PATTERN.match(name):
        return name
    return None


def _message(error: SpecError) -> str:
    return ": ".join(part for part in (error.field, error.message) if part)


def output_paths(
    outdir: str | os.PathLike[str], name: str, formats: Sequence[str]
) -> tuple[tuple[str, str], ...]:
    """``(format, path)`` of each output ``outdir/<name>.<format>``.

    Parameters
    ----------
    outdir : str or os.PathLike
        The folder the outputs go to.
    name : str
        The joint's name.
    formats : sequence of str
        The output formats.

    Raises
    ------
    SpecError
        When a path would not lie directly inside ``outdir`` (``../x``, ``/x``, ``a/b``).
    """
    separators = {os.sep, os.altsep or os.sep, "/"}
    if not name or set(name) <= {"."} or any(s in name for s in separators):
        raise SpecError("name", f"{name!r} would write outside the output folder")
    return tuple((fmt, os.path.join(outdir, f"{name}.{fmt}")) for fmt in formats)


def duplicate_names(items: Iterable[BatchItem]) -> dict[str, list[str]]:
    """Names used by more than one item, each with the places that use it.

    Names are compared without regard to case: ``Elbow`` and ``elbow`` would be the same file
    on case-insensitive file systems (macOS, Windows).

    Parameters
    ----------
    items : iterable of BatchItem
        The planned joints.
    """
    places: dict[str, list[str]] = {}
    first: dict[str, str] = {}
    for item in items:
        name = first.setdefault(item.name.casefold(), item.name)
        places.setdefault(name, []).append(item.where)
    return {name: where for name, where in places.items() if len(where) > 1}


def plan(
    inputs: Iterable[str | os.PathLike[str]],
    outdir: str | os.PathLike[str],
    formats: Sequence[str] = ("stl",),
    *,
    shard: tuple[int, int] = (1, 1),
) -> list[BatchItem]:
    """Expand inputs into the batch's joints, sorted by name, validated, in one shard.

    Parameters
    ----------
    inputs : iterable of path-like
        Spec files, multi-document files, fittings files and folders.
    outdir : path-like
        Where outputs go; only used to compute paths here (nothing is created).
    formats : sequence of str
        Keys of :data:`tubejoin.exchange.EXPORTERS`, and :data:`PREVIEW_FORMAT` for a picture.
    shard : (int, int)
        ``(i, n)``: keep only the joints of shard ``i`` of ``n`` (see :func:`shard_of`).

    Returns
    -------
    list of BatchItem
        Invalid joints included, with their ``error``.

    Raises
    ------
    SpecError
        For a missing input, when no spec file is found, or when names are not unique across
        the whole batch (checked before sharding, so every shard refuses the same batch).
    """
    files = spec_files(inputs)
    if not files:
        raise SpecError("", "found no *.yaml or *.yml spec files in the inputs")
    items = [item for path in files for item in file_items(path, outdir, formats)]
    duplicates = duplicate_names(items)
    if duplicates:
        listed = "; ".join(f"{name} ({', '.join(where)})" for name, where in duplicates.items())
        raise SpecError("name", f"joint names must be unique across the batch: {listed}")
    index, count = shard
    return sorted(
        (item for item in items if shard_of(item.name, count) == index), key=lambda i: i.name
    )


def shard_of(name: str, count: int) -> int:
    """The 1-based shard of ``count`` that joint ``name`` belongs to: ``crc32(name) % count + 1``.

    Parameters
    ----------
    name : str
        The joint's name.
    count : int
        The number of shards, ≥ 1.

    >>> shard_of("elbow-90", 1)
    1
    """
    return zlib.crc32(name.encode("utf-8")) % count + 1


def parse_shard(text: str) -> tuple[int, int]:
    """``"I/N"`` as ``(i, n)`` with ``1 <= i <= n``.

    Parameters
    ----------
    text : str
        ``--shard``'s value, ``"I/N"``.

    Raises
    ------
    ValueError
        For anything else, e.g. ``"0/4"``, ``"5/4"``, ``"2"``.
    """
    index, slash, count = text.strip().partition("/")
    try:
        i, n = int(index), int(count)
    except ValueError:
        i = n = 0
    if not slash or not 1 <= i <= n:
        raise ValueError(f"must be I/N with 1 <= I <= N (e.g. 3/8), got {text!r}")
    return i, n
