"""A case whose FMU call returns fmi2Error (a mass scale out of range, a NaN push force) is a row
with the error and the FMU's log message; the other cases are complete and equal to their serial
runs, also the ones a worker ran after the failed case on a new instance."""

import math

import pytest

from mcdcm_sweep.cases import make_case
from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.fmu_case import MissingVariables, check_variables
from mcdcm_sweep.runner import run_dask, run_serial

from conftest import STOP_S, renamed_fmu


def test_out_of_range_parameter_and_nan_push_are_error_rows(fmu, cases, serial_rows):
    bad_mass = make_case(1000, stop_time_s=STOP_S, mass_scale=3.0)
    bad_push = make_case(
        1001, stop_time_s=STOP_S, push_impulse_Ns=20.0, push_direction_rad=math.nan, push_onset_s=0.1, push_duration_s=0.1
    )
    good = cases[:6]
    mixed = [good[0], bad_mass, good[1], good[2], bad_push, good[3], good[4], good[5]]
    for res in (run_serial(mixed, fmu), run_dask(mixed, fmu, workers=2, progress=False)):
        assert res.complete and len(res.rows) == len(mixed)
        rows = {r["case_id"]: r for r in res.rows}
        e = rows[bad_mass.case_id]["error"]
        assert "fmi2SetReal" in e and "plant.massScale" in e, e
        e = rows[bad_push.case_id]["error"]
        assert "fmi2SetReal" in e and "push.f" in e, e
        for bad in (bad_mass, bad_push):
            r = rows[bad.case_id]
            assert math.isnan(r["com_rms_m"]) and not r["fallen"]
            # The row carries the case's parameters (NaN equal to NaN).
            assert row_differences(bad.params(), {k: r[k] for k in bad.params()}) == []
        for c, s in zip(good, serial_rows):
            assert row_differences(s, rows[c.case_id]) == [], c.case_id


def test_fmu_without_the_sweep_variables_is_a_clear_error(fmu, tmp_path, capsys):
    from mcdcm_sweep.cli import main

    old = renamed_fmu(fmu, tmp_path / "old.fmu", "metrics.comRms", "metrics.comRmsOld")
    with pytest.raises(MissingVariables) as e:
        check_variables(str(old), [make_case(0)])
    assert e.value.missing == ["metrics.comRms"] and "mcdcm-fmu-package" in str(e.value)
    sweep = tmp_path / "s.yaml"
    sweep.write_text("scenario: scenarios/step_over.yaml\nstop_time_s: 0.2\n")
    out = tmp_path / "out"
    assert main(["run", str(sweep), "--out", str(out), "--fmu", str(old)]) == 2
    assert "lacks the variable(s) metrics.comRms" in capsys.readouterr().err
    assert not out.exists()
