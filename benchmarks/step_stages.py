"""Per-step profile of the coupled model (issue 13, "stepping at 20 us per step or less"):
the full coupled step and each of its stages, as ratios to a baseline timed in the same
process.

Run:  python benchmarks/step_stages.py [--rounds 7] [--calls 2000] [--json] [--one-thread]

On the default scenario (300 km/h, dt 1e-5 s, order-20 polygon, per-roller bearings,
8-slab moving window), from the static equilibrium advanced by a few hundred steps so
that every force is non-trivial.  Each stage is timed over ``calls`` calls inside one
compiled loop (no Python dispatch per call) and the best of ``rounds`` is kept (other
processes on a shared machine only ever add time).  The baseline is one Zhai predictor
update of the whole state vector (memory-bound, the same work in every revision).  The
track stages are the parts of ``track_accelerations`` in its order; they run on the
state the step leaves, so their sum matches ``track_accelerations`` within the noise.
BLAS and numba are put on one thread before numpy is imported.  "full step, two threads"
is the same step split over two cores (``simulation.kernel.advance_pair``, by rail; where
its time goes per thread: ``two_threads.py --phases``), with the track's modal forces and
the rest of an evaluation timed apart; it needs both cores free (another busy process
makes it slower than one thread: the spin barriers wait for a descheduled partner).
"""

from __future__ import annotations

import argparse
import json
import os
import time

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

# axlebox first: it points numba's cache at the directory of the current kernel sources
# (axlebox._numba_cache) before numba loads.  Imported after numba, the compiled loops
# below are cached beside this file, keyed on this file alone, and a later run would
# reuse them with the kernels they were compiled against, however those have changed.
import axlebox  # noqa: E402, F401
import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from axlebox.scenario import scenario_from_dict  # noqa: E402
from axlebox.simulation import assemble  # noqa: E402
from axlebox.simulation import kernel as ck  # noqa: E402
from axlebox.simulation.run import allocate_outputs, initial_state  # noqa: E402
from axlebox.simulation.threads import advance_two_threads  # noqa: E402
from axlebox.solver.zhai import zhai_predict  # noqa: E402
from axlebox.track import kernel as tk  # noqa: E402
from axlebox.vehicle import kernel as vk  # noqa: E402

SCENARIO = {"run": {"speed": 300 / 3.6, "duration": 0.1, "dt": 1e-5},
            "wheels": [{"wheelset": 1, "harmonics": [{"order": 20, "amplitude": 1e-5}]}]}
WARM_STEPS = 300
NEVER = 1 << 40  # output stride that records nothing


@njit(cache=True)
def _full_step(m, w, X, V, A, A_prev, clock, out, out_index, n):
    return ck.advance(m, w, X, V, A, A_prev, clock, 1e-5, 0.5, 0.5, n, NEVER, 0.0, out,
                      out_index)


def _pair_step(m, w, X, V, A, A_prev, clock, out, out_index, n):
    """The full step on two threads (advance_pair, one call of n steps)."""
    args = (m, w, X, V, A, A_prev, clock, 1e-5, 0.5, 0.5, n, NEVER, 0.0, out, out_index)
    return advance_two_threads(args)


@njit(cache=True)
def _track_half(m, w, X, V, A, n):
    """The track's modal forces of both rails and the slabs (split by rail over the two
    threads of the two-thread step; its phases: ``two_threads.py --phases``)."""
    nv = m.n_vehicle
    for _ in range(n):
        tk.track_forces(m.track, w.track_ws, X[nv:], V[nv:], A[nv:])


@njit(cache=True)
def _vehicle_half(m, w, X, V, n):
    """The rest of a force evaluation apart from the track's forces: vehicle and bearing
    forces, the basis and the rails under the wheels, the contacts."""
    nv = m.n_vehicle
    for _ in range(n):
        ck.vehicle_and_bearing_forces(m, w, X, V, 0.3)
        tk.wheelset_basis(m.track, w.wheel_x, w.basis_sin, w.basis_cos)
        tk.rail_at_wheelsets(m.track, X[nv:], V[nv:], w.basis_sin, w.basis_cos, w.rail_kin)
        ck._wheel_contacts(m, w, X[:nv], V[:nv], 0.3, w.vehicle_force)


@njit(cache=True)
def _baseline(X, V, A, A_prev, n):
    for _ in range(n):
        zhai_predict(X, V, A, A_prev, 1e-12, False)


@njit(cache=True)
def _vehicle(m, w, X, V, n):
    for _ in range(n):
        vk.vehicle_forces(m.vehicle, X[:m.n_vehicle], V[:m.n_vehicle], m.spin_speed,
                          w.vehicle_force)


@njit(cache=True)
def _bearings(m, w, X, V, n):
    nv = m.n_vehicle
    for _ in range(n):
        vk.add_bearing_forces(m.vehicle, X[:nv], V[:nv], 0.3, m.bearing, m.cage_offsets,
                              w.q_outer, w.rel_disp, w.rel_vel, w.journal_force,
                              w.vehicle_force)


@njit(cache=True)
def _contacts(m, w, X, V, n):
    nv = m.n_vehicle
    for _ in range(n):
        ck._wheel_contacts(m, w, X[:nv], V[:nv], 0.3, w.vehicle_force)


@njit(cache=True)
def _wheel_basis(m, w, n):
    """The basis as the step computes it: one row per wheelset (paired layout)."""
    for _ in range(n):
        tk.wheelset_basis(m.track, w.wheel_x, w.basis_sin, w.basis_cos)


@njit(cache=True)
def _rail_at_wheels(m, w, X, V, n):
    nv = m.n_vehicle
    for _ in range(n):
        tk.rail_at_wheelsets(m.track, X[nv:], V[nv:], w.basis_sin, w.basis_cos, w.rail_kin)


@njit(cache=True)
def _track_accelerations(m, w, X, V, A, n):
    nv = m.n_vehicle
    for _ in range(n):
        tk.wheelset_track_accelerations(m.track, w.track_ws, X[nv:], V[nv:], w.basis_sin,
                                        w.wheel_loads, A[nv:])


@njit(cache=True)
def _track_stage(m, w, X, V, A, stage, n):
    """One stage of ``track_accelerations`` (the kernel's private passes, in its order)."""
    nv = m.n_vehicle
    tr, ws, q, qd, gen = m.track, w.track_ws, X[nv:], V[nv:], A[nv:]
    for _ in range(n):
        if stage == 0:
            tk._internal_forces(tr, q, qd, gen)
        elif stage == 1:
            tk._rail_pad_terms_dst(tr, q, qd, ws)
        elif stage == 2:
            tk._pad_forces(tr, q, qd, ws)
        elif stage == 3:
            tk._absorber_forces(tr, q, qd, ws)
        elif stage == 4:
            tk._add_pad_forces_dst(tr, ws, gen)
        elif stage == 5:
            tk.add_slab_pad_forces(tr, ws, gen)
        elif stage == 6:  # the wheelset loads and the 1/m scaling, one pass per field
            for r in range(2):
                o, op, ov, ot, oe = tk.rail_fields(tr, r)
                tk._loads_and_scale(gen, tr.inv_mass, o, tr.n_w, w.basis_sin,
                                    w.wheel_loads, r, tk.F_Z)
                tk._scale_by_inverse_mass(tr, gen, op, ov)
                tk._loads_and_scale(gen, tr.inv_mass, ov, tr.n_v, w.basis_sin,
                                    w.wheel_loads, r, tk.F_Y)
                tk._loads_and_scale(gen, tr.inv_mass, ot, tr.n_t, w.basis_sin,
                                    w.wheel_loads, r, tk.M_X)
            tk._scale_by_inverse_mass(tr, gen, tr.off_slab, gen.shape[0])


TRACK_STAGES = ("internal forces", "fold + DST (rail pad terms)", "pad forces",
                "absorbing ends", "DST + unfold", "slab pad forces", "wheel loads + 1/m")


@njit(cache=True)
def _vehicle_accelerations(m, w, A, n):
    for _ in range(n):
        vk.accelerations(m.vehicle, w.vehicle_force, A[:m.n_vehicle])


def _best_us(func, args, calls, rounds):
    func(*args, 2)  # compile / warm
    best = np.inf
    for _ in range(rounds):
        t = time.perf_counter()
        func(*args, calls)
        best = min(best, time.perf_counter() - t)
    return best / calls * 1e6


def measure(calls: int = 2000, rounds: int = 7, pairs: bool = True) -> dict:
    model = assemble(scenario_from_dict(SCENARIO))
    m = model.arrays
    state, w, _ = initial_state(model)
    out = allocate_outputs(model, 1)
    idx = np.zeros(1, np.int64)
    X, V, A, A_prev, clock = (state.X, state.V, state.A, state.A_prev, state.clock)
    _full_step(m, w, X, V, A, A_prev, clock, out, idx, WARM_STEPS)
    # the step runs on its own copies (it moves the state); the stages on the warm state
    Xs, Vs, As, Aps, cs = X.copy(), V.copy(), A.copy(), A_prev.copy(), clock.copy()
    res = {"baseline": _best_us(_baseline, (X.copy(), V.copy(), A.copy(), A_prev.copy()),
                                calls, rounds)}
    res["full step"] = _best_us(_full_step, (m, w, Xs, Vs, As, Aps, cs, out, idx), calls,
                                rounds)
    if pairs:
        res["full step, two threads"] = _best_us(_pair_step, (m, w, Xs, Vs, As, Aps, cs, out,
                                                             idx), calls, rounds)
        res["  track modal forces"] = _best_us(_track_half, (m, w, X, V, A.copy()),
                                                   calls, rounds)
        res["  the rest: vehicle side"] = _best_us(_vehicle_half, (m, w, X, V), calls,
                                                   rounds)
    res["vehicle forces"] = _best_us(_vehicle, (m, w, X, V), calls, rounds)
    res["bearings (8)"] = _best_us(_bearings, (m, w, X, V), calls, rounds)
    res["wheel basis"] = _best_us(_wheel_basis, (m, w), calls, rounds)
    res["rail at wheels"] = _best_us(_rail_at_wheels, (m, w, X, V), calls, rounds)
    res["contacts (8)"] = _best_us(_contacts, (m, w, X, V), calls, rounds)
    A_work = A.copy()
    res["track accelerations"] = _best_us(_track_accelerations, (m, w, X, V, A_work), calls,
                                          rounds)
    for s, name in enumerate(TRACK_STAGES):
        res["  " + name] = _best_us(_track_stage, (m, w, X, V, A_work, s), calls, rounds)
    res["vehicle accelerations"] = _best_us(_vehicle_accelerations, (m, w, A.copy()), calls,
                                            rounds)
    return res


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--json", action="store_true", help="also print the numbers as JSON")
    parser.add_argument("--one-thread", action="store_true",
                        help="leave out the two-thread step (it needs two free cores)")
    args = parser.parse_args(argv)
    res = measure(args.calls, args.rounds, not args.one_thread)
    base = res["baseline"]
    print(f"{'stage':32s} {'us':>8s} {'x baseline':>11s}")
    for name, us in res.items():
        print(f"{name:32s} {us:8.2f} {us / base:11.2f}")
    if args.json:
        print(json.dumps(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
