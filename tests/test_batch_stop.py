"""What an interrupted batch reports: the signal that stopped it, and every joint it finished."""

from __future__ import annotations

import importlib
import signal
from pathlib import Path
from typing import Any

import pytest
from test_signals import small_items

from tubejoin.batch import run
from tubejoin.errors import Interrupted


def test_an_interrupt_by_sigterm_records_sigterm(tmp_path: Path) -> None:
    """The grace period running out (or a second signal) after SIGTERM raises
    ``Interrupted(SIGTERM)`` in the loop; the summary names SIGTERM, not Ctrl-C's SIGINT."""
    items = small_items(tmp_path, 16)
    seen = []

    def terminate_after_two(entry: dict[str, Any]) -> None:
        seen.append(entry)
        if len(seen) == 2:
            raise Interrupted(signal.SIGTERM)

    with pytest.raises(Interrupted) as caught:
        run(items, jobs=1, on_result=terminate_after_two)
    results, summary = caught.value.partial
    assert caught.value.signum == signal.SIGTERM and caught.value.exit_code == 143
    assert summary.interrupted == "SIGTERM"
    assert [entry["name"] for entry in results] == ["j00", "j01"]
    assert summary.not_run == 14


def interrupt_at(monkeypatch, call: int) -> None:
    """Ctrl-C in the middle of a chunk: on the ``call``-th joint to build, after the earlier
    ones were handed to the chunk's writer thread (which writes them as the chunk unwinds)."""
    # the module (tubejoin.batch.execute is the package's function of that name)
    execute = importlib.import_module("tubejoin.batch.execute")
    calls = []
    prepare = execute.prepare_task

    def prepare_or_interrupt(task):
        calls.append(task.name)
        if len(calls) == call:
            raise KeyboardInterrupt
        return prepare(task)

    monkeypatch.setattr(execute, "prepare_task", prepare_or_interrupt)


def test_joints_written_before_an_interrupted_chunk_ended_are_reported(
    tmp_path: Path, monkeypatch
) -> None:
    items = small_items(tmp_path, 48)  # in-process chunks of 48 // 8 = 6 joints
    interrupt_at(monkeypatch, 4)
    with pytest.raises(Interrupted) as caught:
        run(items, jobs=1)
    results, summary = caught.value.partial
    on_disk = sorted(path.stem for path in (tmp_path / "out").iterdir())
    assert on_disk == ["j00", "j01", "j02"]
    assert [entry["name"] for entry in results] == on_disk  # not "not_run"
    assert all(entry["status"] == "ok" for entry in results)
    assert summary.counts["ok"] == 3 and summary.not_run == 45
    assert [entry["outputs"] for entry in results] == [
        [str(tmp_path / "out" / f"{name}.stl")] for name in on_disk
    ]
    # the triangles of each, counted in its file (a 12 × 6 elbow with its caps)
    assert [entry["triangles"] for entry in results] == [2 * 12 * 5 + 2 * 12] * 3
    assert summary.triangles == 3 * (2 * 12 * 5 + 2 * 12)


def test_with_overwrite_only_files_this_run_wrote_are_reported(
    tmp_path: Path, monkeypatch
) -> None:
    """Outputs of an earlier run are on disk too; only those the interrupted run rewrote count."""
    import os

    items = small_items(tmp_path, 48)
    for item in items:
        for _, path in item.outputs:
            Path(path).write_bytes(b"an earlier run's file")
            os.utime(path, ns=(10**18, 10**18))  # 2001
    interrupt_at(monkeypatch, 3)
    with pytest.raises(Interrupted) as caught:
        run(items, jobs=1, overwrite=True)
    results, summary = caught.value.partial
    assert [entry["name"] for entry in results] == ["j00", "j01"]
    assert summary.counts["ok"] == 2 and summary.not_run == 46
