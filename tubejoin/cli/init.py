"""``tubejoin init [PATH]``: write a commented starter spec."""

from __future__ import annotations

from pathlib import Path

import click

from .options import debug_option, overwrite_option, reports_errors


@click.command("init")
@click.argument(
    "path", required=False, default="joint.yaml", type=click.Path(dir_okay=False, path_type=Path)
)
@overwrite_option
@debug_option
@reports_errors
def init_command(path: Path, overwrite: bool, debug: bool) -> None:
    """Write a commented starter spec to PATH (default: joint.yaml)."""
    from ..exchange import write_atomic
    from ..spec import default_name
    from ..spec.starter import STARTER_SPEC

    text = STARTER_SPEC.format(name=default_name(path), filename=path)
    write_atomic(path, text.encode("utf-8"), overwrite=overwrite)
    click.echo(f"wrote {path}; build it with: tubejoin build {path}")
