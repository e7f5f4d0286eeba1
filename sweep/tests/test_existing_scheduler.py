"""`--scheduler`: the cases run on an existing cluster (`dask scheduler --host 127.0.0.1` and a
`dask worker --nworkers 1 --nthreads 1 --host 127.0.0.1` with a temporary folder of its own, so
the FMU reaches it only as the plugin's bytes) and give the serial rows bit for bit. Plain tcp://
is for a cluster bound to this host: with a worker listening on every interface (dask worker's
default) the sweep is refused before the FMU or any case reaches a worker."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mcdcm_sweep.cluster import SchedulerError
from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.runner import run_dask


def dask_cli(*args, **kw):
    bindir = Path(sys.executable).parent
    return subprocess.Popen([str(bindir / "dask"), *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


def stop(p):
    p.terminate()
    try:
        p.wait(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()


def test_existing_scheduler_rows_equal_serial(fmu, cases, serial_rows, tmp_path):
    from distributed import Client

    sched_file = tmp_path / "scheduler.json"
    scheduler = dask_cli(
        "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
        "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(sched_file),
    )
    worker = open_worker = None
    try:
        deadline = time.time() + 60
        while not sched_file.is_file() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]

        # A worker without --host: bound to every interface although it advertises 127.0.0.1.
        otmp = tmp_path / "open-worker-tmp"
        otmp.mkdir()
        open_worker = dask_cli(
            "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
            env={**os.environ, "TMPDIR": str(otmp)},
        )
        with Client(address, timeout=60) as c:
            c.wait_for_workers(1, timeout=60)
            advertised = list(c.scheduler_info(n_workers=-1)["workers"])
        assert all(a.startswith("tcp://127.0.0.1:") for a in advertised), advertised
        with pytest.raises(SchedulerError, match=r"listens beyond this host \(tcp://(0\.0\.0\.0|\[::\]):\d+"):
            run_dask(cases[:4], fmu, scheduler=address, progress=False)
        assert not any(q.name.startswith("mcdcm-sweep-fmu-") for q in otmp.iterdir()), "the FMU reached an open worker"
        stop(open_worker)
        with Client(address, timeout=60) as c:
            deadline = time.time() + 60
            while c.scheduler_info(n_workers=-1)["workers"] and time.time() < deadline:
                time.sleep(0.2)

        wtmp = tmp_path / "worker-tmp"
        wtmp.mkdir()
        worker = dask_cli(
            "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1",
            env={**os.environ, "TMPDIR": str(wtmp)},
        )
        with Client(address, timeout=60) as c:
            c.wait_for_workers(1, timeout=60)
        res = run_dask(cases[:4], fmu, scheduler=address, progress=False)
        assert res.complete and res.workers == 1
        for s, d in zip(serial_rows[:4], res.rows):
            assert not d["error"], d["error"]
            assert row_differences(s, d) == [], s["case_id"]
        assert any(p.name.startswith("mcdcm-sweep-fmu-") for p in wtmp.iterdir())
    finally:
        for p in (worker, open_worker, scheduler):
            if p is not None and p.poll() is None:
                stop(p)
