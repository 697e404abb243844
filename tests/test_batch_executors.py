"""The executor seam of ``batch``: any ``concurrent.futures.Executor`` runs the same loop."""

from __future__ import annotations

import time
from collections.abc import Callable
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest
from test_batch import INSIDE_OUT, many, straight, write

from tubejoin.batch import InProcessExecutor, Workers, plan, run


def batch_folder(tmp_path: Path, count: int = 40) -> Path:
    """``count`` good joints, one invalid and one that fails its check."""
    specs = tmp_path / "specs"
    many(specs, count)
    write(specs / "bad.yaml", straight("bad", radius=-1))
    write(specs / "inside-out.yaml", INSIDE_OUT)
    return specs


def files(folder: Path) -> dict[str, bytes]:
    return {path.name: path.read_bytes() for path in sorted(folder.iterdir())}


def test_any_executor_gives_the_same_batch(tmp_path: Path) -> None:
    specs = batch_folder(tmp_path)
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    local, local_summary = run(plan([specs], tmp_path / "a"), jobs=1)
    with ThreadPoolExecutor(2) as pool:
        workers = Workers(pool, parallel=2, in_flight=3, chunk_cap=5)
        threaded, summary = run(plan([specs], tmp_path / "b"), workers=workers)

    def rows(results: list[dict[str, Any]]) -> list[tuple[str, str, int | None]]:
        return [(e["name"], e["status"], e["triangles"]) for e in results]

    assert rows(threaded) == rows(local)
    assert len(local) == 42 and summary.counts == local_summary.counts
    assert summary.counts["ok"] == 40 and summary.counts["failed"] == 1
    assert files(tmp_path / "b") == files(tmp_path / "a")
    assert len(files(tmp_path / "a")) == 40


class Lost(Exception):
    """Stands for a worker that died while running a chunk."""


class LosingExecutor(Executor):
    """Runs calls in this process, but the ``lose``-th submitted chunk's future raises
    :class:`Lost` (its joints not built), as a dead worker's would."""

    def __init__(self, lose: int) -> None:
        self.calls, self.lose = 0, lose

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        self.calls += 1
        if self.calls != self.lose:
            return InProcessExecutor().submit(fn, *args, **kwargs)
        future: Future[Any] = Future()
        future.set_exception(Lost())
        return future


@pytest.mark.parametrize("stops", [False, True])
def test_a_lost_chunk_reports_each_of_its_joints_once(stops: bool, tmp_path: Path) -> None:
    specs = tmp_path / "specs"
    many(specs, 40)  # chunks of min(chunk_cap, 40 // 8) = 4
    (tmp_path / "out").mkdir()
    workers = Workers(
        LosingExecutor(lose=2),
        chunk_cap=4,
        in_flight=1,
        lost=lambda error: ("its worker died", stops) if isinstance(error, Lost) else None,
    )
    results, summary = run(plan([specs], tmp_path / "out"), workers=workers)
    names = [entry["name"] for entry in results]
    lost = [f"tube-{k:03d}" for k in range(4, 8)]  # the second chunk of four
    assert [e["name"] for e in results if e["status"] == "error"] == lost
    assert {e["message"] for e in results if e["status"] == "error"} == {"its worker died"}
    assert len(names) == len(set(names))
    built = {path.stem for path in (tmp_path / "out").iterdir()}
    assert built == {e["name"] for e in results if e["status"] == "ok"}
    if stops:  # nothing submitted after the loss
        assert names == [f"tube-{k:03d}" for k in range(8)]
        assert summary.not_run == 32
    else:
        assert len(names) == 40 and summary.counts["ok"] == 36 and summary.not_run == 0


def test_an_error_that_is_not_a_lost_worker_propagates(tmp_path: Path) -> None:
    many(tmp_path / "specs", 3)
    (tmp_path / "out").mkdir()
    with pytest.raises(Lost):
        run(plan([tmp_path / "specs"], tmp_path / "out"), workers=Workers(LosingExecutor(1)))


class SlowPool(Executor):
    """Threads that start each call 50 ms late, recording how many calls are in flight at each
    submit."""

    def __init__(self) -> None:
        self.pool = ThreadPoolExecutor(8)
        self.pending: set[Future[Any]] = set()
        self.in_flight: list[int] = []

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        def late() -> Any:
            time.sleep(0.05)
            return fn(*args, **kwargs)

        future = self.pool.submit(late)
        self.pending = {f for f in self.pending if not f.done()} | {future}
        self.in_flight.append(len(self.pending))
        return future


def test_capacity_is_asked_again_as_chunks_finish(tmp_path: Path) -> None:
    """Workers that join later get work: the loop re-reads ``capacity()`` as chunks finish."""
    many(tmp_path / "specs", 40)  # chunks of 40 // 8 = 5
    (tmp_path / "out").mkdir()
    asked: list[int] = []

    def capacity() -> int:
        asked.append(len(asked))
        return 1 if len(asked) <= 3 else 3

    slow = SlowPool()
    with slow.pool:
        workers = Workers(slow, parallel=1, in_flight=1, chunk_cap=5, capacity=capacity)
        results, summary = run(plan([tmp_path / "specs"], tmp_path / "out"), workers=workers)
    assert summary.counts["ok"] == 40 and len(results) == 40
    assert slow.in_flight[:3] == [1, 1, 1]  # one at a time while capacity() said 1
    assert max(slow.in_flight) == 3 and len(slow.in_flight) == 8
