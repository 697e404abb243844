"""Benchmark of ``tubejoin bridge``'s stages on a large open mesh.

    python benchmarks/bridge.py            # the wall of a 1024 × 512 elbow (about 1M triangles)
    python benchmarks/bridge.py --quick    # 256 × 128

The input is the wall of a built elbow without its caps: one part with two 1024-vertex holes.
Each stage is timed as the best of three runs in this process: the boundary loops (half-edges,
tracing), the Euler characteristic, planning the tube, and stitching plus the check without the
self-intersection test; manifold3d's check of the result alone is timed beside them as the floor.
Prints a Markdown table with the machine's description.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable

import numpy as np

import tubejoin
from tubejoin.checks import check
from tubejoin.mesh.boundary import boundary_loops, euler_characteristic
from tubejoin.mesh.bridge import find_loops, plan, stitch
from tubejoin.spec import parse_spec


def best_of(repeat: int, run: Callable[[], object]) -> float:
    """Least wall time of ``repeat`` runs, in seconds."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        run()
        times.append(time.perf_counter() - started)
    return min(times)


def open_wall(segments: int, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of an elbow's wall without its caps (two holes)."""
    spec = parse_spec(
        {
            "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
            "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
            "segments": segments,
            "samples": samples,
        }
    )
    joint = tubejoin.build(spec, check_mesh=False)
    return joint.vertices[:-2], joint.faces[joint.groups == 0]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    arguments = parser.parse_args()
    segments, samples = (256, 128) if arguments.quick else (1024, 512)
    vertices, faces = open_wall(segments, samples)
    _, tubes = plan(vertices, faces, bias="exponential", samples=64)
    bridged = stitch(vertices, faces, tubes, self_check=False)
    rows = [
        ("boundary loops (half-edges + tracing)", best_of(3, lambda: boundary_loops(faces))),
        ("loops with their shapes (find_loops)", best_of(3, lambda: find_loops(vertices, faces))),
        ("Euler characteristic", best_of(3, lambda: euler_characteristic(faces))),
        ("plan (loops, ports, frame, pairing)", best_of(3, lambda: plan(vertices, faces))),
        (
            "stitch + check without self-intersection",
            best_of(3, lambda: stitch(vertices, faces, tubes, self_check=False)),
        ),
        (
            "manifold3d check of the result alone (floor)",
            best_of(3, lambda: check(bridged.vertices, bridged.faces, self_check=False)),
        ),
    ]
    print_table(
        f"Input: {len(faces):,} triangles, two {segments}-vertex loops; result "
        f"{len(bridged.faces):,} triangles, genus {bridged.report.genus}",
        rows,
    )
    return 0


def print_table(summary: str, rows: list[tuple[str, float]], *, repeat: int = 3) -> None:
    """The machine's description, ``summary`` and a Markdown table of ``(stage, seconds)``, each
    the best of ``repeat`` runs."""
    print(
        f"Machine: {platform.machine()}, {os.cpu_count()} CPUs; Python "
        f"{platform.python_version()}; numpy {np.__version__}\n"
    )
    print(f"{summary}\n")
    print(f"| stage | best of {repeat} |\n|---|---|")
    for name, seconds in rows:
        print(f"| {name} | {seconds:.3f} s |")


if __name__ == "__main__":
    raise SystemExit(main())
