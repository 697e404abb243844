"""``tubejoin bridge MESH``: join the open ends of an existing mesh, keeping its vertices."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import click

from ..results import BuildResult, Status
from ..text import quantity
from .options import (
    SPEC_UNITS,
    debug_option,
    echo_json,
    finish_build,
    gltf_frame_flag,
    json_option,
    loops_option,
    max_vertices_option,
    no_self_check_option,
    overwrite_option,
    reports_errors,
    units_flag,
    unusable_mesh,
)

PAIRINGS = ("arclength", "normal", "distance")


def bias_mapping(text: str) -> dict[str, Any]:
    """``--bias KIND[:NAME=VALUE,...]`` as a spec's ``bias`` mapping (values read as numbers
    where they are; the spec's validation judges them)."""
    kind, _, given = text.partition(":")
    mapping: dict[str, Any] = {"kind": kind.strip()}
    for item in filter(None, (part.strip() for part in given.split(","))):
        name, equals, value = item.partition("=")
        if not equals:
            raise click.BadParameter(f"{item!r} is not NAME=VALUE", param_hint="--bias")
        try:
            mapping[name.strip()] = float(value)
        except ValueError:
            mapping[name.strip()] = value.strip()
    return mapping


def summary(result: Mapping[str, Any]) -> str:
    """The one-line summary of a bridged mesh."""
    tubes = ", ".join(
        f"{a}–{b} ({tube['slices']} slices × {tube['samples']} samples)"
        for tube in result["tubes"]
        for a, b in [tube["loops"]]
    )
    return (
        f"{result['output']}: bridged loops {tubes}: +{result['triangles_added']:,} "
        f"triangles, {result['triangles']:,} triangles, {result['vertices']:,} vertices, "
        f"volume {quantity(result['volume'])} {result['units']}³, genus {result['genus']}, "
        f"{result['seconds']:.2f} s"
    )


@click.command("bridge")
@click.argument("mesh", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Output file (required unless --list); its extension picks the format: .stl, .glb, "
    ".gltf, .obj, .ply, .3mf.",
)
@loops_option
@click.option(
    "--list", "list_loops", is_flag=True, help="Print the mesh's boundary loops and exit."
)
@click.option(
    "--bias",
    "bias_text",
    default="linear",
    show_default=True,
    help="Bias rule and optional parameters, as KIND or KIND:NAME=VALUE,...: linear, "
    "exponential:power=2, catmull-rom, constant:length=30, arc.",
)
@click.option(
    "--samples",
    type=click.IntRange(min=2),
    help="Rows along each tube, both loops included. Default: spaced like the loops' vertices.",
)
@click.option(
    "--tolerance",
    type=click.FloatRange(min=0, min_open=True),
    help="Instead of --samples: rows that keep each slice within this distance of its smooth "
    "spline, in mesh units.",
)
@click.option(
    "--pairing",
    type=click.Choice(PAIRINGS),
    default="arclength",
    show_default=True,
    help="Which vertex of one loop each slice joins to which of the other, for loops of "
    "different sizes.",
)
@units_flag(
    SPEC_UNITS,
    "Unit of MESH's coordinates, for formats without units (STL, OBJ, PLY): a 3MF output "
    "records it and a glTF output scales it to metres. A 3MF or glTF input declares its own "
    "(and is written back in it). Default: mm.",
)
@gltf_frame_flag(
    None,
    "glTF/GLB placement: 'metres' adds a root node that scales the units to metres and turns "
    "+Z up into glTF's +Y up; 'raw' writes the numbers as given. Default: a glTF input's own "
    "(so the output lies where the input did), else metres.",
)
@overwrite_option
@json_option
@max_vertices_option
@no_self_check_option
@debug_option
@reports_errors
def bridge_command(
    mesh: Path,
    output: Path | None,
    loop_indices: tuple[int, ...] | None,
    list_loops: bool,
    bias_text: str,
    samples: int | None,
    tolerance: float | None,
    pairing: str,
    units: str | None,
    gltf_frame: str | None,
    overwrite: bool,
    as_json: bool,
    max_vertices: int,
    no_self_check: bool,
    debug: bool,
) -> None:
    """Join the open ends (boundary loops) of MESH with tubes and write the closed result.

    The tubes' end rings are the loops' own vertices, so the original vertices and faces are
    kept exactly (at the output format's precision: a double-precision input gives a
    double-precision PLY or OBJ), and so are their units and placement: a 3MF or glTF input's
    declared units, --units for the others (recorded in a 3MF output, scaled to metres in a
    glTF one), and a glTF input's scene graph (a GLB in gives a GLB out where it was). The
    result is checked like every build and never written when it fails (exit 1). Exit 2 for an
    unreadable mesh, loops that cannot be bridged (the message lists them), an existing output
    without --overwrite, or bad options.
    """
    if samples is not None and tolerance is not None:
        raise click.UsageError("give --samples or --tolerance, not both")
    if not list_loops and output is None:
        raise click.UsageError("missing -o/--output (or use --list)")
    import time

    import numpy as np

    from ..errors import MeshError, OutputExists, SpecError
    from ..exchange import DOUBLE_FORMATS, format_of, write_atomic
    from ..exchange.load import MeshLoadError, load_placed, stores_double
    from ..mesh.bridge import find_loops, plan, stitch
    from ..spec.parse import default_name

    started = time.perf_counter()
    source = os.fspath(mesh)
    try:
        vertices, faces, declared, input_frame = load_placed(mesh, keep_order=True)
        loops = find_loops(vertices, faces)
    except (MeshLoadError, MeshError) as error:
        raise unusable_mesh(source, error) from None
    if list_loops:
        if as_json:
            echo_json([loop.to_dict() for loop in loops])
        else:
            for loop in loops:
                click.echo(loop.describe())
            if not loops:
                click.echo(f"{source}: no boundary loops (the mesh is closed)")
        return
    assert output is not None
    if declared is not None and units not in (None, declared):
        raise click.UsageError(
            f"{source} declares its units ({declared}); --units is for STL, OBJ and PLY files"
        )
    units = units or declared or "mm"
    if units not in SPEC_UNITS:
        raise MeshError(
            f"{source}: its unit {units} is not one tubejoin writes ({', '.join(SPEC_UNITS)})"
        )
    fmt = format_of(output)
    if not overwrite and output.exists():
        raise OutputExists(os.fspath(output))
    double = fmt in DOUBLE_FORMATS and (
        stores_double(mesh)
        or not np.array_equal(vertices.astype(np.float32).astype(np.float64), vertices)
    )
    name = default_name(output)
    try:
        _, tubes = plan(
            vertices,
            faces,
            loop_indices,
            bias=bias_mapping(bias_text),
            samples=samples,
            tolerance=tolerance,
            pairing=pairing,
            name=name,
            units=units,
        )
        bridged = stitch(
            vertices,
            faces,
            tubes,
            self_check=not no_self_check,
            precision="float64" if double else "float32",
            max_vertices=max_vertices,
        )
    except MeshError as error:
        raise unusable_mesh(source, error) from None
    except SpecError as error:
        if error.field.startswith("bias"):
            raise click.BadParameter(error.message, param_hint=f"--bias ({error.field})") from None
        raise
    report = bridged.report
    assert report is not None
    result = BuildResult(
        name=name,
        source=source,
        status=Status.OK if report.passed else Status.FAILED,
        output=os.fspath(output),
        format=fmt,
        encoding={"precision": "float64" if double else "float32", "units": units},
        counts={
            "loops": [
                loops[i].to_dict() for tube in tubes for i in (tube.start.loop, tube.end.loop)
            ],
            "tubes": [tube.to_dict() for tube in tubes],
            "pairing": pairing,
            "triangles_added": len(bridged.faces) - len(faces),
            "vertices_added": len(bridged.vertices) - len(vertices),
            "triangles": len(bridged.faces),
            "vertices": len(bridged.vertices),
            "volume": report.volume,
            "area": report.area,
            "genus": report.genus,
            "bodies": report.bodies,
        },
        report=report,
    )
    finish_build(
        result,
        report,
        started,
        as_json=as_json,
        write=lambda: write_atomic(
            output,
            bridged.encode(fmt, gltf_frame=gltf_frame or input_frame or "metres"),
            overwrite=overwrite,
        ),
        summary=summary,
        name=f"{source}: bridge",
    )
