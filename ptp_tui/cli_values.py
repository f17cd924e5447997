"""Plain command-line values (text, paths, decimal numbers) converted without pydantic.

typer converts every value through a pydantic TypeAdapter: importing pydantic and building the adapters
costs 0.07 to 0.1 s of CPU at every `ptp` start. A value these rules read unambiguously gets what typer's
adapter gives it; any other value, and so every error, goes through typer's own conversion, messages included.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

FLOAT = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", re.ASCII)
INT = re.compile(r"[+-]?(0|[1-9]\d{0,17})", re.ASCII)
EXACT = 2**53  # integers a float holds exactly


def plain_text(value: Any) -> str | None:
    """A str without NUL that encodes to UTF-8 (no escaped undecodable bytes), as it is; None for anything else."""
    if type(value) is not str or "\x00" in value:
        return None
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        return None
    return value


def plain_float(value: Any) -> float | None:
    """A float, an integer a float holds exactly, or a decimal number's text, as a float; None for anything else."""
    if type(value) is float:
        return value
    if type(value) is int and abs(value) <= EXACT:
        return float(value)
    text = plain_text(value)
    return float(text) if text is not None and FLOAT.fullmatch(text) else None


def plain_int(value: Any) -> int | None:
    """An int, or the text of one without leading zeros, as an int; None for anything else."""
    if type(value) is int:
        return value
    text = plain_text(value)
    return int(text) if text is not None and INT.fullmatch(text) else None


def plain_texts(value: Any) -> list[str] | None:
    """A list or tuple of plain texts as a list (what typer gives a repeated option); None for anything else."""
    items = [plain_text(v) for v in value] if isinstance(value, (list, tuple)) else [None]
    return None if None in items else items


def plain_bool(value: Any) -> bool | None:
    return value if type(value) is bool else None


READERS: dict[Any, Callable[[Any], Any]] = {
    str: plain_text, float: plain_float, int: plain_int, bool: plain_bool, list[str]: plain_texts,
}

try:  # typer 0.2x's conversion; another typer keeps its own, unchanged
    from typer._coercion import RuntimeParam, build_runtime_param
    from typer._param_types import coerce_cli_path
except ImportError:  # pragma: no cover - depends on the installed typer
    RuntimeParam = None


if RuntimeParam is not None:

    @dataclass(frozen=True)
    class QuickParam(RuntimeParam):
        """typer's runtime conversion of one parameter, without pydantic for a plain value."""

        read: Callable[[Any], Any]
        descriptor: Any

        def _coerce_value(self, value: Any, param: Any, ctx: Any) -> Any:
            if self.annotation is Path:
                text = value if isinstance(value, Path) else plain_text(value)
                if text is not None:  # typer's own path checks, given a Path (which it takes as it is)
                    return coerce_cli_path(Path(text), self.parameter_info, path_type=Path, param=param, ctx=ctx)
            else:
                quick = self.read(value)
                if quick is not None:
                    return quick
            return build_runtime_param(self.descriptor)._coerce_value(value, param, ctx)


def quicken(command: Any) -> None:
    """The quick conversion for a command's parameters and for the help option click adds when it parses
    (again after typer adds its own options to a group: a parameter converted already is left alone)."""
    for param in command.params:
        install(param)
    made = command.get_help_option
    if getattr(made, "quick", False):
        return

    def help_option(ctx: Any) -> Any:
        option = made(ctx)
        install(option)
        return option

    help_option.quick = True
    command.get_help_option = help_option


def install(param: Any) -> None:
    """Give a typer parameter of a plain type (str, float, int, bool, Path, a list of str) the quick conversion."""
    descriptor = getattr(param, "type_descriptor", None)
    if RuntimeParam is None or descriptor is None or getattr(param, "_runtime_param", 0) is not None:
        return
    info, annotation = descriptor.parameter_info, descriptor.annotation
    bounded = info.min is not None or info.max is not None  # typer checks or clamps these numbers
    if info.parser is not None or info.path_type not in (None, Path) or bounded or not (annotation is Path or annotation in READERS):
        return
    param._runtime_param = QuickParam(info, annotation, READERS.get(annotation), descriptor)
