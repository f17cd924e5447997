"""The names of the planning choices, in a module light enough for `ptp --help` and the config file to load.

They are api.METHODS, limits.ACCEL_MODES and continuous.BLENDS (tests/cli/test_cli_conventions.py checks it).
"""

METHOD_NAMES = ("proposed", "reference", "continuous")
ACCEL_NAMES = ("paper", "coupled")
BLEND_NAMES = ("through", "zone")
