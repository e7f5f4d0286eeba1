"""Every case is deterministic: 50 short step_over cases (pushes up to 90 N·s, some falling; model errors) on
a 2-worker LocalCluster give the same rows bit for bit (every column but run_time_s and worker,
NaN equal to NaN) as the same cases run serially in this process, each case exactly once."""

import math

from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.runner import run_dask


def test_two_worker_local_cluster_rows_equal_serial(fmu, cases, serial_rows):
    assert len(cases) >= 50
    res = run_dask(cases, fmu, workers=2, progress=False)
    assert res.complete and not res.missing
    assert [r["case_id"] for r in res.rows] == sorted(c.case_id for c in cases)
    for s, d in zip(serial_rows, res.rows):
        assert not s["error"], s["error"]
        assert row_differences(s, d) == [], s["case_id"]
    # Both workers ran cases, and the rows are real runs: every metric finite, some fell.
    assert len({r["worker"] for r in res.rows}) == 2
    assert all(math.isfinite(r["com_rms_m"]) and r["sim_time_s"] > 0 for r in res.rows)
    fell = [r for r in serial_rows if r["fallen"]]
    stood = [r for r in serial_rows if not r["fallen"]]
    assert fell and stood, f"{len(fell)} cases fell, {len(stood)} stood"
    assert all(r["sim_time_s"] <= r["stop_time_s"] + 1e-9 for r in serial_rows)
    for r in fell:  # a fall stops the case at the first step that reports it
        assert math.isfinite(r["fall_time_s"]) and r["sim_time_s"] < r["stop_time_s"]
    for r in stood:
        assert math.isnan(r["fall_time_s"]) and abs(r["sim_time_s"] - r["stop_time_s"]) < 1e-9


def test_push_moves_the_com(serial_rows):
    """A push changes the run: the CoM error with the largest push exceeds the unpushed one."""
    unpushed = [r for r in serial_rows if math.isnan(r["push_impulse_Ns"]) and math.isnan(r["friction"])]
    pushed = [r for r in serial_rows if r["push_impulse_Ns"] == 60.0]
    assert unpushed and pushed
    assert min(r["com_max_m"] for r in pushed) > max(r["com_max_m"] for r in unpushed)
