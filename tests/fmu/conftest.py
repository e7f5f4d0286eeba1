"""Shared fixtures of the FMU tests: the packaged FMU, its unpacked folder, the CLI's plans
(the independent reference), and FMU2Slave instances whose log messages the tests can read."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

REPO = Path(__file__).resolve().parents[2]


def target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    p = Path(os.environ.get("MCDCM_FMU", target_dir() / "fmu" / "MultiContactDcm.fmu"))
    assert p.is_file(), f"{p} is missing: build it with the packaging command (README)"
    return p


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory) -> Path:
    from fmpy import extract

    return Path(extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("fmu"))))


@pytest.fixture(scope="session")
def model(unzipped):
    from fmpy import read_model_description

    return read_model_description(str(unzipped))


@pytest.fixture(scope="session")
def ssp_path() -> Path:
    """closed_loop.ssp: MCDCM_SSP (tests/run exports it), else $CARGO_TARGET_DIR/fmu/."""
    p = Path(os.environ.get("MCDCM_SSP", target_dir() / "fmu" / "closed_loop.ssp"))
    assert p.is_file(), f"{p} is missing: build it with the packaging command (fmu/README.md)"
    return p


def cli_binary() -> Path:
    exe = Path(os.environ.get("MCDCM_CLI", target_dir() / "release" / "mcdcm"))
    if not exe.is_file():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "mcdcm-cli"], cwd=REPO, check=True)
    return exe


@pytest.fixture(scope="session")
def cli_plan(tmp_path_factory):
    """The plan file `mcdcm plan scenarios/NAME.yaml --json` writes (cached per scenario); a
    NAME with a slash is a path relative to the repository (a script, say)."""
    cache = {}

    def get(name: str) -> dict:
        if name not in cache:
            out = tmp_path_factory.mktemp("plans") / "plan.json"
            source = REPO / name if "/" in name else REPO / "scenarios" / f"{name}.yaml"
            subprocess.run(
                [str(cli_binary()), "plan", str(source), "--json", str(out)],
                cwd=REPO, check=True, capture_output=True,
            )
            cache[name] = json.loads(out.read_text())
        return cache[name]

    return get


@pytest.fixture
def make_slave(unzipped, model):
    """make_slave(name='a', logging=True, unzip=None) -> fmuhelp.Slave; freed after the test."""
    import fmuhelp

    made = []

    def make(name="inst", logging=True, unzip=None, **kw):
        s = fmuhelp.Slave(unzip or unzipped, model, name, logging, **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.free()
