"""Exceptions raised by tubejoin, each carrying the CLI exit code it maps to.

=====================  =========  ==================================================
exception              exit code  meaning
=====================  =========  ==================================================
:class:`SpecError`     2          the spec is malformed or describes impossible input
:class:`OutputExists`  2          the output exists and overwriting was not asked for
:class:`OutputError`   2          the output's folder does not exist
:class:`CheckTooLarge` 2         building and checking would not fit in memory
:class:`MeshError`     2          an input mesh cannot be used as asked (e.g. bridged)
:class:`CheckFailed`   1          the mesh was built but failed a check; not written
:class:`Interrupted`   128 + N    signal N (SIGINT 130, SIGTERM 143) stopped the work
=====================  =========  ==================================================
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .checks import CheckReport


OPTION_SPELLINGS = (
    ("overwrite=True", "--overwrite"),
    ("max_vertices=", "--max-vertices"),
)
"""How a library message's advice (``use overwrite=True``) reads on the command line
(``use --overwrite``)."""


def for_command_line(message: str) -> str:
    """``message`` with the library's parameter names turned into the command line's options."""
    for parameter, option in OPTION_SPELLINGS:
        message = message.replace(parameter, option)
    return message


class TubejoinError(Exception):
    """Base class of every error tubejoin raises on purpose."""

    exit_code: int = 1


class SpecError(TubejoinError, ValueError):
    """A spec value is wrong.

    Parameters
    ----------
    field : str
        Dotted path of the offending field, e.g. ``"end.radius"``; ``""`` for the whole file.
    message : str
        What is wrong, including the value found, e.g. ``"must be > 0, got -1"``.
    source : str, optional
        The file the spec came from, when there is one.
    """

    exit_code = 2

    def __init__(self, field: str, message: str, source: str | None = None) -> None:
        self.field = field
        self.message = message
        self.source = source
        super().__init__(self._text())

    def _text(self) -> str:
        parts = [p for p in (self.source, self.field) if p]
        return ": ".join([*parts, self.message])

    def with_source(self, source: str) -> SpecError:
        """Return the same error, attributed to ``source``.

        Parameters
        ----------
        source : str
            Where the spec came from: a file name, ``<stdin>``, ``file.yaml#2``.

        Returns
        -------
        SpecError
        """
        return SpecError(self.field, self.message, source)


class OutputError(TubejoinError):
    """An output cannot be written where it was asked for (a usage error)."""

    exit_code = 2


class OutputExists(OutputError, FileExistsError):
    """The output file exists and ``overwrite`` was not given."""

    def __init__(self, path: str) -> None:
        self.path = path
        super().__init__(f"{path}: exists (use overwrite=True to replace it)")


class CheckTooLarge(SpecError):
    """Building and checking the mesh would need more memory than is available.

    Raised before anything is allocated, with the estimate in the message; exit code 2 (a usage
    error, like the vertex cap): the mesh is not known to be bad.
    """

    def __init__(self, message: str, source: str | None = None) -> None:
        super().__init__("", message, source)


class MeshError(TubejoinError, ValueError):
    """An input mesh cannot be used as asked: its topology, or loops that cannot be bridged.

    Exit code 2, like a bad spec: the input, not tubejoin, has to change.
    """

    exit_code = 2


class CheckFailed(TubejoinError):
    """A built mesh failed its check; :attr:`report` says which check."""

    exit_code = 1

    def __init__(self, report: CheckReport, name: str | None = None) -> None:
        self.report = report
        prefix = f"{name}: " if name else ""
        super().__init__(f"{prefix}mesh check failed: {'; '.join(report.failures)}")


class Interrupted(KeyboardInterrupt):
    """Signal ``signum`` (SIGINT, SIGTERM) stopped the work; raised in the main thread so that
    every ``finally`` runs and no temporary file is left behind.

    A :class:`KeyboardInterrupt`, so code that handles Ctrl-C handles it too.
    :func:`tubejoin.batch.run` raises it with :attr:`partial` set to ``(results, summary)`` of
    the joints that finished.
    """

    def __init__(self, signum: int, partial: Any = None) -> None:
        import signal

        self.signum = signum
        self.partial = partial
        self.exit_code = 128 + signum
        super().__init__(signal.Signals(signum).name)
