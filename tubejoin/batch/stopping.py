"""Stopping a running batch on request: a flag the execution loop polls, and the signal handlers
that set it.

A batch asked to stop (:class:`StopRequest`) starts no more joints and waits for the chunks that
are running; when they take longer than a grace period, or on a second request, the running
chunks are cancelled (:class:`~tubejoin.errors.Interrupted` is raised in the main thread, and
:func:`~.execute.run` aborts the workers and removes their temporary files). Every joint that was
not reported as finished is counted as ``not_run``.
"""

from __future__ import annotations

import _thread
import signal
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import FrameType

from ..errors import Interrupted

GRACE_SECONDS = 2.0
"""How long running chunks may go on after a stop request before they are cancelled."""

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""Signals that stop a batch: Ctrl-C, ``kill``, Slurm's ``scancel``, ``docker stop``,
systemd."""


class StopRequest:
    """Asks a running batch to stop: start no more joints, let running ones finish.

    Attributes
    ----------
    signum : int or None
        The signal that asked, if one did.
    """

    def __init__(self) -> None:
        self._event = threading.Event()
        self.signum: int | None = None
        self._timer: threading.Timer | None = None
        self._quiet_until = -float("inf")  # a time.monotonic() value
        self.grace = GRACE_SECONDS

    def set(self, signum: int | None = None) -> None:
        """Ask the batch to stop (``signum``: the signal that asked)."""
        if not self._event.is_set():
            self.signum = signum
        self._event.set()

    def is_set(self) -> bool:
        """Whether a stop was asked for."""
        return self._event.is_set()

    @property
    def reason(self) -> str | None:
        """``SIGINT``, ``SIGTERM``, ``stop requested`` or ``None``."""
        if not self.is_set():
            return None
        return "stop requested" if self.signum is None else signal.Signals(self.signum).name

    def settle(self) -> None:
        """The work is over: no grace period runs out any more; if the batch stopped on
        request, more requests are let go for a while (only its report is left to write)."""
        if self._timer is not None:
            self._timer.cancel()
        if self.is_set():
            self.quiet(self.grace)

    def quiet(self, seconds: float) -> None:
        """Let further stop signals go for ``seconds``: the batch is already stopping."""
        self._quiet_until = max(self._quiet_until, time.monotonic() + seconds)

    def is_quiet(self) -> bool:
        """Whether stop signals are let go now (see :meth:`quiet`)."""
        return time.monotonic() < self._quiet_until


@contextmanager
def stopping_on_signals(
    grace: float = GRACE_SECONDS, signals: Sequence[int] = STOP_SIGNALS
) -> Iterator[StopRequest]:
    """A :class:`StopRequest` set by the first of ``signals``, for the duration of the block.

    The first signal sets the request and starts a ``grace``-second timer; a second signal, or
    the timer running out before :meth:`StopRequest.settle`, raises
    :class:`~tubejoin.errors.Interrupted` in the main thread. For ``grace`` seconds after that,
    or after a stopped batch was settled (:meth:`StopRequest.settle`), further signals are let
    go: the joints are being cancelled or have stopped, and what remains (removing temporary
    files, the report: milliseconds) is what a rerun needs; a key held down or a supervisor
    that signals twice would otherwise lose the report. Past that time a signal interrupts
    again, so a clean-up that hangs can still be stopped. A signal that was ignored when the
    block was entered (``nohup``, a background job of a non-interactive shell) stays ignored.
    Outside the main thread no handler is installed (the request can still be set by hand).
    The previous handlers are restored on exit.
    """
    stop = StopRequest()
    stop.grace = grace

    def handle(signum: int, frame: FrameType | None) -> None:
        if stop.is_quiet():
            return
        if stop.is_set():
            stop.quiet(grace)
            if stop._timer is not None:
                stop._timer.cancel()  # the cancel is under way: the grace period is over
            raise Interrupted(stop.signum or signum)
        stop.set(signum)
        stop._timer = threading.Timer(grace, _thread.interrupt_main, (signum,))
        stop._timer.daemon = True
        stop._timer.start()

    previous = {}
    if threading.current_thread() is not threading.main_thread():
        signals = ()  # handlers can only be set from the main thread
    for number in signals:
        if signal.getsignal(number) is not signal.SIG_IGN:
            previous[number] = signal.signal(number, handle)
    try:
        yield stop
    finally:
        stop.settle()
        for number, handler in previous.items():
            signal.signal(number, handler)
