"""``axlebox run [SCENARIO] [-o OUT.nc]``: simulate a scenario and write a result file.

Order of work: load and check the scenario (everything checkable up front), check that
the output directory takes a file, simulate (progress bar on stderr), check the result
holds no non-finite values, write the file atomically (:mod:`axlebox.resultfile`).
Ctrl-C leaves no result file (exit status 130); a failure in the simulation leaves none
either (exit status 1); a result with non-finite values is written only as
``OUT.partial.nc``, marked partial (exit status 1).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from axlebox.cli.options import interrupt_received, quantity
from axlebox.cli.scenario_cmd import scenario_from_path
from axlebox.errors import InputError
from axlebox.resultfile import check_writable, interrupts_deferred, read_result
from axlebox.solver.output import check_disk_space
from axlebox.scenario import Scenario, scenario_from_toml
from axlebox.scenarios import bundled_scenario_text

EXIT_FAILED = 1
EXIT_INTERRUPTED = 130


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "run", help="simulate a scenario and write a NetCDF result file",
        description="Simulate a scenario (TOML file, or the scenario embedded in an earlier "
                    "result file, to repeat that run exactly) and write the result as "
                    "NetCDF. Without SCENARIO: the bundled default, the paper's 300 km/h "
                    "case with a 20th-order polygon (A = 0.01 mm) on both wheels of the "
                    "lead wheelset, 0.5 s.")
    p.add_argument("scenario", metavar="SCENARIO", nargs="?",
                   help="scenario TOML or result .nc (default: the bundled default)")
    p.add_argument("-o", "--output", metavar="OUT.nc",
                   help="result file (default: NAME.nc with the scenario's name, here)")
    p.add_argument("--duration", type=quantity("s"), metavar="S",
                   help="simulate S seconds [s; or 200ms] instead of the scenario's run "
                        "length (the result file embeds the changed scenario)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.add_argument("--threads", choices=("1", "2", "auto"), default=None,
                   help="threads that step the run: 2 splits each step over two cores "
                        "(the same numbers as 1); auto (default, or $AXLEBOX_THREADS) "
                        "times both and keeps the faster")
    p.add_argument("--traceback", action="store_true",
                   help="on a failure inside the simulation, show the Python traceback")
    p.set_defaults(func=run)


def default_scenario() -> Scenario:
    return scenario_from_toml(bundled_scenario_text("default"), origin="bundled default scenario")


class ProgressBar:
    """``[#####.....]  45%  0.225 / 0.500 s simulated  300 km/h  0.018x real time
    elapsed 0:12  ETA 0:15`` on stderr: the simulated time, the train speed, the computing
    speed (simulated seconds per wall-clock second) and the estimated time to go; redrawn
    at most every ``interval`` seconds (one line per redraw when stderr is not a terminal,
    at most every 10 % then).

    The pace and the ETA come from the stepping rate alone: measured from the first
    report after some simulated time (the first chunk, which also compiles the loop on a
    first run) to the latest, so set-up and compilation do not count; until then they
    read '-'.  'elapsed' is the whole wall time."""

    WIDTH = 28

    def __init__(self, speed: float, stream=None, interval: float = 0.25):
        self.speed_kmh = speed * 3.6
        self.stream = stream or sys.stderr
        self.interval = interval
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.monotonic()
        self.last_draw = -math.inf
        self.last_tenth = -1
        self.simulated = 0.0
        self.drawn = False
        self.reference: tuple[float, float] | None = None  # (wall time, simulated) of the rate

    def __call__(self, simulated: float, total: float) -> None:
        self.simulated = simulated
        now = time.monotonic()
        if self.reference is None and simulated > 0:
            self.reference = (now, simulated)
        fraction = min(max(simulated / total, 0.0), 1.0) if total > 0 else 1.0
        if self.tty:
            if now - self.last_draw < self.interval and fraction < 1.0:
                return
            self.stream.write("\r" + self.line(simulated, total, fraction, now))
        else:
            tenth = int(fraction * 10)
            if tenth == self.last_tenth or now - self.last_draw < self.interval:
                return
            self.last_tenth = tenth
            self.stream.write(self.line(simulated, total, fraction, now) + "\n")
        self.stream.flush()
        self.last_draw = now
        self.drawn = True

    def stepping_rate(self, simulated: float, now: float) -> float:
        """Simulated seconds per wall-clock second since the reference report (NaN before)."""
        if self.reference is None:
            return math.nan
        wall, start = now - self.reference[0], simulated - self.reference[1]
        return start / wall if wall > 0 and start > 0 else math.nan

    def line(self, simulated: float, total: float, fraction: float, now: float) -> str:
        elapsed = now - self.start
        rate = self.stepping_rate(simulated, now)
        eta = (total - simulated) / rate if math.isfinite(rate) else \
            (0.0 if fraction >= 1.0 else math.nan)
        filled = int(round(self.WIDTH * fraction))
        pace = f"{rate:.3g}x real time" if math.isfinite(rate) else "-x real time"
        return (f"[{'#' * filled}{'.' * (self.WIDTH - filled)}] {100 * fraction:3.0f}%  "
                f"{simulated:.3f} / {total:.3f} s simulated  {self.speed_kmh:.0f} km/h  "
                f"{pace}  elapsed {_clock(elapsed)}  ETA {_clock(eta)}")

    def close(self) -> None:
        if self.drawn and self.tty:
            self.stream.write("\n")
            self.stream.flush()


#: Wall time of the first run of the default scenario, nearly all of it numba compiling the
#: numerical core (the contact, bearing and track kernels, the one- and the two-thread
#: loop) [s]: measured 167 s on the 2-core development machine, against 5.1 s for the
#: same run once cached (ARCHITECTURE.md, Performance).
FIRST_COMPILE_SECONDS = 170


def compile_notice() -> str | None:
    """A line saying that the numerical core will be compiled now, or None when numba's
    cache of the coupled loop is present (its index file, keyed by the source)."""
    from axlebox.simulation import kernel

    try:
        index = Path(kernel.advance._cache._cache_file._index_path)
    except AttributeError:  # no on-disk cache (e.g. NUMBA_DISABLE_JIT)
        return None
    if index.exists():
        return None
    return (f"compiling the numerical core (first run only, about {FIRST_COMPILE_SECONDS} s, "
            f"{round(FIRST_COMPILE_SECONDS / 60)} minutes, on an idle machine; cached for later "
            "runs)")


def _clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    minutes, secs = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def run(args) -> int:
    scenario = scenario_from_path(args.scenario) if args.scenario else default_scenario()
    if args.duration is not None:
        if not math.isfinite(args.duration):
            raise InputError(f"--duration = {args.duration}: must be a finite number of seconds > 0")
        scenario = scenario.with_duration(args.duration)
    resolved = scenario.check_inputs()  # the run reads the scenario's sets and files once
    output = Path(args.output) if args.output else Path(f"{scenario.name}.nc")
    check_writable(output)
    check_disk_space(output, resolved.record_bytes(scenario.output.precision))
    total = scenario.run.run_time
    progress = None if args.quiet else ProgressBar(scenario.run.speed)
    print(f"axlebox run: scenario '{scenario.name}', {total:g} s at "
          f"{scenario.run.speed * 3.6:.0f} km/h, dt {scenario.run.dt:g} s -> {output}",
          file=sys.stderr)
    from axlebox import simulation  # imported here: it compiles the kernels on first use

    notice = compile_notice()
    if notice:
        print(f"axlebox run: {notice}", file=sys.stderr)

    started = time.monotonic()
    try:
        simulation.simulate_to_file(scenario, output, progress=progress,
                                    title=scenario.description,
                                    attrs={"scenario_name": scenario.name}, resolved=resolved,
                                    threads=args.threads)
    except KeyboardInterrupt:
        return _interrupted(progress, total, output)
    except simulation.NonFiniteResult as exc:
        _close(progress)
        print(f"axlebox run: the simulation produced {exc}", file=sys.stderr)
        return EXIT_FAILED
    except Exception as exc:  # noqa: BLE001 -- InputError is handled by main
        if interrupt_received() and not args.traceback:  # the KeyboardInterrupt swallowed
            return _interrupted(progress, total, output)  # on its way (numba's compiler)
        _close(progress)
        if isinstance(exc, InputError) or args.traceback:
            raise
        print(f"axlebox run: failed at {_simulated(progress)} of {total:g} s simulated: "
              f"{type(exc).__name__}: {exc}; no result written ({_untouched(output)}; "
              "--traceback shows details)", file=sys.stderr)
        return EXIT_FAILED
    _close(progress)
    computed = time.monotonic() - started
    with interrupts_deferred():  # Ctrl-C/SIGTERM wait for the read (never inside xarray's
        samples, stepped, headline = _headline(output)  # file lock), not for the printing
    print(f"wrote {output}: {samples} samples over {total:g} s simulated, "
          f"computed in {computed:.1f} s{stepped}")
    for line in headline:
        print(line)
    return 0


#: Samples read at a time for the headline figures of a long record.
_HEADLINE_BLOCK = 20_000


def _headline(output: Path) -> tuple[int, str, list[str]]:
    """The number of samples, how the run stepped (" on 2 threads"; "" if the file does
    not say) and the lines of headline numbers of the run and what to do next, read from
    the file in blocks (memory bounded for any run length)."""
    from axlebox.analysis.spectra import dominant_frequency, sampling_rate
    from axlebox.analysis.summary import MIN_DOMINANT_FREQUENCY, STANDARD_GRAVITY

    lines = []
    with read_result(output) as ds:
        n = ds.sizes["time"]
        threads = str(ds.attrs.get("stepping_threads", ""))
        stepped = {"1": " on 1 thread", "2": " on 2 threads",
                   "1 and 2": " on 1 and 2 threads (auto)"}.get(threads, "")
        if "roller_outer_force" in ds:
            roller = max(float(ds.roller_outer_force.isel(time=slice(i, i + _HEADLINE_BLOCK))
                               .max()) for i in range(0, n, _HEADLINE_BLOCK))
            lines.append(f"  max roller outer raceway force {roller / 1e3:.2f} kN")
        if "acceleration" in ds and n >= 4:
            lead = ds.acceleration.sel(dof="wheelset1.Z").values.astype(float) / STANDARD_GRAVITY
            rate = sampling_rate(ds.time.values)
            try:
                peak = dominant_frequency(lead, rate, MIN_DOMINANT_FREQUENCY)
            except InputError:  # too short a record for a spectrum
                peak = float("nan")
            lines.append(f"  lead wheelset vertical acceleration: std {np.std(lead):.3g} g, "
                         f"dominant frequency {peak:.1f} Hz")
        kind = "polar" if "roller_outer_force" in ds else "time"
    lines.append(f"next: axlebox summary {output}   |   axlebox plot {output} --kind {kind} "
                 f"-o {kind}.png")
    return n, stepped, lines


def _interrupted(progress, total: float, output: Path) -> int:
    _close(progress)
    print(f"axlebox run: interrupted at {_simulated(progress)} of {total:g} s simulated; "
          f"no result written ({_untouched(output)})", file=sys.stderr)
    return EXIT_INTERRUPTED


def _untouched(output: Path) -> str:
    return f"the existing {output} is left as it was" if output.exists() else \
        f"{output} not created"


def _close(progress) -> None:
    if progress is not None:
        progress.close()


def _simulated(progress) -> str:
    return "?" if progress is None else f"{progress.simulated:.4g} s"
