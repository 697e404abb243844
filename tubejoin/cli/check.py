"""``tubejoin check MESH...``: validate mesh files with the same checks as ``build``."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click

from .options import debug_option, echo_json, json_option, no_self_check_option, reports_errors


def check_file(path: str | os.PathLike[str], *, self_check: bool = True) -> dict[str, Any]:
    """Load one mesh file, merge its duplicate vertices and check it.

    Returns
    -------
    dict
        ``file``, ``passed``, ``vertices`` and the :class:`~tubejoin.checks.CheckReport` fields;
        an unreadable file gives ``passed: false`` and its ``error``.
    """
    from ..checks import check
    from ..exchange.load import MeshLoadError, load_mesh

    try:
        vertices, faces = load_mesh(path)
        report = check(vertices, faces, self_check=self_check)
    except MeshLoadError as error:
        return {"file": os.fspath(path), "passed": False, "error": str(error)}
    return {"file": os.fspath(path), "vertices": len(vertices), **report.to_dict()}


def report_line(result: dict[str, Any]) -> str:
    """The one-line report of a checked file."""
    if "error" in result:
        return f"{result['file']}: FAILED: {result['error']}"
    if not result["passed"]:
        return f"{result['file']}: FAILED: {'; '.join(result['failures'])}"
    return (
        f"{result['file']}: ok: {result['triangles']:,} triangles, volume "
        f"{result['volume']:,.6g}, {result['bodies']} body, genus {result['genus']}, "
        + (
            "no self-intersection"
            if result["intersections"] == 0
            else "self-intersection not checked"
        )
    )


@click.command("check")
@click.argument("meshes", nargs=-1, required=True, type=click.Path(path_type=Path))
@json_option
@no_self_check_option
@debug_option
@reports_errors
def check_command(
    meshes: tuple[Path, ...], as_json: bool, no_self_check: bool, debug: bool
) -> None:
    """Check mesh files (STL, GLB/glTF, OBJ, PLY): manifold3d status, volume sign, bodies,
    genus and self-intersection, one report line per file.

    Duplicate vertices are merged first (STL stores every triangle's corners separately).
    Exit 0 when every file passes; 1 when any fails or cannot be read as a mesh.
    """
    results = [check_file(mesh, self_check=not no_self_check) for mesh in meshes]
    if as_json:
        echo_json(results)
    else:
        for result in results:
            click.echo(report_line(result))
    if not all(result["passed"] for result in results):
        raise click.exceptions.Exit(1)
