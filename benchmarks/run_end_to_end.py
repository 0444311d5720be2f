"""``axlebox run`` of the bundled default end to end (process start to exit) for two
revisions of the package, alternately in one session, plus where the new one's time goes
(issue 13, "the default 0.5 s run end to end in a third of today's time").

Run:  git worktree add /tmp/before <commit>
      python benchmarks/run_end_to_end.py --before /tmp/before/src [--rounds 5]

Each round starts, per revision, one ``axlebox run -q -o OUT`` process (``python -c``
calling ``cli.main.main()`` as the console script does; BLAS and numba on one thread;
numba's cache in one directory per revision and state of its kernel sources, warmed by a
first, uncounted run) and times its wall clock from spawn to exit, result file written.  The
same round then runs each revision once more under :data:`PROFILE`, a child that times, by
exclusive wall-clock timers of the main thread (a nested phase's time is not counted in
its parent):

- ``interpreter``: process start up to the first line of the script and the end of the
  process after the command (``python -c pass`` is the floor);
- ``imports``: every module loaded, wherever the run loads it (the import system's
  ``_load_unlocked`` is timed: lazy imports count here, not in the phase that asks);
- ``imports_dask``: the modules of dask and what they import (xarray imports dask.array
  when it makes its first Variable, its duck-array check, if dask can be imported);
- ``numba_load``: numba's first call of each compiled function (cache index read, object
  code loaded, type dispatch): ``Dispatcher._compile_for_args``, also printed per function;
- ``setup``: resolving and checking the scenario, ``assemble`` (contact table, track,
  margin check, stability check), the static equilibrium;
- ``stepping``: the compiled time loop (``CoupledSystem.advance``);
- ``writing``: turning buffers into pieces and writing them (compression, float32), the
  final flag and rename;
- ``summary``: reading the file back for the closing lines and printing them;
- ``other``: the rest (argument parsing, the progress bar is off with ``-q``).

Prints the best and the median of the rounds for both revisions and the ratio after /
before, then both breakdowns (median and best per phase, and the ratio of the medians).  On the shared 2-core machine the
same code's wall time varies by +-30 % between rounds: read same-round ratios.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The breakdown child: the package of PYTHONPATH, ``axlebox run`` of the default.
PROFILE = r'''
import time
START = time.perf_counter()
import sys, json, functools
phases = {}
stack = []

def enter(name):
    now = time.perf_counter()
    if stack:
        phases[stack[-1]] = phases.get(stack[-1], 0.0) + now - enter.mark
    stack.append(name)
    enter.mark = now

def leave():
    now = time.perf_counter()
    name = stack.pop()
    phases[name] = phases.get(name, 0.0) + now - enter.mark
    enter.mark = now

enter.mark = START
import _frozen_importlib  # the import system's own module: time every module it loads
load_unlocked = _frozen_importlib._load_unlocked

def timed_load(spec):
    phase = "imports_dask" if spec.name.partition(".")[0] == "dask" else "imports"
    if stack and stack[-1] in (phase, "imports_dask"):  # its importer's timer counts it
        return load_unlocked(spec)  # (what dask imports is dask's cost)
    enter(phase)
    try:
        return load_unlocked(spec)
    finally:
        leave()

_frozen_importlib._load_unlocked = timed_load
enter("other")
import axlebox.cli.main
if "run" in getattr(axlebox.cli.main, "NO_DASK_COMMANDS", ()):  # as main() does first, before
    axlebox.cli.main._hide_dask()  # the imports below bring xarray
import axlebox.cli.run_cmd  # what the command imports up front

def timed(owner, attr, name):
    if not hasattr(owner, attr):  # not in this revision
        return
    original = getattr(owner, attr)
    @functools.wraps(original)
    def wrapper(*args, **kwargs):
        enter(name)
        try:
            return original(*args, **kwargs)
        finally:
            leave()
    setattr(owner, attr, wrapper)

from numba.core import dispatcher
from axlebox import resultfile, scenario, simulation
from axlebox.cli import run_cmd
from axlebox.simulation import run as srun, model as smodel
first_calls = {}
compile_for_args = dispatcher.Dispatcher._compile_for_args

def first_call(self, *args, **kwargs):  # each compiled function's cache load, by name
    enter("numba_load")
    start = time.perf_counter()
    try:
        return compile_for_args(self, *args, **kwargs)
    finally:
        name = self.py_func.__module__.replace("axlebox.", "") + "." + self.py_func.__name__
        first_calls[name] = first_calls.get(name, 0.0) + time.perf_counter() - start
        leave()

dispatcher.Dispatcher._compile_for_args = first_call
timed(scenario.Scenario, "check_inputs", "setup")
timed(srun, "resolve", "setup")
timed(srun, "assemble", "setup")
timed(srun, "initial_state", "setup")
if hasattr(srun, "CoupledSystem"):  # the stepping: the system's advance (one or two threads)
    timed(srun.CoupledSystem, "advance", "stepping")
else:  # revisions before the one time loop call the compiled advance from run.py
    timed(srun.ck, "advance", "stepping")
timed(srun, "_chunk_dataset", "writing")
timed(resultfile.ResultWriter, "append", "writing")
timed(resultfile.ResultWriter, "finish", "writing")
timed(run_cmd, "read_result", "summary")
for headline in ("_headline", "_print_headline"):  # the closing lines (either spelling)
    if hasattr(run_cmd, headline):
        timed(run_cmd, headline, "summary")
import atexit

def report():  # an exit handler: runs also when the command ends the process itself
    leave()
    phases["script"] = time.perf_counter() - START
    print("PHASES " + json.dumps(phases), flush=True)
    print("FIRST_CALLS " + json.dumps(first_calls), flush=True)

atexit.register(report)
sys.argv = ["axlebox", "run", "-q", "-o", sys.argv[1]]
sys.exit(axlebox.cli.main.main())  # as the console script calls it
'''

#: ``axlebox run -q -o OUT`` as the console script runs it (``main()`` on sys.argv).
RUN = ("import sys; sys.argv = ['axlebox', 'run', '-q', '-o', sys.argv[1]]; "
       "from axlebox.cli.main import main; sys.exit(main())")


def _package_dir(src: str | None) -> Path:
    if src:
        return Path(src) / "axlebox"
    import axlebox
    return Path(axlebox.__file__).parent


def _environment(src: str | None, threads: str | None = None) -> dict:
    """One thread for BLAS and numba; numba's cache per revision and kernel sources;
    ``threads``: $AXLEBOX_THREADS of the run (the two-thread step; None: unset, and with
    NUMBA_NUM_THREADS=1 "auto" is one thread)."""
    from axlebox._numba_cache import cache_root, sources_stamp
    package = _package_dir(src)
    cache = cache_root().parent / "perf-revisions" / sources_stamp(package)
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1", NUMBA_CACHE_DIR=str(cache))
    env.pop("AXLEBOX_THREADS", None)
    if threads is not None:
        env["AXLEBOX_THREADS"] = threads
    env["PYTHONPATH"] = str(package.parent)
    return env


def _wall(args: list[str], env: dict, cwd: Path) -> tuple[float, str]:
    """Wall time of one process from spawn to exit [s] and its stdout."""
    start = time.perf_counter()
    done = subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if done.returncode:
        raise SystemExit(f"{' '.join(args[:2])} failed:\n{done.stderr[-3000:]}")
    return wall, done.stdout


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="src directory of the old revision")
    parser.add_argument("--after", default=None, help="src directory of the new revision "
                        "(default: the installed package)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", choices=("1", "2", "auto"), default=None,
                        help="AXLEBOX_THREADS of the new revision's runs (default: unset, "
                             "which with numba on one thread is one thread)")
    args = parser.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="axlebox-e2e-"))
    revisions = {"before": args.before, "after": args.after}
    envs = {"before": _environment(args.before),
            "after": _environment(args.after, args.threads)}
    out = str(work / "default.nc")
    for name, env in envs.items():  # warm numba's cache (compiles on a first run)
        _wall([sys.executable, "-c", RUN, out], env, work)
    (work / "e2e_breakdown.py").write_text(PROFILE)
    walls = {"before": [], "after": [], "python -c pass": []}
    phases = {"before": [], "after": []}
    first_calls = {"before": [], "after": []}
    for _ in range(args.rounds):
        for name, env in envs.items():
            walls[name].append(_wall([sys.executable, "-c", RUN, out], env, work)[0])
        walls["python -c pass"].append(_wall([sys.executable, "-c", "pass"], envs["after"],
                                             work)[0])
        for name, env in envs.items():
            wall, stdout = _wall([sys.executable, str(work / "e2e_breakdown.py"), out], env, work)
            row = json.loads([s for s in stdout.splitlines() if s.startswith("PHASES ")][-1][7:])
            first_calls[name].append(json.loads(
                [s for s in stdout.splitlines() if s.startswith("FIRST_CALLS ")][-1][12:]))
            row["interpreter"] = wall - row.pop("script")
            row["total"] = wall
            phases[name].append(row)
    print(f"axlebox run of the default, end to end, {args.rounds} rounds "
          "(before, after alternately):")
    for name, rows in walls.items():
        print(f"  {name:15s} " + " ".join(f"{w:6.2f}" for w in rows) + " s")
    ratios = [a / b for a, b in zip(walls["after"], walls["before"])]
    print("  same-round ratio after/before: " + " ".join(f"{r:.3f}" for r in ratios)
          + f"  (median {statistics.median(ratios):.3f}, best of each "
          f"{min(walls['after']) / min(walls['before']):.3f})")
    keys = ["interpreter", "imports", "imports_dask", "numba_load", "setup", "stepping",
            "writing", "summary", "other", "total"]
    print("breakdown [s]: before median, best | after median, best | ratio of the medians")
    for key in keys:
        b = [row.get(key, 0.0) for row in phases["before"]]
        a = [row.get(key, 0.0) for row in phases["after"]]
        ratio = statistics.median(a) / statistics.median(b) if statistics.median(b) else math.nan
        print(f"  {key:12s} {statistics.median(b):7.3f} {min(b):7.3f} | "
              f"{statistics.median(a):7.3f} {min(a):7.3f} | {ratio:6.3f}")
    print("numba first call per compiled function [s] (median, before | after; wall time of "
          "the call, modules it imports included; the first one also initializes numba's "
          "CPU target):")
    for name in first_calls["after"][0]:
        b = statistics.median(r.get(name, 0.0) for r in first_calls["before"])
        a = statistics.median(r.get(name, 0.0) for r in first_calls["after"])
        print(f"  {name:45s} {b:7.3f} | {a:7.3f}")
    print(json.dumps({"walls": walls, "phases": phases, "first_calls": first_calls}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
