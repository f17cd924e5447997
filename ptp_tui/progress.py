"""A progress bar for long commands, on a terminal only: a pipe, a file or cron sees nothing of it."""

from __future__ import annotations

import contextlib
import sys
from typing import Any, Callable, Iterator, TypeVar

T = TypeVar("T")


@contextlib.contextmanager
def progress(label: str, steps: int) -> Iterator[Callable[[T], T]]:
    """A transient bar of `steps` steps on stderr while the block runs; yields `advance(x)`, which counts a
    step and returns x. Without a terminal on stderr, `advance` only returns x."""
    if not sys.stderr.isatty():
        yield _same
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    columns = (TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(label, total=steps)

        def advance(x: T) -> T:
            bar.advance(task)
            return x

        yield advance


def _same(x: Any) -> Any:
    return x
