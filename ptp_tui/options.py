"""The options of planning one waypoint file, and their one check (for `ptp plan`, job files and the API).

`check_options` speaks the caller's language: with `where` empty it names `ptp plan`'s flags
(`--rate`), else the keys of the file `where` names (`job.toml: rate`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

from ptp_tui.errors import PtpError
from ptp_tui.names import ACCEL_NAMES, BLEND_NAMES, METHOD_NAMES

if TYPE_CHECKING:
    from ptp_tui.continuous import Zone

MAX_RATE = 1e6  # Hz: samples 1 us apart; finer than any drive's cycle, and no motion would fit results.MAX_SAMPLE_ROWS
TOLERANCE_FORMS = "rad (0.01), rad per joint (0.01,0.02,...) or"


@dataclass(frozen=True)
class PlanOptions:
    """How to plan, check and sample one waypoint file; every field as `ptp plan`'s flag of that name."""

    methods: tuple[str, ...] = ("proposed",)
    config: str | None = None  # configuration of a tabulated robot (None: its default)
    accel: str = "paper"  # acceleration limits of dynamic robots: per joint (paper) or coupled
    blend: str = "through"  # continuous method: pass waypoints exactly (through) or round corners (zone)
    tolerance: str | Zone | None = None  # zone blending: text as zone.parse_zone reads it, or the Zone (API)
    rate: float = 1000.0  # Hz of the samples table and of the torque and limit checks (0: no samples)
    torque_safe: bool = False
    verify: bool = True
    degrees: bool = False  # the waypoint file's angles are in degrees
    torque_fastest: bool = False  # point-to-point plans as fast as rated torque allows (torque_fastest.py)

    @property
    def zone(self) -> Zone | None:
        """The zone of zone blending (None for through); for checked options, where the tolerance parses."""
        from ptp_tui.continuous import parse_zone

        if self.blend != "zone" or self.tolerance is None:
            return None
        return parse_zone(self.tolerance) if isinstance(self.tolerance, str) else self.tolerance


@dataclass(frozen=True)
class Naming:
    """How check_options names an option: a flag of `ptp plan` (where "") or a key of the file `where`."""

    where: str = ""

    def error(self, flag: str, key: str) -> PtpError:
        """The error with the flag text or, in a file, the key text after the file's name."""
        return PtpError(f"{self.where}: {key}" if self.where else flag)


def check_options(options: PlanOptions, where: str = "") -> PlanOptions:
    """`options` with its methods de-duplicated (none: proposed), after checking every field; raises PtpError."""
    say = Naming(where)
    methods = tuple(dict.fromkeys(options.methods or ("proposed",)))
    for m in methods:
        if m not in METHOD_NAMES:
            known = ", ".join(METHOD_NAMES)
            raise say.error(f"--method {m!r} is unknown; expected one of {known}", f"method {m!r} is unknown; expected one of {known}")
    if options.accel not in ACCEL_NAMES:
        known = ", ".join(ACCEL_NAMES)
        raise say.error(f"unknown acceleration mode {options.accel!r}; expected one of {known}",
                        f"accel {options.accel!r} is unknown; expected one of {known}")
    if options.torque_safe and options.torque_fastest:
        raise say.error("--torque-safe and --torque-fastest exclude each other: give one",
                        "torque_safe and torque_fastest exclude each other: set one")
    checked = replace(options, methods=methods, rate=check_rate(options.rate, say))
    check_blend(checked, say)
    return checked


def check_rate(rate: Any, say: Naming) -> float:
    """The rate in Hz: a finite number, at least 0 and, in a file, at most MAX_RATE (`ptp plan` checks the
    rows its motion would have instead, results.check_sample_rows)."""
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not math.isfinite(rate) or rate < 0:
        raise say.error(f"--rate must be a finite number of Hz, at least 0 (got {rate})",
                        f"rate must be a finite number of Hz, at least 0 (0: no samples), got {rate!r}")
    if say.where and rate > MAX_RATE:
        raise PtpError(f"{say.where}: rate {rate:g} Hz is more than {MAX_RATE:g} Hz; no input could be sampled at it")
    return float(rate)


def check_blend(options: PlanOptions, say: Naming) -> None:
    """Blend and tolerance: a known blend, both only with the continuous method, a tolerance iff zone, parsable."""
    if options.blend not in BLEND_NAMES:
        known = ", ".join(BLEND_NAMES)
        raise say.error(f"--blend {options.blend!r} is unknown; expected one of {known}",
                        f"blend {options.blend!r} is unknown; expected one of {known}")
    if (options.blend != "through" or options.tolerance is not None) and "continuous" not in options.methods:
        raise say.error("--blend and --tolerance apply to --method continuous",
                        "blend and tolerance apply to the continuous method; add it to methods")
    if options.blend == "zone" and options.tolerance is None:
        raise say.error(f"--blend zone needs --tolerance: {TOLERANCE_FORMS} a percentage (10%)",
                        f"blend zone needs a tolerance: {TOLERANCE_FORMS} 10%")
    if options.blend == "through" and options.tolerance is not None:
        raise say.error("--tolerance applies to --blend zone (through passes every waypoint exactly)",
                        "tolerance applies to blend zone (through passes every waypoint exactly)")
    try:
        options.zone  # parses the tolerance
    except PtpError as exc:
        raise say.error(str(exc), str(exc)) from None
