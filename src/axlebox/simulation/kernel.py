"""Compiled coupled vehicle-bearing-contact-track step (docs/model.md secs. 3-8).

One global state: X = [vehicle DOFs (59, or 35 without bearings) | track generalized
coordinates], with V and A alike.  Per step the loop does, all compiled:

1. Zhai's predictor (``axlebox.solver.zhai.zhai_predict``): X_{n+1}, V_{n+1};
2. the moving track window if the vehicle has advanced far enough;
3. the forces at t_{n+1} (:func:`coupled_accelerations`): vehicle suspensions, gravity and
   gyroscopic terms; per-roller bearing forces between journals and axle-boxes; for each
   of the 8 wheels the rail kinematics under the wheel, the radius deviation of the wheel
   at its rolling angle, the wheel-rail contact (Hertz + Kalker/Shen-Hedrick-Elkins), the
   contact force applied to the wheelset and its reaction to the rail; the track's modal
   accelerations; A_{n+1} = M^-1 F;
4. every ``stride`` steps, the outputs are written into preallocated buffers.

Nothing is allocated per step. The Python driver (:mod:`axlebox.simulation.run`) calls
:func:`advance` in chunks of steps to report progress and to honour Ctrl-C.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from axlebox.bearing.geometry import BearingConstants
from axlebox.bearing.kernel import inner_and_flange_loads
from axlebox.excitation.kernel import RailGeometry, WheelDefects, radius_deviation, rail_top
from axlebox.solver import sync
from axlebox.solver.integrate import (T_FIRST, T_STATUS_T, T_STEP, T_TIME, is_recorded,
                                      predict_step)
from axlebox.solver.zhai import zhai_predict_general
from axlebox.track import kernel as tk
from axlebox.vehicle import kernel as vk
from axlebox.wheelrail import kernel as wk

N_WHEELS = 8

# status codes returned by advance()
STATUS_OK = 0
STATUS_OUT_OF_TABLE = 1
STATUS_NOT_FINITE = 2
STATUS_PARTNER_LOST = 3  # the two-thread step: the other thread stopped answering


class CoupledArrays(NamedTuple):
    """The assembled model as numbers (built by :func:`axlebox.simulation.model.assemble`)."""

    vehicle: vk.VehicleKernelData
    bearing: BearingConstants  # (unused when has_bearings is False)
    has_bearings: bool
    contact_tables: np.ndarray  # (2, n_yaw, n_lat, NCOL): left, right
    contact_grid: np.ndarray
    contact_params: np.ndarray
    track: tk.TrackArrays
    window: tk.WindowArrays
    use_window: bool
    shift_beyond: float        # window x of the rear wheel that triggers a shift [m]
    defects: WheelDefects      # flats and other per-wheel defects
    rail_geometry: RailGeometry  # irregularity and roughness under each wheel
    n_vehicle: int
    speed: float               # V [m/s]
    spin_speed: float          # Omega = V / r0 [rad/s]
    wheel_rail: np.ndarray     # (8,) int64: 0 left, 1 right
    wheel_x0: np.ndarray       # (8,) window x of each wheel at t = 0 [m]
    rail_roll_y: float         # rail shear centre, rail profile coordinates [m] (y, field +)
    rail_roll_z: float         # and z (down) [m]
    cage_offsets: np.ndarray   # (8,) cage angle at zero rolling angle [rad]
    fastener_x: np.ndarray     # (n_f,) window x of the fasteners [m]
    seat_of_fastener: np.ndarray  # (n_f,) seat index within its slab
    slab_of_fastener: np.ndarray  # (n_f,) slab index


class Workspace(NamedTuple):
    """Preallocated scratch of one coupled evaluation."""

    vehicle_force: np.ndarray   # (n_vehicle,)
    q_outer: np.ndarray         # (8, 2, Z)
    rel_disp: np.ndarray        # (8, 3)
    rel_vel: np.ndarray         # (8, 3)
    journal_force: np.ndarray   # (8, 3)
    wheel_x: np.ndarray         # (8,) current window x of the wheels
    basis_sin: np.ndarray       # (8, n_max); paired wheels: row p for wheelset p (0..3)
    basis_cos: np.ndarray
    rail_kin: np.ndarray        # (8, N_KINEMATICS)
    wheel_loads: np.ndarray     # (8, 3) on the rails
    contact_out: np.ndarray     # (8, NOUT)
    contact_row: np.ndarray     # (NCOL,)
    wheelset_state: np.ndarray  # (10,)
    rail_state: np.ndarray      # (6,)
    delta_r: np.ndarray         # (8,)
    vec3a: np.ndarray           # (3,)
    vec3b: np.ndarray           # (3,)
    track_ws: tk.TrackWorkspace
    rail_top: np.ndarray        # (8, 4) rail-top geometry under each wheel (excitation.kernel)
    track_origin: np.ndarray    # (1,) window origin [m]: track position = window x + origin


# indices into the run clock, a float64[8] that compiled code updates in place
# Clock slots: the integrator's (axlebox.solver.integrate) and the coupled run's own.
T_CARRIER, T_WINDOW_ORIGIN, T_STATUS_WHEEL = 1, 2, 6


@njit(cache=True)
def wheel_positions(m, origin, time, wheel_x):
    """Window x of each wheel: start position + V t - window origin."""
    for i in range(N_WHEELS):
        wheel_x[i] = m.wheel_x0[i] + m.speed * time - origin


@njit(cache=True, inline="always")
def _radius_deviation_at(m, k, rolling):
    """Delta r of wheel k; exactly 0 for a round wheel (no harmonics, table or flats),
    whose call to radius_deviation is skipped."""
    d = m.defects
    if d.n_harmonics[k] > 0 or d.table_size[k] > 0 or d.n_flats[k] > 0:
        return radius_deviation(d, k, rolling)
    return 0.0


@njit(cache=True, inline="always")
def _rail_top_on(m):
    """Whether the left (0) and right (1) rail carry rail-top geometry."""
    g = m.rail_geometry
    return (g.n_samples > 0 or g.n_harmonics[0] > 0, g.n_samples > 0 or g.n_harmonics[1] > 0)


@njit(cache=True, inline="always")
def _add_rail_top(m, w, k, r):
    """Rail-top geometry (irregularity, roughness) at wheel k's track position, added to
    the rail state r; its rates V d/ds are not rail velocities: the rail material is at
    rest, so they do not enter the creepages (excitation.rail)."""
    g = m.rail_geometry
    top = w.rail_top[k]
    rail_top(g, m.wheel_rail[k], w.wheel_x[k] + w.track_origin[0] - g.s_origin, m.speed, top)
    r[wk.R_Z] += top[0]
    r[wk.R_Y] += top[1]


@njit(cache=True)
def _wheel_contacts(m, w, Xv, Vv, carrier, out_force):
    """Contact at the 8 wheels: forces on the wheelsets (into out_force) and on the rails
    (into w.wheel_loads).  Returns the 1-based index of a wheel beyond the contact table,
    or 0."""
    data = m.vehicle
    # the rail geometry and the wheel defects are touched only inside the small functions
    # above: measured, naming those sub-tuples in this loop cost ~0.2-0.4 us per wheel even
    # where the branch is not taken (the numbers are the same either way)
    wheel_rail = m.wheel_rail
    grid = m.contact_grid
    params = m.contact_params
    tables = m.contact_tables
    rail_top_on = _rail_top_on(m)
    beyond = 0
    for ws in range(4):
        dofs = data.body_dofs[data.wheelset_bodies[ws]]
        s = w.wheelset_state
        s[wk.S_Y] = Xv[dofs[1]]
        s[wk.S_Z] = Xv[dofs[2]]
        s[wk.S_PHI] = Xv[dofs[3]]
        s[wk.S_PSI] = Xv[dofs[5]]
        s[wk.S_DY] = Vv[dofs[1]]
        s[wk.S_DZ] = Vv[dofs[2]]
        s[wk.S_DPHI] = Vv[dofs[3]]
        s[wk.S_DPSI] = Vv[dofs[5]]
        s[wk.S_DBETA] = Vv[dofs[4]]
        s[wk.S_V] = m.speed
        # rolling angle of the wheel's material point in contact (docs/model.md sec. 6)
        rolling = carrier - Xv[dofs[4]]
        for side in range(2):
            k = 2 * ws + side
            kin = w.rail_kin[k]
            r = w.rail_state
            r[wk.R_Y] = kin[tk.V]
            r[wk.R_Z] = kin[tk.W]
            r[wk.R_THETA] = kin[tk.PHI]
            r[wk.R_DY] = kin[tk.V_DOT]
            r[wk.R_DZ] = kin[tk.W_DOT]
            if rail_top_on[wheel_rail[k]]:
                _add_rail_top(m, w, k, r)
            r[wk.R_DTHETA] = kin[tk.PHI_DOT]
            w.delta_r[k] = _radius_deviation_at(m, k, rolling)
            out = w.contact_out[k]
            side_sign = -1.0 if side == 0 else 1.0
            wk.wheel_rail_contact(tables[side], grid, side_sign, s, r, w.delta_r[k], params,
                                  out, w.contact_row)
            if out[wk.O_OUT_OF_RANGE] > 0.0 and beyond == 0:
                beyond = k + 1
            # force and moment on the wheel at its contact point (docs/model.md sec. 5)
            w.vec3a[0] = out[wk.O_APPLY_X]
            w.vec3a[1] = out[wk.O_APPLY_Y]
            w.vec3a[2] = out[wk.O_APPLY_Z]
            w.vec3b[0] = out[wk.O_FX]
            w.vec3b[1] = out[wk.O_FY]
            w.vec3b[2] = out[wk.O_FZ]
            vk.add_point_force(out_force, dofs, w.vec3a, w.vec3b)
            w.vec3b[0] = out[wk.O_MX]
            w.vec3b[1] = out[wk.O_MY]
            w.vec3b[2] = out[wk.O_MZ]
            vk.add_body_moment(out_force, dofs, w.vec3b)
            # reaction on the rail: -F at the contact point; moment about the shear centre
            # M_x = r_y F_z - r_z F_y with r = contact point - shear centre (track axes)
            f_y = -out[wk.O_FY]
            f_z = -out[wk.O_FZ]
            r_y = side_sign * (out[wk.O_RAIL_PROFILE_Y] - m.rail_roll_y)
            r_z = out[wk.O_RAIL_PROFILE_Z] - m.rail_roll_z
            w.wheel_loads[k, tk.F_Z] = f_z
            w.wheel_loads[k, tk.F_Y] = f_y
            w.wheel_loads[k, tk.M_X] = r_y * f_z - r_z * f_y
    return beyond


@njit(cache=True, inline="always")
def vehicle_and_bearing_forces(m, w, X, V, carrier):
    """The vehicle's suspension, gravity and gyroscopic forces and the per-roller bearing
    forces, into ``w.vehicle_force`` (the vehicle state only)."""
    nv = m.n_vehicle
    data = m.vehicle
    vk.vehicle_forces(data, X[:nv], V[:nv], m.spin_speed, w.vehicle_force)
    if m.has_bearings:
        vk.add_bearing_forces(data, X[:nv], V[:nv], carrier, m.bearing, m.cage_offsets,
                              w.q_outer, w.rel_disp, w.rel_vel, w.journal_force,
                              w.vehicle_force)


@njit(cache=True)
def coupled_accelerations(m, w, X, V, carrier, A):
    """A = M^-1 F(X, V) of the coupled system at the wheel positions in ``w.wheel_x``.

    ``carrier`` = integral of Omega dt [rad]. Returns the 1-based index of a wheel that
    left its contact table (0 if none).  The body is :func:`vehicle_and_bearing_forces`,
    the basis and the rails under the wheels, the contacts, the track's accelerations and
    the vehicle's, written out: measured, calling the parts (each taking the model tuple)
    made the step ~6 us slower."""
    nv = m.n_vehicle
    Xv = X[:nv]
    Vv = V[:nv]
    q = X[nv:]
    qd = V[nv:]
    force = w.vehicle_force
    # sub-tuples bound once (measured ~0.7 us per step less than naming them per call)
    tr = m.track
    data = m.vehicle
    vk.vehicle_forces(data, Xv, Vv, m.spin_speed, force)
    if m.has_bearings:
        vk.add_bearing_forces(data, Xv, Vv, carrier, m.bearing, m.cage_offsets,
                              w.q_outer, w.rel_disp, w.rel_vel, w.journal_force, force)
    # the car's wheels are in the track kernel's paired layout (both wheels of a wheelset
    # at one x): one basis row per wheelset; otherwise one per wheel (same numbers)
    paired = tk.wheelsets_paired(m.wheel_rail, w.wheel_x)
    if paired:
        tk.wheelset_basis(tr, w.wheel_x, w.basis_sin, w.basis_cos)
        tk.rail_at_wheelsets(tr, q, qd, w.basis_sin, w.basis_cos, w.rail_kin)
    else:
        tk.wheel_basis(tr, w.wheel_x, w.basis_sin, w.basis_cos)
        tk.rail_at_wheels(tr, q, qd, m.wheel_rail, w.basis_sin, w.basis_cos, w.rail_kin)
    beyond = _wheel_contacts(m, w, Xv, Vv, carrier, force)
    if paired:
        tk.wheelset_track_accelerations(tr, w.track_ws, q, qd, w.basis_sin,
                                        w.wheel_loads, A[nv:])
    else:
        tk.track_accelerations(tr, w.track_ws, q, qd, m.wheel_rail, w.basis_sin,
                               w.wheel_loads, A[nv:])
    vk.accelerations(data, force, A[:nv])
    return beyond


class OutputBuffers(NamedTuple):
    """Preallocated outputs, one row per output sample (see axlebox.results.VARIABLES)."""

    time: np.ndarray            # (n,)
    displacement: np.ndarray    # (n, n_vehicle)
    velocity: np.ndarray
    acceleration: np.ndarray
    contact: np.ndarray         # (n, 8, NOUT)
    delta_r: np.ndarray         # (n, 8)
    bearing_force: np.ndarray   # (n, 8, 3)
    bearing_disp: np.ndarray    # (n, 8, 3)
    cage_angle: np.ndarray      # (n, 8)
    q_outer: np.ndarray         # (n, 8, 2, Z)
    q_inner: np.ndarray
    q_flange: np.ndarray
    rail_kin: np.ndarray        # (n, 8, N_KINEMATICS)
    fastener_force: np.ndarray  # (n, 8)
    slab_disp: np.ndarray       # (n, 8)


@njit(cache=True)
def _nearest_fastener(m, x):
    best = 0
    dist = 1e300
    for j in range(m.fastener_x.shape[0]):
        d = abs(m.fastener_x[j] - x)
        if d < dist:
            dist = d
            best = j
    return best


@njit(cache=True)
def record_sample(m, w, X, V, A, time, carrier, out, i):
    """Write output row i from the current state and the workspace of its evaluation.

    Buffers allocated with zero rows (channel groups not requested, see
    ``axlebox.results.OUTPUT_BUFFERS``) are skipped, and so is the work they need.  The
    two parts write different buffers (the two-thread step records them side by side)."""
    record_vehicle(m, w, X, V, A, time, carrier, out, i)
    record_track(m, w, X, out, i)


@njit(cache=True)
def record_vehicle(m, w, X, V, A, time, carrier, out, i):
    """Row i of the time, the vehicle DOFs, the contacts and the bearings (cage angles,
    journal forces and displacements, roller loads: outer from the step, inner and flange
    from the roller equilibrium)."""
    nv = m.n_vehicle
    out.time[i] = time
    if out.displacement.shape[0] > 0:
        for d in range(nv):
            out.displacement[i, d] = X[d]
            out.velocity[i, d] = V[d]
            out.acceleration[i, d] = A[d]
    if out.contact.shape[0] > 0:
        out.contact[i] = w.contact_out
        out.delta_r[i] = w.delta_r
    if m.has_bearings and out.cage_angle.shape[0] > 0:
        data = m.vehicle
        for k in range(N_WHEELS):
            ws = data.bearing_wheelset[k]
            rolling = carrier - X[data.body_dofs[data.wheelset_bodies[ws], 4]]
            inner_ring_speed = m.spin_speed - V[data.body_dofs[data.wheelset_bodies[ws], 4]]
            out.cage_angle[i, k] = m.cage_offsets[k] + m.bearing.cage_speed_ratio * rolling
            if out.bearing_force.shape[0] > 0:
                for c in range(3):
                    out.bearing_force[i, k, c] = w.journal_force[k, c]
                    out.bearing_disp[i, k, c] = w.rel_disp[k, c]
            if out.q_outer.shape[0] > 0:
                out.q_outer[i, k] = w.q_outer[k]
                inner_and_flange_loads(w.q_outer[k], inner_ring_speed, m.bearing,
                                       out.q_inner[i, k], out.q_flange[i, k])


@njit(cache=True)
def record_track(m, w, X, out, i):
    """Row i of the rails under the wheels and the fastener forces and slab displacements
    at the fasteners nearest the wheels."""
    if out.rail_kin.shape[0] > 0:
        out.rail_kin[i] = w.rail_kin
    if out.fastener_force.shape[0] == 0:
        return
    q = X[m.n_vehicle:]
    tr = m.track
    for k in range(N_WHEELS):
        j = _nearest_fastener(m, w.wheel_x[k])
        rail = m.wheel_rail[k]
        out.fastener_force[i, k] = w.track_ws.pad_force[rail, j, tk.PAD_VERTICAL]
        slab_disp = 0.0
        if tr.n_slabs > 0:
            slab = m.slab_of_fastener[j]
            row = rail * tr.n_seat + m.seat_of_fastener[j]
            base = tr.off_slab + slab * tr.n_s
            for mode in range(tr.n_s):
                slab_disp += tr.seat_shape[row, mode] * q[base + mode]
        out.slab_disp[i, k] = slab_disp


@njit(cache=True)
def _all_finite(X, n):
    for i in range(n):
        if not math.isfinite(X[i]):
            return False
    return True


@njit(cache=True, nogil=True)
def advance(m, w, X, V, A, A_prev, clock, dt, psi, phi, n_steps, stride, record_from, out,
            out_index):
    """Advance the coupled state by up to ``n_steps`` steps of dt with Zhai's scheme
    (psi, phi), the compiled part of :func:`axlebox.solver.integrate.integrate`.

    ``clock`` float64[8] (T_* indices): time, carrier angle, window origin, step count,
    first-step flag; on a failure the time and wheel are left in T_STATUS_*.  Every
    ``stride``-th step with time >= ``record_from`` is written to row ``out_index[0]`` of
    ``out`` (incremented).  Returns a STATUS_* code.  Runs without the GIL (another
    Python thread, e.g. one writing the previous piece, goes on meanwhile)."""
    n_total = X.shape[0]
    nv = m.n_vehicle
    tr = m.track
    window = m.window
    tk.begin_stepping(tr, w.track_ws, dt)  # loss-factor pads advance once per step
    for _ in range(n_steps):
        step = predict_step(X, V, A, A_prev, clock, dt, psi, phi)
        clock[T_CARRIER] += m.spin_speed * dt
        wheel_positions(m, clock[T_WINDOW_ORIGIN], clock[T_TIME], w.wheel_x)
        if m.use_window:
            shift = tk.window_step(tr, window, m.shift_beyond, w.wheel_x, X[nv:], V[nv:],
                                   A_prev[nv:], w.track_ws)
            clock[T_WINDOW_ORIGIN] += shift
        w.track_origin[0] = clock[T_WINDOW_ORIGIN]
        beyond = coupled_accelerations(m, w, X, V, clock[T_CARRIER], A)
        if beyond > 0:
            clock[T_STATUS_T] = clock[T_TIME]
            clock[T_STATUS_WHEEL] = beyond
            return STATUS_OUT_OF_TABLE
        if step % stride == 0:
            if not _all_finite(A, n_total):
                clock[T_STATUS_T] = clock[T_TIME]
                return STATUS_NOT_FINITE
            if is_recorded(step, clock[T_TIME], stride, record_from, dt, out_index,
                           out.time.shape[0]):
                record_sample(m, w, X, V, A, clock[T_TIME] - record_from, clock[T_CARRIER], out,
                              out_index[0])
                out_index[0] += 1
    return STATUS_OK


# The two-thread step (:func:`advance_pair`).  Each thread owns a part of the state and
# is the only one to touch its large arrays: thread 0 the left rail (its modes in X, V, A,
# A_prev), the slabs, the pads and the fastener-domain transforms; thread 1 the vehicle
# (its DOFs, bearings, contacts) and the right rail.  Each computes its own copy of the
# wheel positions and the modal basis (the same numbers: rows 0-3 and 4-7 of the
# workspace's basis) and shifts its own part of the moving window.  What crosses between
# the cores per step is under 6 kB: the left rail's kinematics under the wheels (0 -> 1),
# the right rail's folded fastener channels (1 -> 0), its rows of the fasteners' modal
# forces (0 -> 1), the wheel loads (1 -> 0).  (Measured on the 2-core machine: reading
# 47 kB that the other core has just written takes 14.8 us against 1.0 us from the own
# cache, and an earlier split by coordinate ranges, which passed the rails' state across
# every step, was no faster than one thread.)  A step:
#   thread 0: predictor (left rail, slabs), window, basis, left rail's kinematics, K> |
#             left rail's and slabs' internal forces, left rail's fold | >F the DSTs,
#             pads and absorbers, G> | left rail's unfold | >L loads and 1/m (left, slabs);
#   thread 1: predictor (vehicle, right rail), window, basis, right rail's kinematics,
#             internal forces and fold, F> | vehicle and bearing forces | >K the contacts,
#             L> | >G right rail's unfold, loads and 1/m, the vehicle's M^-1 F;
# with one-way barriers (the publisher goes on, the other waits for what it reads).
# Neither overwrites what the other still reads: each writes its next kinematics, fold,
# fastener forces or loads only after passing the other's next barrier, which the other
# publishes once it has read them.  At output steps both check their part is finite,
# write their part of the row (thread 0 reads the right rail's kinematics there, which
# thread 1 rewrites only after the meet) and meet both ways.  Every number is computed by
# the same functions in the same order as in :func:`advance` (per rail, per slab and per
# fastener the parts are independent; the DSTs are the same matrix products), so the
# results are the same to the last bit.
# slots of the shared int64 array: wheel beyond its table (thread 1 -> 0), part finite
# (one per thread), the barrier's patience (sync.meet; set by the caller)
SH_BEYOND, SH_FINITE, SH_PATIENCE = 0, 1, 3
SHARED_SIZE = 4
# A shared array of SHARED_SIZE + 2 N_PHASES slots also collects, per thread, the cycles
# (sync.cycle_counter) spent in each phase of the step (thread me's phase k in slot
# SHARED_SIZE + me N_PHASES + k; benchmarks/two_threads.py --phases), in this order:
PHASES = ("predictor (own rail; slabs | vehicle)", "wheel positions, window shift",
          "basis, kinematics of the own rail", "own rail's forces and fold (slabs on 0)",
          "waiting for rail 1's fold | vehicle and bearings",
          "fastener forces | waiting for rail 0's kinematics",
          "unfold rail 0 | contacts", "waiting for the loads | for the fastener forces",
          "own rail's loads and 1/m (| unfold before; vehicle M^-1 F)",
          "output steps: check, record, meet")
N_PHASES = len(PHASES)


@njit(cache=True, inline="always")
def _timed(shared):
    return shared.shape[0] >= SHARED_SIZE + 2 * N_PHASES


@njit(cache=True, inline="always")
def _mark(shared):
    """The cycle counter if the shared array has the phase slots, else 0 (no clock read)."""
    return sync.cycle_counter() if _timed(shared) else 0


@njit(cache=True, inline="always")
def _lap(shared, me, phase, since):
    """Add the cycles since ``since`` to thread ``me``'s ``phase`` if the shared array has
    the phase slots; returns the new mark (0 without them: no clock read)."""
    if not _timed(shared):
        return since
    now = sync.cycle_counter()
    shared[SHARED_SIZE + me * N_PHASES + phase] += now - since
    return now


@njit(cache=True, inline="always")
def _rail_block(tr, rail):
    """(start, stop) of rail ``rail``'s block in the track's part of the state."""
    n_rail = tr.off_rail[1] - tr.off_rail[0]
    return tr.off_rail[rail], tr.off_rail[rail] + n_rail


@njit(cache=True, inline="always")
def _part_predict(m, X, V, A, A_prev, dt, first, psi, phi, me):
    """The predictor on thread ``me``'s part: its rail, and the slabs (0) or the vehicle (1)."""
    nv = m.n_vehicle
    tr = m.track
    lo, hi = _rail_block(tr, me)
    lo += nv
    hi += nv
    zhai_predict_general(X[lo:hi], V[lo:hi], A[lo:hi], A_prev[lo:hi], dt, first, psi, phi)
    if me == 0:
        b = nv + tr.off_slab
        zhai_predict_general(X[b:], V[b:], A[b:], A_prev[b:], dt, first, psi, phi)
    else:
        zhai_predict_general(X[:nv], V[:nv], A[:nv], A_prev[:nv], dt, first, psi, phi)


@njit(cache=True, inline="always")
def _part_finite(m, A, me):
    nv = m.n_vehicle
    tr = m.track
    lo, hi = _rail_block(tr, me)
    if not _all_finite(A[nv + lo:nv + hi], hi - lo):
        return False
    if me == 0:
        b = nv + tr.off_slab
        return _all_finite(A[b:], A.shape[0] - b)
    return _all_finite(A[:nv], nv)


@njit(cache=True, inline="always")
def _part_window_shift(m, me, q, qd, a_prev, wheel_x, buf, ws):
    """:func:`track.kernel.window_step` on thread ``me``'s part (its rail; thread 0 also
    the slabs and the pads' memory), moving its copy of the wheel positions.  Returns the
    shift [m] (0 if none is due); both threads decide alike from the same positions."""
    tr = m.track
    win = m.window
    if not tk.window_due(wheel_x, m.shift_beyond):
        return 0.0
    tk.shift_rail(tr, win, q, me, buf)
    tk.shift_rail(tr, win, qd, me, buf)
    tk.shift_rail(tr, win, a_prev, me, buf)
    if me == 0:
        tk.shift_slabs(tr, win, q)
        tk.shift_slabs(tr, win, qd)
        tk.shift_slabs(tr, win, a_prev)
        if tr.pad_model == tk.PAD_LOSS_FACTOR:
            tk.shift_pad_memory(tr, ws, win.shift_slabs * tr.n_seat)
    for i in range(wheel_x.shape[0]):
        wheel_x[i] -= win.shift
    return win.shift


def pair_possible(m) -> bool:
    """Whether :func:`advance_pair` can run model ``m``: the wheels in the track kernel's
    paired layout (the model car) on discrete fasteners with the DST transform (the
    uniform layout, what the coupled model builds; other tracks step on one thread)."""
    tr = m.track
    return bool(tk.wheelsets_paired(m.wheel_rail, m.wheel_x0)
                and tr.n_f > 0 and tr.transform == tk.TRANSFORM_DST)


@njit(cache=True, nogil=True)
def advance_pair(me, m, w, X, V, A, A_prev, clock, dt, psi, phi, n_steps, stride,
                 record_from, out, out_index, flags, shared):
    """:func:`advance` on two threads: call it with ``me`` = 0 and 1 at the same time from
    two threads, with the same arguments otherwise (``flags`` from
    :func:`axlebox.solver.sync.new_flags`, ``shared`` an int64 array of SHARED_SIZE with
    the barrier's patience in slot SH_PATIENCE, or of SHARED_SIZE + 2 N_PHASES to collect
    each thread's cycles per phase); see the comment above for who does what.
    Thread 0's return value is the status (STATUS_PARTNER_LOST if the other thread
    stopped meeting); the state is complete once both have returned.  Requires
    :func:`pair_possible`."""
    nv = m.n_vehicle
    tr = m.track
    ws = w.track_ws
    patience = shared[SH_PATIENCE]
    first = clock[T_FIRST] > 0.0
    step_count = clock[T_STEP]
    carrier = clock[T_CARRIER]
    origin = clock[T_WINDOW_ORIGIN]
    row = np.empty(1, dtype=np.int64)  # this thread's next output row (once per call)
    row[0] = out_index[0]
    rail = me  # the rail this thread owns
    # thread 1's own wheel positions, basis rows (the workspace's rows 4-7: the paired
    # basis uses rows 0-3) and window scratch, so that nothing of these is shared
    wheel_x = w.wheel_x if me == 0 else w.wheel_x.copy()
    n_pairs = w.wheel_x.shape[0] // 2
    basis_sin = w.basis_sin[me * n_pairs:(me + 1) * n_pairs]
    basis_cos = w.basis_cos[me * n_pairs:(me + 1) * n_pairs]
    shift_buf = m.window.buf if me == 0 else np.empty_like(m.window.buf)
    q, qd, qdd, a_prev = X[nv:], V[nv:], A[nv:], A_prev[nv:]
    if me == 0:
        tk.begin_stepping(tr, ws, dt)  # loss-factor pads advance once per step
        w.track_origin[0] = origin
    count = 1  # the clock and the wheel positions are read by both before either writes
    if not sync.meet(flags, me, count, patience):
        return STATUS_PARTNER_LOST
    mark = _mark(shared)
    for _ in range(n_steps):
        _part_predict(m, X, V, A, A_prev, dt, first, psi, phi, me)
        mark = _lap(shared, me, 0, mark)
        first = False
        step_count += 1.0
        step = int(step_count)
        time = step * dt
        carrier += m.spin_speed * dt
        if me == 0:
            clock[T_FIRST] = 0.0
            clock[T_STEP] = step_count
            clock[T_TIME] = time
            clock[T_CARRIER] = carrier
        wheel_positions(m, origin, time, wheel_x)
        if m.use_window:  # as in advance: the window moves after the predictor
            origin += _part_window_shift(m, me, q, qd, a_prev, wheel_x, shift_buf, ws)
            if me == 0:
                clock[T_WINDOW_ORIGIN] = origin
                w.track_origin[0] = origin
        mark = _lap(shared, me, 1, mark)
        tk.wheelset_basis(tr, wheel_x, basis_sin, basis_cos)
        tk.rail_at_wheelsets_on(tr, q, qd, rail, basis_sin, basis_cos, w.rail_kin)
        mark = _lap(shared, me, 2, mark)
        count += 1  # K (0 -> 1): rail 0 under the wheels; F (1 -> 0): rail 1 folded
        if me == 0:
            sync.publish(flags, me, count)
        tk.rail_internal_forces(tr, q, qd, qdd, rail)
        if tr.n_f > 0:
            tk.fold_rail_dst(tr, q, qd, ws, rail)
        if me == 0:
            tk.slab_internal_forces(tr, q, qd, qdd)
        mark = _lap(shared, me, 3, mark)
        if me == 0:
            if not sync.wait_for_partner(flags, me, count, patience):  # F
                return STATUS_PARTNER_LOST
            mark = _lap(shared, me, 4, mark)
            if tr.n_f > 0:
                tk.fastener_forces_dst(tr, ws, q, qd, qdd)
            count += 1  # G (0 -> 1): the fastener forces; L (1 -> 0): the wheel loads
            sync.publish(flags, me, count)
            if tr.n_f > 0 and tr.n_slabs > 0:
                tk.add_slab_pad_forces(tr, ws, qdd)  # thread 0's own: after G
            mark = _lap(shared, me, 5, mark)
            if tr.n_f > 0:
                tk.unfold_rail_dst(tr, ws, qdd, rail)
            mark = _lap(shared, me, 6, mark)
            if not sync.wait_for_partner(flags, me, count, patience):  # L
                return STATUS_PARTNER_LOST
            mark = _lap(shared, me, 7, mark)
        else:
            sync.publish(flags, me, count)  # F
            vehicle_and_bearing_forces(m, w, X, V, carrier)
            mark = _lap(shared, me, 4, mark)
            if not sync.wait_for_partner(flags, me, count, patience):  # K
                return STATUS_PARTNER_LOST
            mark = _lap(shared, me, 5, mark)
            shared[SH_BEYOND] = _wheel_contacts(m, w, X[:nv], V[:nv], carrier,
                                                w.vehicle_force)
            count += 1
            sync.publish(flags, me, count)  # L
            mark = _lap(shared, me, 6, mark)
        beyond = shared[SH_BEYOND]
        if beyond > 0:
            if me == 0:
                clock[T_STATUS_T] = time
                clock[T_STATUS_WHEEL] = beyond
            return STATUS_OUT_OF_TABLE
        if me == 1:
            if not sync.wait_for_partner(flags, me, count, patience):  # G
                return STATUS_PARTNER_LOST
            mark = _lap(shared, me, 7, mark)
            if tr.n_f > 0:
                tk.unfold_rail_dst(tr, ws, qdd, rail)
        tk.rail_accelerations(tr, qdd, basis_sin, w.wheel_loads, rail)
        if me == 0:
            tk.slab_accelerations(tr, qdd)
        else:
            vk.accelerations(m.vehicle, w.vehicle_force, A[:nv])
        mark = _lap(shared, me, 8, mark)
        if step % stride == 0:
            finite = _part_finite(m, A, me)
            shared[SH_FINITE + me] = 1 if finite else 0
            recorded = is_recorded(step, time, stride, record_from, dt, row, out.time.shape[0])
            if finite and recorded:
                # each thread writes its part of the row before the meet (thread 0 reads
                # rail 1's kinematics, which thread 1 rewrites only after the meet); the
                # row counts only once both parts are known finite
                if me == 0:
                    record_track(m, w, X, out, row[0])
                else:
                    record_vehicle(m, w, X, V, A, time - record_from, carrier, out, row[0])
            count += 1
            if not sync.meet(flags, me, count, patience):
                return STATUS_PARTNER_LOST
            if shared[SH_FINITE] == 0 or shared[SH_FINITE + 1] == 0:
                if me == 0:
                    clock[T_STATUS_T] = time
                return STATUS_NOT_FINITE
            if recorded:
                row[0] += 1
            mark = _lap(shared, me, 9, mark)
    if me == 0:
        out_index[0] = row[0]
    return STATUS_OK
