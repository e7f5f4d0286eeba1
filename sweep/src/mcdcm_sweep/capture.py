"""J_max beside the largest recovered push: the physical limit of each push point, from
``mcdcm capture`` (``docs/capture-format.md``).

J_max(t, u) = (m / b) s_max (N·s) is the largest impulse that the stance planned at t absorbs
without a new contact, in the LIP sense: s_max is the largest s for which the VRP ν = ξ_d(t) + s u
is feasible for the stance at x_d(t) under the whole-body controller's contact limits. For a
push sweep it is computed at every onset t_0 and direction θ of the push rows, on the sweep's
scenario and planner seed (the plan the FMU makes), with one ``mcdcm capture SCENARIO --t
T0,… --directions N --json …`` call; N is the smallest count of evenly spaced directions
(360°·k/N) that holds every direction of the sweep.

The ``mcdcm`` binary is ``$MCDCM_CLI``, else ``mcdcm`` on PATH. The scenario is the row's
``scenario``: absolute, or relative to the FMU's ``resources/`` (the FMU named in the table's
metadata, unpacked to a temporary folder), else relative to the current folder. When that FMU is a
URDF robot's RobotDcm, the call adds ``--urdf-robot`` with the robot it carries, so the limits
are that robot's tree controller's (a narrow sole keeps a smaller CoP margin). When any of
this is missing (no CLI, no scenario file, directions that are not evenly spaced, the command
failing), :func:`limits` returns no values and a note saying why, and the table and the map
say so instead of failing.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from .recovery import push_rows

CLI_ENV = "MCDCM_CLI"
MAX_DIRECTIONS = 360  # `mcdcm capture --directions` takes 1 … 360
DIRECTION_TOL = 1e-9  # rad: a sweep direction on the grid 2πk/N
TIMEOUT_S = 600


@dataclass
class Limits:
    """J_max per push point: ``values[(onset s, direction rad)]`` in N·s (the keys of
    :func:`mcdcm_sweep.recovery.largest_recovered`), and a note: what was run, or why there are
    no values."""

    values: Dict[Tuple[float, float], float] = field(default_factory=dict)
    note: str = ""

    def get(self, onset: float, direction: float) -> float:
        return self.values.get((onset, direction), math.nan)


def cli_binary() -> Tuple[Optional[str], str]:
    """(the mcdcm binary or None, why not)."""
    env = os.environ.get(CLI_ENV)
    if env:
        if Path(env).is_file():
            return env, ""
        return None, f"{CLI_ENV}={env} is not a file"
    found = shutil.which("mcdcm")
    if found:
        return found, ""
    return None, f"the mcdcm CLI was not found (set {CLI_ENV} or put mcdcm on PATH; cargo build --release -p mcdcm-cli)"


def uniform_count(directions: List[float]) -> Optional[int]:
    """The smallest N ≤ 360 with every direction (rad) on the grid 2πk/N, else None."""
    for n in range(1, MAX_DIRECTIONS + 1):
        step = 2 * math.pi / n
        if all(abs(d / step - round(d / step)) * step <= DIRECTION_TOL for d in directions):
            return n
    return None


def _unpack_resources(meta: dict, tmp: Path) -> Optional[Path]:
    """The resources/ of the FMU named in the table's metadata, unpacked under `tmp`; None
    without that FMU."""
    fmu = meta.get("fmu")
    if not (fmu and Path(fmu).is_file()):
        return None
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            if name.startswith("resources/") and not name.endswith("/"):
                z.extract(name, tmp)
    return tmp / "resources"


def _scenario_file(scenario: str, resources: Optional[Path]) -> Optional[Path]:
    p = Path(scenario)
    if p.is_absolute():
        return p if p.is_file() else None
    if resources is not None and (resources / scenario).is_file():
        return resources / scenario
    return p if p.is_file() else None


def _robot_args(resources: Optional[Path]) -> List[str]:
    """For a RobotDcm FMU's resources (its robot.txt), `--urdf-robot DESCRIPTION --robot-path
    robot-data`: J_max under that robot's tree-controller margins, as the FMU runs it."""
    from .fmu_case import robot_txt_description

    if resources is None or not (resources / "robot.txt").is_file():
        return []
    description = robot_txt_description((resources / "robot.txt").read_text(encoding="utf-8"))
    if description is None:
        return []
    return ["--urdf-robot", str(resources / description), "--robot-path", str(resources / "robot-data")]


def limits(rows: List[dict], meta: dict) -> Limits:
    """J_max at every (onset, direction) of the push rows of a sweep (see the module docs)."""
    pushes = push_rows(rows)
    if not pushes:
        return Limits(note="no push cases")
    scenarios = sorted({r["scenario"] for r in pushes})
    seeds = sorted({int(r["planner_seed"]) for r in pushes})
    if len(scenarios) != 1 or len(seeds) != 1:
        return Limits(note=f"J_max not computed: the push cases use {len(scenarios)} scenarios and {len(seeds)} planner seeds, expected one of each")
    cli, why = cli_binary()
    if cli is None:
        return Limits(note=f"J_max not computed: {why}")
    onsets = sorted({r["push_onset_s"] for r in pushes})
    directions = sorted({r["push_direction_rad"] for r in pushes})
    n = uniform_count([d % (2 * math.pi) for d in directions])
    if n is None:
        return Limits(note="J_max not computed: the push directions are not evenly spaced (mcdcm capture --directions N)")
    with tempfile.TemporaryDirectory(prefix="mcdcm-sweep-capture-") as d:
        tmp = Path(d)
        resources = _unpack_resources(meta, tmp)
        scenario = _scenario_file(scenarios[0], resources)
        if scenario is None:
            return Limits(note=f"J_max not computed: {scenarios[0]} not found (in the FMU's resources/ or the current folder)")
        out = tmp / "capture.json"
        args = [cli, "capture", str(scenario), "--t", ",".join(repr(float(t)) for t in onsets), "--directions", str(n), "--json", str(out), "-q"]
        if seeds[0] >= 0:
            args += ["--seed", str(seeds[0])]
        args += _robot_args(resources)
        try:
            done = subprocess.run(args, capture_output=True, text=True, timeout=TIMEOUT_S)
        except (OSError, subprocess.TimeoutExpired) as e:
            return Limits(note=f"J_max not computed: {cli} capture: {e}")
        if done.returncode != 0:
            last = (done.stderr.strip().splitlines() or [""])[-1]
            return Limits(note=f"J_max not computed: mcdcm capture exited {done.returncode}: {last}")
        capture = json.loads(out.read_text())
    by_point = {}
    for rec in capture["records"]:
        k = round(rec["direction"] * n / (2 * math.pi)) % n
        by_point[(rec["t"], k)] = rec["j_max"]
    values = {}
    for t in onsets:
        for dr in directions:
            k = round((dr % (2 * math.pi)) * n / (2 * math.pi)) % n
            if (t, k) in by_point:
                values[(t, dr)] = by_point[(t, k)]
    m = capture["margins"]
    note = (
        f"J_max (N·s): mcdcm capture {scenarios[0]}, seed {capture['seed']}, at each onset on the plan's "
        f"ξ_d; the controller's contact limits (CoP boxes {1e3 * m['cop_margin']:g} mm in, μ × {m['friction_scale']:g}, "
        f"hands × {m['hand_friction_scale']:g} more); ratio = largest recovered / J_max."
    )
    return Limits(values, note)
