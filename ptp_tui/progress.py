"""A progress bar for long commands, on a terminal only: a pipe, a file or cron sees nothing of it."""

from __future__ import annotations

import contextlib
import sys
import threading
from typing import Any, Callable, Iterator, TypeVar

T = TypeVar("T")
DELAY = 1.0  # s: a command done sooner shows no bar at all
_live: list[Any] = []  # the bar of the running command, so that an error line can take it off first


def clear() -> None:
    """Take the bar off the screen: an error line printed next must stand on its own line, uncoloured by it."""
    while _live:
        _live.pop().stop()


@contextlib.contextmanager
def progress(label: str, steps: int) -> Iterator[Callable[[T], T]]:
    """A transient bar of `steps` steps on stderr, shown once the block has run for DELAY seconds; yields
    `advance(x)`, which counts a step and returns x. Without a terminal on stderr, `advance` only returns x."""
    if not sys.stderr.isatty():
        yield _same
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn())
    bar = Progress(*columns, console=Console(stderr=True), transient=True)
    task = bar.add_task(label, total=steps)
    show = threading.Timer(DELAY, bar.start)
    show.daemon = True
    _live.append(bar)
    show.start()

    def advance(x: T) -> T:
        bar.advance(task)
        return x

    try:
        yield advance
    finally:
        show.cancel()
        show.join()
        clear()


def _same(x: Any) -> Any:
    return x
