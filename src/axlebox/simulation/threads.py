"""How many threads step a coupled run, and the two-thread step's driver.

A coupled step splits into two halves of about equal work that need only a barrier
between them (:func:`axlebox.simulation.kernel.advance_pair`): the track's modal forces
on one core, the vehicle, bearings and contacts on the other.  On two free cores that
nearly halves the time per step; the numbers are the same to the last bit as on one
thread.  On a machine whose cores are busy with other work, spinning threads lose their
core to the scheduler and the pair can be slower than one thread, so ``"auto"`` measures:
it times chunks of steps both ways at the start and now and then, and keeps the faster.

``threads``: 1, 2 or ``"auto"`` (the default; also the environment variable
``AXLEBOX_THREADS``).  ``"auto"`` is one thread where only one core is usable, and the
default is one thread under ``NUMBA_NUM_THREADS=1`` (the sweeps' worker processes, one
per core, set it; their cases also ask for one thread by name).
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable

import numpy as np

from axlebox.errors import InputError
from axlebox.simulation import kernel as ck
from axlebox.solver import sync

THREADS_ENV = "AXLEBOX_THREADS"
THREAD_CHOICES = ("1", "2", "auto")
#: chunks between two re-measurements of the slower way under "auto"
REPROBE_EVERY = 8
#: steps of one probe of a way under "auto" (~5-10 ms; on a machine with a core taken
#: by other work, the two-thread step can be 10x slower than one thread)
PROBE_STEPS = 250


def resolve_threads(threads: int | str | None = None) -> int | str:
    """1, 2 or "auto" from an option (None: $AXLEBOX_THREADS, else the default "auto").

    "auto" is 1 where fewer than two cores are usable; the default is also 1 in a
    process with NUMBA_NUM_THREADS=1 (a sweep's worker, one per core), where "auto" asked
    for by name stays "auto"."""
    named = os.environ.get(THREADS_ENV) if threads is None else threads
    value = "auto" if named is None else named
    text = str(value).strip().lower()
    if text not in THREAD_CHOICES:
        source = THREADS_ENV if threads is None else "threads"
        raise InputError(f"{source} = {value!r}: allowed 1, 2 or auto")
    if text == "auto":
        usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
            os.cpu_count() or 1)
        single = os.environ.get("NUMBA_NUM_THREADS", "").strip() == "1"
        if usable < 2 or (named is None and single):
            return 1
        return "auto"
    return int(text)


def advance_two_threads(args: tuple, patience: int = sync.PATIENCE,
                        phase_cycles: np.ndarray | None = None) -> int:
    """Run :func:`ck.advance_pair` with ``args`` (everything after ``me``, before the
    barrier arrays) on this thread (me = 0) and a partner thread (me = 1); returns the
    status once both are done.  ``phase_cycles`` (int64, shape (2, ck.N_PHASES)), if
    given, has each thread's cycle counts per phase of the step (ck.PHASES) added."""
    flags = sync.new_flags()
    timed = phase_cycles is not None
    shared = np.zeros(ck.SHARED_SIZE + (2 * ck.N_PHASES if timed else 0), dtype=np.int64)
    shared[ck.SH_PATIENCE] = patience
    partner = threading.Thread(target=ck.advance_pair, args=(1, *args, flags, shared),
                               name="axlebox-step-partner", daemon=True)
    partner.start()
    try:
        status = ck.advance_pair(0, *args, flags, shared)
    except BaseException:
        flags[0] = 1 << 62  # let the partner pass every barrier and finish
        raise
    finally:
        partner.join()
        if timed:
            phase_cycles += shared[ck.SHARED_SIZE:].reshape(2, ck.N_PHASES)
    return status


class Stepper:
    """Advances chunks on one thread or two as ``threads`` says.  Under "auto" it measures
    both ways on short probes of :data:`PROBE_STEPS` steps (after one step each that loads
    the compiled loop), runs each chunk the faster way, and re-measures the slower way
    every :data:`REPROBE_EVERY` chunks, so a machine whose other work takes a core away
    costs a probe, not a run.  ``one(n)`` and ``two(n)`` advance n steps."""

    def __init__(self, threads: int | str, one: Callable[[int], int],
                 two: Callable[[int], int], clock: Callable[[], float] = time.perf_counter):
        self.threads = threads
        self.ways = {1: one, 2: two}
        self.clock = clock
        self.loaded = {1: False, 2: False}
        self.seconds_per_step = {1: [], 2: []}  # timed runs (the loading steps excluded)
        self.chunks = 0

    def _faster(self) -> int:
        one, two = self.seconds_per_step[1], self.seconds_per_step[2]
        return 1 if one[-1] <= two[-1] else 2

    def _plan(self, remaining: int, first_of_chunk: bool) -> tuple[int, int, bool]:
        """(way, steps, timed) of the next run within a chunk."""
        if self.threads != "auto":
            return int(self.threads), remaining, True
        for way in (1, 2):
            if not self.loaded[way]:
                return way, 1, False
        for way in (1, 2):
            if not self.seconds_per_step[way]:
                return way, min(PROBE_STEPS, remaining), True
        faster = self._faster()
        if first_of_chunk and self.chunks % REPROBE_EVERY == 0:
            return 3 - faster, min(PROBE_STEPS, remaining), True
        return faster, remaining, True

    def advance(self, n_steps: int) -> int:
        remaining = n_steps
        while remaining > 0:
            way, steps, timed = self._plan(remaining, remaining == n_steps)
            start = self.clock()
            status = self.ways[way](steps)
            if timed:
                self.seconds_per_step[way].append((self.clock() - start) / steps)
            self.loaded[way] = True
            remaining -= steps
            if status != 0:
                break
        self.chunks += 1
        return status

    @property
    def used(self) -> str:
        """Which ways ran: "1", "2" or "1 and 2"."""
        return " and ".join(str(k) for k in (1, 2) if self.loaded[k])
