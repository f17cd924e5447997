"""Work that may take seconds (planning, verification) done in a forked child, so that no key waits for it.

A thread would share the interpreter lock with the screen: a pure-Python planner in one
makes every key wait seconds. A child forked for each job starts with everything already
loaded, computes, sends its pickled result through a pipe and exits; cancelling the
awaiting task (a newer request, the app quitting) kills it, so no child outlives the app.
"""

from __future__ import annotations

import asyncio
import os
import pickle
import signal
from typing import Callable, TypeVar

from ptp_tui.errors import PtpError

T = TypeVar("T")
CHUNK = 1 << 16


async def offload(job: Callable[[], T]) -> T:
    """`job()` computed in a forked child; a PtpError (or any failure) there is a PtpError here."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: compute, answer, and leave without running any of the app's exit handlers
        os.close(read)
        _answer(job, write)
    os.close(write)
    try:
        data = await _read_all(read)
    except BaseException:
        os.kill(pid, signal.SIGKILL)
        raise
    finally:
        os.close(read)
        os.waitpid(pid, 0)
    if not data:
        raise PtpError("the planning process ended without an answer")
    ok, value = pickle.loads(data)
    if not ok:
        raise PtpError(value)
    return value


def _answer(job: Callable[[], object], write: int) -> None:
    """In the child: write (True, result) or (False, message), then exit at once."""
    try:
        try:
            payload = (True, job())
        except PtpError as exc:
            payload = (False, str(exc))
        except Exception as exc:  # a bug: one line on screen, as the CLI reports it
            payload = (False, f"internal error ({type(exc).__name__}: {exc})")
        data = pickle.dumps(payload)
        with os.fdopen(write, "wb") as pipe:
            pipe.write(data)
    finally:
        os._exit(0)


async def _read_all(fd: int) -> bytes:
    """Everything written to pipe `fd` until its end, read as it becomes ready (the event loop keeps running)."""
    loop = asyncio.get_running_loop()
    chunks: list[bytes] = []
    done: asyncio.Future[None] = loop.create_future()

    def ready() -> None:
        chunk = os.read(fd, CHUNK)
        if chunk:
            chunks.append(chunk)
        elif not done.done():
            done.set_result(None)

    loop.add_reader(fd, ready)
    try:
        await done
    finally:
        loop.remove_reader(fd)
    return b"".join(chunks)
