"""The command line: ``mcdcm-sweep run | plot | table | bench``."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import List, Optional

FMU_HELP = (
    "the FMU: --fmu PATH or the environment variable MCDCM_FMU; build it with "
    "`cargo run --release -p mcdcm-fmu --bin mcdcm-fmu-package` "
    "(writes target/fmu/MultiContactDcm.fmu, or $CARGO_TARGET_DIR/fmu/; for a sweep file with "
    "`robot: R`, add `-- --robot R`, which writes RobotDcm_<name>.fmu)"
)


class CliError(Exception):
    pass


def _fmu(arg: Optional[str]) -> str:
    path = arg or os.environ.get("MCDCM_FMU")
    if not path:
        raise CliError(f"no FMU given: {FMU_HELP}")
    if not Path(path).is_file():
        raise CliError(f"{path} is not a file: {FMU_HELP}")
    return path


def _cases(sweep_file: str, limit: Optional[int]):
    from .cases import expand
    from .sweepfile import load_sweep

    sweep = load_sweep(sweep_file)
    cases = expand(sweep)
    if limit is not None:
        if limit < 1:
            raise CliError(f"--limit {limit}: expected >= 1")
        cases = cases[:limit]
    return sweep, cases


def _security(a):
    """The Security for `--scheduler` (None: tcp:// on this host, or no scheduler); refuses
    TLS options without a scheduler."""
    from .cluster import security_for

    tls = [o for o, v in (("--tls-ca-file", a.tls_ca_file), ("--tls-cert", a.tls_cert), ("--tls-key", a.tls_key)) if v is not None]
    if a.connect_timeout is not None and not a.connect_timeout > 0:
        raise CliError(f"--connect-timeout {a.connect_timeout}: expected > 0 s")
    if not a.scheduler:
        if tls or a.connect_timeout is not None:
            given = tls + (["--connect-timeout"] if a.connect_timeout is not None else [])
            raise CliError(f"{', '.join(given)}: only with --scheduler (a LocalCluster runs on this host)")
        return None
    return security_for(a.scheduler, a.tls_ca_file, a.tls_cert, a.tls_key)


def cmd_run(a) -> int:
    from .fmu_case import check_robot, check_variables
    from .runner import fall_rate, run_dask, run_serial
    from .table import write_table

    sweep, cases = _cases(a.sweep, a.limit)
    fmu = _fmu(a.fmu)
    if a.workers < 0:
        raise CliError(f"--workers {a.workers}: expected >= 0 (0: in this process)")
    security = _security(a)
    check_variables(fmu, cases)
    check_robot(fmu, sweep)
    where = a.scheduler or (f"a LocalCluster of {a.workers} workers" if a.workers else "this process")
    print(f"{len(cases)} cases of {sweep.path} on {where}", file=sys.stderr)
    if a.workers == 0 and not a.scheduler:
        res = run_serial(cases, fmu, progress=True)
    else:
        res = run_dask(
            cases, fmu, workers=a.workers, scheduler=a.scheduler, retries=a.retries,
            security=security, connect_timeout=a.connect_timeout,
        )
    meta = {
        "sweep_file": sweep.path,
        "sweep_text": sweep.text,
        "fmu": str(fmu),
        "fmu_sha256": res.fmu_sha256,
        "cases": len(cases),
        "complete": res.complete,
        "wall_time_s": res.wall_time_s,
        "workers": res.workers,
        "scheduler": a.scheduler or "",
    }
    path = write_table(res.rows, a.out, meta)
    errors = sum(1 for r in res.rows if r["error"])
    rate = fall_rate(res.rows)
    print(
        f"{len(res.rows)}/{len(cases)} cases in {res.wall_time_s:.1f} s: fell "
        f"{'n/a' if math.isnan(rate) else f'{100 * rate:.1f} %'}, {errors} errors -> {path}",
        file=sys.stderr,
    )
    if not res.complete:
        print("interrupted: the table holds the finished cases only", file=sys.stderr)
        return 130
    return 0


def cmd_plot(a) -> int:
    from .plot import plot_dir

    written = plot_dir(a.dir)
    for p in written:
        print(p)
    if not written:
        print("no push cases and no Monte-Carlo cases: nothing to plot", file=sys.stderr)
    return 0


def cmd_table(a) -> int:
    from .capture import limits
    from .recovery import markdown_table, push_rows
    from .runner import fall_rate
    from .table import read_table

    rows, meta = read_table(a.dir)
    sys.stdout.write(markdown_table(rows, limits(rows, meta) if push_rows(rows) else None))
    mc = [r for r in rows if not math.isfinite(r["push_impulse_Ns"])]
    if mc:
        rate = fall_rate(mc)
        n = sum(1 for r in mc if not r["error"])
        print(f"\nMonte-Carlo cases (no push): {len(mc)}, fell {'n/a' if math.isnan(rate) else f'{100 * rate:.1f} %'} of {n} without error")
    return 0


def cmd_bench(a) -> int:
    from .bench import bench
    from .fmu_case import check_robot, check_variables

    sweep, cases = _cases(a.sweep, None)
    if a.cases < 1:
        raise CliError(f"--cases {a.cases}: expected >= 1")
    cases = cases[: a.cases]
    if a.stop_time is not None:
        from .cases import make_case

        if not a.stop_time > 0:
            raise CliError(f"--stop-time {a.stop_time}: expected > 0 s")
        cases = [
            make_case(c.index, **{k: v for k, v in c.params().items() if k not in ("index", "case_id", "stop_time_s")}, stop_time_s=a.stop_time)
            for c in cases
        ]
    fmu = _fmu(a.fmu)
    check_variables(fmu, cases)
    check_robot(fmu, sweep)
    out = bench(cases, fmu)
    print(json.dumps(out, indent=2))
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mcdcm-sweep", description="Push-recovery and Monte-Carlo sweeps of MultiContactDcm.fmu (TORO) or a URDF robot's RobotDcm FMU on Dask")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a sweep file's cases; write DIR/results.parquet")
    r.add_argument("sweep", metavar="SWEEP.yaml")
    r.add_argument("--out", required=True, metavar="DIR")
    r.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2; 0: serially in this process)")
    r.add_argument(
        "--scheduler", metavar="ADDR",
        help="an existing Dask scheduler (then --workers is ignored): tls://HOST:PORT with --tls-ca-file, "
        "--tls-cert, --tls-key (or Dask's distributed.comm.tls configuration); plain tcp://127.0.0.1:PORT "
        "only for a scheduler on this host",
    )
    r.add_argument("--tls-ca-file", metavar="PEM", help="the cluster's CA certificate (a tls:// scheduler)")
    r.add_argument("--tls-cert", metavar="PEM", help="this client's certificate, signed by that CA")
    r.add_argument("--tls-key", metavar="PEM", help="its private key (omit if --tls-cert holds it)")
    r.add_argument(
        "--connect-timeout", type=float, metavar="S",
        help="seconds to reach the scheduler (default: Dask's distributed.comm.timeouts.connect, 30 s)",
    )
    r.add_argument("--fmu", metavar="PATH", help="MultiContactDcm.fmu, or the RobotDcm FMU of the sweep file's robot (default: $MCDCM_FMU)")
    r.add_argument("--limit", type=int, metavar="N", help="only the first N cases")
    r.add_argument("--retries", type=int, default=2, help="retries of a failed task (default 2)")
    r.set_defaults(fn=cmd_run)
    pl = sub.add_parser("plot", help="push-recovery map and Monte-Carlo histograms of DIR as PNG")
    pl.add_argument("dir", metavar="DIR")
    pl.set_defaults(fn=cmd_plot)
    t = sub.add_parser("table", help="largest recovered push per direction and onset beside J_max (mcdcm capture) and their ratio (Markdown)")
    t.add_argument("dir", metavar="DIR")
    t.set_defaults(fn=cmd_table)
    b = sub.add_parser("bench", help="the same cases on 1 then 2 workers: wall times and speedup")
    b.add_argument("sweep", metavar="SWEEP.yaml")
    b.add_argument("--cases", type=int, default=100, help="the first N cases of the file (default 100)")
    b.add_argument("--stop-time", type=float, metavar="S", help="stop every case at S seconds (default: the file's)")
    b.add_argument("--fmu", metavar="PATH")
    b.set_defaults(fn=cmd_bench)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    from .cluster import ConnectError, SchedulerError
    from .fmu_case import MissingVariables, WrongFmu
    from .sweepfile import SweepError

    a = parser().parse_args(argv)
    try:
        return a.fn(a)
    except (CliError, SweepError, MissingVariables, WrongFmu, SchedulerError, FileNotFoundError) as e:
        print(f"mcdcm-sweep: error: {e}", file=sys.stderr)
        return 2
    except ConnectError as e:
        print(f"mcdcm-sweep: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
