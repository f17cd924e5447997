"""`ptp plot`: a PNG and an SVG per chosen trajectory, written atomically, nothing replaced without --force."""

from __future__ import annotations

from pathlib import Path

import matplotlib

from ptp_tui.atomic import replace_all
from ptp_tui.errors import PtpError
from ptp_tui.export.plot import check_plot, figure
from ptp_tui.export.written import Written, check_targets, read_written

Plan = list[tuple[Written, list[int], list[Path]]]  # every trajectory, the joints drawn and its two files


def plan_plots(out_dir: Path, quantity: str, joints: list[str] | None, inputs: list[str] | None,
               methods: list[str] | None, dest: Path | None, robot: str | None = None) -> Plan:
    """The trajectories of `out_dir` to plot (all, or those of `inputs` and `methods`), checked before any is drawn."""
    written = read_written(out_dir, robot)
    chosen = [w for w in written if _wanted(w, inputs, methods)]
    if not chosen:
        known = ", ".join(w.name for w in written)
        raise PtpError(f"{out_dir}: no trajectory matches --input/--method (it holds {known})")
    dest = out_dir / "plots" if dest is None else dest
    if dest.exists() and not dest.is_dir():
        raise PtpError(f"{dest}: exists and is not a folder; give --out a folder to write the plots in")
    return [(w, check_plot(w, quantity, joints), [dest / f"{w.name}.{quantity}.{ext}" for ext in ("png", "svg")])
            for w in chosen]


def write_plots(plan: Plan, quantity: str, degrees: bool, force: bool) -> list[Path]:
    """Draw each plot and write its PNG and SVG together; the files written."""
    check_targets([path for *_, paths in plan for path in paths], force)
    for item, joints, (png, svg) in plan:
        fig = figure(item, quantity, joints, degrees)
        replace_all({png: lambda tmp: fig.savefig(tmp, format="png"), svg: lambda tmp: _svg(fig, tmp)})
    return [path for *_, paths in plan for path in paths]


def _wanted(item: Written, inputs: list[str] | None, methods: list[str] | None) -> bool:
    stem = item.name.rsplit(".", 1)[0]
    return (not inputs or stem in inputs or item.source in inputs) and (not methods or item.method in methods)


def _svg(fig, tmp: Path) -> None:
    """SVG with its text as text (searchable, editable) and no date, so the same plot gives the same file."""
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "ptp"}):
        fig.savefig(tmp, format="svg", metadata={"Date": None})
