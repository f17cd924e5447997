"""The terminal UI (`ptp tui`): browse trajectories, segments, joints and plots, and try what-if changes."""
