"""``tubejoin init [PATH]``: write a commented starter spec."""

from __future__ import annotations

from pathlib import Path

import click

from .options import debug_option, overwrite_option, reports_errors

SPEC_EXTENSIONS = (".yaml", ".yml")
"""Extensions ``init`` writes: those ``build`` and ``batch`` read as specs."""


@click.command("init")
@click.argument(
    "path", required=False, default="joint.yaml", type=click.Path(dir_okay=False, allow_dash=True)
)
@click.option(
    "--form",
    type=click.Choice(["joint", "path", "steps", "parts"]),
    default="joint",
    show_default=True,
    help="What the starter describes: one joint (start/end), a run through ports (path), a run "
    "of straights and bends (steps) or a fitting (parts).",
)
@overwrite_option
@debug_option
@reports_errors
def init_command(path: str, form: str, overwrite: bool, debug: bool) -> None:
    """Write a commented starter spec to PATH (default: joint.yaml; - prints it).

    PATH must end in .yaml or .yml (exit 2 otherwise, nothing written).
    """
    from ..exchange import write_atomic
    from ..spec import default_name
    from ..spec.starter import STARTERS, starter_spec

    starter = STARTERS[form]
    if path == "-":
        click.echo(starter_spec(form, f"{form}.yaml", starter), nl=False)
        return
    target = Path(path)
    if target.suffix.lower() not in SPEC_EXTENSIONS:
        raise click.BadParameter(f"{path}: a spec file ends in .yaml or .yml", param_hint="PATH")
    text = starter_spec(default_name(target), str(target), starter)
    write_atomic(target, text.encode("utf-8"), overwrite=overwrite)
    click.echo(f"wrote {target}; build it with: tubejoin build {target}")
