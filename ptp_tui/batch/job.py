"""A batch job: the job file read and checked, its inputs found, and the fingerprint of what shapes results."""

from __future__ import annotations

import glob
import hashlib
import json
import os
import stat
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ptp_tui.dataset import part_name
from ptp_tui.errors import PtpError
from ptp_tui.options import Naming, PlanOptions, check_options, check_rate

if TYPE_CHECKING:
    from ptp_tui.results import RunParameters

REQUIRED_KEYS = ("name", "robot", "inputs", "output")
JOB_KEYS = {
    *REQUIRED_KEYS, "config", "methods", "accel", "blend", "tolerance", "rate", "verify", "degrees", "torque_safe",
    "torque_fastest",
}


@dataclass(frozen=True)
class Job:
    """A validated job: what to plan, how, and where the dataset goes (paths already resolved)."""

    name: str
    robot: str
    inputs: tuple[str, ...]  # globs (or plain paths) relative to `folder`
    folder: Path
    output: Path
    config: str | None = None
    methods: tuple[str, ...] = ("proposed",)
    accel: str = "paper"
    blend: str = "through"  # continuous method: pass waypoints exactly (through) or within a zone
    tolerance: str | None = None  # zone blending: as `ptp plan --tolerance` (0.01, 0.01,0.02,..., 10%)
    rate: float = 0.0
    verify: bool = True
    degrees: bool = False
    torque_safe: bool = False  # point-to-point segments beyond rated torque slowed until they pass (torque_safe.py)
    torque_fastest: bool = False  # point-to-point plans as fast as rated torque allows (torque_fastest.py)

    @property
    def options(self) -> PlanOptions:
        """How every input of the job is planned, as `ptp plan` takes it."""
        return PlanOptions(self.methods, self.config, self.accel, self.blend, self.tolerance, self.rate,
                           self.torque_safe, self.verify, self.degrees, self.torque_fastest)


def read_job(path: str | Path) -> Job:
    """Read and check a job file; globs, robot folders and the output are relative to its folder."""
    path = Path(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise PtpError(f"{path}: no such job file") from None
    except tomllib.TOMLDecodeError as exc:
        raise PtpError(f"{path}: not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PtpError(f"{path}: cannot read: {exc}") from None
    unknown = sorted(set(raw) - JOB_KEYS)
    if unknown:
        raise PtpError(f"{path}: unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(JOB_KEYS))})")
    missing = [k for k in REQUIRED_KEYS if k not in raw]
    if missing:
        raise PtpError(f"{path}: missing key(s) {', '.join(missing)}")
    folder = path.resolve().parent
    robot = _text(path, "robot", raw["robot"])
    if (folder / robot / "robot.toml").is_file():
        robot = str(folder / robot)
    return check_job(
        path,
        name=_text(path, "name", raw["name"]),
        robot=robot,
        inputs=_texts(path, "inputs", raw["inputs"]),
        folder=folder,
        output=(folder / _text(path, "output", raw["output"])).resolve(),
        config=_text(path, "config", raw["config"]) if "config" in raw else None,
        methods=_texts(path, "methods", raw.get("methods", ["proposed"])),
        accel=_text(path, "accel", raw.get("accel", "paper")),
        blend=_text(path, "blend", raw.get("blend", "through")),
        tolerance=_tolerance(path, raw["tolerance"]) if "tolerance" in raw else None,
        rate=check_rate(raw.get("rate", 0.0), Naming(str(path))),
        verify=_flag(path, "verify", raw.get("verify", True)),
        degrees=_flag(path, "degrees", raw.get("degrees", False)),
        torque_safe=_flag(path, "torque_safe", raw.get("torque_safe", False)),
        torque_fastest=_flag(path, "torque_fastest", raw.get("torque_fastest", False)),
    )


def check_job(where: str | Path, **values: Any) -> Job:
    """A Job from already typed values, checking the choices that do not depend on the robot (options.check_options)."""
    job = Job(**values)
    checked = check_options(job.options, str(where))
    if not job.inputs:
        raise PtpError(f"{where}: no inputs; give waypoint files or globs")
    return replace(job, methods=checked.methods, rate=checked.rate)


def _text(where: Path, key: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise PtpError(f"{where}: {key} must be a non-empty string, got {value!r}")
    return value


def _texts(where: Path, key: str, value: Any) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise PtpError(f"{where}: {key} must be a list of strings, got {value!r}")
    return tuple(_text(where, f"{key}[{i}]", v) for i, v in enumerate(value))


def _flag(where: Path, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise PtpError(f"{where}: {key} must be true or false, got {value!r}")
    return value


def _tolerance(where: Path, value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise PtpError(f"{where}: tolerance must be a number of rad or a string (0.01,0.02,... or 10%), got {value!r}")
    return str(value)


@dataclass(frozen=True)
class Input:
    """One waypoint file of a job: its name in the dataset, where it is, and its part file name."""

    source: str
    path: Path
    part: str


@dataclass(frozen=True)
class Batch:
    """A job ready to run: its inputs and the fingerprint of everything besides them that shapes results."""

    job: Job
    robot_folder: Path
    inputs: tuple[Input, ...]
    fingerprint: str
    run: RunParameters  # robot, config, accel, ... as recorded in segments and runs


def expand_inputs(job: Job) -> tuple[Input, ...]:
    """Every file the job's globs and paths name, each real file once however it is named (relative, absolute,
    ./, a symlink), none inside the job's output folder, sorted by source; a plain path is kept even if missing."""
    found: dict[str, str] = {}  # real path -> its shortest name, the source
    inside = 0
    for pattern in job.inputs:
        magic = glob.has_magic(pattern)
        for name in glob.glob(pattern, root_dir=job.folder, recursive=True) if magic else [pattern]:
            path = job.folder / name
            if magic and (path.is_dir() or not os.path.exists(path)):  # folders, dangling links
                continue
            real = os.path.realpath(path)
            if Path(real).is_relative_to(job.output):
                if not magic:
                    raise PtpError(f"job {job.name}: input {name} is inside the output folder {job.output}; an input is never an output")
                inside += 1
                continue
            check_regular(job, name, path)
            source = os.path.normpath(name)
            found[real] = min(found.get(real, source), source, key=lambda s: (len(s), s))
    if not found and inside:
        raise PtpError(
            f"job {job.name}: the inputs {', '.join(job.inputs)} match only files inside the output folder "
            f"{job.output} ({inside}), and results are never inputs; keep the waypoint files outside it"
        )
    if not found:
        raise PtpError(f"job {job.name}: the inputs {', '.join(job.inputs)} match no files in {job.folder}")
    return tuple(Input(s, job.folder / s, part_name(s)) for s in sorted(found.values()))


def check_regular(job: Job, name: str, path: Path) -> None:
    """Refuse an input that is not a regular file (a FIFO would block the run while it holds the lock)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return  # a missing plain path: planning it records "no such file"
    except OSError as exc:
        raise PtpError(f"job {job.name}: input {name}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        kind = "a FIFO" if stat.S_ISFIFO(mode) else "a folder" if stat.S_ISDIR(mode) else "a device or socket"
        raise PtpError(f"job {job.name}: input {name} is {kind}, not a regular file; give waypoint files")


def prepare(job: Job) -> Batch:
    """Load the job's robot, check its configuration, find the inputs and fingerprint the parameters."""
    from ptp_tui import __version__
    from ptp_tui.results import run_parameters
    from ptp_tui.robot import load_robot

    robot = load_robot(job.robot)
    if robot.has_dynamics and job.config is not None:
        raise PtpError(
            f"job {job.name}: robot {robot.name} derives its limits from its model; config applies to tabulated robots"
        )
    if not robot.has_dynamics:
        robot.config(job.config)
    for key in ("torque_safe", "torque_fastest"):
        if getattr(job, key) and not robot.has_dynamics:
            raise PtpError(f"job {job.name}: {key} needs a robot with a dynamic model (a URDF); {robot.name} has none")
    params = {
        "version": __version__, "robot": robot_digest(robot.folder), "config": job.config, "accel": job.accel,
        "blend": job.blend, "tolerance": job.tolerance, "methods": job.methods, "rate": job.rate,
        "verify": job.verify, "degrees": job.degrees, "torque_safe": job.torque_safe,
        **({"torque_fastest": True} if job.torque_fastest else {}),  # other jobs keep their fingerprints
    }
    fingerprint = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()
    run = run_parameters(robot, job.config, job.accel, job.tolerance, job.torque_safe, job.torque_fastest)
    return Batch(job, robot.folder, expand_inputs(job), fingerprint, run)


def robot_digest(folder: Path) -> str:
    """Hash of a robot's drive sheet and URDF, so a changed robot replans every input."""
    sheet = folder / "robot.toml"
    digest = hashlib.sha256(sheet.read_bytes())
    urdf = tomllib.loads(sheet.read_text(encoding="utf-8")).get("urdf")
    if isinstance(urdf, str) and (folder / urdf).is_file():
        digest.update((folder / urdf).read_bytes())
    return digest.hexdigest()


def direct_job(
    patterns: list[str], robot: str, output: Path, config: str | None, methods: list[str] | None,
    accel: str, rate: float, degrees: bool, verify: bool, blend: str = "through", tolerance: str | None = None,
    torque_safe: bool = False, torque_fastest: bool = False,
) -> Job:
    """A job from waypoint files or globs named on the command line (relative to the current folder)."""
    return check_job(
        "ptp batch", name="batch", robot=robot, inputs=tuple(patterns), folder=Path.cwd(), output=output.resolve(),
        config=config, methods=tuple(methods or ("proposed",)), accel=accel, rate=check_rate(rate, Naming("ptp batch")),
        degrees=degrees, verify=verify, blend=blend, tolerance=tolerance, torque_safe=torque_safe,
        torque_fastest=torque_fastest,
    )
