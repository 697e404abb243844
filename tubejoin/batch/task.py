"""One joint of a batch: triage, build, check, encode and write it atomically; never raises."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from typing import Any

from ..errors import CheckFailed, OutputExists, SpecError
from ..results import BuildResult, Status
from .items import BatchItem, BuildOptions, Task
from .plan import _message
from .report import result


def triage(
    item: BatchItem, *, overwrite: bool = False, options: BuildOptions | None = None
) -> Task | BuildResult:
    """A :class:`Task` for an item that needs building, or its final result when it does not
    (``invalid``, or ``skipped`` because every output exists and ``overwrite`` is false).

    Parameters
    ----------
    item : BatchItem
        The planned joint.
    overwrite : bool
        Rebuild and replace outputs that exist.
    options : BuildOptions or None
        How to build (default: :class:`BuildOptions` ``()``).
    """
    if item.spec is None:
        return result(item, Status.INVALID, item.error or "invalid spec")
    existing = () if overwrite else tuple(p for _, p in item.outputs if os.path.exists(p))
    if len(existing) == len(item.outputs):
        return result(item, Status.SKIPPED, "outputs exist", outputs=list(existing))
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


def prepare_task(task: Task) -> Prepared | BuildResult:
    """Build, check and encode one joint; never raises.

    Parameters
    ----------
    task : Task
        The joint to build, its outputs and build options.

    Returns
    -------
    Prepared or BuildResult
        The encoded outputs (every format encoded before any is written), or the joint's final
        report entry when it is ``invalid``, ``failed`` or an ``error``.
    """
    from ..mesh.build import build
    from ..mesh.printing import judged

    started = time.perf_counter()
    values: dict[str, Any] = {}
    try:
        joint = build(
            task.spec,
            max_vertices=task.options.max_vertices,
            self_check=task.options.self_check,
            volume_band=task.options.volume_band,
        )
        report = joint.report
        assert report is not None
        values = {"triangles": report.triangles, "volume": report.volume, "genus": report.genus}
        printable, report, warning = judged(
            joint, report, task.options.min_wall, strict=task.options.strict
        )
        values |= printable | ({"warnings": [warning]} if warning is not None else {})
        if not report.passed:
            raise CheckFailed(report)
        encoded = [
            (path, encode_output(joint, fmt, gltf_frame=task.options.gltf_frame))
            for fmt, path in task.outputs
            if path not in task.kept
        ]
        return Prepared(task, encoded, values, started)
    except SpecError as error:
        status, message = Status.INVALID, _message(error)
    except CheckFailed as error:
        status, message = Status.FAILED, str(error)
    except Exception as error:
        status, message = Status.ERROR, f"unexpected {type(error).__name__}: {error}"
    seconds = time.perf_counter() - started
    return result(task, status, message, seconds=seconds, **values)


def write_prepared(prepared: Prepared | BuildResult) -> BuildResult:
    """Write a prepared joint's files atomically and return its report entry; never raises.

    Parameters
    ----------
    prepared : Prepared or BuildResult
        What :func:`prepare_task` returned (a final result is passed through).
    """
    if isinstance(prepared, BuildResult):
        return prepared
    task = prepared.task
    try:
        status, message = Status.OK, _write_outputs(task, prepared.encoded)
    except Exception as error:
        status, message = Status.ERROR, f"unexpected {type(error).__name__}: {error}"
    outputs = [path for _, path in task.outputs] if status is Status.OK else []
    seconds = time.perf_counter() - prepared.started
    return result(task, status, message, outputs=outputs, seconds=seconds, **prepared.values)


def build_task(task: Task) -> BuildResult:
    """Build, check, encode and atomically write one joint; never raises.

    Parameters
    ----------
    task : Task
        The joint to build, its outputs and build options.

    Returns
    -------
    BuildResult
        The joint's report entry (see :func:`result`).
    """
    return write_prepared(prepare_task(task))


PREVIEW_FORMAT = "png"
"""The output "format" of ``--preview``: a picture (:func:`tubejoin.preview.preview_png`)."""


def encode_output(joint: Any, fmt: str, *, gltf_frame: str = "metres") -> bytes:
    """The bytes of one output of a joint: a mesh format, or the ``png`` preview.

    Parameters
    ----------
    joint : Joint, Run or Assembly
        The built joint.
    fmt : str
        A key of :data:`tubejoin.exchange.EXPORTERS`, or ``"png"``.
    gltf_frame : str
        ``"metres"`` or ``"raw"``, for glTF outputs (:data:`tubejoin.exchange.GLTF_FRAMES`).
    """
    if fmt == PREVIEW_FORMAT:
        from ..preview import preview_png

        return preview_png(joint)
    return bytes(joint.encode(fmt, gltf_frame=gltf_frame))


def _write_outputs(task: Task, encoded: list[tuple[str, bytes]]) -> str:
    from ..exchange import write_atomic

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


WORKER_MODULES = (
    "tubejoin.batch.task",
    "tubejoin.checks.intersect",
    "tubejoin.checks.structured",
    "tubejoin.exchange.gltf",
    "tubejoin.exchange.stl",
    "tubejoin.mesh.build",
    "tubejoin.mesh.joint",
)
"""What a worker imports before its first joint (:func:`_warm_up`): the fork server
imports them once, and every worker forked from it starts with them."""


def _warm_up() -> None:
    """Import the heavy modules (numpy, manifold3d, the exporters) and a joint's builder and
    self-intersection test (:data:`WORKER_MODULES`) once per worker process, before
    its first joint (the imports inside :func:`~tubejoin.mesh.build.build` alone take 30 ms);
    a worker forked from the fork server has them already."""
    import importlib

    for name in WORKER_MODULES:
        importlib.import_module(name)
