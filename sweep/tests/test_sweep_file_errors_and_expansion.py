"""A bad sweep file is an error naming the file, the line and the field, and `mcdcm-sweep run`
writes nothing; expansion is deterministic: the same seed gives the same cases bit for bit,
another seed other draws; degrees in the file are radians in the cases."""

import math
import struct
from pathlib import Path

import pytest

from mcdcm_sweep.cases import expand
from mcdcm_sweep.cli import main
from mcdcm_sweep.sweepfile import SweepError, load_sweep, parse_sweep

GOOD = """\
scenario: scenarios/step_over.yaml
stop_time_s: 0.5
push:
  impulse_Ns: [10, 20]
  direction_deg: {from: 0, to: 270, count: 4}
  onset_s: 0.1
  duration_s: 0.1
model:
  friction: {uniform: [0.3, 0.8]}
  mass_scale: 1.05
  com_offset_m: {x: {uniform: [-0.02, 0.02]}}
samples: 3
sample_seed: 7
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "sweep.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    "old, new, line, field, words",
    [
        ("  onset_s: 0.1\n", "  onset_s: 0.1\n  onset: 0.2\n", 7, "push.onset", "unknown key"),
        ("samples: 3\n", "samples: 3\ncolour: red\n", 13, "colour", "unknown key"),
        ("  impulse_Ns: [10, 20]", "  impulse_Ns: [10, strong]", 4, "push.impulse_Ns[1]", "expected a number"),
        ("samples: 3", "samples: three", 12, "samples", "expected an integer"),
        ("stop_time_s: 0.5", "stop_time_s: [0.5]", 2, "stop_time_s", "expected a single value"),
        ("  friction: {uniform: [0.3, 0.8]}", "  friction: {uniform: [0.3, 2.5]}", 9, "model.friction", "out of range"),
        ("  mass_scale: 1.05", "  mass_scale: 0.2", 10, "model.mass_scale", "out of range"),
        ("{x: {uniform: [-0.02, 0.02]}}", "{x: {uniform: [-0.02, 0.5]}}", 11, "model.com_offset_m.x", "out of range"),
        ("  duration_s: 0.1", "  duration_s: 0", 7, "push.duration_s", "expected > 0"),
        ("  onset_s: 0.1", "  onset_s: 0.7", 6, "push.onset_s", "not before stop_time_s"),
        ("  duration_s: 0.1", "  duration_s: 0.001", 4, "push.impulse_Ns", "at most"),
        ("  friction: {uniform: [0.3, 0.8]}", "  friction: {uniform: [0.8, 0.3]}", 9, "model.friction.uniform", "lo 0.8 > hi 0.3"),
        ("sample_seed: 7\n", "", 8, "sample_seed", "missing"),
        ("scenario: scenarios/step_over.yaml\n", "", 1, "scenario", "missing"),
        ("stop_time_s: 0.5\n", "robot: [g1]\nstop_time_s: 0.5\n", 2, "robot", "expected a single value"),
        ("stop_time_s: 0.5\n", "robot: ''\nstop_time_s: 0.5\n", 2, "robot", "expected a non-empty string"),
        ("samples: 3\n", "samples: 3\ncalibrate: 1\n", 13, "calibrate", "expected true or false"),
        ("samples: 3\n", "samples: 3\ncalibrate: [true]\n", 13, "calibrate", "expected a single value"),
    ],
)
def test_bad_file_names_file_line_and_field_and_writes_nothing(tmp_path, capsys, old, new, line, field, words):
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(SweepError) as e:
        load_sweep(path)
    err = e.value
    assert (err.file, err.line, err.field) == (str(path), line, field), str(err)
    assert words in err.message, str(err)
    assert str(err).startswith(f"{path}:{line}: {field}: ")
    out = tmp_path / "out"
    # The FMU is not even looked at: the file's error comes first, and nothing is written.
    assert main(["run", str(path), "--out", str(out), "--fmu", str(tmp_path / "none.fmu")]) == 2
    assert f"{path}:{line}: {field}:" in capsys.readouterr().err
    assert not out.exists()


def test_good_file_expands_with_degrees_as_radians():
    sweep = parse_sweep(GOOD, "good.yaml")
    cases = expand(sweep)
    assert len(cases) == 3 * 2 * 4  # samples x impulses x directions
    assert [c.push_direction_rad for c in cases[:8:2]] == [math.radians(d) for d in (0, 90, 180, 270)]
    assert {c.mass_scale for c in cases} == {1.05}
    assert all(math.isnan(c.com_offset_y_m) and math.isnan(c.com_offset_z_m) for c in cases)
    assert all(0.3 <= c.friction <= 0.8 and -0.02 <= c.com_offset_x_m <= 0.02 for c in cases)
    # One draw per sample, shared by the sample's push cases.
    assert len({c.friction for c in cases}) == 3
    assert [c.case_id for c in cases] == sorted(c.case_id for c in cases)
    assert len({c.case_id for c in cases}) == len(cases)


def bits(cases):
    return [tuple(struct.pack("<d", v) if isinstance(v, float) else v for v in c.params().values()) for c in cases]


def test_same_seed_same_cases_other_seed_other_draws():
    a = expand(parse_sweep(GOOD, "a.yaml"))
    b = expand(parse_sweep(GOOD, "b.yaml"))
    assert bits(a) == bits(b)
    c = expand(parse_sweep(GOOD.replace("sample_seed: 7", "sample_seed: 8"), "c.yaml"))
    assert len(c) == len(a)
    assert all(x.friction != y.friction for x, y in zip(a, c))
    assert all(x.case_id != y.case_id for x, y in zip(a, c))
    # The push grid does not depend on the seed.
    assert [x.push_direction_rad for x in a] == [y.push_direction_rad for y in c]


def test_shipped_sweeps_are_valid():
    root = Path(__file__).resolve().parents[1] / "sweeps"
    push = expand(load_sweep(root / "step_over_push.yaml"))
    assert len(push) == 4 * 16 * 8
    assert sorted({c.push_onset_s for c in push}) == [0.15, 0.55, 2.0, 3.7]
    assert max(c.push_impulse_Ns for c in push) == 60.0
    assert all(math.isnan(c.stop_time_s) for c in push)  # each case's plan + 1 s
    mc = expand(load_sweep(root / "step_over_montecarlo.yaml"))
    assert len(mc) == 500 and not any(c.has_push() for c in mc)
    assert all(0.3 <= c.friction <= 0.8 and 0.9 <= c.mass_scale <= 1.1 for c in mc)
    assert all(max(abs(c.com_offset_x_m), abs(c.com_offset_y_m), abs(c.com_offset_z_m)) <= 0.02 for c in mc)
    for robot, name, count, line in [("g1", "g1_step_over_montecarlo.yaml", 500, 8),
                                     ("g1", "g1_step_over_push.yaml", 256, 16),
                                     ("talos", "talos_step_over_montecarlo.yaml", 500, 8)]:
        sweep = load_sweep(root / name)
        assert (sweep.robot, sweep.robot_line) == (f"scenarios/robots/{robot}.yaml", line), name
        assert len(expand(sweep)) == count and sweep.scenario == f"scenarios/{robot}/step_over.yaml"
    assert load_sweep(root / "step_over_montecarlo.yaml").robot is None  # TORO's

