"""``tubejoin batch --scheduler local`` against ``-j 2``, and the Dask chunk size.

    pip install '.[dask,bench]' && python benchmarks/cluster.py        # 2,000 joints
    python benchmarks/cluster.py --count 400 --repeat 1                  # quicker

1. The command line, end to end (each run a fresh process, so ``--scheduler local`` pays for
   starting its scheduler and workers): ``-j 2`` versus ``--scheduler local -j 2`` on the same
   64×32 elbows, outputs compared byte for byte.
2. The chunk size: one warm two-worker ``LocalCluster``: the time of an empty task, then the
   same batch with
   :class:`~tubejoin.batch.Workers` ``chunk_cap`` from 1 to 200 (the chunk is
   ``min(cap, joints // (8 × workers))``).

Prints a Markdown table with the machine's description; rates are joints per second.
"""

from __future__ import annotations

import argparse
import dataclasses
import shutil
import statistics
import sys
import tempfile
import time
from concurrent.futures import Executor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from run import elbow, machine, wall  # noqa: E402


def fittings(folder: Path, count: int) -> Path:
    """``count`` 64×32 elbows of 30° to 150° in one fittings file."""
    import yaml

    joints = [
        elbow(64, 32, name=f"j{k:05d}", angle=30 + 120 * k / max(count - 1, 1))
        for k in range(count)
    ]
    path = folder / "elbows.yaml"
    path.write_text(yaml.safe_dump({"joints": joints}))
    return path


def same_files(one: Path, other: Path) -> bool:
    names = sorted(p.name for p in one.iterdir())
    return names == sorted(p.name for p in other.iterdir()) and all(
        (one / n).read_bytes() == (other / n).read_bytes() for n in names
    )


def _task_overhead(executor: Executor, tasks: int = 1000) -> tuple[str, str, str]:
    """Seconds per Dask task that does nothing, 1,000 of them in flight at once."""
    from concurrent.futures import wait as wait_all

    wait_all([executor.submit(int) for _ in range(50)])  # warm
    began = time.perf_counter()
    wait_all([executor.submit(int, k) for k in range(tasks)])
    took = time.perf_counter() - began
    title = f"    scheduling overhead: {tasks:,} empty tasks"
    return (title, f"{took / tasks * 1e3:.2f} ms a task", "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=2000, help="joints (default 2,000)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per command-line figure")
    parser.add_argument(
        "--caps", default="1,10,25,50,100,200", help="chunk caps to try (comma-separated)"
    )
    options = parser.parse_args()
    beside = Path(sys.executable).with_name("tubejoin")
    cli = str(beside) if beside.exists() else shutil.which("tubejoin") or "tubejoin"
    rows: list[tuple[str, str, str]] = []

    with tempfile.TemporaryDirectory() as temporary:
        workdir = Path(temporary)
        specs = fittings(workdir, options.count)

        def command_line(out: Path, *flags: str) -> float:
            shutil.rmtree(out, ignore_errors=True)
            return wall([cli, "batch", str(specs), "-o", str(out), *flags])

        pool, cluster = workdir / "pool", workdir / "cluster"
        seconds = {"pool": [], "cluster": []}
        for _ in range(options.repeat):  # interleaved, so both see the same machine load
            seconds["pool"].append(command_line(pool, "-j", "2"))
            seconds["cluster"].append(command_line(cluster, "--scheduler", "local", "-j", "2"))
        local, dask = (statistics.median(seconds[key]) for key in ("pool", "cluster"))
        identical = same_files(pool, cluster)
        rows += [
            (f"{options.count:,} joints 64×32 (byte-identical outputs: {identical})", "", ""),
            ("  tubejoin batch -j 2", f"{options.count / local:.0f} joints/s", f"{local:.2f} s"),
            (
                "  tubejoin batch --scheduler local -j 2 (includes cluster start-up)",
                f"{options.count / dask:.0f} joints/s",
                f"{dask:.2f} s; -j 2 / this = {local / dask:.2f}×",
            ),
        ]

        from tubejoin.batch import plan, run
        from tubejoin.batch.cluster import CLUSTER_CHUNK, dask_workers

        out = workdir / "sweep"
        out.mkdir()
        started = time.perf_counter()
        with dask_workers("local", out, jobs=2) as workers:
            startup = time.perf_counter() - started
            title = f"  warm LocalCluster of 2 workers (start-up {startup:.2f} s), by chunk cap"
            rows.append((title, "", ""))
            rows.append(_task_overhead(workers.executor))
            for cap in map(int, options.caps.split(",")):
                shutil.rmtree(out)
                out.mkdir()
                items = plan([specs], out.absolute())
                chunked = dataclasses.replace(workers, chunk_cap=cap)
                began = time.perf_counter()
                _, summary = run(items, workers=chunked)
                took = time.perf_counter() - began
                assert summary.counts["ok"] == options.count, summary.line()
                size = max(1, min(cap, options.count // (8 * workers.parallel)))
                mark = " (chosen)" if cap == CLUSTER_CHUNK else ""
                rows.append(
                    (
                        f"    chunk cap {cap}{mark}: {size} joints a task",
                        f"{options.count / took:.0f} joints/s",
                        f"{took:.2f} s",
                    )
                )

    print(f"Machine: {machine()}\n")
    print(f"Median of {options.repeat} runs (command line), {time.strftime('%Y-%m-%d')}.\n")
    print("| measurement | result | time |\n|---|---|---|")
    for name, value, note in rows:
        print(f"| {name} | {value} | {note} |")


if __name__ == "__main__":
    main()
