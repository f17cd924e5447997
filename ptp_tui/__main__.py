"""`python -m ptp_tui` runs the `ptp` command."""

from ptp_tui.cli import main

main()
