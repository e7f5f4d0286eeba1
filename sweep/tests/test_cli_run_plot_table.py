"""`mcdcm-sweep run` writes one Parquet table with the cases' parameters, the metrics and the
metadata (sweep file, FMU SHA-256, versions); `plot` draws the push-recovery map and the
Monte-Carlo histograms; `table` prints the largest recovered push per direction and onset
(beside J_max and the ratio, test_capture_column.py)."""

import hashlib
import math
import os
import subprocess
import sys
from pathlib import Path

from mcdcm_sweep.table import read_table

SWEEP = """\
scenario: scenarios/step_over.yaml
stop_time_s: 0.3
push:
  impulse_Ns: [10, 60]
  direction_deg: [0, 180]
  onset_s: [0.05]
  duration_s: 0.1
"""
MC = """\
scenario: scenarios/step_over.yaml
stop_time_s: 0.3
model:
  friction: {uniform: [0.3, 0.8]}
  mass_scale: {uniform: [0.9, 1.1]}
  com_offset_m: {uniform: [-0.02, 0.02]}
samples: 3
sample_seed: 1
"""


def cli(*args, env=None):
    return subprocess.run([sys.executable, "-m", "mcdcm_sweep", *args], capture_output=True, text=True, timeout=600, env=env)


def test_run_plot_and_table(fmu, tmp_path):
    push_file = tmp_path / "push.yaml"
    push_file.write_text(SWEEP)
    mc_file = tmp_path / "mc.yaml"
    mc_file.write_text(MC)
    out_push, out_mc = tmp_path / "push", tmp_path / "mc"
    # A temporary folder of its own: the workers unpack the FMU from the bytes the worker
    # plugin carries, into a folder named by its SHA-256 (no shared copy to find).
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    sha = hashlib.sha256(Path(fmu).read_bytes()).hexdigest()
    p = cli("run", str(push_file), "--out", str(out_push), "--workers", "2", "--fmu", fmu, env={**os.environ, "TMPDIR": str(tmp)})
    assert p.returncode == 0, p.stderr
    assert (tmp / f"mcdcm-sweep-fmu-{sha[:24]}" / "modelDescription.xml").is_file()
    # Off a terminal: progress lines, no bar (test_progress_off_a_terminal.py counts them).
    assert "\r" not in p.stdout + p.stderr
    assert "run: [####################] 100.0% 4/4 cases" in p.stderr
    p = cli("run", str(mc_file), "--out", str(out_mc), "--workers", "0", "--fmu", fmu, "--limit", "2")
    assert p.returncode == 0, p.stderr

    rows, meta = read_table(out_push)
    assert len(rows) == 4 and meta["complete"] and meta["sweep_text"] == SWEEP
    assert meta["fmu_sha256"] == hashlib.sha256(Path(fmu).read_bytes()).hexdigest()
    assert {"fmpy", "dask", "pyarrow", "numpy", "mcdcm_sweep"} <= set(meta["versions"])
    for col in ("fallen", "fall_time_s", "com_rms_m", "com_max_m", "final_com_error_m", "max_tilt_rad",
                "foot_slip_m", "hand_slip_m", "run_time_s", "worker", "error", "push_direction_rad"):
        assert col in rows[0]
    assert [r["push_direction_rad"] for r in rows] == [0.0, 0.0, math.pi, math.pi]
    assert all(not r["error"] and r["run_time_s"] > 0 for r in rows)
    mc_rows, mc_meta = read_table(out_mc)
    assert len(mc_rows) == 2 and mc_meta["cases"] == 2 and mc_meta["workers"] == 0

    p = cli("plot", str(out_push))
    assert p.returncode == 0, p.stderr
    png = out_push / "push_recovery_map.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    p = cli("plot", str(out_mc))
    assert p.returncode == 0 and (out_mc / "montecarlo_histograms.png").stat().st_size > 1000

    p = cli("table", str(out_push))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0] == "| direction (deg) | onset 0.05 s | J_max | ratio |"
    by_dir = {r["push_direction_rad"]: r for r in rows}
    for line, d in zip(lines[2:4], (0.0, math.pi)):
        # The cell is the largest impulse that did not fall, computed here from the rows.
        ok = [r["push_impulse_Ns"] for r in rows if r["push_direction_rad"] == d and not r["fallen"]]
        expect = f"{max(ok):g}" if ok else "—"
        assert line.startswith(f"| {math.degrees(d):g} | {expect}"), (line, by_dir)


def test_no_fmu_is_an_error_saying_how_to_build_it(tmp_path, monkeypatch, capsys):
    from mcdcm_sweep.cli import main

    monkeypatch.delenv("MCDCM_FMU", raising=False)
    f = tmp_path / "s.yaml"
    f.write_text("scenario: scenarios/step_over.yaml\n")
    assert main(["run", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "MCDCM_FMU" in err and "mcdcm-fmu-package" in err
    assert not (tmp_path / "o").exists()
