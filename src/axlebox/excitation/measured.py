"""Measured wheel out-of-roundness from CSV: read, validate, resample, write (docs/model.md sec. 6).

File format (comma-separated, '#' starts a comment line, one header line)::

    # wheel 1L, trailer car 3, measured 2018-05-02
    angle_deg,radius_deviation_um
    0.0,12.3
    0.125,12.9
    ...

First column: the position around the circumference, one of ``angle_deg``,
``angle_rad``, ``arc_length_mm``, ``arc_length_m`` (arc length s along the running
circle, angle = s / R0).  Second column: the measured radius deviation r - R0, one of
``radius_deviation_um``, ``radius_deviation_mm``, ``radius_deviation_m`` (positive
where the wheel is larger than nominal; axlebox's Delta r = R0 - r is its negative).

Checks (each failure is an :class:`InputError` naming the file, line or column, the value
and what is allowed): two numeric columns; positions strictly increasing; one
revolution covered (the gap to close the circle at most 1.5 sample pitches; a closing
sample at 360 deg is dropped; more than one revolution is refused); deviations finite
and small against R0.  The samples are resampled onto a uniform grid by a periodic cubic
spline (scipy), the form the compiled kernel interpolates.
"""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np

from axlebox.errors import InputError
from axlebox.excitation.wheel import MAX_RELATIVE_DEVIATION, OutOfRoundWheel

POSITION_COLUMNS = {"angle_deg": ("angle", math.pi / 180), "angle_rad": ("angle", 1.0),
                    "arc_length_mm": ("arc", 1e-3), "arc_length_m": ("arc", 1.0)}
DEVIATION_COLUMNS = {"radius_deviation_um": 1e-6, "radius_deviation_mm": 1e-3,
                     "radius_deviation_m": 1.0}
MIN_SAMPLES = 16


def read_csv_table(text: str, origin: str, n_columns: int, header_hint: str,
                   columns_hint: str, finite: bool = False
                   ) -> tuple[int, list[str], np.ndarray, list[int]]:
    """A comma-separated table: '#' comments and blank lines skipped, a header row, then rows
    of ``n_columns`` numbers (``finite``: refuse inf and NaN).  Returns the header's line
    number, its names (lower case), the data (rows, n_columns) and each row's line number.
    Errors name the line and say what is expected (``header_hint``: an example header,
    ``columns_hint``: what the columns are)."""
    lines = [(i + 1, line.strip()) for i, line in enumerate(text.splitlines())]
    lines = [(n, line) for n, line in lines if line and not line.startswith("#")]
    if not lines:
        raise InputError(f"{origin}: empty file; expected a header {header_hint}")
    header_line, header = lines[0]
    names = [h.strip().lower() for h in header.split(",")]
    if len(names) != n_columns:
        raise InputError(f"{origin}: line {header_line}: header has {len(names)} columns, "
                         f"need {n_columns} ({columns_hint})")
    rows = []
    for n, line in lines[1:]:
        cells = line.split(",")
        if len(cells) != n_columns:
            raise InputError(f"{origin}: line {n}: {len(cells)} values, need {n_columns}")
        try:
            rows.append([float(v) for v in cells])
        except ValueError:
            raise InputError(f"{origin}: line {n}: '{line}' is not {n_columns} numbers") \
                from None
        if finite and not all(math.isfinite(v) for v in rows[-1]):
            raise InputError(f"{origin}: line {n}: '{line}' has a non-finite value")
    return (header_line, names, np.array(rows, dtype=float).reshape(-1, n_columns),
            [n for n, _ in lines[1:]])


def _parse(text: str, origin: str) -> tuple[str, str, np.ndarray]:
    _, names, data, _ = read_csv_table(
        text, origin, 2, "'angle_deg,radius_deviation_um' (or similar) and data rows",
        "position, radius deviation")
    if names[0] not in POSITION_COLUMNS:
        raise InputError(f"{origin}: first column '{names[0]}': allowed "
                         f"{', '.join(POSITION_COLUMNS)}")
    if names[1] not in DEVIATION_COLUMNS:
        raise InputError(f"{origin}: second column '{names[1]}': allowed "
                         f"{', '.join(DEVIATION_COLUMNS)}")
    return names[0], names[1], data


def samples_to_angle(position: np.ndarray, column: str, nominal_radius: float) -> np.ndarray:
    kind, factor = POSITION_COLUMNS[column]
    value = position * factor
    return value / nominal_radius if kind == "arc" else value


def validated_revolution(angle, deviation, nominal_radius: float,
                         origin: str = "radius deviation") -> tuple[np.ndarray, np.ndarray]:
    """Check angles [rad] and deviations [m] of one revolution; drop a closing sample."""
    angle = np.asarray(angle, dtype=float)
    deviation = np.asarray(deviation, dtype=float)
    if angle.size < MIN_SAMPLES:
        raise InputError(f"{origin}: {angle.size} samples; need at least {MIN_SAMPLES} "
                         "around one revolution")
    bad = np.flatnonzero(~(np.isfinite(angle) & np.isfinite(deviation)))
    if bad.size:
        raise InputError(f"{origin}: sample {bad[0] + 1} is not finite "
                         f"({angle[bad[0]]}, {deviation[bad[0]]})")
    steps = np.diff(angle)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise InputError(f"{origin}: positions must increase strictly (monotonic); sample "
                         f"{i + 2} at {math.degrees(angle[i + 1]):.6g} deg follows "
                         f"{math.degrees(angle[i]):.6g} deg")
    span = angle[-1] - angle[0]
    if span > 2 * math.pi * (1 + 1e-9):
        raise InputError(f"{origin}: samples span {math.degrees(span):.6g} deg; allowed: one "
                         "revolution (at most 360 deg)")
    if span >= 2 * math.pi * (1 - 1e-9):  # a closing sample at 360 deg repeats the first
        angle, deviation = angle[:-1], deviation[:-1]
        steps = np.diff(angle)
        span = angle[-1] - angle[0]
    gap = 2 * math.pi - span
    if gap > 1.5 * steps.max():
        raise InputError(f"{origin}: samples cover {math.degrees(span):.6g} deg, the gap of "
                         f"{math.degrees(gap):.6g} deg exceeds 1.5 sample pitches; allowed: "
                         "a full revolution")
    peak = float(np.max(np.abs(deviation)))
    limit = MAX_RELATIVE_DEVIATION * nominal_radius
    if peak > limit:
        raise InputError(f"{origin}: radius deviation amplitude {peak * 1e3:.4g} mm not small "
                         f"against R0 = {nominal_radius * 1e3:.4g} mm; allowed: at most "
                         f"{limit * 1e3:.4g} mm ({MAX_RELATIVE_DEVIATION:g} R0)")
    return angle, deviation


def resample_periodic(angle, values, n: int) -> np.ndarray:
    """Values at 2 pi j / n (j = 0..n-1) by a periodic cubic spline through the samples."""
    if n < 8:
        raise InputError(f"resample size = {n}: must be >= 8")
    import scipy.interpolate  # here, not at module level: off the run's path (~20 ms of imports)

    a = np.append(angle, angle[0] + 2 * math.pi)
    v = np.append(values, values[0])
    spline = scipy.interpolate.CubicSpline(a, v, bc_type="periodic")
    grid = 2 * math.pi * np.arange(n) / n
    return spline(angle[0] + np.mod(grid - angle[0], 2 * math.pi))


def wheel_from_samples(angle, radius_deviation, nominal_radius: float = 0.46,
                       resample: int | None = None, label: str = "measured",
                       origin: str = "radius deviation") -> OutOfRoundWheel:
    """A wheel from measured r - R0 [m] at angles [rad] covering one revolution.

    Resampled to ``resample`` uniform points (default: as many as given).
    """
    angle, deviation = validated_revolution(angle, radius_deviation, nominal_radius, origin)
    n = angle.size if resample is None else int(resample)
    delta_r = -resample_periodic(angle, deviation, n)  # Delta r = R0 - r
    return OutOfRoundWheel(nominal_radius, (), delta_r, label)


def read_wheel_csv(path: str | Path, nominal_radius: float = 0.46,
                   resample: int | None = None) -> OutOfRoundWheel:
    """Read a measured radius deviation CSV (format in the module docstring)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(f"wheel out-of-roundness file '{path}': cannot be read "
                         f"({exc.strerror})") from None
    return parse_wheel_csv(text, nominal_radius, resample, origin=str(path))


def parse_wheel_csv(text: str, nominal_radius: float = 0.46, resample: int | None = None,
                    origin: str = "wheel CSV") -> OutOfRoundWheel:
    pos_col, dev_col, data = _parse(text, origin)
    angle = samples_to_angle(data[:, 0], pos_col, nominal_radius)
    deviation = data[:, 1] * DEVIATION_COLUMNS[dev_col]
    return wheel_from_samples(angle, deviation, nominal_radius, resample,
                              label=f"measured ({origin})", origin=origin)


def wheel_csv_text(wheel: OutOfRoundWheel, samples: int | None = None,
                   unit: str = "um") -> str:
    """CSV text of a wheel's radius deviation r - R0 on a uniform grid (angle in deg)."""
    column = f"radius_deviation_{unit}"
    if column not in DEVIATION_COLUMNS:
        raise InputError(f"unit '{unit}': allowed um, mm, m")
    n = samples or (wheel.table.size if wheel.table is not None else 1024)
    angle = 2 * np.pi * np.arange(n) / n
    deviation = -wheel.delta_r(angle) / DEVIATION_COLUMNS[column]
    buf = io.StringIO()
    buf.write(f"# {wheel.label or 'wheel'}; R0 = {wheel.nominal_radius} m; "
              "radius deviation = r - R0\n")
    buf.write(f"angle_deg,{column}\n")
    for a, d in zip(np.degrees(angle), deviation):
        buf.write(f"{a:.12g},{d:.12g}\n")
    return buf.getvalue()


def write_wheel_csv(wheel: OutOfRoundWheel, path: str | Path, samples: int | None = None,
                    unit: str = "um") -> Path:
    path = Path(path)
    path.write_text(wheel_csv_text(wheel, samples, unit))
    return path
