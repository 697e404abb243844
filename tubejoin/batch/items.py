"""What a batch is made of: planned joints, tasks for workers, statuses and the summary."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..limits import MAX_VERTICES
from ..results import PROBLEMS, STATUSES, Status
from ..spec import AnySpec
from ..text import counted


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
    spec : Spec, RunSpec, PartsSpec or None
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
    spec: AnySpec | None = None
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
    volume_band : (low, high) or "off", optional
        Replaces each spec's ``volume_band``.
    gltf_frame : str
        How glTF outputs place the mesh (:data:`tubejoin.exchange.GLTF_FRAMES`).
    min_wall : float or None
        The thinnest printable wall in spec units, for every joint (``--min-wall``); ``None``:
        each spec's own (:func:`tubejoin.mesh.printing.min_wall`).
    strict : bool
        A joint whose thinnest wall is under its ``min_wall`` fails instead of being a warning.
    """

    max_vertices: int = MAX_VERTICES
    self_check: bool = True
    volume_band: tuple[float, float] | str | None = None
    gltf_frame: str = "metres"
    min_wall: float | None = None
    strict: bool = False


@dataclass(frozen=True)
class Task:
    """What a worker process needs to build one joint: small and picklable.

    Attributes
    ----------
    name, source : str
    spec : Spec, RunSpec or PartsSpec
    outputs : tuple of (str, str)
        ``(format, path)`` of every output of the joint.
    kept : tuple of str
        Those of ``outputs`` that exist already and are left alone.
    overwrite : bool
    options : BuildOptions
    """

    name: str
    source: str
    spec: AnySpec
    outputs: tuple[tuple[str, str], ...]
    kept: tuple[str, ...] = ()
    overwrite: bool = False
    options: BuildOptions = field(default_factory=BuildOptions)


@dataclass
class Summary:
    """Counts and totals of a batch run."""

    joints: int = 0
    counts: dict[Status, int] = field(default_factory=lambda: dict.fromkeys(STATUSES, 0))
    not_run: int = 0
    triangles: int = 0
    seconds: float = 0.0
    interrupted: str | None = None
    """Why the batch stopped early (``SIGINT``, ``SIGTERM``, ``stop requested``), if it did."""

    @property
    def passed(self) -> bool:
        """True when no joint is ``invalid``, ``failed`` or ``error`` and the batch was not
        interrupted."""
        return self.interrupted is None and not any(self.counts[s] for s in PROBLEMS)

    def line(self) -> str:
        """One line, e.g. ``batch: 12 joints: 9 built, 2 skipped, 1 failed; 48,000 triangles;
        3.2 s``."""
        parts = [f"{self.counts[Status.OK]} built", f"{self.counts[Status.SKIPPED]} skipped"]
        parts += [f"{self.counts[status]} {status}" for status in PROBLEMS if self.counts[status]]
        parts += [f"{self.not_run} not run"] if self.not_run else []
        parts += [f"interrupted by {self.interrupted}"] if self.interrupted else []
        return (
            f"batch: {counted(self.joints, 'joint')}: {', '.join(parts)}; "
            f"{counted(self.triangles, 'triangle')}; {self.seconds:.1f} s"
        )

    def to_dict(self) -> dict[str, Any]:
        """The summary as JSON-ready data."""
        return {
            "joints": self.joints,
            **{status.value: count for status, count in self.counts.items()},
            "not_run": self.not_run,
            "triangles": self.triangles,
            "seconds": self.seconds,
            "passed": self.passed,
            "interrupted": self.interrupted,
        }
