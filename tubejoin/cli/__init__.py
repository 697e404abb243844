"""The ``tubejoin`` command line: one click group, one module per subcommand.

Only click is imported here; numpy, trimesh and manifold3d are imported inside the commands, so
``tubejoin --help`` starts in the time it takes to import click.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

import click

from .._version import __version__
from .batch import batch_command
from .bridge import bridge_command
from .build import build_command
from .catalogue import catalogue_command
from .check import check_command
from .init import init_command
from .options import InterruptibleGroup
from .preview import preview_command
from .schema import schema_command
from .validate import validate_command
from .view import view_command


@click.group(cls=InterruptibleGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="tubejoin")
def main() -> None:
    """Procedural tube-joint meshes: tube ends, runs and branches in a YAML spec, joined by
    biased per-slice hermite splines, lofted into a watertight solid, checked with manifold3d and
    written as STL, glTF/GLB, 3MF, OBJ or PLY.

    Exit codes: 0 done; 1 a mesh failed its check (nothing written); 2 bad spec or usage;
    130 / 143 interrupted by SIGINT / SIGTERM; 141 output pipe closed.
    """


main.add_command(batch_command)
main.add_command(bridge_command)
main.add_command(build_command)
main.add_command(catalogue_command)
main.add_command(check_command)
main.add_command(init_command)
main.add_command(schema_command)
main.add_command(preview_command)
main.add_command(validate_command)
main.add_command(view_command)


EXIT_SECONDS = 10.0
"""How long an interrupted program may take to exit before it ends at once, with its code."""


def entry_point() -> None:
    """The ``tubejoin`` program (the console script and ``python -m tubejoin``): :data:`main`.

    Once the command ends on a signal (exit 130 or 143: its temporary files removed, its report
    written), a further SIGINT or SIGTERM is ignored while the interpreter exits. A second
    Ctrl-C typed as a batch finishes stopping would otherwise arrive after Python has put the
    default handlers back and end the process as killed by SIGINT, an exit status that
    contradicts the report it already wrote. So that an exit that hangs (a worker that does
    not end) cannot then only be killed, the process ends with its code after
    :data:`EXIT_SECONDS` whatever it waits for. (Only the program does this: :data:`main`
    called in a process, as click's test runner does, leaves that process's handlers alone.)
    """
    try:
        main(prog_name="tubejoin")
    except KeyboardInterrupt:  # between the command's handlers and click's exit
        sys.stderr.write("tubejoin: interrupted\n")
        _leaving(128 + signal.SIGINT)
        raise SystemExit(128 + signal.SIGINT) from None
    except SystemExit as leaving:
        if leaving.code in (128 + signal.SIGINT, 128 + signal.SIGTERM):
            _leaving(int(leaving.code))
        raise


def _leaving(code: int) -> None:
    """Ignore stop signals from now on, and end the process with ``code`` if it has not exited
    within :data:`EXIT_SECONDS`."""
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)

    def end() -> None:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        os._exit(code)

    watchdog = threading.Timer(EXIT_SECONDS, end)
    watchdog.daemon = True
    watchdog.start()
