"""Defaults for the planning flags from a `ptp.toml` file, so a project or a user need not repeat them.

The file in use is the first of: the one `$PTP_CONFIG` names (`/dev/null`: none), `./ptp.toml`,
`$XDG_CONFIG_HOME/ptp/ptp.toml` (else `~/.config/ptp/ptp.toml`, skipped when there is no home).
Top-level keys are defaults of `ptp plan`, `ptp batch` and `ptp tui` (where the command has the
flag); a `[plan]`, `[batch]`, `[tui]` or `[verify]` table sets that command's alone, over them.
A flag on the command line overrides both.
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from ptp_tui.errors import PtpError
from ptp_tui.names import ACCEL_NAMES, BLEND_NAMES, METHOD_NAMES

ENV = "PTP_CONFIG"
FILE_NAME = "ptp.toml"
PLANNING = ("plan", "batch", "tui")  # the commands top-level keys apply to
TABLES = (*PLANNING, "verify")


def config_path(environ: Mapping[str, str] = os.environ) -> Path | None:
    """The config file in use (see the module doc), or None when there is none."""
    named = environ.get(ENV, "")
    if named:
        if not Path(named).exists():
            raise PtpError(f"{ENV}={named}: no such config file")
        return Path(named)
    return next((p for p in search_path(environ) if p.is_file()), None)


def search_path(environ: Mapping[str, str]) -> list[Path]:
    """Where a config file is looked for when $PTP_CONFIG is not set, in order."""
    paths = [Path(FILE_NAME)]
    xdg, home = environ.get("XDG_CONFIG_HOME", ""), environ.get("HOME", "")
    if os.path.isabs(xdg):
        paths.append(Path(xdg) / "ptp" / FILE_NAME)
    elif home:  # a job run with no HOME at all (env -i, some daemons) has no user config
        paths.append(Path(home) / ".config" / "ptp" / FILE_NAME)
    return paths


def read_config(path: Path) -> dict[str, Any]:
    """The TOML table of the config file at `path`."""
    try:
        return tomllib.loads(path.read_bytes().decode())
    except UnicodeDecodeError as exc:
        raise PtpError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise PtpError(f"{path}: not valid TOML: {exc}") from None
    except OSError as exc:
        raise PtpError(f"{path}: cannot read the config file: {exc.strerror}") from None


def default_map(options: Mapping[str, set[str]], environ: Mapping[str, str] = os.environ) -> dict[str, dict[str, Any]]:
    """Per command, the defaults the config file sets for its options (`options`: command -> option names)."""
    path = config_path(environ)
    return {} if path is None else command_defaults(path, read_config(path), options)


def command_defaults(path: Path, data: dict[str, Any], options: Mapping[str, set[str]]) -> dict[str, dict[str, Any]]:
    """The config file's values, checked, spread over the commands that have each option."""
    top = {k: v for k, v in data.items() if not isinstance(v, dict)}
    tables = {k: v for k, v in data.items() if isinstance(v, dict)}
    unknown = sorted(set(tables) - set(TABLES))
    if unknown:
        raise PtpError(f"{path}: unknown table(s) [{'], ['.join(unknown)}] (known: {', '.join(TABLES)})")
    out: dict[str, dict[str, Any]] = {name: {} for name in TABLES}
    for key, value in top.items():
        name, checked = check_value(path, key, value)
        for command in PLANNING:
            if name in options.get(command, ()):
                out[command][name] = checked
    for command, table in tables.items():
        for key, value in table.items():
            name, checked = check_value(path, f"{command}.{key}", value)
            if name not in options.get(command, ()):
                raise PtpError(f"{path}: {command}.{key}: `ptp {command}` has no option --{key.replace('_', '-')}")
            out[command][name] = checked
    return {command: values for command, values in out.items() if values}


def check_value(path: Path, key: str, value: Any) -> tuple[str, Any]:
    """The option name of `key` (a.b: b; dashes as underscores) and its value, or a PtpError naming both."""
    name = key.rsplit(".", 1)[-1].replace("-", "_")
    if name not in KEYS:
        raise PtpError(f"{path}: unknown key {key} (known: {', '.join(sorted(KEYS))})")
    check, expected = KEYS[name]
    checked = check(value)
    if checked is None:
        raise PtpError(f"{path}: {key} must be {expected}, got {value!r}")
    return name, checked


def text(value: Any) -> str | None:
    return value if isinstance(value, str) and value else None


def number(value: Any) -> float | None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value >= 0
    return float(value) if ok else None


def count(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) and value >= 1 else None


def switch(value: Any) -> bool | None:
    return value if isinstance(value, bool) else None


def one_of(names: tuple[str, ...]) -> Callable[[Any], str | None]:
    return lambda value: value if value in names else None


def methods(value: Any) -> list[str] | None:
    chosen = [value] if isinstance(value, str) else value
    ok = isinstance(chosen, list) and chosen and all(m in METHOD_NAMES for m in chosen)
    return chosen if ok else None


def tolerance(value: Any) -> str | None:
    return str(value) if number(value) is not None else text(value)


KEYS: dict[str, tuple[Callable[[Any], Any], str]] = {
    "robot": (text, "a robot name or folder (a string)"),
    "config": (text, "a configuration name (a string)"),
    "method": (methods, f"a method or a list of them, each one of {', '.join(METHOD_NAMES)}"),
    "accel": (one_of(ACCEL_NAMES), f"one of {', '.join(ACCEL_NAMES)}"),
    "blend": (one_of(BLEND_NAMES), f"one of {', '.join(BLEND_NAMES)}"),
    "tolerance": (tolerance, "a tolerance: rad (0.01), rad per joint (\"0.01,0.02,...\") or a percentage (\"10%\")"),
    "rate": (number, "a finite number of Hz, at least 0"),
    "out": (text, "an output folder (a string)"),
    "degrees": (switch, "true or false"),
    "verify": (switch, "true or false"),
    "torque_safe": (switch, "true or false"),
    "workers": (count, "a whole number of processes, at least 1"),
}


def from_config(ctx: Any) -> frozenset[str]:
    """The names of the options of the running command whose values came from the config file."""
    return frozenset(n for n in ctx.params if getattr(ctx.get_parameter_source(n), "name", "") == "DEFAULT_MAP")
