"""`ptp export --format csv`: one row per grid time, what servo-streaming interfaces (UR servoj, KUKA RSI,
ABB EGM, a PLC) consume."""

from __future__ import annotations

import numpy as np
import polars as pl

from ptp_tui.export.grid import GridSamples, unit, unit_scale

COLUMNS = (("position", "q", 0), ("velocity", "qd", 1), ("acceleration", "qdd", 2))


def csv_frame(grid: GridSamples, names: tuple[str, ...], prismatic: tuple[bool, ...], degrees: bool) -> pl.DataFrame:
    """Columns t, then every joint's position, every velocity, every acceleration and, with a model, every
    torque; each header names its unit (`J1_velocity_deg/s`)."""
    scale = unit_scale(prismatic, degrees)
    data: dict[str, np.ndarray] = {"t": grid.t}
    for quantity, field, order in COLUMNS:
        values = getattr(grid.state, field) * scale
        for j, (name, p) in enumerate(zip(names, prismatic)):
            data[f"{name}_{quantity}_{unit(p, degrees, order)}"] = values[:, j]
    if grid.torque is not None:
        data.update({f"{n}_torque_Nm": grid.torque[:, j] for j, n in enumerate(names)})
    return pl.DataFrame(data)

