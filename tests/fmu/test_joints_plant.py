"""plant = joints (3): the FMU as the whole-body controller of an external plant. The importer
sets the measured torso pose and twist and joint state (sensor.*), calls doStep(controlPeriod)
and reads the joint torques tau.*. Checked: the package validates; init.* (the posture the
controller starts from) is the internal plant's posture at tick 0, whose CoM is the scenario's
x_0; fed a standing state the FMU returns finite torques that carry the robot's weight; a
quaternion that is not unit within 1e-6 and a NaN are fmi2Error naming the variable, and a
state saved before continues unchanged; an FMU state round trip continues bit-identically (in
memory; serializing a joints-mode state is an error that says why); a doStep other than
controlPeriod is an error."""

import math

import numpy as np
from fmpy.validation import validate_fmu

from fmuhelp import ERROR, LIMBS, OK

JOINTS = ["alpha", "beta", "d", "gamma1", "gamma2", "gamma3"]
QUAT = ["w", "x", "y", "z"]
INIT = ([f"init.base.p.{a}" for a in "xyz"] + [f"init.base.q.{c}" for c in QUAT]
        + [f"init.q.{l}.{j}" for l in LIMBS for j in JOINTS])
POSE = ([f"sensor.base.p.{a}" for a in "xyz"] + [f"sensor.base.q.{c}" for c in QUAT]
        + [f"sensor.q.{l}.{j}" for l in LIMBS for j in JOINTS])
TAU = [f"tau.{l}.{j}" for l in LIMBS for j in JOINTS]


def joints_slave(make_slave, name, stop=3.0):
    s = make_slave(name)
    s.init(stop=stop, plant="joints")
    assert s.integer("plant") == 3
    return s


def stand(s, posture):
    """Sets the measured state to `posture` (init.* values) at rest."""
    s.fmu.setReal([s.vr[n] for n in POSE], list(posture))


def test_the_package_with_the_joints_mode_validates(fmu_path, model):
    assert validate_fmu(str(fmu_path)) == []
    names = {v.name: v for v in model.modelVariables}
    assert all(names[n].causality == "input" for n in POSE)
    assert names["sensor.base.omega.z"].unit == "rad/s" and names["sensor.qd.foot_l.d"].unit == "m/s"
    assert all(names[n].causality == "output" for n in INIT + TAU)


def test_init_is_the_posture_the_internal_loop_starts_from(make_slave):
    j = joints_slave(make_slave, "j")
    i = make_slave("i")
    i.init(stop=3.0)  # plant = internal
    init = np.array(j.reals(INIT))
    internal = np.array(i.reals([f"plant.base.{a}" for a in "xyz"] + [f"torso.q.{c}" for c in QUAT]
                                + [f"q.{l}.{jn}" for l in LIMBS for jn in JOINTS]))
    assert np.array_equal(init, internal), np.abs(init - internal).max()
    assert np.array_equal(init, np.array(i.reals(INIT)))
    # Upright, and the whole-body CoM of that posture (at rest) is the plan's x_0.
    assert list(init[3:7]) == [1.0, 0.0, 0.0, 0.0]
    com = np.array(i.reals([f"plant.com.{a}" for a in "xyz"]))
    assert np.abs(com - np.array(i.reals([f"x_d.{a}" for a in "xyz"]))).max() < 1e-9
    assert abs(com[2] - 0.9) < 1e-9


def test_a_standing_state_gives_finite_torques_that_carry_the_weight(make_slave):
    s = joints_slave(make_slave, "run")
    posture = s.reals(INIT)
    for k in range(200):
        stand(s, posture)
        tau = np.array(s.reals(TAU))
        assert np.all(np.isfinite(tau)), k
        s.fmu.doStep(k * 1e-3, 1e-3)
    # The supporting feet push on the ground: the commanded normal forces carry the weight.
    fz = sum(s.real(f"{l}.wrench.fz") for l in ["foot_r", "foot_l"])
    assert abs(fz - 76.4 * 9.81) < 0.1 * 76.4 * 9.81, fz
    assert np.abs(tau).max() > 10.0
    assert not s.boolean("fallen")
    assert abs(s.real("plant.com.z") - 0.9) < 1e-9  # the CoM of the measured state
    assert s.real("foot_r.measured.fz") == 0.0 and not s.boolean("foot_r.measured_contact")


def test_bad_quaternions_and_nan_are_errors_naming_the_variable(make_slave):
    s = joints_slave(make_slave, "bad")
    posture = s.reals(INIT)
    stand(s, posture)
    good = s.reals(TAU)
    saved = s.fmu.getFMUstate()
    # Not unit: 1 + 1e-5.
    q = s.vr["sensor.base.q.w"]
    s.fmu.setReal([q], [1.0 + 1e-5])
    s.log.clear()
    assert s.status("getReal", [s.vr["tau.foot_r.alpha"]]) == ERROR
    assert "sensor.base.q" in s.log.text() and "norm" in s.log.text(), s.log.text()
    # Back to the saved state: the controller continues as before the error.
    assert s.status("setFMUstate", saved) == OK
    assert s.reals(TAU) == good
    # Within 1e-6 is accepted.
    s.fmu.setReal([q], [1.0 + 5e-7])
    assert all(math.isfinite(x) for x in s.reals(TAU))
    s.fmu.setReal([q], [1.0])
    for name in ["sensor.qd.hand_l.gamma2", "sensor.base.omega.x"]:
        s.log.clear()
        assert s.status("setReal", [s.vr[name]], [float("nan")]) == ERROR
        assert name in s.log.text(), s.log.text()
        assert s.status("setFMUstate", saved) == OK
        assert s.reals(TAU) == good
    s.fmu.freeFMUstate(saved)


def test_an_fmu_state_round_trip_continues_identically(make_slave):
    s = joints_slave(make_slave, "states")
    posture = np.array(s.reals(INIT))

    def run(k0, n):
        rows = []
        for k in range(k0, k0 + n):
            # A state that moves a little, so the observer and the QP see changes.
            p = posture.copy()
            p[0] += 0.002 * math.sin(0.01 * k)
            stand(s, p)
            rows.append(s.reals(TAU + ["f.x", "foot_l.wrench.fz"]))
            s.fmu.doStep(k * 1e-3, 1e-3)
        return rows

    run(0, 100)
    state = s.fmu.getFMUstate()
    want = run(100, 100)
    s.fmu.setFMUstate(state)
    assert run(100, 100) == want
    s.log.clear()
    assert s.status("serializeFMUstate", state) == ERROR
    assert "in memory only" in s.log.text()
    s.fmu.freeFMUstate(state)


def test_a_step_other_than_the_control_period_is_an_error(make_slave):
    s = joints_slave(make_slave, "h")
    stand(s, s.reals(INIT))
    s.log.clear()
    assert s.status("doStep", 0.0, 0.002) == ERROR
    assert "controlPeriod" in s.log.text()


def test_plant_outside_its_items_is_an_error_that_changes_nothing(make_slave):
    s = make_slave("items")
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set(plant="joints")
    for bad in (0, 4, -1):
        s.log.clear()
        assert s.status("setInteger", [s.vr["plant"]], [bad]) == ERROR
        text = s.log.text()
        assert f"plant = {bad}" in text and "1 internal, 2 com, 3 joints" in text, text
        assert s.integer("plant") == 3  # unchanged
        s.fmu.reset()
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.set(plant="joints")
    # Part of a serialized FMU state (before initialization there is no controller memory).
    state = s.fmu.getFMUstate()
    data = s.fmu.serializeFMUstate(state)
    fresh = make_slave("fresh")
    restored = fresh.fmu.deSerializeFMUstate(data)
    fresh.fmu.setFMUstate(restored)
    assert fresh.integer("plant") == 3
