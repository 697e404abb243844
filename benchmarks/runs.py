"""Benchmark of runs and fittings (issue 10): where a run's and a tee's build time goes.

    python benchmarks/runs.py            # pipe-run at 256 × 128, hollow tee at 256 segments
    python benchmarks/runs.py --quick    # 64 × 32 and 64

Each stage is timed as the best of three runs in this process (the self-test without declared
grids once). The run: its chain (turtle, arcs split), the frame carried across it, the mesh, the
check without and with the self-intersection test, and the whole build. The fitting: every part
built and checked, manifold3d's union minus bores (``batch_boolean``), the union's check.
Prints a Markdown table with the machine's description.
"""

from __future__ import annotations

import argparse
import os

import yaml
from bridge import best_of, print_table

import tubejoin
from tubejoin.checks import check
from tubejoin.mesh.parts import part_bore, part_solid
from tubejoin.mesh.run import run_chain, run_frames, run_layout
from tubejoin.mesh.union import textured_solid, union_mesh
from tubejoin.spec import parse_spec

SAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "samples")


def sample(name: str, **changes: object) -> object:
    with open(os.path.join(SAMPLES, f"{name}.yaml")) as file:
        data = yaml.safe_load(file)
    return parse_spec({**data, **changes})


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    arguments = parser.parse_args()
    segments, samples = (64, 32) if arguments.quick else (256, 128)
    run = sample("pipe-run", segments=segments, samples=samples)
    chain = run_chain(run)
    frames = run_frames(run, chain)
    vertices, faces, _ = run_layout(run, chain, frames).mesh()
    tee = sample("tee", segments=segments)
    parts = [
        part_solid(part, check_mesh=True, max_vertices=10**8, self_check=True)
        for part in tee.parts
    ]
    solids = [
        textured_solid(part.vertices, part.faces, part.groups, part.texture) for part in parts
    ]
    bores = [
        textured_solid(*bore.mesh(), bore.texture())
        for spec, part in zip(tee.parts, parts, strict=True)
        if (bore := part_bore(spec, part)) is not None
    ]
    union = union_mesh(solids, bores)

    def build_parts() -> object:
        return [
            part_solid(part, check_mesh=True, max_vertices=10**8, self_check=True)
            for part in tee.parts
        ]

    rows = [
        (f"pipe-run {segments} × {samples}: chain", best_of(3, lambda: run_chain(run))),
        ("pipe-run: frame across the run", best_of(3, lambda: run_frames(run, chain))),
        ("pipe-run: mesh", best_of(3, lambda: run_layout(run, chain, frames).mesh())),
        (
            "pipe-run: check without self-test",
            best_of(3, lambda: check(vertices, faces, self_check=False)),
        ),
        (
            "pipe-run: check, self-test without declared grids",
            best_of(1, lambda: check(vertices, faces)),
        ),
        ("pipe-run: tubejoin.build (grids declared)", best_of(3, lambda: tubejoin.build(run))),
        (f"hollow tee {segments}: parts built and checked", best_of(3, build_parts)),
        (
            "hollow tee: union − bores (batch_boolean)",
            best_of(3, lambda: union_mesh(solids, bores)),
        ),
        ("hollow tee: check of the union", best_of(3, lambda: check(union.vertices, union.faces))),
        ("hollow tee: tubejoin.build", best_of(3, lambda: tubejoin.build(tee))),
    ]
    print_table(
        f"pipe-run: {len(faces):,} triangles, {chain.segment_count} segments; hollow tee: "
        f"{len(union.faces):,} triangles",
        rows,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
