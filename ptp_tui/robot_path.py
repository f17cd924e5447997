"""Where robots are found: a folder path, ./robots, the folders of $PTP_ROBOTS, then the bundled robots.

Names match case-insensitively; a near miss is answered with the closest names.
"""

from __future__ import annotations

import difflib
import os
from dataclasses import dataclass
from pathlib import Path

from ptp_tui.errors import PtpError

SHEET = "robot.toml"
ENV = "PTP_ROBOTS"


@dataclass(frozen=True)
class FoundRobot:
    """A robot folder on the search path, where it came from, and whether an earlier one of its name hides it."""

    name: str
    folder: Path
    origin: str  # "./robots", "PTP_ROBOTS" or "bundled"
    shadowed: bool = False


def package_data(kind: str) -> Path:
    """The bundled `robots` or `jobs` folder: inside an installed package (ptp_tui/data), else the repository's."""
    here = Path(__file__).resolve().parent
    installed = here / "data" / kind
    return installed if installed.is_dir() else here.parent / kind


def search_path() -> list[tuple[Path, str]]:
    """The folders searched for robot names, in order, each with its origin label."""
    listed = [Path(p) for p in os.environ.get(ENV, "").split(os.pathsep) if p]
    return [(Path("robots"), "./robots"), *((p, ENV) for p in listed), (package_data("robots"), "bundled")]


def find_robots() -> list[FoundRobot]:
    """Every robot folder on the search path (those holding a drive sheet), the first of each name winning."""
    found: list[FoundRobot] = []
    seen: set[str] = set()
    roots = search_path()
    bundled = roots[-1][0].resolve()
    searched: set[Path] = set()
    for root, origin in roots:
        if not root.is_dir() or root.resolve() in searched or (origin != "bundled" and root.resolve() == bundled):
            continue  # run from the repository, its robots/ is the bundled folder: listed once, as bundled
        searched.add(root.resolve())
        for folder in sorted(p for p in root.iterdir() if (p / SHEET).is_file()):
            key = folder.name.casefold()
            found.append(FoundRobot(folder.name, folder, origin, key in seen))
            seen.add(key)
    return found


def resolve(robot: str | Path) -> Path:
    """A robot folder from a path, else a name on the search path (matched case-insensitively)."""
    path = Path(robot)
    if (path / SHEET).is_file():
        return path
    if path.is_dir() and len(path.parts) > 1:
        raise PtpError(f"{path}: not a robot folder (no {SHEET} in it)")
    usable = [r for r in find_robots() if not r.shadowed]
    for r in usable:
        if r.name.casefold() == str(robot).casefold():
            return r.folder
    if path.is_dir():
        raise PtpError(f"{path}: not a robot folder (no {SHEET} in it)")
    names = [r.name for r in usable]
    close = difflib.get_close_matches(str(robot).casefold(), [n.casefold() for n in names], n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(n for n in names if n.casefold() in close)}?" if close else ""
    known = ", ".join(names) or "none"
    absent = [str(root) for root, origin in search_path() if origin == ENV and not root.is_dir()]
    hint += f"; ${ENV} names {', '.join(absent)}, which is not a folder" if absent else ""
    raise PtpError(
        f"robot {str(robot)!r}: no such folder, and no bundled robot of that name, nor one in ./robots or "
        f"${ENV} (found: {known}){hint}"
    )
