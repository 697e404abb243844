"""``tubejoin build SPEC``: one joint, checked, written atomically."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click

from .options import (
    debug_option,
    finish_build,
    json_option,
    max_vertices_option,
    no_self_check_option,
    overwrite_option,
    reports_errors,
)


def summary(result: dict[str, Any]) -> str:
    """The one-line summary of a built joint."""
    units = result["units"]
    start, end = result["start_segments"], result["end_segments"]
    counts = f"segments {start}" if start == end else f"segments {start}→{end}"
    counts += f", samples {result['samples']}"
    if result["deviation"] is not None:
        counts += f", deviation {result['deviation']:.3g} {units}"
    return (
        f"{result['output']}: {result['triangles']:,} triangles, {result['vertices']:,} vertices, "
        f"volume {result['volume']:,.6g} {units}³, genus {result['genus']}, {counts}, "
        f"{result['seconds']:.2f} s"
    )


@click.command("build")
@click.argument("spec", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Output file; its extension picks the format: .stl (binary), .glb, .gltf, .obj, .ply. "
    "Default: <name>.stl in the current folder.",
)
@overwrite_option
@json_option
@max_vertices_option
@no_self_check_option
@debug_option
@reports_errors
def build_command(
    spec: Path,
    output: Path | None,
    overwrite: bool,
    as_json: bool,
    max_vertices: int,
    no_self_check: bool,
    debug: bool,
) -> None:
    """Build the joint described by SPEC, check it with manifold3d and write it.

    Nothing is written when the spec is invalid (exit 2), when the output exists and
    --overwrite is not given (exit 2) or when the mesh fails its check (exit 1).
    """
    import time

    from ..errors import OutputExists
    from ..exchange import format_of, write_atomic
    from ..mesh.joint import build
    from ..spec import load_spec

    started = time.perf_counter()
    joint_spec = load_spec(spec)
    target = output if output is not None else Path(f"{joint_spec.name}.stl")
    fmt = format_of(target)
    if not overwrite and target.exists():
        raise OutputExists(os.fspath(target))
    joint = build(joint_spec, max_vertices=max_vertices, self_check=not no_self_check)
    report, layout = joint.report, joint.layout
    assert report is not None and layout is not None
    result = {
        "name": joint.name,
        "source": os.fspath(spec),
        "output": os.fspath(target),
        "format": fmt,
        "status": "ok" if report.passed else "failed",
        "triangles": len(joint.faces),
        "vertices": len(joint.vertices),
        "volume": report.volume,
        "area": report.area,
        "units": joint_spec.units,
        "genus": report.genus,
        "bodies": report.bodies,
        **joint.counts,
        "check": report.to_dict(),
        "start_segments": layout.start_segments,
        "end_segments": layout.end_segments,
        "samples": layout.samples,
        "deviation": None if layout.deviation is None else layout.deviation.maximum,
        "seconds": 0.0,
    }
    finish_build(
        result,
        report,
        started,
        as_json=as_json,
        write=lambda: write_atomic(target, joint.encode(fmt), overwrite=overwrite),
        summary=summary,
        name=f"{spec}: {joint.name}",
    )
