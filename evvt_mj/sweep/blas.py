# evvt_mj.sweep.blas: one BLAS/OpenMP thread per sweep worker.
"""BLAS and OpenMP thread pools pinned to one thread in every process that runs sweep
runs.

A closed-loop run is one thread of MuJoCo and small numpy arithmetic: a BLAS pool of
more threads only spins (OpenBLAS's idle workers busy-wait on the other cores), which
costs a process pool much of its speed-up (scripts/benchmark_speed.py times serial closed
loops with OpenBLAS's default threads and at one, scripts/benchmark_sweep.py a pool's
speed-up).  Two ways, both used:

* :data:`BLAS_ENV` in the environment of a worker before it loads numpy (the local
  process pool starts its workers with it, the dask ``LocalCluster`` passes it to its
  nannies), read by the libraries when they load;
* at run time (threadpoolctl), for a process whose numpy is already loaded: the serial
  path in the calling process for the sweep's duration (:func:`one_thread`), and for
  good in the workers (:func:`pin_blas_threads`; those of a dask cluster this package
  did not start have no :data:`BLAS_ENV` otherwise).
"""

from __future__ import annotations

import contextlib
import os

__all__ = ["BLAS_ENV", "blas_env", "pin_blas_threads", "one_thread"]

#: The environment variables of the usual BLAS and OpenMP runtimes, at one thread.
BLAS_ENV = {
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "BLIS_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
}

_pinned = [False]


@contextlib.contextmanager
def blas_env():
    """:data:`BLAS_ENV` in ``os.environ`` inside the block (the processes started in it
    inherit it), the previous values restored after."""
    old = {k: os.environ.get(k) for k in BLAS_ENV}
    os.environ.update(BLAS_ENV)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def pin_blas_threads() -> None:
    """Limit this process's BLAS and OpenMP pools to one thread, from now on (once per
    process; later calls do nothing).  Libraries not loaded yet read :data:`BLAS_ENV`."""
    if _pinned[0]:
        return
    os.environ.update(BLAS_ENV)
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)
    _pinned[0] = True


@contextlib.contextmanager
def one_thread():
    """One BLAS/OpenMP thread inside the block, in this process (threadpoolctl, and
    :data:`BLAS_ENV` for libraries that load inside it); the previous limits after."""
    from threadpoolctl import threadpool_limits

    with blas_env(), threadpool_limits(limits=1):
        yield
