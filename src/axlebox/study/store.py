"""A sweep's output directory: one result file per case, failure records, a journal, the
summary Dataset.

Layout of ``DIR``::

    DIR/cases/case-<key>.nc           one finished case (an axlebox result file, written
                                      atomically; complete = 1; its summary figures in the
                                      attribute 'case_summary', the sweep's kept channels)
    DIR/cases/case-<key>.failed.json  a case that failed (error, attempts), written atomically
    DIR/journal.jsonl                 one line per event: submitted (to a worker), done,
                                      failed, retry (a worker died), skipped (finished or
                                      failed in an earlier run; 'reason' says which)
    DIR/summary.nc                    the summary Dataset (axes as dimensions)
    DIR/.sweep.lock                   held while a sweep runs in DIR

The result files are the bookkeeping: a case is finished when its file exists and is
marked complete (:func:`axlebox.resultfile.read_result`); a case whose file is missing
is computed on the next run.  ``key`` is the hash of the case's resolved scenario
(:class:`axlebox.study.sweep.Case`), so a file is never taken for another scenario.
"""

from __future__ import annotations

import datetime
import fcntl
import json
import os
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from axlebox.analysis.life import add_sweep_life_ratios, sweep_life_variables
from axlebox.errors import InputError
from axlebox.resultfile import netcdf_encoding, write_result
from axlebox.study.sweep import Case, Sweep

SUMMARY_FORMAT = "axlebox-sweep-summary"
CASE_SUMMARY_ATTR = "case_summary"
#: Numeric per-case figures of the summary Dataset: name -> (unit, long name).
FIGURES = {
    "max_roller_outer_force_N": ("N", "maximum roller - outer raceway force, all bearings"),
    "max_roller_inner_force_N": ("N", "maximum roller - inner raceway force, all bearings"),
    "max_roller_flange_force_N": ("N", "maximum roller - flange force, all bearings"),
    "max_bearing_force_N": ("N", "maximum resultant bearing force, all bearings"),
    "max_normal_force_N": ("N", "maximum wheel-rail normal force, all wheels"),
    "min_normal_force_N": ("N", "minimum wheel-rail normal force, all wheels (0: contact lost)"),
    "wheelset_vertical_accel_std_g": ("g", "lead wheelset vertical acceleration, std"),
    "bogie_vertical_accel_std_g": ("g", "lead bogie vertical acceleration, std"),
    "dominant_frequency_Hz": ("Hz", "dominant frequency, lead wheelset vertical acceleration"),
    "roller_outer_force_p99_N": ("N", "99th percentile over time of the largest roller - "
                                      "outer raceway force, all bearings"),
    "roller_outer_force_p999_N": ("N", "99.9th percentile over time of the largest roller - "
                                       "outer raceway force, all bearings"),
    "contact_loss_fraction": ("1", "fraction of the record with a wheel out of contact"),
    "contact_loss_events": ("1", "contact-loss events, any wheel"),
    "max_in_contact_loss": ("1", "1 when the maximum roller - outer raceway force falls in a "
                                 "contact-loss interval"),
}
#: Per-axle-box figures of the summary Dataset: variable -> (summary key, unit, long name).
PER_AXLEBOX = {
    "max_roller_outer_force_per_axlebox_N": (
        "max_roller_outer_force_N", "N", "maximum roller - outer raceway force per axle-box"),
    "roller_outer_force_p99_per_axlebox_N": (
        "roller_outer_force_p99_N", "N", "99th percentile of the roller - outer raceway force "
                                         "per axle-box"),
    "roller_outer_force_p999_per_axlebox_N": (
        "roller_outer_force_p999_N", "N", "99.9th percentile of the roller - outer raceway "
                                          "force per axle-box"),
    "contact_loss_fraction_per_axlebox": (
        "contact_loss_fraction", "1", "fraction of the record with the axle-box's wheel out "
                                      "of contact"),
    "contact_loss_events_per_axlebox": (
        "contact_loss_events", "1", "contact-loss events of the axle-box's wheel"),
}
AXLEBOXES = tuple(f"axlebox{w}{s}" for w in range(1, 5) for s in "LR")
#: The journal's events (the module docstring says what each means).
JOURNAL_EVENTS = ("submitted", "done", "failed", "retry", "skipped")


class SweepDirectory:
    """The output directory of one sweep (see the module docstring)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        self.cases = self.root / "cases"
        self.journal_path = self.root / "journal.jsonl"
        self.summary_path = self.root / "summary.nc"
        self._lock = None

    def prepare(self) -> None:
        """Create the directory, take the lock, remove temporary files of a killed run."""
        if self.root.exists() and not self.root.is_dir():
            raise InputError(f"output directory '{self.root}': is a file; allowed: a "
                             "directory (created if missing)")
        try:
            self.cases.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"output directory '{self.root}': cannot be created "
                             f"({exc.strerror})") from None
        self._lock = open(self.root / ".sweep.lock", "a+")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            self._lock = None
            raise InputError(f"output directory '{self.root}': another sweep is running in "
                             "it; allowed: wait for it, or another directory") from None
        for stale in self.cases.glob(".case-*.tmp-*"):
            stale.unlink(missing_ok=True)

    def release(self) -> None:
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    # --- per case ---

    def case_path(self, case: Case) -> Path:
        return self.cases / case.file_name

    def failure_path(self, case: Case) -> Path:
        return self.cases / f"case-{case.key}.failed.json"

    def is_done(self, case: Case) -> bool:
        """A complete result file of exactly this scenario exists."""
        path = self.case_path(case)
        if not path.is_file():
            return False
        try:
            with netCDF4.Dataset(path) as nc:
                return (int(getattr(nc, "complete", 0)) == 1
                        and getattr(nc, "sweep_case_key", "") == case.key)
        except OSError:
            return False

    def failure(self, case: Case) -> dict | None:
        path = self.failure_path(case)
        if not path.is_file():
            return None
        try:
            return json.loads(path.read_text())
        except (OSError, ValueError):
            return None

    def write_case(self, case: Case, ds: xr.Dataset, summary: dict, attempts: int,
                   compute_time: float) -> Path:
        """Write a finished case atomically (and drop an earlier failure record)."""
        ds = ds.copy()
        ds.attrs.update({"scenario_name": case.scenario.name, "sweep_case_key": case.key,
                         "sweep_case_label": case.label, CASE_SUMMARY_ATTR: summary,
                         "attempts": np.int32(attempts),
                         "compute_time_s": float(compute_time)})
        path = write_result(ds, self.case_path(case), case.scenario_toml,
                            title=f"sweep case {case.label}")
        self.failure_path(case).unlink(missing_ok=True)
        return path

    def write_failure(self, case: Case, error: str, attempts: int) -> Path:
        record = {"key": case.key, "label": case.label, "error": error, "attempts": attempts,
                  "failed_utc": _now()}
        return _atomic_text(self.failure_path(case), json.dumps(record, indent=1))

    def case_record(self, case: Case) -> dict:
        """status ('done', 'failed', 'pending'), figures, error, attempts of one case."""
        if self.is_done(case):
            with netCDF4.Dataset(self.case_path(case)) as nc:
                summary = json.loads(nc.getncattr(CASE_SUMMARY_ATTR))
                return {"status": "done", "figures": case_figures(summary), "error": "",
                        "attempts": int(getattr(nc, "attempts", 1)),
                        "compute_time_s": float(getattr(nc, "compute_time_s", np.nan)),
                        "file": str(Path("cases") / case.file_name)}
        failure = self.failure(case)
        if failure is not None:
            return {"status": "failed", "figures": {}, "error": failure["error"],
                    "attempts": int(failure["attempts"]), "compute_time_s": np.nan, "file": ""}
        return {"status": "pending", "figures": {}, "error": "", "attempts": 0,
                "compute_time_s": np.nan, "file": ""}

    # --- journal ---

    def log(self, event: str, case: Case, **details) -> None:
        """Append one event line to the journal (one write per line; after a line that a
        killed process left without its end, on a new line)."""
        if event not in JOURNAL_EVENTS:
            raise ValueError(f"journal event '{event}': allowed {', '.join(JOURNAL_EVENTS)}")
        line = json.dumps({"utc": _now(), "event": event, "key": case.key,
                           "label": case.label, "pid": os.getpid(), **details})
        with open(self.journal_path, "ab+") as journal:
            journal.seek(0, os.SEEK_END)
            torn = False
            if journal.tell() > 0:  # a line cut short by a kill: start on a fresh line
                journal.seek(-1, os.SEEK_END)
                torn = journal.read(1) != b"\n"
            journal.write((("\n" if torn else "") + line + "\n").encode())
            journal.flush()

    def journal(self) -> list[dict]:
        """The journal's events; a line cut short by a killed process is left out."""
        if not self.journal_path.is_file():
            return []
        events = []
        for line in self.journal_path.read_text().splitlines():
            try:
                events.append(json.loads(line))
            except ValueError:  # empty, or torn by a kill mid-write
                continue
        return events

    # --- summary ---

    def write_summary(self, sweep: Sweep) -> xr.Dataset:
        ds = summary_dataset(sweep, self)
        temporary = self.summary_path.with_name(f".summary.nc.tmp-{os.getpid()}")
        try:
            ds.to_netcdf(temporary, engine="netcdf4", format="NETCDF4", encoding=netcdf_encoding(ds))
            os.replace(temporary, self.summary_path)
        finally:
            temporary.unlink(missing_ok=True)
        return ds


def case_figures(summary: dict) -> dict:
    """The summary Dataset's figures of one case from :func:`axlebox.analysis.summarize`."""
    bearings = summary.get("bearings") or {}
    contact = summary.get("contact") or {}
    roller = summary.get("max_roller_outer_force_N") or {}

    def most(entries, key, pick=max):
        values = [e[key] for e in entries.values() if e.get(key) is not None]
        return pick(values) if values else None

    return {
        "life": summary.get("life") or {},  # axlebox.analysis.life.life_figures
        "max_roller_outer_force_N": roller.get("overall"),
        "max_roller_inner_force_N": most(bearings, "max_roller_inner_force_N"),
        "max_roller_flange_force_N": most(bearings, "max_roller_flange_force_N"),
        "max_bearing_force_N": most(bearings, "max_bearing_force_N"),
        "max_normal_force_N": most(contact, "max_normal_force_N"),
        "min_normal_force_N": most(contact, "min_normal_force_N", min),
        "wheelset_vertical_accel_std_g": summary.get("wheelset_vertical_accel_std_g"),
        "bogie_vertical_accel_std_g": summary.get("bogie_vertical_accel_std_g"),
        "dominant_frequency_Hz": summary.get("dominant_frequency_Hz"),
        **{key: _overall(summary, key) for key in ("roller_outer_force_p99_N",
                                                   "roller_outer_force_p999_N",
                                                   "contact_loss_fraction",
                                                   "contact_loss_events",
                                                   "max_in_contact_loss")},
        "per_axlebox": {box: roller.get(box) for box in AXLEBOXES},
        "per_axlebox_figures": {key: {box: (summary.get(key) or {}).get(box)
                                      for box in AXLEBOXES}
                                for key, _, _ in PER_AXLEBOX.values()},
    }


def _overall(summary: dict, key: str):
    """The 'overall' entry of a per-axle-box summary figure (None if not in the summary)."""
    value = (summary.get(key) or {}).get("overall")
    return float(value) if isinstance(value, bool) else value


def _variables(records: list[dict], shape: tuple[int, ...], dims: tuple[str, ...]) -> dict:
    """Data variables over ``dims`` from per-case records in C order."""
    def grid(values, dtype):
        return np.array(values, dtype=dtype).reshape(shape)

    def number(value):
        return np.nan if value is None else float(value)

    out = {}
    for name, (unit, long_name) in FIGURES.items():
        out[name] = xr.Variable(dims, grid([number(r["figures"].get(name)) for r in records],
                                           float), {"units": unit, "long_name": long_name})
    for variable, (key, unit, long_name) in PER_AXLEBOX.items():
        per_box = [[number(((r["figures"].get("per_axlebox_figures") or {}).get(key) or {})
                           .get(b)) for b in AXLEBOXES] for r in records]
        if key == "max_roller_outer_force_N":  # also case files of earlier versions
            per_box = [[number((r["figures"].get("per_axlebox") or {}).get(b))
                        for b in AXLEBOXES] for r in records]
        out[variable] = xr.Variable(
            (*dims, "axlebox"), np.array(per_box, dtype=float).reshape(*shape, len(AXLEBOXES)),
            {"units": unit, "long_name": long_name})
    out["status"] = xr.Variable(dims, grid([r["status"] for r in records], object),
                                {"long_name": "case status: done, failed or pending"})
    out["error"] = xr.Variable(dims, grid([r["error"] for r in records], object),
                               {"long_name": "error of a failed case"})
    out["attempts"] = xr.Variable(dims, grid([r["attempts"] for r in records], np.int32),
                                  {"long_name": "attempts made (worker deaths count)"})
    out["compute_time_s"] = xr.Variable(dims, grid([r["compute_time_s"] for r in records],
                                                   float),
                                        {"units": "s", "long_name": "wall time of the run"})
    out["case_file"] = xr.Variable(dims, grid([r["file"] for r in records], object),
                                   {"long_name": "result file of the case, relative to the "
                                                 "sweep directory"})
    out.update(sweep_life_variables([r["figures"] for r in records], shape, dims))
    return out


def summary_dataset(sweep: Sweep, store: SweepDirectory) -> xr.Dataset:
    """The sweep summary: per-case figures with the sweep axes as dimensions (and the
    reference cases along 'reference', as variables named reference_*)."""
    dims = tuple(a.dimension for a in sweep.axes)
    records = {case.key: store.case_record(case) for case in sweep.unique_cases()}
    grid = [records[c.key] for c in sweep.grid_cases]
    coords = {a.dimension: (a.dimension, np.array(a.coordinates),
                            {"units": a.units, "field": a.field,
                             **({"display_unit": a.display_unit} if a.display_unit else {})})
              for a in sweep.axes}
    coords["axlebox"] = ("axlebox", np.array(AXLEBOXES, dtype=object))
    ds = xr.Dataset(_variables(grid, sweep.shape, dims), coords=coords)
    references = sweep.reference_cases
    if references:
        ref = _variables([records[c.key] for c in references], (len(references),),
                         ("reference",))
        for name, var in ref.items():
            ds[f"reference_{name}"] = var
        ds = ds.assign_coords(reference=("reference", np.array([c.reference for c in references],
                                                               dtype=object)))
    ds = add_sweep_life_ratios(ds, sweep.grid_cases, references)
    statuses = [r["status"] for r in records.values()]
    counts = {s: statuses.count(s) for s in ("done", "failed", "pending")}
    ds.attrs = {
        "title": f"axlebox sweep '{sweep.name}' summary",
        "description": sweep.description,
        "axlebox_format": SUMMARY_FORMAT,
        "sweep_name": sweep.name,
        "sweep_source": sweep.source,
        "sweep_toml": sweep.text,
        "cases_total": np.int32(len(records)),
        "cases_done": np.int32(counts["done"]),
        "cases_failed": np.int32(counts["failed"]),
        "cases_pending": np.int32(counts["pending"]),
        "complete": np.int8(counts["done"] == len(records)),
        "created_utc": _now(),
    }
    if counts["done"] < len(records):
        ds.attrs["incomplete_reason"] = (f"{counts['failed']} failed, {counts['pending']} "
                                         f"not run of {len(records)} cases")
    return ds


def read_summary(path: str | Path) -> xr.Dataset:
    """Open a sweep summary (a directory means its summary.nc) and load it."""
    path = Path(path)
    if path.is_dir():
        path = path / "summary.nc"
    if not path.is_file():
        raise InputError(f"sweep summary '{path}': no such file; allowed: DIR/summary.nc of "
                         "'axlebox sweep SWEEP.toml -o DIR'")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise InputError(f"sweep summary '{path}': not a readable NetCDF file ({exc})") from None
    if ds.attrs.get("axlebox_format") != SUMMARY_FORMAT:
        raise InputError(f"sweep summary '{path}': not a sweep summary (no attribute "
                         f"axlebox_format = '{SUMMARY_FORMAT}')")
    return ds


def _atomic_text(path: Path, text: str) -> Path:
    temporary = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        temporary.write_text(text)
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
    return path


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


__all__ = ["AXLEBOXES", "FIGURES", "JOURNAL_EVENTS", "PER_AXLEBOX", "SUMMARY_FORMAT", "SweepDirectory", "case_figures",
           "read_summary", "summary_dataset"]
