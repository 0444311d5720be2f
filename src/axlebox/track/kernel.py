"""Compiled per-step functions of the track (docs/model.md sec. 7; called by the time loop).

Everything here is ``numba.njit(cache=True)``, allocation-free, and takes the track as
one typed tuple (:class:`TrackArrays`) plus a preallocated :class:`TrackWorkspace`.

Generalized coordinates (one contiguous float64 vector q, layout declared once by
:data:`RAIL_FIELDS` and :func:`rail_fields`): per rail (left, right) the modal
amplitudes [W (n_w), Psi (n_psi), V (n_v), Phi (n_t)], then slab plate-mode amplitudes
(n_slabs x n_s, slab-major), then slab lateral displacements (n_slabs).  Modal masses
are diagonal, so q'' = (generalized force) / (modal mass) without a solve.

The hot path is the pair of modal sums over fasteners (rail modes -> pad deflections ->
pad forces -> modal forces).  Two interchangeable forms:

- ``TRANSFORM_DENSE``: matrix products with S[j, k] = sin(k_k x_j) (any layout);
- ``TRANSFORM_DST``: for fasteners at x_j = j L / N (the uniform layout), sin(k pi j / N)
  aliases every mode k onto a bin m in 1..N-1 with a sign, so the sums become "fold the
  modes, then one (N-1) x (N-1) type-I discrete sine transform" done as one matrix
  product for all channels (a DST-I matrix is its own transpose, so the same matrix
  maps pad forces back).  Its cost does not grow with the number of modes.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

TRANSFORM_DENSE = 0
TRANSFORM_DST = 1

# Layout of the generalized coordinates, declared once (the offsets below derive from it).
# Each rail's block of q holds its fields in this order, each field's modes k = 1..n in a
# row: (field, TrackArrays count field); rail r starts at TrackArrays.off_rail[r].  The
# slabs follow both rails (see the module docstring).  :func:`rail_fields` is the
# compiled form, ``Track.rail_slices`` the Python one.
RAIL_FIELDS = (("W", "n_w"), ("Psi", "n_psi"), ("V", "n_v"), ("Phi", "n_t"))
# The fastener channels of the DST path, one row per channel and rail (row = CH_* + rail)
# in TrackWorkspace.chan_in/chan_out/force_in/force_out: vertical (W), lateral (V, with
# the torsion's lever-arm term), torsion (Phi).
CH_VERTICAL, CH_LATERAL, CH_TORSION = 0, 2, 4
N_CHANNELS = 6
CH_LEVER_DENSE = 6  # the dense path's extra rows: the lateral channel's torsion term

# columns of the rail-kinematics output (per wheel / point)
W, W_DOT, W_SLOPE, PSI, V, V_DOT, V_SLOPE, PHI, PHI_DOT = range(9)
N_KINEMATICS = 9
# columns of the wheel-load input: force on the rail, track frame (z down)
F_Z, F_Y, M_X = range(3)
# columns of the pad-force output (per rail, per fastener); also the pad channels of the
# loss-factor model's memory (deflection u: w - w_s, v - e_f phi - y_s, phi)
PAD_VERTICAL, PAD_LATERAL, PAD_MOMENT = range(3)
# pad damping models (TrackArrays.pad_model; see axlebox.track.fastener)
PAD_VISCOUS = 0
PAD_LOSS_FACTOR = 1
# TrackWorkspace.stepping[0]: FROZEN evaluates the loss-factor pads with the stored branch
# state (a fresh workspace holds the relaxed state: static stiffness), ADVANCING also
# moves the branch state forward by one time step (the time loop, once per step)
FROZEN = 0
ADVANCING = 1

_BLOCK = 32  # block length of the angle-addition evaluation of sin/cos(k th)
# fast-math subset that allows vectorized sums (reassociation, fused multiply-add) but
# keeps NaN and inf semantics, so a blown-up state still shows as NaN
_FAST = {"reassoc", "contract", "nsz"}


class TrackArrays(NamedTuple):
    """The assembled track as numbers for the compiled kernel (built by ``model.py``)."""

    n_w: int          # vertical deflection modes per rail
    n_psi: int        # section-rotation modes per rail (n_w for Timoshenko, 0 for Euler)
    n_v: int          # lateral modes per rail
    n_t: int          # torsion modes per rail
    n_max: int        # max(n_w, n_v, n_t)
    n_f: int          # fasteners per rail (0: continuous support)
    n_slabs: int      # elastic slabs carried as DOFs (0: rigid base)
    n_s: int          # plate modes per slab
    n_seat: int       # rail seats per slab and rail
    off_rail: np.ndarray   # (2,) int: start of each rail's block in q
    off_slab: int     # start of the slab plate modes
    off_slab_lat: int  # start of the slab lateral DOFs
    dk: float         # pi / L [rad/m]; mode k (1-based) has wavenumber k dk
    kvec: np.ndarray  # (n_max,) the wavenumbers k dk [rad/m]
    inv_mass: np.ndarray   # (n_dof,) 1 / modal mass
    k_ww: np.ndarray  # (n_w,) rail vertical modal stiffness (W-W)
    k_wp: np.ndarray  # (n_psi,) W-Psi coupling
    k_pp: np.ndarray  # (n_psi,) Psi-Psi
    k_vv: np.ndarray  # (n_v,) lateral bending
    k_tt: np.ndarray  # (n_t,) torsion
    # smeared (continuous) support, modal; zeros for discrete fasteners
    f_ww: np.ndarray  # (n_w,)
    c_ww: np.ndarray
    f_vv: np.ndarray  # (n_v,)
    c_vv: np.ndarray
    f_tt: np.ndarray  # (n_t,)
    c_tt: np.ndarray
    f_vt: np.ndarray  # (min(n_v, n_t),) lateral-torsion coupling through the pad lever arm
    c_vt: np.ndarray
    # pads (one value for every fastener); for the loss-factor model these are the
    # instantaneous stiffness k_ref w_inf and zero damping, from which the kernel takes
    # the pad deflection u = (k u) / (k_ref w_inf)
    kv: float
    cv: float
    kl: float
    cl: float
    kt: float         # k b^2, split vertical pad against torsion
    ct: float
    e_f: float        # lateral pad lever arm below the shear centre
    # fastener transforms
    transform: int
    S0: np.ndarray    # (N-1, N-1) DST-I matrix sin(pi j m / N)  [DST]
    fold: np.ndarray  # (n_max,) int bin of each mode  [DST]
    fold_sign: np.ndarray  # (n_max,) +1, -1 or 0  [DST]
    Sw: np.ndarray    # (n_f, n_w) sin(k x_j)  [DENSE]
    Sv: np.ndarray    # (n_f, n_v)
    St: np.ndarray    # (n_f, n_t)
    SwT: np.ndarray   # transposes, contiguous
    SvT: np.ndarray
    StT: np.ndarray
    fast_slab: np.ndarray  # (n_f,) int slab under each fastener
    fast_seat: np.ndarray  # (n_f,) int seat index on that slab
    # slabs
    seat_shape: np.ndarray   # (2 n_seat, n_s) plate mode shapes at rail seats, row r n_seat + s
    seat_shapeT: np.ndarray  # (n_s, 2 n_seat)
    k_s: np.ndarray   # (n_s,) slab modal stiffness (plate + foundation)
    c_s: np.ndarray   # (n_s,) slab modal damping (foundation)
    k_sl: float       # slab lateral support stiffness per slab
    c_sl: float
    slab_mean: np.ndarray  # (n_s,) mean of each plate mode over the slab area
    k_sv_area: float  # K_sv a b [N/m]
    c_sv_area: float  # C_sv a b [N s/m]
    # pad damping model (axlebox.track.fastener): PAD_VISCOUS or PAD_LOSS_FACTOR
    pad_model: int
    pad_ref: np.ndarray     # (3,) k_ref per channel (vertical, lateral, torsion)
    relax_w0: float         # w_0: static stiffness / k_ref
    relax_w: np.ndarray     # (n_mx,) Maxwell branch weights w_i (k_i / k_ref)
    relax_tau: np.ndarray   # (n_mx,) relaxation times tau_i [s]
    # absorbing ends (model.build_track absorber_length): graded rail-to-ground dashpots
    # at the fasteners near both window ends  [DST only]
    n_zone: int
    zone_fastener: np.ndarray  # (n_z,) int: fastener index
    zone_damping: np.ndarray   # (n_z, 2) dashpots on w' and v' (shear centre) [N s/m]
    S0_zone: np.ndarray        # (N-1, n_z) columns of S0 at those fasteners


class TrackWorkspace(NamedTuple):
    """Preallocated scratch and outputs of the kernel (see ``Track.workspace``)."""

    chan_in: np.ndarray    # (6, N-1) folded modal channels [DST] or (8, n_max) [DENSE]
    chan_out: np.ndarray   # (6, n_f) [DST] or (8, n_f) [DENSE] rail-side pad terms
    force_in: np.ndarray   # (6, n_f) point forces on the rails at the fasteners
    force_out: np.ndarray  # (6, N-1) [DST] or (6, n_max) [DENSE] their modal projections
    slab_comb: np.ndarray  # (n_slabs, n_s)
    seat_term: np.ndarray  # (n_slabs, 2 n_seat)
    seat_force: np.ndarray  # (n_slabs, 2 n_seat)
    slab_gen: np.ndarray   # (n_slabs, n_s)
    pad_force: np.ndarray  # (2, n_f, 3) output: pad forces [vertical, lateral, moment]
    # loss-factor pads: the internal state, advanced with the time loop
    pad_deflection: np.ndarray   # (2, n_f, 3) u at the last evaluation, per channel
    branch_stretch: np.ndarray   # (2, n_f, 3, n_mx) stretch s_i of each branch spring
    relax_decay: np.ndarray      # (n_mx,) e^{-dt/tau_i} (set by begin_stepping)
    relax_gain: np.ndarray       # (n_mx,) tau_i (1 - e^{-dt/tau_i}) / dt
    stepping: np.ndarray         # (1,) int64: FROZEN or ADVANCING
    zone_in: np.ndarray          # (6, N-1) folded rail velocities  [absorbing ends]
    zone_vel: np.ndarray         # (6, n_z) rail velocities at the absorber fasteners


@njit(cache=True, inline="always")
def rail_fields(tr, rail):
    """Offsets in q of rail ``rail``'s fields (:data:`RAIL_FIELDS`): the starts of W, Psi,
    V and Phi and the end of the rail's block."""
    o_w = tr.off_rail[rail]
    o_psi = o_w + tr.n_w
    o_v = o_psi + tr.n_psi
    o_phi = o_v + tr.n_v
    return o_w, o_psi, o_v, o_phi, o_phi + tr.n_t


@njit(cache=True, fastmath=_FAST, inline="always")
def _basis_row(n, dk, x, basis_sin, basis_cos):
    """sin(k dk x), cos(k dk x), k = 1..n, into the rows ``basis_sin``, ``basis_cos``.

    Angle addition in blocks of ``_BLOCK`` modes: a short table (cos j th, sin j th),
    j = 1.._BLOCK, then each block is the previous block's seed rotated by the table
    (independent products, so the loop vectorizes; error grows with the block count,
    ~1e-15 for 1000 modes)."""
    th = x * dk
    cb = math.cos(_BLOCK * th)
    sb = math.sin(_BLOCK * th)
    # table for the first block: rotation by th from (cos th, sin th)
    m = min(n, _BLOCK)
    s1, c1 = math.sin(th), math.cos(th)
    sj, cj = s1, c1
    for j in range(m):
        basis_sin[j] = sj
        basis_cos[j] = cj
        sj, cj = sj * c1 + cj * s1, cj * c1 - sj * s1
    k0 = _BLOCK
    cs, ss = cb, sb  # cos, sin of k0 th
    while k0 < n:
        m = min(n - k0, _BLOCK)
        for j in range(m):
            sj, cj = basis_sin[j], basis_cos[j]
            basis_sin[k0 + j] = ss * cj + cs * sj
            basis_cos[k0 + j] = cs * cj - ss * sj
        cs, ss = cs * cb - ss * sb, ss * cb + cs * sb
        k0 += _BLOCK


@njit(cache=True, fastmath=_FAST)
def wheel_basis(tr, wheel_x, basis_sin, basis_cos):
    """sin(k dk x) and cos(k dk x), k = 1..n_max, for each wheel position (rows), by
    :func:`_basis_row`.  Measured: a row costs about what copying it from the other
    wheel of the wheelset (same x) costs; :func:`wheelset_basis` computes one row per
    wheelset instead, for the paired layout."""
    for i in range(wheel_x.shape[0]):
        _basis_row(tr.n_max, tr.dk, wheel_x[i], basis_sin[i], basis_cos[i])


# The paired wheel layout of the coupled model: wheel 2 p on the left rail (0) and wheel
# 2 p + 1 on the right rail (1) at the same x, for wheelset p.  The basis then has one row
# per wheelset (row p), shared by both rails: half the sin/cos work and half the basis
# memory that the rail kinematics and the wheel loads stream through.
@njit(cache=True)
def wheelsets_paired(wheel_rail, wheel_x):
    """Whether the wheels are in the paired layout (see above), exactly (same x bits)."""
    n = wheel_rail.shape[0]
    if n % 2 != 0:
        return False
    for p in range(n // 2):
        if (wheel_rail[2 * p] != 0 or wheel_rail[2 * p + 1] != 1
                or wheel_x[2 * p] != wheel_x[2 * p + 1]):
            return False
    return True


@njit(cache=True, fastmath=_FAST)
def wheelset_basis(tr, wheel_x, basis_sin, basis_cos):
    """:func:`wheel_basis` for the paired layout: row p at wheel 2 p's x (rows n/2.. are
    not written).  The same numbers as :func:`wheel_basis`'s rows 2 p and 2 p + 1."""
    for p in range(wheel_x.shape[0] // 2):
        _basis_row(tr.n_max, tr.dk, wheel_x[2 * p], basis_sin[p], basis_cos[p])


@njit(cache=True, fastmath=_FAST)
def _dot3(a, b, s, cs, kv, n):
    """(sum a s, sum b s, sum a kv cs) over the first n entries."""
    x = y = z = 0.0
    for k in range(n):
        x += a[k] * s[k]
        y += b[k] * s[k]
        z += a[k] * kv[k] * cs[k]
    return x, y, z


@njit(cache=True, fastmath=_FAST)
def _dot2(a, b, s, n):
    x = y = 0.0
    for k in range(n):
        x += a[k] * s[k]
        y += b[k] * s[k]
    return x, y


@njit(cache=True, fastmath=_FAST)
def _dot1(a, s, n):
    x = 0.0
    for k in range(n):
        x += a[k] * s[k]
    return x


@njit(cache=True, inline="always")
def _rail_under_wheel(tr, q, qd, rail, s, c, out):
    """The 9 kinematics columns (see :func:`rail_at_wheels`) on ``rail`` from the basis
    rows s = sin(k dk x), c = cos(k dk x) at the wheel."""
    o, op, ov, ot, _ = rail_fields(tr, rail)
    out[PSI] = _dot1(q[op:ov], c, tr.n_psi)
    out[PHI], out[PHI_DOT] = _dot2(q[ot:ot + tr.n_t], qd[ot:ot + tr.n_t], s, tr.n_t)
    out[W], out[W_DOT], out[W_SLOPE] = _dot3(q[o:op], qd[o:op], s, c, tr.kvec, tr.n_w)
    out[V], out[V_DOT], out[V_SLOPE] = _dot3(q[ov:ot], qd[ov:ot], s, c, tr.kvec, tr.n_v)


@njit(cache=True)
def rail_at_wheels(tr, q, qd, wheel_rail, basis_sin, basis_cos, out):
    """Rail kinematics under each wheel: out[i, :] = (w, w', dw/dx, psi, v, v', dv/dx,
    phi, phi') at the wheel's x on rail ``wheel_rail[i]`` (0 left, 1 right); z down.

    These are the shear-centre displacements; a contact point at (y_c, -e_h) relative to
    the shear centre moves by (v + e_h phi, w + y_c phi) in (y, z)."""
    for i in range(wheel_rail.shape[0]):
        _rail_under_wheel(tr, q, qd, wheel_rail[i], basis_sin[i], basis_cos[i], out[i])


@njit(cache=True)
def rail_at_wheelsets(tr, q, qd, basis_sin, basis_cos, out):
    """:func:`rail_at_wheels` for the paired layout (basis from :func:`wheelset_basis`):
    rows 2 p (left rail) and 2 p + 1 (right rail) of ``out`` from basis row p."""
    for p in range(out.shape[0] // 2):
        for r in range(2):
            _rail_under_wheel(tr, q, qd, r, basis_sin[p], basis_cos[p], out[2 * p + r])


@njit(cache=True, inline="always")
def rail_at_wheelsets_on(tr, q, qd, rail, basis_sin, basis_cos, out):
    """:func:`rail_at_wheelsets` for one rail: rows 2 p + ``rail`` of ``out``."""
    for p in range(out.shape[0] // 2):
        _rail_under_wheel(tr, q, qd, rail, basis_sin[p], basis_cos[p], out[2 * p + rail])


@njit(cache=True)
def rail_point(tr, q, qd, rail, x, out):
    """Rail kinematics (the 9 columns of :func:`rail_at_wheels`) at one x on one rail."""
    n = tr.n_max
    ow, op, ov, ot, _ = rail_fields(tr, rail)
    for j in range(N_KINEMATICS):
        out[j] = 0.0
    for k in range(n):
        kk = (k + 1) * tr.dk
        s, c = math.sin(kk * x), math.cos(kk * x)
        if k < tr.n_w:
            out[W] += q[ow + k] * s
            out[W_DOT] += qd[ow + k] * s
            out[W_SLOPE] += q[ow + k] * kk * c
        if k < tr.n_psi:
            out[PSI] += q[op + k] * c
        if k < tr.n_v:
            out[V] += q[ov + k] * s
            out[V_DOT] += qd[ov + k] * s
            out[V_SLOPE] += q[ov + k] * kk * c
        if k < tr.n_t:
            out[PHI] += q[ot + k] * s
            out[PHI_DOT] += qd[ot + k] * s


@njit(cache=True, fastmath=_FAST)
def _diag_force(g, q, qd, k1, k2, c, n):
    """g = -(k1 + k2) q - c q' over n entries."""
    for k in range(n):
        g[k] = -(k1[k] + k2[k]) * q[k] - c[k] * qd[k]


@njit(cache=True, fastmath=_FAST)
def _timoshenko_force(gw, gp, qw, qp, k_wp, k_pp, n):
    """Shear coupling of the Timoshenko blocks: g_W -= k_wp Psi, g_Psi = -k_wp W - k_pp Psi."""
    for k in range(n):
        gw[k] -= k_wp[k] * qp[k]
        gp[k] = -k_wp[k] * qw[k] - k_pp[k] * qp[k]


@njit(cache=True, fastmath=_FAST)
def _stiffness_force(g, q, k, n):
    """g = -k q over n entries (the discrete-support form of :func:`_diag_force`)."""
    for j in range(n):
        g[j] = -k[j] * q[j]


@njit(cache=True)
def _internal_forces(tr, q, qd, gen):
    """Rail bending/shear/torsion, smeared support, slab plate + foundation: gen = -K q - C q'
    (:func:`rail_internal_forces` of each rail, then :func:`slab_internal_forces`)."""
    for r in range(2):
        rail_internal_forces(tr, q, qd, gen, r)
    slab_internal_forces(tr, q, qd, gen)


@njit(cache=True, inline="always")
def rail_internal_forces(tr, q, qd, gen, r):
    """Rail ``r``'s block of gen = -K q - C q'.  On discrete fasteners (n_f > 0) the
    smeared-support arrays are zero by construction (``model.build_track``) and the rails
    carry no damping of their own, so the rail blocks are -K q alone: a pass that does not
    stream five zero arrays."""
    o, op, ov, ot, oe = rail_fields(tr, r)
    if tr.n_f > 0:
        # the W pass and then the shear coupling, as below (fusing the two passes
        # changes the fused multiply-adds, so the last bits of the numbers)
        _stiffness_force(gen[o:op], q[o:op], tr.k_ww, tr.n_w)
        if tr.n_psi > 0:
            _timoshenko_force(gen[o:op], gen[op:ov], q[o:op], q[op:ov], tr.k_wp, tr.k_pp,
                              tr.n_psi)
        _stiffness_force(gen[ov:ot], q[ov:ot], tr.k_vv, tr.n_v)
        _stiffness_force(gen[ot:oe], q[ot:oe], tr.k_tt, tr.n_t)
        return
    _diag_force(gen[o:op], q[o:op], qd[o:op], tr.k_ww, tr.f_ww, tr.c_ww, tr.n_w)
    if tr.n_psi > 0:
        _timoshenko_force(gen[o:op], gen[op:ov], q[o:op], q[op:ov], tr.k_wp, tr.k_pp,
                          tr.n_psi)
    _diag_force(gen[ov:ot], q[ov:ot], qd[ov:ot], tr.k_vv, tr.f_vv, tr.c_vv, tr.n_v)
    _diag_force(gen[ot:oe], q[ot:oe], qd[ot:oe], tr.k_tt, tr.f_tt, tr.c_tt, tr.n_t)
    for k in range(tr.f_vt.shape[0]):
        gen[ov + k] -= tr.f_vt[k] * q[ot + k] + tr.c_vt[k] * qd[ot + k]
        gen[ot + k] -= tr.f_vt[k] * q[ov + k] + tr.c_vt[k] * qd[ov + k]


@njit(cache=True, inline="always")
def slab_internal_forces(tr, q, qd, gen):
    """The slabs' block of gen: plate modes on the foundation, lateral support."""
    n_s = tr.n_s
    for i in range(tr.n_slabs):
        b = tr.off_slab + i * n_s
        for m in range(n_s):
            gen[b + m] = -tr.k_s[m] * q[b + m] - tr.c_s[m] * qd[b + m]
        j = tr.off_slab_lat + i
        gen[j] = -tr.k_sl * q[j] - tr.c_sl * qd[j]


@njit(cache=True, fastmath=_FAST)
def _fold_into(B, row, q, qd, start, n, a, b, Z, zrow):
    """B[row, m-1] += sign * (a q + b q') for modes k = 1..n at q[start + k - 1], and, if
    ``zrow >= 0``, Z[zrow, m-1] += sign * q' in the same pass (the absorbing ends' folded
    rail velocity): sin(k pi j / N) = sin(m pi j / N) for k = 2 s N + m and
    -sin(m pi j / N) for k = (2 s + 1) N + (N - m); modes k = s N contribute nothing at
    the fasteners.  Direct indexing over the segments of N - 1 modes (no views, no
    calls; measured: views per segment are slower), in the order of the modes, so every
    bin sums its terms in mode order."""
    N = B.shape[1] + 1
    N1 = N - 1
    dst = B[row]  # contiguous rows: the loops vectorize
    zdst = Z[max(zrow, 0)]
    seg = 0
    while seg * N < n:
        lo = start + seg * N  # modes seg N + 1 .. seg N + N - 1
        top = min(N1, n - seg * N)
        if seg % 2 == 1:
            if zrow >= 0:
                for t in range(top):
                    dst[N1 - 1 - t] -= a * q[lo + t] + b * qd[lo + t]
                    zdst[N1 - 1 - t] -= qd[lo + t]
            else:
                for t in range(top):
                    dst[N1 - 1 - t] -= a * q[lo + t] + b * qd[lo + t]
        else:
            if zrow >= 0:
                for t in range(top):
                    dst[t] += a * q[lo + t] + b * qd[lo + t]
                    zdst[t] += qd[lo + t]
            else:
                for t in range(top):
                    dst[t] += a * q[lo + t] + b * qd[lo + t]
        seg += 1


@njit(cache=True, fastmath=_FAST)
def _fold_twice(B, row1, a1, b1, row2, a2, b2, q, qd, start, n):
    """:func:`_fold_into` of one field into two channel rows in one pass over its modes:
    B[row1] += fold(a1 q + b1 q'), B[row2] += fold(a2 q + b2 q') (the torsion modes feed
    the torsion channel and, through the pad's lever arm, the lateral one)."""
    N = B.shape[1] + 1
    N1 = N - 1
    d1 = B[row1]
    d2 = B[row2]
    seg = 0
    while seg * N < n:
        lo = start + seg * N
        top = min(N1, n - seg * N)
        if seg % 2 == 1:
            for t in range(top):
                x = q[lo + t]
                v = qd[lo + t]
                d1[N1 - 1 - t] -= a1 * x + b1 * v
                d2[N1 - 1 - t] -= a2 * x + b2 * v
        else:
            for t in range(top):
                x = q[lo + t]
                v = qd[lo + t]
                d1[t] += a1 * x + b1 * v
                d2[t] += a2 * x + b2 * v
        seg += 1


@njit(cache=True, fastmath=_FAST)
def _unfold_into(G, row, gen, start, n):
    """gen[start + k - 1] += sign * G[row, m - 1]: the transpose of :func:`_fold_into`."""
    N = G.shape[1] + 1
    N1 = N - 1
    src = G[row]
    seg = 0
    while seg * N < n:
        lo = start + seg * N
        top = min(N1, n - seg * N)
        if seg % 2 == 1:
            for t in range(top):
                gen[lo + t] -= src[N1 - 1 - t]
        else:
            for t in range(top):
                gen[lo + t] += src[t]
        seg += 1


@njit(cache=True)
def _rail_pad_terms_dst(tr, q, qd, ws):
    """Rail side of the pads at every fastener, by folding + one DST-I product.

    Channel rows (rail r, see CH_*): chan_out[CH_VERTICAL + r] = k_v w + c_v w',
    chan_out[CH_LATERAL + r] = k_l (v - e_f phi) + c_l (v - e_f phi)',
    chan_out[CH_TORSION + r] = k_t phi + c_t phi'.  With absorbing ends, also folds w' and
    v' into ``ws.zone_in`` (rows CH_VERTICAL + r, CH_LATERAL + r; for
    :func:`_absorber_forces`) in the same pass over the modes."""
    for r in range(2):
        fold_rail_dst(tr, q, qd, ws, r)
    np.dot(ws.chan_in, tr.S0, ws.chan_out)  # S0 symmetric: (S0 B^T)^T = B S0


@njit(cache=True, inline="always")
def fold_rail_dst(tr, q, qd, ws, r):
    """Rail ``r``'s rows of ``ws.chan_in`` (and of ``ws.zone_in`` with absorbing ends):
    its modes folded onto the DST bins (see :func:`_rail_pad_terms_dst`)."""
    B = ws.chan_in  # (N_CHANNELS, N-1) folded modal channels
    Z = ws.zone_in  # (4, N-1) folded w', v' for the absorbing ends
    vertical, lateral, torsion = CH_VERTICAL + r, CH_LATERAL + r, CH_TORSION + r
    B[vertical, :] = 0.0
    B[lateral, :] = 0.0
    B[torsion, :] = 0.0
    absorbing = tr.n_zone > 0
    if absorbing:
        Z[vertical, :] = 0.0
        Z[lateral, :] = 0.0
    o, _, ov, ot, _ = rail_fields(tr, r)
    _fold_into(B, vertical, q, qd, o, tr.n_w, tr.kv, tr.cv, Z, vertical if absorbing else -1)
    _fold_into(B, lateral, q, qd, ov, tr.n_v, tr.kl, tr.cl, Z, lateral if absorbing else -1)
    _fold_twice(B, lateral, -tr.e_f * tr.kl, -tr.e_f * tr.cl, torsion, tr.kt, tr.ct,
                q, qd, ot, tr.n_t)


@njit(cache=True, fastmath=_FAST)
def _rail_pad_terms_dense(tr, q, qd, ws):
    """As :func:`_rail_pad_terms_dst`, by dense matrix-vector products with
    S[j, k] = sin(k_k x_j) (n_f x n_modes)."""
    A = ws.chan_in  # (8, n_max): [w L, w R, v L, v R, tor L, tor R, lat-phi L, lat-phi R]
    for r in range(2):
        ow, _, ov, ot, _ = rail_fields(tr, r)
        for k in range(tr.n_w):
            A[CH_VERTICAL + r, k] = tr.kv * q[ow + k] + tr.cv * qd[ow + k]
        for k in range(tr.n_v):
            A[CH_LATERAL + r, k] = tr.kl * q[ov + k] + tr.cl * qd[ov + k]
        for k in range(tr.n_t):
            A[CH_TORSION + r, k] = tr.kt * q[ot + k] + tr.ct * qd[ot + k]
            A[CH_LEVER_DENSE + r, k] = -tr.e_f * (tr.kl * q[ot + k] + tr.cl * qd[ot + k])
    U = ws.chan_out  # (8, n_f)
    for r in range(2):
        np.dot(tr.Sw, A[CH_VERTICAL + r, :tr.n_w], U[CH_VERTICAL + r])
        np.dot(tr.Sv, A[CH_LATERAL + r, :tr.n_v], U[CH_LATERAL + r])
        np.dot(tr.St, A[CH_TORSION + r, :tr.n_t], U[CH_TORSION + r])
        np.dot(tr.St, A[CH_LEVER_DENSE + r, :tr.n_t], U[CH_LEVER_DENSE + r])
        for j in range(tr.n_f):
            U[CH_LATERAL + r, j] += U[CH_LEVER_DENSE + r, j]


@njit(cache=True)
def relaxing_pad_force(u, k_ref, w0, w, decay, gain, stretch, u_last, advance):
    """Force of a spring k_ref w_0 in parallel with Maxwell branches k_ref w_i (dashpot
    time tau_i) at deflection u (axlebox.track.fastener).  ``stretch`` (n_mx,) holds the
    branch springs' stretch s_i at the deflection ``u_last``; if ``advance``, they are
    first moved to u over one step: s_i <- e^{-dt/tau_i} s_i + tau_i (1 - e^{-dt/tau_i})
    (u - u_last) / dt (exact for u linear over the step).  F = k_ref (w_0 u + sum w_i s_i)."""
    f = w0 * u
    du = u - u_last
    for i in range(w.shape[0]):
        if advance:
            stretch[i] = decay[i] * stretch[i] + gain[i] * du
        f += w[i] * stretch[i]
    return k_ref * f


@njit(cache=True, fastmath=_FAST)
def _relax_pads(pad_force, deflection, stretch, k_ref, w0, w, decay, gain, advance):
    """Loss-factor pads: turn the instantaneous-stiffness forces k_ref w_inf u in
    ``pad_force`` (2, n_f, 3) into the pad law's forces, :func:`relaxing_pad_force` for
    every pad and channel in one tight loop (arrays only: a tuple argument would be
    copied per call); records u for the next step."""
    n_mx = w.shape[0]
    w_inf = w0
    for i in range(n_mx):
        w_inf += w[i]
    for r in range(2):
        for j in range(pad_force.shape[1]):
            for c in range(3):
                u = pad_force[r, j, c] / (k_ref[c] * w_inf)
                du = u - deflection[r, j, c]
                f = w0 * u
                for i in range(n_mx):
                    s_i = stretch[r, j, c, i]
                    if advance:
                        s_i = decay[i] * s_i + gain[i] * du
                        stretch[r, j, c, i] = s_i
                    f += w[i] * s_i
                deflection[r, j, c] = u
                pad_force[r, j, c] = k_ref[c] * f


@njit(cache=True)
def begin_stepping(tr, ws, dt):
    """Make ``ws`` advance the loss-factor pads' branch state by ``dt`` at every
    evaluation (call once before a time loop that evaluates the forces once per step;
    no effect for viscous pads)."""
    for i in range(tr.relax_tau.shape[0]):
        e = math.exp(-dt / tr.relax_tau[i])
        ws.relax_decay[i] = e
        ws.relax_gain[i] = tr.relax_tau[i] * (1.0 - e) / dt
    ws.stepping[0] = ADVANCING


@njit(cache=True, fastmath=_FAST)
def _pad_forces(tr, q, qd, ws):
    """Pad forces = rail-side terms minus slab-side terms.  Fills the point forces on the
    rails at the fasteners (force_in rows: vertical, lateral, torsion per rail), the seat
    forces on the slabs (seat_force; :func:`add_slab_pad_forces` projects them) and the
    pad_force output.  Loss-factor
    pads: the terms are k_ref w_inf u, turned into forces by the relaxing pad law."""
    if tr.n_slabs > 0:
        for i in range(tr.n_slabs):
            b = tr.off_slab + i * tr.n_s
            for m in range(tr.n_s):
                ws.slab_comb[i, m] = tr.kv * q[b + m] + tr.cv * qd[b + m]
        np.dot(ws.slab_comb, tr.seat_shapeT, ws.seat_term)
        ws.seat_force[:, :] = 0.0
    U, F, P = ws.chan_out, ws.force_in, ws.pad_force
    for j in range(tr.n_f):
        si, s = tr.fast_slab[j], tr.fast_seat[j]
        for r in range(2):
            fv = U[CH_VERTICAL + r, j]
            fl = U[CH_LATERAL + r, j]
            if tr.n_slabs > 0:
                fv -= ws.seat_term[si, r * tr.n_seat + s]
                jl = tr.off_slab_lat + si
                fl -= tr.kl * q[jl] + tr.cl * qd[jl]
            P[r, j, PAD_VERTICAL] = fv
            P[r, j, PAD_LATERAL] = fl
            P[r, j, PAD_MOMENT] = U[CH_TORSION + r, j]
    if tr.pad_model == PAD_LOSS_FACTOR:
        _relax_pads(P, ws.pad_deflection, ws.branch_stretch, tr.pad_ref, tr.relax_w0,
                    tr.relax_w, ws.relax_decay, ws.relax_gain, ws.stepping[0] == ADVANCING)
    for j in range(tr.n_f):
        si, s = tr.fast_slab[j], tr.fast_seat[j]
        for r in range(2):
            fv, fl, mt = P[r, j, PAD_VERTICAL], P[r, j, PAD_LATERAL], P[r, j, PAD_MOMENT]
            if tr.n_slabs > 0:
                ws.seat_force[si, r * tr.n_seat + s] += fv
            F[CH_VERTICAL + r, j] = -fv
            F[CH_LATERAL + r, j] = -fl
            F[CH_TORSION + r, j] = -mt + tr.e_f * fl


@njit(cache=True)
def _absorber_forces(tr, q, qd, ws):
    """Absorbing ends: rail velocities w', v' (shear centre) at the absorber fasteners
    (q' folded onto the DST bins by :func:`_rail_pad_terms_dst`, then only the needed DST
    columns) and their dashpot forces on the rails, added to the fastener point forces
    (force_in rows as in :func:`_pad_forces`).  No torsion dashpot: rail torsion has a
    small effective inertia, and a dashpot on it would set the explicit step limit
    (dt < m_eff / c)."""
    np.dot(ws.zone_in[:4], tr.S0_zone, ws.zone_vel)
    F = ws.force_in
    for z in range(tr.n_zone):
        j = tr.zone_fastener[z]
        for r in range(2):
            F[CH_VERTICAL + r, j] -= tr.zone_damping[z, 0] * ws.zone_vel[CH_VERTICAL + r, z]
            F[CH_LATERAL + r, j] -= tr.zone_damping[z, 1] * ws.zone_vel[CH_LATERAL + r, z]


@njit(cache=True)
def _add_pad_forces_dst(tr, ws, gen):
    np.dot(ws.force_in, tr.S0, ws.force_out)  # (N_CHANNELS, N-1)
    for r in range(2):
        unfold_rail_dst(tr, ws, gen, r)


@njit(cache=True, inline="always")
def unfold_rail_dst(tr, ws, gen, r):
    """The pad forces' modal projections (``ws.force_out``) added to rail ``r``'s block."""
    o, _, ov, ot, _ = rail_fields(tr, r)
    _unfold_into(ws.force_out, CH_VERTICAL + r, gen, o, tr.n_w)
    _unfold_into(ws.force_out, CH_LATERAL + r, gen, ov, tr.n_v)
    _unfold_into(ws.force_out, CH_TORSION + r, gen, ot, tr.n_t)


@njit(cache=True, fastmath=_FAST)
def _add_pad_forces_dense(tr, ws, gen):
    F, G = ws.force_in, ws.force_out  # (6, n_f), (6, n_max)
    for r in range(2):
        np.dot(tr.SwT, F[CH_VERTICAL + r], G[CH_VERTICAL + r, :tr.n_w])
        np.dot(tr.SvT, F[CH_LATERAL + r], G[CH_LATERAL + r, :tr.n_v])
        np.dot(tr.StT, F[CH_TORSION + r], G[CH_TORSION + r, :tr.n_t])
        ow, _, ov, ot, _ = rail_fields(tr, r)
        for k in range(tr.n_w):
            gen[ow + k] += G[CH_VERTICAL + r, k]
        for k in range(tr.n_v):
            gen[ov + k] += G[CH_LATERAL + r, k]
        for k in range(tr.n_t):
            gen[ot + k] += G[CH_TORSION + r, k]


@njit(cache=True, fastmath=_FAST)
def add_slab_pad_forces(tr, ws, gen):
    """The pads' forces on the slabs (``ws.seat_force``, ``ws.pad_force``, from
    :func:`_pad_forces`) added to the slabs' block of gen: plate modes and lateral."""
    np.dot(ws.seat_force, tr.seat_shape, ws.slab_gen)
    for i in range(tr.n_slabs):
        b = tr.off_slab + i * tr.n_s
        for m in range(tr.n_s):
            gen[b + m] += ws.slab_gen[i, m]
    for j in range(tr.n_f):
        si = tr.fast_slab[j]
        gen[tr.off_slab_lat + si] += ws.pad_force[0, j, PAD_LATERAL] + ws.pad_force[1, j, PAD_LATERAL]


@njit(cache=True, fastmath=_FAST)
def _axpy(y, a, x, n):
    for k in range(n):
        y[k] += a * x[k]


@njit(cache=True)
def _add_wheel_loads(tr, wheel_rail, basis_sin, wheel_loads, gen):
    """Generalized forces of the wheel loads: Q_k += F sin(k_k x_wheel) per field."""
    for i in range(wheel_rail.shape[0]):
        o, _, ov, ot, _ = rail_fields(tr, wheel_rail[i])
        s = basis_sin[i]
        _axpy(gen[o:o + tr.n_w], wheel_loads[i, F_Z], s, tr.n_w)
        _axpy(gen[ov:ot], wheel_loads[i, F_Y], s, tr.n_v)
        _axpy(gen[ot:ot + tr.n_t], wheel_loads[i, M_X], s, tr.n_t)


@njit(cache=True)
def track_forces(tr, ws, q, qd, gen):
    """Generalized forces of the track without the wheel loads: internal, pads, slabs,
    absorbing ends (fills ``ws.pad_force``)."""
    _internal_forces(tr, q, qd, gen)
    if tr.n_f > 0:
        if tr.transform == TRANSFORM_DST:
            _rail_pad_terms_dst(tr, q, qd, ws)
        else:
            _rail_pad_terms_dense(tr, q, qd, ws)
        _pad_forces(tr, q, qd, ws)
        if tr.n_zone > 0:
            _absorber_forces(tr, q, qd, ws)
        if tr.transform == TRANSFORM_DST:
            _add_pad_forces_dst(tr, ws, gen)
        else:
            _add_pad_forces_dense(tr, ws, gen)
        if tr.n_slabs > 0:
            add_slab_pad_forces(tr, ws, gen)


@njit(cache=True, inline="always")
def fastener_forces_dst(tr, ws, q, qd, gen):
    """The fastener-domain middle of :func:`track_forces` on the DST path, once both rails
    are folded (:func:`fold_rail_dst`): the DST to the fasteners, the pad and absorber
    forces, the DST back (``ws.force_out``, for :func:`unfold_rail_dst`); the pads' forces
    on the slabs follow with :func:`add_slab_pad_forces`."""
    np.dot(ws.chan_in, tr.S0, ws.chan_out)
    _pad_forces(tr, q, qd, ws)
    if tr.n_zone > 0:
        _absorber_forces(tr, q, qd, ws)
    np.dot(ws.force_in, tr.S0, ws.force_out)


@njit(cache=True)
def _scale_by_inverse_mass(tr, gen, start, stop):
    g = gen[start:stop]
    inv_m = tr.inv_mass[start:stop]
    for j in range(stop - start):
        g[j] *= inv_m[j]


@njit(cache=True)
def track_accelerations(tr, ws, q, qd, wheel_rail, basis_sin, wheel_loads, qdd):
    """Generalized accelerations q'' of the track (written into ``qdd``).

    ``wheel_rail[i]`` (0 left, 1 right), ``basis_sin`` from :func:`wheel_basis` at the
    wheels' x, ``wheel_loads[i] = (F_z, F_y, M_x)``: the force the wheel puts on the rail
    (track frame, z down) and its moment about the rail's shear centre.  Also fills
    ``ws.pad_force``.
    """
    track_forces(tr, ws, q, qd, qdd)
    _add_wheel_loads(tr, wheel_rail, basis_sin, wheel_loads, qdd)
    _scale_by_inverse_mass(tr, qdd, 0, qdd.shape[0])


@njit(cache=True, fastmath={"contract"})
def _loads_and_scale(gen, inv_mass, start, n, basis_sin, wheel_loads, rail, column):
    """gen[start + k] = (gen + sum_p F_p sin(k_k x_p)) / m over one rail field, the
    wheelsets' loads added in wheelset order, each a fused multiply-add, as
    :func:`_add_wheel_loads` adds them (so the same numbers).  Four wheelsets (the car)
    in one vectorized pass; other counts one pass per wheelset."""
    n_pairs = wheel_loads.shape[0] // 2
    g = gen[start:start + n]  # views: indices the compiler sees in range (vectorizes)
    inv_m = inv_mass[start:start + n]
    if n_pairs == 4:
        f0 = wheel_loads[rail, column]
        f1 = wheel_loads[2 + rail, column]
        f2 = wheel_loads[4 + rail, column]
        f3 = wheel_loads[6 + rail, column]
        s0, s1, s2, s3 = basis_sin[0, :n], basis_sin[1, :n], basis_sin[2, :n], basis_sin[3, :n]
        for k in range(n):
            acc = g[k] + f0 * s0[k]
            acc = acc + f1 * s1[k]
            acc = acc + f2 * s2[k]
            acc = acc + f3 * s3[k]
            g[k] = acc * inv_m[k]
        return
    for p in range(n_pairs):
        f = wheel_loads[2 * p + rail, column]
        s_p = basis_sin[p, :n]
        for k in range(n):
            g[k] += f * s_p[k]
    for k in range(n):
        g[k] *= inv_m[k]


@njit(cache=True, inline="always")
def rail_accelerations(tr, qdd, basis_sin, wheel_loads, rail):
    """Rail ``rail``'s block of q'' from its generalized forces in ``qdd``: the paired
    wheelsets' loads added and the result scaled by 1/m, one pass per field."""
    o, op, ov, ot, _ = rail_fields(tr, rail)
    _loads_and_scale(qdd, tr.inv_mass, o, tr.n_w, basis_sin, wheel_loads, rail, F_Z)
    _scale_by_inverse_mass(tr, qdd, op, ov)
    _loads_and_scale(qdd, tr.inv_mass, ov, tr.n_v, basis_sin, wheel_loads, rail, F_Y)
    _loads_and_scale(qdd, tr.inv_mass, ot, tr.n_t, basis_sin, wheel_loads, rail, M_X)


@njit(cache=True, inline="always")
def slab_accelerations(tr, qdd):
    """The slabs' block of q'' from their generalized forces in ``qdd`` (scaled by 1/m)."""
    _scale_by_inverse_mass(tr, qdd, tr.off_slab, qdd.shape[0])


@njit(cache=True)
def wheelset_track_accelerations(tr, ws, q, qd, basis_sin, wheel_loads, qdd):
    """:func:`track_accelerations` for the paired layout (basis from
    :func:`wheelset_basis`): the wheel loads are added and the result scaled by 1/m in one
    pass per field (the same additions in the same order, so the same numbers).  The
    parts (:func:`track_forces`, :func:`rail_accelerations` per rail,
    :func:`slab_accelerations`) are independent, so the two-thread step runs them apart;
    here they are written out (measured: calls of the parts, each taking the track tuple,
    cost ~1 us per step)."""
    track_forces(tr, ws, q, qd, qdd)
    for r in range(2):
        o, op, ov, ot, oe = rail_fields(tr, r)
        _loads_and_scale(qdd, tr.inv_mass, o, tr.n_w, basis_sin, wheel_loads, r, F_Z)
        _scale_by_inverse_mass(tr, qdd, op, ov)
        _loads_and_scale(qdd, tr.inv_mass, ov, tr.n_v, basis_sin, wheel_loads, r, F_Y)
        _loads_and_scale(qdd, tr.inv_mass, ot, tr.n_t, basis_sin, wheel_loads, r, M_X)
    _scale_by_inverse_mass(tr, qdd, tr.off_slab, qdd.shape[0])


@njit(cache=True)
def track_step(tr, ws, q, qd, wheel_rail, wheel_x, wheel_loads, basis_sin, basis_cos,
               kin, qdd):
    """One force evaluation as the coupled loop uses it: basis at the wheels, rail
    kinematics under them (``kin``), then q'' for the given wheel loads."""
    wheel_basis(tr, wheel_x, basis_sin, basis_cos)
    rail_at_wheels(tr, q, qd, wheel_rail, basis_sin, basis_cos, kin)
    track_accelerations(tr, ws, q, qd, wheel_rail, basis_sin, wheel_loads, qdd)


@njit(cache=True)
def contact_load_on_rail(f_y, f_z, y_c, h_c, out):
    """The kernel's wheel-load row (F_z, F_y, M_x) for a contact force (f_y, f_z) on the
    rail (track frame, z down) acting at lateral offset y_c from the rail centre line and
    height h_c above the shear centre: M_x = y_c f_z + h_c f_y (docs/model.md sec. 7)."""
    out[F_Z] = f_z
    out[F_Y] = f_y
    out[M_X] = y_c * f_z + h_c * f_y


@njit(cache=True)
def contact_point_motion(kin_row, y_c, h_c):
    """(dy, dz, dy', dz') of the rail material point at (y_c, h_c above the shear centre)
    from one row of :func:`rail_at_wheels`: dy = v + h_c phi, dz = w + y_c phi (small
    rotation); the transpose of :func:`contact_load_on_rail`."""
    return (kin_row[V] + h_c * kin_row[PHI], kin_row[W] + y_c * kin_row[PHI],
            kin_row[V_DOT] + h_c * kin_row[PHI_DOT], kin_row[W_DOT] + y_c * kin_row[PHI_DOT])


@njit(cache=True)
def support_forces(tr, q, qd, out):
    """Force each slab puts on its support (CA mortar + base), out[i] = (vertical, down
    positive; lateral, +y): K_sv int w dA + C_sv int w' dA = K_sv a b sum_m mean_m q_m
    + ..., and K_sh y + C_sh y'."""
    for i in range(tr.n_slabs):
        b = tr.off_slab + i * tr.n_s
        w = wd = 0.0
        for m in range(tr.n_s):
            w += tr.slab_mean[m] * q[b + m]
            wd += tr.slab_mean[m] * qd[b + m]
        out[i, 0] = tr.k_sv_area * w + tr.c_sv_area * wd
        j = tr.off_slab_lat + i
        out[i, 1] = tr.k_sl * q[j] + tr.c_sl * qd[j]


class WindowArrays(NamedTuple):
    """Projection of the track state onto a window moved forward by ``shift`` (see
    :func:`axlebox.track.model.moving_window`)."""

    shift: float          # [m], a whole number of slab pitches
    shift_slabs: int
    P_w: np.ndarray       # (n_w, n_w) sine-mode projection
    P_psi: np.ndarray     # (n_psi, n_psi) cosine-mode projection
    P_v: np.ndarray
    P_t: np.ndarray
    buf: np.ndarray       # (n_max,) scratch


@njit(cache=True)
def shift_window(tr, win, vec):
    """Re-express a generalized vector (q, q', q'' or an older q'') on the window moved
    forward by ``win.shift``: rail fields are projected, f_new(x) = f_old(x + shift) on
    [0, L - shift] and 0 beyond; slabs move back by ``shift_slabs`` and new slabs enter
    at rest.  Apply it to every stored state vector at the same step."""
    for r in range(2):
        shift_rail(tr, win, vec, r, win.buf)
    shift_slabs(tr, win, vec)


@njit(cache=True, inline="always")
def shift_rail(tr, win, vec, r, buf):
    """Rail ``r``'s fields of :func:`shift_window` (``buf``: scratch of n_max)."""
    ow, op, ov, ot, _ = rail_fields(tr, r)
    for P, start, n in ((win.P_w, ow, tr.n_w), (win.P_psi, op, tr.n_psi),
                        (win.P_v, ov, tr.n_v), (win.P_t, ot, tr.n_t)):
        if n > 0:
            np.dot(P, vec[start:start + n], buf[:n])
            vec[start:start + n] = buf[:n]


@njit(cache=True, inline="always")
def shift_slabs(tr, win, vec):
    """The slabs' part of :func:`shift_window`."""
    m = win.shift_slabs
    for i in range(tr.n_slabs):
        src = i + m
        b = tr.off_slab + i * tr.n_s
        for k in range(tr.n_s):
            vec[b + k] = vec[tr.off_slab + src * tr.n_s + k] if src < tr.n_slabs else 0.0
        vec[tr.off_slab_lat + i] = vec[tr.off_slab_lat + src] if src < tr.n_slabs else 0.0


@njit(cache=True)
def shift_pad_memory(tr, ws, n_fasteners):
    """Move the loss-factor pads' state back by ``n_fasteners`` with the window; the
    fasteners entering at the front are at rest (u = 0, relaxed)."""
    n_f = tr.n_f
    for j in range(n_f):
        src = j + n_fasteners
        for r in range(2):
            for c in range(3):
                if src < n_f:
                    ws.pad_deflection[r, j, c] = ws.pad_deflection[r, src, c]
                    for i in range(ws.branch_stretch.shape[3]):
                        ws.branch_stretch[r, j, c, i] = ws.branch_stretch[r, src, c, i]
                else:
                    ws.pad_deflection[r, j, c] = 0.0
                    for i in range(ws.branch_stretch.shape[3]):
                        ws.branch_stretch[r, j, c, i] = 0.0


@njit(cache=True, inline="always")
def window_due(wheel_x, shift_beyond):
    """Whether the rearmost wheel's window x is at or beyond ``shift_beyond``."""
    x_rear = wheel_x[0]
    for i in range(wheel_x.shape[0]):
        x_rear = min(x_rear, wheel_x[i])
    return x_rear >= shift_beyond


@njit(cache=True)
def window_step(tr, win, shift_beyond, wheel_x, q, qd, a_prev, ws):
    """Move the window if the rearmost wheel's window x is at or beyond ``shift_beyond``
    (see ``model.plan_track``): project q, q' and the two-step method's previous
    accelerations, move the loss-factor pads' state in ``ws`` with them, and move the
    wheels back by the shift.  Returns the shift [m] (0 if none); the caller adds it to
    the window origin and then evaluates the new accelerations as usual."""
    if not window_due(wheel_x, shift_beyond):
        return 0.0
    shift_window(tr, win, q)
    shift_window(tr, win, qd)
    shift_window(tr, win, a_prev)
    if tr.pad_model == PAD_LOSS_FACTOR:
        shift_pad_memory(tr, ws, win.shift_slabs * tr.n_seat)
    for i in range(wheel_x.shape[0]):
        wheel_x[i] -= win.shift
    return win.shift
