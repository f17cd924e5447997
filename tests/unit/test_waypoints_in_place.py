"""read_waypoints uses a reader's own rows as they are when their columns are in the robot's order, and copies
rows it shares (polars' single column is read-only) before --degrees converts them in place."""

import numpy as np
import polars as pl
import pytest

from ptp_tui.waypoints import read_waypoints


@pytest.mark.parametrize("name", ["w.parquet", "w.csv"])
def test_one_joint_in_degrees(tmp_path, name) -> None:
    pl.DataFrame({"j1": [0.0, 90.0, 180.0]}).write_parquet(tmp_path / "w.parquet")
    (tmp_path / "w.csv").write_text("j1\n0\n90\n180\n")
    points = read_waypoints(tmp_path / name, ("j1",), degrees=True)
    assert np.array_equal(points.positions[:, 0], np.deg2rad([0.0, 90.0, 180.0]))


@pytest.mark.parametrize("header", ["a,b,c", "c,a,b"])
def test_columns_in_and_out_of_order_give_c_order_rows(tmp_path, header) -> None:
    rows = np.arange(12.0).reshape(4, 3) / 10
    np.savetxt(tmp_path / "w.csv", rows, delimiter=",", header=header, comments="", fmt="%.17g")
    points = read_waypoints(tmp_path / "w.csv", ("a", "b", "c"), degrees=True)
    order = [header.split(",").index(n) for n in "abc"]
    assert points.positions.flags.c_contiguous and np.array_equal(points.positions, np.deg2rad(rows[:, order]))
