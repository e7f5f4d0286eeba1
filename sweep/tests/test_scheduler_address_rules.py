"""`--scheduler` takes tls:// with certificates (options or Dask's configuration), or plain
tcp:// only on this host; everything else is an error naming the option and how to use TLS,
before anything connects or is written. No cluster needed."""

import dask
import pytest

from mcdcm_sweep.cli import main
from mcdcm_sweep.cluster import SchedulerError, exposed, is_loopback, security_for


@pytest.fixture
def pems(tmp_path):
    paths = {}
    for name in ("ca", "cert", "key"):
        paths[name] = tmp_path / f"{name}.pem"
        paths[name].write_text("-----BEGIN CERTIFICATE-----\n")  # read only when connecting
    return {k: str(v) for k, v in paths.items()}


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tcp://localhost:8786", "tcp://[::1]:8786",
                                     "127.0.0.1:8786", "tcp://127.0.1.1:8786"])
def test_plain_tcp_on_this_host_is_accepted(address):
    assert security_for(address) is None


@pytest.mark.parametrize("address", ["tcp://10.0.0.5:8786", "tcp://0.0.0.0:8786", "tcp://scheduler.lan:8786",
                                     "192.168.1.2:8786", "tcp://[2001:db8::1]:8786"])
def test_plain_tcp_beyond_this_host_is_refused_saying_how_to_use_tls(address):
    with pytest.raises(SchedulerError) as e:
        security_for(address)
    msg = str(e.value)
    assert f"--scheduler {address}" in msg and "tls://" in msg
    for option in ("--tls-ca-file", "--tls-cert", "--tls-key"):
        assert option in msg


def test_tls_needs_the_ca_and_a_client_certificate(pems):
    with dask.config.set({"distributed.comm.tls.ca-file": None, "distributed.comm.tls.client.cert": None}):
        with pytest.raises(SchedulerError, match="--tls-ca-file CA.pem --tls-cert"):
            security_for("tls://10.0.0.5:8786")
    with pytest.raises(SchedulerError, match="--tls-cert missing"):
        security_for("tls://10.0.0.5:8786", ca_file=pems["ca"])
    with pytest.raises(SchedulerError, match="--tls-ca-file missing"):
        security_for("tls://10.0.0.5:8786", cert=pems["cert"], key=pems["key"])
    with pytest.raises(SchedulerError, match="--tls-key .*nope.pem: not a file"):
        security_for("tls://10.0.0.5:8786", pems["ca"], pems["cert"], pems["ca"] + ".nope.pem")
    sec = security_for("tls://10.0.0.5:8786", pems["ca"], pems["cert"], pems["key"])
    assert sec.require_encryption
    assert (sec.tls_ca_file, sec.tls_client_cert, sec.tls_client_key) == (pems["ca"], pems["cert"], pems["key"])


def test_tls_from_dasks_configuration(pems):
    cfg = {
        "distributed.comm.tls.ca-file": pems["ca"],
        "distributed.comm.tls.client.cert": pems["cert"],
        "distributed.comm.tls.client.key": pems["key"],
    }
    with dask.config.set(cfg):
        sec = security_for("tls://10.0.0.5:8786")
    assert sec.require_encryption and sec.tls_ca_file == pems["ca"] and sec.tls_client_key == pems["key"]


def test_tls_options_with_plain_tcp_or_other_protocols_are_refused(pems):
    with pytest.raises(SchedulerError, match="TLS needs a tls:// address"):
        security_for("tcp://127.0.0.1:8786", pems["ca"], pems["cert"], pems["key"])
    with pytest.raises(SchedulerError, match="ucx:// protocol is not supported"):
        security_for("ucx://127.0.0.1:8786")


def test_exposed_addresses():
    assert not is_loopback("0.0.0.0") and is_loopback("::1") and is_loopback("LOCALHOST")
    addrs = ["tcp://127.0.0.1:1", "tcp://10.1.1.1:2", "tls://10.1.1.1:3", "tcp://[::1]:4", "tcp://[fe80::1]:5"]
    assert exposed(addrs) == ["tcp://10.1.1.1:2", "tcp://[fe80::1]:5"]


def test_cli_refuses_before_connecting_and_writes_nothing(tmp_path, capsys, pems):
    sweep = tmp_path / "s.yaml"
    sweep.write_text("scenario: scenarios/step_over.yaml\nstop_time_s: 0.1\n")
    fmu = tmp_path / "not-read.fmu"  # refused before the FMU is opened
    fmu.write_bytes(b"")
    out = tmp_path / "out"
    tls = ["--tls-ca-file", pems["ca"], "--tls-cert", pems["cert"], "--tls-key", pems["key"]]
    for args, expect in [
        (["--scheduler", "tcp://192.0.2.7:8786"], "plain tcp:// lets anyone who reaches the scheduler run code"),
        (["--scheduler", "tls://192.0.2.7:8786", "--tls-ca-file", pems["ca"]], "--tls-cert missing"),
        (tls, "--tls-ca-file, --tls-cert, --tls-key: only with --scheduler"),
        (["--scheduler", "tls://192.0.2.7:8786", *tls, "--connect-timeout", "0"], "--connect-timeout 0.0: expected > 0 s"),
    ]:
        assert main(["run", str(sweep), "--out", str(out), "--fmu", str(fmu), *args]) == 2, args
        err = capsys.readouterr().err
        assert err.startswith("mcdcm-sweep: error: ") and expect in err, (args, err)
        assert not out.exists()
