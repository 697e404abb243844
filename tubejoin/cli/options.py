"""Options shared by several commands, spelled the same way everywhere, and error mapping."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import click

from ..limits import MAX_VERTICES

F = TypeVar("F", bound=Callable[..., Any])

overwrite_option = click.option(
    "--overwrite", is_flag=True, help="Replace outputs that already exist (default: refuse)."
)
json_option = click.option(
    "--json", "as_json", is_flag=True, help="Print a JSON object instead of the summary line."
)
debug_option = click.option(
    "--debug", is_flag=True, help="Show a traceback for errors (for bug reports)."
)
max_vertices_option = click.option(
    "--max-vertices",
    type=click.IntRange(min=1),
    default=MAX_VERTICES,
    show_default=True,
    help="Refuse joints with more vertices than this, before allocating them.",
)

no_self_check_option = click.option(
    "--no-self-check",
    "no_self_check",
    is_flag=True,
    help="Skip the self-intersection test (faster on huge meshes). Unsafe: a joint that passes "
    "through itself is then written.",
)


GLTF_FRAME_CHOICES = ("metres", "raw")
"""The values of ``--gltf-frame`` (:data:`tubejoin.exchange.GLTF_FRAMES`, spelled out here so
that ``--help`` needs no numpy)."""

gltf_frame_option = click.option(
    "--gltf-frame",
    type=click.Choice(GLTF_FRAME_CHOICES),
    default="metres",
    show_default=True,
    help="glTF/GLB placement: 'metres' adds a root node that scales the spec's units to metres "
    "and turns +Z up into glTF's +Y up (the mesh data stays in spec units); 'raw' writes the "
    "numbers as given.",
)


class LoopsType(click.ParamType):
    """Comma-separated loop indices, ``I,J`` or ``I,J,K,L``."""

    name = "I,J"

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[int, ...]:
        if isinstance(value, tuple):
            return value
        parts = [part.strip() for part in str(value).split(",")]
        if all(part.isdigit() for part in parts) and len(parts) in (2, 4):
            return tuple(int(part) for part in parts)
        self.fail(f"{value!r} is not two or four loop indices such as 0,1", param, ctx)


loops_option = click.option(
    "--loops",
    "loop_indices",
    type=LoopsType(),
    help="The loops to join, as `tubejoin bridge --list` numbers them: I,J, or I,J,K,L for two "
    "pairs (outer to outer, bore to bore). Default: the mesh's only two loops, or its two annuli.",
)


class TubejoinClickError(click.ClickException):
    """A library error shown as one line, with the library's exit code."""

    def __init__(self, message: str, exit_code: int) -> None:
        super().__init__(message)
        self.exit_code = exit_code

    def show(self, file: Any = None) -> None:
        click.echo(f"tubejoin: error: {self.format_message()}", err=True, file=file)


def reports_errors(command: F) -> F:
    """Turn :class:`~tubejoin.errors.TubejoinError` into a one-line message and its exit code.

    Unexpected exceptions become exit code 1 with a one-line message, unless ``--debug`` was
    given, which shows the traceback.
    """

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from ..errors import TubejoinError

        debug = kwargs.get("debug", False)
        try:
            return command(*args, **kwargs)
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise
        except TubejoinError as error:
            if debug:
                raise
            raise TubejoinClickError(str(error), error.exit_code) from None
        except KeyboardInterrupt:
            raise click.Abort() from None
        except Exception as error:
            if debug:
                raise
            message = f"unexpected {type(error).__name__}: {error} (run with --debug for details)"
            raise TubejoinClickError(message, 1) from None

    return wrapper  # type: ignore[return-value]


def echo_json(data: Any, *, err: bool = False) -> None:
    """Print ``data`` as indented JSON on standard output (standard error with ``err``)."""
    import json

    stream = sys.stderr if err else sys.stdout
    json.dump(data, stream, indent=2, sort_keys=False)
    stream.write("\n")


def finish_build(
    result: dict[str, Any],
    report: Any,
    started: float,
    *,
    as_json: bool,
    write: Callable[[], Any],
    summary: Callable[[dict[str, Any]], str],
    name: str,
    err: bool = False,
) -> None:
    """Write a checked mesh and report it, or report its failure and raise.

    A mesh that failed its check is not written: with ``as_json`` its result is printed with
    ``output: null``, then :class:`~tubejoin.errors.CheckFailed` names ``name`` and the
    failures (exit 1). Otherwise ``write()`` runs and the result is printed, as JSON or as the
    ``summary`` line; ``seconds`` is filled in from ``started`` (a ``perf_counter`` value).
    With ``err`` the result goes to standard error (when the mesh itself went to standard
    output).
    """
    import time

    from ..errors import CheckFailed

    if not report.passed:
        if as_json:
            result["output"] = None
            result["seconds"] = time.perf_counter() - started
            echo_json(result, err=err)
        raise CheckFailed(report, name)
    write()
    result["seconds"] = time.perf_counter() - started
    if as_json:
        echo_json(result, err=err)
    else:
        click.echo(summary(result), err=err)
