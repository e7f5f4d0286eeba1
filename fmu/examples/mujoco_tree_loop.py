"""MuJoCo as a URDF humanoid, the RobotDcm FMU as its planner and whole-body controller.

The robot FMU (`mcdcm-fmu-package --robot scenarios/robots/g1.yaml` writes
`RobotDcm_g1.fmu`), with `plant = joints`, plans its `scenario` at initialization; MuJoCo steps the robot's tree as
`mcdcm export SCENARIO --urdf-robot DESCRIPTION --mjcf` writes it (the scenario's environment,
only the soles and palms touching it, the rapier tree plant's joint armature and damping) at
1 kHz from its keyframe `init`, which is the FMU's `init.*`. Each millisecond:

    MuJoCo's state -> sensor.* (base link pose, quaternion w,x,y,z, world linear velocity of its
    origin, world angular velocity; sensor.q.<joint>, sensor.qd.<joint>) -> tau.<joint> ->
    data.ctrl -> fmi2DoStep(1 ms) -> mj_step

The free joint's angular velocity is in the base's own axes and is rotated into world axes.
The metrics are summary.json's definitions (docs/run-format.md) on MuJoCo's data: the CoM is
MuJoCo's, the reference the FMU's x_d, the tilt the FMU's torso.tilt, the slips those of the
`<limb>_contact` boxes.

    python fmu/examples/mujoco_tree_loop.py --fmu RobotDcm_g1.fmu --robot scenarios/robots/g1.yaml
        [--scenario scenarios/g1/wall_lean.yaml] [--param NAME=VALUE]... [--mass-scale S]
        [--summary out.json] [--stop T]

`--scenario` defaults to the FMU's own default; a scenario or script is named as in the FMU's
resources/, which mirror the repository (`scenarios/...`, `scripts/...`), and the export runs
in the repository. The `mcdcm` binary is $MCDCM_CLI, else target/release/mcdcm; the robot's
URDF is found through $MCDCM_ROBOT_PATH, else the installed example-robot-data.
"""

import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import mujoco
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("mujoco_closed_loop", HERE / "mujoco_closed_loop.py")
toro_loop = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(toro_loop)

REPO = toro_loop.REPO
LIMBS = toro_loop.LIMBS
AXES = toro_loop.AXES
DT = 1e-3
PLANT_JOINTS = 3  # RobotDcm's PlantInterface: 1 internal (its own rapier tree), 3 joints


def robot_path_env():
    """The environment with MCDCM_ROBOT_PATH set: as given, else example-robot-data's share."""
    env = dict(os.environ)
    if not env.get("MCDCM_ROBOT_PATH"):
        try:
            import importlib.metadata as md
            env["MCDCM_ROBOT_PATH"] = str(
                md.distribution("example-robot-data").locate_file("cmeel.prefix/share"))
        except md.PackageNotFoundError:
            pass
    return env


def export_mjcf(scenario, description, params, path):
    args = [toro_loop.cli_binary(), "export", str(scenario), "--urdf-robot", str(description),
            "--mjcf", str(path), "-q"]
    for p in params:
        args += ["--param", p]
    subprocess.run(args, check=True, cwd=REPO, env=robot_path_env())


class RobotFmu:
    """The RobotDcm FMU with its variables by name; the joints in its (tree) order."""

    def __init__(self, path, scenario=None, script_params=""):
        self.dir = extract(str(path), unzipdir=tempfile.mkdtemp(prefix="mcdcm_robot_fmu_"))
        md = read_model_description(self.dir)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.joints = [v.name[len("tau."):] for v in md.modelVariables if v.name.startswith("tau.")]
        self.scenario = scenario or next(
            v.start for v in md.modelVariables if v.name == "scenario")
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName="robot")
        self.fmu.instantiate(loggingOn=False)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.setString([self.vr["scenario"], self.vr["scriptParams"]],
                           [self.scenario, script_params])
        self.fmu.setInteger([self.vr["plant"]], [PLANT_JOINTS])
        self.fmu.exitInitializationMode()
        j = self.joints
        self.sensor_vr = ([self.vr[f"sensor.base.p.{a}"] for a in AXES]
                          + [self.vr[f"sensor.base.q.{c}"] for c in "wxyz"]
                          + [self.vr[f"sensor.base.v.{a}"] for a in AXES]
                          + [self.vr[f"sensor.base.omega.{a}"] for a in AXES]
                          + [self.vr[f"sensor.q.{n}"] for n in j]
                          + [self.vr[f"sensor.qd.{n}"] for n in j])
        self.tau_vr = [self.vr[f"tau.{n}"] for n in j]
        self.tick_vr = [self.vr[f"x_d.{a}"] for a in AXES] + [self.vr["torso.tilt"]]
        self.active_vr = [self.vr[f"{l}.active"] for l in LIMBS]
        self.fallen_vr = [self.vr["fallen"]]

    def reals(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def free(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()
            shutil.rmtree(self.dir, ignore_errors=True)


class TreeRobot(toro_loop.Robot):
    """The MuJoCo model: joints by URDF name in the FMU's order, the contact boxes; sensors()
    and normal_forces() are the TORO loop's."""

    def __init__(self, mjcf, joints, mass_scale=1.0):
        self.m, self.d = toro_loop.load_model(mjcf, mass_scale)
        m = self.m
        # A quoted FMI name part ('a-b') is the URDF joint a-b.
        names = [n[1:-1] if n.startswith("'") else n for n in joints]
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
        missing = [n for n, i in zip(names, jid) if i < 0]
        if missing:
            raise ValueError(f"{mjcf}: no joints {missing} (the FMU and the MJCF are of different robots)")
        self.qadr = np.array([m.jnt_qposadr[i] for i in jid])
        self.dadr = np.array([m.jnt_dofadr[i] for i in jid])
        self.act = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{n}_motor")
                             for n in names])
        self.contact = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{l}_contact") for l in LIMBS]
        self.key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "init")
        mujoco.mj_resetDataKeyframe(m, self.d, self.key)
        mujoco.mj_forward(m, self.d)
        self._force = np.zeros(6)
        self.sole = self.contact  # what the inherited normal_forces() sums over


def run(fmu_path, description, scenario=None, params=(), mass_scale=1.0, stop=None):
    """Runs the loop; returns summary.json's metrics on MuJoCo's data."""
    fmu = RobotFmu(fmu_path, scenario, ";".join(params))
    work = Path(tempfile.mkdtemp(prefix="mcdcm_mujoco_tree_"))
    try:
        mjcf = work / "robot.xml"
        export_mjcf(fmu.scenario, description, params, mjcf)
        robot = TreeRobot(mjcf, fmu.joints, mass_scale)
        init_names = ([f"init.base.p.{a}" for a in AXES] + [f"init.base.q.{c}" for c in "wxyz"]
                      + [f"init.q.{n}" for n in fmu.joints])
        init = np.array(fmu.reals(init_names))
        key = robot.m.key_qpos[robot.key]
        init_diff = float(np.max(np.abs(init - np.concatenate([key[:7], key[robot.qadr]]))))
        total = fmu.reals(["total"])[0]
        t_end = total + 1.0 if stop is None else min(stop, total + 1.0)
        n = int(round(t_end / DT))
        metrics = toro_loop.Metrics([bool(a) for a in fmu.fmu.getBoolean(fmu.active_vr)])
        m, d = robot.m, robot.d
        fell_in_fmu = False
        for k in range(n):
            t = k * DT
            fmu.fmu.setReal(fmu.sensor_vr, list(robot.sensors()))
            tau = np.array(fmu.fmu.getReal(fmu.tau_vr))
            tick = fmu.fmu.getReal(fmu.tick_vr)
            x_d, tilt = np.array(tick[:3]), tick[3]
            active = [bool(a) for a in fmu.fmu.getBoolean(fmu.active_vr)]
            fmu.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
            ee_pos = [d.geom_xpos[g].copy() for g in robot.contact]
            ee_z = [d.geom_xmat[g].reshape(3, 3)[:, 2].copy() for g in robot.contact]
            metrics.tick(t, d.subtree_com[0].copy(), x_d, tilt, active, robot.normal_forces(),
                         ee_pos, ee_z)
            d.ctrl[robot.act] = tau
            mujoco.mj_step(m, d)
            if metrics.fallen:
                fell_in_fmu = bool(fmu.fmu.getBoolean(fmu.fallen_vr)[0])
                break
        summary = metrics.summary(fmu.scenario)
        summary["simulated_s"] = len(metrics.errors) * DT
        summary["init_max_difference"] = init_diff
        summary["mujoco_mass_scale"] = mass_scale
        summary["fmu_found_fallen"] = fell_in_fmu
        summary["joints"] = len(fmu.joints)
        return summary
    finally:
        fmu.free()
        shutil.rmtree(work, ignore_errors=True)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu", required=True, help="a RobotDcm FMU (mcdcm-fmu-package --robot)")
    p.add_argument("--robot", required=True, help="its robot description, e.g. scenarios/robots/g1.yaml")
    p.add_argument("--scenario", help="scenario or script as in the FMU's resources/ (default: the FMU's)")
    p.add_argument("--param", action="append", default=[], help="script parameter NAME=VALUE")
    p.add_argument("--mass-scale", type=float, default=1.0,
                   help="every MuJoCo body's mass and inertia times this (the controller is not told)")
    p.add_argument("--stop", type=float, help="stop time (s), at most the plan's end + 1 s")
    p.add_argument("--summary", help="write the metrics here (JSON)")
    a = p.parse_args()
    summary = run(a.fmu, a.robot, a.scenario, a.param, a.mass_scale, a.stop)
    text = json.dumps(summary, indent=2)
    print(text)
    if a.summary:
        Path(a.summary).write_text(text + "\n")
    return 3 if summary["fallen"] else 0


if __name__ == "__main__":
    sys.exit(main())
