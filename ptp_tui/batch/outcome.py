"""What a batch run gives back: the outcome of each input, and of the whole run."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime
from typing import TYPE_CHECKING

from ptp_tui.batch.job import Batch

if TYPE_CHECKING:
    from ptp_tui.results import RunRow

def stamp() -> str:
    """Local time now, ISO 8601 with its UTC offset, to the second."""
    return datetime.now().astimezone().isoformat(timespec="seconds")


@dataclass(frozen=True)
class Outcome:
    """What happened to one input: ok, skipped (unchanged since its last success) or error."""

    source: str
    status: str
    rows: tuple[RunRow, ...]  # one per method
    error: str | None = None
    seconds: float = 0.0
    at: str = field(default_factory=stamp)


@dataclass(frozen=True)
class Result:
    """A finished (or stopped) run: the outcome of every input it got to, in input order."""

    batch: Batch
    outcomes: tuple[Outcome, ...]
    complete: bool  # every input was run (not stopped by --fail-fast)
    seconds: float
    workers: int
    pruned: tuple[str, ...] = ()  # sources not in this job whose rows were removed (--prune)
    strays: tuple[str, ...] = ()  # sources not in this job whose rows were kept

    def count(self, status: str) -> int:
        return sum(o.status == status for o in self.outcomes)

    @property
    def exit_code(self) -> int:
        """0 when every input succeeded (or was unchanged), 1 when some failed or were not run."""
        return 0 if self.complete and self.count("error") == 0 else 1
