"""The same campaign on a Dask cluster: identical results, clear failures, retried chunks."""

from __future__ import annotations

import contextlib
import functools
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from reqtool.campaign.output import json_text
from reqtool.campaign.runner import campaign_plan, run_campaign
from tests.campaign.helpers import campaign_file, die_once

distributed = pytest.importorskip(
    "dask.distributed", reason="dask[distributed] is not installed (pip install 'reqtool[dask]')")


@pytest.fixture(scope="module")
def threads_cluster() -> Iterator[Any]:
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                       dashboard_address=":0")
    yield cluster
    cluster.close()


def test_results_equal_the_local_run(tmp_path: Path, threads_cluster: Any) -> None:
    plan = campaign_plan(campaign_file(tmp_path))
    local = json_text(run_campaign(plan, 150, 50), include_timing=False)
    remote = run_campaign(plan, 150, 30, scheduler=threads_cluster.scheduler_address)
    assert remote.where.startswith("dask ")
    assert json_text(remote, include_timing=False) == local


def test_wind_profiles_on_dask_equal_the_local_run(tmp_path: Path,
                                                   threads_cluster: Any) -> None:
    """Each run's drawn wind profile, and the per-profile statistics, are the same there."""
    dispersions = {"seed": 2, "wind": {"factor": {"std": 0.5}, "weights": [1, 2], "profiles": [
        {"table": [{"h": "0 m", "speed": "0 m/s"}, {"h": "5 km", "speed": "-16 m/s"},
                   {"h": "18 km", "speed": "0 m/s"}]}]}}
    plan = campaign_plan(campaign_file(tmp_path, dispersions))
    local = json_text(run_campaign(plan, 120, 50), include_timing=False)
    remote = run_campaign(plan, 120, 30, scheduler=threads_cluster.scheduler_address)
    assert '"wind_profiles"' in local
    assert json_text(remote, include_timing=False) == local


def test_cli_with_the_scheduler_from_the_environment(cli: Any, tmp_path: Path,
                                                     threads_cluster: Any,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    path = campaign_file(tmp_path)
    _, local, _ = cli("campaign", str(path), "--runs", "40", "--format", "json")
    monkeypatch.setenv("REQTOOL_SCHEDULER", threads_cluster.scheduler_address)
    status, remote, err = cli("campaign", str(path), "--runs", "40", "--format", "json",
                              "--chunk", "10")
    assert status == 0, err
    import json

    a, b = json.loads(local), json.loads(remote)
    for data in (a, b):
        data.pop("elapsed_s"), data.pop("executed_on")
    assert a == b


def test_unreachable_scheduler(cli: Any, tmp_path: Path) -> None:
    address = "tcp://127.0.0.1:9"  # loopback, nothing listens: refused
    begin = time.perf_counter()
    status, _, err = cli("campaign", str(campaign_file(tmp_path)), "--runs", "10",
                         "--scheduler", address)
    assert time.perf_counter() - begin < 10
    assert status == 2
    assert err.startswith(f"reqtool: cannot reach the Dask scheduler at {address}")
    assert len(err.strip().splitlines()) == 1


def test_a_server_that_is_not_a_scheduler_does_not_hang(cli: Any, tmp_path: Path) -> None:
    """A loopback listener that accepts connections and never answers (bounded: it only
    accepts, for at most the test's duration)."""
    listener = socket.socket()
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind(("127.0.0.1", 0))
    listener.listen(8)
    listener.settimeout(15)
    accepted: list[socket.socket] = []

    def accept() -> None:
        with contextlib.suppress(OSError):
            for _ in range(8):
                accepted.append(listener.accept()[0])

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    address = f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    try:
        begin = time.perf_counter()
        status, _, err = cli("campaign", str(campaign_file(tmp_path)), "--runs", "10",
                             "--scheduler", address)
        assert time.perf_counter() - begin < 10
    finally:
        listener.close()
        for connection in accepted:
            connection.close()
    assert status == 2
    assert "does not speak the Dask protocol" in err
    assert len(err.strip().splitlines()) == 1


def test_a_worker_that_dies_mid_campaign(tmp_path: Path) -> None:
    plan = campaign_plan(campaign_file(tmp_path))
    local = json_text(run_campaign(plan, 90, 30), include_timing=False)
    marker = tmp_path / "die-once"
    marker.write_text("x")
    from reqtool.campaign.dask_runner import run_on_dask

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster:
        result = run_on_dask(plan, 90, 30, cluster.scheduler_address,
                             chunk_function=functools.partial(die_once, str(marker)))
    assert not marker.exists(), "the worker should have died once"
    assert result.done == 90
    assert json_text(result, include_timing=False) == local
