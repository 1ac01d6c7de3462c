"""Speed of a sweep on each executor: ``evvt sweep`` of one spec serially (``--workers
1``), on N local worker processes and on a dask LocalCluster of N workers, each as a
fresh command (imports, worker start-up and writing included, figures left out), then
the ratios to serial and whether the three results.csv are the same byte for byte.  Each
line also gives the CPU time the command's processes used: "cores busy" well below 1
(serial) or N (parallel) means other work took the cores, and the ratio is not this
code's.

Also prints the cost model of a sweep: time per physics step (from the serial runs'
own times) x steps per run x runs / workers, for 100,000 runs on this machine's N
workers and on a 64-worker cluster at the parallel efficiency measured here.

Usage: python scripts/benchmark_sweep.py [--spec SPEC | --small] [--workers N] [--no-dask]
[--rounds R] (default spec: examples/sweeps/calibration_map.toml, 162 runs; 2 interleaved
rounds, each mode's best compared: about 8 minutes on 2 cores).  ``--small``: the sweep
of :data:`SMALL_SPEC`, 8 one-second runs, where a worker's start-up (its imports) weighs
most: about half a minute.  Not a timed test: the numbers depend on what else the
machine runs.
"""

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: ``--small``: 8 one-second runs of `evvt simulate`'s default run (OCC (42) + feedforward,
#: the Sec. 4 transition, paper preset, MuJoCo) at 8 engine speeds.
SMALL_SPEC = """\
[run]
duration = 1.0
[axes]
rpm = [1000, 1500, 2000, 2500, 3000, 3500, 4000, 4500]
"""


def _cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _subreaper() -> bool:
    """Make this process the reaper of its orphaned descendants (Linux), so that the CPU
    time of the local workers' forkserver, which outlives the command for a moment, and
    of the workers it forked counts in RUSAGE_CHILDREN; False where that is not possible."""
    try:
        import ctypes

        return (
            ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0) == 0
        )  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        return False


def _reap(timeout_s=30.0):
    """Wait for this process's remaining children (orphans it adopted), at most ``timeout_s``."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            time.sleep(0.01)


def sweep(spec, out, *args):
    """(wall time [s], CPU time of the command and its processes [s]) of one `evvt sweep`
    (exit 0, or 1 when runs failed)."""
    t0, c0 = time.perf_counter(), _cpu()
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "evvt_mj.cli",
            "sweep",
            str(spec),
            "--out",
            str(out),
            "--no-figures",
            "--quiet",
            *args,
        ],
        capture_output=True,
        text=True,
    )
    dt = time.perf_counter() - t0
    _reap()
    cpu = _cpu() - c0
    if r.returncode not in (0, 1):
        raise SystemExit(f"evvt sweep {' '.join(args)} failed ({r.returncode}): {r.stderr.strip()}")
    return dt, cpu


def steps_per_run(spec, out):
    """(physics steps, seconds) of each ok run of a finished sweep."""
    from evvt_mj.params.groups import SolverParams
    from evvt_mj.sweep.spec import load_spec

    s = load_spec(spec)
    by_id = {r.run_id: r for r in s.runs()}
    dt = SolverParams().timestep
    out_ = []
    for line in (Path(out) / "runs.jsonl").read_text().splitlines():
        rec = json.loads(line)
        if rec["status"] != "ok":
            continue
        run = by_id[rec["run_id"]].resolved
        p = run["params"]
        dur = run["run"].get("duration")
        if dur is None:  # the references' default: 1 + 4 cycles
            rpm = run["run"].get("rpm", p.get("engine.rpm", 1500.0))
            dur = 5 * 720.0 / (6.0 * rpm)
        out_.append((round(dur / dt), rec["seconds"]))
    return out_


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    which = ap.add_mutually_exclusive_group()
    which.add_argument("--spec", default=str(ROOT / "examples" / "sweeps" / "calibration_map.toml"))
    which.add_argument(
        "--small", action="store_true", help="the sweep of SMALL_SPEC: 8 one-second runs"
    )
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-dask", action="store_true", help="skip the dask LocalCluster")
    ap.add_argument(
        "--rounds",
        type=int,
        default=2,
        help="interleaved rounds of every mode; each mode's best is compared",
    )
    a = ap.parse_args(argv)
    if not _subreaper():
        print("(the CPU times leave out the local workers: their forkserver is not reaped here)")
    from evvt_mj.sweep.spec import load_spec

    tmp = Path(tempfile.mkdtemp(prefix="evvt-bench-sweep-"))
    try:
        if a.small:
            a.spec = tmp / "small.toml"
            a.spec.write_text(SMALL_SPEC)
        n = len(load_spec(a.spec))
        print(f"spec {a.spec}: {n} runs; load average {os.getloadavg()[0]:.2f} at the start")
        modes = [
            ("serial", ["--workers", "1"]),
            (f"{a.workers} local processes", ["--workers", str(a.workers)]),
        ]
        if not a.no_dask:
            modes.append((f"dask LocalCluster of {a.workers}", ["--dask-local", str(a.workers)]))
        times, same = {}, True
        for k in range(a.rounds):  # interleaved: drift hits every mode alike
            for name, args in modes:
                out = tmp / f"{name.replace(' ', '_')}_{k}"
                t, cpu = sweep(a.spec, out, *args)
                times[name] = min(times.get(name, t), t)
                per_run = sorted(
                    json.loads(x)["seconds"] for x in (out / "runs.jsonl").read_text().splitlines()
                )
                print(
                    f"round {k + 1} {name:26s}: {t:7.1f} s  ({n / t:.2f} runs/s; CPU {cpu:.0f} s = "
                    f"{cpu / t:.2f} cores busy; a run's median {per_run[len(per_run) // 2]:.3f} s; "
                    f"load average {os.getloadavg()[0]:.2f} at its end)"
                )
                same &= (out / "results.csv").read_bytes() == (
                    tmp / "serial_0" / "results.csv"
                ).read_bytes()
        t_serial = times["serial"]
        for name in list(times)[1:]:
            print(
                f"ratio {name:22s}: {t_serial / times[name]:.2f}x serial (best of {a.rounds} each)"
            )
        print(
            f"results.csv identical     : {'yes' if same else 'NO'} ({', '.join(times)}, "
            f"every round)"
        )
        runs = steps_per_run(a.spec, tmp / "serial_0")
        if runs:
            per_step = sorted(sec / st for st, sec in runs)  # the median: not the first
            us, mean_steps = (
                1e6 * per_step[len(per_step) // 2],
                sum(st for st, _ in runs) / len(runs),
            )
            print(
                f"cost model: {us:.2f} us per physics step (median of the serial runs' own "
                f"times, closed loop) x {mean_steps:.0f} steps per run x runs / workers"
            )
            names = list(times)
            for label, workers, name in (
                (f"this machine's {a.workers} local workers", a.workers, names[1]),
                ("a 64-worker dask cluster", 64, names[-1]),
            ):
                eff = t_serial / times[name] / a.workers
                t = us * 1e-6 * mean_steps * 100_000 / (workers * eff)
                print(
                    f"  100,000 such runs on {label}: {t / 3600:.2f} h (parallel efficiency "
                    f"{100 * eff:.0f} %, as measured for {name})"
                )
        return 0 if same else 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
