"""A sweep row is `mcdcm run`: the same case — scenario, push, model errors — gives the metrics of
summary.json (relative difference <= 1e-12, tilt converted from degrees; the fall time exactly),
the same ticks, and, without `stop_time_s`, the case's own stop time, its plan + 1 s (wall_lean:
8.0 s, not step_over's 8.504 s of the FMU's default experiment), longer by the time the plan's
clock waited (`retiming.delay`, compared with summary.json's to the bit).

The pushes start at 1.0 s and 0.15 s, on tick boundaries whose float division rounds below the
tick (0.15 / 0.001 = 149.99999999999997): a push applied a tick late or early changes the metrics
in their fourth digit, far above the tolerance."""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

from mcdcm_sweep.cases import make_case
from mcdcm_sweep.fmu_case import default_stop_time, push_ticks, run_ticks
from mcdcm_sweep.runner import run_serial

from conftest import SWEEP_DIR

REPO = SWEEP_DIR.parent
H = 0.001

# row column -> (summary.json key, factor from the summary's unit to the row's)
METRICS = {
    "com_rms_m": ("com_rms_m", 1.0),
    "com_max_m": ("com_max_m", 1.0),
    "final_com_error_m": ("final_com_error_m", 1.0),
    "max_tilt_rad": ("max_torso_tilt_deg", math.pi / 180.0),
    "foot_slip_m": ("max_foot_slip_m", 1.0),
    "hand_slip_m": ("max_hand_slip_m", 1.0),
}

CASES = {
    # The literal default run: no push, no model error, no stop time.
    "wall_lean nominal": dict(scenario="scenarios/wall_lean.yaml"),
    # The case: 8 N·s forward at 1.0 s on wall_lean, with model errors; recovered.
    "wall_lean 8 N·s at 1.0 s": dict(
        scenario="scenarios/wall_lean.yaml", push_impulse_Ns=8.0, push_direction_rad=0.0,
        push_onset_s=1.0, push_duration_s=0.1, friction=0.5, mass_scale=0.97,
        com_offset_x_m=0.004, com_offset_y_m=-0.002, com_offset_z_m=0.003),
    # 30 N·s forward at 0.15 s on step_over, with model errors: it falls (beyond σ1's
    # J_max of 17.6 N·s forward; 12 N·s to the right fell before the plan's re-timing, and now
    # stands with the clock waiting 0.8 s, so its run outlasts the FMU's default experiment).
    "step_over 30 N·s forward at 0.15 s": dict(
        scenario="scenarios/step_over.yaml", push_impulse_Ns=30.0,
        push_direction_rad=0.0, push_onset_s=0.15, push_duration_s=0.1,
        friction=0.6, mass_scale=1.04, com_offset_x_m=-0.003, com_offset_z_m=0.005),
    # 20 N·s to the right at 0.15 s on step_over: recovered while the plan's clock waits about
    # 2 s before the right foot's lift-off, so both runs go on that much past the plan + 1 s.
    "step_over 20 N·s right at 0.15 s": dict(
        scenario="scenarios/step_over.yaml", push_impulse_Ns=20.0,
        push_direction_rad=-math.pi / 2, push_onset_s=0.15, push_duration_s=0.1),
}


@pytest.fixture(scope="module")
def cli() -> Path:
    p = os.environ.get("MCDCM_CLI")
    if not p:
        pytest.skip("MCDCM_CLI is not set (tests/run exports it)")
    assert Path(p).is_file(), f"MCDCM_CLI={p} is not a file"
    return Path(p)


def mcdcm_run(cli: Path, out: Path, case, extra=()) -> dict:
    """summary.json of `mcdcm run` of the case; `extra` more arguments (`--urdf-robot …`)."""
    args = [str(cli), "run", str(REPO / case.scenario), "--out", str(out), "-q", "--no-mcap", *extra]
    if case.has_push():
        mag = case.push_impulse_Ns / case.push_duration_s
        # The sweep's force, to the bit: repr of a float reads back as the same float.
        f = (mag * math.cos(case.push_direction_rad), mag * math.sin(case.push_direction_rad), 0.0)
        args.append("--push=" + ",".join(repr(v) for v in [case.push_onset_s, *f, case.push_duration_s]))
    if math.isfinite(case.friction):
        args += ["--friction", repr(case.friction)]
    if math.isfinite(case.mass_scale):
        args += ["--mass-scale", repr(case.mass_scale)]
    offset = [case.com_offset_x_m, case.com_offset_y_m, case.com_offset_z_m]
    if any(math.isfinite(c) for c in offset):
        args.append("--com-offset=" + ",".join(repr(c if math.isfinite(c) else 0.0) for c in offset))
    done = subprocess.run(args, cwd=REPO, capture_output=True, text=True)
    assert done.returncode in (0, 3), done.stderr
    return json.loads((out / "summary.json").read_text())


def assert_row_is_summary(name: str, row: dict, summary: dict) -> bool:
    """Asserts that the sweep row `row` of case `name` is `mcdcm run`'s summary.json: the fall,
    the ticks, the clock's delay to the bit, the metrics to 1e-12 relative, the fall time
    exactly. Returns whether the case fell."""
    assert row["fallen"] == summary["fallen"], name
    assert round(row["sim_time_s"] / H) == summary["ticks"], (name, row["sim_time_s"], summary["ticks"])
    assert row["retiming_delay_s"] == summary["retiming"]["delay_s"], name
    assert row["sim_time_s"] == pytest.approx(summary["simulated_s"], rel=1e-12), name
    for col, (key, factor) in METRICS.items():
        assert row[col] == pytest.approx(summary[key] * factor, rel=1e-12, abs=0.0), (name, col)
    if summary["fallen"]:
        assert row["fall_time_s"] == summary["fall_time_s"], name
    else:
        assert math.isnan(row["fall_time_s"]) and summary["fall_time_s"] is None, name
    return bool(summary["fallen"])


def test_push_ticks_are_the_runs_ticks():
    # crates/sim/src/push.rs's table (Push::ticks), the same definition written out in Python.
    for onset, duration, on, off in [(1.0, 0.1, 1000, 1100), (0.15, 0.1, 150, 250),
                                     (2.0, 0.05, 2000, 2050), (3.7, 0.1, 3700, 3800),
                                     (0.55, 0.3, 550, 850), (0.0, 0.001, 0, 1),
                                     (1.0002, 0.0105, 1001, 1011)]:
        assert push_ticks(onset, duration, H) == range(on, off), (onset, duration)
    assert len(push_ticks(1.0002, 0.0005, H)) == 0
    # The tick counts of `mcdcm run` (round((total + 1 s) / dt)) for the paper's plans.
    assert run_ticks(7.0 + 1.0, H) == 8000 and run_ticks(7.511 + 1.0, H) == 8511
    assert run_ticks(0.0025, H) == 3, "half away from zero, as Rust's f64::round"
    # With a push, `mcdcm run` goes on at least 5 s after it: a 3.7 s push on step_over's 7.511 s.
    late = make_case(0, push_impulse_Ns=5.0, push_direction_rad=0.0, push_onset_s=3.7,
                     push_duration_s=0.1)
    assert run_ticks(default_stop_time(7.511, late), H) == 8800
    assert default_stop_time(7.511, make_case(0)) == 7.511 + 1.0


def test_a_sweep_row_is_mcdcm_run(fmu, cli, tmp_path):
    cases = [make_case(i, **params) for i, params in enumerate(CASES.values())]
    # The 1.0 s push one tick late: the comparison above would see it.
    late = make_case(len(cases), **{**CASES["wall_lean 8 N·s at 1.0 s"], "push_onset_s": 1.001})
    res = run_serial(cases + [late], fmu)
    assert res.complete
    rows = {r["index"]: r for r in res.rows}
    fell = []
    for i, (name, case) in enumerate(zip(CASES, cases)):
        row = rows[i]
        assert row["error"] == "", (name, row["error"])
        summary = mcdcm_run(cli, tmp_path / f"case{i}", case)
        assert math.isnan(row["stop_time_s"]), "the case sets no stop time"
        assert row["run_stop_time_s"] == pytest.approx(summary["plan_total_s"] + 1.0, abs=1e-12), name
        if assert_row_is_summary(name, row, summary):
            fell.append(name)
        print(f"\n{name}: {summary['ticks']} ticks, stop {row['run_stop_time_s']:.3f} s, "
              f"fallen {row['fallen']}, com_rms {row['com_rms_m']:.6e} m")
    on_time, one_late = rows[1]["com_rms_m"], rows[len(cases)]["com_rms_m"]
    assert abs(one_late - on_time) > 1e-9 * on_time, "a tick's shift changes the metrics"
    wall_lean = rows[0]
    assert wall_lean["sim_time_s"] == pytest.approx(8.0, abs=1e-9), "wall_lean's plan + 1 s"
    assert fell == ["step_over 30 N·s forward at 0.15 s"], "one case falls: its fall time is compared"
    waited = rows[3]
    assert waited["retiming_delay_s"] > 1.0, "the clock waited"
    assert waited["sim_time_s"] > waited["run_stop_time_s"] + 1.0, "and the run went on by it"


def test_a_calibrated_row_is_mcdcm_run_calibrate(fmu, cli, tmp_path):
    """`calibrate: true` (the FMU's `calibrate`, 4 s of standing calibration before the plan):
    the row is `mcdcm run --calibrate`'s summary.json, the run 4 s longer, the push's onset a run
    time (4.15 s: 0.15 s into the plan, double support). Without it, a case's id is the one it had before the
    field existed."""
    case = make_case(0, scenario="scenarios/step_over.yaml", push_impulse_Ns=6.0,
                     push_direction_rad=0.0, push_onset_s=4.15, push_duration_s=0.1,
                     com_offset_z_m=0.03, calibrate=True)
    res = run_serial([case], fmu)
    assert res.complete
    row = res.rows[0]
    assert row["error"] == "", row["error"]
    assert row["calibrate"] is True
    summary = mcdcm_run(cli, tmp_path / "calibrated", case, extra=("--calibrate",))
    assert summary["calibration"]["plan_start_s"] == 4.0
    assert not assert_row_is_summary("calibrated", row, summary)
    assert row["run_stop_time_s"] == pytest.approx(summary["plan_total_s"] + 1.0 + 4.0, abs=1e-12)
    assert row["com_rms_m"] <= 0.02, "the vertical offset is carried"
    plain = make_case(0, scenario="scenarios/step_over.yaml", com_offset_z_m=0.03)
    assert plain.case_id == make_case(0, scenario="scenarios/step_over.yaml",
                                      com_offset_z_m=0.03, calibrate=False).case_id
    assert plain.case_id != make_case(0, scenario="scenarios/step_over.yaml",
                                      com_offset_z_m=0.03, calibrate=True).case_id
