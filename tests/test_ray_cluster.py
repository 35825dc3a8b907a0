"""A local Ray (``sweep``, ``evaluate --ray`` without ``--address``) is reachable from this machine only."""

from __future__ import annotations

import ipaddress

import pytest

from cip_tamp.ray_cluster import start_ray


def _ours() -> list:
    """This process and all it started (Ray's services, workers), as psutil processes."""
    import psutil  # Ray ships it (ray/thirdparty_files): importable once ray is imported

    me = psutil.Process()
    return [me, *me.children(recursive=True)]


def _listening(processes: list) -> set[tuple[str, str]]:
    """(process name, address) of every TCP socket the processes listen on."""
    import psutil

    out = set()
    for p in processes:
        try:
            out |= {(p.name(), c.laddr.ip) for c in p.net_connections("inet") if c.status == psutil.CONN_LISTEN}
        except psutil.NoSuchProcess:  # a worker that ended meanwhile
            continue
    return out


def _loopback(ip: str) -> bool:
    address = ipaddress.ip_address(ip)
    mapped = getattr(address, "ipv4_mapped", None)  # [::ffff:127.0.0.1]
    return (mapped or address).is_loopback


@pytest.mark.slow
def test_a_local_ray_listens_on_loopback_only_and_runs_no_dashboard():
    import ray

    start_ray(num_cpus=1)
    try:
        ray.get(ray.remote(lambda: 1).remote())  # a worker too
        processes = _ours()
        listening = _listening(processes)
        names = {name for name, _ in listening}
        assert {"gcs_server", "raylet"} <= names, f"Ray's services not found among {sorted(listening)}"
        assert all(_loopback(ip) for _, ip in listening), f"listening beyond this machine: {sorted(listening)}"
        assert {n["NodeManagerAddress"] for n in ray.nodes()} == {"127.0.0.1"}
        # Ray's dashboard process stays, minimal and headless: only its usage-stats module, no web UI
        heads = [p.cmdline() for p in processes if p.is_running() and "ray/dashboard/dashboard.py" in " ".join(p.cmdline())]
        assert all("--minimal" in c and "--disable-frontend" in c for c in heads), f"a dashboard runs: {heads}"
    finally:
        ray.shutdown()
