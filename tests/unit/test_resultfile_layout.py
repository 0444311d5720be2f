"""The result file's first piece, written with netCDF4 directly (resultfile.create_file),
is laid out exactly as xarray's to_netcdf (netCDF4 engine) lays out the same Dataset with
the same encoding: dimensions, variables, storage types, filters, chunks, attributes and
stored bytes, in the same order; read back by xarray, the two are identical."""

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
        assert got == want, got[0]
    assert direct["attrs"] == expected["attrs"]
    with xr.open_dataset(tmp_path / "direct.nc") as a, \
            xr.open_dataset(tmp_path / "xarray.nc") as b:
        xr.testing.assert_identical(a.load(), b.load())
    # single precision really stores float32; double the computed values bit for bit
    with xr.open_dataset(tmp_path / "direct.nc") as a:
        want = ds.displacement.values.astype(np.float32 if precision == "single" else float)
        assert a.displacement.values.tobytes() == want.astype(a.displacement.dtype).tobytes()
