"""Many joints at once: plan a batch from spec files, then build it across processes.

Planning (:func:`plan`) runs in the calling process before any work: it expands the inputs into a
deterministic list of :class:`BatchItem`, validates every spec, rejects duplicate names and
decides each joint's output paths. Running (:func:`run`) builds, checks and writes the joints that
need it, in-process or in a pool of worker processes, and returns one small result per joint.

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
import time
import zlib
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import CheckFailed, OutputExists, SpecError
from .limits import MAX_VERTICES
from .spec import NAME_PATTERN, Spec, default_name, parse_spec, read_yaml_documents

STATUSES = ("ok", "skipped", "invalid", "failed", "error")
"""Status of a joint in a batch report.

``ok`` built and written; ``skipped`` every output existed already; ``invalid`` the spec is
wrong (nothing built); ``failed`` the mesh failed its check (nothing written); ``error`` anything
else went wrong (nothing written by that step).
"""

PROBLEMS = ("invalid", "failed", "error")
"""Statuses that make a batch exit with code 1."""

SPEC_SUFFIXES = (".yaml", ".yml")
"""File name endings a folder walk picks up."""

_FITTINGS_KEYS = frozenset({"defaults", "joints"})


@dataclass(frozen=True)
class BatchItem:
    """One joint of a batch, as planned.

    Attributes
    ----------
    name : str
        The joint's name; for a joint whose name cannot be determined, ``"<file>#<index>"``.
    source : str
        The file it came from.
    index : int or None
        1-based position of the joint in a file holding several (a document, or an entry of a
        fittings file's ``joints:``); ``None`` for a single-spec file.
    spec : Spec or None
        The validated spec; ``None`` when the joint is invalid.
    error : str or None
        Why the joint is invalid; ``None`` when it is valid.
    outputs : tuple of (str, str)
        ``(format, path)`` of every output, in the order of the requested formats; empty when the
        joint is invalid.
    """

    name: str
    source: str
    index: int | None = None
    spec: Spec | None = None
    error: str | None = None
    outputs: tuple[tuple[str, str], ...] = ()

    @property
    def where(self) -> str:
        """``"<file>"`` or ``"<file>#<index>"``: where the joint is, for messages and reports."""
        return self.source if self.index is None else f"{self.source}#{self.index}"


@dataclass(frozen=True)
class BuildOptions:
    """How every joint of a batch is built (see :func:`tubejoin.build`).

    Attributes
    ----------
    max_vertices : int
        Joints with more vertices are invalid.
    self_check : bool
        Look for self-intersection; skipping it is faster but unsafe.
    """

    max_vertices: int = MAX_VERTICES
    self_check: bool = True


@dataclass(frozen=True)
class Task:
    """What a worker process needs to build one joint: small and picklable.

    Attributes
    ----------
    name, source : str
    spec : Spec
    outputs : tuple of (str, str)
        ``(format, path)`` of every output of the joint.
    kept : tuple of str
        Those of ``outputs`` that exist already and are left alone.
    overwrite : bool
    options : BuildOptions
    """

    name: str
    source: str
    spec: Spec
    outputs: tuple[tuple[str, str], ...]
    kept: tuple[str, ...] = ()
    overwrite: bool = False
    options: BuildOptions = field(default_factory=BuildOptions)


@dataclass
class Summary:
    """Counts and totals of a batch run."""

    joints: int = 0
    counts: dict[str, int] = field(default_factory=lambda: dict.fromkeys(STATUSES, 0))
    not_run: int = 0
    triangles: int = 0
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        """True when no joint is ``invalid``, ``failed`` or ``error``."""
        return not any(self.counts[status] for status in PROBLEMS)

    def line(self) -> str:
        """One line, e.g. ``batch: 12 joints: 9 built, 2 skipped, 1 failed; 48,000 triangles;
        3.2 s``."""
        parts = [f"{self.counts['ok']} built", f"{self.counts['skipped']} skipped"]
        parts += [f"{self.counts[status]} {status}" for status in PROBLEMS if self.counts[status]]
        parts += [f"{self.not_run} not run"] if self.not_run else []
        return (
            f"batch: {self.joints} joints: {', '.join(parts)}; "
            f"{self.triangles:,} triangles; {self.seconds:.1f} s"
        )

    def to_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready data."""
        return {
            "joints": self.joints,
            **self.counts,
            "not_run": self.not_run,
            "triangles": self.triangles,
            "seconds": self.seconds,
            "passed": self.passed,
        }


# --- planning -------------------------------------------------------------------------------


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``override`` laid over ``base``: mappings merge recursively, anything else replaces.

    Neither argument is modified.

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
    ``joints`` and optionally ``defaults``."""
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

    >>> shard_of("elbow-90", 1)
    1
    """
    return zlib.crc32(name.encode("utf-8")) % count + 1


def parse_shard(text: str) -> tuple[int, int]:
    """``"I/N"`` as ``(i, n)`` with ``1 <= i <= n``.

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


# --- running --------------------------------------------------------------------------------


def result(
    item: BatchItem | Task, status: str, message: str = "", **values: Any
) -> dict[str, Any]:
    """A report entry: ``name, source, status, message, outputs, triangles, volume, genus,
    seconds``."""
    source = item.where if isinstance(item, BatchItem) else item.source
    return {
        "name": item.name,
        "source": source,
        "status": status,
        "message": message,
        "outputs": values.get("outputs", []),
        "triangles": values.get("triangles"),
        "volume": values.get("volume"),
        "genus": values.get("genus"),
        "seconds": values.get("seconds", 0.0),
    }


def triage(
    item: BatchItem, *, overwrite: bool = False, options: BuildOptions | None = None
) -> Task | dict[str, Any]:
    """A :class:`Task` for an item that needs building, or its final result when it does not
    (``invalid``, or ``skipped`` because every output exists and ``overwrite`` is false)."""
    if item.spec is None:
        return result(item, "invalid", item.error or "invalid spec")
    existing = () if overwrite else tuple(p for _, p in item.outputs if os.path.exists(p))
    if len(existing) == len(item.outputs):
        return result(item, "skipped", "outputs exist", outputs=list(existing))
    return Task(
        item.name,
        item.where,
        item.spec,
        item.outputs,
        existing,
        overwrite,
        options or BuildOptions(),
    )


@dataclass(frozen=True)
class Prepared:
    """A joint built, checked and encoded, its files not yet written."""

    task: Task
    encoded: list[tuple[str, bytes]]
    values: dict[str, Any]
    started: float


def prepare_task(task: Task) -> Prepared | dict[str, Any]:
    """Build, check and encode one joint; never raises.

    Returns
    -------
    Prepared or dict
        The encoded outputs (every format encoded before any is written), or the joint's final
        report entry when it is ``invalid``, ``failed`` or an ``error``.
    """
    from .joint import build

    started = time.perf_counter()
    values: dict[str, Any] = {}
    try:
        joint = build(
            task.spec,
            max_vertices=task.options.max_vertices,
            self_check=task.options.self_check,
        )
        report = joint.report
        assert report is not None
        values = {"triangles": report.triangles, "volume": report.volume, "genus": report.genus}
        if not report.passed:
            raise CheckFailed(report)
        encoded = [
            (path, encode_output(joint, fmt))
            for fmt, path in task.outputs
            if path not in task.kept
        ]
        return Prepared(task, encoded, values, started)
    except SpecError as error:
        status, message = "invalid", _message(error)
    except CheckFailed as error:
        status, message = "failed", str(error)
    except Exception as error:
        status, message = "error", f"unexpected {type(error).__name__}: {error}"
    seconds = time.perf_counter() - started
    return result(task, status, message, seconds=seconds, **values)


def write_prepared(prepared: Prepared | dict[str, Any]) -> dict[str, Any]:
    """Write a prepared joint's files atomically and return its report entry; never raises."""
    if isinstance(prepared, dict):
        return prepared
    task = prepared.task
    try:
        status, message = "ok", _write_outputs(task, prepared.encoded)
    except Exception as error:
        status, message = "error", f"unexpected {type(error).__name__}: {error}"
    outputs = [path for _, path in task.outputs] if status == "ok" else []
    seconds = time.perf_counter() - prepared.started
    return result(task, status, message, outputs=outputs, seconds=seconds, **prepared.values)


def build_task(task: Task) -> dict[str, Any]:
    """Build, check, encode and atomically write one joint; never raises.

    Returns
    -------
    dict
        The joint's report entry (see :func:`result`).
    """
    return write_prepared(prepare_task(task))


PREVIEW_FORMAT = "png"
"""The output "format" of ``--preview``: a picture (:func:`tubejoin.preview.preview_png`)."""


def encode_output(joint: Any, fmt: str) -> bytes:
    """The bytes of one output of a joint: a mesh format, or the ``png`` preview."""
    if fmt == PREVIEW_FORMAT:
        from .preview import preview_png

        return preview_png(joint)
    return bytes(joint.encode(fmt))


def _write_outputs(task: Task, encoded: list[tuple[str, bytes]]) -> str:
    from .exchange import write_atomic

    written, kept = [], list(task.kept)
    for path, data in encoded:
        try:
            write_atomic(path, data, overwrite=task.overwrite)
            written.append(path)
        except OutputExists:  # appeared meanwhile, e.g. written by an overlapping run
            kept.append(path)
    message = f"wrote {', '.join(map(os.path.basename, written))}" if written else "wrote nothing"
    if kept:
        message += f"; kept existing {', '.join(map(os.path.basename, kept))}"
    return message


def _warm_up() -> None:
    """Import the heavy modules (numpy, manifold3d, the exporters) once per worker process."""
    from . import joint  # noqa: F401  (imports the geometry stages and the checker)
    from .exchange import gltf, stl  # noqa: F401


def default_jobs() -> int:
    """The number of CPUs this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


def run(
    items: Sequence[BatchItem],
    *,
    jobs: int | None = None,
    overwrite: bool = False,
    fail_fast: bool = False,
    options: BuildOptions | None = None,
    on_result: Callable[[dict[str, Any]], None] | None = None,
) -> tuple[list[dict[str, Any]], Summary]:
    """Build every item that needs it and report on all of them.

    Parameters
    ----------
    items : sequence of BatchItem
        From :func:`plan`; their output folder must exist.
    jobs : int, optional
        Worker processes (default: :func:`default_jobs`); with 1 the joints are built in this
        process.
    overwrite : bool
        Rebuild and replace outputs that exist; otherwise a joint whose outputs all exist is
        ``skipped`` and one with some of them is built and only the missing ones written.
    fail_fast : bool
        After the first ``invalid``, ``failed`` or ``error`` joint, start no more builds; the
        joints not started are left out of the results and counted as ``not_run``. An invalid
        spec found while planning stops the batch before any build.
    options : BuildOptions, optional
        The vertex cap and the self-intersection switch for every joint.
    on_result : callable, optional
        Called with each result as it arrives (for a progress bar).

    Returns
    -------
    results : list of dict
        One entry per joint that was looked at (see :func:`result`), sorted by name.
    summary : Summary
    """
    started = time.perf_counter()
    notify = on_result or (lambda _: None)
    results: list[dict[str, Any]] = []
    tasks: list[Task] = []
    for item in items:
        triaged = triage(item, overwrite=overwrite, options=options)
        if isinstance(triaged, Task):
            tasks.append(triaged)
        else:
            results.append(triaged)
            notify(triaged)
    stop = fail_fast and any(entry["status"] in PROBLEMS for entry in results)
    pending = [] if stop else tasks
    jobs = min(jobs or default_jobs(), len(pending)) or 1
    for entry in _execute(pending, jobs, fail_fast):
        results.append(entry)
        notify(entry)
    results.sort(key=lambda entry: entry["name"])
    summary = Summary(joints=len(items), not_run=len(items) - len(results))
    for entry in results:
        summary.counts[entry["status"]] += 1
        if entry["status"] == "ok":
            summary.triangles += entry["triangles"]
    summary.seconds = time.perf_counter() - started
    return results, summary


def _execute(tasks: Sequence[Task], jobs: int, fail_fast: bool) -> Iterator[dict[str, Any]]:
    if jobs > 1:
        yield from _execute_pool(tasks, jobs, fail_fast)
        return
    for chunk in _chunks(tasks, 1):
        entries = build_chunk(chunk, fail_fast)
        yield from entries
        if fail_fast and any(entry["status"] in PROBLEMS for entry in entries):
            return


def build_chunk(tasks: Sequence[Task], fail_fast: bool = False) -> list[dict[str, Any]]:
    """:func:`build_task` for each of ``tasks`` in turn, in one call.

    A writer thread writes (and flushes to disk) each joint's files while the next joint is
    built: flushing releases the GIL, and on this workload it is a fifth of a joint's time.
    With ``fail_fast`` the chunk stops after its first joint that is ``invalid`` or ``failed``
    or hits an ``error`` while building; the rest of it is not run (and not reported).
    """
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as writer:
        pending = []
        for task in tasks:
            prepared = prepare_task(task)
            pending.append(writer.submit(write_prepared, prepared))
            if fail_fast and isinstance(prepared, dict) and prepared["status"] in PROBLEMS:
                break
        return [future.result() for future in pending]


CHUNK_TASKS = 16
"""Most joints sent to a worker in one call; fewer when there are few per worker."""


def _chunks(tasks: Sequence[Task], jobs: int) -> Iterator[Sequence[Task]]:
    """Consecutive slices of ``tasks``: large enough that inter-process calls cost little next
    to the builds, small enough that every worker gets several."""
    size = max(1, min(CHUNK_TASKS, len(tasks) // (8 * jobs)))
    for start in range(0, len(tasks), size):
        yield tasks[start : start + size]


def _execute_pool(tasks: Sequence[Task], jobs: int, fail_fast: bool) -> Iterator[dict[str, Any]]:
    """Run tasks in ``jobs`` spawned processes, in chunks, at most ``2 * jobs`` chunks in flight.

    Chunks are submitted in order, so a stop (``fail_fast``, or a worker process that died and
    broke the pool) leaves a suffix of the tasks not run, apart from the rest of the chunks that
    were running.
    """
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    queue = _chunks(tasks, jobs)
    running: dict[Any, Sequence[Task]] = {}
    stopping = False
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_warm_up) as pool:
        try:
            while True:
                while not stopping and len(running) < 2 * jobs:
                    chunk = next(queue, None)
                    if chunk is None:
                        break
                    try:
                        running[pool.submit(build_chunk, chunk, fail_fast)] = chunk
                    except BrokenProcessPool:
                        for task in chunk:
                            yield result(task, "error", "not run: a worker process ended abruptly")
                        stopping = True
                if not running:
                    return
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in sorted(done, key=lambda f: running[f][0].name):
                    chunk = running.pop(future)
                    try:
                        entries = future.result()
                    except BrokenProcessPool:
                        entries = [
                            result(task, "error", "a worker process ended abruptly")
                            for task in chunk
                        ]
                        stopping = True
                    for entry in entries:
                        stopping = stopping or (fail_fast and entry["status"] in PROBLEMS)
                        yield entry
        finally:
            for future in running:
                future.cancel()


def report(results: Sequence[Mapping[str, Any]], summary: Summary, **extra: Any) -> dict[str, Any]:
    """The JSON report: ``{"joints": [...], "summary": {...}}``; ``extra`` goes into the
    summary (e.g. ``shard``, ``formats``, ``jobs``)."""
    return {"joints": list(results), "summary": {**summary.to_dict(), **extra}}
