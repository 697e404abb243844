"""``tubejoin preview SPEC-or-MESH``: a shaded picture of a joint, written atomically as PNG."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click

from .options import (
    debug_option,
    joint_option,
    load_joint_spec,
    loops_option,
    max_vertices_option,
    overwrite_option,
    reports_errors,
    unusable_mesh,
)

SPEC_SUFFIXES = (".yaml", ".yml")
VIEW_NAMES = ("iso", "front", "side", "top")


class SizeType(click.ParamType):
    """``WIDTHxHEIGHT`` in pixels, e.g. ``1024x768``."""

    name = "WxH"

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[int, int]:
        if isinstance(value, tuple):
            return value
        width, sep, height = str(value).lower().partition("x")
        if sep and width.isdigit() and height.isdigit():
            sides = int(width), int(height)
            if min(sides) >= 16 and max(sides) <= 8192:
                return sides
        self.fail(f"{value!r} is not WIDTHxHEIGHT with sides of 16 to 8192 pixels", param, ctx)


@click.command("preview")
@click.argument("source", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="The PNG to write. Default: <name>.png in the current folder.",
)
@click.option(
    "--size",
    type=SizeType(),
    default="1024x768",
    show_default=True,
    help="Image size in pixels, WIDTHxHEIGHT.",
)
@click.option(
    "--view",
    type=click.Choice(VIEW_NAMES),
    default="iso",
    show_default=True,
    help="Orthographic view; +z is up in all but top.",
)
@click.option(
    "--show-splines",
    is_flag=True,
    help="Draw the construction over the joint: slice splines, end rings, centre curve and end "
    "tangents, coloured by bias length; a blended fitting's fillet slices too. For a mesh with "
    "open ends: the bridge `tubejoin bridge` would build, over the original mesh.",
)
@click.option(
    "--section",
    is_flag=True,
    help="Cut away the half nearer the viewer through the part's standing axis (a spec's start "
    "direction, a mesh's z), showing the wall profile.",
)
@click.option(
    "--no-scale",
    is_flag=True,
    help="Leave out the scale bar (in the spec's units; a mesh file's declared unit, if any) "
    "and the x, y, z axes drawn under the object.",
)
@loops_option
@joint_option
@overwrite_option
@max_vertices_option
@debug_option
@reports_errors
def preview_command(
    source: Path,
    output: Path | None,
    size: tuple[int, int],
    view: str,
    show_splines: bool,
    section: bool,
    no_scale: bool,
    loop_indices: tuple[int, ...] | None,
    joint_name: str | None,
    overwrite: bool,
    max_vertices: int,
    debug: bool,
) -> None:
    """Render SOURCE — a spec (.yaml, .yml) or a mesh (.stl, .glb, .obj, .ply, .3mf) — as a shaded
    PNG image.

    A joint that fails its check is drawn all the same, with a warning on stderr saying why.
    Exit 2 for a bad spec or mesh, an existing output without --overwrite, or when matplotlib
    is missing.
    """
    import time

    from ..errors import OutputExists
    from ..exchange import write_atomic
    from ..preview import encode_png, render, render_joint, require_matplotlib

    started = time.perf_counter()
    require_matplotlib()
    if section and show_splines:
        raise click.UsageError("--section and --show-splines draw different pictures: pick one")
    if output is not None and output.suffix.lower() != ".png":
        raise click.BadParameter(f"{output}: pictures are written as .png", param_hint="-o")
    is_spec = source.suffix.lower() in SPEC_SUFFIXES
    if loop_indices is not None and not (show_splines and not is_spec):
        raise click.UsageError("--loops goes with --show-splines on a mesh file")
    if is_spec:
        from ..mesh.build import build

        spec = load_joint_spec(source, joint_name)
        target = output if output is not None else Path(f"{spec.name}.png")
        if not overwrite and target.exists():
            raise OutputExists(os.fspath(target))
        joint = build(spec, max_vertices=max_vertices)
        if joint.report is not None and not joint.report.passed:
            failures = "; ".join(joint.report.failures)
            click.echo(f"warning: this joint fails its check: {failures}", err=True)
        if section:
            from ..preview.section import cut_built

            cut = cut_built(joint, view)
            image = render(*cut, size=size, view=view, scale=not no_scale, units=joint.spec.units)
        else:
            image = render_joint(
                joint, size=size, view=view, show_splines=show_splines, scale=not no_scale
            )
        triangles = len(joint.faces)
    else:
        target = output if output is not None else Path(f"{source.stem}.png")
        if not overwrite and target.exists():
            raise OutputExists(os.fspath(target))
        from ..errors import MeshError
        from ..exchange.load import MeshLoadError, declared_units, load_mesh, z_up

        try:
            vertices, faces = load_mesh(source, keep_order=True)
        except MeshLoadError as error:
            raise unusable_mesh(source, error) from None
        vertices = z_up(source, vertices)
        overlay = None
        if show_splines:
            from ..mesh.bridge import plan
            from ..preview import bridge_overlay

            try:
                _, tubes = plan(vertices, faces, loop_indices)
            except MeshError as error:
                raise unusable_mesh(source, error) from None
            overlay = bridge_overlay(vertices, tubes)
        if section:
            from ..preview.section import cut_mesh

            vertices, faces = cut_mesh(vertices, faces, view)
        units = declared_units(source)
        image = render(
            vertices,
            faces,
            size=size,
            view=view,
            overlay=overlay,
            scale=not no_scale,
            units=units,
        )
        triangles = len(faces)
    write_atomic(target, encode_png(image), overwrite=overwrite)
    click.echo(
        f"{target}: {size[0]}×{size[1]} {view} view of {triangles:,} triangles, "
        f"{time.perf_counter() - started:.2f} s"
    )
