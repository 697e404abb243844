"""``tubejoin catalogue REPORT.json -o DIR``: the HTML catalogue of a batch, from its report."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click

from .options import debug_option, overwrite_option, reports_errors


def read_report(path: Path) -> dict:
    """A batch's JSON report.

    Raises
    ------
    SpecError
        ``<path>: [<field>: ]<why>`` (exit code 2) for a file that is missing, a folder, not
        JSON or not a batch report (a field missing or of the wrong type, saying which).
    """
    from ..errors import SpecError

    if path.is_dir():
        why = "is a folder, not a JSON report (give the file batch --report wrote)"
        raise SpecError("", why, os.fspath(path))
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SpecError("", "no such file", os.fspath(path)) from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise SpecError("", f"not a JSON report: {error}", os.fspath(path)) from None
    if not isinstance(data, dict):
        why = f"not a batch report (tubejoin batch --report): a JSON {_kind(data)}, not an object"
        raise SpecError("", why, os.fspath(path))
    if "joints" not in data:
        why = "missing: not a batch report (tubejoin batch --report)"
        raise SpecError("joints", why, os.fspath(path))
    if not isinstance(data["joints"], list):
        why = f"must be a list of joint entries, got {_kind(data['joints'])}"
        raise SpecError("joints", why, os.fspath(path))
    for index, joint in enumerate(data["joints"]):
        if not isinstance(joint, dict):
            why = f"must be a joint entry (an object), got {_kind(joint)}"
            raise SpecError(f"joints[{index}]", why, os.fspath(path))
        if "name" not in joint:
            raise SpecError(f"joints[{index}].name", "missing", os.fspath(path))
        if not isinstance(joint["name"], str):
            why = f"must be a string, got {_kind(joint['name'])}"
            raise SpecError(f"joints[{index}].name", why, os.fspath(path))
        for key in NUMBERS:
            _number_or_none(joint.get(key), f"joints[{index}].{key}", path)
        outputs = joint.get("outputs")
        if outputs is not None and not (
            isinstance(outputs, list) and all(isinstance(o, str) for o in outputs)
        ):
            raise SpecError(f"joints[{index}].outputs", "must be a list of paths", os.fspath(path))
    summary = data.get("summary")
    if summary is not None and not isinstance(summary, dict):
        raise SpecError("summary", "must be a mapping", os.fspath(path))
    for key in ("joints", "triangles", "seconds"):
        _number_or_none((summary or {}).get(key), f"summary.{key}", path)
    return data


NUMBERS = ("triangles", "volume", "genus")
"""A report entry's fields the catalogue shows as numbers."""


def _number_or_none(value: object, field: str, path: Path) -> None:
    """Refuse a report value the catalogue would show as a number but cannot."""
    from ..errors import SpecError

    if value is not None and (isinstance(value, bool) or not isinstance(value, int | float)):
        raise SpecError(field, f"must be a number, got {_kind(value)}", os.fspath(path))


def _kind(value: object) -> str:
    """The Python type name of a JSON value (``int``, ``str``, ``list``, ``dict``…), as a
    report's messages say what they got."""
    return type(value).__name__


@click.command("catalogue")
@click.argument("report_path", metavar="REPORT.json", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--outdir",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Folder for index.html and its catalogue/ of meshes; created when missing.",
)
@overwrite_option
@debug_option
@reports_errors
def catalogue_command(report_path: Path, outdir: Path, overwrite: bool, debug: bool) -> None:
    """Write OUTDIR/index.html, a page of every joint in the batch report REPORT.json, without
    building any joint again.

    The page shows each joint's preview picture (batch --preview), figures, source, failure
    and files; it filters, searches, sorts, and opens a joint in 3-D. It works offline and from
    file://. Relative paths in the report are looked up from the current folder, then from the
    report's folder. An existing OUTDIR/index.html is kept unless --overwrite (exit 2, nothing
    written).
    """
    import time

    from ..batch.catalogue import write_catalogue
    from ..errors import OutputExists
    from ..text import counted

    started = time.perf_counter()
    report = read_report(report_path)
    index = outdir / "index.html"
    if not overwrite and index.exists():
        raise OutputExists(os.fspath(index))
    meshes: list[Path] = []
    folder = report_path.parent
    write_catalogue(report, outdir, report_folder=folder, on_mesh=meshes.append)
    click.echo(
        f"{outdir / 'index.html'}: {counted(len(report['joints']), 'joint')}, "
        f"{counted(len(meshes), 'mesh', 'meshes')} to view in 3-D, "
        f"{time.perf_counter() - started:.2f} s"
    )
