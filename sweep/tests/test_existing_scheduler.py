"""`--scheduler`: the cases run on an existing cluster (`dask scheduler` and a `dask worker
--nworkers 1 --nthreads 1` with a temporary folder of its own, so the FMU reaches it only as the
plugin's bytes) and give the serial rows bit for bit."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.runner import run_dask


def dask_cli(*args, **kw):
    bindir = Path(sys.executable).parent
    return subprocess.Popen([str(bindir / "dask"), *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


def test_existing_scheduler_rows_equal_serial(fmu, cases, serial_rows, tmp_path):
    sched_file = tmp_path / "scheduler.json"
    scheduler = dask_cli("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file))
    worker = None
    try:
        deadline = time.time() + 60
        while not sched_file.is_file() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        wtmp = tmp_path / "worker-tmp"
        wtmp.mkdir()
        worker = dask_cli(
            "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
            env={**os.environ, "TMPDIR": str(wtmp)},
        )
        from distributed import Client

        with Client(address, timeout=60) as c:
            c.wait_for_workers(1, timeout=60)
        res = run_dask(cases[:4], fmu, scheduler=address, progress=False)
        assert res.complete and res.workers == 1
        for s, d in zip(serial_rows[:4], res.rows):
            assert not d["error"], d["error"]
            assert row_differences(s, d) == [], s["case_id"]
        assert any(p.name.startswith("mcdcm-sweep-fmu-") for p in wtmp.iterdir())
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.terminate()
                try:
                    p.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    p.kill()
