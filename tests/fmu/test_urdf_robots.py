"""Humanoids from their URDF: `mcdcm robot` builds the same rigid-body model as Pinocchio.

For Unitree G1 and PAL Talos (their robot descriptions in scenarios/robots/, the URDFs from
example-robot-data 6.0.0, which tests/run installs), TORO (the URDF `mcdcm export` writes) and
iCub (a bare URDF): at 100 seeded random configurations (`mcdcm robot --dynamics-json`), the
total mass, the whole-body CoM, the generalized gravity (base and joints) and the whole mass
matrix in free-flyer coordinates equal Pinocchio's (`buildModelFromUrdf` with a free-flyer root,
`buildReducedModel` for the joints a description locks) to 1e-9 relative; so do rapier's mass,
CoM, joint-space gravity torques and mass matrix of the multibody built from the same tree
(`--dynamics-rapier`, `mcdcm_plant::TreePlant`) for G1, Talos and TORO, and MuJoCo's on the
MJCF `mcdcm robot --mjcf` writes (`mj_fullM`, `qfrc_bias` at rest, `subtree_com`). The contact frames
`mcdcm robot` prints equal Pinocchio's frame placements at the nominal posture. Mutated URDFs
(one link mass, one joint axis) fail the same comparison, so it can fail.
"""

import importlib.metadata
import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import REPO, cli_binary

import mujoco  # noqa: E402  (tests/run installs it)
import pinocchio as pin  # noqa: E402

SHARE = Path(str(importlib.metadata.distribution("example-robot-data").locate_file("cmeel.prefix/share")))
ROBOTS = SHARE / "example-robot-data" / "robots"
TOL = 1e-9


def rel(a, b):
    """‖a − b‖∞ / ‖b‖∞."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def run_robot(path, *extra):
    return subprocess.run(
        [str(cli_binary()), "robot", str(path), "--robot-path", str(SHARE), *map(str, extra)],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout


def mcdcm_dynamics(path, tmp_path, rapier=False):
    out = tmp_path / f"{Path(path).stem}.{'rapier' if rapier else 'tree'}.dynamics.json"
    run_robot(path, "--dynamics-json", out, "--dynamics-samples", 100, "--dynamics-seed", 5,
              *(["--dynamics-rapier"] if rapier else []))
    return json.loads(out.read_text())


@pytest.fixture(scope="module")
def toro_urdf(tmp_path_factory):
    d = tmp_path_factory.mktemp("toro")
    subprocess.run(
        [str(cli_binary()), "export", str(REPO / "scenarios" / "step_over.yaml"),
         "--mjcf", str(d / "toro.xml"), "--urdf", str(d / "toro.urdf"), "-q"],
        cwd=REPO, check=True, capture_output=True,
    )
    return d / "toro.urdf"


def description(name):
    return yaml.safe_load((REPO / "scenarios" / "robots" / f"{name}.yaml").read_text())


def pinocchio_model(urdf, locked=None):
    """Pinocchio's model of `urdf` with a free-flyer root, the joints of `locked` held."""
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    if locked:
        q = pin.neutral(model)
        for name, value in locked.items():
            j = model.getJointId(name)
            assert j < model.njoints, name
            q[model.idx_qs[j]] = value
        model = pin.buildReducedModel(model, [model.getJointId(n) for n in locked], q)
    return model


def compare(dynamics, model):
    """Largest relative differences of mass, CoM, gravity and mass matrix over the samples (the
    whole free-flyer vectors and matrices where the JSON has them, else the joint parts)."""
    data = model.createData()
    model.gravity.linear[:] = [0.0, 0.0, -dynamics["gravity"]]
    jids = [model.getJointId(n) for n in dynamics["joints"]]
    assert all(j < model.njoints for j in jids), "a joint of mcdcm's tree is not in Pinocchio's"
    assert model.nv == 6 + len(jids), (model.nv, len(jids))
    perm = list(range(6)) + [model.idx_vs[j] for j in jids]
    worst = dict(mass=0.0, com=0.0, gravity=0.0, mass_matrix=0.0)
    for s in dynamics["samples"]:
        q = np.zeros(model.nq)
        q[0:3] = s["base_position"]
        w, x, y, z = s["base_quaternion_wxyz"]
        q[3:7] = [x, y, z, w]
        for j, v in zip(jids, s["q"]):
            i = model.idx_qs[j]
            if model.nqs[j] == 2:  # a continuous joint: (cos, sin)
                q[i:i + 2] = [np.cos(v), np.sin(v)]
            else:
                q[i] = v
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        g = pin.computeGeneralizedGravity(model, data, q)
        c = pin.centerOfMass(model, data, q)
        total = pin.computeTotalMass(model)
        worst["mass"] = max(worst["mass"], abs(s["total_mass"] - total) / total)
        worst["com"] = max(worst["com"], rel(s["com"], c))
        if "gravity_full" in s:
            worst["gravity"] = max(worst["gravity"], rel(s["gravity_full"], g[perm]))
            worst["mass_matrix"] = max(worst["mass_matrix"], rel(s["mass_matrix_full"], m[np.ix_(perm, perm)]))
            # The joint-space parts the dynamics JSON also carries are the same numbers.
            assert s["gravity_torques"] == s["gravity_full"][6:]
        else:
            joints = perm[6:]
            worst["gravity"] = max(worst["gravity"], rel(s["gravity_torques"], g[joints]))
            worst["mass_matrix"] = max(worst["mass_matrix"], rel(s["mass_matrix"], m[np.ix_(joints, joints)]))
    return worst


CASES = {
    "g1": lambda _: REPO / "scenarios" / "robots" / "g1.yaml",
    "talos": lambda _: REPO / "scenarios" / "robots" / "talos.yaml",
    "toro": lambda toro: toro,
    "toro_urdf": lambda _: REPO / "scenarios" / "robots" / "toro_urdf.yaml",
    "icub": lambda _: ROBOTS / "icub_description" / "robots" / "icub_reduced.urdf",
}


def urdf_and_locks(name, path):
    if path.suffix == ".urdf":
        return path, None
    d = description(name)
    if d["urdf"].startswith("package://"):
        return SHARE / d["urdf"].removeprefix("package://"), d.get("locked_joints")
    return path.parent / d["urdf"], d.get("locked_joints")


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_tree_is_pinocchios_model(name, toro_urdf, tmp_path):
    path = CASES[name](toro_urdf)
    urdf, locked = urdf_and_locks(name, path)
    dynamics = mcdcm_dynamics(path, tmp_path)
    assert len(dynamics["samples"]) == 100
    worst = compare(dynamics, pinocchio_model(urdf, locked))
    assert all(v <= TOL for v in worst.values()), f"{name}: {worst}"


@pytest.mark.parametrize("name", ["g1", "talos", "toro"])
def test_rapiers_multibody_of_the_tree_is_pinocchios_model(name, toro_urdf, tmp_path):
    path = CASES[name](toro_urdf)
    urdf, locked = urdf_and_locks(name, path)
    dynamics = mcdcm_dynamics(path, tmp_path, rapier=True)
    assert dynamics["source"] == "rapier" and len(dynamics["samples"]) == 100
    worst = compare(dynamics, pinocchio_model(urdf, locked))
    assert all(v <= TOL for v in worst.values()), f"{name}: {worst}"


def mujoco_dynamics(mjcf, samples_from):
    """MuJoCo's mass, CoM, joint-space gravity and mass matrix at the configurations of a
    dynamics JSON, in that JSON's form (the joint parts)."""
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    d = mujoco.MjData(m)
    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in samples_from["joints"]]
    assert min(jid) >= 0, "a joint is missing in the MJCF"
    qadr = np.array([m.jnt_qposadr[i] for i in jid])
    dadr = np.array([m.jnt_dofadr[i] for i in jid])
    full = np.zeros((m.nv, m.nv))
    samples = []
    for s in samples_from["samples"]:
        d.qpos[:3] = s["base_position"]
        d.qpos[3:7] = s["base_quaternion_wxyz"]
        d.qpos[qadr] = s["q"]
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, full)
        samples.append(dict(
            base_position=s["base_position"], base_quaternion_wxyz=s["base_quaternion_wxyz"],
            q=list(d.qpos[qadr]), total_mass=float(np.sum(m.body_mass)), com=list(d.subtree_com[0]),
            gravity_torques=list(d.qfrc_bias[dadr]), mass_matrix=full[np.ix_(dadr, dadr)].tolist(),
        ))
    return dict(joints=samples_from["joints"], gravity=-m.opt.gravity[2], samples=samples)


@pytest.mark.parametrize("name", ["g1", "talos", "toro_urdf"])
def test_the_exported_mjcf_in_mujoco_is_pinocchios_model(name, toro_urdf, tmp_path):
    path = CASES[name](toro_urdf)
    urdf, locked = urdf_and_locks(name, path)
    mjcf = tmp_path / f"{name}.xml"
    run_robot(path, "--mjcf", mjcf)
    dynamics = mujoco_dynamics(mjcf, mcdcm_dynamics(path, tmp_path))
    worst = compare(dynamics, pinocchio_model(urdf, locked))
    assert all(v <= TOL for v in worst.values()), f"{name}: {worst}"
    # The keyframe `init` stands the robot on its soles: both foot boxes on the ground.
    m = mujoco.MjModel.from_xml_path(str(mjcf))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    for foot in ["foot_r_contact", "foot_l_contact"]:
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, foot)
        assert g >= 0 and abs(d.geom_xpos[g][2] - m.geom_size[g][2]) < 1e-5, (foot, d.geom_xpos[g])
    # A body 1 % heavier in the MJCF fails the same comparison.
    text = mjcf.read_text()
    i = text.index('<inertial', text.index('<body', text.index('<body') + 1))
    mutant = text[:i] + mutate(text[i:], r'mass="([0-9.e-]+)"', lambda m: f'mass="{float(m.group(1)) * 1.01}"')
    bad = tmp_path / f"{name}_mutant.xml"
    bad.write_text(mutant)
    worst = compare(mujoco_dynamics(bad, mcdcm_dynamics(path, tmp_path)), pinocchio_model(urdf, locked))
    assert any(v > 1e-4 for v in worst.values()), f"{name}: the mutant passes: {worst}"


def test_rapier_refuses_icubs_point_mass_leg(tmp_path):
    """iCub's right-leg links have mass but zero inertia, which rapier's multibody cannot carry
    (measured 3e-4 relative off in the mass matrix): a clear error, not wrong numbers."""
    urdf = ROBOTS / "icub_description" / "robots" / "icub_reduced.urdf"
    out = tmp_path / "icub.json"
    r = subprocess.run(
        [str(cli_binary()), "robot", str(urdf), "--dynamics-json", str(out), "--dynamics-rapier"],
        cwd=REPO, capture_output=True, text=True,
    )
    assert r.returncode == 1 and "r_hip_1" in r.stderr and "positive inertia" in r.stderr, r.stderr
    assert not out.exists()


def mutate(text, pattern, replacement):
    new, n = re.subn(pattern, replacement, text, count=1)
    assert n == 1, pattern
    return new


@pytest.mark.parametrize("rapier", [False, True], ids=["tree", "rapier"])
@pytest.mark.parametrize("what", ["mass", "axis"])
def test_a_wrong_urdf_fails_the_comparison(what, rapier, tmp_path):
    original = ROBOTS / "g1_description" / "urdf" / "g1_29dof_rev_1_0.urdf"
    text = original.read_text()
    if what == "mass":  # the left knee link 1 % heavier
        start = text.index('<link name="left_knee_link">')
        head, tail = text[:start], text[start:]
        text = head + mutate(tail, r'<mass value="([0-9.]+)"', lambda m: f'<mass value="{float(m.group(1)) * 1.01}"')
    else:  # the left knee about x instead of y
        start = text.index('<joint name="left_knee_joint"')
        head, tail = text[:start], text[start:]
        text = head + mutate(tail, r'<axis xyz="0 1 0"', '<axis xyz="1 0 0"')
    mutant = tmp_path / "g1_mutant.urdf"
    mutant.write_text(text)
    worst = compare(mcdcm_dynamics(mutant, tmp_path, rapier), pinocchio_model(original))
    assert any(v > 1e-4 for v in worst.values()), f"{what}: the mutant passes: {worst}"


def pinocchio_at_nominal(name):
    """Pinocchio's model of a shipped description at its nominal posture, base at the origin:
    (model, data with joint and frame placements, CoM)."""
    urdf, locked = urdf_and_locks(name, REPO / "scenarios" / "robots" / f"{name}.yaml")
    model = pinocchio_model(urdf, locked)
    data = model.createData()
    q = pin.neutral(model)
    for joint, value in description(name).get("nominal_posture", {}).items():
        q[model.idx_qs[model.getJointId(joint)]] = value
    pin.framesForwardKinematics(model, data, q)
    return model, data, pin.centerOfMass(model, data, q)


@pytest.mark.parametrize("name", ["g1", "talos"])
def test_printed_contact_frames_are_pinocchios(name):
    """`mcdcm robot`'s table: mass, chains, and each contact frame relative to the CoM at the
    nominal posture (base at the origin) equal Pinocchio's frame placements to the 0.1 mm shown."""
    d = description(name)
    table = run_robot(REPO / "scenarios" / "robots" / f"{name}.yaml")
    model, data, com = pinocchio_at_nominal(name)
    assert f"mass      {pin.computeTotalMass(model):.3f} kg" in table
    first = table.split("planning model")[0]  # the tree's table, not the derived model's
    rows = {line.split()[0]: line for line in first.splitlines() if re.match(r"^(foot|hand)_[rl] ", line)}
    assert sorted(rows) == ["foot_l", "foot_r", "hand_l", "hand_r"]
    for limb, e in d["end_effectors"].items():
        frame = data.oMf[model.getFrameId(e["link"])]
        cf = e["contact_frame"]
        r = pin.rpy.rpyToMatrix(*np.radians(cf.get("rpy_deg", [0, 0, 0])))
        contact = frame * pin.SE3(r, np.array(cf.get("xyz", [0, 0, 0]), float))
        expected = contact.translation - com
        numbers = [float(v) for v in re.findall(r"-?\d+\.\d+", rows[limb].split(")")[1])][:3]
        assert np.max(np.abs(np.array(numbers) - expected)) <= 0.6e-4, (limb, numbers, expected)
    # G1's waist (3 joints) and Talos's torso and head (4) belong to no limb.
    posture = {"g1": 3, "talos": 4}[name]
    assert f"posture-controlled joints (in no limb's chain): {posture}:" in table


@pytest.mark.parametrize("name", ["g1", "talos"])
def test_the_derived_planning_model_has_pinocchios_roots_and_loads(name, tmp_path):
    """`mcdcm robot --derive`: a robot file in robots/toro.yaml's form whose mass is the URDF's,
    whose feet's joint offsets are the root joint's origin (G1: the hip roll joint its
    description names; Talos: its first leg joint) less the CoM at the nominal posture as
    Pinocchio places them, whose boxes hold the nominal contact, and whose every
    random point inside a box was reached (the header's measure)."""
    out = tmp_path / f"{name}_model.yaml"
    run_robot(REPO / "scenarios" / "robots" / f"{name}.yaml", "--derive", out)
    text = out.read_text()
    model = yaml.safe_load(text)
    d = description(name)
    pm, data, com = pinocchio_at_nominal(name)
    assert abs(model["mass"] - pin.computeTotalMass(pm)) < 1e-9
    first_leg_joint = {"g1": {"foot_r": "right_hip_roll_joint", "foot_l": "left_hip_roll_joint"},
                       "talos": {"foot_r": "leg_right_1_joint", "foot_l": "leg_left_1_joint"}}[name]
    for limb, joint in first_leg_joint.items():
        root = data.oMi[pm.getJointId(joint)].translation
        assert np.max(np.abs(np.array(model["limbs"][limb]["joint_offset"]) - (root - com))) < 1e-9, limb
    for limb, m in model["limbs"].items():
        lo, hi = m["q_min"], m["q_max"]
        assert lo["alpha_deg"] <= hi["alpha_deg"] and lo["beta_deg"] <= hi["beta_deg"] and lo["d"] < hi["d"], limb
        assert m["v_max"] == d["end_effectors"][limb]["v_max_cap"], limb
    shares = re.findall(r"(\d+) of (\d+) random points inside reached", text)
    assert len(shares) == 4
    assert all(int(a) >= 0.99 * int(b) for a, b in shares), shares


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_the_shipped_models_are_what_mcdcm_robot_derives(name, tmp_path):
    """scenarios/robots/<name>_model.yaml (which scenarios/<name>/step_over.yaml plans on) is the
    output of `mcdcm robot scenarios/robots/<name>.yaml --derive`, byte for byte."""
    out = tmp_path / f"{name}_model.yaml"
    subprocess.run(
        [str(cli_binary()), "robot", f"scenarios/robots/{name}.yaml", "--robot-path", str(SHARE),
         "--derive", str(out)],
        cwd=REPO, check=True, capture_output=True,
    )
    shipped = (REPO / "scenarios" / "robots" / f"{name}_model.yaml").read_text()
    assert out.read_text() == shipped, (
        f"derive it again: mcdcm robot scenarios/robots/{name}.yaml --derive scenarios/robots/{name}_model.yaml")
