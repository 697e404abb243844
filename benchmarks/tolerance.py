"""Benchmark of tolerance (issue 18): triangles and time at equal accuracy to the exact torus.

    python benchmarks/tolerance.py            # 0.1, 0.01 and 0.001 mm
    python benchmarks/tolerance.py --quick    # 0.1 and 0.01 mm

Two pipes, each built with ``tolerance`` and measured two ways: the deviation tubejoin reports,
and the largest distance from the exact surface (tests/reference.py's closed-form torus and
cylinder distances, tubejoin's code not involved) over every vertex, edge midpoint and face
centroid. The issue's peers, within 0.01 mm: build123d's sweep 11,336 triangles (R40 elbow) and
39,470 (three-bend pipe), Blender with two Bézier pieces per bend 11,852 (elbow). Each build is
timed once (``tubejoin.build`` with its check), on the machine named in the table.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

import tubejoin
from tubejoin.spec import parse_spec

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
import reference

ELBOW = {
    "name": "arc-elbow",
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    "bias": {"kind": "arc"},
}
PIPE = {
    "name": "three-bends",
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "steps": [
        {"straight": 40},
        {"bend": {"angle": 90, "radius": 30, "toward": [1, 0, 0]}},
        {"straight": 40},
        {"bend": {"angle": 90, "radius": 30, "roll": 90}},
        {"straight": 40},
        {"bend": {"angle": 90, "radius": 30, "roll": -90}},
        {"straight": 40},
    ],
}


def elbow_distance(points: np.ndarray) -> np.ndarray:
    return reference.torus_distance(points, [40, 0, 0], [0, 1, 0], [-1, 0, 0], 40, 10, 90)


def pipe_distance(points: np.ndarray) -> np.ndarray:
    """The three-bend pipe by hand: straights of 40, bends of R30 about (30, 0, 40) (axis y),
    (70, 30, 70) (axis z) and (100, 70, 40) (axis −x), end caps at the origin and (100, 100, 0).
    """
    walls = [
        reference.cylinder_distance(points, [0, 0, 0], [0, 0, 40], 10, ends=False),
        reference.torus_distance(
            points, [30, 0, 40], [0, 1, 0], [-1, 0, 0], 30, 10, 90, ends=False
        ),
        reference.cylinder_distance(points, [30, 0, 70], [70, 0, 70], 10, ends=False),
        reference.torus_distance(
            points, [70, 30, 70], [0, 0, 1], [0, -1, 0], 30, 10, 90, ends=False
        ),
        reference.cylinder_distance(points, [100, 30, 70], [100, 70, 70], 10, ends=False),
        reference.torus_distance(
            points, [100, 70, 40], [-1, 0, 0], [0, 0, 1], 30, 10, 90, ends=False
        ),
        reference.cylinder_distance(points, [100, 100, 40], [100, 100, 0], 10, ends=False),
        reference.disc_distance(points, [0, 0, 0], [0, 0, 1], 10),
        reference.disc_distance(points, [100, 100, 0], [0, 0, 1], 10),
    ]
    return np.min(walls, axis=0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="0.1 and 0.01 mm only")
    arguments = parser.parse_args()
    tolerances = (0.1, 0.01) if arguments.quick else (0.1, 0.01, 0.001)
    rows = []
    for data, distance, peer in (
        (ELBOW, elbow_distance, "build123d 11,336; Blender 11,852 (target ≤ 11,400)"),
        (PIPE, pipe_distance, "build123d 39,470 (target ≤ 40,000)"),
    ):
        for tolerance in tolerances:
            spec = parse_spec({**data, "tolerance": tolerance})
            started = time.perf_counter()
            built = tubejoin.build(spec)
            seconds = time.perf_counter() - started
            exact = distance(reference.mesh_sample_points(built.vertices, built.faces)).max()
            layout = getattr(built, "layout", None)
            rings = built.spec.segments if layout is None else layout.start_segments
            rows.append(
                f"| {data['name']} | {tolerance:g} | {len(built.faces):,} | {rings} | "
                f"{seconds:.2f} s | {built.deviation.maximum:.5f} | {exact:.5f} | "
                f"{peer if tolerance == 0.01 else ''} |"
            )
    print(
        f"Machine: {platform.machine()}, {os.cpu_count()} CPUs; Python "
        f"{platform.python_version()}; numpy {np.__version__}\n"
    )
    print("| pipe | tolerance (mm) | triangles | segments | build | deviation | exact | peers |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
