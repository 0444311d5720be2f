"""Equivalent conicity of a wheelset on straight track (EN 15302:2008+A1:2010, Annex B:
integration of the nonlinear kinematic equation), from the rolling-radius difference
Delta_r(y) = r_right - r_left of a contact table or of any tabulated function.

Definitions (docs/model.md sec. 5.3, EN 15302 Annex B):

- the kinematic centre y_c: the restoring zero of Delta_r (it rises through zero) nearest
  to y = 0; where Delta_r is exactly zero over an interval around it (a cylindrical or
  fully conformal tread), the middle of that interval;
- the potential V(y) = integral of Delta_r from y_c to y (the kinematic equation
  y'' = -Delta_r(y) / (2 e0 r0) conserves y'^2 / 2 + V(y) / (2 e0 r0));
- the turning points y_1 < y_c < y_2 of an oscillation: V(y_1) = V(y_2), each the first
  point on its side of the centre reaching that level;
- the amplitude: half the peak-to-peak excursion, y_hat = (y_2 - y_1) / 2.  For a
  symmetric pair y_1 = -y_2; with a wheel diameter difference or different left and right
  profiles the swing is unequal on the two sides of y_c, and EN 15302's reference results
  (its Annex E cases E5-E9) are given against this half peak-to-peak amplitude;
- the wavelength lambda: one period of the kinematic equation integrated from y_2 (both
  half-swings); tan(gamma_e) = e0 r0 (2 pi / lambda)^2, the conicity of the cone with the
  same wavelength (Klingel).  It does not depend on e0 and r0: lambda scales with
  sqrt(e0 r0).  Where Delta_r is zero over the whole swing (the amplitude is smaller than
  half the zero interval) the wheelset has no restoring force: infinite wavelength,
  tan(gamma_e) = 0, as EN 15302 gives for such a pair (its case E4).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from scipy import optimize

from axlebox.errors import InputError


def kinematic_centre(grid: np.ndarray, radius_difference: np.ndarray) -> float:
    """Lateral displacement [m] about which the wheelset's kinematic oscillation is
    centred: the zero of Delta_r = r_right - r_left (linearly interpolated) nearest to
    y = 0 at which Delta_r rises (a restoring zero); on an interval where Delta_r is
    exactly zero (negative before, positive after), its middle.  0 for a symmetric pair;
    with a wheel diameter difference or different left and right profiles it moves off the
    track centre (EN 15302 measures the oscillation about it)."""
    grid = np.asarray(grid, dtype=float)
    dr = np.asarray(radius_difference, dtype=float)
    zeros = []
    i, n = 0, grid.size
    while i < n - 1:
        d0, d1 = dr[i], dr[i + 1]
        if d0 < 0.0 < d1:
            zeros.append(float(grid[i] - d0 * (grid[i + 1] - grid[i]) / (d1 - d0)))
        elif d0 < 0.0 and d1 == 0.0:
            first = last = i + 1           # a run of exact zeros starts
            while last + 1 < n and dr[last + 1] == 0.0:
                last += 1
            if last + 1 < n and dr[last + 1] > 0.0:
                zeros.append(0.5 * float(grid[first] + grid[last]))
            i = last
            continue
        i += 1
    if not zeros:
        raise InputError("equivalent conicity: the rolling-radius difference has no restoring "
                         f"zero in the contact table ({grid[0] * 1e3:.4g} ... "
                         f"{grid[-1] * 1e3:.4g} mm): the wheelset has no centred position")
    return min(zeros, key=abs)


class _Potential:
    """V(y) = integral of the linearly interpolated Delta_r from the centre (exact: a
    quadratic in each grid cell), and the first point on either side reaching a level."""

    def __init__(self, grid: np.ndarray, dr: np.ndarray, centre: float):
        self.grid, self.dr, self.centre = grid, dr, centre
        cells = 0.5 * (dr[1:] + dr[:-1]) * np.diff(grid)
        self.node_v = np.concatenate([[0.0], np.cumsum(cells)])   # V from grid[0]
        self.offset = self._from_start(centre)

    def _from_start(self, y: float) -> float:
        g, d = self.grid, self.dr
        k = int(np.clip(np.searchsorted(g, y, side="right") - 1, 0, g.size - 2))
        t = y - g[k]
        slope = (d[k + 1] - d[k]) / (g[k + 1] - g[k])
        return float(self.node_v[k] + d[k] * t + 0.5 * slope * t * t)

    def __call__(self, y: float) -> float:
        return self._from_start(y) - self.offset

    def reach(self, level: float, side: int) -> float | None:
        """The first y from the centre towards ``side`` (+1 right, -1 left) with
        V(y) = level > 0, or None if V stays below it inside the table.  In a grid cell
        V(g_k + t) = V_k + dr_k t + s_k t^2 / 2 exactly, so the crossing is a root of
        that quadratic."""
        g, d = self.grid, self.dr
        if side > 0:
            k0 = int(np.searchsorted(g, self.centre, side="right") - 1)
            cells = range(max(k0, 0), g.size - 1)
        else:
            k0 = int(np.searchsorted(g, self.centre, side="left"))
            cells = range(min(k0, g.size - 1) - 1, -1, -1)
        for k in cells:
            lo = max(g[k], self.centre) if side > 0 else g[k]
            hi = g[k + 1] if side > 0 else min(g[k + 1], self.centre)
            if hi <= lo:
                continue
            a = 0.5 * (d[k + 1] - d[k]) / (g[k + 1] - g[k])
            b, c = d[k], self.node_v[k] - self.offset - level
            t_lo, t_hi = lo - g[k], hi - g[k]
            if abs(a) * (t_hi - t_lo) < 1e-12 * max(abs(b), 1e-30):
                roots = [-c / b] if b != 0 else []
            else:
                disc = b * b - 4 * a * c
                if disc < 0:
                    continue
                q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
                roots = [q / a, c / q] if q != 0 else [0.0]
            inside = [t for t in roots if t_lo - 1e-15 <= t <= t_hi + 1e-15]
            if inside:
                t = min(inside) if side > 0 else max(inside)
                return float(g[k] + min(max(t, t_lo), t_hi))
        return None


def turning_points(grid, radius_difference, amplitude: float, centre: float | None = None):
    """The turning points (y_1, y_2) [m] of the kinematic oscillation of half peak-to-peak
    amplitude ``amplitude`` about the kinematic centre (module docstring), or None when
    Delta_r is zero over the whole swing (no restoring force).  Raises InputError when a
    turning point would lie outside the table."""
    grid = np.asarray(grid, dtype=float)
    dr = np.asarray(radius_difference, dtype=float)
    yc = kinematic_centre(grid, dr) if centre is None else float(centre)
    pot = _Potential(grid, dr, yc)

    def outside():
        return InputError(f"conicity amplitude {amplitude * 1e3:.4g} mm about the kinematic "
                          f"centre {yc * 1e3:.4g} mm: a turning point lies outside the contact "
                          f"table ({grid[0] * 1e3:.4g} ... {grid[-1] * 1e3:.4g} mm)")

    # the widest levels the table holds on each side
    v_right = max(pot(y) for y in grid[grid > yc]) if np.any(grid > yc) else 0.0
    v_left = max(pot(y) for y in grid[grid < yc]) if np.any(grid < yc) else 0.0
    v_top = min(v_right, v_left)
    if not v_top > 0:
        raise outside()

    def half_width(level):
        y2, y1 = pot.reach(level, +1), pot.reach(level, -1)
        return 0.5 * (y2 - y1), y1, y2

    tiny = v_top * 1e-14
    a_min = half_width(tiny)[0]        # half the interval where Delta_r is zero
    if amplitude <= a_min * (1 + 1e-9):
        return None
    a_max = half_width(v_top)[0]
    if amplitude > a_max:
        raise outside()
    level = optimize.brentq(lambda v: half_width(v)[0] - amplitude, tiny, v_top,
                            xtol=v_top * 1e-15, rtol=1e-13)
    _, y1, y2 = half_width(level)
    return y1, y2


def conicity_from_radius_difference(grid, radius_difference, amplitudes, e0: float = 0.75,
                                    r0: float = 0.46):
    """Equivalent conicity at each half peak-to-peak amplitude [m] from a tabulated
    Delta_r(y) (uniform or not, increasing y, linear between the points; m).  ``e0``
    (half the lateral distance of the contact points [m]) and ``r0`` (rolling radius [m])
    only scale the wavelength, not the result.  Returns (tan_gamma_e, centre, turning
    points as an (n, 2) array; NaN where there is no oscillation)."""
    grid = np.asarray(grid, dtype=float)
    dr = np.asarray(radius_difference, dtype=float)
    if grid.ndim != 1 or grid.shape != dr.shape or grid.size < 3 or np.any(np.diff(grid) <= 0):
        raise InputError("equivalent conicity: the lateral grid must increase and match the "
                         "rolling-radius difference point by point (at least 3 points)")
    amps = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    centre = kinematic_centre(grid, dr)
    out = np.empty(amps.size)
    turns = np.full((amps.size, 2), np.nan)
    for k, yhat in enumerate(amps):
        if not (yhat > 0 and math.isfinite(yhat)):
            raise InputError(f"conicity amplitude {yhat} m: must be > 0")
        tp = turning_points(grid, dr, yhat, centre)
        if tp is None:
            out[k] = 0.0               # no restoring force: infinite wavelength
            continue
        turns[k] = tp
        out[k] = _klingel_conicity(grid, dr, e0, r0, tp, yhat)
    return out, centre, turns


def equivalent_conicity(table: xr.Dataset, amplitudes) -> xr.DataArray:
    """Equivalent conicity versus amplitude of a contact table, by EN 15302 Annex B (the
    module docstring: amplitude = half the peak-to-peak swing about the kinematic centre).
    e0 (half the lateral distance of the contact points) and r0 (the mean rolling radius)
    are those of the wheelset at the kinematic centre.  Both turning points must lie
    inside the table.  0 marks an amplitude without restoring force (Delta_r = 0 over the
    whole swing)."""
    grid = table["lateral_displacement"].values
    dr = table["rolling_radius_difference"].values
    centre = kinematic_centre(grid, dr)
    contact_y = table["contact_y"].values  # (side, lateral)
    e0 = 0.5 * float(np.interp(centre, grid, contact_y[1] - contact_y[0]))
    r0 = float(np.interp(centre, grid, table["rolling_radius"].values.mean(axis=0)))
    values, centre, _ = conicity_from_radius_difference(grid, dr, amplitudes, e0, r0)
    amps = np.atleast_1d(np.asarray(amplitudes, dtype=float))
    return xr.DataArray(values, coords={"amplitude": amps}, dims="amplitude",
                        name="equivalent_conicity",
                        attrs={"units": "1", "method": "EN 15302 Annex B (integration of the "
                               "nonlinear kinematic equation)", "e0_m": e0, "r0_m": r0,
                               "centre_m": centre,
                               "amplitude_from": "half the peak-to-peak swing about the "
                                                 "kinematic centre (Delta_r = 0)",
                               "zero_means": "no restoring force at that amplitude"})


def _klingel_conicity(grid, dr, e0, r0, turning, yhat):
    """tan(gamma_e) of the oscillation between the turning points: eq. 5.4 integrated
    from y_2 over one period (the swing to y_1 and back), eq. 5.5."""
    k = 1.0 / (2 * e0 * r0)
    y1, y2 = turning

    def rhs(x, s):
        y = s[0]
        if y < grid[0] or y > grid[-1]:
            raise _OutOfTable(y)
        return [s[1], -k * np.interp(y, grid, dr)]

    # a wavelength scale for the step control: the secant cone through the turning points
    secant = max((np.interp(y2, grid, dr) - np.interp(y1, grid, dr)) / (y2 - y1) / 2, 1e-6)
    lam_guess = 2 * math.pi * math.sqrt(e0 * r0 / secant)
    x_half, _ = _half_swing(rhs, y2, 1.0, lam_guess, yhat)
    x_back, _ = _half_swing(rhs, y1, -1.0, lam_guess, yhat)
    lam = x_half + x_back
    return e0 * r0 * (2 * math.pi / lam) ** 2


def _half_swing(rhs, y_start, direction, lam_guess, yhat):
    """Integrate from the turning point y_start (y' = 0) to the next one, where y' crosses 0
    in ``direction`` (+1: a minimum follows a maximum; -1: a maximum follows a minimum).
    Returns (distance travelled, y there)."""
    from scipy import integrate  # here, not at module level: off the run's path (~10 ms)

    def turning(x, s):
        return s[1]
    turning.direction = direction
    turning.terminal = True
    try:
        sol = integrate.solve_ivp(rhs, (0.0, 50 * lam_guess), [y_start, 0.0], events=turning,
                                  rtol=1e-10, atol=1e-13, max_step=lam_guess / 40)
    except _OutOfTable as exc:
        raise InputError(f"conicity amplitude {yhat * 1e3:.4g} mm: the swing reaches "
                         f"{exc.args[0] * 1e3:.4g} mm, outside the contact table") from None
    if sol.t_events[0].size == 0:
        raise InputError(f"conicity amplitude {yhat * 1e3:.4g} mm: no turning point within "
                         "50 wavelengths (the rolling-radius difference does not restore)")
    return sol.t_events[0][0], sol.y_events[0][0][0]


class _OutOfTable(Exception):
    pass
