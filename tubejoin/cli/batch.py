"""``tubejoin batch INPUT... -o OUTDIR``: many joints across processes, with resume and shards."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from .options import (
    TubejoinClickError,
    debug_option,
    echo_json,
    gltf_frame_option,
    json_option,
    max_vertices_option,
    min_wall_option,
    no_self_check_option,
    overwrite_option,
    reports_errors,
    strict_option,
    volume_band_option,
)

if TYPE_CHECKING:
    from ..results import BuildResult


class ShardType(click.ParamType):
    """``I/N``: shard ``I`` (1-based) of ``N``."""

    name = "I/N"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        if isinstance(value, tuple):
            return value
        from ..batch import parse_shard

        try:
            return parse_shard(str(value))
        except ValueError as error:
            self.fail(str(error), param, ctx)


def _formats(ctx: click.Context, param: click.Parameter, value: str) -> tuple[str, ...]:
    from ..batch import PREVIEW_FORMAT
    from ..exchange import EXPORTERS

    formats = tuple(dict.fromkeys(f.strip().lower() for f in value.split(",") if f.strip()))
    unknown = [f for f in formats if f not in EXPORTERS]
    if unknown or not formats:
        hint = " (pictures come from --preview)" if PREVIEW_FORMAT in unknown else ""
        raise TubejoinClickError(  # one line, as build's --format says it
            f"--format: unknown format {', '.join(map(repr, unknown)) or '(none)'}{hint}; "
            f"expected a comma-separated list of: {', '.join(EXPORTERS)}",
            2,
        )
    return formats


@click.command("batch")
@click.argument("inputs", metavar="INPUT...", nargs=-1, required=True, type=click.Path())
@click.option(
    "-o",
    "--outdir",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Folder for the outputs <name>.<format>; created when missing.",
)
@click.option(
    "-j",
    "--jobs",
    type=click.IntRange(min=1),
    help="Worker processes. Default: the number of CPUs.",
)
@click.option(
    "--format",
    "formats",
    default="stl",
    show_default=True,
    callback=_formats,
    help="Comma-separated output formats, e.g. stl,glb.",
)
@click.option(
    "--report",
    "report_path",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write a JSON report of every joint to this file (replaced on each run).",
)
@click.option(
    "--fail-fast", is_flag=True, help="Start no more joints after the first one that fails."
)
@click.option(
    "--shard",
    type=ShardType(),
    default="1/1",
    show_default=True,
    help="Process only shard I of N (1-based); the N shards cover every joint exactly once.",
)
@click.option(
    "--scheduler",
    metavar="ADDRESS",
    help="Build on a Dask cluster: a scheduler's address (tcp://host:8786), or 'local' for a "
    "cluster on this machine (-j workers). OUTDIR must be a folder every worker sees at the same "
    "path. Needs pip install 'tubejoin[dask]'.",
)
@click.option(
    "--preview",
    is_flag=True,
    help="Also write <name>.png beside each joint's outputs: a shaded picture (needs matplotlib).",
)
@click.option(
    "--catalogue",
    is_flag=True,
    help="Also write OUTDIR/index.html: a page of every joint (with --preview, their pictures) "
    "that filters, sorts and opens each joint in 3-D, offline (see tubejoin catalogue).",
)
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
def batch_command(
    inputs: tuple[str, ...],
    outdir: Path,
    jobs: int | None,
    formats: tuple[str, ...],
    report_path: Path | None,
    fail_fast: bool,
    shard: tuple[int, int],
    scheduler: str | None,
    preview: bool,
    catalogue: bool,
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
    """Build every joint in INPUT... into OUTDIR, in parallel.

    INPUT is a spec file, a multi-document YAML file (joints separated by ---), a fittings file
    (defaults: deep-merged under each of its joints:) or a folder searched recursively for
    *.yaml and *.yml. Names must be unique across the batch.

    Outputs that exist are skipped unless --overwrite, so rerunning an interrupted batch builds
    only what is missing. One bad joint never stops the others (unless --fail-fast); each
    problem is printed on stderr and the summary line on stdout (--json prints the report
    instead).

    With --scheduler the joints are built on the workers of a Dask cluster, in chunks; the
    report, statuses and files are those of a local run (paths in the report are absolute).

    Exit codes: 0 every joint built or skipped; 1 a joint was invalid, failed its check or hit
    an error; 2 usage (bad option, duplicate names, no specs found, a cluster that cannot run
    the batch).
    """
    from ..batch import PREVIEW_FORMAT, BuildOptions, default_jobs, plan, run
    from ..batch.stopping import stopping_on_signals
    from ..errors import Interrupted

    if preview:
        from ..preview import require_matplotlib

        require_matplotlib()
        formats = (*formats, PREVIEW_FORMAT)

    report_folder = None if report_path is None else report_path.parent.resolve()
    if report_folder not in (None, outdir.resolve()) and not report_folder.is_dir():
        raise click.BadParameter(
            f"folder {report_path.parent} does not exist", param_hint="--report"
        )
    cluster: dict[str, Any] = {}  # the report's scheduler and, once opened, its jobs
    if scheduler is not None:
        from ..batch.cluster import LOCAL, require_distributed

        require_distributed()
        if jobs is not None and scheduler != LOCAL:
            message = f"sets the workers of --scheduler {LOCAL} only"
            raise click.BadParameter(message, param_hint="-j")
        outdir = outdir.absolute()  # workers run in other folders
        cluster = {"scheduler": scheduler}
    pool_jobs = (jobs or default_jobs()) if scheduler is None else 1
    with stopping_on_signals() as stop, _local_pool(pool_jobs) as started:
        items = plan(inputs, outdir, formats, shard=shard)
        outdir.mkdir(parents=True, exist_ok=True)
        # one joint is built in this process, as run() does with fewer tasks than jobs
        workers = (started if len(items) > 1 else None) or (
            None if scheduler is None else _cluster_opener(scheduler, outdir, jobs, cluster)
        )
        jobs = jobs or default_jobs()

        progress: Any = contextlib.nullcontext()
        if sys.stderr.isatty() and items:
            progress = click.progressbar(length=len(items), label="batch", file=sys.stderr)
        with progress as bar:
            try:
                results, summary = run(
                    items,
                    jobs=jobs,
                    overwrite=overwrite,
                    fail_fast=fail_fast,
                    options=BuildOptions(
                        max_vertices=max_vertices,
                        self_check=not no_self_check,
                        volume_band=volume_band,
                        gltf_frame=gltf_frame,
                        min_wall=min_wall,
                        strict=strict,
                    ),
                    on_result=None if bar is None else lambda _: bar.update(1),
                    workers=workers,
                    stop=stop,
                )
            except Interrupted as error:
                if error.partial is None:
                    raise
                results, summary = error.partial
                stop.set(error.signum)
        stop.settle()
        extra = {
            "shard": f"{shard[0]}/{shard[1]}",
            "jobs": jobs,
            **cluster,
            "formats": list(formats),
            "outdir": str(outdir),
        }
        data = _finish(results, summary, extra, report_path, as_json)
        if catalogue and stop.signum is None:  # an interrupted batch keeps the last good page
            from ..batch.catalogue import write_catalogue

            write_catalogue(data, outdir)
            click.echo(f"catalogue: {outdir / 'index.html'}", err=True)
    if stop.signum is not None:
        raise Interrupted(stop.signum)
    if not summary.passed:
        click.get_current_context().exit(1)


def _finish(
    results: list[BuildResult],
    summary: Any,
    extra: dict[str, Any],
    report_path: Path | None,
    as_json: bool,
) -> dict[str, Any]:
    """Print each problem on stderr, write the report (``extra`` in its summary), print the
    summary line (or the report with ``--json``); return the report."""
    import json
    from dataclasses import replace

    from ..batch import report
    from ..batch.report import problem_line, warning_lines
    from ..errors import for_command_line
    from ..exchange import write_atomic

    results = [replace(entry, message=for_command_line(entry.message)) for entry in results]
    for entry in results:
        if entry.status.is_problem:
            click.echo(problem_line(entry), err=True)
        for line in warning_lines(entry):
            click.echo(line, err=True)
    data = report(results, summary, **extra)
    if report_path is not None:
        text = json.dumps(data, indent=2) + "\n"
        write_atomic(report_path, text.encode("utf-8"), overwrite=True)
    if as_json:
        echo_json(data)
    else:
        click.echo(summary.line())
    return data


def _local_pool(jobs: int) -> contextlib.AbstractContextManager[Any]:
    """The ``jobs`` worker processes of a local batch, spawned before it is planned so that
    they import while the specs are read (:func:`~tubejoin.batch.process_pool` ``start=True``);
    ``None`` for one job (built in this process; a cluster's batch passes 1)."""
    if jobs <= 1:
        return contextlib.nullcontext()
    from ..batch import process_pool

    return process_pool(jobs, start=True)


def _cluster_opener(
    scheduler: str, outdir: Path, jobs: int | None, cluster: dict[str, Any]
) -> Callable[[int], contextlib.AbstractContextManager[Any]]:
    """Opens the Dask workers when the batch has something to build, and records in
    ``cluster`` how many worker threads it has (the report's ``jobs``)."""

    @contextlib.contextmanager
    def opened(count: int) -> Iterator[Any]:
        from ..batch.cluster import dask_workers

        with dask_workers(scheduler, outdir, jobs=jobs) as workers:
            cluster["jobs"] = workers.parallel
            yield workers

    return opened
