"""tubejoin benchmarks: one large joint, many small joints, start-up — side by side, one run.

    pip install '.[bench]' && python benchmarks/run.py          # full run (several minutes)
    python benchmarks/run.py --quick                             # smaller sizes, fewer repeats

Every figure is the median of several runs, each in a fresh process (so peak RSS is per case).
The table is printed as Markdown with the machine's description and written to
``benchmarks/latest.md``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def elbow(segments: int, samples: int, *, name: str = "bench", angle: float = 90.0) -> dict:
    """A 90° (or ``angle``°) radius-10 elbow with bend radius 40, as spec data."""
    import math

    a = math.radians(angle)
    end_center = [40 - 40 * math.cos(a), 0.0, 40 * math.sin(a)]
    end_direction = [-math.sin(a), 0.0, -math.cos(a)]
    return {
        "name": name,
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": end_center, "direction": end_direction, "radius": 10},
        "segments": segments,
        "samples": samples,
    }


# --- cases, each run in a fresh process ------------------------------------------------------


def _rss_kib() -> int:
    """This process's peak resident memory so far, in KiB.

    ``VmHWM`` from ``/proc/self/status`` where there is one: unlike ``ru_maxrss`` it starts
    afresh at ``exec``, so a case does not inherit the peak of the process that started it.
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def case_large_tubejoin(workdir: Path, segments: int, samples: int, self_check: int) -> dict:
    import tubejoin
    from tubejoin.spec import parse_spec

    spec = parse_spec(elbow(segments, samples), default_name="bench")
    baseline = _rss_kib()
    started = time.perf_counter()
    joint = tubejoin.build(spec, self_check=bool(self_check))
    joint.export(workdir / "large-tubejoin.stl", overwrite=True)
    seconds = time.perf_counter() - started
    assert joint.report.passed, joint.report.failures
    return {
        "seconds": seconds,
        "peak_kib": _rss_kib() - baseline,
        "mesh_bytes": joint.vertices.nbytes + joint.faces.nbytes,
        "triangles": len(joint.faces),
    }


def case_large_manifold(workdir: Path, segments: int, samples: int) -> dict:
    import manifold3d
    import numpy as np

    vertices = np.load(workdir / "large-vertices.npy")
    faces = np.load(workdir / "large-faces.npy")
    baseline = _rss_kib()
    started = time.perf_counter()
    solid = manifold3d.Manifold(manifold3d.Mesh64(vert_properties=vertices, tri_verts=faces))
    ok = solid.status() == manifold3d.Error.NoError and solid.volume() > 0
    genus = solid.genus()
    seconds = time.perf_counter() - started
    assert ok and genus == 0
    return {"seconds": seconds, "peak_kib": _rss_kib() - baseline, "triangles": len(faces)}


def _sweep_check_export(polygon: Any, path: Any, output: Path) -> int:
    import manifold3d
    import numpy as np
    import trimesh

    mesh = trimesh.creation.sweep_polygon(polygon, path, engine="manifold")
    output.write_bytes(trimesh.exchange.stl.export_stl(mesh))
    solid = manifold3d.Manifold(
        manifold3d.Mesh64(
            vert_properties=np.ascontiguousarray(mesh.vertices, dtype=np.float64),
            tri_verts=np.ascontiguousarray(mesh.faces, dtype=np.uint64),
        )
    )
    assert solid.status() == manifold3d.Error.NoError and solid.volume() > 0
    assert solid.genus() == 0
    return len(mesh.faces)


def _circle(segments: int) -> Any:
    import numpy as np
    from shapely.geometry import Polygon

    angles = 2 * np.pi * np.arange(segments) / segments
    return Polygon(np.column_stack([10 * np.cos(angles), 10 * np.sin(angles)]))


def _center_path(samples: int) -> Any:
    import numpy as np

    s = np.linspace(0, np.pi / 2, samples)
    return np.column_stack([40 - 40 * np.cos(s), np.zeros_like(s), 40 * np.sin(s)])


def case_large_sweep(workdir: Path, segments: int, samples: int) -> dict:
    polygon, path = _circle(segments), _center_path(samples)
    baseline = _rss_kib()
    started = time.perf_counter()
    triangles = _sweep_check_export(polygon, path, workdir / "large-sweep.stl")
    return {
        "seconds": time.perf_counter() - started,
        "peak_kib": _rss_kib() - baseline,
        "triangles": triangles,
    }


def case_small_sweep_loop(workdir: Path, count: int) -> dict:
    started = time.perf_counter()
    polygon, path = _circle(64), _center_path(32)
    out = workdir / "sweep-small"
    out.mkdir(exist_ok=True)
    for index in range(count):
        _sweep_check_export(polygon, path, out / f"j{index:05d}.stl")
    return {"seconds": time.perf_counter() - started}


def _best_seconds(measure: Any, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        measure()
        times.append(time.perf_counter() - started)
    return min(times)


def _manifold_check(vertices: Any, faces: Any) -> None:
    import manifold3d
    import numpy as np

    solid = manifold3d.Manifold(
        manifold3d.Mesh64(
            vert_properties=np.ascontiguousarray(vertices, dtype=np.float64),
            tri_verts=np.ascontiguousarray(faces, dtype=np.uint64),
        )
    )
    solid.status(), solid.volume(), solid.genus()


def case_self_check(workdir: Path, segments: int, samples: int, hollow: int) -> dict:
    """The self-intersection test of one joint: structured and plain, against manifold3d."""
    import numpy as np

    import tubejoin
    from tubejoin.checks.intersect import self_intersections
    from tubejoin.spec import parse_spec

    data = elbow(segments, samples)
    if hollow:
        data["wall"] = 2.0
    joint = tubejoin.build(parse_spec(data, default_name="bench"), check_mesh=False)
    vertices = joint.vertices.astype(np.float32).astype(np.float64)
    structure = joint.layout.tube.structure()
    repeat = 3 if len(joint.faces) > 100_000 else 30
    started = time.perf_counter()
    found = self_intersections(vertices, joint.faces, structure=structure)
    first = time.perf_counter() - started
    assert len(found) == 0
    return {
        "triangles": len(joint.faces),
        "first": first,
        "structured": _best_seconds(
            lambda: self_intersections(vertices, joint.faces, structure=structure), repeat
        ),
        "plain": _best_seconds(
            lambda: self_intersections(vertices, joint.faces), max(1, repeat // 10)
        ),
        "manifold": _best_seconds(lambda: _manifold_check(vertices, joint.faces), repeat),
    }


def case_foreign_check(workdir: Path, segments: int, samples: int) -> dict:
    """``tubejoin check``'s work on a sweep_polygon tube read from STL, against manifold3d."""
    from tubejoin.checks import check
    from tubejoin.exchange.load import load_mesh

    vertices, faces = load_mesh(workdir / "large-sweep.stl")
    started = time.perf_counter()
    report = check(vertices, faces)
    seconds = time.perf_counter() - started
    assert report.passed, report.failures
    return {
        "triangles": len(faces),
        "check": seconds,
        "manifold": _best_seconds(lambda: _manifold_check(vertices, faces), 1),
    }


CASES = {
    "self_check": case_self_check,
    "foreign_check": case_foreign_check,
    "large_tubejoin": case_large_tubejoin,
    "large_manifold": case_large_manifold,
    "large_sweep": case_large_sweep,
    "small_sweep_loop": case_small_sweep_loop,
}


# --- the driver ------------------------------------------------------------------------------


def run_case(name: str, workdir: Path, *args: int) -> dict:
    command = [sys.executable, __file__, "--case", name, str(workdir), *map(str, args)]
    result = subprocess.run(command, capture_output=True, text=True, check=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def wall(command: list[str], **kwargs: Any) -> float:
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True, **kwargs)
    return time.perf_counter() - started


def _adopt_orphans() -> None:
    """Make this process the reaper of its descendants' orphans (Linux ``PR_SET_CHILD_SUBREAPER``),
    so that :func:`wall_and_cpu` can wait for a fork server its command left behind and count
    its CPU time (and that of the workers it forked)."""
    import ctypes

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER


def _reap_orphans() -> None:
    """Wait for every child this process adopted (they end once their parent has)."""
    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def wall_and_cpu(command: list[str]) -> dict:
    """Wall seconds of ``command`` and the CPU seconds (user + system) of it and every process
    it started, a fork server and its workers too: on a shared machine the CPU time is what
    other users do not change."""
    _adopt_orphans()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    seconds = wall(command)
    _reap_orphans()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"seconds": seconds, "cpu": cpu}


def first_output(command: list[str], folder: Path, suffix: str = ".stl") -> float:
    """Seconds from starting ``command`` to the first ``*suffix`` file in ``folder`` (polled
    every 5 ms); the command is then run to its end."""
    started = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = None
    while process.poll() is None:
        if (
            first is None
            and folder.is_dir()
            and any(name.endswith(suffix) for name in os.listdir(folder))
        ):
            first = time.perf_counter() - started
        time.sleep(0.005)
    assert process.returncode == 0, command
    return first if first is not None else time.perf_counter() - started


def compile_package() -> None:
    """Byte-compile tubejoin's sources as an install does: with ``PYTHONDONTWRITEBYTECODE`` set
    (as in some shells and CI) an editable install would otherwise compile every module again
    in every process, which a user of the installed package never pays."""
    import compileall

    import tubejoin

    compileall.compile_dir(Path(tubejoin.__file__).parent, quiet=1)


def median_of(repeat: int, measure: Any) -> dict:
    runs = [measure() for _ in range(repeat)]
    keys = runs[0].keys() if isinstance(runs[0], dict) else ["seconds"]
    if not isinstance(runs[0], dict):
        runs = [{"seconds": r} for r in runs]
    return {k: statistics.median(r[k] for r in runs) for k in keys}


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory = ""
    try:
        kib = int(Path("/proc/meminfo").read_text().split()[1])
        memory = f", {kib / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    from importlib.metadata import version

    packages = ", ".join(
        f"{p} {version(p)}" for p in ("numpy", "trimesh", "manifold3d", "click", "shapely")
    )
    return (
        f"{cpu}, {os.cpu_count()} cores{memory}; {platform.system()} {platform.release()}; "
        f"Python {platform.python_version()}; {packages}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes and fewer repeats")
    parser.add_argument("--repeat", type=int, default=None, help="runs per figure (median)")
    parser.add_argument("--case", nargs="+", help=argparse.SUPPRESS)
    options = parser.parse_args()
    if options.case:
        name, workdir, *args = options.case
        print(json.dumps(CASES[name](Path(workdir), *map(int, args))))
        return

    repeat = options.repeat or (3 if options.quick else 5)
    batch_repeat = max(1, repeat - 2)
    segments, samples = (256, 128) if options.quick else (1024, 512)
    count = 100 if options.quick else 1000
    beside = Path(sys.executable).with_name("tubejoin")  # the console script of this environment
    tubejoin_cli = str(beside) if beside.exists() else shutil.which("tubejoin") or "tubejoin"
    rows: list[tuple[str, str, str]] = []
    compile_package()

    with tempfile.TemporaryDirectory() as temporary:
        workdir = Path(temporary)
        _prepare_large(workdir, segments, samples)

        # 1. one large joint
        ours = median_of(repeat, lambda: run_case("large_tubejoin", workdir, segments, samples, 1))
        unchecked = median_of(
            repeat, lambda: run_case("large_tubejoin", workdir, segments, samples, 0)
        )
        floor = median_of(repeat, lambda: run_case("large_manifold", workdir, segments, samples))
        sweep = median_of(repeat, lambda: run_case("large_sweep", workdir, segments, samples))
        mesh_mib = ours["mesh_bytes"] / 2**20
        title = f"large joint {segments}×{samples} ({ours['triangles']:,} triangles)"
        rows.append((title, "", ""))
        for label, run in (
            ("tubejoin build + full check + STL", ours),
            (
                "tubejoin build + check without self-intersection (--no-self-check) + STL",
                unchecked,
            ),
        ):
            memory_ratio = (run["peak_kib"] / 1024) / (mesh_mib + floor["peak_kib"] / 1024)
            rows += [
                (
                    f"  {label}",
                    f"{run['seconds']:.3f} s",
                    f"/ floor = {run['seconds'] / floor['seconds']:.2f}× (target ≤ 1.25×); "
                    f"sweep route / this = {sweep['seconds'] / run['seconds']:.2f}× "
                    "(target ≥ 1.4×)",
                ),
                (
                    "    its peak RSS above imports",
                    f"{run['peak_kib'] / 1024:.0f} MiB",
                    f"/ (mesh arrays {mesh_mib:.0f} MiB + manifold3d "
                    f"{floor['peak_kib'] / 1024:.0f} MiB) = {memory_ratio:.2f}× (target ≤ 1.5×)",
                ),
            ]
        rows += [
            ("  manifold3d check alone (floor)", f"{floor['seconds']:.3f} s", ""),
            ("  sweep_polygon + STL + manifold3d check", f"{sweep['seconds']:.3f} s", ""),
            (
                "  full check / --no-self-check",
                f"{ours['seconds'] / unchecked['seconds']:.2f}×",
                "target ≤ 1.3×",
            ),
            (
                "  self-intersection share (full − unchecked) / manifold3d check",
                f"{(ours['seconds'] - unchecked['seconds']) / floor['seconds']:.2f}×",
                "target: full check ≤ 1.5× manifold3d's",
            ),
        ]

        # 1b. the self-intersection test alone, in one process (best of several runs)
        rows.append(("self-intersection test alone (best of runs, one process)", "", ""))
        for size, (seg, sam) in (("small", (64, 32)), ("large", (segments, samples))):
            for hollow in (0, 1):
                case = run_case("self_check", workdir, seg, sam, hollow)
                kind = "hollow" if hollow else "solid"
                rows += [
                    (
                        f"  {kind} {seg}×{sam} ({case['triangles']:,} triangles): structured",
                        f"{case['structured'] * 1000:.2f} ms",
                        f"/ manifold3d construction + status = "
                        f"{case['structured'] / case['manifold']:.2f}×"
                        + (" (target ≤ 0.5×)" if size == "small" else ""),
                    ),
                    (
                        "    first call in a fresh process",
                        f"{case['first'] * 1000:.2f} ms",
                        "",
                    ),
                    (
                        "    plain (BVH broad phase + exact test, no structure)",
                        f"{case['plain'] * 1000:.1f} ms",
                        f"/ manifold3d = {case['plain'] / case['manifold']:.2f}×",
                    ),
                    ("    manifold3d", f"{case['manifold'] * 1000:.2f} ms", ""),
                ]
        foreign = run_case("foreign_check", workdir, segments, samples)
        rows.append(
            (
                f"  tubejoin check's work on the sweep_polygon tube "
                f"({foreign['triangles']:,} triangles, from STL)",
                f"{foreign['check']:.3f} s",
                f"/ manifold3d check of it = {foreign['check'] / foreign['manifold']:.2f}× "
                "(target ≤ 2×)",
            )
        )

        # 2. many small joints
        specs = _prepare_small(workdir, count)
        batch, batch_cpu = {}, {}
        for jobs, flags in (
            (1, ()),
            (2, ()),
            (1, ("--no-self-check",)),
            (2, ("--no-self-check",)),
        ):
            out = workdir / f"batch-j{jobs}{''.join(flags)}"

            def run_batch(out: Path = out, jobs: int = jobs, flags: tuple = flags) -> dict:
                shutil.rmtree(out, ignore_errors=True)
                command = [tubejoin_cli, "batch", str(specs), "-o", str(out), "-j", str(jobs)]
                return wall_and_cpu([*command, *flags])

            measured = median_of(batch_repeat, run_batch)
            batch[jobs, bool(flags)] = measured["seconds"]
            batch_cpu[jobs, bool(flags)] = measured["cpu"]
        identical = all(
            (workdir / "batch-j1" / p.name).read_bytes() == p.read_bytes()
            for p in (workdir / "batch-j2").iterdir()
        )
        loop = median_of(
            batch_repeat,
            lambda: wall(
                [sys.executable, __file__, "--case", "small_sweep_loop", str(workdir), str(count)]
            ),
        )["seconds"]
        rows.append(
            (f"{count:,} joints 64×32 (-j 1 and -j 2 files byte-identical: {identical})", "", "")
        )
        for unchecked, label in ((False, "full check"), (True, "--no-self-check")):
            one, two = batch[1, unchecked], batch[2, unchecked]
            rows += [
                (
                    f"  tubejoin batch -j 1, {label}",
                    f"{count / one:.0f} joints/s",
                    f"/ sweep loop = {loop / one:.2f}× (target ≥ 1.2×)",
                ),
                (
                    f"  tubejoin batch -j 2, {label}",
                    f"{count / two:.0f} joints/s",
                    f"/ -j 1 = {one / two:.2f}× (target ≥ 1.8×)",
                ),
                (
                    "    CPU time, all processes, -j 1 / -j 2",
                    f"{batch_cpu[1, unchecked]:.2f} s / {batch_cpu[2, unchecked]:.2f} s",
                    f"{1000 * batch_cpu[1, unchecked] / count:.1f} ms per joint at -j 1",
                ),
            ]
        rows.append(
            ("  Python loop: sweep_polygon + check + STL", f"{count / loop:.0f} joints/s", "")
        )

        # 2b. the first joint of a batch of 300 at -j 2, against one build in a fresh process
        many = _prepare_small(workdir, 300, "specs-300")
        first_out = workdir / "batch-first"

        def first_joint() -> float:
            shutil.rmtree(first_out, ignore_errors=True)
            command = [tubejoin_cli, "batch", str(many), "-o", str(first_out), "-j", "2"]
            return first_output(command, first_out)

        first = median_of(batch_repeat, first_joint)["seconds"]
        one_spec = many / "j00000.yaml"
        alone = median_of(
            batch_repeat,
            lambda: wall(
                [
                    tubejoin_cli,
                    "build",
                    str(one_spec),
                    "-o",
                    str(workdir / "one.stl"),
                    "--overwrite",
                ]
            ),
        )["seconds"]
        rows.append(
            (
                "first finished joint of tubejoin batch (300 specs, -j 2)",
                f"{first:.2f} s",
                f"one tubejoin build alone {alone:.2f} s (target ≤ 1 s + one joint's time)",
            )
        )

        # 3. start-up
        startup_repeat = max(repeat, 10)
        sample = ROOT / "samples" / "elbow.yaml"
        click_only = median_of(
            startup_repeat, lambda: wall([sys.executable, "-c", "import click"])
        )
        heavy = median_of(
            startup_repeat,
            lambda: wall([sys.executable, "-c", "import numpy, trimesh, manifold3d"]),
        )
        helped = median_of(startup_repeat, lambda: wall([tubejoin_cli, "--help"]))
        built = median_of(
            startup_repeat,
            lambda: wall(
                [tubejoin_cli, "build", str(sample), "-o", str(workdir / "e.stl"), "--overwrite"]
            ),
        )
        rows += [
            (
                "start-up: tubejoin --help",
                f"{helped['seconds'] * 1000:.0f} ms",
                f"/ import click = {helped['seconds'] / click_only['seconds']:.2f}× (target ≤ 2×)",
            ),
            ("  python -c 'import click'", f"{click_only['seconds'] * 1000:.0f} ms", ""),
            (
                "  tubejoin build samples/elbow.yaml",
                f"{built['seconds'] * 1000:.0f} ms",
                f"/ import numpy, trimesh, manifold3d = "
                f"{built['seconds'] / heavy['seconds']:.2f}×",
            ),
            (
                "  python -c 'import numpy, trimesh, manifold3d'",
                f"{heavy['seconds'] * 1000:.0f} ms",
                "",
            ),
        ]

    table = _markdown(rows, repeat, options.quick)
    print(table)
    if not options.quick:
        (HERE / "latest.md").write_text(table + "\n")


def _prepare_large(workdir: Path, segments: int, samples: int) -> None:
    import numpy as np

    import tubejoin
    from tubejoin.spec import parse_spec

    joint = tubejoin.build(parse_spec(elbow(segments, samples), default_name="bench"))
    np.save(workdir / "large-vertices.npy", np.ascontiguousarray(joint.vertices))
    np.save(workdir / "large-faces.npy", joint.faces.astype(np.uint64))


def _prepare_small(workdir: Path, count: int, name: str = "specs") -> Path:
    import yaml

    folder = workdir / name
    folder.mkdir()
    for index in range(count):
        data = elbow(64, 32, name=f"j{index:05d}", angle=30 + 120 * index / max(count - 1, 1))
        (folder / f"j{index:05d}.yaml").write_text(yaml.safe_dump(data))
    return folder


def _markdown(rows: list[tuple[str, str, str]], repeat: int, quick: bool) -> str:
    lines = [
        f"Machine: {machine()}",
        "",
        f"Median of {repeat} runs{' (quick sizes)' if quick else ''}, "
        f"{time.strftime('%Y-%m-%d')}; load average "
        f"{', '.join(f'{x:.2f}' for x in os.getloadavg())} at the end.",
        "",
        "| measurement | result | ratio |",
        "|---|---|---|",
    ]
    lines += [f"| {name} | {value} | {ratio} |" for name, value, ratio in rows]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
