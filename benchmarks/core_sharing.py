"""How much a second thread gets from this machine's second core (issue 13, why the
two-thread step is not twice as fast): the same compiled loop timed alone and side by side
with a copy of itself on the other core, each thread on its own data (nothing shared, so
any slowdown is the machine's, not the program's).

Run:  python benchmarks/core_sharing.py [--rounds 12] [--ms 40] [--json]

Loops, each timed in chunks of about ``--ms`` milliseconds:

- ``track forces``: ``track.kernel.track_forces`` of the default model (the rails' internal
  forces, folds, DST products, pads, absorbers, slabs: the bulk of the two-thread step's
  thread 0), each thread on its own copy of the track arrays, workspace and state;
- ``FMA in L1``: a vectorized multiply-add over 2 x 16 kB (compute-bound);
- ``stream in L2``: the same over 2 x 320 kB (the track's working set is of this size).

For each loop and round: the time per call alone, then both threads started together; the
ratio side-by-side / alone is 1.0 on two full cores and up to 2.0 where both threads share
one core's execution units (two hyperthreads of one host core, or one core time-sliced).
Rounds during which other processes used the machine (from /proc/stat) are reported apart.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import threading
import time

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import axlebox  # noqa: E402, F401  (first: numba's cache directory, see step_stages.py)
import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from axlebox.scenario import scenario_from_dict  # noqa: E402
from axlebox.simulation import assemble  # noqa: E402
from axlebox.simulation.run import initial_state  # noqa: E402
from axlebox.track import kernel as tk  # noqa: E402
from two_threads import busy_seconds  # noqa: E402  (this directory, run as a script)

SCENARIO = {"run": {"speed": 300 / 3.6, "duration": 0.5, "dt": 1e-5},
            "wheels": [{"wheelset": 1, "harmonics": [{"order": 20, "amplitude": 1e-5}]}]}


@njit(cache=True, nogil=True)
def _track_forces_loop(tr, ws, q, qd, gen, n):
    for _ in range(n):
        tk.track_forces(tr, ws, q, qd, gen)


@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def _multiply_add_loop(a, b, n):
    for _ in range(n):
        for i in range(a.shape[0]):
            a[i] = a[i] * 0.999999 + b[i]


def _track_case(model):
    """One thread's own copy of what track_forces reads and writes."""
    state, _, _ = initial_state(model)
    nv = model.arrays.n_vehicle
    tr = model.arrays.track
    copy = type(tr)(*[np.array(f, copy=True) if isinstance(f, np.ndarray) else f for f in tr])
    ws = model.track.workspace()
    q, qd = state.X[nv:].copy(), state.V[nv:].copy()
    gen = np.zeros_like(q)
    return lambda n: _track_forces_loop(copy, ws, q, qd, gen, n)


def _array_case(size):
    a, b = np.ones(size), np.full(size, 1e-9)
    return lambda n: _multiply_add_loop(a, b, n)


def _per_call(run, n) -> float:
    start = time.perf_counter()
    run(n)
    return (time.perf_counter() - start) / n * 1e6


def _side_by_side(runs, n) -> list[float]:
    """Both runs started together, one per thread: each thread's time per call [us]."""
    gate = threading.Barrier(2)
    times = [0.0, 0.0]

    def go(k):
        gate.wait()
        times[k] = _per_call(runs[k], n)
    threads = [threading.Thread(target=go, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return times


def measure(rounds: int = 12, chunk_ms: float = 40.0) -> dict:
    model = assemble(scenario_from_dict(SCENARIO))
    cases = {"track forces": (_track_case(model), _track_case(model)),
             "FMA in L1": (_array_case(1024), _array_case(1024)),
             "stream in L2": (_array_case(20480), _array_case(20480))}
    results = {}
    for name, runs in cases.items():
        runs[0](3), runs[1](3)  # load the compiled code
        n = max(1, int(chunk_ms * 1e3 / _per_call(runs[0], 50)))
        alone, pair, free = [], [], []
        for _ in range(rounds):
            machine0, own0 = busy_seconds()
            start = time.perf_counter()
            t_alone = _per_call(runs[0], n)
            t_pair = max(_side_by_side(runs, n))
            wall = time.perf_counter() - start
            machine1, own1 = busy_seconds()
            alone.append(t_alone)
            pair.append(t_pair)
            free.append(((machine1 - machine0) - (own1 - own0)) / wall < 0.1)
        ratios = [p / a for p, a in zip(pair, alone)]
        free_ratios = [r for r, f in zip(ratios, free) if f]
        results[name] = {
            "alone us": statistics.median(alone), "side by side us": statistics.median(pair),
            "ratio median": statistics.median(ratios), "ratio min": min(ratios),
            "ratio max": max(ratios), "free rounds": len(free_ratios),
            "free ratio median": statistics.median(free_ratios) if free_ratios else None,
            "ratios": ratios}
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=12)
    parser.add_argument("--ms", type=float, default=40.0, help="length of a chunk [ms]")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    res = measure(args.rounds, args.ms)
    print(f"{'loop':14s} {'alone us':>9s} {'pair us':>8s}  side-by-side / alone: median "
          "(min-max), free rounds")
    for name, r in res.items():
        free = (f"{r['free ratio median']:.2f} over {r['free rounds']}"
                if r["free rounds"] else "none")
        print(f"{name:14s} {r['alone us']:9.2f} {r['side by side us']:8.2f}  "
              f"{r['ratio median']:.2f} ({r['ratio min']:.2f}-{r['ratio max']:.2f}), {free}")
    if args.json:
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
