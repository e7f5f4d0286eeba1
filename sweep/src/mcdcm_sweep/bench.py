"""Scaling benchmark: the same cases on a LocalCluster of 1 and then of 2 workers, in one run.

Reports the wall time of each (s; cluster start and the FMU's distribution included, each
worker plans once), the sum of the cases' own wall times and its ratio to the run's wall time
(the cases running at once on average), the speedup T_1 / T_2, ``os.getloadavg()`` before and after, and whether
both runs gave the same rows (every column but run_time_s and worker).
"""

from __future__ import annotations

import os
from typing import List

from .cases import Case
from .compare import rows_equal
from .runner import run_dask


def bench(cases: List[Case], fmu: str, worker_counts=(1, 2)) -> dict:
    out = {"cases": len(cases), "loadavg_before": list(os.getloadavg()), "runs": []}
    first = None
    for n in worker_counts:
        res = run_dask(cases, fmu, workers=n, progress=False)
        errors = sum(1 for r in res.rows if r["error"])
        busy = sum(r["run_time_s"] for r in res.rows)
        out["runs"].append(
            {
                "workers": n,
                "wall_time_s": res.wall_time_s,
                # Sum of the cases' wall times on their workers: divided by the run's wall time,
                # how many cases ran at once on average.
                "case_time_sum_s": busy,
                "concurrency": busy / res.wall_time_s,
                "errors": errors,
                "loadavg_after": list(os.getloadavg()),
            }
        )
        if first is None:
            first = res.rows
        else:
            out["same_rows"] = rows_equal(first, res.rows)
    out["loadavg_after"] = list(os.getloadavg())
    t = [r["wall_time_s"] for r in out["runs"]]
    out["speedup"] = t[0] / t[-1] if len(t) > 1 and t[-1] > 0 else float("nan")
    return out
