"""``tubejoin validate SPEC...``: read and validate specs without building them."""

from __future__ import annotations

from typing import TYPE_CHECKING

import click

from .options import debug_option, echo_json, reports_errors

if TYPE_CHECKING:
    from ..results import BuildResult


@click.command("validate")
@click.argument("inputs", metavar="SPEC...", nargs=-1, required=True, type=click.Path())
@click.option(
    "--json",
    "as_json",
    is_flag=True,
    help="Print a JSON list, one object per joint (name, source, status, message).",
)
@debug_option
@reports_errors
def validate_command(inputs: tuple[str, ...], as_json: bool, debug: bool) -> None:
    """Read and validate every joint of SPEC... (spec files, multi-document files, fittings
    files, folders searched for *.yaml and *.yml) by the rules of the spec reference, without
    building anything. One line per joint: "name (source): ok" or "...: invalid: <why>".

    Exit codes: 0 every joint is valid; 2 any is invalid, names repeat, or no spec was found.
    """
    from ..batch import plan, result
    from ..batch.report import problem_line
    from ..results import Status

    items = plan(inputs, ".", ())
    entries: list[BuildResult] = []
    for item in items:
        if item.spec is None:
            entries.append(result(item, Status.INVALID, item.error or "invalid spec"))
        else:
            entries.append(result(item, Status.OK, "valid"))
    if as_json:
        echo_json(
            [
                {key: entry[key] for key in ("name", "source", "status", "message")}
                for entry in entries
            ]
        )
    else:
        for entry in entries:
            click.echo(problem_line(entry).removesuffix(": valid"))
    if any(entry.status is not Status.OK for entry in entries):
        raise click.exceptions.Exit(2)
