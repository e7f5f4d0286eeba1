"""A worker killed (SIGKILL) mid-sweep: its cases are run again elsewhere, the sweep completes,
every case is present exactly once and the rows equal the serial ones."""

import os
import signal

from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.runner import run_dask


def test_killed_worker_cases_rerun_and_rows_equal_serial(fmu, cases, serial_rows):
    killed = {}

    def kill_one(done, client):
        if killed or done < 5:
            return
        pids = client.run(os.getpid)  # {worker address: pid}
        address, pid = sorted(pids.items())[0]
        os.kill(pid, signal.SIGKILL)
        killed.update(address=address, pid=pid, done=done)

    res = run_dask(cases, fmu, workers=2, on_result=kill_one)
    assert killed and killed["done"] < len(cases), "the worker was not killed mid-sweep"
    assert res.complete and not res.missing
    ids = [r["case_id"] for r in res.rows]
    assert ids == sorted(c.case_id for c in cases) and len(set(ids)) == len(cases)
    for s, d in zip(serial_rows, res.rows):
        assert not d["error"], d["error"]
        assert row_differences(s, d) == [], s["case_id"]
    # The nanny restarted the killed worker: some rows come from a worker that did not exist
    # when the sweep started, or the survivor took over every case left.
    assert len({r["worker"] for r in res.rows}) >= 2
