"""``tubejoin check MESH...``: validate mesh files with the same checks as ``build``."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click

from ..text import quantity
from .options import (
    debug_option,
    echo_json,
    no_self_check_flag,
    reports_errors,
    units_flag,
    unusable_mesh,
)

CHECK_UNITS = ("mm", "cm", "m", "in", "um", "ft")
"""Units ``--units`` accepts: the spec's, and the other units a 3MF file may declare."""


def check_file(
    path: str | os.PathLike[str],
    *,
    self_check: bool = True,
    units: str | None = None,
    expected_bodies: int | None = 1,
) -> dict[str, Any]:
    """Load one mesh file, merge its duplicate vertices and check it.

    Parameters
    ----------
    path : path
    self_check : bool
    units : str, optional
        The unit of the file's coordinates; default: what the file declares
        (:func:`~tubejoin.exchange.load.declared_units`), else none.
    expected_bodies : int or None
        Bodies the mesh must have; ``None`` accepts any number.

    Returns
    -------
    dict
        ``file``, ``passed``, ``units``, ``vertices`` and the
        :class:`~tubejoin.checks.CheckReport` fields; an unreadable file gives ``passed: false``
        and its ``error``.
    """
    from ..checks import check
    from ..checks.memory import check_peak_bytes, ensure_fits
    from ..exchange.load import MeshLoadError, declared_units, load_mesh

    try:
        vertices, faces = load_mesh(path)
    except MeshLoadError as error:
        return {"file": os.fspath(path), "passed": False, "error": str(error)}
    ensure_fits(
        check_peak_bytes(len(faces)),
        f"{len(faces):,} triangles",
        "check it on a machine with more memory",
        os.fspath(path),
    )
    report = check(vertices, faces, self_check=self_check, expected_bodies=expected_bodies)
    units = units or declared_units(path)
    return {"file": os.fspath(path), "units": units, "vertices": len(vertices), **report.to_dict()}


def report_line(result: dict[str, Any]) -> str:
    """The one-line report of a checked file."""
    if "error" in result:
        return f"{result['file']}: FAILED: {result['error']}"
    if not result["passed"]:
        return f"{result['file']}: FAILED: {'; '.join(result['failures'])}"
    units = result.get("units")
    bodies = result["bodies"]
    genus = (
        f"genus {result['genus']}"
        if result["genus"] is not None
        else f"genus {', '.join(map(str, result['body_genus']))} (per body)"
    )
    return (
        f"{result['file']}: ok: {result['triangles']:,} triangles, volume "
        f"{quantity(result['volume'])} {f'{units}³' if units else '(no units)'}, "
        f"{bodies} {'body' if bodies == 1 else 'bodies'}, {genus}, "
        + (
            "no self-intersection"
            if result["intersections"] == 0
            else "self-intersection not checked"
        )
    )


@click.command("check")
@click.argument("meshes", nargs=-1, required=True, type=click.Path(path_type=Path))
@units_flag(
    CHECK_UNITS,
    "Unit of the files' coordinates, for the report. Default: what the file declares "
    "(3MF's unit; glTF's metre, or the spec's units for --gltf-frame raw), else none.",
)
@click.option(
    "--bodies",
    type=click.IntRange(min=1),
    default=None,
    help="Number of separate bodies each mesh must have (default 1).",
)
@click.option(
    "--any-bodies",
    is_flag=True,
    help="Accept any number of bodies (a print plate of several parts).",
)
@click.option(
    "--json",
    "as_json",
    is_flag=True,
    help="Print a JSON list of reports, one object per file, instead of the lines.",
)
@no_self_check_flag(
    "Skip the self-intersection test (faster on huge meshes). Unsafe: a mesh that passes "
    "through itself then passes."
)
@debug_option
@reports_errors
def check_command(
    meshes: tuple[Path, ...],
    units: str | None,
    bodies: int | None,
    any_bodies: bool,
    as_json: bool,
    no_self_check: bool,
    debug: bool,
) -> None:
    """Check mesh files (STL, GLB/glTF, OBJ, PLY, 3MF): manifold3d status, volume sign,
    bodies, genus and self-intersection, one report line per file.

    Duplicate vertices are merged first (STL stores every triangle's corners separately).
    Exit 0 when every file passes; 1 when any fails or cannot be read as a mesh; 2 (before
    checking any) when a file does not exist.
    """
    if any_bodies and bodies is not None:
        raise click.UsageError("--bodies and --any-bodies exclude each other")
    for mesh in meshes:
        if not os.path.lexists(mesh):
            raise unusable_mesh(mesh, "no such file")
    expected_bodies = None if any_bodies else (bodies or 1)
    results = [
        check_file(
            mesh, self_check=not no_self_check, units=units, expected_bodies=expected_bodies
        )
        for mesh in meshes
    ]
    if as_json:
        echo_json(results)
    else:
        for result in results:
            click.echo(report_line(result))
    if not all(result["passed"] for result in results):
        raise click.exceptions.Exit(1)
