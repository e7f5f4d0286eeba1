"""One case on an fmpy ``FMU2Slave`` of ``MultiContactDcm.fmu`` (TORO) or of a robot's
``RobotDcm`` FMU (a URDF robot, packed by ``mcdcm-fmu-package --robot``), ``plant = internal``.
Both give the variables below with the same names and meaning (``metrics.*`` and
``retiming.*`` are one table, ``mcdcm_fmi2::outputs``), and both compute the tick at a
communication point k h from the state the doSteps before it left, so the loop is one.

Each process keeps one instance per unpacked FMU, created on its first case and reused with
fmi2Reset between cases (the FMU keeps its plan across Reset, so a worker plans once). A case:

1. fmi2SetupExperiment(0, no stop time), fmi2EnterInitializationMode, the case's parameters
   (``scenario``, ``seed``, ``controlPeriod``, ``plant.friction``, ``plant.massScale``,
   ``plant.comOffset.*``, ``calibrate``; only those the case sets), fmi2ExitInitializationMode, which runs
   tick 0;
2. ticks 0 … n − 1 of h = controlPeriod, as `mcdcm run` runs them: n = round(t_stop / h), with
   t_stop the case's ``stop_time_s`` or, by default, `mcdcm run`'s: the case's own plan
   duration (the FMU's ``total``, read after initialization) + 1 s, and with a push at least
   5 s after its end (:func:`default_stop_time`) — and then, as `mcdcm run`, longer by the
   plan clock's delay (``retiming.delay``, read after every tick: the run ends once it has run
   n + ⌈delay / h⌉ ticks, so a case whose clock waited before a lift-off runs the whole plan;
   an explicit ``stop_time_s`` is not extended); the doStep from
   (k − 1) h to k h runs tick k, so n − 1 doSteps. The push of impulse J (N·s), direction θ
   (rad) and duration T (s) is the force F = J / T (cos θ, sin θ, 0) (N) on ``push.fx``,
   ``push.fy``, ``push.fz`` on the ticks of :func:`push_ticks` (`mcdcm run --push`'s ticks), set
   before the doStep that runs the plant step of the push's first tick and reset to 0 before
   the one of the tick after its last: for MultiContactDcm the doStep into k h, which runs tick
   k whole (before fmi2ExitInitializationMode for tick 0); for RobotDcm the doStep from k h on,
   which steps its tree after the tick computed at k h; the run stops after the first tick at
   which ``fallen`` is true;
3. the ``metrics.*`` outputs are read (the same numbers as `mcdcm run`'s summary.json), then
   fmi2Terminate and, before the next case, fmi2Reset.

Any failure (an fmi2 call returning fmi2Error/fmi2Fatal, which fmpy raises, or any other
exception) gives a row whose ``error`` is the message followed by the FMU's log lines of that
case; the instance is then freed and a new one is made for the next case.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import time
import zipfile
from ctypes import byref
from pathlib import Path
from typing import Dict, List, Optional

from .cases import Case

# Outputs read at the end of a case → result columns (SI units).
METRICS = {
    "metrics.comRms": "com_rms_m",
    "metrics.comMax": "com_max_m",
    "metrics.finalComError": "final_com_error_m",
    "metrics.maxTilt": "max_tilt_rad",
    "metrics.footSlip": "foot_slip_m",
    "metrics.handSlip": "hand_slip_m",
    "metrics.fallTime": "fall_time_s",
}
PUSH = ("push.fx", "push.fy", "push.fz")
DELAY = "retiming.delay"  # s: how far the plan clock lags behind the time after a tick
MODEL = {
    "friction": "plant.friction",
    "mass_scale": "plant.massScale",
    "com_offset_x_m": "plant.comOffset.x",
    "com_offset_y_m": "plant.comOffset.y",
    "com_offset_z_m": "plant.comOffset.z",
}
RESULT_FIELDS = [
    "fallen",
    "fall_time_s",
    "com_rms_m",
    "com_max_m",
    "final_com_error_m",
    "max_tilt_rad",
    "foot_slip_m",
    "hand_slip_m",
    "sim_time_s",
    "run_stop_time_s",
    "retiming_delay_s",
    "run_time_s",
    "worker",
    "error",
]
MAX_LOG_LINES = 40
SETTLE_TIME_S = 1.0  # `mcdcm run`'s settle time after the plan (SimOptions::settle_time)
AFTER_PUSH_S = 5.0  # `mcdcm run --push` runs at least this long after the push (cli/src/run.rs)
CALIBRATION_S = 4.0  # the standing calibration before the plan (mcdcm_sim::Calibration::DURATION)
CALIBRATE = "calibrate"  # the FMU's Boolean parameter
TICK_EPS = 1e-6  # ticks; crates/sim/src/push.rs, TICK_EPS


def push_ticks(onset_s: float, duration_s: float, h: float) -> range:
    """The ticks k (t_k = k h) a push on [onset, onset + duration) acts on: k_on <= k < k_off,
    k_on = ceil(onset / h - eps), k_off = ceil((onset + duration) / h - eps), eps = 1e-6 — the
    one definition, `Push::ticks` in crates/sim/src/push.rs, written out again here."""
    def tick(t: float) -> int:
        return max(int(math.ceil(t / h - TICK_EPS)), 0)

    return range(tick(onset_s), tick(onset_s + duration_s))


def default_stop_time(total_s: float, case: Case) -> float:
    """`mcdcm run`'s stop time for the case: the plan's duration + the settle time, max(1 s,
    5 s after the end of the push − the plan's duration), + the calibration's 4 s when the case
    calibrates (the push's times are run times) — the same floating-point operations as
    crates/cli/src/run.rs and `ClosedLoop::new`, so the same tick count."""
    cal = CALIBRATION_S if case.calibrate else 0.0
    settle = SETTLE_TIME_S
    if case.has_push():
        settle = max(settle, (case.push_onset_s + case.push_duration_s) + AFTER_PUSH_S - total_s - cal)
    return total_s + settle + cal


def run_ticks(stop_time_s: float, h: float) -> int:
    """The number of ticks of a run to `stop_time_s`: t_stop / h rounded half away from zero
    (Rust's f64::round), as `mcdcm run` counts the ticks to the plan's end + its settle time."""
    return int(math.floor(stop_time_s / h + 0.5))


def extra_ticks(delay_s: float, h: float) -> int:
    """The ticks `mcdcm run` adds for the plan clock's delay: ⌈delay / h⌉, the same float
    operations as `ClosedLoop::total_ticks` (crates/sim/src/closed_loop.rs)."""
    return int(math.ceil(delay_s / h))


def required_variables(cases: List[Case]) -> List[str]:
    """The FMU variables the cases need: the metrics always, the push inputs and the model
    parameters when some case sets them."""
    need = ["fallen", "controlPeriod", "scenario", "seed", "total", DELAY] + list(METRICS)
    if any(c.has_push() for c in cases):
        need += list(PUSH)
    if any(c.calibrate for c in cases):
        need.append(CALIBRATE)
    for field, var in MODEL.items():
        if any(math.isfinite(getattr(c, field)) for c in cases):
            need.append(var)
    return need


class MissingVariables(Exception):
    """The FMU lacks variables the sweep needs."""

    def __init__(self, fmu: str, missing: List[str]):
        self.fmu = fmu
        self.missing = missing
        super().__init__(
            f"{fmu} lacks the variable(s) {', '.join(missing)} that this sweep needs: it is an "
            "FMU from before them (MultiContactDcm's perturbation inputs and metrics outputs "
            "came with issue 15, retiming.delay with issue 23; RobotDcm's seed, metrics and "
            "retiming with issue 24); build the current one with `cargo run --release -p "
            "mcdcm-fmu --bin mcdcm-fmu-package` (target/fmu/MultiContactDcm.fmu; add "
            "`-- --robot scenarios/robots/<name>.yaml` for a URDF robot's RobotDcm_<name>.fmu)"
        )


def check_variables(fmu: str, cases: List[Case]) -> None:
    """Raises MissingVariables when the FMU (a .fmu file or an unpacked folder) lacks a
    variable the cases need."""
    from fmpy import read_model_description

    md = read_model_description(str(fmu))
    names = {v.name for v in md.modelVariables}
    missing = [v for v in required_variables(cases) if v not in names]
    if missing:
        raise MissingVariables(str(fmu), missing)


TORO_FMU = "MultiContactDcm"  # modelIdentifier of TORO's FMU
ROBOT_FMU = "RobotDcm"  # modelIdentifier of a URDF robot's FMU


class WrongFmu(Exception):
    """The FMU is neither MultiContactDcm nor a RobotDcm with its robot file."""


def robot_txt_description(text: str) -> Optional[str]:
    """The `description:` of a RobotDcm FMU's resources/robot.txt text (the robot description
    it was packed for, relative to resources/), or None when it names none."""
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "description":
            return value.strip()
    return None


def fmu_robot(fmu) -> Optional[str]:
    """The robot description a RobotDcm FMU (a .fmu file or an unpacked folder) was packed for,
    as its resources/robot.txt names it (``scenarios/robots/g1.yaml``); None for
    MultiContactDcm, whose robot is TORO. Another FMU is WrongFmu."""
    from fmpy import read_model_description

    ident = read_model_description(str(fmu)).coSimulation.modelIdentifier
    if ident == TORO_FMU:
        return None
    if ident != ROBOT_FMU:
        raise WrongFmu(f"{fmu} is the FMU {ident!r}: the sweeps run {TORO_FMU} or {ROBOT_FMU}")
    p = Path(fmu)
    try:
        if p.is_dir():
            text = (p / "resources" / "robot.txt").read_text(encoding="utf-8")
        else:
            with zipfile.ZipFile(p) as z:
                text = z.read("resources/robot.txt").decode("utf-8")
    except (OSError, KeyError) as e:
        raise WrongFmu(f"{fmu} is {ROBOT_FMU} without resources/robot.txt: {e}") from None
    description = robot_txt_description(text)
    if description is None:
        raise WrongFmu(f"{fmu}: resources/robot.txt names no description")
    return description


def _same_path(a: str, b: str) -> bool:
    return os.path.normpath(a) == os.path.normpath(b)


def check_robot(fmu, sweep) -> None:
    """Raises SweepError (the sweep file's `robot` line) when the FMU is not the one of the
    sweep's robot: RobotDcm packed for that description, or MultiContactDcm when the file names
    no robot. A G1 scenario on TORO's FMU would plan G1's model and run TORO's plant."""
    from .sweepfile import SweepError

    packed = fmu_robot(fmu)
    if sweep.robot is None and packed is not None:
        raise SweepError(
            sweep.path, 1, "robot",
            f"missing: the FMU {fmu} is {ROBOT_FMU} packed for {packed}; a sweep of that robot "
            f"says so with `robot: {packed}` (without it the sweep is TORO's, {TORO_FMU}.fmu)")
    if sweep.robot is not None and (packed is None or not _same_path(packed, sweep.robot)):
        what = f"{TORO_FMU} (TORO)" if packed is None else f"{ROBOT_FMU} packed for {packed}"
        raise SweepError(
            sweep.path, sweep.robot_line, "robot",
            f"the FMU {fmu} is {what}, not {sweep.robot}'s: pack it with `cargo run --release "
            f"-p mcdcm-fmu --bin mcdcm-fmu-package -- --robot {sweep.robot}`")


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def unpack_dir(sha: str) -> Path:
    """Where a process unpacks the FMU with this SHA-256 (one folder per FMU content)."""
    return Path(tempfile.gettempdir()) / f"mcdcm-sweep-fmu-{sha[:24]}"


def unpack(data: bytes, sha: Optional[str] = None) -> Path:
    """Unpacks the FMU bytes into unpack_dir(sha) once per machine (atomic: a temporary folder
    renamed into place) and returns the folder."""
    sha = sha or sha256_bytes(data)
    target = unpack_dir(sha)
    if (target / "modelDescription.xml").is_file():
        return target
    if sha256_bytes(data) != sha:
        raise ValueError("the FMU's bytes do not match its SHA-256")
    tmp = Path(tempfile.mkdtemp(prefix=target.name + ".", dir=target.parent))
    try:
        fmu_file = tmp / "model.fmu"
        fmu_file.write_bytes(data)
        with zipfile.ZipFile(fmu_file) as z:
            z.extractall(tmp / "x")
        os.rename(tmp / "x", target)
    except OSError:
        if not (target / "modelDescription.xml").is_file():
            raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return target


class _Log:
    def __init__(self):
        self.lines: List[str] = []

    def __call__(self, env, name, status, category, message):
        label = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
        s = label[status] if 0 <= status < len(label) else str(status)
        cat = (category or b"").decode("utf-8", "replace")
        self.lines.append(f"[{s}] {cat}: {(message or b'').decode('utf-8', 'replace')}")


# fmpy's native logger proxy formats the FMU's variadic message and calls one Python function
# per callbacks struct; the instance's log is found through componentEnvironment.
_LOGS: Dict[int, _Log] = {}
_DISPATCH = None


def _callbacks(log: _Log):
    global _DISPATCH
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    if _DISPATCH is None:

        def dispatch(env, name, status, category, message):
            target = _LOGS.get(env or 0)
            if target is not None:
                target(env, name, status, category, message)

        _DISPATCH = fmi2CallbackLoggerTYPE(dispatch)
    key = max(_LOGS, default=0) + 1
    _LOGS[key] = log
    cb = fmi2CallbackFunctions()
    cb.logger = _DISPATCH
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    cb.componentEnvironment = key
    addLoggerProxy(byref(cb))
    return key, cb


class FmuInstance:
    """One FMU2Slave of an unpacked MultiContactDcm.fmu or RobotDcm FMU and the value references it needs."""

    def __init__(self, unzipped: Path):
        from fmpy import read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.unzipped = Path(unzipped)
        md = read_model_description(str(self.unzipped))
        self.vars = {v.name: v for v in md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self.default_h = float(self.vars["controlPeriod"].start)
        # Which doStep carries tick k's plant step, and so the push of tick k: MultiContactDcm's
        # doStep from (k - 1) h to k h runs tick k whole (controller and plant), RobotDcm
        # computes tick k's controller at the point k h and steps its tree in the doStep from
        # k h on. The force is set before that doStep.
        self.push_lead = 1 if md.coSimulation.modelIdentifier == TORO_FMU else 0
        self.log = _Log()
        self._key, self._cb = _callbacks(self.log)
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(self.unzipped),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="mcdcm-sweep",
        )
        self.fmu.instantiate(callbacks=self._cb, loggingOn=True)
        self.needs_reset = False

    def _missing(self, names) -> None:
        missing = [n for n in names if n not in self.vr]
        if missing:
            raise MissingVariables(str(self.unzipped), missing)

    def run(self, case: Case) -> dict:
        """Runs the case; returns the result fields but run_time_s, worker and error."""
        f = self.fmu
        self._missing(required_variables([case]))
        if self.needs_reset:
            f.reset()
        self.needs_reset = True
        self.log.lines.clear()
        h = case.control_period_s if math.isfinite(case.control_period_s) else self.default_h
        ticks = None
        force = (0.0, 0.0, 0.0)
        push_vr = []
        if case.has_push():
            push_vr = [self.vr[v] for v in PUSH]
            ticks = push_ticks(case.push_onset_s, case.push_duration_s, h)
            mag = case.push_impulse_Ns / case.push_duration_s
            force = (mag * math.cos(case.push_direction_rad), mag * math.sin(case.push_direction_rad), 0.0)
            if len(ticks) == 0:
                raise ValueError(
                    f"the push at {case.push_onset_s} s for {case.push_duration_s} s starts and "
                    f"ends between two ticks of {h} s: it would act on none")
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.setString([self.vr["scenario"]], [case.scenario])
        f.setInteger([self.vr["seed"]], [int(case.planner_seed)])
        if math.isfinite(case.control_period_s):
            f.setReal([self.vr["controlPeriod"]], [h])
        for field, var in MODEL.items():
            v = getattr(case, field)
            if math.isfinite(v):
                f.setReal([self.vr[var]], [v])
        if case.calibrate:
            f.setBoolean([self.vr[CALIBRATE]], [True])
        lead = self.push_lead
        if ticks is not None and ticks.start == 0 and lead:
            f.setReal(push_vr, list(force))  # tick 0 runs in fmi2ExitInitializationMode
        f.exitInitializationMode()
        explicit = math.isfinite(case.stop_time_s)
        if explicit:
            stop = case.stop_time_s
        else:
            stop = default_stop_time(f.getReal([self.vr["total"]])[0], case)
        n = max(run_ticks(stop, h), 1)

        fallen_vr = [self.vr["fallen"]]
        delay_vr = [self.vr[DELAY]]
        fallen = bool(f.getBoolean(fallen_vr)[0])
        delay = f.getReal(delay_vr)[0]
        k = 0  # the last tick run
        while k + 1 < n + (0 if explicit else extra_ticks(delay, h)) and not fallen:
            if ticks is not None and k + lead == ticks.start:
                f.setReal(push_vr, list(force))
            elif ticks is not None and k + lead == ticks.stop:
                f.setReal(push_vr, [0.0, 0.0, 0.0])
            f.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            k += 1
            fallen = bool(f.getBoolean(fallen_vr)[0])
            delay = f.getReal(delay_vr)[0]
        values = f.getReal([self.vr[v] for v in METRICS])
        f.terminate()
        row = {col: float(v) for col, v in zip(METRICS.values(), values)}
        row["fallen"] = fallen
        if row["fall_time_s"] < 0:
            row["fall_time_s"] = float("nan")
        row["sim_time_s"] = (k + 1) * h  # ticks 0..=k, each of h: summary.json's simulated_s
        row["run_stop_time_s"] = stop
        row["retiming_delay_s"] = float(delay)
        return row

    def free(self) -> None:
        try:
            self.fmu.freeInstance()
        except Exception:
            pass
        _LOGS.pop(self._key, None)


# One instance per unpacked FMU in this process (a Dask worker runs one task at a time).
_INSTANCES: Dict[str, FmuInstance] = {}


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except Exception:
        return f"local:{os.getpid()}"


def empty_result() -> dict:
    nan = float("nan")
    row = {k: nan for k in RESULT_FIELDS}
    row["fallen"] = False
    row["worker"] = ""
    row["error"] = ""
    return row


def error_row(case: Case, message: str, worker: str = "", run_time_s: float = float("nan")) -> dict:
    """The row of a case that could not be run: its parameters, NaN metrics and the error."""
    row = case.params()
    row.update(empty_result())
    row["error"] = message or "unknown error"
    row["worker"] = worker
    row["run_time_s"] = run_time_s
    return row


def run_case(case: Case, unzipped) -> dict:
    """Runs one case on this process's cached instance of the unpacked FMU; never raises."""
    t0 = time.perf_counter()
    key = str(unzipped)
    inst = _INSTANCES.get(key)
    try:
        if inst is None:
            inst = FmuInstance(Path(unzipped))
            _INSTANCES[key] = inst
        result = inst.run(case)
    except BaseException as e:
        if isinstance(e, KeyboardInterrupt):
            raise
        log = inst.log.lines[-MAX_LOG_LINES:] if inst is not None else []
        message = f"{type(e).__name__}: {e}"
        if log:
            message += "\n" + "\n".join(log)
        if inst is not None:
            inst.free()
            _INSTANCES.pop(key, None)
        return error_row(case, message, _worker_name(), time.perf_counter() - t0)
    row = case.params()
    row.update(empty_result())
    row.update(result)
    row["run_time_s"] = time.perf_counter() - t0
    row["worker"] = _worker_name()
    return row


def free_instances() -> None:
    """Frees this process's cached instances."""
    for inst in list(_INSTANCES.values()):
        inst.free()
    _INSTANCES.clear()
