"""Benchmark: the same mesh costs the same however the spec spells it (issue 23).

    python benchmarks/spellings.py            # 128 segments × 64 samples
    python benchmarks/spellings.py --quick    # 64 × 32

A two-port ``path`` whose ports give a circle as ``radius: 10``, ``diameter: 20`` or
``profile: {shape: circle, diameter: 20}`` builds byte-identical meshes; every spelling now
declares its grids to the structured certificate, so each build (with the exact self-test) should
take about as long as the ``radius`` one. The start/end joint of the same two rings is timed
alongside. Prints a Markdown table (best of 5, and the ratio to the ``radius`` path) with the
machine's description.
"""

from __future__ import annotations

import argparse
from typing import Any

from bridge import best_of, print_table

import tubejoin
from tubejoin.spec import parse_spec

SPELLINGS: list[tuple[str, dict[str, Any]]] = [
    ("radius: 10", {"radius": 10}),
    ("diameter: 20", {"diameter": 20}),
    ("profile: {shape: circle, diameter: 20}", {"profile": {"shape": "circle", "diameter": 20}}),
]


def path(section: dict[str, Any], segments: int, samples: int) -> Any:
    ports = [
        {"center": [0, 0, 0], "tangent": [0, 0, 1], **section},
        {"center": [40, 0, 40], "tangent": [1, 0, 0], **section},
    ]
    data = {"path": ports, "segments": segments, "samples": samples}
    return parse_spec(data, default_name="path")


def joint(segments: int, samples: int) -> Any:
    data = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
        "segments": segments,
        "samples": samples,
    }
    return parse_spec(data, default_name="joint")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    arguments = parser.parse_args()
    segments, samples = (64, 32) if arguments.quick else (128, 64)
    timed = [(f"path, {name}", path(section, segments, samples)) for name, section in SPELLINGS]
    timed.append(("start/end joint, radius: 10", joint(segments, samples)))
    rows = [(name, best_of(5, lambda spec=spec: tubejoin.build(spec))) for name, spec in timed]
    base = rows[0][1]
    print_table(
        f"tubejoin.build of one elbow, {segments} segments × {samples} samples "
        "(ratio to the radius path in brackets)",
        [(f"{name} ({seconds / base:.2f}×)", seconds) for name, seconds in rows],
        repeat=5,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
