"""Fixtures of the mcdcm-sweep tests: the FMU (MCDCM_FMU; the FMU tests skip, saying so, only
when it is unset), a check that it has the variables of the perturbation interface (a test
that needs them fails with the list of what is missing, never skips), and the short cases the
determinism and fault tests share, run once serially in this process as their reference."""

import math
import os
import zipfile
from pathlib import Path

import pytest

from mcdcm_sweep.cases import make_case

SWEEP_DIR = Path(__file__).resolve().parents[1]
STOP_S = 0.4  # s of step_over per case: the push tests' onsets lie in the first stance


@pytest.fixture(scope="session")
def fmu_file() -> str:
    p = os.environ.get("MCDCM_FMU")
    if not p:
        pytest.skip("MCDCM_FMU is not set (tests/run exports it after packaging the FMU)")
    assert Path(p).is_file(), f"MCDCM_FMU={p} is not a file"
    return p


@pytest.fixture(scope="session")
def fmu(fmu_file) -> str:
    """The FMU, failing (not skipping) when it lacks the push inputs, model parameters or
    metrics outputs the sweep needs."""
    from mcdcm_sweep.fmu_case import MissingVariables, check_variables

    try:
        check_variables(fmu_file, short_cases())
    except MissingVariables as e:
        pytest.fail(f"this test needs the FMU of issue 15: {e}")
    return fmu_file


def short_cases(n: int = 50):
    """n cases of STOP_S seconds: pushes of 0..90 N·s from 8 directions at 0.05 s and 0.15 s
    (some fall), with and without model errors."""
    out = []
    for i in range(n):
        params = dict(stop_time_s=STOP_S)
        if i % 5 != 4:
            params.update(
                push_impulse_Ns=float(30 * (i % 5)),
                push_direction_rad=2 * math.pi * (i % 8) / 8,
                push_onset_s=0.05 if i % 2 else 0.15,
                push_duration_s=0.1,
            )
        if i % 3 == 1:
            params.update(friction=0.3 + 0.01 * i, mass_scale=0.9 + 0.004 * i, com_offset_x_m=0.0005 * (i - 25))
        out.append(make_case(i, **params))
    return out


@pytest.fixture(scope="session")
def cases():
    return short_cases()


@pytest.fixture(scope="session")
def serial_rows(fmu, cases):
    from mcdcm_sweep.runner import run_serial

    res = run_serial(cases, fmu)
    assert res.complete
    return res.rows


def renamed_fmu(src: str, dst: Path, old: str, new: str) -> Path:
    """A copy of the FMU whose modelDescription calls the variable `old` `new`."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = data.replace(f'name="{old}"'.encode(), f'name="{new}"'.encode())
            zout.writestr(item, data)
    return dst
