"""``tubejoin view SPEC-or-MESH``: an interactive 3-D page of a joint or mesh, self-contained."""

from __future__ import annotations

import os
from pathlib import Path

import click

from .options import (
    debug_option,
    joint_option,
    load_joint_spec,
    max_vertices_option,
    overwrite_option,
    reports_errors,
    unusable_mesh,
)
from .preview import SPEC_SUFFIXES


@click.command("view")
@click.argument("source", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="The HTML page to write (not opened). Default: NAME.html in a new temporary folder "
    "($TMPDIR/tubejoin-view-…), opened in the default browser; the line printed names it.",
)
@click.option(
    "--no-open",
    is_flag=True,
    help="Do not open the page in a browser (it is still written; the line printed names it).",
)
@joint_option
@overwrite_option
@max_vertices_option
@debug_option
@reports_errors
def view_command(
    source: Path,
    output: Path | None,
    no_open: bool,
    joint_name: str | None,
    overwrite: bool,
    max_vertices: int,
    debug: bool,
) -> None:
    """Write SOURCE — a spec (.yaml, .yml) or a mesh (.stl, .glb, .obj, .ply, .3mf) — as one
    HTML page that shows it in 3-D: orbit (left button), pan (right button), zoom (wheel),
    reset, wireframe, and for a spec its ports and centre curve, with the spec beside it.

    The page holds the mesh and the viewer (three.js, vendored): it works offline, from
    file:// and from any web server. A joint that fails its check is shown all the same, with
    a warning on stderr saying why. Exit 2 for a bad spec or mesh, or an existing output
    without --overwrite.
    """
    import tempfile
    import time

    from ..errors import OutputExists
    from ..exchange import write_atomic
    from ..preview.page import mesh_payload, viewer_page

    started = time.perf_counter()
    if output is not None and output.suffix.lower() not in (".html", ".htm"):
        raise click.BadParameter(f"{output}: pages are written as .html", param_hint="-o")
    if output is not None and not overwrite and output.exists():
        raise OutputExists(os.fspath(output))
    if source.suffix.lower() in SPEC_SUFFIXES:
        from ..mesh.build import build
        from ..preview import built_overlay

        spec = load_joint_spec(source, joint_name)
        joint = build(spec, max_vertices=max_vertices)
        if joint.report is not None and not joint.report.passed:
            failures = "; ".join(joint.report.failures)
            click.echo(f"warning: this joint fails its check: {failures}", err=True)
        text = source.read_text(encoding="utf-8")
        payload = mesh_payload(
            joint.vertices,
            joint.faces,
            name=spec.name,
            units=spec.units,
            overlay=built_overlay(joint),
            spec=text,
        )
        triangles = len(joint.faces)
    else:
        from ..exchange.load import MeshLoadError, declared_units, load_mesh, z_up

        try:
            vertices, faces = load_mesh(source, keep_order=True)
        except MeshLoadError as error:
            raise unusable_mesh(source, error) from None
        vertices = z_up(source, vertices)
        units = declared_units(source)
        payload = mesh_payload(vertices, faces, name=source.stem, units=units)
        triangles = len(faces)
    target = output
    if target is None:
        folder = tempfile.mkdtemp(prefix="tubejoin-view-")
        target = Path(folder) / f"{payload['name']}.html"
    write_atomic(target, viewer_page(payload).encode("utf-8"), overwrite=overwrite)
    click.echo(
        f"{target}: 3-D view of {triangles:,} triangles, {target.stat().st_size / 1e6:.1f} MB, "
        f"{time.perf_counter() - started:.2f} s"
    )
    if output is None and not no_open:
        import webbrowser

        webbrowser.open(target.resolve().as_uri())
