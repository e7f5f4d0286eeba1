"""Closed loop with an external plant (plant = com, K_xi = 0.3 1/s, the paper's): a point mass m ẍ = Σ_k f_k + m g, the f_k being the
FMU's desired contact forces, stepped every 1 ms with FMU2Slave through the whole step-over plan.

Expected physics: with m ẍ = f of eq. (13) the DCM error obeys ė_ξ = −K_ξ e_ξ (8), so
- started on the reference, the CoM tracks x_d within 1 mm (the only errors are the 1 ms
  zero-order hold and the wrench QP's residual |w_div| ≤ w_div,max);
- after a horizontal push of 10 N·s in double support the DCM error decays as e^{−K_ξ t}: the
  rate fitted to ln|e_ξ| is within 10 % of K_ξ. The plant computes ξ = x + b ẋ itself."""

import time

import numpy as np
import pytest

from fmuhelp import AXES, LIMBS

H = 0.001


def run(slave, plan, stop, push=None, k_xi=0.3):
    """Simulates to `stop` (s); push = (t, impulse vector N·s). Returns arrays over the ticks."""
    m, g, b = plan["robot"]["mass"], plan["robot"]["gravity"], plan["b"]
    slave.init(stop=stop, K_xi=k_xi, plant="com")
    force_names = [f"{l}.wrench.f{a}" for l in LIMBS for a in AXES]
    ref_names = [f"x_d.{a}" for a in AXES] + [f"xi_d.{a}" for a in AXES]
    x = np.array(slave.reals([f"x_d.{a}" for a in AXES]))
    v = np.array(slave.reals([f"xdot_d.{a}" for a in AXES]))
    n = int(np.floor(stop / H + 1e-9))
    log = {"t": np.empty(n), "err": np.empty(n), "e_xi": np.empty((n, 3)), "status": np.empty(n, int),
           "fmu_e_xi": np.empty((n, 3))}
    pushed = False
    cost = 0.0
    for k in range(n):
        t = k * H
        if push is not None and not pushed and t >= push[0] - 1e-12:
            v = v + np.asarray(push[1]) / m
            pushed = True
        t0 = time.perf_counter()
        slave.set_inputs(x, v)
        forces = np.array(slave.reals(force_names)).reshape(4, 3)
        ref = slave.reals(ref_names)
        cost += time.perf_counter() - t0
        xd, xid = np.array(ref[:3]), np.array(ref[3:])
        log["t"][k] = t
        log["err"][k] = np.linalg.norm(x - xd)
        log["e_xi"][k] = x + b * v - xid
        log["fmu_e_xi"][k] = slave.reals([f"e_xi.{a}" for a in AXES])
        log["status"][k] = slave.integer("status")
        a = forces.sum(axis=0) / m + np.array([0.0, 0.0, -g])
        x = x + v * H + 0.5 * a * H * H  # exact for the held force
        v = v + a * H
        t0 = time.perf_counter()
        slave.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        cost += time.perf_counter() - t0
    log["cost_per_step"] = cost / n
    return log


def test_com_tracks_the_reference_within_1_mm(make_slave, cli_plan):
    plan = cli_plan("step_over")
    log = run(make_slave(), plan, plan["total"])
    worst = log["err"].max()
    print(f"closed loop: max |x - x_d| = {worst * 1e3:.4f} mm over {len(log['t'])} steps; "
          f"FMU calls per 1 ms step (set inputs, get outputs, doStep) {log['cost_per_step'] * 1e6:.1f} us")
    assert worst < 1e-3
    assert (log["status"] & 6 == 0).all(), "every desired wrench realisable"
    # The FMU's DCM error is the plant's.
    assert np.allclose(log["fmu_e_xi"], log["e_xi"], atol=1e-12)


@pytest.mark.parametrize("k_xi,when", [(0.3, "in_plan"), (1.0, "after_plan")])
def test_dcm_error_after_a_push_decays_at_k_xi(make_slave, cli_plan, k_xi, when):
    plan = cli_plan("step_over")
    stances = plan["stances"]
    if when == "in_plan":
        # 0.1 s: σ1, both feet (the first transition is at plan["transitions"][0] ≈ 0.31 s); the
        # error then decays through the rest of the plan, swings included.
        t_push, t_end = 0.1, plan["total"]
        assert t_push < plan["transitions"][0]
        double = stances[0]
    else:
        # After the plan: σ7, both feet, the references at rest at the last VRP.
        t_push, t_end = plan["total"] + 0.5, plan["total"] + 4.0
        double = stances[-1]
    assert {c["limb"] for c in double["contacts"]} == {"foot_r", "foot_l"}
    log = run(make_slave(), plan, t_end, push=(t_push, [10.0, 0.0, 0.0]), k_xi=k_xi)
    after = log["t"] >= t_push + 0.01
    assert (log["status"][after] & 6 == 0).all(), "the push keeps the wrenches within their limits"
    e = np.linalg.norm(log["e_xi"][after][:, :2], axis=1)
    t = log["t"][after]
    b, m = plan["b"], plan["robot"]["mass"]
    assert 0.8 * b * 10.0 / m < e[0] < 1.2 * b * 10.0 / m, "the push moved the DCM by b J / m"
    rate = -np.polyfit(t, np.log(e), 1)[0]
    print(f"push {when}, K_xi = {k_xi}: fitted DCM error decay rate {rate:.4f} 1/s "
          f"({(rate / k_xi - 1) * 100:+.2f} %) over {t[-1] - t[0]:.2f} s, "
          f"|e_xi| {e[0] * 1e3:.1f} -> {e[-1] * 1e3:.1f} mm")
    assert abs(rate - k_xi) < 0.1 * k_xi
