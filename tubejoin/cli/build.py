"""``tubejoin build SPEC``: one joint, checked, written atomically."""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any, BinaryIO

import click

from ..results import BuildResult, Resolution, Status
from ..text import quantity
from .options import (
    debug_option,
    finish_build,
    gltf_frame_option,
    joint_option,
    json_option,
    load_joint_spec,
    max_vertices_option,
    min_wall_option,
    no_self_check_option,
    overwrite_option,
    reports_errors,
    strict_option,
    volume_band_option,
)

REPORT_ITERATIONS = 2
"""Gauss–Newton steps of the deviation reported without a tolerance: on the samples
``arc-elbow``, ``elbow``, ``square-to-round`` and ``pipe-run`` two steps give the converged
distance to 6 digits in 60–90% of the time of eight."""

STDOUT = "-"
"""``-o -``: write the mesh to standard output."""


def standard_output() -> BinaryIO:
    """The binary stream under standard output."""
    return sys.stdout.buffer


def resolution(built: Any) -> Resolution:
    """The segments, samples and deviation of a built mesh: a joint's from its layout, a run's
    from its spec and chain, a fitting's largest over its parts. The deviation is the one the
    tolerance's resolution measured, else measured now (:func:`measured_deviation`)."""
    layout = getattr(built, "layout", None)
    if layout is not None:
        return Resolution(
            layout.start_segments,
            layout.end_segments,
            layout.samples,
            measured_deviation(built),
        )
    if getattr(built, "chain", None) is not None:  # a run
        segments = built.spec.segments
        return Resolution(segments, segments, max(built.chain.samples), measured_deviation(built))
    parts = getattr(built, "parts", None)
    if not parts:
        return Resolution(built.spec.segments, built.spec.segments, built.spec.samples)
    resolutions = [resolution(part) for part in parts]
    deviations = [r.deviation for r in resolutions if r.deviation is not None]
    return Resolution(
        max(r.start_segments for r in resolutions),
        max(r.end_segments for r in resolutions),
        max(r.samples for r in resolutions),
        max(deviations) if deviations else None,
    )


def measured_deviation(built: Any) -> float | None:
    """The largest distance of a joint's or run's mesh from its intended surface: measured by
    the tolerance's resolution, else now on its tube layout
    (:func:`~tubejoin.mesh.deviation.tube_deviation`, :data:`REPORT_ITERATIONS` steps);
    ``None`` without one."""
    if built.deviation is not None:
        return float(built.deviation.maximum)
    layout = getattr(built, "layout", None)
    tube = layout.tube if layout is not None else getattr(built, "tube", None)
    if tube is None:
        return None
    from ..mesh.deviation import tube_deviation

    return float(tube_deviation(tube, iterations=REPORT_ITERATIONS).maximum)


def tolerance_warning(spec: Any, deviation: float | None) -> str | None:
    """Why a mesh is farther from its smooth surface than the spec's ``tolerance`` (the
    smallest it gives anywhere) asked: a count the spec gives is kept, and alone is coarser
    than the tolerance (docs/resolution.md); ``None`` when it is met or none was asked."""
    from ..mesh.blend import part_tolerance

    parts = getattr(spec, "parts", None)
    asked = [t for item in (parts or (spec,)) if (t := part_tolerance(item)) is not None]
    if not asked or deviation is None or deviation <= min(asked) * (1 + 1e-6):
        return None
    return (
        f"deviation {deviation:.3g} {spec.units} is over the tolerance {min(asked):g}: a count "
        f"the spec gives (segments, a port's or a step's) is kept and is too coarse alone; "
        f"leave it out to let the tolerance choose"
    )


def printability_of(
    built: Any, report: Any, given: float | None, *, strict: bool
) -> tuple[dict[str, Any], Any]:
    """``{"printability": …}`` for the result's counts and the report, as
    :func:`~tubejoin.mesh.printing.judged` gives them; a thin wall that is not an error is a
    warning on standard error."""
    from ..mesh.printing import judged

    printable, report, warning = judged(built, report, given, strict=strict)
    if warning is not None:
        click.echo(f"warning: {built.spec.name}: {warning}", err=True)
    return printable, report


def summary(result: Mapping[str, Any]) -> str:
    """The one-line summary of a built joint."""
    units = result["units"]
    start, end = result["start_segments"], result["end_segments"]
    counts = f"segments {start}" if start == end else f"segments {start}→{end}"
    counts += f", samples {result['samples']}"
    if result["deviation"] is not None:
        counts += f", deviation {result['deviation']:.3g} {units}"
    printable = result.get("printability")
    if printable is not None:
        wall = printable["thinnest_wall"]
        counts += ", thinnest wall " + ("none" if wall is None else f"{wall:.3g} {units}")
        counts += f", overhang {printable['overhang']:.0f}°"
    return (
        f"{result['output']}: {result['triangles']:,} triangles, {result['vertices']:,} vertices, "
        f"volume {quantity(result['volume'])} {units}³, genus {result['genus']}, {counts}, "
        f"{result['seconds']:.2f} s"
    )


def output_target(output: str | None, fmt: str | None, name: str) -> tuple[Path | None, str]:
    """Where ``build`` writes and in which format.

    Parameters
    ----------
    output : str or None
        ``-o``: a file (its extension picks the format), ``-`` (standard output: ``fmt``
        required), a folder — ending in ``/`` or existing — for ``DIR/<name>.<format>``, or
        ``None`` for ``<name>.<format>`` in the current folder.
    fmt : str or None
        ``--format``; default ``stl`` where no extension gives one.
    name : str
        The joint's name.

    Returns
    -------
    target : Path or None
        ``None`` for standard output.
    fmt : str

    Raises
    ------
    click.UsageError
        ``-o -`` without ``--format``, a format contradicting the extension, or binary data
        for a terminal.
    SpecError, OutputError
        An unknown format (exit 2: ``--format: unknown format 'xyz'; …`` for the option's,
        ``output: …`` for OUT's extension); a folder that does not exist (exit 2).
    """
    from ..errors import OutputError, SpecError
    from ..exchange import EXPORTERS, TEXT_FORMATS, format_of, missing_folder

    if fmt is not None:
        try:
            format_of("", fmt)
        except SpecError as error:  # named by the option, not by a file
            raise SpecError("--format", error.message) from None
    if output == STDOUT:
        if fmt is None:
            raise click.UsageError("-o - (standard output) needs --format")
        fmt = format_of(STDOUT, fmt)
        if fmt not in TEXT_FORMATS and standard_output().isatty():
            raise click.UsageError(
                f"refusing to write binary {fmt} to a terminal; redirect or pipe it, "
                "e.g. -o - > out." + fmt
            )
        return None, fmt
    if output is None or output.endswith(("/", os.sep)) or Path(output).is_dir():
        folder = Path(output or ".")
        if not folder.is_dir():
            raise OutputError(f"{output}: {missing_folder(folder)}")
        fmt = format_of("", fmt or "stl")
        return folder / f"{name}.{fmt}", fmt
    extension = Path(output).suffix.lstrip(".").lower()
    if fmt is not None and extension in EXPORTERS and extension != fmt.lower():
        raise click.UsageError(f"--format {fmt} contradicts the extension of {output}")
    return Path(output), format_of(output, fmt)


@click.command("build")
@click.argument("spec", type=click.Path(dir_okay=False, allow_dash=True))
@click.option(
    "-o",
    "--output",
    type=click.Path(allow_dash=True),
    help="Output file; its extension picks the format: .stl (binary), .glb, .gltf, .obj, .ply, "
    ".3mf. A folder (ending in / or existing) gets <name>.<format>; - writes to standard "
    "output (needs --format). Default: <name>.<format> in the current folder.",
)
@click.option(
    "--format",
    "fmt",
    metavar="FORMAT",
    help="Output format (stl, glb, gltf, obj, ply, 3mf) where -o gives no extension: for -o -, "
    "a folder or the default output. Default: stl.",
)
@joint_option
@gltf_frame_option
@overwrite_option
@json_option
@max_vertices_option
@no_self_check_option
@volume_band_option
@min_wall_option
@strict_option
@debug_option
@reports_errors
def build_command(
    spec: str,
    output: str | None,
    fmt: str | None,
    joint_name: str | None,
    gltf_frame: str,
    overwrite: bool,
    as_json: bool,
    max_vertices: int,
    no_self_check: bool,
    volume_band: tuple[float, float] | str | None,
    min_wall: float | None,
    strict: bool,
    debug: bool,
) -> None:
    """Build the joint described by SPEC (- reads it from standard input), check it with
    manifold3d and write it.

    Nothing is written when the spec is invalid (exit 2), when the output exists and
    --overwrite is not given (exit 2) or when the mesh fails its check (exit 1). With -o -
    the summary goes to standard error.
    """
    import time

    from ..errors import OutputExists
    from ..exchange import write_atomic
    from ..mesh.build import build

    started = time.perf_counter()
    joint_spec = load_joint_spec(spec, joint_name)
    target, fmt = output_target(output, fmt, joint_spec.name)
    if target is not None and not overwrite and target.exists():
        raise OutputExists(os.fspath(target))
    joint = build(
        joint_spec,
        max_vertices=max_vertices,
        self_check=not no_self_check,
        volume_band=volume_band,
    )
    report = joint.report
    assert report is not None
    printable, report = printability_of(joint, report, min_wall, strict=strict)
    result = BuildResult(
        name=joint.name,
        source=joint_spec.source or spec,
        status=Status.OK if report.passed else Status.FAILED,
        output=STDOUT if target is None else os.fspath(target),
        format=fmt,
        counts={
            "triangles": len(joint.faces),
            "vertices": len(joint.vertices),
            "volume": report.volume,
            "area": report.area,
            "units": joint_spec.units,
            "genus": report.genus,
            "bodies": report.bodies,
            **joint.counts,
            **printable,
        },
        report=report,
        resolution=resolution(joint),
    )
    missed = tolerance_warning(joint_spec, result.resolution.deviation)
    if missed is not None and report.passed:
        click.echo(f"warning: {joint_spec.name}: {missed}", err=True)

    def write() -> None:
        data = joint.encode(fmt, gltf_frame=gltf_frame)
        if target is None:
            stream = standard_output()
            stream.write(data)
            stream.flush()
        else:
            write_atomic(target, data, overwrite=overwrite)

    finish_build(
        result,
        report,
        started,
        as_json=as_json,
        write=write,
        summary=summary,
        name=f"{result.source}: {joint.name}",
        err=target is None,
    )
