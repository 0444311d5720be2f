"""The result file's first piece, written with netCDF4 directly (resultfile.create_file),
is laid out exactly as xarray's to_netcdf (netCDF4 engine) lays out the same Dataset with
the same encoding: dimensions, variables, storage types, filters, chunks, attributes and
stored bytes, in the same order; read back by xarray, the two are identical.  One
exception: the time coordinate (no compression, no chunk length of its own) gets netCDF's
default chunk length for a record variable; xarray, writing each variable as soon as it is
defined, gets that default fitted to the records already written (create_file defines
everything first: a definition after data flushes, i.e. compresses, in the caller's
thread)."""

from __future__ import annotations

import netCDF4
import numpy as np
import pytest
import xarray as xr

from axlebox import resultfile
from axlebox.analysis import synthetic_result


def _layout(path) -> dict:
    """Everything about a NetCDF file but its HDF5 object addresses."""
    with netCDF4.Dataset(path) as nc:
        nc.set_auto_maskandscale(False)
        nc.set_auto_chartostring(False)
        dims = [(d.name, d.size, d.isunlimited()) for d in nc.dimensions.values()]
        variables = []
        for name, var in nc.variables.items():
            attrs = [(key, repr(var.getncattr(key))) for key in var.ncattrs()]
            filters = {k: v for k, v in var.filters().items() if v}
            variables.append((name, var.dimensions, var.dtype.str, var.chunking(), filters,
                              var.endian(), attrs, var[...].tobytes()))
        attrs = [(key, repr(nc.getncattr(key))) for key in nc.ncattrs()]
    return {"dims": dims, "variables": variables, "attrs": attrs}


@pytest.mark.parametrize("precision, compression", [("single", 1), ("double", 0),
                                                    ("single", 4)])
def test_first_piece_is_laid_out_as_xarray_would(tmp_path, precision, compression):
    ds = synthetic_result(duration=0.01)
    ds.attrs = {}
    attrs = {"title": "t", "format_version": np.int32(1), "complete": np.int8(0)}
    encoding = resultfile.netcdf_encoding(ds, precision, compression, time_chunk=64)
    reference = ds.copy()
    reference.attrs = attrs
    reference.to_netcdf(tmp_path / "xarray.nc", engine="netcdf4", format="NETCDF4",
                        encoding=encoding, unlimited_dims=["time"])
    with netCDF4.Dataset(tmp_path / "direct.nc", "w", format="NETCDF4") as nc:
        resultfile.create_file(nc, ds, encoding, attrs)
    direct, expected = _layout(tmp_path / "direct.nc"), _layout(tmp_path / "xarray.nc")
    assert direct["dims"] == expected["dims"]
    assert [v[0] for v in direct["variables"]] == [v[0] for v in expected["variables"]]
    for got, want in zip(direct["variables"], expected["variables"]):
        if got[0] == "time":  # chunk length aside (index 3): see the module's docstring
            assert got[:3] + got[4:] == want[:3] + want[4:]
            assert isinstance(got[3], list) and isinstance(want[3], list)  # both chunked
            continue
        assert got == want, got[0]
    assert direct["attrs"] == expected["attrs"]
    with xr.open_dataset(tmp_path / "direct.nc") as a, \
            xr.open_dataset(tmp_path / "xarray.nc") as b:
        xr.testing.assert_identical(a.load(), b.load())
    # single precision really stores float32; double the computed values bit for bit
    with xr.open_dataset(tmp_path / "direct.nc") as a:
        want = ds.displacement.values.astype(np.float32 if precision == "single" else float)
        assert a.displacement.values.tobytes() == want.astype(a.displacement.dtype).tobytes()


#: Pieces of a 200-sample record: the first (50) sets the HDF5 chunk length along time,
#: the others straddle chunk boundaries (87, 160, 161 are not multiples of 50), one
#: is a single sample, the last ends on no boundary (200 = 4 x 50 is one; 37 + 73 + 1 +
#: 39 samples follow the first).
PIECES = (50, 37, 73, 1, 39)


def _streamed(path, ds, flush_behind, precision="single"):
    with resultfile.ResultWriter(path, "[run]\n", "t", precision, 1,
                                 flush_behind=flush_behind) as writer:
        start = 0
        for n in PIECES:
            writer.append(ds.isel(time=slice(start, start + n)))
            start += n
        writer.finish()


def _without_creation_time(layout: dict) -> dict:
    return {**layout, "attrs": [a for a in layout["attrs"] if a[0] != "created_utc"]}


@pytest.mark.parametrize("precision", ["single", "double"])
def test_flushing_behind_writes_the_file_written_in_line(tmp_path, precision):
    """The flush in another thread (whole chunks only, the rest held for the next piece)
    gives the same file as writing each piece in line: every variable, its chunks,
    filters, attributes and stored bytes (the created time aside)."""
    ds = synthetic_result(duration=0.02)
    assert ds.sizes["time"] == sum(PIECES)
    _streamed(tmp_path / "inline.nc", ds, flush_behind=False, precision=precision)
    _streamed(tmp_path / "behind.nc", ds, flush_behind=True, precision=precision)
    inline = _without_creation_time(_layout(tmp_path / "inline.nc"))
    behind = _without_creation_time(_layout(tmp_path / "behind.nc"))
    assert behind["dims"] == inline["dims"]
    for got, want in zip(behind["variables"], inline["variables"], strict=True):
        assert got == want, got[0]
    assert behind["attrs"] == inline["attrs"]
    with netCDF4.Dataset(tmp_path / "behind.nc") as nc:
        assert nc.variables["roller_outer_force"].chunking()[0] == PIECES[0]
        assert nc.dimensions["time"].size == sum(PIECES)


class _FailingSync:
    """A netCDF4 Dataset whose flush fails (a full disk), all else passed through."""

    def __init__(self, nc):
        self._nc = nc

    def sync(self):
        raise OSError(28, "No space left on device")

    def __getattr__(self, name):
        return getattr(self._nc, name)


def test_a_failed_flush_behind_is_raised_by_the_next_call_and_leaves_nothing(tmp_path):
    ds = synthetic_result(duration=0.02)
    with pytest.raises(OSError, match="No space left"):
        with resultfile.ResultWriter(tmp_path / "out.nc", "[run]\n", flush_behind=True) \
                as writer:
            writer.append(ds.isel(time=slice(0, 50)))
            writer._join_flush()
            writer._nc = _FailingSync(writer._nc)
            writer.append(ds.isel(time=slice(50, 100)))  # flushes behind: fails there
            writer._join_flush()
            assert writer._flush_error is not None  # held until the writer is called again
            writer.finish()
    assert list(tmp_path.iterdir()) == []
