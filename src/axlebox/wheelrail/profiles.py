"""Wheel and rail profiles: reading, validation and smoothing (docs/model.md sec. 5).

Two file formats are read:

- SIMPACK profile text (``.prw`` wheel, ``.prr`` rail): ``key = value`` options inside
  ``header`` and ``spline`` sections and a ``point.begin`` ... ``point.end`` block of
  ``y z [weight]`` lines; ``!`` starts a comment (a commented-out point is not a point).
  The spline-section options are applied in the order of the file's own numbering
  (point.dist.min, shift, rotate, bound.y, bound.z clip, mirror.y, mirror.z, inversion,
  unit factor), as CONTACT's reader does.
- CSV: a header line, then ``y, z`` in **mm** (comma, semicolon, tab or blank
  separated).

Profile coordinates after reading (both kinds, SIMPACK/CONTACT convention): ``y`` lateral,
positive towards the **field side** (outside of the track), ``z`` vertical, positive
**downwards**, in metres.  This is a right-hand wheel or rail; the left one is its mirror
image.  For a wheel, ``z`` is measured down from the nominal rolling circle, so the
rolling radius at ``y`` is ``R0 + z(y)``.  Points are stored in ascending ``y``.

Smoothing: a parametric smoothing spline (quintic, in chord length) through the points,
whose second derivative (curvature) is continuous; ``smoothing`` is the allowed RMS
deviation of the spline from the points.  :meth:`Profile.sample` resamples it at a
uniform arc-length step with slope angle and signed curvature.
"""

from __future__ import annotations

import dataclasses
import math
import re
from importlib import resources
from pathlib import Path

import numpy as np

from axlebox.errors import InputError

#: Bundled profiles by name (``axlebox.data/profiles``).
BUNDLED_PROFILES = {
    "S1002": ("S1002_manchester.prw", "wheel"),
    "UIC60-1in40": ("UIC60_manchester_1in40.prr", "rail"),
}
DEFAULT_WHEEL = "S1002"
DEFAULT_RAIL = "UIC60-1in40"

#: Fewest points a profile may have.
MIN_POINTS = 20
#: Sane lateral extent of a profile [m]: a rail head or wheel tread is 30-200 mm wide.
MIN_WIDTH = 0.02
MAX_WIDTH = 0.30
#: Sane vertical extent [m].
MAX_HEIGHT = 0.10
#: Default smoothing: allowed RMS deviation of the spline from the points [m].
DEFAULT_SMOOTHING = 5e-6


@dataclasses.dataclass(frozen=True)
class ProfileSamples:
    """A smoothed profile resampled at a uniform arc-length step (all SI).

    ``y``, ``z`` position; ``slope`` dz/dy; ``angle`` = atan(dz/dy); ``curvature`` the
    signed curvature d(angle)/ds with s along increasing y (positive where the curve
    is convex towards -z, i.e. a rail crown; a wheel tread that bulges towards the rail
    has negative values here).
    """

    y: np.ndarray
    z: np.ndarray
    slope: np.ndarray
    angle: np.ndarray
    curvature: np.ndarray


@dataclasses.dataclass(frozen=True)
class Profile:
    """A validated wheel or rail profile in profile coordinates (m; y field side, z down)."""

    name: str
    kind: str  # "wheel" or "rail"
    y: np.ndarray  # raw points after the file's options, ascending y [m]
    z: np.ndarray
    origin: str
    comment: str = ""
    smoothing: float = DEFAULT_SMOOTHING

    def __post_init__(self):
        validate_points(self.y, self.z, f"{self.kind} profile '{self.origin}'")

    @property
    def y_range(self) -> tuple[float, float]:
        return float(self.y[0]), float(self.y[-1])

    def spline(self):
        """(tck, u) of the parametric smoothing spline (chord-length parameter in m)."""
        return _smoothing_spline(self.y, self.z, self.smoothing)

    def sample(self, step: float = 5e-5) -> ProfileSamples:
        """Resample the smoothed profile at about ``step`` [m] of arc length."""
        return _sample(self.y.tobytes(), self.z.tobytes(), self.smoothing, step)

    def deviation(self) -> float:
        """RMS distance of the smoothed spline from the points [m] (at the points)."""
        from scipy import interpolate  # here, not at module level: off the run's path (~20 ms of imports)

        tck, u = self.spline()
        ys, zs = interpolate.splev(u, tck)
        return float(np.sqrt(np.mean((ys - self.y) ** 2 + (zs - self.z) ** 2)))


def validate_points(y: np.ndarray, z: np.ndarray, where: str) -> None:
    """Check a point list: enough points, finite, strictly ascending y, sane extent (m)."""
    if y.ndim != 1 or y.shape != z.shape:
        raise InputError(f"{where}: y and z must be 1-D arrays of equal length")
    if y.size < MIN_POINTS:
        raise InputError(f"{where}: {y.size} points; a profile needs at least {MIN_POINTS}")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise InputError(f"{where}: non-finite coordinates (NaN or inf)")
    dy = np.diff(y)
    bad = np.flatnonzero(dy <= 0)
    if bad.size:
        i = int(bad[0])
        kind = "duplicated" if dy[i] == 0 else "reversed"
        raise InputError(
            f"{where}: {kind} abscissa at points {i + 1} and {i + 2} "
            f"(y = {y[i] * 1e3:.6g} mm then {y[i + 1] * 1e3:.6g} mm); the lateral "
            "coordinate must be strictly monotonic (a profile is a function z(y))")
    width = y[-1] - y[0]
    height = float(np.ptp(z))
    if width < MIN_WIDTH or width > MAX_WIDTH or height > MAX_HEIGHT:
        raise InputError(
            f"{where}: the profile is {width * 1e3:.4g} mm wide and {height * 1e3:.4g} mm "
            f"high; a wheel or rail profile is {MIN_WIDTH * 1e3:g}-{MAX_WIDTH * 1e3:g} mm wide "
            f"and at most {MAX_HEIGHT * 1e3:g} mm high: check the length unit (CSV files are "
            "in mm; SIMPACK files state units.len.f)")


# --------------------------------------------------------------------------- reading


def read_profile(path: str | Path, kind: str | None = None,
                 smoothing: float = DEFAULT_SMOOTHING) -> Profile:
    """Read a SIMPACK ``.prw``/``.prr`` or CSV profile file; ``kind`` 'wheel' or 'rail'.

    For SIMPACK files the kind is taken from the header's ``type`` when not given, and a
    mismatch with ``kind`` is an error.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"profile file '{path}': no such file")
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except UnicodeDecodeError:
        raise InputError(f"profile file '{path}': not a text file") from None
    except OSError as exc:
        raise InputError(f"profile file '{path}': cannot be read ({exc.strerror})") from None
    suffix = path.suffix.lower()
    if suffix in (".prw", ".prr") or "point.begin" in text:
        y, z, file_kind, comment = parse_simpack(text, str(path))
        if file_kind is None:
            file_kind = {".prw": "wheel", ".prr": "rail"}.get(suffix)
        if kind is not None and file_kind is not None and kind != file_kind:
            raise InputError(f"profile file '{path}': is a {file_kind} profile "
                             f"(header type), but a {kind} profile is needed here")
        kind = kind or file_kind
    else:
        y, z = parse_csv(text, str(path))
        comment = ""
    if kind not in ("wheel", "rail"):
        raise InputError(f"profile file '{path}': say whether it is a wheel or a rail profile")
    if y.size >= 2 and y[0] > y[-1]:  # descending as stored: keep the ascending copy
        y, z = y[::-1], z[::-1]
    return Profile(path.stem, kind, np.ascontiguousarray(y), np.ascontiguousarray(z),
                   str(path), comment, smoothing)


def load_profile(name_or_path: str | Path | None, kind: str,
                 smoothing: float = DEFAULT_SMOOTHING) -> Profile:
    """A bundled profile by name (``S1002``, ``UIC60-1in40``), or a file path."""
    if name_or_path is None:
        name_or_path = DEFAULT_WHEEL if kind == "wheel" else DEFAULT_RAIL
    key = str(name_or_path)
    if key in BUNDLED_PROFILES:
        filename, bundled_kind = BUNDLED_PROFILES[key]
        if bundled_kind != kind:
            raise InputError(f"profile '{key}' is a {bundled_kind} profile, "
                             f"but a {kind} profile is needed here")
        with resources.as_file(bundled_profile_path(filename)) as p:
            prof = read_profile(p, kind, smoothing)
        return dataclasses.replace(prof, name=key, origin=f"bundled:{filename}")
    path = Path(name_or_path)
    if not path.exists():
        raise InputError(f"{kind} profile '{key}': not a file and not a bundled profile "
                         f"(bundled: {', '.join(BUNDLED_PROFILES)})")
    return read_profile(path, kind, smoothing)


def bundled_profile_path(filename: str):
    """Traversable of a bundled profile file."""
    return resources.files("axlebox") / "data" / "profiles" / filename


_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][+-]?\d+)?"


def _strip_comment(line: str) -> str:
    # '!' starts a comment, except inside a quoted string value.
    out, quoted = [], False
    for ch in line:
        if ch == "'":
            quoted = not quoted
        if ch == "!" and not quoted:
            break
        out.append(ch)
    return "".join(out).strip()


def parse_simpack(text: str, where: str) -> tuple[np.ndarray, np.ndarray, str | None, str]:
    """Points (m, after the header options) and kind of a SIMPACK profile text."""
    options: dict[str, str] = {}
    points: list[tuple[float, float]] = []
    section: list[str] = []
    in_points = False
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = _strip_comment(raw)
        if not line:
            continue
        low = line.lower()
        if low == "point.begin":
            in_points = True
            continue
        if low == "point.end":
            if not in_points:
                raise InputError(f"{where}, line {lineno}: 'point.end' without 'point.begin'")
            in_points = False
            continue
        if in_points:
            fields = re.split(r"[\s,;]+", line)
            try:
                values = [float(f.replace("D", "E").replace("d", "e")) for f in fields]
            except ValueError:
                raise InputError(f"{where}, line {lineno}: not a point 'y z [weight]': "
                                 f"{raw.strip()!r}") from None
            if len(values) not in (2, 3):
                raise InputError(f"{where}, line {lineno}: a point line has 2 or 3 numbers, "
                                 f"got {len(values)}: {raw.strip()!r}")
            points.append((values[0], values[1]))
            continue
        m = re.fullmatch(r"([A-Za-z_][\w.]*)\.(begin|end)", line)
        if m:
            if m.group(2) == "begin":
                section.append(m.group(1).lower())
            elif section:
                section.pop()
            continue
        if "=" in line:
            key, _, value = line.partition("=")
            prefix = ".".join(section)
            options[f"{prefix}.{key.strip().lower()}" if prefix else key.strip().lower()] = (
                value.strip().strip("'\""))
            continue
        raise InputError(f"{where}, line {lineno}: cannot read {raw.strip()!r}")
    if in_points:
        raise InputError(f"{where}: 'point.begin' without 'point.end'")
    if not points:
        raise InputError(f"{where}: no 'point.begin' ... 'point.end' block with points")

    def opt(key: str, default: float) -> float:
        value = options.get(f"spline.{key}", options.get(key))
        if value is None:
            return default
        try:
            return float(value.replace("D", "E"))
        except ValueError:
            raise InputError(f"{where}: option '{key} = {value}' is not a number") from None

    ftype = options.get("header.type")
    kind = {"0": "rail", "1": "wheel"}.get(ftype.strip() if ftype else "")
    if ftype is not None and kind is None:
        raise InputError(f"{where}: header type = {ftype}; must be 0 (rail) or 1 (wheel)")
    pts = np.array(points, dtype=float)
    y, z = pts[:, 0].copy(), pts[:, 1].copy()
    # 1: minimum point distance (in y) to the previous kept point
    dmin = opt("point.dist.min", 0.0)
    if dmin > 0:
        keep = [0]
        for i in range(1, y.size):
            if abs(y[i] - y[keep[-1]]) >= dmin:
                keep.append(i)
        y, z = y[keep], z[keep]
    # 2: shift
    y += opt("shift.y", 0.0)
    z += opt("shift.z", 0.0)
    # 3: rotation about the profile origin (x axis), in the file's angle unit
    ang_f = opt("units.ang.f", 1.0)
    if ang_f <= 0:
        raise InputError(f"{where}: units.ang.f = {ang_f}; must be > 0")
    rot = opt("rotate", 0.0) / ang_f
    if rot:
        c, s = math.cos(rot), math.sin(rot)
        y, z = c * y - s * z, s * y + c * z
    # 4: bounds on y (inactive when min >= max); 5: clip z
    ymin, ymax = opt("bound.y.min", 1.0), opt("bound.y.max", 0.0)
    if ymin < ymax:
        keep = (y >= ymin) & (y <= ymax)
        y, z = y[keep], z[keep]
    zmin, zmax = opt("bound.z.min", 1.0), opt("bound.z.max", 0.0)
    if zmin < zmax:
        z = np.clip(z, zmin, zmax)
    # mirror and inversion
    if int(opt("mirror.y", 0)) == 1:
        y = -y
    if int(opt("mirror.z", 0)) == 1:
        z = -z
    if int(opt("inversion", 0)) == 1:
        y, z = y[::-1], z[::-1]
    # unit factor: numbers are in l[user] = f * l[m]
    len_f = opt("units.len.f", 1000.0)
    if len_f <= 0:
        raise InputError(f"{where}: units.len.f = {len_f}; must be > 0")
    comment = options.get("spline.comment", "")
    return y / len_f, z / len_f, kind, comment


def parse_csv(text: str, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Points of a CSV profile (header line, then y, z in mm) -> metres."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError(f"{where}: empty profile file")
    first = re.split(r"[\s,;]+", lines[0].strip())
    try:
        [float(f) for f in first[:2]]
        has_header = False
    except ValueError:
        has_header = True
    if not has_header:
        raise InputError(f"{where}: a CSV profile starts with a header line (e.g. 'y_mm,z_mm'), "
                         f"got numbers: {lines[0].strip()!r}")
    ys, zs = [], []
    for lineno, line in enumerate(lines[1:], 2):
        fields = [f for f in re.split(r"[\s,;]+", line.strip()) if f]
        if len(fields) < 2:
            raise InputError(f"{where}, data line {lineno}: need 'y, z' in mm, got {line.strip()!r}")
        try:
            ys.append(float(fields[0]))
            zs.append(float(fields[1]))
        except ValueError:
            raise InputError(f"{where}, data line {lineno}: not numbers: {line.strip()!r}") from None
    return np.array(ys) * 1e-3, np.array(zs) * 1e-3


def write_csv(profile: Profile, path: str | Path) -> None:
    """Write a profile as CSV (header, y and z in mm)."""
    with open(path, "w") as fh:
        fh.write("y_mm,z_mm\n")
        for y, z in zip(profile.y, profile.z):
            fh.write(f"{y * 1e3:.9g},{z * 1e3:.9g}\n")


# --------------------------------------------------------------------------- smoothing


def _smoothing_spline(y: np.ndarray, z: np.ndarray, smoothing: float):
    from scipy import interpolate  # here, not at module level: off the run's path (~20 ms of imports)

    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    n = y.size
    k = 5 if n > 5 else 3
    try:
        tck, u = interpolate.splprep([y, z], u=s, k=k, s=n * smoothing ** 2)
    except Exception as exc:  # FITPACK failures are reported as bad input
        raise InputError(f"profile smoothing failed ({exc}); try a larger smoothing") from None
    return tck, u


_SAMPLE_CACHE: dict = {}


def _sample(ybytes: bytes, zbytes: bytes, smoothing: float, step: float) -> ProfileSamples:
    key = (hash(ybytes), hash(zbytes), smoothing, step)
    hit = _SAMPLE_CACHE.get(key)
    if hit is not None:
        return hit
    from scipy import interpolate  # here, not at module level: off the run's path (~20 ms of imports)

    y = np.frombuffer(ybytes)
    z = np.frombuffer(zbytes)
    tck, u = _smoothing_spline(y, z, smoothing)
    n = max(int(math.ceil((u[-1] - u[0]) / step)) + 1, 50)
    uu = np.linspace(u[0], u[-1], n)
    ys, zs = interpolate.splev(uu, tck)
    d1y, d1z = interpolate.splev(uu, tck, der=1)
    d2y, d2z = interpolate.splev(uu, tck, der=2)
    ys, zs = np.asarray(ys), np.asarray(zs)
    d1y, d1z, d2y, d2z = map(np.asarray, (d1y, d1z, d2y, d2z))
    if np.any(d1y <= 0):
        # The smoothed curve turns back in y (a vertical or overhanging flank): keep a
        # function z(y) by limiting dy/ds to a small positive value.
        d1y = np.maximum(d1y, 1e-6 * np.hypot(d1y, d1z).max())
        ys = ys[0] + np.concatenate([[0.0], np.cumsum(0.5 * (d1y[1:] + d1y[:-1]) * np.diff(uu))])
    speed = np.hypot(d1y, d1z)
    curvature = (d1y * d2z - d1z * d2y) / speed ** 3
    slope = d1z / d1y
    out = ProfileSamples(ys, zs, slope, np.arctan(slope), curvature)
    if len(_SAMPLE_CACHE) > 32:
        _SAMPLE_CACHE.clear()
    _SAMPLE_CACHE[key] = out
    return out
