"""The two-thread step (axlebox.simulation.threads, kernel.advance_pair): the same numbers
as one thread to the last bit, the same failures, and the "auto" choice."""

from __future__ import annotations

import numpy as np
import pytest

from axlebox.errors import InputError
from axlebox.scenario import scenario_from_dict
from axlebox.simulation import assemble, simulate
from axlebox.simulation import kernel as ck
from axlebox.simulation.run import allocate_outputs, initial_state
from axlebox.simulation.threads import (PROBE_STEPS, REPROBE_EVERY, Stepper,
                                       advance_two_threads, resolve_threads)

POLYGON = [{"wheelset": 1, "harmonics": [{"order": 20, "amplitude": 1e-5}]}]


def _scenario(**run):
    return scenario_from_dict({"run": {"speed": 300 / 3.6, "dt": 1e-5, **run},
                               "wheels": POLYGON})


def _assert_same(a, b):
    assert sorted(a.data_vars) == sorted(b.data_vars)
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


def test_two_threads_give_the_same_numbers_to_the_last_bit():
    # 0.1 s at 300 km/h on the fixed track (the moving window: the next test); outputs
    # every 10th step after a settle time, so recording and the output schedule run on
    # both paths
    scenario = _scenario(duration=0.1, settle_time=0.01)
    model = assemble(scenario)
    assert ck.pair_possible(model.arrays)
    one = simulate(scenario, model=model, threads=1)
    two = simulate(scenario, model=model, threads=2)
    assert one.attrs["stepping_threads"] == "1"
    assert two.attrs["stepping_threads"] == "2"
    _assert_same(one, two)
    assert one.time.size == two.time.size == 1001  # 0.1 s recorded after the settle time


def test_the_moving_window_shifts_alike_on_two_threads():
    # a 0.3 s run gets the moving window (shorter than the fixed track); its first shift
    # is due after 0.078 s.  10 000 steps from the equilibrium each way: the whole state
    # (vehicle, rails, slabs, previous accelerations, clock) equal bit for bit
    model = assemble(_scenario(duration=0.3))
    assert model.arrays.use_window
    states = []
    for threads in (1, 2):
        st, w, _ = initial_state(model)
        out = allocate_outputs(model, 0)
        args = (model.arrays, w, st.X, st.V, st.A, st.A_prev, st.clock, 1e-5, 0.5, 0.5,
                10_000, 1 << 40, 0.0, out, np.zeros(1, dtype=np.int64))
        status = ck.advance(*args) if threads == 1 else advance_two_threads(args)
        assert status == ck.STATUS_OK
        states.append(st)
    assert states[0].clock[ck.T_WINDOW_ORIGIN] == model.arrays.window.shift > 0.0
    for name in ("X", "V", "A", "A_prev", "clock"):
        assert np.array_equal(getattr(states[0], name), getattr(states[1], name)), name


def test_the_phase_counters_time_the_step_and_change_nothing():
    # kernel.PHASES: with the counters on, each thread's cycles per phase: both do work in
    # every phase of their own, and the state is the one of a run without counters, to
    # the last bit
    model = assemble(_scenario(duration=0.1))
    states, cycles = [], np.zeros((2, ck.N_PHASES), dtype=np.int64)
    for counted in (False, True):
        st, w, _ = initial_state(model)
        out = allocate_outputs(model, 31)
        args = (model.arrays, w, st.X, st.V, st.A, st.A_prev, st.clock, 1e-5, 0.5, 0.5,
                300, 10, 0.0, out, np.zeros(1, dtype=np.int64))
        status = advance_two_threads(args, phase_cycles=cycles if counted else None)
        assert status == ck.STATUS_OK
        states.append((st, out))
    for name in ("X", "V", "A", "A_prev", "clock"):
        assert np.array_equal(getattr(states[0][0], name), getattr(states[1][0], name)), name
    assert np.array_equal(states[0][1].q_outer, states[1][1].q_outer)  # rows written alike
    assert np.array_equal(states[0][1].rail_kin, states[1][1].rail_kin)
    assert (cycles >= 0).all()
    both = [0, 2, 3, 8, 9]  # predictor, kinematics, own rail's forces, loads, outputs
    assert (cycles[:, both] > 0).all()
    assert cycles[0, 5] > 0 and cycles[1, 4] > 0 and cycles[1, 6] > 0  # fasteners, vehicle,
    # contacts


def _advance_from(model, threads, spoil, n_steps=200, stride=10):
    """Status and clock after ``n_steps`` from the equilibrium with ``spoil(X)`` applied."""
    st, w, _ = initial_state(model)
    spoil(st.X)
    out = allocate_outputs(model, 0)
    args = (model.arrays, w, st.X, st.V, st.A, st.A_prev, st.clock, 1e-5, 0.5, 0.5,
            n_steps, stride, 1.0, out, np.zeros(1, dtype=np.int64))
    status = ck.advance(*args) if threads == 1 else advance_two_threads(args)
    return status, st.clock.copy()


@pytest.mark.parametrize("part", ["left rail (thread 0)", "right rail (thread 0)",
                                  "vehicle (thread 1)"])
def test_a_state_that_blows_up_stops_both_ways_at_the_same_step(part):
    model = assemble(_scenario(duration=0.01))
    nv, tr = model.arrays.n_vehicle, model.arrays.track
    index = {"left rail (thread 0)": nv + tr.off_rail[0] + 5,
             "right rail (thread 0)": nv + tr.off_rail[1] + 5, "vehicle (thread 1)": 0}[part]

    def spoil(X):
        X[index] = np.nan

    one = _advance_from(model, 1, spoil)
    two = _advance_from(model, 2, spoil)
    assert one[0] == two[0] == ck.STATUS_NOT_FINITE
    assert one[1][ck.T_STATUS_T] == two[1][ck.T_STATUS_T] == pytest.approx(1e-4)  # step 10


def test_a_wheel_off_its_contact_table_stops_both_ways_alike():
    model = assemble(_scenario(duration=0.01))
    data = model.arrays.vehicle
    lateral = data.body_dofs[data.wheelset_bodies[2], 1]  # wheelset 3's lateral DOF

    def spoil(X):
        X[lateral] = 0.05  # 50 mm: beyond the flange, outside the table

    one = _advance_from(model, 1, spoil)
    two = _advance_from(model, 2, spoil)
    assert one[0] == two[0] == ck.STATUS_OUT_OF_TABLE
    assert one[1][ck.T_STATUS_WHEEL] == two[1][ck.T_STATUS_WHEEL] > 0
    assert one[1][ck.T_STATUS_T] == two[1][ck.T_STATUS_T]


def test_a_partner_that_never_comes_is_reported_not_waited_for():
    scenario = _scenario(duration=0.001)
    model = assemble(scenario)
    st, w, _ = initial_state(model)
    out = allocate_outputs(model, 0)
    flags = np.zeros(16, dtype=np.int64)
    shared = np.zeros(ck.SHARED_SIZE, dtype=np.int64)
    shared[ck.SH_PATIENCE] = 1000
    status = ck.advance_pair(0, model.arrays, w, st.X, st.V, st.A, st.A_prev, st.clock,
                             1e-5, 0.5, 0.5, 10, 1 << 40, 0.0, out,
                             np.zeros(1, dtype=np.int64), flags, shared)
    assert status == ck.STATUS_PARTNER_LOST


class _FakeClock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_auto_measures_both_ways_and_keeps_the_faster():
    clock = _FakeClock()
    cost = {1: 40e-6, 2: 22e-6}  # seconds per step of each way
    ran = []  # (way, steps)

    def way(k):
        def advance(n):
            ran.append((k, n))
            clock.now += cost[k] * n
            return 0
        return advance

    stepper = Stepper("auto", way(1), way(2), clock)
    stepper.advance(2000)
    # one step each to load the compiled loops, a probe each, then the faster
    assert ran == [(1, 1), (2, 1), (1, PROBE_STEPS), (2, PROBE_STEPS),
                   (2, 2000 - 2 - 2 * PROBE_STEPS)]
    assert sum(n for _, n in ran) == 2000
    for _ in range(REPROBE_EVERY - 1):
        stepper.advance(2000)
    assert ran[-1] == (2, 2000)
    del ran[:]
    stepper.advance(2000)  # the slower way is re-measured at the start of a chunk
    assert ran == [(1, PROBE_STEPS), (2, 2000 - PROBE_STEPS)]
    assert stepper.used == "1 and 2"
    # the machine gets busy: the pair becomes 10x slower; one probe of it, and auto keeps
    # to one thread
    cost[2] = 220e-6
    del ran[:]
    for _ in range(REPROBE_EVERY):
        stepper.advance(2000)
    assert ran[-1][0] == 1
    # the chunk that found it out, and one probe since
    assert sum(n for k, n in ran if k == 2) == 2000 + PROBE_STEPS


def test_a_failing_way_stops_the_chunk():
    stepper = Stepper("auto", lambda n: 0, lambda n: 2)
    assert stepper.advance(2000) == 2


def test_fixed_choices_run_one_way_only():
    ran = []
    stepper = Stepper(1, lambda n: ran.append(1) or 0, lambda n: ran.append(2) or 0)
    for _ in range(5):
        stepper.advance(10)
    assert ran == [1] * 5 and stepper.used == "1"


def test_thread_option_values(monkeypatch):
    monkeypatch.delenv("AXLEBOX_THREADS", raising=False)
    monkeypatch.setattr("os.sched_getaffinity", lambda pid: {0, 1})  # two usable cores
    assert resolve_threads(1) == 1
    assert resolve_threads("2") == 2
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")  # a sweep's worker process
    assert resolve_threads(None) == 1  # the default there
    assert resolve_threads("auto") == "auto"  # asked for by name
    monkeypatch.setenv("AXLEBOX_THREADS", "auto")
    assert resolve_threads(None) == "auto"
    monkeypatch.setenv("AXLEBOX_THREADS", "3")
    with pytest.raises(InputError, match=r"AXLEBOX_THREADS = '3': allowed 1, 2 or auto"):
        resolve_threads(None)
    with pytest.raises(InputError, match="threads = 'many'"):
        resolve_threads("many")
    monkeypatch.setattr("os.sched_getaffinity", lambda pid: {0})  # one usable core
    monkeypatch.delenv("NUMBA_NUM_THREADS")
    assert resolve_threads("auto") == 1 and resolve_threads(2) == 2
