"""A batch's report: one entry per joint, and the JSON document with the summary."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..results import BuildResult, Status
from .items import BatchItem, Summary, Task


def result(
    item: BatchItem | Task, status: Status, message: str = "", **values: Any
) -> BuildResult:
    """A report entry: ``name, source, status, message, outputs, triangles, volume, genus,
    [printability], [warnings], seconds``.

    Parameters
    ----------
    item : BatchItem or Task
        The joint the entry is about (its name, source and outputs).
    status : Status
        What happened to it.
    message : str
        One line saying why.
    **values
        The entry's other fields (``triangles``, ``volume``, ``genus``, ``seconds``, ...);
        ``printability`` (:func:`tubejoin.mesh.printing.judged`) and ``warnings`` (a list of
        lines) only when given.
    """
    source = item.where if isinstance(item, BatchItem) else item.source
    counts = {key: values.get(key) for key in ("triangles", "volume", "genus")}
    counts |= {key: values[key] for key in OPTIONAL_COUNTS if key in values}
    return BuildResult(
        name=item.name,
        source=source,
        status=status,
        message=message,
        outputs=values.get("outputs", []),
        counts=counts,
        seconds=values.get("seconds", 0.0),
    )


OPTIONAL_COUNTS = ("printability", "warnings")
"""Fields of a report entry present only when the joint has them."""


def _where(entry: Mapping[str, Any]) -> str:
    name, source = entry["name"], entry["source"]
    return name if name == source else f"{name} ({source})"


def problem_line(entry: Mapping[str, Any]) -> str:
    """One line for a joint's status: ``name (source): status: message``, the source left out
    when the joint is named by it (``x.yaml#2: invalid: …``)."""
    return f"{_where(entry)}: {entry['status']}: {entry['message']}"


def warning_lines(entry: Mapping[str, Any]) -> list[str]:
    """One line for each of a joint's warnings: ``name (source): warning: message``, named as
    :func:`problem_line` names it."""
    return [f"{_where(entry)}: warning: {line}" for line in entry.get("warnings", ())]


def report(results: Sequence[Mapping[str, Any]], summary: Summary, **extra: Any) -> dict[str, Any]:
    """The JSON report: ``{"joints": [...], "summary": {...}}``; ``extra`` goes into the
    summary (e.g. ``shard``, ``formats``, ``jobs``).

    Parameters
    ----------
    results : sequence of mapping
        The report entries (:func:`result`), one per joint.
    summary : Summary
        Their counts and totals.
    **extra
        More fields of the summary.
    """
    return {
        "joints": [dict(entry) for entry in results],
        "summary": {**summary.to_dict(), **extra},
    }
