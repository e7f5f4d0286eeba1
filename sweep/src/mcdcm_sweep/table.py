"""The result table: one Parquet file (pyarrow), one row per case, sorted by case_id.

Columns: the case's parameters (cases.Case, SI units, directions in rad, NaN: not set), then
``calibrate`` (bool) among them, then ``fallen`` (bool), ``fall_time_s`` (s, NaN if it did not fall), ``com_rms_m``, ``com_max_m``,
``final_com_error_m`` (m, |x − x_d|), ``max_tilt_rad`` (rad), ``foot_slip_m``, ``hand_slip_m``
(m), ``sim_time_s`` (s simulated), ``run_time_s`` (s of wall time on the worker), ``worker``
(its address) and ``error`` (empty, or the message and the FMU's log lines). The schema's
metadata key ``mcdcm_sweep`` holds JSON: the sweep file (path and text), the FMU's SHA-256, the
versions of Python and the packages, whether the sweep completed and its wall time.
"""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path
from typing import List, Optional

from .cases import PARAM_FIELDS
from .fmu_case import RESULT_FIELDS

RESULTS = "results.parquet"
META_KEY = b"mcdcm_sweep"

_INT = {"index", "planner_seed", "sample"}
_STR = {"case_id", "scenario", "worker", "error"}
_BOOL = {"fallen", "calibrate"}


def _schema():
    import pyarrow as pa

    def typ(name):
        if name in _INT:
            return pa.int64()
        if name in _STR:
            return pa.string()
        if name in _BOOL:
            return pa.bool_()
        return pa.float64()

    return pa.schema([pa.field(n, typ(n)) for n in PARAM_FIELDS + RESULT_FIELDS])


def versions() -> dict:
    import dask
    import distributed
    import fmpy
    import numpy
    import pyarrow

    from . import __version__

    return {
        "mcdcm_sweep": __version__,
        "python": platform.python_version(),
        "fmpy": fmpy.__version__,
        "dask": dask.__version__,
        "distributed": distributed.__version__,
        "numpy": numpy.__version__,
        "pyarrow": pyarrow.__version__,
    }


def write_table(rows: List[dict], out_dir, metadata: dict) -> Path:
    """Writes DIR/results.parquet (through a temporary file renamed into place)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = _schema()
    columns = {n: [r[n] for r in rows] for n in schema.names}
    meta = dict(metadata)
    meta["versions"] = versions()
    table = pa.table(columns, schema=schema.with_metadata({META_KEY: json.dumps(meta).encode()}))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / RESULTS
    tmp = out / (RESULTS + ".partial")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    return path


def read_table(path) -> tuple:
    """(rows as dicts, metadata) of DIR/results.parquet or of the file itself."""
    import pyarrow.parquet as pq

    p = Path(path)
    if p.is_dir():
        p = p / RESULTS
    t = pq.read_table(p)
    raw: Optional[bytes] = (t.schema.metadata or {}).get(META_KEY)
    return t.to_pylist(), json.loads(raw) if raw else {}
