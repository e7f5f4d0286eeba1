"""Same robot, tested: the MJCF and URDF that `mcdcm export` writes describe the rapier plant.

MuJoCo (the `mujoco` wheel) loads the exported MJCF of both paper scenarios; at 100 seeded
random configurations (base pose and joints; the rapier values from `mcdcm export
--dynamics-json`, read from the plant's own multibody) the total mass and the whole-body CoM
equal rapier's to 1e-9 relative, and the joint-space gravity torques (MuJoCo's qfrc_bias at zero
velocity) and the actuated joints' mass-matrix block (mj_fullM, armature included) to 1e-6
relative. Pinocchio (the `pin` wheel) loads the URDF with a free-flyer root: same mass, CoM,
gravity torques and CRBA joint block (armature added, URDF has none). Mutated files (a link mass,
a joint axis, an armature) fail the same comparison, so the checks can fail.
"""

import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, cli_binary

import mujoco  # noqa: E402  (tests/run installs it; a missing wheel is a failure, not a skip)
import pinocchio as pin  # noqa: E402

LIMBS = ["foot_r", "foot_l", "hand_r", "hand_l"]
JOINTS = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"]
NAMES = [f"{l}_{j}" for l in LIMBS for j in JOINTS]
SCENARIOS = ["step_over", "wall_lean"]


@pytest.fixture(scope="session")
def exported(tmp_path_factory):
    """exported(name) -> dict(mjcf=Path, urdf=Path, dynamics=dict), cached per scenario."""
    cache = {}

    def get(name):
        if name not in cache:
            d = tmp_path_factory.mktemp(f"export_{name}")
            paths = {"mjcf": d / "toro.xml", "urdf": d / "toro.urdf", "json": d / "dynamics.json"}
            subprocess.run(
                [str(cli_binary()), "export", str(REPO / "scenarios" / f"{name}.yaml"),
                 "--mjcf", str(paths["mjcf"]), "--urdf", str(paths["urdf"]),
                 "--dynamics-json", str(paths["json"]), "-q"],
                cwd=REPO, check=True, capture_output=True,
            )
            cache[name] = {
                "mjcf": paths["mjcf"], "urdf": paths["urdf"],
                "dynamics": json.loads(paths["json"].read_text()),
            }
        return cache[name]

    return get


def rel(a, b):
    """‖a − b‖∞ / ‖b‖∞."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def mujoco_errors(m, dynamics):
    """Largest relative errors of MuJoCo's model against rapier's samples:
    (mass, CoM, gravity torques, M_qq)."""
    d = mujoco.MjData(m)
    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in NAMES]
    assert min(jid) >= 0, "a joint is missing"
    qadr = np.array([m.jnt_qposadr[i] for i in jid])
    dadr = np.array([m.jnt_dofadr[i] for i in jid])
    full = np.zeros((m.nv, m.nv))
    worst = [0.0, 0.0, 0.0, 0.0]
    for s in dynamics["samples"]:
        d.qpos[:3] = s["base_position"]
        d.qpos[3:7] = s["base_quaternion_wxyz"]
        d.qpos[qadr] = s["q"]
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        mass = float(np.sum(m.body_mass))
        mujoco.mj_fullM(m, d, full)  # MuJoCo 4: (m, d, dst)
        errs = [
            abs(mass - s["total_mass"]) / s["total_mass"],
            rel(d.subtree_com[0], s["com"]),
            rel(d.qfrc_bias[dadr], s["gravity_torques"]),
            rel(full[np.ix_(dadr, dadr)], s["mass_matrix"]),
        ]
        worst = [max(w, e) for w, e in zip(worst, errs)]
    return worst


def pinocchio_errors(model, armature, dynamics):
    """The same four errors for a Pinocchio model built from the URDF with a free-flyer root."""
    data = model.createData()
    jid = [model.getJointId(n) for n in NAMES]
    assert all(i < model.njoints for i in jid), "a joint is missing"
    iq = np.array([model.joints[i].idx_q for i in jid])
    iv = np.array([model.joints[i].idx_v for i in jid])
    total = pin.computeTotalMass(model)
    worst = [0.0, 0.0, 0.0, 0.0]
    for s in dynamics["samples"]:
        q = pin.neutral(model)
        q[:3] = s["base_position"]
        w, x, y, z = s["base_quaternion_wxyz"]
        q[3:7] = [x, y, z, w]  # Pinocchio's free flyer: x, y, z, w
        q[iq] = s["q"]
        com = pin.centerOfMass(model, data, q)
        g = pin.computeGeneralizedGravity(model, data, q)
        M = np.array(pin.crba(model, data, q))
        M = np.triu(M) + np.triu(M, 1).T
        M = M[np.ix_(iv, iv)] + np.diag(armature)
        errs = [
            abs(total - s["total_mass"]) / s["total_mass"],
            rel(com, s["com"]),
            rel(g[iv], s["gravity_torques"]),
            rel(M, s["mass_matrix"]),
        ]
        worst = [max(a, e) for a, e in zip(worst, errs)]
    return worst


def load_pinocchio(path):
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    model.armature[:] = 0.0  # URDF has none; added explicitly below
    return model


def armature_from(m):
    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in NAMES]
    return np.array([m.dof_armature[m.jnt_dofadr[i]] for i in jid])


LIMITS = [1e-9, 1e-9, 1e-6, 1e-6]


@pytest.mark.parametrize("name", SCENARIOS)
def test_mujoco_model_is_the_rapier_plant(exported, name):
    e = exported(name)
    dyn = e["dynamics"]
    assert len(dyn["samples"]) == 100 and dyn["joints"] == NAMES
    m = mujoco.MjModel.from_xml_path(str(e["mjcf"]))
    assert (m.nq, m.nv, m.nu) == (7 + 24, 6 + 24, 24)
    assert m.opt.timestep == 0.001
    for i, n in enumerate(NAMES):
        assert mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) == n
        assert m.actuator_trnid[i, 0] == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)
        # qpos order is the plant's 6 l + k after the free joint
        assert m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)] == 7 + i
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "base") == 0
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    errors = mujoco_errors(m, dyn)
    print(name, "MuJoCo relative errors (mass, CoM, g_q, M_qq):", errors)
    for err, limit, what in zip(errors, LIMITS, ["mass", "CoM", "g_q", "M_qq"]):
        assert err <= limit, f"{what}: {err:.3e} > {limit:.0e}"


@pytest.mark.parametrize("name", SCENARIOS)
def test_urdf_in_pinocchio_is_the_rapier_plant(exported, name):
    e = exported(name)
    model = load_pinocchio(e["urdf"])
    assert (model.nq, model.nv) == (7 + 24, 6 + 24)
    armature = armature_from(mujoco.MjModel.from_xml_path(str(e["mjcf"])))
    errors = pinocchio_errors(model, armature, e["dynamics"])
    print(name, "Pinocchio relative errors (mass, CoM, g_q, M_qq):", errors)
    for err, limit, what in zip(errors, LIMITS, ["mass", "CoM", "g_q", "M_qq"]):
        assert err <= limit, f"{what}: {err:.3e} > {limit:.0e}"


def mutate(text, pattern, replacement):
    new, n = re.subn(pattern, replacement, text, count=1)
    assert n == 1, f"pattern {pattern!r} not found"
    return new


MJCF_MUTANTS = {
    # a link mass: the right thigh 4 kg -> 4.001 kg
    "mass": (r'(<body name="foot_r_beta_link"[^\n]*\n[^\n]*\n\s*<inertial [^>]*mass=")4(")', r"\g<1>4.001\2"),
    # a joint axis: the left hand's beta about y instead of x
    "axis": (r'(name="hand_l_beta" type="hinge" axis=")1 0 0', r"\g<1>0 1 0"),
    # an armature: the left foot's gamma2 0.05 -> 0.051
    "armature": (r'(name="foot_l_gamma2" type="hinge" axis="0 1 0" armature=")0.05', r"\g<1>0.051"),
}


@pytest.mark.parametrize("what", sorted(MJCF_MUTANTS))
def test_a_wrong_mjcf_fails_the_comparison(exported, tmp_path, what):
    e = exported("wall_lean")
    pattern, replacement = MJCF_MUTANTS[what]
    path = tmp_path / "mutant.xml"
    path.write_text(mutate(e["mjcf"].read_text(), pattern, replacement))
    errors = mujoco_errors(mujoco.MjModel.from_xml_path(str(path)), e["dynamics"])
    assert any(err > limit for err, limit in zip(errors, LIMITS)), (what, errors)


def test_a_wrong_urdf_fails_the_comparison(exported, tmp_path):
    e = exported("wall_lean")
    text = mutate(e["urdf"].read_text(),
                  r'(<link name="hand_r_d_link">\s*<inertial>\s*<origin [^>]*/>\s*<mass value=")1(")',
                  r"\g<1>1.001\2")
    path = tmp_path / "mutant.urdf"
    path.write_text(text)
    armature = armature_from(mujoco.MjModel.from_xml_path(str(e["mjcf"])))
    errors = pinocchio_errors(load_pinocchio(path), armature, e["dynamics"])
    assert errors[0] > 1e-9 and errors[1] > 1e-9, errors


@pytest.mark.parametrize("name", SCENARIOS)
def test_keyframe_init_is_the_closed_loops_start(exported, name):
    """At keyframe `init` the feet stand on the ground (sole face z = 0) and the body is at rest
    with its CoM where the plan starts (above the feet, ≈ 0.9 m high)."""
    e = exported(name)
    m = mujoco.MjModel.from_xml_path(str(e["mjcf"]))
    d = mujoco.MjData(m)
    key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "init")
    assert key >= 0
    mujoco.mj_resetDataKeyframe(m, d, key)
    mujoco.mj_forward(m, d)
    for foot in ["foot_r", "foot_l"]:
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{foot}_gamma3_link")
        assert abs(d.xpos[body][2]) < 1e-9, (foot, d.xpos[body])
        # level: the sole's z axis is the world's
        assert abs(d.xmat[body].reshape(3, 3)[2, 2] - 1.0) < 1e-9
    assert np.all(d.qvel == 0.0)
    assert 0.85 < d.subtree_com[0][2] < 0.95
    # the torso's pose in the body element is the keyframe's (qpos0 = init for the free joint)
    np.testing.assert_array_equal(m.qpos0[:7], m.key_qpos[key][:7])


def test_bad_output_paths_are_errors_and_write_nothing(tmp_path):
    scenario = str(REPO / "scenarios" / "wall_lean.yaml")
    missing = tmp_path / "no" / "such" / "folder"
    good = tmp_path / "ok.xml"
    r = subprocess.run(
        [str(cli_binary()), "export", scenario, "--mjcf", str(good), "--urdf", str(missing / "x.urdf"), "-q"],
        cwd=REPO, capture_output=True, text=True,
    )
    assert r.returncode == 1, r.stderr
    assert "cannot write" in r.stderr and "x.urdf" in r.stderr
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())
    r = subprocess.run([str(cli_binary()), "export", scenario, "--mjcf", str(tmp_path), "-q"],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1 and "is a folder" in r.stderr, r.stderr
    r = subprocess.run([str(cli_binary()), "export", str(tmp_path / "nope.yaml"), "--mjcf", str(good), "-q"],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1 and "nope.yaml" in r.stderr, r.stderr
    r = subprocess.run([str(cli_binary()), "export", scenario, "--mjcf", scenario, "-q"],
                       cwd=REPO, capture_output=True, text=True)
    assert r.returncode == 1 and "input" in r.stderr, r.stderr
    assert list(tmp_path.iterdir()) == []
