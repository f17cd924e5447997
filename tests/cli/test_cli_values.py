"""Command-line values converted without pydantic (ptp_tui/cli_values.py) are what typer's own conversion gives:
the same value of the same type for every text, the same error line for a bad one."""

from pathlib import Path

import pytest
import typer
from hypothesis import given, settings
from hypothesis import strategies as st
from typer._coercion import build_runtime_param

from ptp_tui.cli import app
from ptp_tui.cli_values import QuickParam

NUMBERS = st.one_of(
    st.floats(allow_nan=False).map(repr), st.integers(-10**20, 10**20).map(str),
    st.from_regex(r"[+-]?\d{0,4}\.?\d{0,4}([eE][+-]?\d{1,3})?", fullmatch=True),
)
TEXTS = st.one_of(st.text(max_size=12), NUMBERS, st.sampled_from(["", " 1", "1_0", "0x10", "007", "inf", "-nan", "a\udcff", "\x00", "a\x00b"]))


def params() -> dict[str, object]:
    """Every parameter of every `ptp` command that the quick conversion took, by command and name."""
    found = {}

    def walk(command: object, path: str) -> None:
        for name, sub in getattr(command, "commands", {}).items():
            walk(sub, f"{path} {name}")
        found.update({f"{path} {p.name}": p for p in command.params if isinstance(p._runtime_param, QuickParam)})

    walk(typer.main.get_command(app), "ptp")
    return found


PARAMS = params()


def outcome(runtime: object, param: object, value: object) -> tuple[str, object]:
    """What a runtime conversion gives `value`: its type and value, or its error message."""
    try:
        got = runtime.coerce(value, param=param, ctx=None)
    except typer.BadParameter as exc:
        return "error", exc.format_message()
    return type(got).__name__, repr(got)  # repr: a NaN equals a NaN


def test_every_plain_parameter_is_quick() -> None:
    """Every text, number and path parameter of the commands is converted quickly (so pydantic never loads)."""
    kinds = {p.type_descriptor.annotation for p in PARAMS.values()}
    assert {str, float, int, Path, list[str]} <= kinds
    assert {"ptp plan waypoints", "ptp plan rate", "ptp plan method", "ptp batch workers"} <= set(PARAMS)


@settings(max_examples=300, deadline=None)
@given(name=st.sampled_from(sorted(PARAMS)), text=TEXTS, many=st.integers(1, 3))
def test_a_value_converts_as_typer_converts_it(name, text, many) -> None:
    param = PARAMS[name]
    value = (text,) * many if param.type_descriptor.annotation == list[str] else text
    typers = build_runtime_param(param.type_descriptor)
    assert outcome(param._runtime_param, param, value) == outcome(typers, param, value)


@pytest.mark.parametrize("value", [1000.0, 0, 7, 2**60, True, Path("out")])
def test_a_default_or_config_value_converts_as_typer_converts_it(value) -> None:
    """Values that are not text (defaults, ptp.toml's numbers) too."""
    for param in PARAMS.values():
        typers = build_runtime_param(param.type_descriptor)
        assert outcome(param._runtime_param, param, value) == outcome(typers, param, value)


def test_a_bad_value_keeps_typers_error_line(tmp_path) -> None:
    """`--rate abc` falls back to typer's conversion: its message, as one error line, exit 2."""
    from typer.testing import CliRunner

    result = CliRunner().invoke(app, ["plan", str(tmp_path / "w.csv"), "-r", "paper6", "--rate", "abc"])
    assert result.exit_code == 2
    assert "error: Invalid value for '--rate': Input should be a valid number" in result.output



def test_a_bounded_number_keeps_typers_conversion() -> None:
    """A number option with a min or max (which typer checks or clamps) is left to typer's conversion."""
    from ptp_tui.cli_values import install

    demo = typer.Typer()

    @demo.command()
    def command(n: int = typer.Option(1, min=1), x: float = typer.Option(1.0)) -> None:
        """A command with a bounded and a plain number."""

    params = {p.name: p for p in typer.main.get_command(demo).params}
    for p in params.values():
        install(p)
    assert params["n"]._runtime_param is None and isinstance(params["x"]._runtime_param, QuickParam)
