"""Which schedulers a sweep connects to, and how.

A Dask scheduler runs any client's pickled functions on its workers, and a worker runs those
the scheduler (or anyone reaching its port) sends it; plain ``tcp://`` authenticates nobody.
So ``--scheduler`` takes:

- ``tls://HOST:PORT`` with Dask's TLS security (mutual TLS: the client proves itself with a
  certificate signed by the cluster's CA and checks the scheduler's the same way), from
  ``--tls-ca-file``, ``--tls-cert``, ``--tls-key`` or, without those, from Dask's own
  configuration (``distributed.comm.tls.ca-file``, ``distributed.comm.tls.client.cert`` and
  ``.key``);
- ``tcp://HOST:PORT`` only for a scheduler on this host: HOST is ``localhost`` or a loopback
  address (127.0.0.0/8, ``::1``), and once connected the scheduler and every worker present
  must be bound to loopback addresses too (``dask scheduler`` and ``dask worker`` started
  without ``--host 127.0.0.1`` listen on every interface, and are refused).

Anything else is a :class:`SchedulerError` naming the option and the way to use TLS; a scheduler
that cannot be reached in time is a :class:`ConnectError`.
"""

from __future__ import annotations

import ipaddress
from pathlib import Path
from typing import Iterable, List, Optional

TLS_HOWTO = (
    "on a network, secure the cluster with TLS: start `dask scheduler` and each `dask worker` "
    "with --tls-ca-file CA.pem --tls-cert CERT.pem --tls-key KEY.pem, and run with "
    "--scheduler tls://HOST:PORT --tls-ca-file CA.pem --tls-cert CLIENT.pem --tls-key CLIENT.key "
    "(sweep/README.md, \"On a cluster\", shows how to make the certificates)"
)
CONFIG_KEYS = "distributed.comm.tls.ca-file and distributed.comm.tls.client.cert/.key"


class SchedulerError(ValueError):
    """A scheduler address or TLS option the sweep refuses (bad input)."""


class ConnectError(RuntimeError):
    """The scheduler could not be reached, or refused this client."""


def is_loopback(host: str) -> bool:
    """Whether `host` names this machine only: ``localhost`` or a loopback IP address."""
    h = host.strip("[]").lower()
    if h == "localhost":
        return True
    try:
        return ipaddress.ip_address(h).is_loopback
    except ValueError:
        return False


def _split(address: str):
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, loc = parse_address(address)
        host, port = parse_host_port(loc)
    except ValueError as e:
        raise SchedulerError(f"--scheduler {address}: not a Dask address ({e}); expected tls://HOST:PORT") from None
    return scheme, host, port


def _pem(option: str, path: Optional[str]) -> Optional[str]:
    if path is None:
        return None
    if not Path(path).is_file():
        raise SchedulerError(f"{option} {path}: not a file")
    return str(path)


def security_for(
    address: str,
    ca_file: Optional[str] = None,
    cert: Optional[str] = None,
    key: Optional[str] = None,
):
    """Checks `address` (``--scheduler``) with the TLS options and returns the
    :class:`distributed.security.Security` to connect with, or None for a plain tcp:// scheduler
    on this host. Raises :class:`SchedulerError` for anything refused."""
    scheme, host, _ = _split(address)
    given = [o for o, v in (("--tls-ca-file", ca_file), ("--tls-cert", cert), ("--tls-key", key)) if v is not None]
    if scheme == "tcp":
        if not is_loopback(host):
            raise SchedulerError(
                f"--scheduler {address}: plain tcp:// lets anyone who reaches the scheduler run code "
                f"on its workers, so it is accepted only for a scheduler on this host (localhost, "
                f"127.0.0.1, ::1); {TLS_HOWTO}"
            )
        if given:
            raise SchedulerError(
                f"{', '.join(given)} given with --scheduler {address}: TLS needs a tls:// address "
                f"(--scheduler tls://{host}:PORT, the scheduler started with the same options)"
            )
        return None
    if scheme != "tls":
        raise SchedulerError(
            f"--scheduler {address}: the {scheme}:// protocol is not supported; expected "
            f"tls://HOST:PORT, or tcp://127.0.0.1:PORT for a scheduler on this host"
        )
    from distributed.security import Security

    if given:
        if ca_file is None or cert is None:
            missing = [o for o, v in (("--tls-ca-file", ca_file), ("--tls-cert", cert)) if v is None]
            raise SchedulerError(
                f"--scheduler {address}: {' and '.join(missing)} missing: a tls:// scheduler needs "
                f"the cluster's CA (--tls-ca-file) and this client's certificate signed by it "
                f"(--tls-cert, with --tls-key unless the certificate file holds the key)"
            )
        return Security(
            tls_ca_file=_pem("--tls-ca-file", ca_file),
            tls_client_cert=_pem("--tls-cert", cert),
            tls_client_key=_pem("--tls-key", key),
            require_encryption=True,
        )
    sec = Security(require_encryption=True)  # Dask's configuration (distributed.comm.tls.*)
    if not (sec.tls_ca_file and sec.tls_client_cert):
        raise SchedulerError(
            f"--scheduler {address}: a tls:// scheduler needs the cluster's CA and a client "
            f"certificate: --tls-ca-file CA.pem --tls-cert CLIENT.pem --tls-key CLIENT.key, or "
            f"Dask's configuration {CONFIG_KEYS}"
        )
    return sec


def exposed(addresses: Iterable[str]) -> List[str]:
    """The plain tcp:// addresses among `addresses` (listen addresses) that reach beyond this
    host; one that does not parse counts as exposed."""
    from distributed.comm.addressing import parse_address, parse_host_port

    out = []
    for a in addresses:
        try:
            scheme, loc = parse_address(a)
            host = parse_host_port(loc)[0] if scheme == "tcp" else "localhost"
        except ValueError:
            host = ""
        if not is_loopback(host):
            out.append(a)
    return out


def connect(address: str, security=None, timeout: Optional[float] = None):
    """A :class:`distributed.Client` of the scheduler at `address` (checked by
    :func:`security_for`, whose Security `security` is). For tcp://, refuses a scheduler or
    worker that listens on a network address. Raises :class:`ConnectError` when the scheduler is
    not reached within `timeout` seconds (None: Dask's ``distributed.comm.timeouts.connect``) or
    refuses this client's certificate."""
    from distributed import Client

    kw = {} if timeout is None else {"timeout": timeout}
    if security is not None:
        kw["security"] = security
    try:
        client = Client(address, **kw)
    except (OSError, TimeoutError) as e:
        hint = (
            "do --tls-ca-file, --tls-cert and --tls-key belong to this cluster?"
            if address.startswith("tls://")
            else "is it running on this host?"
        )
        raise ConnectError(f"could not connect to the scheduler {address} ({hint}): {type(e).__name__}: {e}") from None
    if security is None:
        # Where the scheduler and the workers are bound (listen_address: 0.0.0.0 for every
        # interface, while the address they advertise may be 127.0.0.1). Defined here so that
        # it is pickled by value: the scheduler need not have mcdcm_sweep installed.
        def _bound(dask_scheduler=None, dask_worker=None):
            server = dask_scheduler if dask_scheduler is not None else dask_worker
            return [listener.listen_address for listener in server.listeners]

        try:
            bound = list(client.run_on_scheduler(_bound))
            for addresses in client.run(_bound).values():
                bound += addresses
        except Exception as e:
            client.close()
            raise ConnectError(f"could not ask the scheduler {address} where it listens: {type(e).__name__}: {e}") from None
        open_ = exposed(bound)
        if open_:
            client.close()
            raise SchedulerError(
                f"--scheduler {address}: this plain tcp:// cluster listens beyond this host "
                f"({', '.join(open_)}), where anyone reaching it can run code on its workers; "
                f"bind it to this host (`dask scheduler --host 127.0.0.1`, `dask worker "
                f"tcp://127.0.0.1:PORT --host 127.0.0.1`), or {TLS_HOWTO}"
            )
    return client
