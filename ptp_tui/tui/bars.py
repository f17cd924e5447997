"""The lines around the views: the context line under the title, and the footer of keys."""

from __future__ import annotations

from typing import Hashable

from rich.text import Text
from textual.screen import Screen
from textual.widgets import Footer, Static

from ptp_tui.tui.tables import short_source, verdict
from ptp_tui.tui.view import Chosen, View


class ContextLine(View, Static):
    """The chosen run, its verdict, the chosen segment, then its source and what is running (it wraps onto a
    second line on a narrow terminal rather than lose the failing segment)."""

    def key(self, chosen: Chosen) -> Hashable:
        return chosen.run, chosen.segment, chosen.checked, chosen.doing

    def draw(self, chosen: Chosen) -> None:
        run, k = chosen.run, chosen.segment
        self.update(
            Text.assemble(
                f"{run.method}{' (what-if)' if run.original else ''} · {run.total_time:.4f} s · ",
                *verdict(run),
                f"segment {k + 1}/{run.n_segments}: {run.trajectory.durations[k]:.4f} s · {short_source(run.source)}",
                *((f" · {doing}", "italic yellow") for doing in chosen.doing),
            )
        )


class KeyFooter(Footer):
    """Textual's footer, rebuilt only when the keys it shows change: Footer rebuilds its ~30 widgets whenever
    the focus moves, which made every change of view cost a tenth of a second."""

    shown: tuple | None = None  # the keys drawn: (key, description, enabled) of each

    def bindings_changed(self, screen: Screen) -> None:
        keys = tuple(
            (b.key, b.description, enabled) for _, b, enabled, _ in screen.active_bindings.values() if b.show
        )
        if keys == self.shown and self._bindings_ready:
            return
        self.shown = keys if screen.app.app_focus else None  # without focus Footer waits: draw it later
        super().bindings_changed(screen)
