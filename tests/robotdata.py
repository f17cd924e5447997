"""Test robot folders under tests/data/robots, and variants of them written to a temporary folder."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ROOT / "tests" / "data" / "robots"
TABLE6 = ROOT / "jobs" / "table6.csv"
BUNDLED = ("puma560", "ur5e")


def variant(tmp_path: Path, base: str, changes: dict[str, str], urdf: str | None = None) -> Path:
    """A copy of test robot `base` with text replacements in its sheet (each must occur) and optionally its URDF."""
    source = ROBOTS / base
    folder = tmp_path / f"{base}_variant"
    folder.mkdir()
    sheet = (source / "robot.toml").read_text()
    for old, new in changes.items():
        assert old in sheet, old
        sheet = sheet.replace(old, new)
    (folder / "robot.toml").write_text(sheet)
    for f in source.glob("*.urdf"):
        (folder / f.name).write_text(f.read_text() if urdf is None else urdf)
    return folder
