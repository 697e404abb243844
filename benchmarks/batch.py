"""Time ``tubejoin batch`` over a generated catalogue of elbows at several ``-j``.

Usage: ``python benchmarks/batch.py [COUNT] [JOBS...]`` (default: 200 joints, ``-j 1`` and
``-j 2``). Each joint is a radius-8 elbow at the default resolution (64 segments × 32 samples,
4,096 triangles) written as STL; every run starts from an empty output folder, and the script
checks that the runs wrote byte-identical files.
"""

from __future__ import annotations

import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def catalogue(count: int) -> str:
    """A fittings file of ``count`` elbows bending from 10° to 170° on a bend radius of 30."""
    lines = [
        "defaults:",
        "  bias: {kind: arc}",
        "  start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 8}",
        "  end: {radius: 8}",
        "joints:",
    ]
    for k in range(count):
        angle = math.radians(10 + 160 * k / max(count - 1, 1))
        center = [30 - 30 * math.cos(angle), 0, 30 * math.sin(angle)]
        direction = [-math.sin(angle), 0, -math.cos(angle)]
        lines += [
            f"  - name: elbow-{k:04d}",
            f"    end: {{center: {[round(c, 6) for c in center]}, "
            f"direction: {[round(c, 6) for c in direction]}}}",
        ]
    return "\n".join(lines) + "\n"


def main(count: int, jobs: list[int]) -> None:
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}")  # fmt: skip
    with tempfile.TemporaryDirectory() as folder:
        spec = Path(folder, "catalogue.yaml")
        spec.write_text(catalogue(count))
        outputs = {}
        for j in jobs:
            out = Path(folder, f"out-{j}")
            started = time.perf_counter()
            subprocess.run(
                ["tubejoin", "batch", str(spec), "-o", str(out), "-j", str(j)], check=True
            )
            print(f"-j {j}: {time.perf_counter() - started:.2f} s wall for {count} joints")
            outputs[j] = {path.name: path.read_bytes() for path in out.iterdir()}
        first = outputs[jobs[0]]
        assert all(files == first for files in outputs.values()), "outputs differ between -j"
        print(f"byte-identical across -j {', '.join(map(str, jobs))}: {len(first)} files")


if __name__ == "__main__":
    arguments = [int(a) for a in sys.argv[1:]]
    main(arguments[0] if arguments else 200, arguments[1:] or [1, 2])
