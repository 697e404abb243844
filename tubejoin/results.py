"""What a build reports: its :class:`Status` and one :class:`BuildResult`, shared by
``tubejoin build --json``, ``tubejoin bridge --json`` and each joint of a batch report.

A result is a dataclass whose :meth:`~BuildResult.to_dict` is the JSON the command line
prints; it is also a read-only mapping of that JSON (``result["status"]``), so code that reads
reports as data reads results the same way. The module imports nothing but the standard
library, so that the command line's fast path can use it.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .checks import CheckReport

__all__ = ["PROBLEMS", "STATUSES", "BuildResult", "Resolution", "Status"]


class Status(str, Enum):
    """How a joint's build ended; a ``str``, written as its value (``"ok"``).

    ``ok`` built and written; ``skipped`` every output existed already; ``invalid`` the spec is
    wrong (nothing built); ``failed`` the mesh failed its check (nothing written); ``error``
    anything else went wrong (nothing written by that step).
    """

    OK = "ok"
    SKIPPED = "skipped"
    INVALID = "invalid"
    FAILED = "failed"
    ERROR = "error"

    def __str__(self) -> str:
        return self.value

    def __format__(self, spec: str) -> str:
        return format(self.value, spec)

    @property
    def is_problem(self) -> bool:
        """``invalid``, ``failed`` or ``error``: a status that makes a batch exit with code 1."""
        return self in PROBLEMS


STATUSES = tuple(Status)
"""Every status, in report order."""

PROBLEMS = (Status.INVALID, Status.FAILED, Status.ERROR)
"""Statuses that make a batch exit with code 1, in report order."""


@dataclass(frozen=True)
class Resolution:
    """The segments and samples a mesh was built with and its measured deviation from the
    smooth surface (spec units; chosen for a tolerance, else measured as built), ``None`` only
    for a mesh that has no smooth surface to measure against."""

    start_segments: int
    end_segments: int
    samples: int
    deviation: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """``start_segments``, ``end_segments``, ``samples``, ``deviation``."""
        return {
            "start_segments": self.start_segments,
            "end_segments": self.end_segments,
            "samples": self.samples,
            "deviation": self.deviation,
        }


@dataclass
class BuildResult(Mapping[str, Any]):
    """The result of building (or bridging) one mesh, as ``--json`` and batch reports give it.

    Attributes
    ----------
    name, source : str
        The joint's name and where its spec came from (a batch's ``file#index``).
    status : Status
    output : str or None
        The file written (``-`` for standard output); ``None`` when nothing was written.
    format : str or None
        The output's format; ``None`` for a batch entry, whose outputs each have their own.
        Only a result with a format has ``output`` and ``format`` in its JSON.
    encoding : mapping
        How the output stores the mesh, written before the status (``bridge``: ``precision``,
        ``units``).
    message : str
        Why, for a batch entry: ``wrote …``, the spec error, the failed check.
    outputs : list of str or None
        A batch entry's files written (empty when none was); ``None`` for a single build. Only
        a batch entry (``outputs`` not ``None``) has ``message`` and ``outputs`` in its JSON.
    counts : mapping
        What was built and measured, in JSON order (``triangles``, ``volume``, ``genus``, …).
    report : CheckReport or None
        The check, written as ``check``; ``None`` leaves it out.
    resolution : Resolution or None
        Written after the check; ``None`` leaves it out.
    seconds : float
        Wall time of the build.
    """

    name: str
    source: str
    status: Status
    output: str | None = None
    format: str | None = None
    encoding: Mapping[str, Any] = field(default_factory=dict)
    message: str = ""
    outputs: list[str] | None = None
    counts: Mapping[str, Any] = field(default_factory=dict)
    report: CheckReport | None = None
    resolution: Resolution | None = None
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready data: ``name``, ``source``, [``output``, ``format``],
        ``encoding``, ``status``, [``message``, ``outputs``], ``counts``, [``check``],
        [``resolution``], ``seconds``."""
        data: dict[str, Any] = {"name": self.name, "source": self.source}
        if self.format is not None:
            data |= {"output": self.output, "format": self.format}
        data |= self.encoding
        data["status"] = Status(self.status).value
        if self.outputs is not None:
            data |= {"message": self.message, "outputs": list(self.outputs)}
        data |= self.counts
        if self.report is not None:
            data["check"] = self.report.to_dict()
        if self.resolution is not None:
            data |= self.resolution.to_dict()
        data["seconds"] = self.seconds
        return data

    def __getitem__(self, key: str) -> Any:
        return self.to_dict()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.to_dict())

    def __len__(self) -> int:
        return len(self.to_dict())
