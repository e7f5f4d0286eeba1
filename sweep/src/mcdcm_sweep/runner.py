"""The cases on Dask: a LocalCluster (processes, one thread each) or an existing scheduler.

The FMU reaches every worker without a shared file system: its bytes travel once to the
scheduler inside a worker plugin (:class:`FmuPlugin`), which every worker, including one that
joins or is restarted later, runs on start: it writes and unpacks them into a temporary folder
named by their SHA-256. Each task then runs one case on its process's cached instance
(:func:`mcdcm_sweep.fmu_case.run_case`, reused with fmi2Reset). Tasks are submitted with
``client.map(..., retries=R)``; a worker that dies has its cases rescheduled by the scheduler;
a case whose task still fails is a row with the error. Results are gathered into one list of
rows sorted by case_id, each case exactly once. On Ctrl-C the finished cases are returned and
the rest cancelled.

An existing scheduler is reached through :mod:`mcdcm_sweep.cluster` (tls:// with certificates,
or tcp:// on this host only); a LocalCluster listens on 127.0.0.1. Progress is a
:class:`mcdcm_sweep.progress.Reporter` on stderr: a bar on a terminal, a line at each tenth of
the cases otherwise.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, List, Optional

from . import fmu_case
from .cases import Case
from .progress import Reporter


@dataclass
class SweepResult:
    """The rows (sorted by case_id), whether every case finished, the FMU's SHA-256 and the
    wall time (s)."""

    rows: List[dict]
    complete: bool
    fmu_sha256: str
    wall_time_s: float
    workers: int = 0
    missing: List[str] = field(default_factory=list)


def _task(case: Case, sha: str) -> dict:
    """A worker's task: one case on the FMU that FmuPlugin unpacked (or, if the plugin has
    not run on this worker, an error row saying so)."""
    folder = fmu_case.unpack_dir(sha)
    if not (folder / "modelDescription.xml").is_file():
        return fmu_case.error_row(case, f"the FMU {sha} is not unpacked on this worker ({folder})")
    return fmu_case.run_case(case, folder)


def _plugin_class():
    from distributed.diagnostics.plugin import WorkerPlugin

    class FmuPlugin(WorkerPlugin):
        """Carries the FMU's bytes to each worker and unpacks them there on setup."""

        def __init__(self, data: bytes, sha: str):
            self.data = data
            self.sha = sha
            self.name = f"mcdcm-sweep-fmu-{sha[:16]}"

        def setup(self, worker):
            fmu_case.unpack(self.data, self.sha)

        def teardown(self, worker):
            fmu_case.free_instances()

    return FmuPlugin


def _client(workers: int, scheduler: Optional[str], security=None, connect_timeout: Optional[float] = None):
    from distributed import Client, LocalCluster

    if scheduler:
        from .cluster import connect

        return connect(scheduler, security, connect_timeout), None
    cluster = LocalCluster(
        host="127.0.0.1",
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=40,  # logging.ERROR: no INFO lines between the progress lines
    )
    return Client(cluster), cluster


def run_serial(cases: List[Case], fmu: str, progress: bool = False) -> SweepResult:
    """The cases one after another in this process (the reference the distributed runs are
    compared with); `progress`: report them on stderr."""
    t0 = time.perf_counter()
    data = Path(fmu).read_bytes()
    sha = fmu_case.sha256_bytes(data)
    folder = fmu_case.unpack(data, sha)
    rows = []
    reporter = Reporter(len(cases)) if progress else None
    try:
        for c in cases:
            rows.append(fmu_case.run_case(c, folder))
            if reporter is not None:
                reporter.update(len(rows))
        complete = True
    except KeyboardInterrupt:
        complete = False
    finally:
        if reporter is not None:
            reporter.finish()
    rows.sort(key=lambda r: r["case_id"])
    return SweepResult(rows, complete, sha, time.perf_counter() - t0, workers=0)


def run_dask(
    cases: List[Case],
    fmu: str,
    workers: int = 2,
    scheduler: Optional[str] = None,
    retries: int = 2,
    progress: bool = True,
    on_result: Optional[Callable[[int, object], None]] = None,
    security=None,
    connect_timeout: Optional[float] = None,
) -> SweepResult:
    """Runs the cases on Dask; `progress`: report them on stderr; `on_result(n_done, client)` is
    called after each finished case. `scheduler`: an existing scheduler's address, reached with
    `security` (:func:`mcdcm_sweep.cluster.security_for`'s result for it) within
    `connect_timeout` seconds. Checks first that the FMU has the variables the cases need
    (MissingVariables)."""
    from distributed import as_completed

    fmu_case.check_variables(fmu, cases)
    data = Path(fmu).read_bytes()
    sha = fmu_case.sha256_bytes(data)
    if len({c.case_id for c in cases}) != len(cases):
        raise ValueError("two cases have the same case_id")
    t0 = time.perf_counter()
    client, cluster = _client(workers, scheduler, security, connect_timeout)
    rows = {}
    complete = True
    try:
        client.register_plugin(_plugin_class()(data, sha))
        n_workers = len(client.scheduler_info(n_workers=-1)["workers"]) if scheduler else workers
        futures = client.map(
            _task,
            cases,
            sha=sha,
            key=[f"mcdcm-sweep-{sha[:8]}-{c.case_id}" for c in cases],
            retries=retries,
            pure=False,
        )
        by_key = {f.key: c for f, c in zip(futures, cases)}
        reporter = Reporter(len(cases)) if progress else None
        try:
            done = 0
            for _ in as_completed(futures):
                done += 1
                if reporter is not None:
                    reporter.update(done)
                if on_result is not None:
                    on_result(done, client)
        except KeyboardInterrupt:
            complete = False
        finally:
            if reporter is not None:
                reporter.finish()
        for f in futures:
            case = by_key[f.key]
            if f.status == "finished":
                try:
                    rows[case.case_id] = f.result(timeout=60)
                except Exception as e:
                    rows[case.case_id] = fmu_case.error_row(case, f"{type(e).__name__}: {e}")
            elif f.status == "error":
                e = f.exception()
                rows[case.case_id] = fmu_case.error_row(case, f"task failed: {type(e).__name__}: {e}")
            elif complete:
                # Not finished although every future was waited for: cancelled or lost.
                rows[case.case_id] = fmu_case.error_row(case, f"task ended with status {f.status}")
        if not complete:
            client.cancel(futures)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    out = sorted(rows.values(), key=lambda r: r["case_id"])
    missing = [c.case_id for c in cases if c.case_id not in rows]
    return SweepResult(out, complete and not missing, sha, time.perf_counter() - t0, n_workers, missing)


def fall_rate(rows: List[dict]) -> float:
    """The fraction of cases without error that fell (NaN with none)."""
    ok = [r for r in rows if not r["error"]]
    return sum(bool(r["fallen"]) for r in ok) / len(ok) if ok else math.nan
