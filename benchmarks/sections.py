"""Benchmarks of the section geometry: the pairing staircase DP, its cost rules, profile sampling.

    python benchmarks/sections.py            # full sizes (about a minute)
    python benchmarks/sections.py --quick    # smaller sizes, fewer repeats

Every figure is the best of several runs in this process. The DP is also timed against a plain
cell-by-cell Python recurrence on the smaller sizes, in the same run, so the ratio is meaningful
on a shared machine. Prints a Markdown table with the machine's description.
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import platform

import numpy as np
from bridge import best_of

from tubejoin.geometry import pairing, profiles
from tubejoin.geometry.frames import ring_points


def cell_by_cell(costs: np.ndarray) -> float:
    """The staircase recurrence one cell at a time in Python (the cost of the optimum only)."""
    n0, n1 = costs.shape
    c = costs.tolist()
    inf = math.inf
    previous = [inf] * (n1 + 1)
    for i in range(n0 + 1):
        row = [inf] * (n1 + 1)
        ci = c[i % n0]
        for j in range(n1 + 1):
            if i == 0 and j == 0:
                row[0] = ci[0]
                continue
            best = min(previous[j - 1] if j else inf, previous[j], row[j - 1] if j else inf)
            row[j] = ci[j % n1] + best
        previous = row
    return previous[n1]


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            lines = info.read().splitlines()
        for line in lines:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (
        f"{cpu}, {os.cpu_count()} cores; {platform.system()} {platform.release()}; "
        f"Python {platform.python_version()}; numpy {np.__version__}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    quick = parser.parse_args().quick
    repeat = 2 if quick else 5
    sizes = [(16, 24), (64, 96), (256, 384), (1024, 1536)]
    sizes += [] if quick else [(2048, 3072), (4000, 4000)]
    rows: list[tuple[str, str, str]] = []
    rng = np.random.default_rng(0)

    for n0, n1 in sizes:
        costs = rng.random((n0, n1))
        seconds = best_of(repeat if n0 < 2000 else 2, functools.partial(pairing.staircase, costs))
        note = f"{seconds / (n0 * n1) * 1e9:.0f} ns per cell"
        if n0 * n1 <= 256 * 384:
            python = best_of(1, functools.partial(cell_by_cell, costs))
            note += f"; cell-by-cell Python {python * 1e3:.1f} ms = {python / seconds:.0f}×"
        rows.append((f"staircase {n0} × {n1} (random costs)", f"{seconds * 1e3:.2f} ms", note))

    circle_start = profiles.make_profile("circle", {"radius": 10})
    rectangle = profiles.make_profile("rectangle", {"width": 40, "height": 24, "corner": 3})
    for n0, n1 in [(48, 64), (512, 768)] + ([] if quick else [(2048, 3072)]):
        start, end = profiles.sampling(rectangle, n0), profiles.sampling(circle_start, n1)
        a = profiles.to_ring(start.points, [0, 0, 0], [0, 0, 1], [1, 0, 0])
        b = profiles.to_ring(end.points, [0, 0, 80], [0, 0, 1], [1, 0, 0])
        for rule in pairing.RULES:
            seconds = best_of(repeat, functools.partial(pairing.pair, rule, start, end, a, b))
            costs_only = best_of(
                repeat, functools.partial(pairing.RULES[rule].costs, start, end, a, b)
            )
            rows.append(
                (
                    f"pair {rule}: rounded rectangle {n0} → circle {n1}",
                    f"{seconds * 1e3:.2f} ms",
                    f"of which costs {costs_only * 1e3:.2f} ms",
                )
            )

    frame = ([0, 0, 0], [0, 0, 1], [1, 0, 0])
    for count in (48, 512, 4096):
        today = best_of(repeat * 20, functools.partial(ring_points, *frame, 10.0, count))

        def placed_ring(count: int = count) -> np.ndarray:
            return profiles.to_ring(profiles.sample(circle_start, count), *frame)

        placed = best_of(repeat * 20, placed_ring)
        rows.append(
            (
                f"circle ring of {count}: sample + to_ring vs ring_points",
                f"{placed * 1e6:.0f} µs",
                f"ring_points {today * 1e6:.0f} µs",
            )
        )
    for shape, params in [
        ("rectangle", {"width": 40, "height": 24, "corner": 3}),
        ("ellipse", {"width": 40, "height": 20}),
        ("points", {"points": [[math.cos(a), math.sin(a)] for a in np.linspace(0, 6.2, 300)]}),
    ]:
        profile = profiles.make_profile(shape, params)
        seconds = best_of(repeat * 4, lambda profile=profile: profiles.sampling(profile, 512))
        tolerance = best_of(
            repeat, lambda profile=profile: profiles.segments_for_tolerance(profile, 0.01)
        )
        rows.append(
            (
                f"sampling {shape} at 512" + (" (300 points)" if shape == "points" else ""),
                f"{seconds * 1e6:.0f} µs",
                f"segments_for_tolerance(0.01) {tolerance * 1e3:.1f} ms",
            )
        )

    for count in (500, 4000, 20000):
        angle = np.linspace(0, 2 * math.pi, count, endpoint=False)
        wavy = 1 + 0.3 * np.sin(7 * angle)
        given = np.stack([wavy * np.cos(angle), wavy * np.sin(angle)], axis=1).tolist()
        seconds = best_of(
            repeat, functools.partial(profiles.make_profile, "points", {"points": given})
        )
        rows.append((f"validate a {count}-point profile (simple?)", f"{seconds * 1e3:.1f} ms", ""))

    print(f"Machine: {machine()} (shared with other work: compare within one run)\n")
    print("| case | time | notes |\n|---|---|---|")
    for row in rows:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
