"""A secured cluster: `dask scheduler` and `dask worker` started with the certificate files of
`distributed.security.Security.temporary()` (`--tls-ca-file`, `--tls-cert`, `--tls-key`, as
sweep/README.md shows), `mcdcm-sweep run --scheduler tls://…` with the same files runs a sweep
on it with the rows of the serial run, and a client without the cluster's certificate is
refused, quickly: plain tcp:// to the TLS port, and a client that trusts the cluster's CA but
shows a certificate the cluster did not sign (through Dask directly and through the CLI)."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mcdcm_sweep.compare import row_differences
from mcdcm_sweep.table import read_table

SWEEP = """\
scenario: scenarios/step_over.yaml
stop_time_s: 0.2
push:
  impulse_Ns: [5, 15]
  direction_deg: 0
  onset_s: 0.05
  duration_s: 0.1
"""


def security_temporary():
    try:
        from distributed.security import Security

        return Security.temporary()
    except ImportError as e:  # Security.temporary needs the cryptography package
        pytest.fail(f"{e} (tests/run's PY_PACKAGES)")


def write_pems(sec, folder: Path):
    """The CA, certificate and key of a Security.temporary() (PEM text in memory) as files."""
    folder.mkdir()
    files = {"ca": sec.tls_ca_file, "cert": sec.tls_client_cert, "key": sec.tls_client_key}
    for name, pem in files.items():
        assert pem.startswith("-----BEGIN"), name
        (folder / f"{name}.pem").write_text(pem)
    return {name: str(folder / f"{name}.pem") for name in files}


def tls_args(p):
    return ["--tls-ca-file", p["ca"], "--tls-cert", p["cert"], "--tls-key", p["key"]]


def dask_cli(*args, log, **kw):
    bindir = Path(sys.executable).parent
    return subprocess.Popen([str(bindir / "dask"), *args], stdout=subprocess.DEVNULL, stderr=open(log, "w"), **kw)


def sweep_cli(*args):
    return subprocess.run([sys.executable, "-m", "mcdcm_sweep", "run", *args], capture_output=True, text=True, timeout=600)


def test_sweep_on_a_tls_cluster_and_clients_without_its_certificate_are_refused(fmu, tmp_path):
    from distributed import Client
    from distributed.security import Security

    from mcdcm_sweep.cases import expand
    from mcdcm_sweep.runner import run_serial
    from mcdcm_sweep.sweepfile import load_sweep

    cluster = write_pems(security_temporary(), tmp_path / "cluster")
    stranger = write_pems(security_temporary(), tmp_path / "stranger")  # another CA's certificate
    sched_file = tmp_path / "scheduler.json"
    scheduler = dask_cli(
        "scheduler", "--protocol", "tls", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
        "--scheduler-file", str(sched_file), *tls_args(cluster), log=tmp_path / "scheduler.log",
    )
    worker = None
    try:
        deadline = time.time() + 60
        while not sched_file.is_file() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tls://127.0.0.1:"), address
        wtmp = tmp_path / "worker-tmp"
        wtmp.mkdir()
        worker = dask_cli(
            "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", *tls_args(cluster),
            log=tmp_path / "worker.log", env={**os.environ, "TMPDIR": str(wtmp)},
        )
        sec = Security(tls_ca_file=cluster["ca"], tls_client_cert=cluster["cert"],
                       tls_client_key=cluster["key"], require_encryption=True)
        with Client(address, security=sec, timeout=60) as c:
            c.wait_for_workers(1, timeout=60)

        # The sweep through the CLI with the certificate files.
        sweep = tmp_path / "tls.yaml"
        sweep.write_text(SWEEP)
        p = sweep_cli(str(sweep), "--out", str(tmp_path / "out"), "--scheduler", address, *tls_args(cluster),
                      "--fmu", fmu, "--connect-timeout", "30")
        assert p.returncode == 0, p.stderr
        rows, meta = read_table(tmp_path / "out")
        assert meta["complete"] and meta["workers"] == 1 and meta["scheduler"] == address
        serial = run_serial(expand(load_sweep(str(sweep))), fmu).rows
        assert len(rows) == len(serial) == 2
        for s, d in zip(serial, rows):
            assert not d["error"], d["error"]
            assert d["worker"].startswith("tls://127.0.0.1:"), d["worker"]
            assert row_differences(s, d) == [], s["case_id"]
        assert any(q.name.startswith("mcdcm-sweep-fmu-") for q in wtmp.iterdir())

        # Plain tcp:// to the TLS port: the scheduler drops the connection.
        t0 = time.monotonic()
        with pytest.raises(OSError):
            Client(address.replace("tls://", "tcp://"), timeout=5)
        # A client that trusts the cluster's CA, with a certificate the CA did not sign: the
        # scheduler's handshake refuses it (so it is the server that checks, not the client).
        with pytest.raises(OSError, match="(?i)ssl|tls"):
            Client(address, timeout=5, security=Security(
                tls_ca_file=cluster["ca"], tls_client_cert=stranger["cert"],
                tls_client_key=stranger["key"], require_encryption=True))
        assert time.monotonic() - t0 < 20
        assert "TLS handshake failed" in (tmp_path / "scheduler.log").read_text()
        # The same through the CLI: exit 1, an error saying so, nothing written.
        t0 = time.monotonic()
        p = sweep_cli(str(sweep), "--out", str(tmp_path / "refused"), "--scheduler", address,
                      "--tls-ca-file", cluster["ca"], "--tls-cert", stranger["cert"], "--tls-key", stranger["key"],
                      "--fmu", fmu, "--connect-timeout", "5")
        assert p.returncode == 1, p.stderr
        assert f"mcdcm-sweep: error: could not connect to the scheduler {address}" in p.stderr, p.stderr
        assert not (tmp_path / "refused").exists()
        # Without certificates the CLI refuses a tls:// address before connecting (bad input).
        p = sweep_cli(str(sweep), "--out", str(tmp_path / "refused"), "--scheduler", address, "--fmu", fmu)
        assert p.returncode == 2 and "--tls-ca-file CA.pem --tls-cert" in p.stderr, p.stderr
        assert not (tmp_path / "refused").exists()
        assert time.monotonic() - t0 < 60
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
                try:
                    proc.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    proc.kill()
