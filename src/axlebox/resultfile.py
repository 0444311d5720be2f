"""Result files: one NetCDF-4 file per run, written so that a file that looks complete is.

A result file holds the Dataset of :mod:`axlebox.results` (units and long names on every
variable) plus global attributes:

- ``axlebox_format`` = ``"axlebox-result"`` and ``axlebox_format_version``: marks our files;
- ``complete`` = 1 only once the whole file has been written (0 otherwise);
- ``scenario_toml``: the fully resolved scenario (every parameter value with its unit and
  source), from which the run can be repeated exactly (:func:`scenario_from_result`);
- ``axlebox_version``, ``created_utc``, ``title``.

Writing (:func:`write_result`) goes to a temporary name in the target directory
(``.NAME.tmp-PID``) with ``complete`` = 0; only after the data are on disk is the flag set
to 1 and the file renamed to its final name (an atomic ``os.replace`` on one file
system).  An interruption at any point leaves either the previous file, nothing, or a
temporary file marked incomplete under a name that is not the requested one; the
temporary file is removed on any Python-level exception, KeyboardInterrupt included.

Files are readable by xarray, ``ncdump`` and MATLAB (``ncread``/``ncinfo``): the engine is
netCDF4 (HDF5-based NetCDF-4), strings are stored as NetCDF character arrays.
"""

from __future__ import annotations

import contextlib
import datetime
import json
import os
import signal
import threading
from pathlib import Path

import netCDF4
import numpy as np
import xarray as xr

from axlebox import __version__
from axlebox.errors import InputError

FORMAT_NAME = "axlebox-result"
FORMAT_VERSION = 1
#: Where the resolved scenario is stored (TOML text).
SCENARIO_ATTR = "scenario_toml"


def check_writable(path: str | Path) -> Path:
    """Refuse, before a run starts, an output path whose directory cannot take the file.

    Creates and removes a probe file in the directory (``os.access`` alone misjudges
    read-only mounts and root).  Returns the path as given.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise InputError(f"output file '{path}': is a directory; allowed: a file name, "
                         "e.g. results.nc")
    if not directory.is_dir():
        what = "is not a directory" if directory.exists() else "does not exist"
        raise InputError(f"output file '{path}': directory '{directory}' {what}; allowed: "
                         "a file in an existing, writable directory")
    probe = directory / f".{path.name}.probe-{os.getpid()}"
    try:
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"output file '{path}': directory '{directory}' is not writable "
                         f"({exc.strerror}); allowed: a file in a writable directory") from None
    return path


def result_attributes(scenario_toml: str, title: str = "") -> dict:
    """The global attributes of a result file (``complete`` is set by the writer)."""
    return {
        "title": title or "axlebox simulation result",
        "axlebox_format": FORMAT_NAME,
        "axlebox_format_version": np.int32(FORMAT_VERSION),
        "axlebox_version": __version__,
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        SCENARIO_ATTR: scenario_toml,
        "source": "axlebox (vehicle-track coupled dynamics with per-roller axle-box bearings)",
    }


#: Storage precision of the result variables: ``single`` (float32, 7 significant digits,
#: the default: a tenth of the stepping time to write, see ARCHITECTURE.md "Result files")
#: or ``double`` (float64, the computed values bit for bit).  The time coordinate is
#: always float64.
STORAGE_DTYPES = {"single": "float32", "double": "float64"}


def netcdf_encoding(ds: xr.Dataset, precision: str = "double", compression: int = 1,
                    time_chunk: int | None = None) -> dict:
    """zlib compression (level ``compression``, 0 = none, with byte shuffle) for numeric
    data stored in ``precision``; strings as character arrays (MATLAB).  ``time_chunk``
    sets the HDF5 chunk length along time (whole extent in the other dimensions)."""
    if precision not in STORAGE_DTYPES:
        raise InputError(f"output precision = '{precision}': allowed: "
                         f"{', '.join(STORAGE_DTYPES)}")
    if not (isinstance(compression, int) and 0 <= compression <= 9):
        raise InputError(f"output compression = {compression!r}: allowed: an integer 0 "
                         "(none) to 9 (smallest file)")
    encoding = {}
    for name, var in ds.variables.items():
        if var.dtype.kind in "OUS":
            encoding[name] = {"dtype": "S1"}
        elif var.dtype.kind == "f" and var.ndim > 0 and name not in ds.coords:
            enc = {"dtype": STORAGE_DTYPES[precision]}
            if compression > 0:
                enc.update(zlib=True, complevel=compression, shuffle=True)
            if time_chunk is not None and "time" in var.dims:
                enc["chunksizes"] = tuple(time_chunk if d == "time" else ds.sizes[d]
                                          for d in var.dims)
            encoding[name] = enc
    return encoding


def create_file(nc: netCDF4.Dataset, ds: xr.Dataset, encoding: dict, attrs: dict) -> None:
    """Define and write ``ds`` in the empty, open file ``nc`` as xarray's ``to_netcdf``
    (netCDF4 engine) would with ``encoding`` and ``time`` unlimited: the same dimensions,
    variables, attributes (``_FillValue`` NaN on floats, ``coordinates`` naming the
    non-dimension coordinates a variable shares dimensions with, strings as UTF-8
    character arrays along ``stringN``), storage types, filters and chunks, in the same
    order.  Done here with netCDF4 directly because ``to_netcdf`` imports dask.distributed
    to look for a scheduler, 0.2-0.4 s of a run."""
    for dim, size in ds.sizes.items():
        nc.createDimension(dim, None if dim == "time" else size)
    auxiliary = [name for name in ds.coords if name not in ds.dims]
    for name, var in ds.variables.items():
        enc = encoding.get(name, {})
        var_attrs = dict(var.attrs)
        shared = [c for c in auxiliary if c != name and name not in ds.coords
                  and set(ds[c].dims) <= set(var.dims)]
        if shared:
            var_attrs["coordinates"] = " ".join(shared)
        if var.dtype.kind in "OUS":
            _create_strings(nc, name, var, var_attrs)
            continue
        dtype = np.dtype(enc.get("dtype", var.dtype))
        fill = {"fill_value": dtype.type(np.nan)} if dtype.kind == "f" else {}
        created = nc.createVariable(name, dtype, var.dims, zlib=enc.get("zlib", False),
                                    complevel=enc.get("complevel", 4),
                                    shuffle=enc.get("shuffle", False),
                                    chunksizes=enc.get("chunksizes"), **fill)
        created.setncatts(var_attrs)
        created[...] = var.values.astype(dtype, copy=False)
    nc.setncatts(attrs)


def _create_strings(nc: netCDF4.Dataset, name: str, var: xr.Variable, attrs: dict) -> None:
    """A string variable as xarray stores it: UTF-8 bytes in a character array along a
    ``stringN`` dimension (N the longest), marked ``_Encoding = "utf-8"``."""
    encoded = np.array([str(v).encode("utf-8") for v in var.values.ravel()], dtype=bytes)
    width = max(1, encoded.dtype.itemsize)
    string_dim = f"string{width}"
    if string_dim not in nc.dimensions:
        nc.createDimension(string_dim, width)
    created = nc.createVariable(name, "S1", (*var.dims, string_dim))
    created.set_auto_chartostring(False)
    created.setncatts({**attrs, "_Encoding": "utf-8"})
    chars = netCDF4.stringtochar(encoded.astype(f"S{width}"))
    created[...] = chars.reshape(*var.shape, width)


def _netcdf_attribute(value):
    """A global attribute as NetCDF can store it (bool -> 0/1, containers -> JSON text)."""
    if isinstance(value, bool | np.bool_):
        return np.int8(value)
    if isinstance(value, dict | list | tuple):
        return json.dumps(value, default=str)
    return value


def write_result(ds: xr.Dataset, path: str | Path, scenario, title: str = "",
                 complete: bool = True, note: str = "", precision: str = "double",
                 compression: int = 1) -> Path:
    """Write ``ds`` to ``path`` by way of a temporary file and an atomic rename.

    ``scenario`` is the :class:`~axlebox.scenario.Scenario` of the run or its resolved
    TOML text (:meth:`~axlebox.scenario.Scenario.resolved_toml`).  ``complete=False``
    writes a file flagged partial (``complete`` = 0, ``note`` in the attribute
    ``incomplete_reason``): readers refuse it unless asked for partial data.
    """
    with ResultWriter(path, scenario, title, precision, compression) as writer:
        writer.append(ds)
        writer.finish(complete=complete, note=note)
    return Path(path)


#: The interrupts a write of the result file holds off: Ctrl-C and SIGTERM (``kill``, a
#: batch system's time limit; the CLI turns it into KeyboardInterrupt).
DEFERRED_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def interrupts_deferred():
    """Ctrl-C and SIGTERM wait until the block is done, then act as usual.

    An interrupt must never land inside xarray, netCDF4 or HDF5 in the middle of a write:
    a KeyboardInterrupt raised in xarray's lock handling leaves its (non-reentrant) file
    lock held, and the ``store.close()`` of its own cleanup then waits on that lock
    forever (seen: a streaming ``axlebox run`` hung after SIGTERM, main thread in
    ``CombinedLock.acquire`` under ``CachingFileManager.close`` in ``to_netcdf``).

    Python runs signal handlers in the main thread whichever thread the kernel hands the
    signal to, and a signal blocked in the main thread goes to another one (OpenBLAS's
    thread pool, numba's workers): blocking it with ``pthread_sigmask`` defers nothing.
    So for the block the Python handlers of these signals are replaced by one that only
    notes the signal; once the handlers are back, each noted signal is raised again and
    reaches the handler it would have reached.  Only the main thread can set handlers:
    elsewhere, and for a signal without a Python handler (default action, ignored),
    nothing is deferred."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[int] = []

    def note(signum, frame):
        if signum not in noted:
            noted.append(signum)

    replaced: dict[int, object] = {}
    try:
        for signum in DEFERRED_SIGNALS:
            if callable(signal.getsignal(signum)):
                replaced[signum] = signal.signal(signum, note)
        yield
    finally:
        _restore_handlers(replaced)
        for signum in noted:
            signal.raise_signal(signum)


def _restore_handlers(replaced: dict) -> None:
    """Put the replaced signal handlers back, every one even if a handler put back
    before it raises (a signal the C level caught but Python has not run yet runs the
    handler in place at that moment)."""
    if not replaced:
        return
    signum, handler = replaced.popitem()
    try:
        _restore_handlers(replaced)
    finally:
        signal.signal(signum, handler)


class ResultWriter:
    """A result file written in pieces along time, as the run goes (streamed outputs).

    The first :meth:`append` creates the file (``time`` unlimited) under a temporary name
    in the target directory, with ``complete`` = 0; later ones extend it along time.
    :meth:`finish` writes the last global attributes, sets ``complete`` = 1 (or records
    why the file is partial) and renames the file atomically to its final name, which is
    ``path`` for a complete file.  Leaving the ``with`` block without :meth:`finish`
    (an exception, Ctrl-C) removes the temporary file: nothing that reads as complete is
    ever left behind.  Memory use is that of one piece.  Ctrl-C and SIGTERM wait while
    the file is written, finished or removed (:func:`interrupts_deferred`).
    """

    def __init__(self, path: str | Path, scenario, title: str = "", precision: str = "double",
                 compression: int = 1):
        self.path = check_writable(path)
        self.scenario_toml = scenario if isinstance(scenario, str) else scenario.resolved_toml()
        self.title = title
        self.precision = precision
        self.compression = compression
        netcdf_encoding(xr.Dataset(), precision, compression)  # refuse bad settings now
        self.temporary = self.path.with_name(f".{self.path.name}.tmp-{os.getpid()}")
        self.samples = 0
        self._nc: netCDF4.Dataset | None = None
        self._streamed: list[str] = []

    def __enter__(self) -> ResultWriter:
        return self

    def __exit__(self, *exc) -> None:
        with interrupts_deferred():  # an interrupt now would leave the file behind
            self.close()
            if self.temporary.exists():
                self.temporary.unlink()

    def close(self) -> None:
        if self._nc is not None:
            self._nc.close()
            self._nc = None

    def append(self, ds: xr.Dataset) -> None:
        """Add the samples of ``ds`` (same variables as the first piece) along time."""
        with interrupts_deferred():
            if self._nc is None:
                self._create(ds)
            else:
                n = ds.sizes["time"]
                for name in self._streamed:
                    self._nc.variables[name][self.samples:self.samples + n] = ds[name].values
                self.samples += n

    def _create(self, ds: xr.Dataset) -> None:
        own = {key: _netcdf_attribute(v) for key, v in ds.attrs.items() if v is not None}
        attrs = {**own, **result_attributes(self.scenario_toml, self.title),
                 "complete": np.int8(0)}
        chunk = max(1, min(ds.sizes.get("time", 1), 4096))
        encoding = netcdf_encoding(ds, self.precision, self.compression, time_chunk=chunk)
        try:
            self._nc = netCDF4.Dataset(self.temporary, "w", format="NETCDF4")
        except OSError as exc:
            raise InputError(f"output file '{self.path}': cannot be written ({exc})") from None
        self._nc.set_auto_mask(False)
        create_file(self._nc, ds, encoding, attrs)
        self._streamed = [name for name, var in ds.variables.items() if "time" in var.dims]
        for name in self._streamed:  # a small chunk cache per variable: memory flat in run
            self._limit_chunk_cache(self._nc.variables[name])  # length (HDF5 keeps up to
            # 64 MB of chunks per variable by default, 1.5 GB for a full result)
        self.samples = ds.sizes.get("time", 0)

    @staticmethod
    def _limit_chunk_cache(variable) -> None:
        """Room for three chunks of ``variable`` (at least 1 MB): the chunk being filled,
        the one a piece may straddle into, and one more."""
        chunking = variable.chunking()
        if not isinstance(chunking, list):  # contiguous: no chunk cache
            return
        chunk_bytes = int(np.prod(chunking)) * variable.dtype.itemsize
        variable.set_var_chunk_cache(size=max(2**20, 3 * chunk_bytes), nelems=31,
                                     preemption=1.0)

    def finish(self, complete: bool = True, note: str = "", attrs: dict | None = None,
               path: str | Path | None = None) -> Path:
        """Close the file with ``attrs`` added, flagged complete (or partial with ``note``),
        and rename it to ``path`` (default: the path given at the start)."""
        if self._nc is None:
            raise ValueError("ResultWriter.finish: nothing was appended")
        with interrupts_deferred():
            for key, value in (attrs or {}).items():
                if value is not None:
                    self._nc.setncattr(key, _netcdf_attribute(value))
            if not complete:
                self._nc.setncattr("incomplete_reason", note or "run did not finish")
            self._nc.sync()
            if complete:  # the flag is set only after the data are on disk
                self._nc.setncattr("complete", np.int8(1))
            self.close()
            final = Path(path) if path is not None else self.path
            os.replace(self.temporary, final)
            return final


def _open(path: Path) -> xr.Dataset:
    if not path.is_file():
        raise InputError(f"result file '{path}': no such file")
    try:
        return xr.open_dataset(path, engine="netcdf4")
    except (OSError, ValueError) as exc:
        raise InputError(f"result file '{path}': not a readable NetCDF file ({exc})") from None


def is_complete(ds: xr.Dataset) -> bool:
    return int(ds.attrs.get("complete", 0)) == 1


def read_result(path: str | Path, allow_partial: bool = False) -> xr.Dataset:
    """Open an axlebox result file (lazily; load what you need).

    Refuses a file that is not an axlebox result, and a partial one unless
    ``allow_partial`` (then ``ds.attrs['complete']`` tells).
    """
    path = Path(path)
    ds = _open(path)
    if ds.attrs.get("axlebox_format") != FORMAT_NAME:
        ds.close()
        raise InputError(f"result file '{path}': not an axlebox result file (no attribute "
                         f"axlebox_format = '{FORMAT_NAME}'); allowed: a file written by "
                         "'axlebox run'")
    if not is_complete(ds) and not allow_partial:
        reason = ds.attrs.get("incomplete_reason", "run did not finish")
        ds.close()
        raise InputError(f"result file '{path}': marked partial (complete = 0: {reason}); "
                         "allowed: a complete result, rerun the scenario")
    return ds


def scenario_toml_of(path: str | Path) -> str:
    """The resolved scenario TOML embedded in a result file."""
    with read_result(path, allow_partial=True) as ds:
        text = ds.attrs.get(SCENARIO_ATTR)
    if not text:
        raise InputError(f"result file '{path}': holds no embedded scenario "
                         f"(attribute '{SCENARIO_ATTR}')")
    return str(text)


def scenario_from_result(path: str | Path):
    """The :class:`~axlebox.scenario.Scenario` embedded in a result file."""
    from axlebox.scenario import scenario_from_toml

    return scenario_from_toml(scenario_toml_of(path), origin=f"{path} (embedded scenario)")


__all__ = ["DEFERRED_SIGNALS", "FORMAT_NAME", "ResultWriter", "SCENARIO_ATTR", "STORAGE_DTYPES",
           "check_writable", "interrupts_deferred", "is_complete", "read_result", "result_attributes",
           "scenario_from_result", "scenario_toml_of", "write_result"]
