"""``tubejoin schema``: print the spec's JSON Schema."""

from __future__ import annotations

import click

from .options import echo_json, reports_errors


@click.command("schema")
@reports_errors
def schema_command() -> None:
    """Print the JSON Schema of a joint spec, for editors and validators.

    Save it (tubejoin schema > tubejoin.schema.json) and point a YAML language server at it
    with "# yaml-language-server: $schema=tubejoin.schema.json" in a spec.
    """
    from ..spec.schema import spec_schema

    echo_json(spec_schema())
