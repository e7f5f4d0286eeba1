"""Progress off a terminal is a log, not a bar: `mcdcm-sweep run` with its stdout and stderr
piped prints one line at each tenth of the cases (cases done, elapsed, rate) and no carriage
return, on a LocalCluster and serially; on a terminal the Reporter redraws one line in place."""

import io
import re
import subprocess
import sys

from mcdcm_sweep.progress import Reporter

# 20 short cases: a bar redrawn per case would be 20 updates, the log is 10 lines.
SWEEP = """\
scenario: scenarios/step_over.yaml
stop_time_s: 0.05
push:
  impulse_Ns: {from: 1, to: 20, count: 20}
  direction_deg: 90
  onset_s: 0.01
  duration_s: 0.02
"""
PROGRESS = re.compile(r"^run: \[[# ]{20}\] +(\d+\.\d)% (\d+)/20 cases, \d+\.\d s, [\d.e+-]+ cases/s$")


def progress_lines(stderr: str):
    return [m for m in map(PROGRESS.match, stderr.splitlines()) if m]


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "mcdcm_sweep", "run", *args],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600,
    )


def test_reporter_logs_tenths_off_a_terminal():
    out = io.StringIO()
    r = Reporter(512, stream=out, tty=False)
    for done in range(1, 513):
        r.update(done)
    r.finish()
    text = out.getvalue()
    assert "\r" not in text
    counts = [int(m.group(1)) for m in re.finditer(r"^run: \[[# ]{20}\] +\d+\.\d% (\d+)/512 cases, ", text, re.M)]
    # One line per tenth, each at the first case count that reaches it; nothing else.
    assert counts == [-(-512 * k // 10) for k in range(1, 11)], text
    assert len(text.splitlines()) == 10 and "100.0% 512/512 cases" in text.splitlines()[-1]


def test_reporter_is_a_bar_on_a_terminal():
    out = io.StringIO()
    r = Reporter(4, stream=out, tty=True)
    for done in range(1, 5):
        r.update(done)
    r.finish()
    text = out.getvalue()
    # Every case redraws the one line in place; finish() ends it.
    assert text.count("\r\x1b[2K") == 4 and text.count("\n") == 1 and text.endswith("\n"), repr(text)
    assert text.split("\r\x1b[2K")[-1].startswith("run: [" + "#" * 30 + "] 100.0% 4/4 cases, "), repr(text)


def test_piped_run_prints_a_line_per_tenth(fmu, tmp_path):
    sweep = tmp_path / "progress.yaml"
    sweep.write_text(SWEEP)
    for workers in ("2", "0"):  # a LocalCluster, then serially in this process
        p = run_cli(str(sweep), "--out", str(tmp_path / f"out{workers}"), "--workers", workers, "--fmu", fmu)
        assert p.returncode == 0, p.stderr
        assert "\r" not in p.stdout + p.stderr, p.stderr
        found = progress_lines(p.stderr)
        assert len(found) == 10, p.stderr
        assert [int(m.group(2)) for m in found] == list(range(2, 21, 2)), p.stderr
        assert found[-1].group(1) == "100.0"
        # Nothing else on stderr repeats per case: the header, the ten lines, the summary.
        assert len(p.stderr.splitlines()) <= 15, p.stderr
        assert p.stdout == ""
