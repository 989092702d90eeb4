"""Studies on a real Dask cluster give the same results as a serial run (to 1e-12):

- a ``distributed.LocalCluster`` with 2 worker processes (one cluster for the module);
- ``graspopt study --scheduler tcp://...`` against a cluster started as ``dask scheduler`` and
  ``dask worker`` subprocesses on 127.0.0.1.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from graspopt.cli import main
from graspopt.design.grid import n_points
from graspopt.design.runner import run_study
from graspopt.design.study import load_study
from tests.test_design_study import SMALL, assert_same_tables, write

distributed = pytest.importorskip("distributed")

SOCP = SMALL.replace('method = "paper"', 'method = "socp"').replace("cup_radius_mm = [4, 5]", "cup_radius_mm = 5")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def serial_small(tmp_path_factory):
    d = tmp_path_factory.mktemp("serial")
    st = load_study(write(d, SMALL))
    return st, run_study(st, d / "out", executor="serial", plots=False).table


def test_local_cluster_matches_serial(client, serial_small, tmp_path):
    st, ref = serial_small
    text = SMALL + "\n[run]\nchunk_size = 7\n"  # many small tasks, completed out of order
    st7 = load_study(write(tmp_path, text))
    r = run_study(st7, tmp_path / "dask", executor="dask", client=client, plots=False)
    assert r.complete and r.executor == "dask client"
    assert len({w for w in client.scheduler_info()["workers"]}) == 2
    assert_same_tables(r.table, ref, tol=1e-12)
    assert r.n_failed == n_points(st) // 2  # the failing points are recorded on the cluster too


def test_local_cluster_resume(client, serial_small, tmp_path):
    st, ref = serial_small
    first = run_study(st, tmp_path / "out", executor="dask", client=client, limit=30, plots=False)
    assert first.n_computed == 30
    rest = run_study(st, tmp_path / "out", executor="dask", client=client, plots=False)
    assert rest.n_skipped == 30 and rest.n_computed == n_points(st) - 30
    assert_same_tables(rest.table, ref, tol=1e-12)


def test_local_cluster_socp_fast_path_matches_serial(client, tmp_path):
    st = load_study(write(tmp_path, SOCP))
    a = run_study(st, tmp_path / "serial", executor="serial", plots=False).table
    b = run_study(st, tmp_path / "dask", executor="dask", client=client, plots=False).table
    assert (a.status == "ok").sum() > 0
    assert_same_tables(a, b, tol=1e-12)


def _start(cmd: list[str], log: Path) -> subprocess.Popen:
    fh = log.open("w")
    return subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT, start_new_session=True)


def _stop(p: subprocess.Popen) -> None:
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGTERM)
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_cli_scheduler_against_dask_scheduler_and_worker(serial_small, tmp_path, capsys):
    st, ref = serial_small
    dask = str(Path(sys.executable).with_name("dask"))
    sched_file = tmp_path / "scheduler.json"
    sched = _start(
        [
            dask,
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(sched_file),
        ],
        tmp_path / "scheduler.log",
    )
    worker = None
    try:
        t0 = time.monotonic()
        while not sched_file.exists() or not sched_file.read_text().strip():
            assert sched.poll() is None, (tmp_path / "scheduler.log").read_text()
            assert time.monotonic() - t0 < 30, "dask scheduler did not start"
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = _start(
            [dask, "worker", address, "--nworkers", "2", "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"],
            tmp_path / "worker.log",
        )
        with distributed.Client(address) as c:
            c.wait_for_workers(2, timeout=30)
        study_file = write(tmp_path, SMALL)
        code = main(["study", str(study_file), "--scheduler", address, "--out", str(tmp_path / "out"), "--json"])
        out = json.loads(capsys.readouterr().out)
        assert code == 0, out
        assert out["executor"] == f"dask {address}"
        assert out["n_points"] == n_points(st) and out["n_failed"] == n_points(st) // 2
        got = run_study(st, tmp_path / "out", executor="serial", plots=False)  # reads back, computes nothing
        assert got.n_computed == 0
        assert_same_tables(got.table, ref, tol=1e-12)
    finally:
        if worker is not None:
            _stop(worker)
        _stop(sched)


def test_cli_scheduler_unreachable_exits_1_like_an_unreachable_driver(tmp_path, capsys):
    study_file = write(tmp_path, SMALL)
    code = main(
        [
            "study",
            str(study_file),
            "--scheduler",
            "tcp://127.0.0.1:1",
            "--out",
            str(tmp_path / "o"),
            "--connect-timeout",
            "1",
        ]
    )
    assert code == 1  # an environment failure, as `graspopt run` with a dead driver (issue 13)
    assert "cannot connect" in capsys.readouterr().err
