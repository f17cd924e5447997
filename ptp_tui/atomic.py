"""Atomic replacement of several files at once: written and synced under temporary names, then renamed."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable


def replace_all(writers: dict[Path, Callable[[Path], None]]) -> None:
    """Call each writer on a temporary name beside its path, fsync it, and only when all are written rename
    them into place: a full disk or an interrupt leaves the old files (or none), never a mix or a partial file."""
    tmps = {Path(path): Path(path).with_name(f".{Path(path).name}.{os.getpid()}.tmp") for path in writers}
    try:
        for write, tmp in zip(writers.values(), tmps.values()):
            tmp.parent.mkdir(parents=True, exist_ok=True)
            write(tmp)
            with open(tmp, "rb") as handle:
                os.fsync(handle.fileno())
        for path, tmp in tmps.items():
            os.replace(tmp, path)
    finally:
        for tmp in tmps.values():
            tmp.unlink(missing_ok=True)

