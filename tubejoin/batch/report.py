"""A batch's report: one entry per joint, and the JSON document with the summary."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .items import BatchItem, Summary, Task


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


def problem_line(entry: Mapping[str, Any]) -> str:
    """One line for a joint's status: ``name (source): status: message``, the source left out
    when the joint is named by it (``x.yaml#2: invalid: …``)."""
    name, source = entry["name"], entry["source"]
    where = name if name == source else f"{name} ({source})"
    return f"{where}: {entry['status']}: {entry['message']}"


def report(results: Sequence[Mapping[str, Any]], summary: Summary, **extra: Any) -> dict[str, Any]:
    """The JSON report: ``{"joints": [...], "summary": {...}}``; ``extra`` goes into the
    summary (e.g. ``shard``, ``formats``, ``jobs``)."""
    return {"joints": list(results), "summary": {**summary.to_dict(), **extra}}
