"""Running a sweep: the cases on a local process pool (default) or a dask.distributed
cluster, each finished case written at once, resumable, worker deaths retried.

- :func:`compute_case` runs one case in a worker (a spawned process of the local pool or
  a dask worker) and returns its summary figures and the kept channels; an error of the
  case itself (:class:`~axlebox.simulation.SimulationError`, a too-short record, ...) comes
  back as a failed outcome, it is not retried: it would fail again the same way.
- The client (this process) is the only writer of the output directory: it writes each
  case's result file as soon as the case comes back (atomic, :mod:`axlebox.study.store`),
  so workers need no shared file system.
- A worker that dies (killed, out of memory, a crash of the compiled code) breaks the
  futures it was running; those cases are submitted again, up to ``1 + retries``
  attempts, then recorded as failed with the error.  At most one case per worker
  process (local pool) or worker thread (dask) is in flight, so a death takes only the
  cases that were running with it; but a local pool broken by one dying process fails
  all its running futures, which charges an attempt to up to ``workers - 1`` innocent
  cases as well (they are simply rerun).
- Rerunning skips cases whose complete result file exists, and (unless
  ``retry_failed``) cases recorded as failed.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import dataclasses
import multiprocessing
import os
import queue
import socket
import time
import uuid
from collections.abc import Callable
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.managers import SyncManager
from pathlib import Path

import xarray as xr

from axlebox.errors import InputError
from axlebox.study.store import SweepDirectory, case_figures
from axlebox.study.sweep import Case, Sweep


#: How often the client looks for progress messages while cases run [s].
PROGRESS_INTERVAL = 0.5
#: How often a pool process checks that the client that started it is alive [s].
PARENT_POLL_INTERVAL = 0.5


def watch_parent(parent_pid: int, interval: float = PARENT_POLL_INTERVAL) -> None:
    """In a process of the local pool (worker or manager): end it at once when the client
    that started it dies (``kill -9`` included), even if it is blocked writing into a pipe
    nobody reads.  A daemon thread compares the parent's process id with the one the
    client had: a dead parent's children are adopted by another process (init or a
    sub-reaper).  When all pool processes are gone, multiprocessing's resource tracker
    sees its pipe close and ends too.  Runs as the process initializer."""
    import threading

    def watch() -> None:
        while True:
            if os.getppid() != parent_pid:
                os._exit(1)
            time.sleep(interval)

    threading.Thread(target=watch, name="axlebox-parent-watch", daemon=True).start()


@dataclasses.dataclass
class CaseOutcome:
    """What a worker sends back for one case."""

    ok: bool
    dataset: xr.Dataset | None
    summary: dict | None
    error: str
    compute_time_s: float
    worker: str


def keep_channels(ds: xr.Dataset, channels: list[str]) -> xr.Dataset:
    """The Dataset with only the variables of the given channel groups."""
    from axlebox.results import CHANNEL_VARIABLES

    wanted = {v for group in channels for v in CHANNEL_VARIABLES[group]}
    return ds.drop_vars([name for name in ds.data_vars if name not in wanted])


class ProgressReporter:
    """The ``progress`` callback of a case's simulation in a worker: sends (key,
    simulated, total) to the client through ``sink`` at every tenth of the run (best
    effort: a lost message only delays the display)."""

    def __init__(self, key: str, sink):
        self.key = key
        self.sink = sink
        self.last = -1

    def __call__(self, simulated: float, total: float) -> None:
        tenth = int(10 * simulated / total) if total > 0 else 10
        if tenth == self.last:
            return
        self.last = tenth
        try:
            self.sink.send(self.key, simulated, total)
        except Exception:  # noqa: BLE001 -- progress must never fail a case
            pass


class QueueSink:
    """Progress through a multiprocessing manager queue (the local pool)."""

    def __init__(self, queue):
        self.queue = queue

    def send(self, key: str, simulated: float, total: float) -> None:
        self.queue.put_nowait((key, simulated, total))


class TopicSink:
    """Progress as dask worker events on a topic the client subscribes to."""

    def __init__(self, topic: str):
        self.topic = topic

    def send(self, key: str, simulated: float, total: float) -> None:
        from distributed import get_worker

        get_worker().log_event(self.topic, (key, simulated, total))


def compute_case(scenario_toml: str, channels: list[str],
                 progress: ProgressReporter | None = None) -> CaseOutcome:
    """Simulate one case (in a worker) and summarize it; errors of the case come back as
    a failed outcome.  ``progress(simulated_s, total_s)`` is passed to the simulation."""
    from axlebox.analysis import summarize
    from axlebox.analysis.life import life_figures
    from axlebox.results import non_finite_variables
    from axlebox.scenario import scenario_from_toml
    from axlebox.simulation import simulate

    started = time.monotonic()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    try:
        scenario = scenario_from_toml(scenario_toml, origin="sweep case")
        # one thread per case: a sweep spreads its cases over the cores instead (a case's
        # two-thread step beside another case would only fight it for a core)
        ds = simulate(scenario, progress=progress, threads=1)
        ds.attrs["scenario_name"] = scenario.name
        bad = non_finite_variables(ds)
        if bad:
            raise FloatingPointError(f"non-finite values in {', '.join(bad)}")
        summary = summarize(ds)
        summary["life"] = life_figures(ds, scenario)  # bearing L10 per method, shortest box
        kept = keep_channels(ds, channels).load()
    except Exception as exc:  # noqa: BLE001 -- the case failed; the sweep goes on
        return CaseOutcome(False, None, None, f"{type(exc).__name__}: {exc}",
                           time.monotonic() - started, worker)
    return CaseOutcome(True, kept, summary, "", time.monotonic() - started, worker)


@dataclasses.dataclass
class SweepEvent:
    """Progress of a sweep, for the caller to show."""

    kind: str
    """'skipped', 'submitted', 'running' (progress inside the case), 'done', 'failed',
    'retry'."""
    case: Case
    finished: int
    """Cases finished so far (done or failed, skipped ones included)."""
    total: int
    failed: int
    elapsed_s: float
    attempt: int = 0
    compute_time_s: float | None = None
    figures: dict | None = None
    error: str = ""
    simulated_s: float | None = None
    """For 'running': simulated time so far and in all (settle time included)."""
    total_s: float | None = None


@dataclasses.dataclass
class SweepReport:
    """The outcome of one :func:`run_sweep` call."""

    total: int
    computed: int
    skipped: int
    failed: int
    retried: int
    wall_time_s: float
    runner: str
    summary_path: Path
    summary: xr.Dataset

    def as_dict(self) -> dict:
        return {"cases": self.total, "computed": self.computed, "skipped": self.skipped,
                "failed": self.failed, "retried": self.retried,
                "wall_time_s": round(self.wall_time_s, 3), "runner": self.runner,
                "summary": str(self.summary_path),
                "complete": bool(int(self.summary.attrs["complete"]))}


#: Environment of the local pool's processes: one process per core, each single-threaded.
#: Multi-threaded BLAS in every worker oversubscribes the cores (measured: a study-4
#: case took 3.8 s instead of 0.9 s in a pool of one on a busy 2-core machine).  Values
#: the user has set are kept.  (dask's nanny does the same for its workers.)
WORKER_THREAD_LIMITS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                        "MKL_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1"}


class LocalPool:
    """A pool of ``workers`` spawned processes on this machine (nothing to start).

    Spawned processes inherit this process's environment when they start (on demand,
    also after a worker death), so :data:`WORKER_THREAD_LIMITS` are set here for the
    pool's lifetime and restored by :meth:`close`; this process's own libraries are
    loaded already and keep their thread counts.
    """

    def __init__(self, workers: int):
        self.workers = workers
        self.capacity = workers
        self.broken = False
        self._saved_environment = {key: os.environ.get(key) for key in WORKER_THREAD_LIMITS}
        for key, value in WORKER_THREAD_LIMITS.items():
            os.environ.setdefault(key, value)
        context = multiprocessing.get_context("spawn")
        self._manager = SyncManager(ctx=context)
        self._manager.start(initializer=watch_parent, initargs=(os.getpid(),))
        self._progress = self._manager.Queue()
        self._start()

    def _start(self) -> None:
        self.executor = cf.ProcessPoolExecutor(
            self.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=watch_parent, initargs=(os.getpid(),))
        self.broken = False

    def describe(self) -> str:
        return f"local pool of {self.workers} process{'es' if self.workers > 1 else ''}"

    def reporter(self, key: str) -> ProgressReporter:
        return ProgressReporter(key, QueueSink(self._progress))

    def poll_progress(self) -> list[tuple[str, float, float]]:
        return _drain(self._progress)

    def submit(self, fn, *args) -> cf.Future:
        return self.executor.submit(fn, *args)

    def worker_died(self, exc: BaseException) -> bool:
        if isinstance(exc, BrokenProcessPool):
            self.broken = True
            return True
        return False

    def restart(self) -> None:
        self.executor.shutdown(wait=True, cancel_futures=True)
        self._start()

    def close(self) -> None:
        self.executor.shutdown(wait=True, cancel_futures=True)
        try:
            self._manager.shutdown()
        except OSError:  # the manager process is gone already (e.g. Ctrl-C reached it)
            pass
        for key, value in self._saved_environment.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


class DaskPool:
    """An existing dask.distributed cluster: a scheduler address (``tcp://host:8786``) or
    a scheduler file (``*.json``, as dask-jobqueue and ``dask scheduler
    --scheduler-file`` write)."""

    def __init__(self, address: str, timeout: float = 20.0):
        from distributed import Client

        self.address = address
        try:
            if address.endswith(".json"):
                if not Path(address).is_file():
                    raise InputError(f"scheduler file '{address}': no such file")
                self.client = Client(scheduler_file=address, timeout=timeout)
            else:
                self.client = Client(address, timeout=timeout)
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"--scheduler {address!r}: cannot connect to a dask scheduler "
                             f"({type(exc).__name__}: {exc}); allowed: the address of a "
                             "running scheduler, e.g. tcp://127.0.0.1:8786, or a scheduler "
                             "file") from None
        self.executor = self.client.get_executor(pure=False)
        self.broken = False
        self.topic = f"axlebox-sweep-progress-{uuid.uuid4().hex[:12]}"
        self._progress: queue.SimpleQueue = queue.SimpleQueue()
        self.client.subscribe_topic(self.topic, lambda event: self._progress.put(event[1]))

    @property
    def capacity(self) -> int:
        """Cases in flight: one per worker thread now in the cluster (at least one, so a
        sweep waits in the scheduler for an adaptive cluster's first worker).  Queueing
        no more than that keeps the cases a dying worker takes with it to those it was
        running."""
        return max(1, sum(self.client.nthreads().values()))

    def describe(self) -> str:
        workers = len(self.client.scheduler_info(n_workers=-1).get("workers", {}))
        return f"dask cluster at {self.client.scheduler.address} ({workers} workers)"

    def submit(self, fn, *args) -> cf.Future:
        return self.executor.submit(fn, *args)

    def reporter(self, key: str) -> ProgressReporter:
        return ProgressReporter(key, TopicSink(self.topic))

    def poll_progress(self) -> list[tuple[str, float, float]]:
        return [tuple(item) for item in _drain(self._progress)]

    def worker_died(self, exc: BaseException) -> bool:
        """Every exception of a future is the cluster's (compute_case catches the case's
        own); losing the scheduler ends the sweep."""
        if self.client.status not in ("running", "connecting"):
            raise RuntimeError(f"lost the dask scheduler at {self.address} "
                               f"({type(exc).__name__}: {exc})")
        return True

    def restart(self) -> None:
        self.broken = False

    def close(self) -> None:
        self.executor.shutdown(wait=False)
        self.client.unsubscribe_topic(self.topic)
        self.client.close()


def _drain(source) -> list:
    items = []
    while True:
        try:
            items.append(source.get_nowait())
        except (queue.Empty, EOFError, OSError):
            return items


def run_sweep(sweep: Sweep, out_dir: str | Path, workers: int | None = None,
              scheduler: str | None = None, retry_failed: bool = False,
              progress: Callable[[SweepEvent], None] | None = None,
              case_function: Callable[..., CaseOutcome] = compute_case,
              ) -> SweepReport:
    """Run every case of ``sweep`` not finished yet in ``out_dir``; write the summary.

    ``workers`` (local pool size, default the file's or the machine's cores) and
    ``scheduler`` (a dask scheduler address or file, default the file's) override the
    sweep file; the two exclude each other.  ``case_function`` is what workers run
    (replaceable for tests): ``case_function(scenario_toml, channels, progress)``.  KeyboardInterrupt stops the sweep after writing the
    summary of what finished; finished cases are kept.
    """
    started = time.monotonic()
    store = SweepDirectory(out_dir)
    store.prepare()
    try:
        return _run(sweep, store, workers, scheduler, retry_failed, progress, case_function,
                    started)
    finally:
        store.release()


def _choose_pool(sweep: Sweep, workers: int | None, scheduler: str | None, n_cases: int):
    if workers is not None and scheduler is not None:
        raise InputError("--workers and --scheduler: give one; --workers sizes the local "
                         "pool, a dask cluster brings its own workers")
    if workers is not None and workers < 1:
        raise InputError(f"--workers = {workers}: must be at least 1")
    scheduler = scheduler or (sweep.scheduler if workers is None else None)
    if scheduler:
        return DaskPool(scheduler)
    count = workers or sweep.workers or os.cpu_count() or 1
    return LocalPool(max(1, min(count, n_cases)))


def _run(sweep, store, workers, scheduler, retry_failed, progress, case_function, started):
    cases = sweep.unique_cases()
    counts = collections.Counter()

    def emit(kind, case, **details):
        if progress is not None:
            progress(SweepEvent(kind, case, counts["done"] + counts["failed"], len(cases),
                                counts["failed"], time.monotonic() - started, **details))

    todo: collections.deque[Case] = collections.deque()
    journaled_done = {e.get("key") for e in store.journal() if e.get("event") == "done"}
    for case in cases:
        if store.is_done(case):
            counts["done"] += 1
            counts["skipped"] += 1
            if case.key not in journaled_done:  # written, then killed before its journal line
                store.log("done", case, recovered="complete case file found on resume")
            store.log("skipped", case, reason="done")
            emit("skipped", case)
        elif store.failure(case) is not None and not retry_failed:
            counts["failed"] += 1
            counts["skipped"] += 1
            error = store.failure(case)["error"]
            store.log("skipped", case, reason="failed", error=error)
            emit("skipped", case, error=error)
        else:
            todo.append(case)
    runner, pool = "nothing to run", None
    try:
        if todo:
            pool = _choose_pool(sweep, workers, scheduler, len(todo))
            runner = pool.describe()
            _drive(pool, todo, sweep, store, counts, emit, case_function)
    finally:
        if pool is not None:
            pool.close()
        summary = store.write_summary(sweep)  # also after Ctrl-C: what finished, the rest pending
    return SweepReport(total=len(cases), computed=counts["computed"], skipped=counts["skipped"],
                       failed=counts["failed"], retried=counts["retried"],
                       wall_time_s=time.monotonic() - started, runner=runner,
                       summary_path=store.summary_path, summary=summary)


def _drive(pool, todo, sweep, store, counts, emit, case_function) -> None:
    """Keep the pool busy until every case is done or failed."""
    attempts: collections.Counter[str] = collections.Counter()
    in_flight: dict[cf.Future, Case] = {}
    while todo or in_flight:
        if pool.broken and not in_flight:
            pool.restart()
        while todo and len(in_flight) < pool.capacity and not pool.broken:
            case = todo.popleft()
            attempts[case.key] += 1
            store.log("submitted", case, attempt=attempts[case.key])
            future = pool.submit(case_function, case.scenario_toml, sweep.channels,
                                 pool.reporter(case.key))
            in_flight[future] = case
            emit("submitted", case, attempt=attempts[case.key])
        finished, _ = cf.wait(in_flight, timeout=PROGRESS_INTERVAL,
                              return_when=cf.FIRST_COMPLETED)
        _report_progress(pool, in_flight, attempts, emit)
        for future in finished:
            case = in_flight.pop(future)
            if not _settle(future, case, attempts[case.key], pool, sweep, store, counts, emit):
                todo.appendleft(case)


def _report_progress(pool, in_flight, attempts, emit) -> None:
    running = {case.key: case for case in in_flight.values()}
    for key, simulated, total in pool.poll_progress():
        if key in running:
            emit("running", running[key], attempt=attempts[key], simulated_s=simulated,
                 total_s=total)


def _settle(future, case, attempt, pool, sweep, store, counts, emit) -> bool:
    """Write or record a finished future's case; False if it is to be run again."""
    try:
        outcome = future.result()
    except Exception as exc:  # noqa: BLE001 -- judged by the pool
        if not pool.worker_died(exc):
            raise
        error = f"worker died ({type(exc).__name__}: {exc})"
        if attempt < 1 + sweep.retries:
            counts["retried"] += 1
            store.log("retry", case, attempt=attempt, error=error)
            emit("retry", case, attempt=attempt, error=error)
            return False
        _record_failure(case, error, attempt, store, counts, emit)
        return True
    if not outcome.ok:
        _record_failure(case, outcome.error, attempt, store, counts, emit, worker=outcome.worker)
        return True
    store.write_case(case, outcome.dataset, outcome.summary, attempt, outcome.compute_time_s)
    counts["done"] += 1
    counts["computed"] += 1
    store.log("done", case, attempt=attempt, worker=outcome.worker,
              compute_time_s=round(outcome.compute_time_s, 3))
    emit("done", case, attempt=attempt, compute_time_s=outcome.compute_time_s,
         figures=case_figures(outcome.summary))
    return True


def _record_failure(case, error, attempt, store, counts, emit, worker="") -> None:
    store.write_failure(case, error, attempt)
    counts["failed"] += 1
    store.log("failed", case, attempt=attempt, error=error, worker=worker)
    emit("failed", case, attempt=attempt, error=error)


__all__ = ["CaseOutcome", "DaskPool", "LocalPool", "SweepEvent", "SweepReport", "compute_case",
           "keep_channels", "run_sweep"]
