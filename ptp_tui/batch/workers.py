"""Worker processes and signals: workers ignore the stop signals the batch answers, die with it, and never
write once it is gone; SIGTERM and SIGHUP stop the batch as Ctrl-C does."""

from __future__ import annotations

import ctypes
import os
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from ptp_tui.atomic import signals_held

_parent: list[int] = []  # in a worker: the pid of the batch that holds the lock
_stop: list[Any] = []  # in a worker: the event the batch sets when it is stopped (Ctrl-C, SIGTERM, SIGHUP)
PR_SET_PDEATHSIG = 1  # linux/prctl.h


def worker_init(parent: int, stop: Any) -> None:
    """In each worker: ignore the signals the batch answers, be killed when the parent dies (Linux prctl death
    signal), then check the parent is still the one that started it (it may have died before that was set)."""
    _parent.append(parent)
    _stop.append(stop)
    ignore_stop_signals()  # the batch stops its workers through `stop`; a signal here would cut an import or a write
    die_with_parent()
    holds_lock()
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def ignore_stop_signals() -> None:
    """Ignore Ctrl-C, SIGTERM and SIGHUP in a worker (they may arrive blocked): the batch answers them."""
    for signum in STOP_SIGNALS:
        signal.signal(signum, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


@contextmanager
def stop_signals_ignored() -> Iterator[None]:
    """Ctrl-C, SIGTERM and SIGHUP ignored while worker processes are started: they inherit that from the start."""
    with signals_held():
        previous = {s: signal.signal(s, signal.SIG_IGN) for s in STOP_SIGNALS}
        try:
            yield
        finally:
            for s, handler in previous.items():
                signal.signal(s, handler)


def die_with_parent() -> None:
    """Ask the kernel to SIGKILL this process when its parent dies (Linux prctl; elsewhere nothing)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # not Linux: the parent check before every write still holds
        pass


def holds_lock() -> None:
    """Called before an input's files are renamed into place: a worker whose parent (the lock holder) is gone
    exits at once, so no file is written by a process that does not hold the lock."""
    if _parent and os.getppid() != _parent[0]:
        os._exit(1)


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP: the batch stops as on Ctrl-C (whole files only), and the command exits 128 + signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum
        self.exit_code = 128 + signum


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """While a batch runs, SIGTERM and SIGHUP raise Stopped in it (as Ctrl-C raises KeyboardInterrupt)."""

    def stop(signum: int, frame: Any) -> None:
        raise Stopped(signum)

    previous = {s: signal.signal(s, stop) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
