"""Atomic replacement of several files at once: written and synced under temporary names, then renamed
together with signals held, so a full disk, a kill or an interrupt leaves the old files, never a mix."""

from __future__ import annotations

import os
import re
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ptp_tui.errors import WriteError


def replace_all(
    writers: dict[Path, Callable[[Path], None]],
    before_rename: Callable[[], None] = lambda: None,
    errors: tuple[type[BaseException], ...] = (OSError,),
) -> None:
    """Call each writer on a temporary name beside its path, fsync it, run `before_rename` (a worker checks there
    that it may still write), then rename all into place. Any of `errors` becomes a WriteError naming the file."""
    tmps = {Path(path): Path(path).with_name(f".{Path(path).name}.{os.getpid()}.tmp") for path in writers}
    path, tmp = next(iter(tmps), Path(".")), None
    try:
        for (path, write), tmp in zip(writers.items(), tmps.values()):
            tmp.parent.mkdir(parents=True, exist_ok=True)
            write(tmp)
            with open(tmp, "rb") as handle:
                os.fsync(handle.fileno())
        before_rename()
        with signals_held():
            for path, tmp in tmps.items():
                os.replace(tmp, path)
    except errors as exc:
        raise WriteError(f"cannot write results: {path}: {write_reason(exc, tmp)}") from None
    finally:
        for tmp in tmps.values():
            tmp.unlink(missing_ok=True)


@contextmanager
def signals_held() -> Iterator[None]:
    """Ctrl-C, SIGTERM and SIGHUP wait while files are renamed into place: an input's parts appear together."""
    held = {signal.SIGINT, signal.SIGTERM, signal.SIGHUP}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def write_reason(exc: BaseException, tmp: Path | None = None) -> str:
    """What went wrong in a write, as the system says it ("No space left on device"), whichever library failed.
    A library error that hides the system's reason is asked again by a write to the doomed `tmp`."""
    if isinstance(exc, OSError):
        return exc.strerror or str(exc)
    code = re.search(r"os error (\d+)|\[Errno (\d+)\]", str(exc))
    if code:
        return os.strerror(int(code.group(1) or code.group(2)))
    try:
        if tmp is not None:
            with open(tmp, "ab") as handle:
                handle.write(b"\0" * 65536)
                handle.flush()
                os.fsync(handle.fileno())
    except OSError as probe:
        return probe.strerror or str(probe)
    return str(exc).splitlines()[0]
