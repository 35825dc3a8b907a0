"""Starting Ray for the commands that fan out (``sweep``, ``evaluate --ray``), with a one-line error.

Why a wrapper: for an unreachable ``--address`` ``ray.init`` either prints a ``ConnectionError``
traceback after its own retries or, for some addresses (a closed port on this machine), waits for
good. A plain TCP connection to the address, tried first with a timeout, says which in seconds.
"""

from __future__ import annotations

import socket
from typing import Any

from cip_tamp.errors import CipTampError

CONNECT_TIMEOUT_S = 5.0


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


def start_ray(address: str | None = None, **options: Any) -> None:
    """``ray.init`` on a cluster at ``address`` (or a local Ray when None), raising :class:`RayUnavailable`."""
    hint = "check --address, or leave it out to run locally"
    if address and (reason := _unreachable(address)):
        raise RayUnavailable(f"cannot reach the Ray cluster at {address} ({reason}); {hint}")
    import ray  # imported here: importing Ray takes seconds and only these commands need it

    try:
        ray.init(address=address, log_to_driver=False, **options)
    except (ConnectionError, RuntimeError, ValueError) as err:
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        reason = " ".join(str(err).split())
        raise RayUnavailable(f"cannot start {where} ({type(err).__name__}: {reason}); "
                             f"{hint if address else 'see the message above'}") from None
