"""``montecarlo --scheduler tcp://…`` on a cluster started with Dask's own command-line tools.

One ``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1 (the topology of several
hosts, on one): the samples must equal those of the local run, row for row.
"""

from __future__ import annotations

import csv
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from cubesat_res.cli import app

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow  # three Dask processes and a subprocess-free CLI run; CI runs it


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _scenario(folder: Path) -> Path:
    data = {
        "name": "mc-dask-cli",
        "satellite": str(ROOT / "configs" / "samsat-218d.yaml"),
        "orbit": {"altitude_km": 320.0},
        "environment": {"atmosphere": {"model": "ussa76"}, "orbital_decay": True},
        "initial_state": {"alpha_deg": 30.0, "rates_deg_s": {"x": 0.8, "y": 0.0, "z": 0.0}},
        "simulation": {"duration_s": 1500.0, "output_step_s": 5.0},
        "monte_carlo": {"samples": 8, "seed": 5, "alpha_limit_deg": 60.0},
        "dispersions": {
            "initial_state.rates_deg_s.x": {"uniform": [0.3, 1.2]},
            "initial_state.rates_deg_s.y": {"normal": {"mean": 0.0, "sd": 0.1}},
            "initial_state.alpha_deg": {"uniform": [5, 40]},
        },
    }
    path = folder / "mc-dask-cli.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def test_montecarlo_on_a_cluster_of_dask_cli_processes(tmp_path):
    distributed = pytest.importorskip("distributed")
    dask_cli = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    if dask_cli is None:
        pytest.skip("the dask command-line tool is not installed")
    path = _scenario(tmp_path)
    runner = CliRunner()
    ref = runner.invoke(app, ["mc", str(path), "-j", "1", "--out", str(tmp_path / "local"), "--no-plots", "-q"])
    assert ref.exit_code == 0, ref.stderr

    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    logs = [open(tmp_path / f"dask-{i}.log", "wb") for i in range(3)]
    procs = [
        subprocess.Popen(
            [dask_cli, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
            stdout=logs[0],
            stderr=subprocess.STDOUT,
            env=env,
        )
    ]
    try:
        for i in (1, 2):
            procs.append(
                subprocess.Popen(
                    [
                        dask_cli,
                        "worker",
                        address,
                        "--nthreads",
                        "1",
                        "--nworkers",
                        "1",
                        "--no-dashboard",
                        "--memory-limit",
                        "0",
                    ],
                    stdout=logs[i],
                    stderr=subprocess.STDOUT,
                    env=env,
                )
            )
        deadline = time.monotonic() + 120.0
        while True:  # the scheduler may take a moment to listen
            try:
                with distributed.Client(address, timeout="5s") as client:
                    client.wait_for_workers(2, timeout=max(1.0, deadline - time.monotonic()))
                break
            except (OSError, TimeoutError):
                if time.monotonic() > deadline or any(p.poll() is not None for p in procs):
                    pytest.fail("the Dask cluster did not come up: " + (tmp_path / "dask-0.log").read_text())
                time.sleep(1.0)
        r = runner.invoke(
            app, ["mc", str(path), "--scheduler", address, "--out", str(tmp_path / "cluster"), "--no-plots", "-q"]
        )
        assert r.exit_code == 0, r.stderr
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for fh in logs:
            fh.close()
    got, want = _rows(tmp_path / "cluster" / "samples.csv"), _rows(tmp_path / "local" / "samples.csv")
    assert len(got) == len(want) == 8
    for a, b in zip(got, want):  # every column but the wall time, as written (repr of the numbers)
        a.pop("wall_s")
        b.pop("wall_s")
        assert a == b


def test_montecarlo_on_a_local_multi_process_cluster_by_its_tcp_address(tmp_path, monkeypatch):
    """A ``LocalCluster`` of 2 worker processes started here, reached as any remote cluster is (``--scheduler
    tcp://…``, not ``local``), batches of 3 samples spread over both: samples.csv equal to the serial run's."""
    distributed = pytest.importorskip("distributed")
    import json
    import logging

    path = _scenario(tmp_path)
    runner = CliRunner()
    ref = runner.invoke(app, ["mc", str(path), "-j", "1", "--out", str(tmp_path / "serial"), "--no-plots", "-q"])
    assert ref.exit_code == 0, ref.stderr
    # the worker processes import cubesat_res from this checkout, as the test process does
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://")
        with distributed.Client(address) as client:
            client.wait_for_workers(2, timeout=60)  # both registered before the batches are placed
        r = runner.invoke(
            app,
            ["mc", str(path), "--scheduler", address, "--batch-size", "3"]
            + ["--out", str(tmp_path / "cluster"), "--no-plots", "-q"],
        )
        assert r.exit_code == 0, r.stderr
        with distributed.Client(address) as client:  # both workers ran batches (8 samples: 3 batches)
            executed = client.run(lambda dask_worker: dask_worker.state.executed_count)
        assert len(executed) == 2 and all(n >= 1 for n in executed.values()), executed
    summary = json.loads((tmp_path / "cluster" / "summary.json").read_text(encoding="utf-8"))
    assert summary["executor"] == "dask" and summary["scheduler"] == address
    got, want = _rows(tmp_path / "cluster" / "samples.csv"), _rows(tmp_path / "serial" / "samples.csv")
    assert len(got) == len(want) == 8
    for a, b in zip(got, want):  # every column but the wall time, as written (repr of the numbers)
        a.pop("wall_s")
        b.pop("wall_s")
        assert a == b
