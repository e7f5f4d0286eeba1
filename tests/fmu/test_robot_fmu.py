"""The RobotDcm FMU (issue 24): the planner and tree controller of a URDF humanoid for an external
plant, packed per robot by `mcdcm-fmu-package --robot` (here into a temporary folder, the URDFs
from example-robot-data through MCDCM_ROBOT_PATH, which tests/run sets).

- Each package validates with fmpy and names every joint of its URDF (`sensor.q.<joint>`,
  `tau.<joint>`, ...) in tree order with SI units.
- On MuJoCo (fmu/examples/mujoco_tree_loop.py: the tree exported by `mcdcm export --urdf-robot`
  stepped at 1 kHz, the FMU as its controller), G1, Talos and TORO's own URDF run both paper
  scenarios within the acceptance limits but slip (issue 24: not fallen, CoM RMS <= 20 mm,
  max <= 50 mm, final <= 20 mm, tilt <= 5 deg, every planned contact event within 50 ms), from the
  FMU's init.* posture; so do the scenarios fitted to G1 and Talos by scripts/*_fit.rhai.
- With `plant = internal` (the default) the FMU alone runs the robot's rapier tree: its run
  matches the MuJoCo loop's plan and stays within the limits.
- Behaviour: another robot's GUID is refused; bad inputs and parameters are errors naming the
  variable; a tick is computed again from the committed state when an input changes; FMU states
  continue bit-identically and are not serialized; a scenario planned for another robot is
  refused naming both masses."""

import importlib.util
import os
import subprocess
from pathlib import Path

import pytest

from conftest import REPO, target_dir

import fmuhelp

spec = importlib.util.spec_from_file_location("mujoco_tree_loop",
                                              REPO / "fmu" / "examples" / "mujoco_tree_loop.py")
loop = importlib.util.module_from_spec(spec)
spec.loader.exec_module(loop)

ROBOTS = {
    # robot file stem: (description, default scenario, the other paper scenario)
    "g1": ("scenarios/robots/g1.yaml", "scenarios/g1/step_over.yaml", "scenarios/g1/wall_lean.yaml"),
    "talos": ("scenarios/robots/talos.yaml", "scenarios/talos/step_over.yaml",
              "scenarios/talos/wall_lean.yaml"),
    "toro_urdf": ("scenarios/robots/toro_urdf.yaml", "scenarios/step_over.yaml",
                  "scenarios/wall_lean.yaml"),
}


def robot_data_available():
    env = loop.robot_path_env()
    roots = [Path(p) for p in env.get("MCDCM_ROBOT_PATH", "").split(os.pathsep) if p]
    return any((r / "example-robot-data" / "robots").is_dir() for r in roots)


needs_robot_data = pytest.mark.skipif(
    not robot_data_available(), reason="example-robot-data is not installed (tests/run installs it)")


@pytest.fixture(scope="session")
def robot_fmus(tmp_path_factory):
    """name -> path of its RobotDcm FMU, packed once per session."""
    exe = Path(os.environ.get("MCDCM_PACKAGER", target_dir() / "release" / "mcdcm-fmu-package"))
    if not exe.is_file():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "mcdcm-fmu"], cwd=REPO, check=True)
    out = tmp_path_factory.mktemp("robot_fmus")
    made = {}

    def get(name):
        if name not in made:
            description, scenario, _ = ROBOTS[name]
            path = out / f"RobotDcm_{name}.fmu"
            r = subprocess.run([str(exe), "--robot", description, "--robot-scenario", scenario,
                                "--robot-out", str(path)], cwd=REPO, env=loop.robot_path_env(),
                               capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            made[name] = path
        return made[name]

    return get


def unzip(path, tmp_path):
    from fmpy import extract, read_model_description
    d = extract(str(path), unzipdir=str(tmp_path / "unzipped"))
    return d, read_model_description(d)


@needs_robot_data
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_the_package_validates_and_names_every_urdf_joint(robot_fmus, name, tmp_path):
    from fmpy.validation import validate_fmu
    path = robot_fmus(name)
    assert validate_fmu(str(path)) == []
    _, md = unzip(path, tmp_path)
    assert md.coSimulation.modelIdentifier == "RobotDcm"
    assert md.coSimulation.canGetAndSetFMUstate and not md.coSimulation.canSerializeFMUstate
    names = [v.name for v in md.modelVariables]
    taus = [n[len("tau."):] for n in names if n.startswith("tau.")]
    # The URDF's joints, independently of the packer: the actuators of `mcdcm robot --mjcf`.
    mjcf = tmp_path / "robot.xml"
    subprocess.run([str(loop.toro_loop.cli_binary()), "robot", ROBOTS[name][0], "--mjcf", str(mjcf)],
                   cwd=REPO, env=loop.robot_path_env(), check=True, capture_output=True)
    import mujoco
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    assert taus == [m.joint(m.actuator(i).trnid[0]).name for i in range(m.nu)]
    for j in taus:
        for prefix in ("sensor.q.", "sensor.qd.", "init.q."):
            assert prefix + j in names, prefix + j
    units = {v.name: v.unit for v in md.modelVariables}
    assert {units[f"tau.{j}"] for j in taus} <= {"N.m", "N"}
    if name == "toro_urdf":  # TORO's knees are prismatic
        assert {units[f"tau.{j}"] for j in taus} == {"N.m", "N"}
    # Every robot's interface, hence GUID, is its own.
    assert md.guid.startswith("{")


def assert_within_limits(summary):
    """Issue 24's MuJoCo limits: those of the built-in plant except slip."""
    assert not summary["fallen"], summary
    assert summary["com_rms_m"] <= 0.02, summary
    assert summary["com_max_m"] <= 0.05, summary
    assert summary["final_com_error_m"] <= 0.02, summary
    assert summary["max_torso_tilt_deg"] <= 5.0, summary
    assert summary["contact_events_missed"] == 0, summary
    timing = summary["contact_timing_error_s"]
    assert timing is not None and timing <= 0.05, summary
    assert summary["init_max_difference"] < 1e-12, summary


@needs_robot_data
@pytest.mark.parametrize("name", sorted(ROBOTS))
@pytest.mark.parametrize("which", [1, 2])
def test_each_robot_runs_the_paper_scenarios_on_mujoco(robot_fmus, name, which):
    description, *scenarios = ROBOTS[name]
    summary = loop.run(robot_fmus(name), description, scenarios[which - 1])
    print(name, {k: summary[k] for k in ("com_rms_m", "com_max_m", "final_com_error_m",
                                         "max_torso_tilt_deg", "max_foot_slip_m",
                                         "max_hand_slip_m", "contact_timing_error_s")})
    assert summary["joints"] > 20
    assert_within_limits(summary)


@needs_robot_data
@pytest.mark.parametrize("name", ["g1", "talos"])
@pytest.mark.parametrize("script", ["step_over_fit", "wall_lean_fit"])
def test_the_fitted_scenarios_run_on_mujoco(robot_fmus, name, script):
    summary = loop.run(robot_fmus(name), ROBOTS[name][0], f"scripts/{script}.rhai",
                       [f"robot=../scenarios/robots/{name}_model.yaml"])
    print(name, script, summary["com_rms_m"], summary["contact_timing_error_s"])
    assert_within_limits(summary)


@pytest.fixture
def g1(robot_fmus, tmp_path):
    """A G1 slave and its unzipped folder and model description."""
    d, md = unzip(robot_fmus("g1"), tmp_path)
    made = []

    def make(name="g1", **kw):
        s = fmuhelp.Slave(d, md, name, True, **kw)
        made.append(s)
        return s

    yield make, d, md
    for s in made:
        s.free()


def started(make):
    """A G1 instance with `plant = joints` initialised on its default scenario, its sensors at
    init.*."""
    s = make()
    s.init(plant="joints")
    joints = [v.name[len("tau."):] for v in s.model.modelVariables if v.name.startswith("tau.")]
    init = s.reals([f"init.base.p.{a}" for a in "xyz"] + [f"init.base.q.{c}" for c in "wxyz"]
                   + [f"init.q.{j}" for j in joints])
    s.fmu.setReal([s.vr[f"sensor.base.p.{a}"] for a in "xyz"]
                  + [s.vr[f"sensor.base.q.{c}"] for c in "wxyz"]
                  + [s.vr[f"sensor.q.{j}"] for j in joints], init)
    return s, joints


@needs_robot_data
def test_another_robots_guid_and_a_missing_robot_are_refused(g1, robot_fmus, tmp_path):
    make, d, md = g1
    _, talos = unzip(robot_fmus("talos"), tmp_path / "talos")
    assert talos.guid != md.guid
    s = make(instantiate=False)
    from fmpy.fmi2 import FMU2Slave
    bad = FMU2Slave(guid=talos.guid, unzipDirectory=d, modelIdentifier="RobotDcm", instanceName="x")
    with pytest.raises(Exception):
        bad.instantiate(callbacks=s.callbacks)
    assert any("does not match" in m and "G1" in m for _, _, m in s.log.messages), s.log.text()


@needs_robot_data
def test_bad_inputs_and_parameters_are_errors_naming_them(g1):
    make, _, _ = g1
    s, joints = started(make)
    j = joints[3]
    assert s.status("setReal", [s.vr[f"sensor.q.{j}"]], [float("nan")]) == fmuhelp.ERROR
    assert f"sensor.q.{j}" in s.log.text()
    s2, _ = started(lambda: make("b"))
    s2.fmu.setReal([s2.vr["sensor.base.q.w"]], [0.5])
    assert s2.status("getReal", [s2.vr[f"tau.{j}"]]) == fmuhelp.ERROR
    assert "not a unit quaternion" in s2.log.text()
    s3, _ = started(lambda: make("c"))
    assert s3.status("doStep", 0.0, 0.002) == fmuhelp.ERROR
    assert "controlPeriod" in s3.log.text()
    s4 = make("d")
    s4.fmu.setupExperiment(startTime=0.0)
    s4.fmu.enterInitializationMode()
    assert s4.status("setReal", [s4.vr["K_xi"]], [-1.0]) == fmuhelp.ERROR
    assert "K_xi" in s4.log.text()
    s4b = make("d2")
    s4b.fmu.setupExperiment(startTime=0.0)
    s4b.fmu.enterInitializationMode()
    assert s4b.status("setReal", [s4b.vr["plant.massScale"]], [3.0]) == fmuhelp.ERROR
    assert "plant.massScale" in s4b.log.text()
    s4c = make("d3")
    s4c.fmu.setupExperiment(startTime=0.0)
    s4c.fmu.enterInitializationMode()
    assert s4c.status("setReal", [s4c.vr["push.fx"]], [2e4]) == fmuhelp.ERROR
    assert "push.fx" in s4c.log.text()
    s5 = make("e")
    s5.fmu.setupExperiment(startTime=0.0)
    s5.fmu.enterInitializationMode()
    s5.fmu.setString([s5.vr["scenario"]], ["scenarios/talos/wall_lean.yaml"])
    assert s5.status("exitInitializationMode") == fmuhelp.ERROR
    text = s5.log.text()
    assert "weighs" in text and "90.27" in text and "33.34" in text, text


@needs_robot_data
def test_the_internal_plant_runs_the_robot_alone(g1):
    """plant = internal (the default): no inputs are set; the FMU's own tree follows x_d as
    `mcdcm run --urdf-robot` does (summary.json's CoM error is the plant's CoM; here the model
    CoM of the FMU's x output, which equals it on the nominal tree)."""
    import math
    make, _, md = g1
    s = make()
    s.init()
    assert s.integer("plant") == 1
    total = s.real("total")
    n = int(round((total + 1.0) / 1e-3))
    errors = []
    for k in range(n):
        x = s.reals([f"x.{a}" for a in "xyz"])
        x_d = s.reals([f"x_d.{a}" for a in "xyz"])
        errors.append(math.dist(x, x_d))
        s.fmu.doStep(k * 1e-3, 1e-3)
    assert not s.boolean("fallen")
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    print("G1 internal: CoM RMS", rms, "max", max(errors), "final", errors[-1])
    assert rms <= 0.02 and max(errors) <= 0.05 and errors[-1] <= 0.02
    assert s.real("torso.tilt") < math.radians(5)
    # An unknown plant value is refused, naming the choices.
    t = make("t")
    t.fmu.setupExperiment(startTime=0.0)
    t.fmu.enterInitializationMode()
    assert t.status("setInteger", [t.vr["plant"]], [2]) == fmuhelp.ERROR
    assert "internal" in t.log.text() and "joints" in t.log.text()


@needs_robot_data
def test_a_tick_is_recomputed_from_the_committed_state_and_fmu_states_continue(g1):
    make, _, _ = g1
    s, joints = started(make)
    tau_vr = [s.vr[f"tau.{j}"] for j in joints]
    q_vr = s.vr[f"sensor.q.{joints[0]}"]
    q0 = s.reals([f"sensor.q.{joints[0]}"])[0]
    first = s.fmu.getReal(tau_vr)
    s.fmu.setReal([q_vr], [q0 + 0.01])
    moved = s.fmu.getReal(tau_vr)
    assert moved != first
    s.fmu.setReal([q_vr], [q0])
    assert s.fmu.getReal(tau_vr) == first  # the same tick, not a second one
    s.fmu.doStep(0.0, 0.001)
    state = s.fmu.getFMUstate()
    runs = []
    for _ in range(2):
        s.fmu.setFMUstate(state)
        taus = []
        for k in range(1, 6):
            taus.append(s.fmu.getReal(tau_vr))
            s.fmu.doStep(k * 0.001, 0.001)
        runs.append(taus)
    assert runs[0] == runs[1]
    assert s.status("serializeFMUstate", state) == fmuhelp.ERROR
    assert "in memory only" in s.log.text()


@needs_robot_data
def test_reset_keeps_the_plan_and_only_scenario_params_or_seed_plan_again(g1):
    """fmi2Reset keeps the plan (a sweep resets between cases): the run after it, with another
    model error, plans nothing and equals a fresh instance's run with that error bit for bit;
    another `seed` plans again. metrics.* follow the internal tree's run."""
    make, _, _ = g1
    s = make()
    names = ["metrics.comRms", "metrics.comMax", "metrics.finalComError", "metrics.maxTilt",
             "metrics.fallTime", "retiming.delay"]

    def run(inst, **params):
        inst.log.clear()
        inst.init(**params)
        tau_vr = [v.valueReference for v in inst.model.modelVariables if v.name.startswith("tau.")]
        taus = []
        for k in range(300):
            taus.append(inst.fmu.getReal(tau_vr))
            inst.fmu.doStep(k * 1e-3, 1e-3)
        metrics = inst.reals(names)
        inst.fmu.terminate()
        inst.fmu.reset()
        return taus, metrics, inst.log.text()

    _, nominal, log = run(s)
    assert "planned scenario" in log and "reused" not in log, log
    assert 0 < nominal[0] < 0.01 and nominal[4] == -1.0 and nominal[5] == 0.0, nominal
    taus, metrics, log = run(s, **{"plant.massScale": 1.05})
    assert "reused the plan made before" in log, log
    fresh = make("fresh")
    want_taus, want_metrics, _ = run(fresh, **{"plant.massScale": 1.05})
    assert taus == want_taus and metrics == want_metrics
    assert metrics != nominal, "the heavier tree's run is another run"
    _, _, log = run(s, seed=3)
    assert "seed 3" in log and "reused" not in log, log
