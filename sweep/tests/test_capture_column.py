"""`mcdcm-sweep table` and `plot` show J_max beside the largest recovered push: the physical
limit `mcdcm capture` computes at each onset and direction of the sweep (on its scenario and
planner seed), and the ratio recovered / J_max. The table's J_max is the number a direct
`mcdcm capture` call gives for the same point, its ratio the recovered impulse over it; without
the CLI the table and the map still come out, saying why J_max is missing."""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

from mcdcm_sweep.capture import Limits, limits, uniform_count
from mcdcm_sweep.cases import make_case
from mcdcm_sweep.fmu_case import empty_result
from mcdcm_sweep.table import write_table

REPO = Path(__file__).resolve().parents[2]
ONSETS = [0.15, 2.0]  # s: double support (σ1) and single support with the hand (σ3)
DIRECTIONS_DEG = [0, 90, 180, 270]
IMPULSES = [2.5, 5.0, 10.0, 20.0]


def synthetic_rows():
    """Push rows of step_over that recover up to 10 N·s except to the right (270°), where they
    recover 2.5 N·s; no FMU is run (the J_max columns do not depend on the rows' metrics)."""
    rows = []
    i = 0
    for t in ONSETS:
        for deg in DIRECTIONS_DEG:
            for j in IMPULSES:
                case = make_case(
                    i, scenario="scenarios/step_over.yaml", push_impulse_Ns=j,
                    push_direction_rad=math.radians(deg), push_onset_s=t, push_duration_s=0.1,
                )
                row = case.params()
                row.update(empty_result())
                row["fallen"] = j > (2.5 if deg == 270 else 10.0)
                rows.append(row)
                i += 1
    return rows


@pytest.fixture(scope="module")
def cli() -> Path:
    p = os.environ.get("MCDCM_CLI")
    if not p:
        pytest.skip("MCDCM_CLI is not set (tests/run exports it)")
    assert Path(p).is_file(), f"MCDCM_CLI={p} is not a file"
    return Path(p)


def table_lines(out: str):
    """{direction deg: cells} of the Markdown table printed by `mcdcm-sweep table`."""
    lines = out.splitlines()
    cells = {}
    for line in lines[2:]:
        if not line.startswith("| "):
            break
        parts = [c.strip() for c in line.strip("|").split("|")]
        cells[float(parts[0])] = parts[1:]
    return lines[0], cells


def test_uniform_direction_count():
    assert uniform_count([0.0, math.pi]) == 2
    assert uniform_count([math.radians(d) for d in (0, 90, 180, 270)]) == 4
    assert uniform_count([math.radians(22.5 * k) for k in range(16)]) == 16
    assert uniform_count([math.radians(45)]) == 8
    assert uniform_count([0.1]) is None


def test_table_shows_j_max_and_the_ratio(cli, tmp_path, monkeypatch, capsys):
    from mcdcm_sweep.cli import main

    out = tmp_path / "sweep"
    write_table(synthetic_rows(), out, {"fmu": os.environ.get("MCDCM_FMU", "")})
    # Without the FMU at hand the scenario is found relative to the current folder.
    monkeypatch.chdir(REPO)
    assert main(["table", str(out)]) == 0
    printed = capsys.readouterr().out
    head, cells = table_lines(printed)
    assert head == "| direction (deg) | onset 0.15 s | J_max | ratio | onset 2 s | J_max | ratio |", printed
    assert "J_max (N·s): mcdcm capture scenarios/step_over.yaml, seed 1" in printed

    # The reference: mcdcm capture called here on the same points.
    ref = tmp_path / "ref.json"
    done = subprocess.run(
        [str(cli), "capture", str(REPO / "scenarios/step_over.yaml"), "--t", "0.15,2.0", "--directions", "4", "--json", str(ref), "-q"],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stderr
    records = json.loads(ref.read_text())["records"]
    assert len(records) == 8
    for rec in records:
        deg = round(math.degrees(rec["direction"]))
        k = ONSETS.index(rec["t"])
        recovered, j_cell, ratio_cell = cells[deg][3 * k: 3 * k + 3]
        expect_recovered = 2.5 if deg == 270 else 10.0
        assert recovered.startswith(f"{expect_recovered:g}"), (deg, rec["t"], cells[deg])
        assert j_cell == f"{rec['j_max']:.1f}", (deg, rec["t"], cells[deg])
        assert ratio_cell == f"{expect_recovered / rec['j_max']:.2f}", (deg, rec["t"], cells[deg])
    # Both feet hold far more to the right than the 2.5 N·s these rows recover.
    right = next(r for r in records if r["t"] == 0.15 and round(math.degrees(r["direction"])) == 270)
    assert right["j_max"] > 20

    # The map draws the J_max curve (and says nothing is missing).
    from mcdcm_sweep.plot import plot_dir

    written = plot_dir(out)
    assert out / "push_recovery_map.png" in written
    assert (out / "push_recovery_map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_without_the_cli_the_table_says_so(tmp_path, monkeypatch, capsys):
    from mcdcm_sweep.cli import main
    from mcdcm_sweep.plot import plot_dir

    out = tmp_path / "sweep"
    write_table(synthetic_rows(), out, {"fmu": ""})
    monkeypatch.chdir(REPO)
    monkeypatch.setenv("MCDCM_CLI", str(tmp_path / "no-mcdcm"))
    assert main(["table", str(out)]) == 0
    printed = capsys.readouterr().out
    _, cells = table_lines(printed)
    assert all(c[1] == "n/a" and c[2] == "n/a" for c in cells.values()), printed
    assert f"J_max not computed: MCDCM_CLI={tmp_path / 'no-mcdcm'} is not a file" in printed
    # Neither the variable nor a binary on PATH.
    monkeypatch.delenv("MCDCM_CLI")
    monkeypatch.setenv("PATH", str(tmp_path))
    lim = limits(synthetic_rows(), {})
    assert not lim.values and "the mcdcm CLI was not found" in lim.note
    assert (out / "push_recovery_map.png") in plot_dir(out)


def test_a_failing_capture_is_a_note(tmp_path, monkeypatch):
    fake = tmp_path / "mcdcm"
    fake.write_text("#!/bin/sh\necho 'error: boom' >&2\nexit 1\n")
    fake.chmod(0o755)
    monkeypatch.setenv("MCDCM_CLI", str(fake))
    monkeypatch.chdir(REPO)
    lim = limits(synthetic_rows(), {})
    assert lim.values == {} and lim.note == "J_max not computed: mcdcm capture exited 1: error: boom"
    assert isinstance(lim, Limits)
