"""Where a small joint's time goes (issue 24): µs per joint, stage by stage, as a batch runs it.

    python benchmarks/stages.py                  # solid and hollow 64×32, 200 joints each
    python benchmarks/stages.py --count 50 --segments 256 --samples 128

Each joint (an elbow of a different angle, as ``benchmarks/run.py`` batches them) goes through
the stages of ``tubejoin batch``'s worker one at a time: its YAML read and parsed, the frames,
the slices (rows), the loft (faces), the declared structure, manifold3d's construction and
queries, the self-intersection certificate, the centreline volume estimate, the STL encoding,
the atomic write (temporary file, fsync, link) and its report entry. Every stage is timed in
CPU time of this process (``time.process_time_ns``: what the machine's other users do not
change), the write also in wall time (its fsync waits for the disk); the median over the
joints is printed, with the whole worker call (``prepare_task`` + ``write_prepared``) for
comparison and the machine's load. The first few joints warm the caches and are not counted.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
from run import elbow

from tubejoin.batch.items import BuildOptions, Task
from tubejoin.batch.report import result
from tubejoin.batch.task import prepare_task, write_prepared
from tubejoin.checks.intersect import self_intersections
from tubejoin.checks.manifold import MAX_LISTED, as_stored, manifold_and_status
from tubejoin.exchange import write_atomic
from tubejoin.limits import MAX_VERTICES
from tubejoin.mesh.joint import Joint
from tubejoin.mesh.resolution import resolve
from tubejoin.mesh.rings import joint_frame
from tubejoin.results import Status
from tubejoin.spec import parse_spec
from tubejoin.spec.reading import read_yaml_documents

WARM = 5
"""Joints built before timing starts (imports, caches)."""

STAGES = (
    "spec parse",
    "frames",
    "slices",
    "loft",
    "structure",
    "manifold3d",
    "certificate",
    "volume",
    "encode",
    "write",
    "report",
)


class Clock:
    """CPU (and for the write, wall) nanoseconds per stage of one joint."""

    def __init__(self) -> None:
        self.cpu: dict[str, list[int]] = defaultdict(list)
        self.wall: dict[str, list[int]] = defaultdict(list)

    def time(self, stage: str, call: Callable[[], Any]) -> Any:
        wall, cpu = time.perf_counter_ns(), time.process_time_ns()
        value = call()
        self.cpu[stage].append(time.process_time_ns() - cpu)
        self.wall[stage].append(time.perf_counter_ns() - wall)
        return value


def _manifold(vertices: Any, faces: Any) -> None:
    solid, status = manifold_and_status(vertices, faces)
    assert solid is not None, status
    solid.volume(), solid.surface_area(), solid.decompose(), solid.genus()


def one_joint(clock: Clock, source: Path, output: Path) -> None:
    """Every stage of one joint in turn, timed on ``clock``."""
    spec = clock.time(
        "spec parse",
        lambda: parse_spec(read_yaml_documents(source)[0], source=str(source)),
    )
    frame = clock.time("frames", lambda: joint_frame(spec))

    def rows() -> Any:
        layout, _ = resolve(spec, frame, max_vertices=MAX_VERTICES)
        assert layout.tube.outer_tube is not None
        _ = layout.tube.inner_tube
        return layout

    layout = clock.time("slices", rows)
    vertices, faces, groups = clock.time("loft", layout.mesh)
    structure = clock.time("structure", layout.tube.structure)
    stored = as_stored(vertices)
    clock.time("manifold3d", lambda: _manifold(stored, faces))
    found = clock.time(
        "certificate",
        lambda: self_intersections(stored, faces, structure=structure, limit=MAX_LISTED),
    )
    assert len(found) == 0
    clock.time("volume", lambda: layout.volume(frame))
    joint = Joint(spec, frame, vertices, faces, groups, None, 0.0, layout)
    data = clock.time("encode", lambda: bytes(joint.encode("stl")))
    clock.time("write", lambda: write_atomic(output, data))
    task = Task(spec.name, str(source), spec, (("stl", str(output)),), (), False, BuildOptions())
    clock.time(
        "report",
        lambda: json.dumps(
            result(task, Status.OK, "wrote", outputs=[str(output)], triangles=len(faces)).to_dict()
        ),
    )


def whole_worker(clock: Clock, source: Path, output: Path) -> None:
    """The batch worker's own call for the same joint: ``prepare_task`` + ``write_prepared``."""
    spec = parse_spec(read_yaml_documents(source)[0], source=str(source))
    task = Task(spec.name, str(source), spec, (("stl", str(output)),), (), False, BuildOptions())
    entry = clock.time("worker", lambda: write_prepared(prepare_task(task)))
    assert entry.status is Status.OK, entry.message


def measure(count: int, segments: int, samples: int, hollow: bool) -> dict[str, Any]:
    """Median CPU µs per stage over ``count`` joints (and the write's wall µs)."""
    stages, whole = Clock(), Clock()
    with tempfile.TemporaryDirectory() as temporary:
        folder = Path(temporary)
        for index in range(WARM + count):
            data = elbow(segments, samples, name=f"j{index:05d}", angle=30 + 120 * index / count)
            if hollow:
                data["wall"] = 2.0
            source = folder / f"j{index:05d}.yaml"
            source.write_text(yaml.safe_dump(data))
            one_joint(stages, source, folder / f"j{index:05d}.stl")
            whole_worker(whole, source, folder / f"w{index:05d}.stl")

    def median_us(values: list[int]) -> float:
        return statistics.median(values[WARM:]) / 1000

    return {
        "cpu": {stage: median_us(stages.cpu[stage]) for stage in STAGES},
        "write_wall": median_us(stages.wall["write"]),
        "worker_cpu": median_us(whole.cpu["worker"]),
        "worker_wall": median_us(whole.wall["worker"]),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200, help="joints timed per kind")
    parser.add_argument("--segments", type=int, default=64)
    parser.add_argument("--samples", type=int, default=32)
    options = parser.parse_args()
    kinds = {
        hollow: measure(options.count, options.segments, options.samples, hollow)
        for hollow in (False, True)
    }
    print(f"load average: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(
        f"\nMedian CPU µs per joint over {options.count} elbows "
        f"{options.segments}×{options.samples}\n"
    )
    print("| stage | solid | hollow |")
    print("|---|---|---|")
    for stage in STAGES:
        print(f"| {stage} | {kinds[False]['cpu'][stage]:.0f} | {kinds[True]['cpu'][stage]:.0f} |")
    sums = {k: sum(v["cpu"].values()) for k, v in kinds.items()}
    print(f"| sum of stages | {sums[False]:.0f} | {sums[True]:.0f} |")
    for key, label in (
        ("worker_cpu", "batch worker call (prepare + write), CPU"),
        ("worker_wall", "batch worker call, wall"),
        ("write_wall", "write, wall (fsync)"),
    ):
        print(f"| {label} | {kinds[False][key]:.0f} | {kinds[True][key]:.0f} |")


if __name__ == "__main__":
    main()
