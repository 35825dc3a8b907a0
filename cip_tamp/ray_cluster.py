"""Starting Ray for the commands that fan out (``sweep``, ``evaluate --ray``), with a one-line error.

Why a wrapper: for an unreachable ``--address`` ``ray.init`` either prints a ``ConnectionError``
traceback after its own retries or, for some addresses (a closed port on this machine), waits for
good. A plain TCP connection to the address, tried first with a timeout, says which in seconds.

Why a local Ray is told it is not a cluster: by default its services (GCS, raylet, workers, the
runtime-env agent) listen on every interface and it may start a dashboard, so anyone on the network
could reach a Ray that only this machine needs. Ray 2.61 turns ``ray.init(_node_ip_address="127.0.0.1")``
back into the network address; with ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0`` (its single-machine mode)
the node's address is 127.0.0.1 and every service binds to that. Only an explicit ``--address``
reaches another host.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from cip_tamp.errors import CipTampError

CONNECT_TIMEOUT_S = 5.0
SINGLE_MACHINE = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"  # "0": Ray's node address is 127.0.0.1


class RayUnavailable(CipTampError):
    """Ray could not be started or reached."""


def _unreachable(address: str) -> str | None:
    """Why a ``host:port`` (or ``ray://host:port``) address does not accept a connection; None if it does
    or if the address names no port (``auto``: Ray finds the cluster itself)."""
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return None
    try:
        with socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S):
            return None
    except OSError as err:
        return f"{type(err).__name__}: {err.strerror or err}"


@contextmanager
def _this_machine_only() -> Iterator[None]:
    """While a local Ray starts: its single-machine mode, in the environment its services inherit and
    in this process's copy (Ray reads the variable once, when imported); both restored afterwards."""
    from ray._private import ray_constants

    before = os.environ.get(SINGLE_MACHINE), ray_constants.ENABLE_RAY_CLUSTER
    os.environ[SINGLE_MACHINE], ray_constants.ENABLE_RAY_CLUSTER = "0", False
    try:
        yield
    finally:
        if before[0] is None:
            os.environ.pop(SINGLE_MACHINE, None)
        else:
            os.environ[SINGLE_MACHINE] = before[0]
        ray_constants.ENABLE_RAY_CLUSTER = before[1]


def start_ray(address: str | None = None, **options: Any) -> None:
    """``ray.init`` on a cluster at ``address``, or a local Ray when None: one that listens on 127.0.0.1
    only and starts no dashboard; raises :class:`RayUnavailable`."""
    hint = "check --address, or leave it out to run locally"
    if address and (reason := _unreachable(address)):
        raise RayUnavailable(f"cannot reach the Ray cluster at {address} ({reason}); {hint}")
    import ray  # imported here: importing Ray takes seconds and only these commands need it

    try:
        if address:
            ray.init(address=address, log_to_driver=False, **options)
        else:
            with _this_machine_only():
                ray.init(log_to_driver=False, **{"include_dashboard": False, **options})
    except (ConnectionError, RuntimeError, ValueError) as err:
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        reason = " ".join(str(err).split())
        raise RayUnavailable(f"cannot start {where} ({type(err).__name__}: {reason}); "
                             f"{hint if address else 'see the message above'}") from None
