"""Snapshots of the terminal UI on the bundled example (pytest-textual-snapshot): nothing on screen depends
on the clock or the machine, so a changed picture means a changed UI or changed numbers."""

import pytest

from conftest import ROOT
from ptp_tui.tui.app import PtpApp
from ptp_tui.tui.session import Session


@pytest.fixture
def example(monkeypatch):
    """The app on the paper's Table 6 (paper6, configuration C, both methods), sources relative to the repo."""
    monkeypatch.chdir(ROOT)
    session = Session()
    session.add_waypoints("jobs/table6.csv", "paper6", "C")
    for run in session.runs:
        run.checked  # verified before the app starts: no worker races the snapshot
    return PtpApp(session)


@pytest.mark.parametrize("size", [(80, 24), (160, 48)], ids=["80x24", "160x48"])
def test_main_screen(snap_compare, example, size):
    assert snap_compare(example, terminal_size=size)


def test_plot_of_one_joint_with_its_limits(snap_compare, example):
    assert snap_compare(example, press=["right_square_bracket", "v", "j", "j"], terminal_size=(80, 24))


def test_whatif_after_changing_the_configuration(snap_compare, example):
    example.session.change(0, config="A").checked
    assert snap_compare(example, press=["5"], terminal_size=(80, 24))
