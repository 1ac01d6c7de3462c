"""Every executor gives the same sweep, byte for byte: serial in this process, local
processes, and a real dask.distributed LocalCluster of 2 worker processes."""

from __future__ import annotations

import json

import pytest

from evvt_mj.sweep.driver import run_sweep
from evvt_mj.sweep.executors import Dask, LocalProcesses, Serial, make_executor

SPEC = {
    "base": {"preset": "bench"},
    "run": {"controller": "occ-bench", "reference": "step", "duration": 0.3, "noise": 0.05},
    "axes": {"rpm": [1500, 6000], "motor.voltage_limit": [1.9, -1.0]},
    "monte_carlo": {"samples": 2, "seed": 5, "motor.resistance": {"rel": 0.05}},
}


def _records(folder):
    out = {}
    for line in (folder / "runs.jsonl").read_text().splitlines():
        r = json.loads(line)
        r.pop("seconds")
        out[r["run_id"]] = r
    return out


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    res = run_sweep(SPEC, out, executor=Serial(), figures=False)
    assert res.status == {"ok": 4, "invalid": 4}
    return out


@pytest.mark.slow
def test_local_processes_give_the_serial_results_bit_for_bit(serial, tmp_path):
    res = run_sweep(SPEC, tmp_path, executor=LocalProcesses(2), figures=False)
    assert res.ran == 8
    assert (tmp_path / "results.csv").read_bytes() == (serial / "results.csv").read_bytes()
    assert _records(tmp_path) == _records(serial)


@pytest.mark.slow
def test_a_dask_local_cluster_gives_the_serial_results_bit_for_bit(serial, tmp_path):
    pytest.importorskip("distributed")
    ex = Dask(local_workers=2)
    res = run_sweep(SPEC, tmp_path, executor=ex, figures=False)
    assert res.ran == 8 and ex.workers == 2  # two worker processes of one thread
    assert (tmp_path / "results.csv").read_bytes() == (serial / "results.csv").read_bytes()
    assert _records(tmp_path) == _records(serial)


def test_workers_pin_blas_to_one_thread(monkeypatch):
    import signal

    from threadpoolctl import threadpool_info, threadpool_limits

    from evvt_mj.sweep import blas
    from evvt_mj.sweep.executors import _init_worker

    for k in blas.BLAS_ENV:  # restored after the test
        monkeypatch.setenv(k, "4")
    monkeypatch.setattr(blas, "_pinned", [False])
    monkeypatch.setattr(signal, "signal", lambda *a: None)
    with threadpool_limits(limits=None):  # restores this process's limits on exit
        _init_worker()
        assert all(p["num_threads"] == 1 for p in threadpool_info())
    import os

    assert all(os.environ[k] == "1" for k in blas.BLAS_ENV)


def test_executor_choice_and_bad_values():
    assert isinstance(make_executor(1), Serial)
    assert make_executor(3).workers == 3
    with pytest.raises(ValueError, match="at most one"):
        make_executor(2, "tcp://x:1")
    with pytest.raises(ValueError, match="workers = 0"):
        LocalProcesses(0)
    with pytest.raises(ValueError, match="local_workers = 0"):
        Dask(local_workers=0)


PRELOADED_RUN = """
import sys
from evvt_mj.sweep.executors import WORKER_PRELOAD
for m in WORKER_PRELOAD:
    __import__(m)
before = set(sys.modules)
from evvt_mj.sweep.runs import run_one
for run in ({"duration": 0.05}, {"controller": "occ-bench", "reference": "step", "duration": 0.05}):
    rec = run_one({"run_id": "r", "preset": None, "params": {}, "scale": {}, "run": run})
    assert rec["status"] == "ok", rec
print(sorted(set(sys.modules) - before))
"""


def test_the_workers_forkserver_imports_every_module_of_a_run():
    """A local worker forked after WORKER_PRELOAD imports nothing more for a run on
    MuJoCo (the paper's and the bench's laws), so that no worker pays an import."""
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-c", PRELOADED_RUN], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split("\n")[-2] == "[]", r.stdout


@pytest.mark.skipif(
    "forkserver" not in __import__("multiprocessing").get_all_start_methods(),
    reason="no forkserver on this platform (the workers are spawned)",
)
def test_local_processes_start_their_forkserver_with_one_blas_thread(monkeypatch):
    import multiprocessing.forkserver as fs
    import os

    from evvt_mj.sweep.blas import BLAS_ENV
    from evvt_mj.sweep.executors import WORKER_PRELOAD

    seen = {}
    monkeypatch.setattr(fs, "set_forkserver_preload", lambda names: seen.update(preload=names))
    monkeypatch.setattr(
        fs, "ensure_running", lambda: seen.update(env={k: os.environ.get(k) for k in BLAS_ENV})
    )
    for k in BLAS_ENV:
        monkeypatch.delenv(k, raising=False)
    LocalProcesses(2).start()
    assert seen == {"preload": list(WORKER_PRELOAD), "env": BLAS_ENV}
    assert not any(k in os.environ for k in BLAS_ENV)  # the driver's own left alone
