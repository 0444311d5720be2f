"""The coupled step on one thread and on two (issue 13, "stepping at 20 us per step or
less"): per-step time of the default model's run, chunks of steps alternating between
``simulation.kernel.advance`` and the two-thread ``advance_pair`` on one continuing
run, with the outputs recorded as the default scenario records them (every 10th step).

Run:  python benchmarks/two_threads.py [--rounds 40] [--steps 5000] [--phases] [--json]

``--phases`` also reports where each thread's time goes in the two-thread step (cycle
counters in ``advance_pair``'s phases, ``simulation.kernel.PHASES``).

A shared machine's other work takes cores away from the spinning pair far more than from
one thread, so both ways are timed alternately in the same process, with the baseline
(one Zhai predictor update of the whole state, memory-bound) timed between them, and
each chunk is marked by whether other processes used the machine meanwhile (their CPU
time from /proc/stat minus this process's, over the chunk: under 10 % of one core is
"free").  Best and median are reported over all chunks and over the free ones.  The two ways' states are compared at the end: they must agree to
the last bit (each chunk continues the same run, so a difference would show).
"""

from __future__ import annotations

import argparse
import json
import os
import time

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import axlebox  # noqa: E402, F401  (first: numba's cache directory, see step_stages.py)
import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from axlebox.scenario import scenario_from_dict  # noqa: E402
from axlebox.simulation import assemble  # noqa: E402
from axlebox.simulation import kernel as ck  # noqa: E402
from axlebox.simulation.run import allocate_outputs, initial_state  # noqa: E402
from axlebox.simulation.threads import advance_two_threads  # noqa: E402
from axlebox.solver import sync  # noqa: E402
from axlebox.solver.zhai import zhai_predict  # noqa: E402

SCENARIO = {"run": {"speed": 300 / 3.6, "duration": 0.5, "dt": 1e-5},
            "wheels": [{"wheelset": 1, "harmonics": [{"order": 20, "amplitude": 1e-5}]}]}
STRIDE = 10  # the default output rate, 10 kHz at dt 1e-5 s


def busy_seconds() -> tuple[float, float]:
    """(CPU seconds of the whole machine, of this process) so far (/proc; Linux)."""
    tick = os.sysconf("SC_CLK_TCK")
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    machine = sum(fields) - fields[3] - fields[4]  # all but idle and iowait
    with open("/proc/self/stat") as f:
        own = f.read().rsplit(")", 1)[1].split()
    return machine / tick, (int(own[11]) + int(own[12])) / tick  # utime + stime


@njit(cache=True)
def _baseline(X, V, A, A_prev, n):
    for _ in range(n):
        zhai_predict(X, V, A, A_prev, 1e-12, False)


def measure(rounds: int = 40, steps: int = 1000, phases: bool = False) -> dict:
    model = assemble(scenario_from_dict(SCENARIO))
    runs = []
    for _ in range(2):  # the same run twice: one advanced one way, one the other
        state, w, _ = initial_state(model)
        out = allocate_outputs(model, steps // STRIDE + 1)
        runs.append((state, w, out, np.zeros(1, np.int64)))

    def chunk(way, k):
        state, w, out, index = runs[k]
        index[0] = 0
        args = (model.arrays, w, state.X, state.V, state.A, state.A_prev, state.clock,
                1e-5, 0.5, 0.5, steps, STRIDE, 0.0, out, index)
        machine0, own0 = busy_seconds()
        start = time.perf_counter()
        if way == 1:
            status = ck.advance(*args)
        else:
            status = advance_two_threads(args, phase_cycles=cycles if phases else None)
        wall = time.perf_counter() - start
        assert status == ck.STATUS_OK, status
        machine1, own1 = busy_seconds()
        others = (machine1 - machine0) - (own1 - own0)
        return wall / steps * 1e6, others / wall < 0.1

    cycles = np.zeros((2, ck.N_PHASES), np.int64)  # two-thread chunks after the first
    base = [runs[0][0].X.copy(), runs[0][0].V.copy(), runs[0][0].A.copy(),
            runs[0][0].A_prev.copy()]
    _baseline(*base, 2)
    times = {"one thread": [], "two threads": [], "baseline": []}
    free = {"one thread": [], "two threads": []}
    # run 0 goes one thread, two, one, ...; run 1 the other way round: after an even
    # number of rounds both have had the same steps, each chunk once on each way
    for r in range(rounds):
        for k in (0, 1):
            way = 1 + (r + k) % 2
            name = "one thread" if way == 1 else "two threads"
            if r == 0 and way == 2:
                cycles_before = cycles.copy()
            us, was_free = chunk(way, k)
            if r == 0 and way == 2:
                cycles[:] = cycles_before  # the first chunk loads the code: not counted
            if r > 0:  # the first chunk of each way loads its compiled code
                times[name].append(us)
                if was_free:
                    free[name].append(us)
        start = time.perf_counter()
        _baseline(*base, 2000)
        times["baseline"].append((time.perf_counter() - start) / 2000 * 1e6)
    same = all(np.array_equal(getattr(runs[0][0], f), getattr(runs[1][0], f))
               for f in ("X", "V", "A", "A_prev", "clock"))
    res = {name: {"best": float(np.min(v)), "median": float(np.median(v))}
           for name, v in times.items()}
    for name, v in free.items():
        res[name]["free chunks"] = len(v)
        res[name]["free best"] = float(np.min(v)) if v else float("nan")
        res[name]["free median"] = float(np.median(v)) if v else float("nan")
    res["same to the last bit"] = same
    if phases:
        pair_steps = steps * len(times["two threads"])
        us = cycles / sync.cycles_per_second() / pair_steps * 1e6
        res["phases us per step"] = {name: [float(us[0, p]), float(us[1, p])]
                                     for p, name in enumerate(ck.PHASES)}
    res["steps"] = 2 * rounds * steps
    return res


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--phases", action="store_true",
                        help="also time each thread's phases of the two-thread step")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    if args.rounds % 2:
        parser.error("--rounds must be even (both runs then have had the same steps)")
    res = measure(args.rounds, args.steps, args.phases)
    base = res["baseline"]["best"]
    print(f"{'way':14s} {'best us':>8s} {'x base':>7s} {'median us':>10s} {'x base':>7s}")
    for name in ("baseline", "one thread", "two threads"):
        b, md = res[name]["best"], res[name]["median"]
        print(f"{name:14s} {b:8.2f} {b / base:7.2f} {md:10.2f} "
              f"{md / res['baseline']['median']:7.2f}")
    for name in ("one thread", "two threads"):
        r = res[name]
        print(f"{name}, free machine: {r['free chunks']} chunks, best {r['free best']:.2f} us "
              f"(x {r['free best'] / base:.2f}), median {r['free median']:.2f} us")
    print(f"two threads / one thread: best {res['two threads']['best'] / res['one thread']['best']:.2f}, "
          f"median {res['two threads']['median'] / res['one thread']['median']:.2f}; "
          f"states the same to the last bit: {res['same to the last bit']}")
    if args.phases:
        print(f"two-thread step by phase, us per step (all chunks but the first): "
              f"{'thread 0':>9s} {'thread 1':>9s}")
        for name, (t0, t1) in res["phases us per step"].items():
            print(f"  {name:48s} {t0:9.2f} {t1:9.2f}")
        sums = [sum(v[i] for v in res["phases us per step"].values()) for i in (0, 1)]
        print(f"  {'sum':48s} {sums[0]:9.2f} {sums[1]:9.2f}")
    if args.json:
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
