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

TICK = 1.0  # s between looks at the app
QUIET = 2.0  # s without a key (a loaded machine may take a second to answer one) ...
BUSY = 0.05  # ... and under this share of a tick's time in CPU (the app still drawing): a pause


class IdleCollector:
    """`touch` on each key; `tick` (every TICK seconds) freezes the heap while keys come or the app works, and
    collects it once when a pause follows some."""

    def __init__(self) -> None:
        self.last = time.monotonic()  # of the last key
        self.cpu = time.process_time()  # at the last tick
        self.dirty = True  # activity since the last collection

    def touch(self) -> None:
        self.last, self.dirty = time.monotonic(), True

    def tick(self) -> None:
        if time.monotonic() - self.last < QUIET or time.process_time() - self.cpu > BUSY * TICK:
            self.dirty = True
            gc.freeze()  # collected at the next pause
        elif self.dirty:
            self.dirty = False
            gc.unfreeze()  # what was frozen meanwhile may be garbage now
            gc.collect()
            gc.freeze()
        self.cpu = time.process_time()
