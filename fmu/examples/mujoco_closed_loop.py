"""MuJoCo as the robot, the FMU as its whole-body controller.

fmpy instantiates MultiContactDcm with `plant = joints` (Enumeration value 3) and a scenario;
MuJoCo steps the robot exported by `mcdcm export` (MJCF, docs/robot-export.md) at 1 kHz from its
keyframe `init`. Each millisecond:

    MuJoCo's state -> sensor.* (base pose, quaternion w,x,y,z, world linear velocity of the torso
    origin, world angular velocity; joints) -> fmi2DoStep(1 ms) -> tau.* -> data.ctrl -> mj_step

MuJoCo's free joint gives the linear velocity in world axes and the angular velocity in the
torso's own axes: the latter is rotated into world axes before it is set. The metrics are
computed from MuJoCo's own data with the definitions of `summary.json` (docs/run-format.md).

    python fmu/examples/mujoco_closed_loop.py [--fmu PATH] [--scenario scenarios/wall_lean.yaml]
        [--csv out.csv] [--plot out.png | --no-plot] [--summary out.json] [--bench] [--stop T]
        [--mass-scale S] [--com-offset X,Y,Z] [--calibrate]

The FMU path is `--fmu`, else $MCDCM_FMU, else target/fmu/MultiContactDcm.fmu; the `mcdcm`
binary (for the export) is $MCDCM_CLI, else target/release/mcdcm, else `mcdcm` on PATH.

The CSV, then the summary (with the `--bench` figures) are written before the plot is drawn;
without matplotlib the run says how to install it and ends as it would have (exit 0, or 3 if
the robot fell), everything but the plot written. Progress goes to stderr: on a terminal a bar,
otherwise a line at each tenth of the steps.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = Path(__file__).resolve().parents[2]
LIMBS = ["foot_r", "foot_l", "hand_r", "hand_l"]
JOINTS = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"]
JOINT_NAMES = [f"{l}_{j}" for l in LIMBS for j in JOINTS]
AXES = ["x", "y", "z"]
PLANT_JOINTS = 3  # PlantInterface: 1 internal, 2 com, 3 joints
DT = 1e-3
CONTACT_THRESHOLD = 10.0  # N, as summary.json
FALL_TILT = math.radians(30.0)
FALL_COM_ERROR = 0.3  # m
EVENT_WINDOW = 0.5  # s: a measured event matches a planned one within this
CALIBRATION_S = 4.0  # s before the plan with the FMU's `calibrate` (mcdcm_sim::Calibration)
MATPLOTLIB_TESTED = "3.11.2"  # the version tests/run installs


def cli_binary():
    env = os.environ.get("MCDCM_CLI")
    if env:
        return env
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    exe = target / "release" / "mcdcm"
    if exe.is_file():
        return str(exe)
    return shutil.which("mcdcm") or "mcdcm"


def export_mjcf(scenario, path):
    """`mcdcm export SCENARIO --mjcf PATH`: the robot, the scenario's environment, keyframe init."""
    subprocess.run([cli_binary(), "export", str(scenario), "--mjcf", str(path), "-q"], check=True)


class Fmu:
    """The FMU with its variables by name."""

    def __init__(self, path, scenario, plant=PLANT_JOINTS, name="controller", calibrate=False):
        self.dir = extract(str(path), unzipdir=tempfile.mkdtemp(prefix="mcdcm_fmu_"))
        md = read_model_description(self.dir)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.type = {v.name: v.type for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=False)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setString([self.vr["scenario"]], [str(scenario)])
        self.fmu.setInteger([self.vr["plant"]], [plant])
        if calibrate:
            # The standing calibration: 4 s of torso bow before the plan (docs/run-format.md).
            self.fmu.setBoolean([self.vr["calibrate"]], [True])
        self.fmu.exitInitializationMode()
        self.sensor_vr = (
            [self.vr[f"sensor.base.p.{a}"] for a in AXES]
            + [self.vr[f"sensor.base.q.{c}"] for c in "wxyz"]
            + [self.vr[f"sensor.base.v.{a}"] for a in AXES]
            + [self.vr[f"sensor.base.omega.{a}"] for a in AXES]
            + [self.vr[f"sensor.q.{l}.{j}"] for l in LIMBS for j in JOINTS]
            + [self.vr[f"sensor.qd.{l}.{j}"] for l in LIMBS for j in JOINTS]
        ) if plant == PLANT_JOINTS else []
        self.tau_vr = [self.vr[f"tau.{l}.{j}"] for l in LIMBS for j in JOINTS]
        self.ref_vr = [self.vr[f"x_d.{a}"] for a in AXES]
        self.active_vr = [self.vr[f"{l}.active"] for l in LIMBS]

    def reals(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def free(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()
            shutil.rmtree(self.dir, ignore_errors=True)


def load_model(mjcf, mass_scale=1.0, com_offset=(0.0, 0.0, 0.0)):
    """The MuJoCo model of `mjcf` and its data, every body's mass and inertia times
    `mass_scale` and the torso's centre of mass moved by `com_offset` (m, torso frame, as
    `mcdcm run --com-offset`): model errors MuJoCo's robot has and the controller is not told of
    (the world body has none)."""
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    moved = any(c != 0.0 for c in com_offset)
    if mass_scale != 1.0:
        m.body_mass[:] *= mass_scale
        m.body_inertia[:] *= mass_scale
    if moved:
        torso = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
        m.body_ipos[torso] += np.asarray(com_offset, dtype=float)
    d = mujoco.MjData(m)
    if mass_scale != 1.0 or moved:
        mujoco.mj_setConst(m, d)
    return m, d


class Robot:
    """The MuJoCo model and the addresses the loop needs."""

    def __init__(self, mjcf, mass_scale=1.0, com_offset=(0.0, 0.0, 0.0)):
        self.m, self.d = load_model(mjcf, mass_scale, com_offset)
        m = self.m
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in JOINT_NAMES]
        self.qadr = np.array([m.jnt_qposadr[i] for i in jid])
        self.dadr = np.array([m.jnt_dofadr[i] for i in jid])
        self.act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in JOINT_NAMES])
        self.torso = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "torso")
        self.ee = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{l}_gamma3_link") for l in LIMBS]
        self.sole = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{l}_sole") for l in LIMBS]
        self.key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "init")
        mujoco.mj_resetDataKeyframe(m, self.d, self.key)
        mujoco.mj_forward(m, self.d)
        self._force = np.zeros(6)

    def sensors(self):
        """sensor.* values: base p, q (w,x,y,z), v (world), omega (world), joints q, qd."""
        d = self.d
        quat = d.qpos[3:7].copy()
        omega = np.zeros(3)
        mujoco.mju_rotVecQuat(omega, d.qvel[3:6], quat)  # body axes -> world axes
        return np.concatenate([d.qpos[0:3], quat, d.qvel[0:3], omega,
                               d.qpos[self.qadr], d.qvel[self.dadr]])

    def normal_forces(self):
        """Normal force on each limb's contact box (N), summed over its contact points."""
        fn = np.zeros(len(LIMBS))
        d = self.d
        for i in range(d.ncon):
            c = d.contact[i]
            for l, g in enumerate(self.sole):
                if g in (c.geom1, c.geom2):
                    mujoco.mj_contactForce(self.m, d, i, self._force)
                    fn[l] += self._force[0]
        return fn

    def tilt(self):
        return math.acos(max(-1.0, min(1.0, self.d.xmat[self.torso][8])))


class Metrics:
    """summary.json's definitions (docs/run-format.md) on MuJoCo's data."""

    def __init__(self, active0):
        self.errors = []
        self.max_tilt = 0.0
        self.fallen = False
        self.fall_time = None
        self.slip = [0.0] * len(LIMBS)
        self.hold_start = [None] * len(LIMBS)
        self.planned_prev = list(active0)
        self.measured_prev = [False] * len(LIMBS)
        self.planned_events = []  # (limb, kind, t)
        self.measured_events = []

    def tick(self, t, com, x_d, tilt, active, fn, ee_pos, ee_z):
        e = float(np.linalg.norm(com - x_d))
        self.errors.append(e)
        self.max_tilt = max(self.max_tilt, tilt)
        if not self.fallen and (tilt > FALL_TILT or e > FALL_COM_ERROR):
            self.fallen, self.fall_time = True, t
        for l in range(len(LIMBS)):
            measured = fn[l] > CONTACT_THRESHOLD
            if active[l] != self.planned_prev[l]:
                self.planned_events.append((l, "touch-down" if active[l] else "lift-off", t))
            if measured != self.measured_prev[l]:
                self.measured_events.append((l, "touch-down" if measured else "lift-off", t))
            self.planned_prev[l], self.measured_prev[l] = active[l], measured
            if active[l] and measured:
                if self.hold_start[l] is None:
                    self.hold_start[l] = (ee_pos[l].copy(), ee_z[l].copy())
                p0, n = self.hold_start[l]
                dp = ee_pos[l] - p0
                self.slip[l] = max(self.slip[l], float(np.linalg.norm(dp - np.dot(dp, n) * n)))
            else:
                self.hold_start[l] = None

    def summary(self, scenario):
        errs = np.array(self.errors)
        timing = []
        missed = 0
        for l, kind, t in self.planned_events:
            near = [abs(tm - t) for lm, km, tm in self.measured_events
                    if lm == l and km == kind and abs(tm - t) <= EVENT_WINDOW]
            if near:
                timing.append(min(near))
            else:
                missed += 1
        return {
            "scenario": str(scenario),
            "plant": "mujoco " + mujoco.__version__,
            "fallen": self.fallen,
            "fall_time_s": self.fall_time,
            "com_rms_m": float(np.sqrt(np.mean(errs ** 2))),
            "com_max_m": float(errs.max()),
            "final_com_error_m": float(errs[-1]),
            "max_torso_tilt_deg": math.degrees(self.max_tilt),
            "max_foot_slip_m": max(self.slip[0], self.slip[1]),
            "max_hand_slip_m": max(self.slip[2], self.slip[3]),
            "contact_timing_error_s": max(timing) if timing else None,
            "contact_events_planned": len(self.planned_events),
            "contact_events_missed": missed,
            "ticks": len(errs),
            "contact_threshold_n": CONTACT_THRESHOLD,
        }


def _isatty(stream):
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


class Progress:
    """The loop's progress on stderr, in the style of `mcdcm run`: on a terminal (stdout and
    stderr both) a bar redrawn in place at each whole percent; otherwise a line of its own at
    each tenth of the steps, and a last one where an early stop (a fall) ended the run."""

    def __init__(self, total, enabled, tty=None, stream=None):
        self.total, self.enabled = total, enabled and total > 0
        self.stream = sys.stderr if stream is None else stream
        self.tty = (_isatty(sys.stdout) and _isatty(self.stream)) if tty is None else tty
        self.t0 = time.perf_counter()
        self.shown = -1  # the last percent (terminal) or tenth (log) shown
        self.k = 0  # the last step shown

    def line(self, k, width):
        f = min(k / self.total, 1.0)
        filled = min(round(f * width), width)
        elapsed = time.perf_counter() - self.t0
        rate = f"{k / elapsed:.0f} steps/s" if elapsed > 0 else "- steps/s"
        return (f"simulate: [{'#' * filled}{' ' * (width - filled)}] {100 * f:5.1f}% "
                f"{k}/{self.total} steps (t = {k * DT:.2f} s), {elapsed:.1f} s, {rate}")

    def update(self, k):
        if not self.enabled:
            return
        if self.tty:
            pct = 100 * k // self.total
            if pct != self.shown:
                self.shown, self.k = pct, k
                self.stream.write("\r\x1b[2K" + self.line(k, 40))
                self.stream.flush()
        else:
            tenth = 10 * k // self.total
            if tenth > max(self.shown, 0):
                self.shown, self.k = tenth, k
                self.stream.write(self.line(k, 20) + "\n")
                self.stream.flush()

    def done(self, k):
        """After the last step `k`: ends the bar's line, or logs the step the run stopped at."""
        if not self.enabled:
            return
        if self.tty:
            if self.k != k:
                self.stream.write("\r\x1b[2K" + self.line(k, 40))
            self.stream.write("\n")
        elif self.k != k:
            self.stream.write(self.line(k, 20) + "\n")
        self.stream.flush()


def run(fmu_path, scenario, mjcf=None, stop=None, csv_path=None, show_progress=True, bench=False,
        mass_scale=1.0, com_offset=(0.0, 0.0, 0.0), calibrate=False):
    """Runs the loop and writes `csv_path` (if given) as soon as it ends; returns (summary dict,
    bench dict or None). Plotting is :func:`plot`'s, on that CSV. `mass_scale` multiplies every
    MuJoCo body's mass and inertia and `com_offset` moves its torso's CoM (m, torso frame; the
    controller keeps its model); `calibrate` sets the FMU's `calibrate` (the plan then starts at
    4 s and the run is 4 s longer)."""
    scenario = Path(scenario)
    work = Path(tempfile.mkdtemp(prefix="mcdcm_mujoco_"))
    if mjcf is None:
        mjcf = work / "toro.xml"
        export_mjcf(scenario.resolve() if scenario.exists() else scenario, mjcf)
    robot = Robot(mjcf, mass_scale, com_offset)
    fmu = Fmu(fmu_path, scenario if not scenario.exists() else scenario.resolve(),
              calibrate=calibrate)
    try:
        # The FMU's init.* posture and MuJoCo's keyframe init: the same start.
        init_names = ([f"init.base.p.{a}" for a in AXES] + [f"init.base.q.{c}" for c in "wxyz"]
                      + [f"init.q.{l}.{j}" for l in LIMBS for j in JOINTS])
        init = np.array(fmu.reals(init_names))
        key_qpos = np.concatenate([robot.m.key_qpos[robot.key][:7],
                                   robot.m.key_qpos[robot.key][robot.qadr]])
        init_diff = float(np.max(np.abs(init - key_qpos)))
        total = fmu.reals(["total"])[0]
        whole = total + 1.0 + (CALIBRATION_S if calibrate else 0.0)
        t_end = whole if stop is None else min(stop, whole)
        n = int(round(t_end / DT))
        active0 = [bool(a) for a in fmu.fmu.getBoolean(fmu.active_vr)]
        metrics = Metrics(active0)
        rows = []
        bar = Progress(n, show_progress)
        t_mj = t_fmu = 0.0
        m, d = robot.m, robot.d
        for k in range(n):
            t = k * DT
            sensors = robot.sensors()
            c0 = time.perf_counter()
            # The tick of t_k on the state at t_k: set sensor.*, read tau.* (and the
            # reference), then doStep commits that tick and moves to t_k + 1 ms.
            fmu.fmu.setReal(fmu.sensor_vr, list(sensors))
            tau = np.array(fmu.fmu.getReal(fmu.tau_vr))
            x_d = np.array(fmu.fmu.getReal(fmu.ref_vr))
            active = [bool(a) for a in fmu.fmu.getBoolean(fmu.active_vr)]
            fmu.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
            c1 = time.perf_counter()
            com = d.subtree_com[0].copy()
            fn = robot.normal_forces()
            ee_pos = [d.xpos[b].copy() for b in robot.ee]
            ee_z = [d.xmat[b].reshape(3, 3)[:, 2].copy() for b in robot.ee]
            metrics.tick(t, com, x_d, robot.tilt(), active, fn, ee_pos, ee_z)
            if csv_path is not None:
                rows.append(np.concatenate([[t], x_d, com, [robot.tilt()], fn, tau]))
            d.ctrl[robot.act] = tau
            c2 = time.perf_counter()
            mujoco.mj_step(m, d)
            c3 = time.perf_counter()
            t_fmu += c1 - c0
            t_mj += c3 - c2
            bar.update(k + 1)
            if metrics.fallen:
                break
        bar.done(len(metrics.errors))
        if csv_path is not None:
            header = (["t"] + [f"com_ref_{a}" for a in AXES] + [f"com_{a}" for a in AXES]
                      + ["torso_tilt"] + [f"{l}_fn" for l in LIMBS]
                      + [f"tau_{l}_{j}" for l in LIMBS for j in JOINTS])
            np.savetxt(csv_path, np.array(rows), delimiter=",", header=",".join(header),
                       comments="", fmt="%.17g")
        summary = metrics.summary(scenario)
        summary["simulated_s"] = len(metrics.errors) * DT
        summary["init_max_difference"] = init_diff
        summary["mujoco_mass_scale"] = mass_scale
        summary["mujoco_com_offset_m"] = [float(c) for c in com_offset]
        summary["calibrate"] = bool(calibrate)
        bench_result = None
        if bench:
            ticks = len(metrics.errors)
            bench_result = {
                "mj_step_us": 1e6 * t_mj / ticks,
                "fmu_joints_doStep_us": 1e6 * t_fmu / ticks,
                "fmu_internal_doStep_us": internal_step_us(fmu_path, scenario, min(ticks, 2000)),
            }
            bench_result["rapier_step_us_estimate"] = (
                bench_result["fmu_internal_doStep_us"] - bench_result["fmu_joints_doStep_us"])
            bench_result["rapier_step_us"] = rapier_step_us(scenario)
        return summary, bench_result
    finally:
        fmu.free()
        shutil.rmtree(work, ignore_errors=True)


def internal_step_us(fmu_path, scenario, ticks):
    """µs per doStep of the same FMU with the built-in rapier plant (controller + rapier step)."""
    fmu = Fmu(fmu_path, scenario if not Path(scenario).exists() else Path(scenario).resolve(),
              plant=1, name="internal")
    try:
        c0 = time.perf_counter()
        for k in range(ticks):
            fmu.fmu.doStep(currentCommunicationPoint=k * DT, communicationStepSize=DT)
        return 1e6 * (time.perf_counter() - c0) / ticks
    finally:
        fmu.free()


def rapier_step_us(scenario):
    """µs per 1 ms rapier plant step, timed inside the loop by `mcdcm bench --closed-loop-only`
    (its "plant µs" column, best of 3 runs of the same scenario); None when it cannot be run."""
    name = None
    for line in Path(scenario).read_text().splitlines():
        if line.startswith("name:"):
            name = line.split(":", 1)[1].strip()
    if name is None:
        return None
    out = subprocess.run([cli_binary(), "bench", "--closed-loop-only", str(scenario)],
                         capture_output=True, text=True)
    for line in out.stdout.splitlines():
        cols = line.split()
        if len(cols) >= 7 and cols[0] == name:
            return float(cols[5])
    return None


def plot(csv_path, png_path, summary):
    """Draws the CoM against its reference and the normal forces from the CSV into `png_path`;
    ImportError without matplotlib."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for i, a in enumerate(AXES):
        axes[i].plot(data["t"], data[f"com_ref_{a}"], label=f"x_d.{a} (FMU)")
        axes[i].plot(data["t"], data[f"com_{a}"], "--", label=f"CoM {a} (MuJoCo)")
        axes[i].set_ylabel(f"{a} (m)")
        axes[i].legend(loc="best", fontsize=8)
    for l in LIMBS:
        axes[3].plot(data["t"], data[f"{l}_fn"], label=l)
    axes[3].set_ylabel("normal force (N)")
    axes[3].set_xlabel("t (s)")
    axes[3].legend(loc="best", fontsize=8)
    fig.suptitle(f"{Path(summary['scenario']).stem} on MuJoCo: CoM RMS "
                 f"{1e3 * summary['com_rms_m']:.1f} mm, max {1e3 * summary['com_max_m']:.1f} mm")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--fmu", default=os.environ.get("MCDCM_FMU", str(REPO / "target" / "fmu" / "MultiContactDcm.fmu")))
    p.add_argument("--scenario", default="scenarios/step_over.yaml",
                   help="a path (exported with mcdcm export) or a name inside the FMU's resources/")
    p.add_argument("--mjcf", help="use this MJCF instead of exporting one")
    p.add_argument("--stop", type=float, help="stop time (s); default the plan + 1 s")
    p.add_argument("--csv", default="mujoco_closed_loop.csv")
    p.add_argument("--plot", default="mujoco_closed_loop.png", help="the plot (PNG, needs matplotlib)")
    p.add_argument("--no-plot", action="store_true", help="no plot")
    p.add_argument("--summary", default="mujoco_closed_loop.json")
    p.add_argument("--bench", action="store_true",
                   help="report µs per mj_step, per FMU joint-mode doStep, per internal-plant doStep and per rapier step (mcdcm bench --closed-loop-only)")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--mass-scale", type=float, default=1.0,
                   help="every MuJoCo body's mass and inertia times this (a model error the controller is not told of)")
    p.add_argument("--com-offset", default="0,0,0", metavar="X,Y,Z",
                   help="move the MuJoCo torso's centre of mass by this (m, torso frame; a model error the controller is not told of)")
    p.add_argument("--calibrate", action="store_true",
                   help="the FMU's standing calibration: 4 s of torso bow before the plan, which finds a vertical CoM offset")
    a = p.parse_args()
    if not (0.5 <= a.mass_scale <= 2.0):
        p.error(f"--mass-scale {a.mass_scale}: expected a factor in [0.5, 2]")
    try:
        com_offset = tuple(float(c) for c in a.com_offset.split(","))
    except ValueError:
        com_offset = ()
    if len(com_offset) != 3 or not all(math.isfinite(c) and abs(c) <= 0.1 for c in com_offset):
        p.error(f"--com-offset {a.com_offset}: expected three numbers X,Y,Z within ±0.1 m")
    summary, bench = run(a.fmu, a.scenario, a.mjcf, a.stop, a.csv, not a.quiet, a.bench,
                         a.mass_scale, com_offset, a.calibrate)
    if bench:
        summary["bench"] = bench
    Path(a.summary).write_text(json.dumps(summary, indent=2))
    print(json.dumps(summary, indent=2))
    if not a.no_plot:
        try:
            plot(a.csv, a.plot, summary)
        except ImportError as e:  # matplotlib (or a package it needs) is missing
            print(f"mujoco_closed_loop.py: no plot ({e}): install matplotlib with "
                  f"`pip install matplotlib=={MATPLOTLIB_TESTED}` (the tested version), or pass "
                  f"--no-plot; {a.csv} and {a.summary} are written", file=sys.stderr)
    return 3 if summary["fallen"] else 0


if __name__ == "__main__":
    sys.exit(main())
