"""Options shared by several commands, spelled the same way everywhere, and error mapping."""

from __future__ import annotations

import contextlib
import functools
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any, TypeVar

import click

from ..limits import MAX_VERTICES

if TYPE_CHECKING:
    from ..errors import MeshError
    from ..results import BuildResult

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


def no_self_check_flag(
    help_text: str = "Skip the self-intersection test (faster on huge meshes). Unsafe: a joint "
    "that passes through itself is then written.",
) -> Callable[[F], F]:
    """``--no-self-check``, with the help of the command that has it."""
    return click.option("--no-self-check", "no_self_check", is_flag=True, help=help_text)


no_self_check_option = no_self_check_flag()


GLTF_FRAME_CHOICES = ("metres", "raw")
"""The values of ``--gltf-frame`` (:data:`tubejoin.exchange.GLTF_FRAMES`, spelled out here so
that ``--help`` needs no numpy)."""


def gltf_frame_flag(
    default: str | None = "metres",
    help_text: str = "glTF/GLB placement: 'metres' adds a root node that scales the spec's units "
    "to metres and turns +Z up into glTF's +Y up (the mesh data stays in spec units); 'raw' "
    "writes the numbers as given.",
) -> Callable[[F], F]:
    """``--gltf-frame``, with the default and help of the command that has it."""
    return click.option(
        "--gltf-frame",
        type=click.Choice(GLTF_FRAME_CHOICES),
        default=default,
        show_default=default is not None,
        help=help_text,
    )


gltf_frame_option = gltf_frame_flag()

SPEC_UNITS = ("mm", "cm", "m", "in")
"""The units a spec may have (:data:`tubejoin.spec.UNITS`, spelled out here so that ``--help``
needs no numpy): the units tubejoin writes."""


def units_flag(choices: tuple[str, ...], help_text: str) -> Callable[[F], F]:
    """``--units``: the unit of a mesh file's coordinates, with the choices and help of the
    command that has it."""
    return click.option("--units", type=click.Choice(choices), help=help_text)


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


def _volume_band(ctx: click.Context, param: click.Parameter, value: str | None) -> Any:
    if value is None:
        return None
    if value.strip().lower() == "off":
        return "off"
    from ..errors import SpecError
    from ..spec.fields import band

    try:
        low, high = (float(part) for part in value.split(","))
        return band((low, high), "--volume-band")
    except (ValueError, SpecError) as error:
        detail = error.message if isinstance(error, SpecError) else "expected LOW,HIGH or off"
        raise click.BadParameter(f"{value!r}: {detail}") from None


volume_band_option = click.option(
    "--volume-band",
    metavar="LOW,HIGH|off",
    callback=_volume_band,
    help="Accept a volume between LOW and HIGH times its centreline estimate (default: the "
    "spec's volume_band, else 0.5,1.5); off skips that check, for a joint pinched on purpose.",
)

min_wall_option = click.option(
    "--min-wall",
    "min_wall",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    metavar="LENGTH",
    help="Thinnest printable wall in spec units; a thinner wall is a warning (an error with "
    "--strict). Reports printability (thinnest wall, steepest overhang standing on the start "
    "face), as does a spec with a fit or a min_wall. Default: the spec's min_wall, else 0.8 mm.",
)

strict_option = click.option(
    "--strict",
    is_flag=True,
    help="A wall thinner than --min-wall (or the spec's min_wall) is an error: the joint fails "
    "and is not written.",
)


joint_option = click.option(
    "--joint",
    "joint_name",
    metavar="NAME",
    help="The joint to use from a file of several (a fittings or multi-document file).",
)


def load_joint_spec(source: str | os.PathLike[str], joint_name: str | None) -> Any:
    """The spec of ``source``, or with ``joint_name`` that joint of a file holding several
    (fittings defaults merged as ``batch`` merges them).

    Raises
    ------
    SpecError
        For a bad spec, or a name the file does not hold (the names it holds are listed).
    """
    from ..spec import load_spec

    if joint_name is None or os.fspath(source) == "-":
        return load_spec(source)
    from ..batch import file_items
    from ..errors import SpecError

    items = file_items(source, ".", ())
    for item in items:
        if item.name == joint_name:
            if item.spec is None:
                raise SpecError("", item.error or "invalid spec", item.where)
            return item.spec
    names = ", ".join(item.name for item in items)
    raise SpecError(
        "", f"holds no joint named {joint_name!r}; it holds: {names}", os.fspath(source)
    )


def unusable_mesh(source: str | os.PathLike[str], why: Exception | str) -> MeshError:
    """The command line's error for an input mesh file that cannot be read
    (:class:`~tubejoin.exchange.load.MeshLoadError`) or used as asked
    (:class:`~tubejoin.errors.MeshError`): ``<source>: <why>``, exit code 2, as for a bad spec
    (the input has to change).

    ``preview`` and ``bridge`` raise it; ``check`` raises it for a file that does not exist,
    before checking any, and reports a file that exists but cannot be read on its own line,
    ``<source>: FAILED: <why>``, going on with the others.
    """
    from ..errors import MeshError

    return MeshError(f"{os.fspath(source)}: {why}")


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
    given, which shows the traceback. Ctrl-C (SIGINT) and SIGTERM stop the command cleanly (no
    temporary file left) with ``tubejoin: interrupted`` and exit code 130, or ``tubejoin:
    terminated`` and 143. A reader that closes the pipe early (``tubejoin … | head``) ends the
    command quietly with exit code 141, as for the tools killed by SIGPIPE.
    """

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from ..errors import TubejoinError, for_command_line

        debug = kwargs.get("debug", False)
        try:
            with _raising_on_sigterm():
                return command(*args, **kwargs)
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise
        except TubejoinError as error:
            if debug:
                raise
            message = for_command_line(str(error))
            raise TubejoinClickError(message, error.exit_code) from None
        except KeyboardInterrupt as error:
            raise interrupted(error) from None
        except BrokenPipeError:
            _silence_stdout()
            raise click.exceptions.Exit(128 + signal.SIGPIPE) from None
        except Exception as error:
            if debug:
                raise
            message = f"unexpected {type(error).__name__}: {error} (run with --debug for details)"
            raise TubejoinClickError(message, 1) from None

    return wrapper  # type: ignore[return-value]


def interrupted(error: KeyboardInterrupt) -> click.exceptions.Exit:
    """Say ``tubejoin: interrupted`` (SIGINT, Ctrl-C) or ``tubejoin: terminated`` (SIGTERM) on
    stderr; the exit to raise, with code 128 + the signal's number."""
    signum = getattr(error, "signum", signal.SIGINT)
    word = "terminated" if signum == signal.SIGTERM else "interrupted"
    click.echo(f"tubejoin: {word}", err=True)
    return click.exceptions.Exit(128 + signum)


class InterruptibleGroup(click.Group):
    """A click group that ends on Ctrl-C with :func:`interrupted` (exit 130) rather than
    click's ``Aborted!`` (exit 1), also while the arguments are parsed."""

    def make_context(self, *args: Any, **kwargs: Any) -> click.Context:
        try:
            return super().make_context(*args, **kwargs)
        except KeyboardInterrupt as error:
            raise interrupted(error) from None

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt as error:
            raise interrupted(error) from None


@contextlib.contextmanager
def _raising_on_sigterm() -> Iterator[None]:
    """SIGTERM raises :class:`~tubejoin.errors.Interrupted` in the main thread (instead of ending
    the process on the spot), so that writes in progress remove their temporary files."""

    def handle(signum: int, frame: Any) -> None:
        from ..errors import Interrupted

        raise Interrupted(signum)

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.getsignal(signal.SIGTERM)
    if previous is signal.SIG_IGN:
        yield
        return
    signal.signal(signal.SIGTERM, handle)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _silence_stdout() -> None:
    """Point standard output at ``/dev/null``, so that flushing it at exit (after its reader
    closed the pipe) raises no second BrokenPipeError."""
    with contextlib.suppress(OSError, ValueError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def echo_json(data: Any, *, err: bool = False) -> None:
    """Print ``data`` as indented JSON on standard output (standard error with ``err``)."""
    import json

    click.echo(json.dumps(data, indent=2, sort_keys=False), err=err)


def finish_build(
    result: BuildResult,
    report: Any,
    started: float,
    *,
    as_json: bool,
    write: Callable[[], Any],
    summary: Callable[[BuildResult], str],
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
            result.output = None
            result.seconds = time.perf_counter() - started
            echo_json(result.to_dict(), err=err)
        raise CheckFailed(report, name)
    write()
    result.seconds = time.perf_counter() - started
    if as_json:
        echo_json(result.to_dict(), err=err)
    else:
        click.echo(summary(result), err=err)
