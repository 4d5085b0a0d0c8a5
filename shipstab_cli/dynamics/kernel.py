"""The numba time-domain core: one call integrates one realisation (design §6, §8).

State vector ``y`` (float64):

==========  =====================================================================
y[0:3]      CoG position in earth axes (x, y, z), m; z = 0 is the calm water plane
y[3:6]      attitude, Euler angles (φ roll, θ pitch, ψ yaw), rad, z-y-x convention
            R = R_z(ψ) R_y(θ) R_x(φ) maps body to earth axes (the hydrostatics pose
            convention with ψ = 0). Euler angles are chosen over a quaternion because
            roll *is* the capsize criterion and pitch never approaches ±90°, the only
            singularity; they also keep the state human-readable.
y[6:9]      body-axis velocity of the CoG (u, v, w), m/s
y[9:12]     body-axis angular velocity (p, q, r), rad/s
y[12:12+nr] radiation memory states (state-space model)
y[..+nc]    floodwater volume of each compartment, m³ (μ applied: the water itself)
y[-1]       cumulative volume that entered from the sea, m³ (mass-balance check)
==========  =====================================================================

Equations of motion about the CoG in body axes (Fossen 2011, §3.3, zero speed):

    (M_RB + A∞ + M_w) ν̇ = F_hs+FK + F_g + F_w + F_rad,mem + F_diff + F_visc + F_springs
                          − C_RB(ν) ν

with M_RB = diag(m, m, m, I) (I the inertia tensor about G in body axes), the rigid-body
Coriolis–centripetal terms [ω × m v; ω × I ω], and the floodwater as point masses m_c at
their centroids r_c (body axes, from G): M_w = Σ m_c [[1, −[r_c]×], [[r_c]×, −[r_c]×²]] and
F_w their weights (:mod:`shipstab_cli.flooding.kernel`). A∞ and the memory model come from the BEM
database about the mean position; they are applied in body axes, the usual seakeeping
approximation for a ship at zero speed.

Hydrostatics + Froude–Krylov: the total incident pressure p = ρ g (η_d(s, z′) − z) with
Wheeler stretching (z′ = z − η in deep water) is evaluated at every hull vertex below the
incident surface and integrated exactly as a linear function over every flat (clipped)
triangle:  F = −∫ p n dS, M = −∫ p (r − r_G) × n dS. For a long-crested sea the dynamic
pressure depends on the position along the propagation direction s = x cos β + y sin β and on
z′ only; it is tabulated on a grid of s (spacing ``ds``) and of fixed z′ levels (design §8)
and interpolated bilinearly. In calm water the pressure is exactly linear and the forces equal
the hydrostatics kernel's to round-off.

Time step: fourth-order Runge–Kutta–Nyström (Nyström 1925; the classical scheme of Kreyszig,
*Advanced Engineering Mathematics*, §21.3, for y″ = f(t, y, y′)) in the positions and Euler
angles q = y[0:6], their rates q̇ = J(q) ν and the first-order rest z = y[12:] (memory states,
floodwater), with f = q̈ = J̇ ν + J ν̇ (:func:`_qdd`) and h = dt:

    k₁ = f(t, q, q̇)                              q₂ = q + h/2 q̇ + h²/8 k₁
    k₂ = f(t + h/2, q₂, q̇ + h/2 k₁)              k₃ = f(t + h/2, q₂, q̇ + h/2 k₂)
    k₄ = f(t + h, q + h q̇ + h²/2 k₃, q̇ + h k₃)
    q ← q + h q̇ + h²/6 (k₁ + k₂ + k₃),   q̇ ← q̇ + h/6 (k₁ + 2k₂ + 2k₃ + k₄)

and z by the classical RK4 weights at the same stages (z is a "velocity" whose "position" no
force depends on, so the scheme stays Nyström's, of order 4 for f depending on q̇ too: tested
at ratio 16 per halving of dt). Its stages 2 and 3 share the time and q, and the hull pressure
forces depend on (t, q) alone, so they are integrated three times per step instead of RK4's
four: ~25 % less time per step. Against RK4 at the same step it is the more accurate scheme
here (300 s of the bench sea on the DTMB 5415 at 0.1 s: heave, roll, sway and pitch within
1.0–2.2e-4 of their ranges of RK4 at 0.0125 s, RK4 at 0.1 s 2.7–5.3e-4; for an undamped
oscillator at ω dt = 0.1 it loses 1.7e-9 of the amplitude per step against RK4's 6.9e-9).
The memory states and the floodwater keep RK4's stability region (the bound of
``retardation.RK4_MEMORY_RADIUS``); for the oscillations it ends at ω dt ≈ 2.6 (RK4 2.8).
ν is carried as y[6:12] between steps (ν = J⁻¹ q̇, :func:`_nu_from_qdot`).

How the time loop keeps this cheap (issue 4; design §8):

* The s grid is fixed to the earth, s_j = j·ds (j integer), so a table depends on the time
  alone: the step evaluates stages 2 and 3 at the same t + dt/2 and stage 4 at the next t,
  and two cached tables (:func:`_update_table`) serve the four stages — per step two tables
  of the rows under the hull, extended by the few rows a later stage's pose needs. (The grid
  used to start at the hull's smallest s in each stage; the linear-interpolation error, at
  most (ds²/8) Σ a_i k_i², is now a fixed function of the earth position instead of moving
  with the ship: the motions differ from the old grid by less than they do between ds and
  ds/2.) Only the z′ columns that the lowest hull point can reach are built (more are added
  if a later stage goes deeper). A table is the product (rows × components)·(components ×
  levels), in 4 × 3 register blocks (:func:`_gemm`), in float32: the cosine rows and the
  depth-amplitude matrix a_i f_i(z′_l) are rounded to float32 for the product (8 SIMD lanes
  instead of 4, ~1.5× faster) and the sums accumulate in float32; the table itself, the
  phasors and all the time stepping stay float64 (the phasor chains run over 18,000 steps, a
  table is built from scratch each time). Safe because a table entry's float32 error
  (≲ 1e-6 of Σ a_i, i.e. ~1e-6 m) is far below the table's own interpolation error (a few %
  of the head between rows and levels): over 300 s of the bench sea, roll, heave and sway of
  the DTMB 5415 and of the box barge differ from the float64 product by ≤ 1.5e-7 of their
  ranges (the slowest-varying small motions, pitch/yaw/surge of the box, by ≤ 3e-6 of their
  tiny ranges). The cosines along s come from the angle-addition recurrence across the
  components (:func:`_recur`), started from the other table's first-row phasors times
  e^{−iω dt/2} and the row shift (exact cos/sin every 256 such products), not from
  2 × 120 cos/sin per table.
* The pressure integral over a fully wetted flat triangle is linear in its three vertex
  pressures with weights fixed in body axes, so the sum over all fully wetted triangles is
  Σ_v p_v W_v with per-vertex weights W_v (6,) precomputed once (:func:`hull_weights`); only
  the triangles the surface cuts are clipped (in body axes: clipping commutes with the rigid
  motion), with the same polygons and fans as before, and their corner terms replaced by the
  clipped integral (:func:`_hull_core`). Vertices above the highest tabulated elevation are
  dry without a look-up; the z′ bracket is a table look-up. Same results to round-off.
  The pressure loop's time is the latency of its chain of dependent loads (position → row →
  η → ζ → level bracket → head), so the chain is kept short: the vertices' positions along s
  come in table rows (x = s/ds, :func:`_place_zs`, one multiplication folded into the
  vectorised placement), the row bracket needs no clamping when the table holds every
  vertex's rows (always, unless a yaw beyond the table's ±20° allowance cuts it short), and
  each level bin carries its bracket's interpolation coefficients (:func:`level_affine`):
  1–5 % less time per stage on the DTMB 5415, the same results to round-off.
  With the vertices sorted by height and the faces by their lowest vertex (:func:`hull_order`),
  only the faces between the last wet and the first dry vertex index can be cut, so the cut
  scan looks at a narrow band of faces (:func:`face_span`) and the weighted sum stops after
  the last wet vertex. A cut face's one or two wet sub-triangles are fractions of the face
  with points that are combinations of its corners, so its correction (clipped integral minus
  the corner terms) is four scalars times per-face constants (the area vector N and v_c × N,
  :func:`face_weights`), the odd corner picked by indexed loads: ~30 % less time in
  :func:`_hull_cut`, the same integrals to round-off (≤ 1e-11 of the corrections).
* Floodwater (issue 5): compartment meshes with fewer triangles for the same surfaces
  (:func:`merge_planar`), a free-surface warm start that follows the ship's rotation
  (:func:`_floodwater`), and opening panels above the water on both sides skipped
  (:func:`_openings`). The warm start changes the level within the free-surface solver's
  own tolerance (1e-6 of the water volume), the rest is round-off.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..flooding.kernel import free_surface, panel_flow, solve6

# Outcome codes of :func:`simulate`.
SURVIVE, CAPSIZE_ROLL, CAPSIZE_MEAN_HEEL, DIVERGED, SINK = 0, 1, 2, 3, 4

# Indices into the parameter vector ``par`` of :func:`simulate`.
(P_RHO, P_G, P_MASS, P_DT, P_DURATION, P_RAMP, P_COSB, P_SINB, P_DS, P_NS, P_CAP_ROLL,
 P_CAP_HEEL, P_CAP_WINDOW, P_B44_LIN, P_B44_QUAD, P_K_SURGE, P_K_SWAY, P_K_YAW, P_C_SURGE,
 P_C_SWAY, P_C_YAW, P_REC_EVERY, P_DEPTH, P_CAPTIVE, P_ZLIM) = range(25)
N_PAR = 25

# A vertex is dry without a look-up when it is this far (m) above the highest tabulated
# elevation; the bound on the deepest z′ gets the same margin (round-off of the interpolant).
_EPS_Z = 1e-9


@nb.njit(cache=True)
def rotation_matrix(phi: float, theta: float, psi: float, out: np.ndarray) -> None:
    """R = R_z(ψ) R_y(θ) R_x(φ), body → earth, into ``out`` (3, 3)."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    out[0, 0] = cp * ct
    out[0, 1] = cp * st * sf - sp * cf
    out[0, 2] = cp * st * cf + sp * sf
    out[1, 0] = sp * ct
    out[1, 1] = sp * st * sf + cp * cf
    out[1, 2] = sp * st * cf - cp * sf
    out[2, 0] = -st
    out[2, 1] = ct * sf
    out[2, 2] = ct * cf


# -- wave table ---------------------------------------------------------------------------------

@nb.njit(cache=True)
def _exact_phasor(t: float, s_start: float, omega: np.ndarray, k: np.ndarray,
                  phase: np.ndarray, cvec: np.ndarray, svec: np.ndarray) -> None:
    """(cvec, svec)_i ← (cos, sin)(k_i s_start − ω_i t + φ_i)."""
    for i in range(omega.shape[0]):
        th = k[i] * s_start - omega[i] * t + phase[i]
        cvec[i] = math.cos(th)
        svec[i] = math.sin(th)


@nb.njit(cache=True)
def _recur(n_rows: int, dc: np.ndarray, dsn: np.ndarray, cvec: np.ndarray, svec: np.ndarray,
           cos_work: np.ndarray) -> None:
    """cos_work[r, i] ← Re of (cvec + i svec)_i (dc + i dsn)_i^r, r < n_rows, by the
    angle-addition recurrence; (cvec, svec) are left at r = n_rows. The inner loop runs across
    the components (independent, so it vectorises instead of waiting on one chain)."""
    n_c = cvec.shape[0]
    for r in range(n_rows):
        row = cos_work[r]
        for i in range(n_c):
            c = cvec[i]
            s = svec[i]
            row[i] = c
            cvec[i] = c * dc[i] - s * dsn[i]
            svec[i] = s * dc[i] + c * dsn[i]


@nb.njit(cache=True)
def _cos_rows(
    t: float, s_start: float, n_rows: int, omega: np.ndarray, k: np.ndarray, phase: np.ndarray,
    dc: np.ndarray, dsn: np.ndarray, cvec: np.ndarray, svec: np.ndarray, cos_work: np.ndarray,
) -> None:
    """cos_work[r, i] = cos(k_i (s_start + r ds) − ω_i t + φ_i), r < n_rows, with
    (dc, dsn) = (cos k_i ds, sin k_i ds): one exact cos/sin per component, then :func:`_recur`.
    cvec, svec (n_c,) scratch."""
    _exact_phasor(t, s_start, omega, k, phase, cvec, svec)
    _recur(n_rows, dc, dsn, cvec, svec, cos_work)


@nb.njit(cache=True)
def _rotate(cvec: np.ndarray, svec: np.ndarray, mc: np.ndarray, ms: np.ndarray,
            times: int, conj: bool) -> None:
    """(cvec + i svec) ← (cvec + i svec)·(mc ± i ms)^times, component-wise (− if conj)."""
    sg = -1.0 if conj else 1.0
    for _ in range(times):
        for i in range(cvec.shape[0]):
            c = cvec[i]
            s = svec[i]
            cvec[i] = c * mc[i] - sg * s * ms[i]
            svec[i] = s * mc[i] + sg * c * ms[i]


# fastmath (reassociation) lets LLVM vectorise the component sums; results stay deterministic
# for a given machine and build, which is what reproducibility needs here.
@nb.njit(cache=True, fastmath=True)
def _gemm(cos_work: np.ndarray, n_rows: int, amp: np.ndarray, tab: np.ndarray, dst0: int,
          c0: int, c1: int, ramp: float) -> None:
    """tab[dst0 + r, l] = ramp Σ_i cos_work[r, i] amp[l, i] for r < n_rows, c0 ≤ l < c1.

    4 rows × 3 columns per block: the component loop is vectorised (AVX2: 4 lanes), so the 12
    accumulators and the 4 row vectors fit the 16 vector registers (a 4 × 4 block spilled its
    accumulators to the stack on every iteration, ~1.6× slower; each sum is the same vectorised
    reduction, so the values are identical); the blocks at the ends overlap their neighbours
    instead of branching (same values written twice).
    """
    n_c = amp.shape[1]
    if n_rows <= 0 or c1 <= c0:
        return
    # the accumulators take the inputs' type (float32 + float64 unifies to float64)
    zero = np.float32(0.0)
    for j in range(0, n_rows, 4):
        j1 = min(j + 1, n_rows - 1)
        j2 = min(j + 2, n_rows - 1)
        j3 = min(j + 3, n_rows - 1)
        x0 = cos_work[j]
        x1 = cos_work[j1]
        x2 = cos_work[j2]
        x3 = cos_work[j3]
        if c1 - c0 >= 3:
            for l0 in range(c0, c1, 3):
                lb = min(l0, c1 - 3)
                a0 = amp[lb]
                a1 = amp[lb + 1]
                a2 = amp[lb + 2]
                s00 = s01 = s02 = s10 = s11 = s12 = zero
                s20 = s21 = s22 = s30 = s31 = s32 = zero
                for i in range(n_c):
                    u0 = x0[i]
                    u1 = x1[i]
                    u2 = x2[i]
                    u3 = x3[i]
                    b0 = a0[i]
                    b1 = a1[i]
                    b2 = a2[i]
                    s00 += u0 * b0
                    s01 += u0 * b1
                    s02 += u0 * b2
                    s10 += u1 * b0
                    s11 += u1 * b1
                    s12 += u1 * b2
                    s20 += u2 * b0
                    s21 += u2 * b1
                    s22 += u2 * b2
                    s30 += u3 * b0
                    s31 += u3 * b1
                    s32 += u3 * b2
                d0 = dst0 + j
                tab[d0, lb] = ramp * s00
                tab[d0, lb + 1] = ramp * s01
                tab[d0, lb + 2] = ramp * s02
                d1 = dst0 + j1
                tab[d1, lb] = ramp * s10
                tab[d1, lb + 1] = ramp * s11
                tab[d1, lb + 2] = ramp * s12
                d2 = dst0 + j2
                tab[d2, lb] = ramp * s20
                tab[d2, lb + 1] = ramp * s21
                tab[d2, lb + 2] = ramp * s22
                d3 = dst0 + j3
                tab[d3, lb] = ramp * s30
                tab[d3, lb + 1] = ramp * s31
                tab[d3, lb + 2] = ramp * s32
        else:
            for lb in range(c0, c1):
                a0 = amp[lb]
                s00 = s10 = s20 = s30 = zero
                for i in range(n_c):
                    b0 = a0[i]
                    s00 += x0[i] * b0
                    s10 += x1[i] * b0
                    s20 += x2[i] * b0
                    s30 += x3[i] * b0
                tab[dst0 + j, lb] = ramp * s00
                tab[dst0 + j1, lb] = ramp * s10
                tab[dst0 + j2, lb] = ramp * s20
                tab[dst0 + j3, lb] = ramp * s30


@nb.njit(cache=True)
def wave_table(
    t: float,
    s0: float,
    ds: float,
    n_used: int,
    omega: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    depth_amp_t: np.ndarray,
    ramp: float,
    cos_work: np.ndarray,
    table: np.ndarray,
) -> None:
    """Tabulate η (column 0) and the stretched dynamic pressure head η_d(s, z′_l) (m).

    Rows j < ``n_used`` of ``table`` (n_s, n_levels + 1): table[j, 0] = ramp · Σ a_i cos θ_ij
    and table[j, 1 + l] = ramp · Σ a_i f_i(z′_l) cos θ_ij, θ_ij = k_i (s0 + j ds) − ω_i t + φ_i,
    f_i the depth factor. ``depth_amp_t`` (n_levels + 1, n_comp) holds a_i f_i(z′_l), row 0 =
    a_i. cos_work : (n_s, n_comp) scratch. Stand-alone evaluation (it allocates four (n_comp,)
    vectors); the time loop uses the cached tables of :func:`_update_table`, the same
    arithmetic but a float32 product (``cos_work`` and ``depth_amp_t`` float32 here give it too).
    """
    n_c = omega.shape[0]
    dc = np.empty(n_c)
    dsn = np.empty(n_c)
    cvec = np.empty(n_c)
    svec = np.empty(n_c)
    _phasor_steps(k, ds, dc, dsn)
    _cos_rows(t, s0, n_used, omega, k, phase, dc, dsn, cvec, svec, cos_work)
    _gemm(cos_work, n_used, depth_amp_t, table, 0, 0, table.shape[1], ramp)


@nb.njit(cache=True)
def _phasor_steps(k: np.ndarray, ds: float, dc: np.ndarray, dsn: np.ndarray) -> None:
    for i in range(k.shape[0]):
        dc[i] = math.cos(k[i] * ds)
        dsn[i] = math.sin(k[i] * ds)


@nb.njit(cache=True)
def level_bins(z_levels: np.ndarray, lbin: np.ndarray, inv_dz: np.ndarray) -> float:
    """Index of the z′ levels for a bracket search in O(1); returns 1/bin width.

    z_levels (n_l,) decreasing. Bins of width h (the finest level spacing) below
    z_levels[0]; lbin (:func:`_n_bins`,) ← the bracket l (z_levels[l + 1] ≤ z′ < z_levels[l])
    of each bin's midpoint: exact inside a bin when the levels are multiples of h from the top
    (the default levels are), a starting guess otherwise (:func:`_bracket` then walks).
    inv_dz (n_l − 1,) ← 1 / (z_levels[l] − z_levels[l + 1]).
    """
    n_l = z_levels.shape[0]
    h = np.inf
    for l in range(n_l - 1):
        inv_dz[l] = 1.0 / (z_levels[l] - z_levels[l + 1])
        h = min(h, z_levels[l] - z_levels[l + 1])
    if n_l < 2:
        lbin[:] = 0
        return 1.0
    for b in range(lbin.shape[0]):
        zm = z_levels[0] - (b + 0.5) * h
        l = 0
        while l < n_l - 2 and z_levels[l + 1] > zm:
            l += 1
        lbin[b] = l
    return 1.0 / h


@nb.njit(cache=True)
def level_affine(z_levels: np.ndarray, lbin: np.ndarray, inv_dz: np.ndarray) -> np.ndarray:
    """Per bin of :func:`level_bins`, (a, b) with the bracket's level fraction
    f = (z_l − ζ)/(z_l − z_l+1) = a − b ζ, l = lbin[bin]: array (n_bins, 2)."""
    lab = np.empty((lbin.shape[0], 2))
    for b in range(lbin.shape[0]):
        l = lbin[b]
        lab[b, 0] = z_levels[l] * inv_dz[l]
        lab[b, 1] = inv_dz[l]
    return lab


@nb.njit(cache=True)
def _aligned(z_levels: np.ndarray, inv_bin: float) -> bool:
    """All levels on the bins of :func:`level_bins` (then each bin lies in one bracket)."""
    for l in range(z_levels.shape[0]):
        m = (z_levels[0] - z_levels[l]) * inv_bin
        if abs(m - round(m)) > 1e-9:
            return False
    return True


@nb.njit(cache=True, inline="always")
def _bracket(zeta: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float) -> int:
    """l with z_levels[l + 1] ≤ ζ < z_levels[l] for z_levels[-1] < ζ < z_levels[0] (the
    linear search's answer: the walks fix a bin index that rounding put one bin off); 0 at
    ζ = z_levels[0] and n_l − 2 at ζ = z_levels[-1]. Needs n_l ≥ 2."""
    b = int((z_levels[0] - zeta) * inv_bin)
    if b >= lbin.shape[0]:
        b = lbin.shape[0] - 1
    l = lbin[np.uint64(b)]
    while l > 0 and z_levels[np.uint64(l)] <= zeta:
        l -= 1
    while z_levels[np.uint64(l + 1)] > zeta:
        l += 1
    return l


@nb.njit(cache=True)
def _cols_needed(zeta_lo: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float,
                 n_lc: int) -> int:
    """Table columns the pressure look-up reads for any ζ ≥ ``zeta_lo``."""
    n_l = z_levels.shape[0]
    if zeta_lo <= z_levels[n_l - 1]:
        return n_lc
    if zeta_lo >= z_levels[0]:
        return 2
    return min(3 + _bracket(zeta_lo, z_levels, lbin, inv_bin), n_lc)


@nb.njit(cache=True)
def _eta_range(tab: np.ndarray, n_rows: int, tmeta: np.ndarray, slot: int) -> None:
    emax = -np.inf
    emin = np.inf
    for r in range(n_rows):
        e = tab[r, 0]
        emax = max(emax, e)
        emin = min(emin, e)
    tmeta[slot, 1] = emax
    tmeta[slot, 2] = emin


# Phasors carried from table to table instead of exact cos/sin: at most this many complex
# multiplications (relative error ~2e-16 each) before an exact re-anchoring, and at most this
# many grid rows of shift per table. The old exact cos(θ) of a phase θ ~ ω t ~ 10⁴ rad carried
# an error ~|θ| ε ≈ 1e-12 itself, so this is below round-off of the direct evaluation.
_CHAIN = 256
_MAX_SHIFT = 8


@nb.njit(cache=True)
def _update_table(
    t: float, ramp: float, xmin: float, xmax: float, zmin: float, ds: float,
    omega: np.ndarray, k: np.ndarray, phase: np.ndarray, depth_amp_t: np.ndarray,
    z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, tw: tuple,
) -> int:
    """Return the slot of the cached wave table at time t covering the grid rows ⌊xmin⌋ …
    ⌊xmax⌋ + 1 (positions along s in rows, x = s/ds: :func:`_place_zs`) with the z′ columns
    reachable from a hull whose lowest point is at z = ``zmin``.

    Slot q: tables[q] (n_s, n_lc), row r ↔ s = (imeta[q, 0] + r)·ds; imeta[q] = (first row
    index, rows, columns built, phasor chain length); tmeta[q] = (t, max η, min η over the
    rows); sph[q], eph[q] (2, n_c) the phasors e^{iθ} of its first row and of the row after
    its last. A request at a cached time extends the rows and columns it lacks; at a new time
    it replaces the older slot. More rows than n_s are cut at n_s (the look-up clamps beyond,
    as the table size from the hull's extent allows for ±20° of yaw). A new table half a step
    (tpar[0] = dt/2 > 0) after the other slot's starts from that slot's first-row phasors
    times e^{−iω dt/2} (tstep) and the row shift, not from cos/sin.
    """
    tables, tmeta, imeta, cos_work, cvec, svec, dc, dsn, sph, eph, tstep, tpar = tw
    n_s = tables.shape[1]
    n_lc = tables.shape[2]
    a = int(math.floor(xmin))
    b = int(math.floor(xmax)) + 1
    if b - a + 1 > n_s:
        b = a + n_s - 1
    slot = -1
    for q in range(2):
        if tmeta[q, 0] == t:
            slot = q
    fresh = slot < 0
    if fresh:
        t0 = tmeta[0, 0]
        t1 = tmeta[1, 0]
        slot = 0 if (t0 != t0 or (t1 == t1 and t0 <= t1)) else 1
    tab = tables[slot]
    if not fresh:
        j0 = imeta[slot, 0]
        n = imeta[slot, 1]
        nc = imeta[slot, 2]
        lo = min(a, j0)
        hi = max(b, j0 + n - 1)
        if hi - lo + 1 > n_s:
            fresh = True
        elif lo < j0 or hi > j0 + n - 1:
            if lo < j0:
                sh = j0 - lo
                for r in range(n - 1, -1, -1):
                    for c in range(nc):
                        tab[r + sh, c] = tab[r, c]
                if sh <= _MAX_SHIFT and imeta[slot, 3] + sh <= _CHAIN:
                    cvec[:] = sph[slot, 0]
                    svec[:] = sph[slot, 1]
                    _rotate(cvec, svec, dc, dsn, sh, True)
                    imeta[slot, 3] += sh
                else:
                    _exact_phasor(t, lo * ds, omega, k, phase, cvec, svec)
                    imeta[slot, 3] = 0
                sph[slot, 0, :] = cvec
                sph[slot, 1, :] = svec
                _recur(sh, dc, dsn, cvec, svec, cos_work)
                _gemm(cos_work, sh, depth_amp_t, tab, 0, 0, nc, ramp)
            if hi > j0 + n - 1:
                m = hi - (j0 + n - 1)
                cvec[:] = eph[slot, 0]
                svec[:] = eph[slot, 1]
                _recur(m, dc, dsn, cvec, svec, cos_work)
                eph[slot, 0, :] = cvec
                eph[slot, 1, :] = svec
                _gemm(cos_work, m, depth_amp_t, tab, j0 + n - lo, 0, nc, ramp)
            imeta[slot, 0] = lo
            imeta[slot, 1] = hi - lo + 1
            _eta_range(tab, hi - lo + 1, tmeta, slot)
        if not fresh:
            m = _cols_needed(zmin - tmeta[slot, 1] - _EPS_Z, z_levels, lbin, inv_bin, n_lc)
            if m > nc:
                cvec[:] = sph[slot, 0]
                svec[:] = sph[slot, 1]
                _recur(imeta[slot, 1], dc, dsn, cvec, svec, cos_work)
                _gemm(cos_work, imeta[slot, 1], depth_amp_t, tab, 0, nc, m, ramp)
                imeta[slot, 2] = m
            return slot
    n = b - a + 1
    o = 1 - slot
    half = tpar[0]
    to = tmeta[o, 0]
    da = a - imeta[o, 0]
    if (half > 0.0 and to == to and abs(t - to - half) <= 1e-9 * half
            and abs(da) <= _MAX_SHIFT and imeta[o, 3] + 1 + abs(da) <= _CHAIN):
        cvec[:] = sph[o, 0]
        svec[:] = sph[o, 1]
        _rotate(cvec, svec, tstep[0], tstep[1], 1, False)
        _rotate(cvec, svec, dc, dsn, abs(da), da < 0)
        imeta[slot, 3] = imeta[o, 3] + 1 + abs(da)
    else:
        _exact_phasor(t, a * ds, omega, k, phase, cvec, svec)
        imeta[slot, 3] = 0
    sph[slot, 0, :] = cvec
    sph[slot, 1, :] = svec
    _recur(n, dc, dsn, cvec, svec, cos_work)
    eph[slot, 0, :] = cvec
    eph[slot, 1, :] = svec
    _gemm(cos_work, n, depth_amp_t, tab, 0, 0, 1, ramp)
    tmeta[slot, 0] = t
    imeta[slot, 0] = a
    imeta[slot, 1] = n
    _eta_range(tab, n, tmeta, slot)
    m = _cols_needed(zmin - tmeta[slot, 1] - _EPS_Z, z_levels, lbin, inv_bin, n_lc)
    _gemm(cos_work, n, depth_amp_t, tab, 0, 1, m, ramp)
    imeta[slot, 2] = max(m, 1)
    return slot


@nb.njit(cache=True)
def time_phasor(omega: np.ndarray, half_dt: float, tw: tuple) -> None:
    """Set the half-step phasors e^{−iω dt/2} of the table cache ``tw`` and forget its
    tables (called by :func:`simulate` before the time loop)."""
    tmeta, tstep, tpar = tw[1], tw[10], tw[11]
    for i in range(omega.shape[0]):
        tstep[0, i] = math.cos(omega[i] * half_dt)
        tstep[1, i] = -math.sin(omega[i] * half_dt)
    tpar[0] = half_dt
    for q in range(2):
        tmeta[q, 0] = np.nan


@nb.njit(cache=True, inline="always")
def _interp(tab: np.ndarray, s0: float, inv_ds: float, n: int, s: float, col: int) -> float:
    """Linear interpolation of column ``col`` of the first ``n`` rows (row j at s0 + j ds)."""
    return _interp_rows(tab, n, (s - s0) * inv_ds, col)


@nb.njit(cache=True, inline="always")
def _interp_rows(tab: np.ndarray, n: int, x: float, col: int) -> float:
    """Linear interpolation of column ``col`` of the first ``n`` rows at x rows from row 0,
    clamped to the end rows."""
    if x <= 0.0:
        return tab[0, col]
    if x >= n - 1:
        return tab[n - 1, col]
    j = int(x)
    f = x - j
    return tab[j, col] * (1.0 - f) + tab[j + 1, col] * f


# -- hull pressure integration -----------------------------------------------------------------

@nb.njit(cache=True)
def place_vertices(
    verts_b: np.ndarray, pos: np.ndarray, rot: np.ndarray, cos_b: float, sin_b: float,
    work_e: np.ndarray, work_s: np.ndarray,
) -> tuple[float, float]:
    """Rotate body vertices (relative to G) to earth axes (still relative to G) into
    ``work_e`` and their position along the wave direction into ``work_s``; returns the
    (min, max) of s."""
    smin = np.inf
    smax = -np.inf
    for v in range(verts_b.shape[0]):
        bx, by, bz = verts_b[v, 0], verts_b[v, 1], verts_b[v, 2]
        ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz
        ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
        ez = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz
        work_e[v, 0] = ex
        work_e[v, 1] = ey
        work_e[v, 2] = ez
        s = (ex + pos[0]) * cos_b + (ey + pos[1]) * sin_b
        work_s[v] = s
        smin = min(smin, s)
        smax = max(smax, s)
    return smin, smax


# fastmath lets the min/max reductions vectorise (no inf/nan reaches them)
@nb.njit(cache=True, fastmath=True)
def _place_zs(
    verts_b: np.ndarray, pos: np.ndarray, rot: np.ndarray, cos_b: float, sin_b: float,
    inv_ds: float, zabs: np.ndarray, xv: np.ndarray,
) -> tuple[float, float, float]:
    """Earth z of every body vertex (relative to G) and its position along the wave direction
    in rows of the earth-fixed table grid, x = s/ds (s = x cos β + y sin β, ds = 1/inv_ds);
    returns (min x, max x, min z), G's included."""
    r0, r1, r2 = rot[2, 0], rot[2, 1], rot[2, 2]
    q0 = (cos_b * rot[0, 0] + sin_b * rot[1, 0]) * inv_ds
    q1 = (cos_b * rot[0, 1] + sin_b * rot[1, 1]) * inv_ds
    q2 = (cos_b * rot[0, 2] + sin_b * rot[1, 2]) * inv_ds
    xg = (pos[0] * cos_b + pos[1] * sin_b) * inv_ds
    zg = pos[2]
    xmin = xmax = xg
    zmin = zg
    for v in range(verts_b.shape[0]):
        bx, by, bz = verts_b[v, 0], verts_b[v, 1], verts_b[v, 2]
        z = r0 * bx + r1 * by + r2 * bz + zg
        x = q0 * bx + q1 * by + q2 * bz + xg
        zabs[v] = z
        xv[v] = x
        xmin = x if x < xmin else xmin
        xmax = x if x > xmax else xmax
        zmin = z if z < zmin else zmin
    return xmin, xmax, zmin


_THIRD = 1.0 / 3.0
_TWELFTH = 1.0 / 12.0


@nb.njit(cache=True, inline="always")
def _tri6(ax, ay, az, bx, by, bz, cx, cy, cz, pa, pb, pc):
    """−∫ p n dS and −∫ p r × n dS of a flat triangle with linear pressure (r from G).

    ∫ p dS = S (pa + pb + pc)/3;  ∫ p r dS = S/12 [(pa + pb + pc)(a + b + c) + pa a + pb b + pc c]
    """
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    nx = 0.5 * (uy * vz - uz * vy)
    ny = 0.5 * (uz * vx - ux * vz)
    nz = 0.5 * (ux * vy - uy * vx)
    sp = pa + pb + pc
    ip = sp * _THIRD
    rx = (sp * (ax + bx + cx) + pa * ax + pb * bx + pc * cx) * _TWELFTH
    ry = (sp * (ay + by + cy) + pa * ay + pb * by + pc * cy) * _TWELFTH
    rz = (sp * (az + bz + cz) + pa * az + pb * bz + pc * cz) * _TWELFTH
    return (-ip * nx, -ip * ny, -ip * nz, -(ry * nz - rz * ny), -(rz * nx - rx * nz),
            -(rx * ny - ry * nx))


@nb.njit(cache=True)
def hull_weights(verts: np.ndarray, faces: np.ndarray, wvt: np.ndarray) -> None:
    """Per-vertex weights W_v of the pressure integral, wvt (6, n_v): for a mesh wetted all
    over, [−∫ p n dS, −∫ p r × n dS] = Σ_v p_v W_v (the sum of :func:`_tri6` over the faces,
    which is linear in the vertex pressures), in the frame of ``verts``."""
    wvt[:, :] = 0.0
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        for c in range(3):
            pa = 1.0 if c == 0 else 0.0
            pb = 1.0 if c == 1 else 0.0
            pc = 1.0 if c == 2 else 0.0
            w = _tri6(verts[i0, 0], verts[i0, 1], verts[i0, 2], verts[i1, 0], verts[i1, 1],
                      verts[i1, 2], verts[i2, 0], verts[i2, 1], verts[i2, 2], pa, pb, pc)
            v = faces[f, c]
            for q in range(6):
                wvt[q, v] += w[q]


@nb.njit(cache=True)
def face_weights(verts: np.ndarray, faces: np.ndarray, wf: np.ndarray) -> None:
    """Per-face constants of the cut corrections (:func:`_hull_cut`), wf (n_f, 12): the area
    vector N = ½ (b − a) × (c − a) of face f and v_c × N of each corner c, in the frame of
    ``verts``. Any part of the face's plane with a pressure linear over each of its triangles
    integrates to F = −(β/3) N, M = −(1/12) Σ_c α_c (v_c × N) for scalars β, α_c (the
    sub-triangles are fractions of N, their points combinations of the corners): for the
    whole face, β = Σ p_c and α_c = Σ p + p_c (:func:`_tri6`)."""
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        ux = verts[i1, 0] - verts[i0, 0]
        uy = verts[i1, 1] - verts[i0, 1]
        uz = verts[i1, 2] - verts[i0, 2]
        vx = verts[i2, 0] - verts[i0, 0]
        vy = verts[i2, 1] - verts[i0, 1]
        vz = verts[i2, 2] - verts[i0, 2]
        nx = 0.5 * (uy * vz - uz * vy)
        ny = 0.5 * (uz * vx - ux * vz)
        nz = 0.5 * (ux * vy - uy * vx)
        wf[f, 0] = nx
        wf[f, 1] = ny
        wf[f, 2] = nz
        for c in range(3):
            i = faces[f, c]
            x, y, z = verts[i, 0], verts[i, 1], verts[i, 2]
            wf[f, 3 + 3 * c] = y * nz - z * ny
            wf[f, 4 + 3 * c] = z * nx - x * nz
            wf[f, 5 + 3 * c] = x * ny - y * nx


@nb.njit(cache=True)
def face_span(faces: np.ndarray, span: np.ndarray) -> None:
    """Vertex-index bounds of the faces for the cut scan of :func:`_hull_cut`, span (4, n_f):
    each face's smallest and largest vertex index, the running maximum of the largest over
    faces 0..f and the running minimum of the smallest over faces f..n_f − 1 (both monotone,
    so bisection finds where the faces that can be cut start and end: with the faces ordered
    by their lowest vertex (:func:`hull_order`) that is a narrow band)."""
    n_f = faces.shape[0]
    run = -1
    for f in range(n_f):
        lo = min(faces[f, 0], min(faces[f, 1], faces[f, 2]))
        hi = max(faces[f, 0], max(faces[f, 1], faces[f, 2]))
        span[0, f] = lo
        span[1, f] = hi
        run = max(run, hi)
        span[2, f] = run
    run = np.iinfo(np.int64).max
    for f in range(n_f - 1, -1, -1):
        run = min(run, span[0, f])
        span[3, f] = run


@nb.njit(cache=True, inline="always")
def _first_at_least(a: np.ndarray, x: int) -> int:
    """First index i of the non-decreasing ``a`` with a[i] ≥ x (a.shape[0] if none)."""
    lo = 0
    hi = a.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if a[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    return lo


@nb.njit(cache=True)
def _hull_core(
    verts: np.ndarray, faces: np.ndarray, span: np.ndarray, wf: np.ndarray, wvt: np.ndarray,
    zabs: np.ndarray, xv: np.ndarray, j0: float, exact: bool,
    tab: np.ndarray, n_rows: int, eta_max: float,
    z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, aligned: bool, inv_dz: np.ndarray,
    lab: np.ndarray, rg: float, zeta: np.ndarray, pres: np.ndarray, poly: np.ndarray,
    ppoly: np.ndarray, out: np.ndarray,
) -> None:
    """Hydrostatic + Froude–Krylov force and moment about G in the frame of ``verts``.

    verts (n_v, 3) vertices relative to G in any frame, faces (n_f, 3) uint32 with their
    :func:`face_span` span (4, n_f) and :func:`face_weights` wf (n_f, 12), wvt (6, n_v) their
    :func:`hull_weights` in that frame;
    zabs, xv (n_v,) earth z and position along s of each vertex in table rows: row r of tab
    (C-contiguous, r < n_rows, max η ≤ eta_max) is at x = j0 + r. ``exact``: j0 is an integer
    and every vertex's bracket ⌊x⌋ − j0, ⌊x⌋ − j0 + 1 is a row of the table (then the look-up
    takes it as it is); otherwise it is clamped to the table as :func:`_interp` does.
    zeta, pres (n_v,), poly (4, 3), ppoly (4,) scratch; out (6,) ← [F, M] in the frame of ``verts``.

    ζ = z − η(s) at each vertex (dry above eta_max: ζ is evaluated only if a cut triangle
    needs it); p = ρ g (η_d(s, ζ) − z) below the surface. All fully wetted triangles sum to
    Σ p_v W_v; each triangle the surface cuts (a vertex with ζ < 0 and one with ζ > 0) has its
    corner terms replaced by the integral over its clipped polygon (:func:`_hull_cut`).
    """
    wet_hi, dry_lo = _hull_pressure(zabs, xv, j0, exact, tab, n_rows, eta_max, z_levels, lbin,
                                    inv_bin, aligned, inv_dz, lab, rg, zeta, pres)
    _hull_sum(pres, wvt, wet_hi + 1, out)
    _hull_cut(verts, faces, span, wf, wet_hi, dry_lo, zabs, xv, j0, tab, n_rows, zeta,
              pres, poly, ppoly, out)


@nb.njit(cache=True)
def _hull_pressure(
    zabs: np.ndarray, xv: np.ndarray, j0: float, exact: bool, tab: np.ndarray, n_rows: int,
    eta_max: float, z_levels: np.ndarray, lbin: np.ndarray, inv_bin: float, aligned: bool,
    inv_dz: np.ndarray, lab: np.ndarray, rg: float, zeta: np.ndarray, pres: np.ndarray,
) -> tuple[int, int]:
    """ζ (zeta, +inf where dry above eta_max) and pressure (pres, 0 where ζ ≥ 0) per vertex;
    returns the largest index of a vertex with ζ < 0 (−1 if none) and the smallest of one with
    ζ > 0 (n_v if none), the bounds of the cut scan (:func:`_hull_cut`).

    ``aligned``: :func:`_aligned` of the levels (then the bin gives the bracket directly);
    ``exact``: the row brackets lie in the table (:func:`_hull_core`).
    The loop is compiled once for each pair of values (fewer live registers and instructions
    in the loop). At least two levels.
    """
    if exact:
        if aligned:
            return _pressure_loop(zabs, xv, j0, True, tab, n_rows, eta_max, z_levels, lbin,
                                  inv_bin, True, inv_dz, lab, rg, zeta, pres)
        return _pressure_loop(zabs, xv, j0, True, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                              False, inv_dz, lab, rg, zeta, pres)
    if aligned:
        return _pressure_loop(zabs, xv, j0, False, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                              True, inv_dz, lab, rg, zeta, pres)
    return _pressure_loop(zabs, xv, j0, False, tab, n_rows, eta_max, z_levels, lbin, inv_bin,
                          False, inv_dz, lab, rg, zeta, pres)


@nb.njit(cache=True, inline="always")
def _pressure_loop(zabs, xv, j0, exact, tab, n_rows, eta_max, z_levels, lbin, inv_bin, aligned,
                   inv_dz, lab, rg, zeta, pres):
    """The loop of :func:`_hull_pressure` (``exact``, ``aligned`` constants where it is
    inlined).

    Computed indices are cast to unsigned (numba then skips the negative-index wrap-around,
    a large part of the instructions here); they are non-negative by construction.
    """
    n_l = z_levels.shape[0]
    n_lc = tab.shape[1]
    tf = tab.reshape(tab.size)
    lim = eta_max + _EPS_Z
    z_top = z_levels[0]
    z_bot = z_levels[n_l - 1]
    n_bins = lbin.shape[0] - 1
    n_v = zabs.shape[0]
    j_max = n_rows - 2
    wet_hi = -1
    dry_lo = n_v
    for v in range(n_v):
        z = zabs[v]
        if z > lim:
            zeta[v] = np.inf
            pres[v] = 0.0
            dry_lo = min(dry_lo, v)
            continue
        x = xv[v] - j0
        if exact:  # 0 ≤ x < n_rows − 1: the bracket as it is (fewer steps on the critical path)
            j = int(x)
            w = x - j
        else:
            # the row bracket, clamped to the table as :func:`_interp` does (without
            # branches: x ≤ 0 gives j = 0, w = 0; x ≥ n_rows − 1 gives j = n_rows − 2, w = 1)
            x = max(x, 0.0)
            j = min(int(x), j_max)
            w = min(x - j, 1.0)
        r0 = np.uint64(j * n_lc)
        w1 = 1.0 - w
        r1 = r0 + np.uint64(n_lc)
        ze = z - (tf[r0] * w1 + tf[r1] * w)
        zeta[v] = ze
        # Branch-free below here (the wet/dry pattern along the mesh is not predictable): the
        # head at z′ = ζ clamped to the levels (beyond them the end level's value, f = 0 or 1
        # exactly), evaluated for the dry vertices too and discarded.
        zc = min(max(ze, z_bot), z_top)
        if aligned:  # the bin is the bracket (a bin one off by rounding: f clamps to 0 or 1)
            bu = np.uint64(min(int((z_top - zc) * inv_bin), n_bins))
            l = lbin[bu]
            # f = (z_l − ζ)/(z_l − z_l+1) from the bin's own coefficients (one load fewer
            # on the loop's critical path than through l)
            f = min(max(lab[bu, 0] - zc * lab[bu, 1], 0.0), 1.0)
        else:
            l = _bracket(zc, z_levels, lbin, inv_bin)
            f = min(max((z_levels[np.uint64(l)] - zc) * inv_dz[np.uint64(l)], 0.0), 1.0)
        c1 = np.uint64(1 + l)
        c2 = np.uint64(2 + l)
        hd = (1.0 - f) * (tf[r0 + c1] * w1 + tf[r1 + c1] * w) + f * (
            tf[r0 + c2] * w1 + tf[r1 + c2] * w)
        pres[v] = rg * (hd - z) if ze < 0.0 else 0.0
        wet_hi = v if ze < 0.0 else wet_hi
        dry_lo = v if (ze > 0.0 and v < dry_lo) else dry_lo
    return wet_hi, dry_lo


# Vertices past the last wet one have p = 0; the sum stops at a multiple of this many terms
# past it (a multiple of the vectorised loop's block, so every nonzero term goes to the same
# lane as in the full sum and the skipped terms would only have added zeros: same values).
_SUM_BLOCK = 64


@nb.njit(cache=True, fastmath=True)
def _hull_sum(pres: np.ndarray, wvt: np.ndarray, n_wet: int, out: np.ndarray) -> None:
    """out ← Σ_v p_v W_v (six dot products; vectorised) given p_v = 0 for v ≥ n_wet."""
    a0 = a1 = a2 = a3 = a4 = a5 = 0.0
    w0, w1, w2, w3, w4, w5 = wvt[0], wvt[1], wvt[2], wvt[3], wvt[4], wvt[5]
    n = min(pres.shape[0], (n_wet + _SUM_BLOCK - 1) // _SUM_BLOCK * _SUM_BLOCK)
    for v in range(n):
        p = pres[v]
        a0 += p * w0[v]
        a1 += p * w1[v]
        a2 += p * w2[v]
        a3 += p * w3[v]
        a4 += p * w4[v]
        a5 += p * w5[v]
    out[0] = a0
    out[1] = a1
    out[2] = a2
    out[3] = a3
    out[4] = a4
    out[5] = a5


@nb.njit(cache=True)
def _hull_cut(verts, faces, span, wf, wet_hi, dry_lo, zabs, xv, j0, tab, n_rows, zeta,
              pres, poly, ppoly, out):
    """The cut-triangle corrections of :func:`_hull_core`, added to ``out``.

    A cut face has a vertex with ζ < 0, so index ≤ ``wet_hi``, and one with ζ > 0, index
    ≥ ``dry_lo``: only the faces between the bisected bounds of :func:`face_span` are looked
    at, and of those only the ones whose own index span passes the same test (no look-ups of
    ζ for the rest). A saving of the scan only: the same faces are clipped, in the same order.

    The wetted part (ζ ≤ 0) of a cut triangle, in the triangle's vertex order and fanned from
    its first vertex exactly as :func:`~shipstab_cli.hydrostatics.kernel.clip_triangle`
    orders it (the fan's diagonal matters for a pressure linear per sub-triangle). With no
    vertex on the surface (ζ ≠ 0, the usual case) the one or two sub-triangles are fractions
    of the face (t₁, t₂ the cut parameters) and their points combinations of its corners, so
    the correction (clipped integral minus the corner terms Σ p_v W_v counted for the face) is
    four scalars times the face's constants of :func:`face_weights`: no branch on which
    corner is the odd one out (indexed loads instead), the same integral to round-off. A
    vertex on the surface takes the general clip loop.
    """
    f0, f1, f2, f3, f4, f5 = out[0], out[1], out[2], out[3], out[4], out[5]
    f_lo = _first_at_least(span[2], dry_lo)
    f_hi = _first_at_least(span[3], wet_hi + 1)
    for fc in range(f_lo, f_hi):
        if span[1, fc] < dry_lo or span[0, fc] > wet_hi:
            continue
        i0, i1, i2 = faces[fc, 0], faces[fc, 1], faces[fc, 2]
        z0, z1, z2 = zeta[i0], zeta[i1], zeta[i2]
        if not (min(z0, min(z1, z2)) < 0.0 and max(z0, max(z1, z2)) > 0.0):
            continue
        # a cut triangle: the dry corners' ζ (for the cut points), then clip
        if z0 == np.inf:
            z0 = zabs[i0] - _interp_rows(tab, n_rows, xv[i0] - j0, 0)
            zeta[i0] = z0
        if z1 == np.inf:
            z1 = zabs[i1] - _interp_rows(tab, n_rows, xv[i1] - j0, 0)
            zeta[i1] = z1
        if z2 == np.inf:
            z2 = zabs[i2] - _interp_rows(tab, n_rows, xv[i2] - j0, 0)
            zeta[i2] = z2
        w = wf[fc]
        if z0 != 0.0 and z1 != 0.0 and z2 != 0.0:
            # O the odd corner (the wet one of one, the dry one of two), Q next, R previous;
            # cut points xq = O + t1 (Q − O) and xr = R + t2 (O − R). (p = 0 where dry.)
            one = int(z0 < 0.0) + int(z1 < 0.0) + int(z2 < 0.0) == 1
            k = 0 if (z0 < 0.0) == one else (1 if (z1 < 0.0) == one else 2)
            kq = 1 if k == 0 else (2 if k == 1 else 0)
            kr = 2 if k == 0 else (0 if k == 1 else 1)
            # the corners' ζ and p by selection (not reloaded through the picked indices)
            q0 = pres[i0]
            q1 = pres[i1]
            q2 = pres[i2]
            zo = z0 if k == 0 else (z1 if k == 1 else z2)
            zq = z1 if k == 0 else (z2 if k == 1 else z0)
            zr = z2 if k == 0 else (z0 if k == 1 else z1)
            po = q0 if k == 0 else (q1 if k == 1 else q2)
            pq = q1 if k == 0 else (q2 if k == 1 else q0)
            pr = q2 if k == 0 else (q0 if k == 1 else q1)
            t1 = zo / (zo - zq)
            t2 = zr / (zr - zo)
            # weights of the points O, Q, R, xq, xr in 12 ∫ p r dS / |N| and β = 3 ∫ p dS / |N|
            # of the sub-triangles (fractions of the face): one wet: (O, xq, xr), fraction
            # t1 (1 − t2); two wet: [Q, R, xr, xq] fanned from Q if O is corner 2, (Q, R, xr)
            # and (Q, xr, xq), fractions t2 and (1 − t1)(1 − t2), else from xq, (xq, Q, R)
            # and (xq, R, xr), fractions 1 − t1 and t1 t2.
            sp = pq + pr
            fan_q = k == 2
            g = t2 if fan_q else 1.0 - t1
            h = (1.0 - t1) * (1.0 - t2) if fan_q else t1 * t2
            ph = pq if fan_q else pr
            hp = h * ph
            gs = g * sp
            f1w = t1 * (1.0 - t2) * po
            wo = 2.0 * f1w if one else 0.0
            wq = 0.0 if one else g * (sp + pq) + (2.0 * hp if fan_q else 0.0)
            wr = 0.0 if one else g * (sp + pr) + (0.0 if fan_q else 2.0 * hp)
            wxq = f1w if one else (hp if fan_q else gs + hp)
            wxr = f1w if one else (gs + hp if fan_q else hp)
            beta = f1w if one else gs + hp
            spf = po + sp
            ao = wo + wxq * (1.0 - t1) + wxr * t2 - spf - po
            aq = wq + wxq * t1 - spf - pq
            ar = wr + wxr * (1.0 - t2) - spf - pr
            db = (beta - spf) * _THIRD
            co = np.uint64(3 + 3 * k)
            cq = np.uint64(3 + 3 * kq)
            cr = np.uint64(3 + 3 * kr)
            f0 -= db * w[0]
            f1 -= db * w[1]
            f2 -= db * w[2]
            f3 -= (ao * w[co] + aq * w[cq] + ar * w[cr]) * _TWELFTH
            f4 -= (ao * w[co + np.uint64(1)] + aq * w[cq + np.uint64(1)]
                   + ar * w[cr + np.uint64(1)]) * _TWELFTH
            f5 -= (ao * w[co + np.uint64(2)] + aq * w[cq + np.uint64(2)]
                   + ar * w[cr + np.uint64(2)]) * _TWELFTH
            continue
        p0 = pres[i0] if z0 < 0.0 else 0.0
        p1 = pres[i1] if z1 < 0.0 else 0.0
        p2 = pres[i2] if z2 < 0.0 else 0.0
        ax, ay, az = verts[i0, 0], verts[i0, 1], verts[i0, 2]
        bx, by, bz = verts[i1, 0], verts[i1, 1], verts[i1, 2]
        cx, cy, cz = verts[i2, 0], verts[i2, 1], verts[i2, 2]
        # remove the corner terms Σ p_v W_v counted for this triangle
        spf = p0 + p1 + p2
        db = spf * _THIRD
        a0 = (spf + p0) * _TWELFTH
        a1 = (spf + p1) * _TWELFTH
        a2 = (spf + p2) * _TWELFTH
        f0 += db * w[0]
        f1 += db * w[1]
        f2 += db * w[2]
        f3 += a0 * w[3] + a1 * w[6] + a2 * w[9]
        f4 += a0 * w[4] + a1 * w[7] + a2 * w[10]
        f5 += a0 * w[5] + a1 * w[8] + a2 * w[11]
        # a vertex on the surface: the general clip (original vertices keep their pressure,
        # cut points are on the surface, p = 0)
        m = 0
        for a in range(3):
            if a == 0:
                za, zb, pa = z0, z1, p0
                px, py, pz, qx, qy, qz = ax, ay, az, bx, by, bz
            elif a == 1:
                za, zb, pa = z1, z2, p1
                px, py, pz, qx, qy, qz = bx, by, bz, cx, cy, cz
            else:
                za, zb, pa = z2, z0, p2
                px, py, pz, qx, qy, qz = cx, cy, cz, ax, ay, az
            if za <= 0.0:
                poly[m, 0] = px
                poly[m, 1] = py
                poly[m, 2] = pz
                ppoly[m] = pa
                m += 1
            if (za < 0.0 and zb > 0.0) or (za > 0.0 and zb < 0.0):
                t = za / (za - zb)
                poly[m, 0] = px + t * (qx - px)
                poly[m, 1] = py + t * (qy - py)
                poly[m, 2] = pz + t * (qz - pz)
                ppoly[m] = 0.0
                m += 1
        for tt in range(1, m - 1):
            g = _tri6(poly[0, 0], poly[0, 1], poly[0, 2], poly[tt, 0], poly[tt, 1],
                      poly[tt, 2], poly[tt + 1, 0], poly[tt + 1, 1], poly[tt + 1, 2],
                      ppoly[0], ppoly[tt], ppoly[tt + 1])
            f0 += g[0]
            f1 += g[1]
            f2 += g[2]
            f3 += g[3]
            f4 += g[4]
            f5 += g[5]
    out[0] = f0
    out[1] = f1
    out[2] = f2
    out[3] = f3
    out[4] = f4
    out[5] = f5


@nb.njit(cache=True)
def hull_forces(
    faces: np.ndarray,
    pos: np.ndarray,
    rho: float,
    g: float,
    table: np.ndarray,
    s0: float,
    ds: float,
    n_used: int,
    z_levels: np.ndarray,
    work_e: np.ndarray,
    work_s: np.ndarray,
    work_z: np.ndarray,
    work_p: np.ndarray,
    p3: np.ndarray,
    z3: np.ndarray,
    poly: np.ndarray,
    ppoly: np.ndarray,
    out: np.ndarray,
) -> None:
    """Hydrostatic + Froude–Krylov force and moment about the CoG, earth axes.

    work_e (n_v, 3), work_s (n_v,) : vertices from :func:`place_vertices` (relative to G).
    pos : (3,) CoG in earth axes.
    table, s0, ds, n_used, z_levels : the wave table of :func:`wave_table` (z_levels (n_l,)
        ≤ 0, decreasing, the z′ of table columns 1..n_l).
    work_z (n_v,), work_p (n_v,), p3 (3, 3), z3 (3,), poly (4, 3), ppoly (4,) : scratch.
    out : (6,) ← [F_x, F_y, F_z, M_x, M_y, M_z] in N and N·m (earth axes, about the CoG).

    Stand-alone evaluation of :func:`_hull_core` (the time loop's integration) in earth axes;
    it allocates its per-vertex weights and level index.
    """
    n_v = work_e.shape[0]
    if z_levels.shape[0] < 2:
        raise ValueError("hull_forces: at least two z' levels")
    wv = np.empty((6, n_v))
    hull_weights(work_e, faces, wv)
    zabs = np.empty(n_v)
    for v in range(n_v):
        zabs[v] = work_e[v, 2] + pos[2]
    lbin = np.empty(_n_bins(z_levels), dtype=np.int64)
    inv_dz = np.empty(max(z_levels.shape[0] - 1, 1))
    inv_bin = level_bins(z_levels, lbin, inv_dz)
    eta_max = -np.inf
    for j in range(n_used):
        eta_max = max(eta_max, table[j, 0])
    span = np.empty((4, faces.shape[0]), dtype=np.int64)
    face_span(faces, span)
    wf = np.empty((faces.shape[0], 12))
    face_weights(work_e, faces, wf)
    xv = np.empty(n_v)
    for v in range(n_v):
        xv[v] = (work_s[v] - s0) * (1.0 / ds)
    _hull_core(work_e, faces.astype(np.uint32), span, wf, wv, zabs, xv, 0.0, False,
               np.ascontiguousarray(table), n_used, eta_max, z_levels, lbin, inv_bin,
               _aligned(z_levels, inv_bin), inv_dz, level_affine(z_levels, lbin, inv_dz),
               rho * g, work_z, work_p, poly, ppoly, out)


@nb.njit(cache=True)
def _n_bins(z_levels: np.ndarray) -> int:
    n_l = z_levels.shape[0]
    if n_l < 2:
        return 1
    h = np.inf
    for l in range(n_l - 1):
        h = min(h, z_levels[l] - z_levels[l + 1])
    return int((z_levels[0] - z_levels[n_l - 1]) / h) + 2


@nb.njit(cache=True)
def _hydro(t, y, par, verts_b, omega, k, phase, depth_amp_t, z_levels, work) -> tuple:
    """Rotation, wave table and hull pressure forces of one stage.

    Fills rot and fh (earth axes, about G) of ``work``; returns (table slot, s_G, ramp).
    """
    misc, hw, tw = work
    rot, fh, fb, nu_dot, amat, f6, _ = misc
    faces, wv, zabs, xv, zeta, pres, poly, ppoly, lbin, inv_dz, wpar, span, wf, lab = hw
    rho, g = par[P_RHO], par[P_G]
    cos_b, sin_b, ds = par[P_COSB], par[P_SINB], par[P_DS]
    rotation_matrix(y[3], y[4], y[5], rot)
    ramp_t = par[P_RAMP]
    ramp = 1.0 if t >= ramp_t or ramp_t <= 0.0 else 0.5 * (1.0 - math.cos(math.pi * t / ramp_t))
    s_g = y[0] * cos_b + y[1] * sin_b
    xmin, xmax, zlow = _place_zs(verts_b, y[0:3], rot, cos_b, sin_b, 1.0 / ds, zabs, xv)
    # the cached wave table at t spanning the hull's current extent along s
    inv_bin = wpar[0]
    slot = _update_table(t, ramp, xmin, xmax, zlow, ds, omega, k, phase, depth_amp_t,
                         z_levels, lbin, inv_bin, tw)
    j0, n_rows = tw[2][slot, 0], tw[2][slot, 1]
    # the brackets as they are unless the table was cut short (n_s rows, extreme yaw)
    exact = math.floor(xmin) >= j0 and math.floor(xmax) + 1 <= j0 + n_rows - 1
    _hull_core(verts_b, faces, span, wf, wv, zabs, xv, float(j0), exact, tw[0][slot], n_rows,
               tw[1][slot, 1], z_levels, lbin, inv_bin,
               wpar[1] != 0.0, inv_dz, lab, rho * g, zeta, pres, poly, ppoly, f6)
    # body → earth axes
    for a in range(3):
        fh[a] = rot[a, 0] * f6[0] + rot[a, 1] * f6[1] + rot[a, 2] * f6[2]
        fh[3 + a] = rot[a, 0] * f6[3] + rot[a, 1] * f6[4] + rot[a, 2] * f6[5]
    return slot, s_g, ramp


@nb.njit(cache=True, fastmath=True)
def _place_comp(verts_b: np.ndarray, rot: np.ndarray, zg: float,
                out: np.ndarray) -> tuple[float, float]:
    """Compartment vertices (body, from G) in earth axes (x, y from G, z absolute) into
    ``out``; returns their (min z, max z). (fastmath: the reductions vectorise; n ≥ 1.)"""
    zmin = zmax = rot[2, 0] * verts_b[0, 0] + rot[2, 1] * verts_b[0, 1] + \
        rot[2, 2] * verts_b[0, 2] + zg
    for i in range(verts_b.shape[0]):
        bx, by, bz = verts_b[i, 0], verts_b[i, 1], verts_b[i, 2]
        out[i, 0] = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz
        out[i, 1] = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz
        ez = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + zg
        out[i, 2] = ez
        zmin = ez if ez < zmin else zmin
        zmax = ez if ez > zmax else zmax
    return zmin, zmax


@nb.njit(cache=True)
def _floodwater(y, dy, par, rot, tab, s0, inv_ds, n_used, eta_max, n_r, flood, fh) -> None:
    """Floodwater of one stage: free surfaces, weights into fh (earth axes, about G), the
    water centroids (wcen of ``flood``) and the flows dV/dt into dy."""
    (comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos, pan_area,
     pan_cd, pan_a, pan_b, levels, comp_e, fs_poly, fs_acc, fs_res, wcen, fs_pred) = flood
    rho, g = par[P_RHO], par[P_G]
    # floodwater: free surface, weight at the centroid (earth axes, moments about G)
    n_c = comp_mu.shape[0]
    base = 12 + n_r
    for c in range(n_c):
        v0, v1 = comp_vstart[c], comp_vstart[c + 1]
        zmin, zmax = _place_comp(comp_verts[v0:v1], rot, y[2], comp_e[v0:v1])
        vol = min(max(y[base + c], 0.0), comp_mu[c] * comp_vmax[c])
        # Warm start: the earlier stage's free surface moved with the ship about its own
        # centre F (the volume below a plane is stationary to first order for rotations about
        # an axis through the centre of the waterplane), plus the volume change over μ A_wp,
        # plus κ·|Δn|²/2 for the tilt Δn of the surface in body axes, κ from the last miss
        # (second order: large for a thin layer on a deck).
        h0 = levels[c]
        dn2 = 0.0
        h1 = 0.0
        if fs_pred[c, 4] > 0.0 and vol > 0.0:
            for d in range(3):
                dn = rot[2, d] - fs_pred[c, 5 + d]
                dn2 += dn * dn
            h1 = (rot[2, 0] * fs_pred[c, 0] + rot[2, 1] * fs_pred[c, 1]
                  + rot[2, 2] * fs_pred[c, 2] + y[2] + (vol - fs_pred[c, 3]) / fs_pred[c, 4])
            h0 = h1 + 0.5 * fs_pred[c, 8] * dn2
        free_surface(comp_e[v0:v1], comp_faces[comp_fstart[c]:comp_fstart[c + 1]], comp_mu[c],
                     vol, h0, zmin, zmax, fs_poly, fs_acc, fs_res)
        levels[c] = fs_res[0]
        if vol > 0.0 and fs_res[4] > 0.0:
            if dn2 > 1e-8:  # (tilts of ≳ 1e-4 rad: smaller ones measure noise)
                fs_pred[c, 8] = 2.0 * (fs_res[0] - h1) / dn2
            fx, fy, fz = fs_res[5], fs_res[6], fs_res[0] - y[2]
            for d in range(3):
                fs_pred[c, d] = rot[0, d] * fx + rot[1, d] * fy + rot[2, d] * fz
                fs_pred[c, 5 + d] = rot[2, d]
            fs_pred[c, 3] = vol
            fs_pred[c, 4] = fs_res[4]
        else:
            fs_pred[c, 4] = 0.0
            fs_pred[c, 8] = 0.0
        wcen[c, 0] = fs_res[1]
        wcen[c, 1] = fs_res[2]
        wcen[c, 2] = fs_res[3] - y[2]
        wt = rho * g * vol
        fh[2] -= wt
        fh[3] -= wt * wcen[c, 1]
        fh[4] += wt * wcen[c, 0]
    _openings(y, dy, par, rot, tab, s0, inv_ds, n_used, eta_max, n_r, flood)


@nb.njit(cache=True)
def _openings(y, dy, par, rot, tab, s0, inv_ds, n_used, eta_max, n_r, flood) -> None:
    """Flow through the openings' panels into dy (m³/s into pan_a from pan_b, −1 = the sea).

    A panel above the highest tabulated sea level (eta_max, the interpolated elevation cannot
    exceed it) and above the water on both sides carries nothing (:func:`panel_flow` gives
    exactly 0): skipped without the look-up.
    """
    (comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos, pan_area,
     pan_cd, pan_a, pan_b, levels, comp_e, fs_poly, fs_acc, fs_res, wcen, fs_pred) = flood
    g = par[P_G]
    cos_b, sin_b = par[P_COSB], par[P_SINB]
    n_c = comp_mu.shape[0]
    base = 12 + n_r
    for c in range(n_c):
        dy[base + c] = 0.0
    dy[base + n_c] = 0.0
    for q_ in range(pan_area.shape[0]):
        bx, by, bz = pan_pos[q_, 0], pan_pos[q_, 1], pan_pos[q_, 2]
        zp = rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz + y[2]
        a = pan_a[q_]
        b = pan_b[q_]
        if zp >= levels[a] and zp >= (eta_max + _EPS_Z if b < 0 else levels[b]):
            continue
        ex = rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz + y[0]
        ey = rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz + y[1]
        h_out = _interp(tab, s0, inv_ds, n_used, ex * cos_b + ey * sin_b, 0) if b < 0 \
            else levels[b]
        q = panel_flow(pan_cd[q_], pan_area[q_], zp, h_out, levels[a], g)
        va = y[base + a]
        if (q > 0.0 and va >= comp_mu[a] * comp_vmax[a]) or (q < 0.0 and va <= 0.0):
            q = 0.0
        if b >= 0:
            vb = y[base + b]
            if (q < 0.0 and vb >= comp_mu[b] * comp_vmax[b]) or (q > 0.0 and vb <= 0.0):
                q = 0.0
            dy[base + b] -= q
        else:
            dy[base + n_c] += q
        dy[base + a] += q


@nb.njit(cache=True)
def _motion(t, y, dy, par, m0, inertia, omega, k, phase, diff_re, diff_im, rad_a, rad_b, rad_c,
            wcen, n_c, rot, fh, fb, nu_dot, amat, s_g, ramp, has_diff, qdd) -> None:
    """Diffraction, springs, damping, radiation memory, mass matrix (with the floodwater point
    masses at ``wcen``) and the kinematics: the rest of dy/dt, given fh (earth axes).

    qdd (6,) ← q̈, the second time derivative of the position and Euler angles q = y[0:6]
    (:func:`_qdd`), for the Nyström step of :func:`simulate`."""
    rho, mass = par[P_RHO], par[P_MASS]
    phi, theta, psi = y[3], y[4], y[5]
    n_r = rad_a.shape[0]
    base = 12 + n_r
    # diffraction: F = ramp Σ Re(X_c e^{iθ_c}), θ_c = k_c s_G − ω_c t + φ_c (a_c folded in X)
    for c in range(omega.shape[0] if has_diff else 0):
        th = k[c] * s_g - omega[c] * t + phase[c]
        cc, sc = math.cos(th), math.sin(th)
        for d in range(6):
            fh[d] += ramp * (diff_re[c, d] * cc - diff_im[c, d] * sc)
    # earth-axis velocities for the heading-line springs
    u, v, w = y[6], y[7], y[8]
    xd = rot[0, 0] * u + rot[0, 1] * v + rot[0, 2] * w
    yd = rot[1, 0] * u + rot[1, 1] * v + rot[1, 2] * w
    p, q, r = y[9], y[10], y[11]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    psid = (sf * q + cf * r) / ct
    fh[0] -= par[P_K_SURGE] * y[0] + par[P_C_SURGE] * xd
    fh[1] -= par[P_K_SWAY] * y[1] + par[P_C_SWAY] * yd
    fh[5] -= par[P_K_YAW] * psi + par[P_C_YAW] * psid
    # to body axes: f_body = Rᵀ f_earth
    for a in range(3):
        fb[a] = rot[0, a] * fh[0] + rot[1, a] * fh[1] + rot[2, a] * fh[2]
        fb[3 + a] = rot[0, a] * fh[3] + rot[1, a] * fh[4] + rot[2, a] * fh[5]
    # viscous roll damping (body roll rate)
    fb[3] -= par[P_B44_LIN] * p + par[P_B44_QUAD] * p * abs(p)
    # radiation memory: F = −C x_r ; ẋ_r = A x_r + B ν
    for i in range(6):
        acc = 0.0
        for j in range(n_r):
            acc += rad_c[i, j] * y[12 + j]
        fb[i] -= acc
    for i in range(n_r):
        acc = 0.0
        for j in range(n_r):
            acc += rad_a[i, j] * y[12 + j]
        for j in range(6):
            acc += rad_b[i, j] * y[6 + j]
        dy[12 + i] = acc
    # rigid-body Coriolis–centripetal terms: −[ω × m v ; ω × I ω]
    fb[0] -= mass * (q * w - r * v)
    fb[1] -= mass * (r * u - p * w)
    fb[2] -= mass * (p * v - q * u)
    iw0 = inertia[0, 0] * p + inertia[0, 1] * q + inertia[0, 2] * r
    iw1 = inertia[1, 0] * p + inertia[1, 1] * q + inertia[1, 2] * r
    iw2 = inertia[2, 0] * p + inertia[2, 1] * q + inertia[2, 2] * r
    fb[3] -= q * iw2 - r * iw1
    fb[4] -= r * iw0 - p * iw2
    fb[5] -= p * iw1 - q * iw0
    # mass matrix with the floodwater point masses (body axes, about G); solve for ν̇
    for i in range(6):
        for j in range(6):
            amat[i, j] = m0[i, j]
    for c in range(n_c):
        mw = rho * max(y[base + c], 0.0)
        if mw == 0.0:
            continue
        rx = rot[0, 0] * wcen[c, 0] + rot[1, 0] * wcen[c, 1] + rot[2, 0] * wcen[c, 2]
        ry = rot[0, 1] * wcen[c, 0] + rot[1, 1] * wcen[c, 1] + rot[2, 1] * wcen[c, 2]
        rz = rot[0, 2] * wcen[c, 0] + rot[1, 2] * wcen[c, 1] + rot[2, 2] * wcen[c, 2]
        r2 = rx * rx + ry * ry + rz * rz
        for i in range(3):
            amat[i, i] += mw
        # upper right −m[r]×, lower left m[r]×
        amat[0, 4] += mw * rz
        amat[0, 5] -= mw * ry
        amat[1, 3] -= mw * rz
        amat[1, 5] += mw * rx
        amat[2, 3] += mw * ry
        amat[2, 4] -= mw * rx
        amat[4, 0] += mw * rz
        amat[5, 0] -= mw * ry
        amat[3, 1] -= mw * rz
        amat[5, 1] += mw * rx
        amat[3, 2] += mw * ry
        amat[4, 2] -= mw * rx
        rr = (rx, ry, rz)
        for i in range(3):
            for j in range(3):
                amat[3 + i, 3 + j] += mw * ((r2 if i == j else 0.0) - rr[i] * rr[j])
    solve6(amat, fb, nu_dot)
    if par[P_CAPTIVE] != 0.0:
        for i in range(12):
            dy[i] = 0.0
        for i in range(6):
            qdd[i] = 0.0
        return
    # kinematics
    dy[0] = xd
    dy[1] = yd
    dy[2] = rot[2, 0] * u + rot[2, 1] * v + rot[2, 2] * w
    dy[3] = p + (sf * q + cf * r) * tt
    dy[4] = cf * q - sf * r
    dy[5] = psid
    for i in range(6):
        dy[6 + i] = nu_dot[i]
    _qdd(y, dy, rot, cf, sf, ct, qdd)


@nb.njit(cache=True, inline="always")
def _qdd(y, dy, rot, cf, sf, ct, qdd) -> None:
    """qdd (6,) ← q̈ = d/dt (J(q) ν) = J̇ ν + J ν̇, q = (x, y, z, φ, θ, ψ) = y[0:6], ν = y[6:12],
    given q̇ = J ν = dy[0:6] and ν̇ = dy[6:12] (z-y-x Euler angles, the module's convention).

    Translation: ẋ = R u, so ẍ = Ṙ u + R u̇ = R (ω × u + u̇) (Ṙ = R [ω]×).
    Rotation: η̇ = T(φ, θ) ω with T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]],
    so η̈ = T ω̇ + φ̇ ∂T/∂φ ω + θ̇ ∂T/∂θ ω (Fossen 2011, §2.2.1, differentiated).
    """
    u, v, w = y[6], y[7], y[8]
    p, q, r = y[9], y[10], y[11]
    ax = q * w - r * v + dy[6]
    ay = r * u - p * w + dy[7]
    az = p * v - q * u + dy[8]
    for a in range(3):
        qdd[a] = rot[a, 0] * ax + rot[a, 1] * ay + rot[a, 2] * az
    pd, qd, rd = dy[9], dy[10], dy[11]
    st = math.sin(y[4])
    ic = 1.0 / ct
    tt = st * ic
    phid, thd = dy[3], dy[4]
    sqr = sf * q + cf * r
    cqr = cf * q - sf * r
    sdd = sf * qd + cf * rd
    qdd[3] = pd + sdd * tt + phid * cqr * tt + thd * sqr * ic * ic
    qdd[4] = cf * qd - sf * rd - phid * sqr
    qdd[5] = sdd * ic + phid * cqr * ic + thd * sqr * st * ic * ic



@nb.njit(cache=True)
def _rhs(
    t, y, dy, par, verts_b, m0, inertia, omega, k, phase, depth_amp_t, z_levels,
    diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, has_diff, qdd, reuse,
) -> float:
    """Right-hand side dy/dt of the state ``y``, and q̈ into qdd (6,) (:func:`_qdd`); returns
    the wave elevation at the CoG (m).

    ``flood`` is the tuple of :func:`make_flood`, ``work`` that of :func:`make_sim_work`;
    ``has_diff`` False skips the (all-zero) diffraction forces. ``reuse``: t and y[0:6] are
    those of the previous call, so its hull pressure forces (which depend on them alone) are
    taken as they are instead of integrated again (stages 2 and 3 of the Nyström step).
    """
    rot, fh, fb, nu_dot, amat, _, hkeep = work[0]
    if reuse:
        for d in range(6):
            fh[d] = hkeep[d]
        slot, s_g, ramp = int(hkeep[6]), hkeep[7], hkeep[8]
    else:
        slot, s_g, ramp = _hydro(t, y, par, verts_b, omega, k, phase, depth_amp_t, z_levels,
                                 work)
        for d in range(6):
            hkeep[d] = fh[d]
        hkeep[6], hkeep[7], hkeep[8] = slot, s_g, ramp
    tw = work[2]
    ds = par[P_DS]
    tab = tw[0][slot]
    s0 = tw[2][slot, 0] * ds
    n_used = tw[2][slot, 1]
    eta_g = _interp(tab, s0, 1.0 / ds, n_used, s_g, 0)
    # gravity (earth axes)
    fh[2] -= par[P_MASS] * par[P_G]
    _floodwater(y, dy, par, rot, tab, s0, 1.0 / ds, n_used, tw[1][slot, 1], rad_a.shape[0],
                flood, fh)
    _motion(t, y, dy, par, m0, inertia, omega, k, phase, diff_re, diff_im, rad_a, rad_b, rad_c,
            flood[16], flood[4].shape[0], rot, fh, fb, nu_dot, amat, s_g, ramp, has_diff, qdd)
    return eta_g


def make_work(n_v: int, n_s: int, n_comp: int, n_levels: int) -> tuple:
    """Scratch arrays of the stand-alone kernels (:func:`place_vertices`, :func:`wave_table`,
    :func:`hull_forces`): (rot, table, cos_work, work_e, work_s, work_z, work_p, p3, z3, poly,
    ppoly, out6, f6, nu6, a66). :func:`simulate` takes :func:`make_sim_work`."""
    return (np.empty((3, 3)), np.zeros((n_s, n_levels + 1)), np.empty((n_s, max(n_comp, 1))),
            np.empty((n_v, 3)), np.empty(n_v), np.empty(n_v), np.empty(n_v), np.empty((3, 3)),
            np.empty(3), np.empty((4, 3)), np.empty(4), np.empty(6), np.empty(6), np.empty(6),
            np.empty((6, 6)))


def make_flood(comp_verts, comp_faces, comp_vstart, comp_fstart, comp_mu, comp_vmax, pan_pos,
               pan_area, pan_cd, pan_a, pan_b, levels0) -> tuple:
    """The floodwater tuple of :func:`_rhs`: compartments (vertices (Nv, 3) body axes from G,
    faces (Nf, 3) local to each compartment, offsets (n_c + 1,), permeability, moulded volume),
    opening panels (position (n_p, 3) body axes from G, area, Cd, compartment index, other side
    index or −1 for the sea) and the starting levels (earth z); plus scratch and the
    free-surface warm start (per compartment: [0:3] centre of the free surface in body axes
    from G, [3] volume, [4] μ·A_wp (0: none), [5:8] the surface's normal in body axes, [8] its
    tilt coefficient κ). Compartment meshes go through :func:`merge_planar` (same surfaces)."""
    comp_verts, comp_faces, comp_vstart, comp_fstart = _simplify_compartments(
        np.asarray(comp_verts, dtype=np.float64), np.asarray(comp_faces, dtype=np.int64),
        np.asarray(comp_vstart, dtype=np.int64), np.asarray(comp_fstart, dtype=np.int64))
    nv = comp_verts.shape[0]
    nc = comp_mu.shape[0]
    f = np.ascontiguousarray
    return (f(comp_verts, dtype=np.float64), f(comp_faces, dtype=np.uint32),
            f(comp_vstart, dtype=np.int64), f(comp_fstart, dtype=np.int64),
            f(comp_mu, dtype=np.float64), f(comp_vmax, dtype=np.float64),
            f(pan_pos, dtype=np.float64), f(pan_area, dtype=np.float64),
            f(pan_cd, dtype=np.float64), f(pan_a, dtype=np.int64), f(pan_b, dtype=np.int64),
            np.array(levels0, dtype=np.float64), np.empty((nv, 3)), np.empty((4, 3)),
            np.empty(7), np.empty(7), np.zeros((nc, 3)), np.zeros((nc, 9)))


def merge_planar(verts: np.ndarray, faces: np.ndarray, rtol: float = 1e-10):
    """The same closed surface in fewer triangles: each set of coplanar faces (same plane and
    orientation) that covers a convex polygon is re-triangulated as a fan of that polygon's
    corners. Returns (verts, faces) (unused vertices dropped) or ``None`` if nothing merges.

    For the floodwater only: its integrands (volume, moments, waterplane) are polynomials the
    clip rule integrates exactly, over each triangle separately, so any triangulation of the
    same surface gives the same integrals below any plane to round-off (T-junctions between
    the merged polygons and their neighbours do not matter for a surface integral). A box
    meshed in 196 triangles needs 12; a deck's flat side walls, cut by every free surface on
    the deck, become two triangles each.
    """
    from scipy.spatial import ConvexHull, QhullError

    verts = np.asarray(verts, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if faces.shape[0] < 4:
        return None
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    cr = np.cross(b - a, c - a)
    area2 = np.linalg.norm(cr, axis=1)
    ok = area2 > 0.0
    n = np.zeros_like(cr)
    n[ok] = cr[ok] / area2[ok, None]
    d = np.einsum("ij,ij->i", n, a)
    size = float(np.ptp(verts, axis=0).max()) or 1.0
    key = np.c_[np.round(n * 1e9), np.round(d / size * 1e9)]
    _, group = np.unique(key, axis=0, return_inverse=True)
    group = group.ravel()
    new_faces = []
    merged = False
    for gi in np.unique(group):
        idx = np.nonzero(group == gi)[0]
        if idx.size < 3 or not ok[idx].all():
            new_faces.append(faces[idx])
            continue
        nn = n[idx[0]]
        vid = np.unique(faces[idx])
        p = verts[vid]
        if np.abs(p @ nn - d[idx[0]]).max() > 1e-9 * size:
            new_faces.append(faces[idx])
            continue
        u = np.cross(nn, [1.0, 0.0, 0.0] if abs(nn[0]) < 0.9 else [0.0, 1.0, 0.0])
        u /= np.linalg.norm(u)
        w = np.cross(nn, u)  # (u, w, n) right-handed: counter-clockwise in (u, w) is outward
        q = np.c_[p @ u, p @ w]
        try:
            hull = ConvexHull(q)
        except (QhullError, ValueError):
            new_faces.append(faces[idx])
            continue
        total = 0.5 * float(area2[idx].sum())
        if hull.vertices.size - 2 >= idx.size or abs(hull.volume - total) > rtol * total:
            new_faces.append(faces[idx])
            continue
        ring = vid[hull.vertices]  # counter-clockwise
        new_faces.append(np.c_[np.full(ring.size - 2, ring[0]), ring[1:-1], ring[2:]])
        merged = True
    if not merged:
        return None
    f = np.concatenate(new_faces)
    keep = np.unique(f)
    new = -np.ones(verts.shape[0], dtype=np.int64)
    new[keep] = np.arange(keep.size)
    return np.ascontiguousarray(verts[keep]), np.ascontiguousarray(new[f])


def _simplify_compartments(verts, faces, vstart, fstart):
    """Each compartment mesh through :func:`merge_planar`; offsets rebuilt."""
    vs, fs = [], []
    for c in range(vstart.shape[0] - 1):
        v = verts[vstart[c]:vstart[c + 1]]
        f = faces[fstart[c]:fstart[c + 1]]
        m = merge_planar(v, f)
        if m is not None:
            v, f = m
        vs.append(v)
        fs.append(f)
    if not vs:
        return verts, faces, vstart, fstart
    return (np.concatenate(vs), np.concatenate(fs),
            np.cumsum([0] + [v.shape[0] for v in vs]), np.cumsum([0] + [f.shape[0] for f in fs]))


def no_flood() -> tuple:
    """An empty floodwater tuple (intact ship)."""
    z = np.zeros(0)
    zi = np.zeros(0, dtype=np.int64)
    return make_flood(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(1, np.int64),
                      np.zeros(1, np.int64), z, z, np.zeros((0, 3)), z, z, zi, zi, z)


def hull_order(verts_b: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hull mesh renumbered for the time loop: vertices by height (body z), faces by
    their lowest vertex. The same mesh (each face keeps its corner order, hence its
    orientation); results change only by the summation order (round-off). Sorted, the wet/dry
    tests of neighbouring vertices and faces mostly agree, which the branch predictor and the
    caches reward (~5 % on the pressure integration of the DTMB 5415 mesh)."""
    verts_b = np.asarray(verts_b, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    order = np.lexsort((verts_b[:, 1], verts_b[:, 0], verts_b[:, 2]))
    new = np.empty_like(order)
    new[order] = np.arange(order.size)
    f = new[faces]
    forder = np.lexsort((f.max(axis=1), f.min(axis=1)))
    return np.ascontiguousarray(verts_b[order]), np.ascontiguousarray(f[forder])


def make_sim_work(verts_b: np.ndarray, faces: np.ndarray, n_s: int, k: np.ndarray,
                  z_levels: np.ndarray, ds: float) -> tuple:
    """Scratch and per-realisation constants of :func:`simulate`, allocated once per run.

    verts_b (n_v, 3) hull vertices from G, body axes; faces (n_f, 3); n_s rows of each of the
    two cached wave tables (spacing ds, m); k (n_comp,) wavenumbers; z_levels (n_l,) the z′
    levels of the table columns.
    """
    verts_b = np.ascontiguousarray(verts_b, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    z_levels = np.ascontiguousarray(z_levels, dtype=np.float64)
    k = np.ascontiguousarray(k, dtype=np.float64)
    n_v = verts_b.shape[0]
    n_c = k.shape[0]
    n_l = z_levels.shape[0]
    if n_l < 2:
        raise ValueError("make_sim_work: at least two z' levels")
    wv = np.empty((6, n_v))
    hull_weights(verts_b, faces, wv)
    lbin = np.empty(_n_bins(z_levels), dtype=np.int64)
    inv_dz = np.empty(max(n_l - 1, 1))
    inv_bin = level_bins(z_levels, lbin, inv_dz)
    wpar = np.array([inv_bin, 1.0 if _aligned(z_levels, inv_bin) else 0.0])
    misc = (np.empty((3, 3)), np.empty(6), np.empty(6), np.empty(6), np.empty((6, 6)),
            np.empty(6), np.zeros(9))
    span = np.empty((4, faces.shape[0]), dtype=np.int64)
    face_span(faces, span)
    wf = np.empty((faces.shape[0], 12))
    face_weights(verts_b, faces, wf)
    hw = (faces.astype(np.uint32), wv, np.empty(n_v), np.empty(n_v), np.empty(n_v), np.empty(n_v),
          np.empty((4, 3)), np.empty(4), lbin, inv_dz, wpar, span, wf,
          level_affine(z_levels, lbin, inv_dz))
    dc = np.empty(max(n_c, 1))
    dsn = np.empty(max(n_c, 1))
    _phasor_steps(k, ds, dc, dsn)
    nc1 = max(n_c, 1)
    tw = (np.zeros((2, n_s, n_l + 1)), np.full((2, 3), np.nan), np.zeros((2, 4), np.int64),
          np.empty((n_s, nc1), np.float32), np.empty(n_c), np.empty(n_c), dc[:n_c], dsn[:n_c],
          np.zeros((2, 2, n_c)), np.zeros((2, 2, n_c)), np.zeros((2, n_c)), np.zeros(1))
    return misc, hw, tw


@nb.njit(cache=True)
def _nu_from_qdot(y: np.ndarray, qdot: np.ndarray, rot: np.ndarray) -> None:
    """y[6:12] ← ν = J(q)⁻¹ q̇ for q = y[0:6]: u = Rᵀ ẋ and (p, q, r) = T⁻¹ η̇ with
    T⁻¹ = [[1, 0, −sθ], [0, cφ, sφ cθ], [0, −sφ, cφ cθ]] (z-y-x Euler angles); rot (3, 3)
    scratch."""
    rotation_matrix(y[3], y[4], y[5], rot)
    for a in range(3):
        y[6 + a] = rot[0, a] * qdot[0] + rot[1, a] * qdot[1] + rot[2, a] * qdot[2]
    cf, sf = math.cos(y[3]), math.sin(y[3])
    ct, st = math.cos(y[4]), math.sin(y[4])
    phid, thd, psid = qdot[3], qdot[4], qdot[5]
    y[9] = phid - psid * st
    y[10] = thd * cf + psid * sf * ct
    y[11] = -thd * sf + psid * cf * ct


@nb.njit(cache=True, inline="always")
def _stage_state(y, ytmp, qv, vs, a, kz, c, cq, move, rot) -> None:
    """The state of a Nyström stage into ytmp from the step's start y (module docstring):
    q̇ = qv + c a, z = y[12:] + c kz[12:] and, if ``move``, q = y[0:6] + c qv + cq a (else
    ytmp keeps the previous stage's q); ν from q̇ (:func:`_nu_from_qdot`, rot (3, 3)
    scratch)."""
    for i in range(6):
        if move:
            ytmp[i] = y[i] + c * qv[i] + cq * a[i]
        vs[i] = qv[i] + c * a[i]
    for i in range(12, y.shape[0]):
        ytmp[i] = y[i] + c * kz[i]
    _nu_from_qdot(ytmp, vs, rot)


@nb.njit(cache=True)
def simulate(
    par, y0, verts_b, faces, m0, inertia, omega, k, phase, depth_amp_t, z_levels,
    diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, k1, k2, k3, k4, ytmp, heel_buf, rec,
):
    """Integrate one realisation with the fixed-step Runge–Kutta–Nyström scheme of the module
    docstring from t = 0 to the duration or capsize.

    flood : :func:`make_flood` / :func:`no_flood`; work : :func:`make_sim_work`.
    rec : (n_rec, 9 + n_c) receives rows [t, x, y, z, φ, θ, ψ, η_G, inflow from the sea (m³),
        V_1 … V_nc (m³)] every ``P_REC_EVERY`` steps and at the final state.
    heel_buf : (n_window,) ring buffer of roll for the mean-heel criterion.
    Returns (outcome, t_end, n_rows, max_abs_roll_rad, mean_heel_rad).
    """
    dt = par[P_DT]
    n_steps = int(round(par[P_DURATION] / dt))
    rec_every = int(par[P_REC_EVERY])
    cap_roll = par[P_CAP_ROLL]
    cap_heel = par[P_CAP_HEEL]
    n_win = heel_buf.shape[0]
    n = y0.shape[0]
    y = ytmp.copy()  # the only allocations: the state and the step's scratch, once per call
    for i in range(n):
        y[i] = y0[i]
    nys = np.zeros((6, 6))
    qv, vs, a1, a2, a3, a4 = nys[0], nys[1], nys[2], nys[3], nys[4], nys[5]
    rtmp = np.empty((3, 3))
    hh = 0.5 * dt
    h2 = 0.125 * dt * dt
    heel_sum = 0.0
    max_roll = 0.0
    n_rec = 0
    outcome = SURVIVE
    t = 0.0
    eta = 0.0
    step = 0
    time_phasor(omega, 0.5 * dt, work[2])  # (and no table survives from an earlier call)
    amp = depth_amp_t.astype(np.float32)  # the table product's operand (module docstring)
    fs_pred = flood[17]
    for c in range(fs_pred.shape[0]):  # no free-surface warm start either
        fs_pred[c, 4] = 0.0
        fs_pred[c, 8] = 0.0
    has_diff = False
    for c in range(diff_re.shape[0]):
        for d in range(6):
            if diff_re[c, d] != 0.0 or diff_im[c, d] != 0.0:
                has_diff = True
    for step in range(n_steps + 1):
        t = step * dt
        # stage times as exact multiples of dt/2: equal times share one cached wave table
        t_half = (step + 0.5) * dt
        t_next = (step + 1) * dt
        bad = False
        for i in range(n):
            if not math.isfinite(y[i]):
                bad = True
        # runaway: speeds no floating ship reaches (10 rad/s, 100 m/s), the CoG further from
        # the calm surface than P_ZLIM (twice the hull's height), or a position far off
        for i in range(3):
            if abs(y[6 + i]) > 100.0 or abs(y[9 + i]) > 10.0:
                bad = True
        if bad or abs(y[2]) > par[P_ZLIM] or abs(y[0]) > 1e5 or abs(y[1]) > 1e5:
            outcome = DIVERGED
            break
        if y[2] < -0.5 * par[P_ZLIM]:  # G a hull height below the surface: the ship sank
            outcome = SINK
        eta = _rhs(t, y, k1, par, verts_b, m0, inertia, omega, k, phase, amp, z_levels,
                   diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, has_diff, a1, False)
        roll = y[3]
        if abs(roll) > max_roll:
            max_roll = abs(roll)
        slot = step % n_win
        if step >= n_win:
            heel_sum -= heel_buf[slot]
        heel_buf[slot] = roll
        heel_sum += roll
        if outcome == SINK:
            pass
        elif abs(roll) > cap_roll:
            outcome = CAPSIZE_ROLL
        elif step >= n_win and abs(heel_sum / n_win) > cap_heel:
            outcome = CAPSIZE_MEAN_HEEL
        if (step % rec_every == 0 or outcome != SURVIVE) and n_rec < rec.shape[0]:
            rec[n_rec, 0] = t
            for i in range(6):
                rec[n_rec, 1 + i] = y[i]
            rec[n_rec, 7] = eta
            rec[n_rec, 8] = y[n - 1]
            for c in range(rec.shape[1] - 9):
                rec[n_rec, 9 + c] = y[12 + rad_a.shape[0] + c]
            n_rec += 1
        if outcome != SURVIVE or step == n_steps:
            break
        # the Nyström step (module docstring) in q = y[0:6], q̇ = J(q) ν and the rest of the
        # state z = y[12:]: stages 2 and 3 share (t + dt/2, q), hence the hull forces
        for i in range(6):
            qv[i] = k1[i]
        _stage_state(y, ytmp, qv, vs, a1, k1, hh, h2, True, rtmp)
        _rhs(t_half, ytmp, k2, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, has_diff, a2, False)
        _stage_state(y, ytmp, qv, vs, a2, k2, hh, 0.0, False, rtmp)
        _rhs(t_half, ytmp, k3, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, has_diff, a3, True)
        _stage_state(y, ytmp, qv, vs, a3, k3, dt, 0.5 * dt * dt, True, rtmp)
        _rhs(t_next, ytmp, k4, par, verts_b, m0, inertia, omega, k, phase, amp,
             z_levels, diff_re, diff_im, rad_a, rad_b, rad_c, flood, work, has_diff, a4, False)
        for i in range(6):
            y[i] += dt * qv[i] + dt * dt / 6.0 * (a1[i] + a2[i] + a3[i])
            vs[i] = qv[i] + dt / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
        for i in range(12, n):
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        _nu_from_qdot(y, vs, rtmp)
    mean_heel = heel_sum / min(step + 1, n_win)
    return outcome, t, n_rec, max_roll, mean_heel
