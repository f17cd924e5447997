"""Python's cycle collector run while the user pauses, not inside a key's answer.

Textual leaves cyclic garbage behind every redraw; a full collection of the app's heap (every
widget, run and cached line: some 100,000 objects) took 50 to 110 ms and landed on whichever key
came next. Here what exists is frozen (`gc.freeze`: left out of every collection) once a second
while keys come, so the collections Python starts walk only what the last second made; a pause
collects everything once and freezes what survives.
"""

from __future__ import annotations

import gc
import time

QUIET = 1.0  # s: a pause this long, after anything happened, collects
BUSY = 0.05  # share of QUIET in CPU time: above it the app is still drawing (a slow answer is no pause)


class IdleCollector:
    """`touch` on each key; `tick` (every QUIET seconds) freezes the heap while keys come or the app works, and
    collects it once a pause of QUIET seconds, with neither, follows some."""

    def __init__(self) -> None:
        self.last = time.monotonic()  # of the last key
        self.cpu = time.process_time()  # at the last tick
        self.dirty = True  # activity since the last collection

    def touch(self) -> None:
        self.last, self.dirty = time.monotonic(), True

    def tick(self) -> None:
        if time.monotonic() - self.last < QUIET or time.process_time() - self.cpu > BUSY * QUIET:
            self.dirty = True
            gc.freeze()  # collected at the next pause
        elif self.dirty:
            self.dirty = False
            gc.unfreeze()  # what was frozen meanwhile may be garbage now
            gc.collect()
            gc.freeze()
        self.cpu = time.process_time()
