"""A two-thread barrier for compiled time loops that split one step over two cores.

A step of the coupled model takes 20-40 us, far less than an operating-system wait
(futex wake-up 5-50 us), so the two threads meet at spin barriers: each thread publishes
how many barriers it has reached in its own cache line of a shared int64 array
(:func:`new_flags`) and spins, with the CPU's ``pause`` hint, until the other has reached
as many.  After ``SPINS_BEFORE_YIELD`` spins it yields its core on every spin (a
partner descheduled by other work on the machine then gets the core back sooner), and
after ``patience`` yields (:data:`PATIENCE`: several seconds) it gives up, so a partner
that died can never hang the caller.

The counters are read with acquire and written with release ordering (LLVM atomics): what
one thread wrote before reaching a barrier is visible to the other after it passes.  A
barrier can also be one-way (:func:`publish` on one side, :func:`wait_for_partner` on the
other) where only one thread needs what the other wrote.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

#: int64 slots between the two threads' counters: one 64-byte cache line each
LINE = 8
#: spins with the pause hint before the waiting thread starts yielding its core
SPINS_BEFORE_YIELD = 20_000
#: yields (each about a microsecond, or a scheduler slice on a busy machine) before giving up
PATIENCE = 20_000_000


def new_flags() -> np.ndarray:
    """The shared barrier counters of one pair of threads, both at 0."""
    return np.zeros(2 * LINE, dtype=np.int64)


def _element_pointer(context, builder, array_type, array, index):
    ary = context.make_array(array_type)(context, builder, array)
    return cgutils.get_item_pointer(context, builder, array_type, ary, [index])


@intrinsic
def atomic_load_acquire(typingctx, array, index):
    """array[index] (int64), read with acquire ordering."""
    sig = types.int64(array, types.intp)

    def codegen(context, builder, sig, args):
        ptr = _element_pointer(context, builder, sig.args[0], args[0], args[1])
        return builder.load_atomic(ptr, ordering="acquire", align=8)
    return sig, codegen


@intrinsic
def atomic_store_release(typingctx, array, index, value):
    """array[index] = value (int64), written with release ordering."""
    sig = types.void(array, types.intp, types.int64)

    def codegen(context, builder, sig, args):
        ptr = _element_pointer(context, builder, sig.args[0], args[0], args[1])
        builder.store_atomic(args[2], ptr, ordering="release", align=8)
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def cpu_pause(typingctx):
    """The x86 spin-wait hint (``pause``): frees the core's pipeline while spinning."""
    sig = types.void()

    def codegen(context, builder, sig, args):
        fnty = ir.FunctionType(ir.VoidType(), [])
        builder.call(cgutils.get_or_insert_function(builder.module, fnty,
                                                    "llvm.x86.sse2.pause"), [])
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def cycle_counter(typingctx):
    """The CPU's time-stamp counter (``llvm.readcyclecounter``, x86 ``rdtsc``): a cheap
    clock for timing the phases of a compiled loop (see :func:`cycles_per_second`)."""
    sig = types.int64()

    def codegen(context, builder, sig, args):
        fnty = ir.FunctionType(ir.IntType(64), [])
        return builder.call(cgutils.get_or_insert_function(builder.module, fnty,
                                                           "llvm.readcyclecounter"), [])
    return sig, codegen


@njit(cache=True)
def _read_cycle_counter():
    return cycle_counter()


def cycles_per_second(seconds: float = 0.05) -> float:
    """Rate of :func:`cycle_counter` [1/s], measured against ``time.perf_counter``."""
    import time

    _read_cycle_counter()
    t0, c0 = time.perf_counter(), _read_cycle_counter()
    time.sleep(seconds)
    t1, c1 = time.perf_counter(), _read_cycle_counter()
    return (c1 - c0) / (t1 - t0)


@intrinsic
def sched_yield(typingctx):
    """POSIX sched_yield(): give the core to another runnable thread."""
    sig = types.int32()

    def codegen(context, builder, sig, args):
        fnty = ir.FunctionType(ir.IntType(32), [])
        return builder.call(cgutils.get_or_insert_function(builder.module, fnty,
                                                           "sched_yield"), [])
    return sig, codegen


@njit(cache=True, nogil=True, inline="always")
def publish(flags, me, count):
    """Thread ``me`` has reached barrier number ``count``: what it wrote before is visible to
    the other thread once that one sees the count (release)."""
    atomic_store_release(flags, me * LINE, count)


@njit(cache=True, nogil=True)
def wait_for_partner(flags, me, count, patience):
    """Thread ``me`` waits until the other thread has reached barrier ``count`` (acquire:
    what that one wrote before is then visible here).  Returns False if it did not within
    ``patience`` yields."""
    other = (1 - me) * LINE
    spins = 0
    while atomic_load_acquire(flags, other) < count:
        spins += 1
        if spins < SPINS_BEFORE_YIELD:
            cpu_pause()
        else:
            sched_yield()
            if spins > SPINS_BEFORE_YIELD + patience:
                return False
    return True


@njit(cache=True, nogil=True)
def meet(flags, me, count, patience):
    """Barrier number ``count`` (1, 2, ... in the order both threads reach them) for thread
    ``me`` (0 or 1): publish it and wait for the other thread.  Returns False if the other
    thread did not arrive within ``patience`` yields.  Where only one thread needs what the
    other wrote, :func:`publish` on one side and :func:`wait_for_partner` on the other make
    a one-way barrier: the publishing thread goes on at once."""
    publish(flags, me, count)
    return wait_for_partner(flags, me, count, patience)
