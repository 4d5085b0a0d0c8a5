"""Incident-wave kinematics of a long-crested linear sea: numba kernels, arrays in and out.

Conventions (design §4): earth axes z up, calm water z = 0, x/y the ship's body axes at rest;
heading β from +x to the direction the waves travel, passed as ``cos_b`` = cos β, ``sin_b`` =
sin β. Components (ω_i rad/s, a_i m, k_i rad/m, φ_i rad) are the arrays of a
:class:`~shipstab_cli.waves.realisation.Realisation`, each (n,) float64 contiguous. Depth h in m,
``inf`` for deep water. The position along the direction of travel is s = x cos β + y sin β (m)
and the phase of component i is θ_i = k_i s − ω_i t + φ_i.

Linear (Airy) superposition (Newman 1977, *Marine Hydrodynamics*, §6.2–6.3; DNV-RP-C205 §3.2)::

    η(x, y, t) = Σ a_i cos θ_i                                                           (1)
    p(x, y, z, t) = ρ g Σ a_i f_i(z') cos θ_i − ρ g z          (z ≤ η; p = 0 above η)      (2)
    u_h = Σ a_i ω_i F_i(z') cos θ_i,  (u_x, u_y) = u_h (cos β, sin β),
    w   = Σ a_i ω_i G_i(z') sin θ_i                            (zero above η)              (3)

    deep water:   f = F = G = e^{k z'}
    depth h:      f = cosh k(z'+h) / cosh kh,  F = cosh k(z'+h) / sinh kh,
                  G = sinh k(z'+h) / sinh kh

from the potential Φ = Σ (a_i g/ω_i) cosh k_i(z+h)/cosh k_i h · sin θ_i (p_dyn = −ρ ∂Φ/∂t,
u = ∇Φ, with ω² = g k tanh kh). Linear theory holds these at z ≤ 0 only; **Wheeler (1970)
stretching** maps the wetted column [−h, η] onto [−h, 0]::

    z' = (z − η) h / (h + η)     (deep water: z' = z − η),                                (4)

so that at the instantaneous surface z = η the dynamic pressure ρ g η cancels the hydrostatic
−ρ g η and p = 0 there exactly (to round-off). The hyperbolic ratios are evaluated as
e^{k z'} (1 ± e^{−2k(z'+h)}) / (1 ± e^{−2kh}), which cannot overflow; z' is clipped at −h
(the sea bed). Components with k = 0 (ω = 0) carry no motion and are skipped in (2)–(3).

The per-time kernels allocate nothing: outputs go into caller-owned arrays. Performance note:
:func:`elevation_line` and :func:`elevation_series` on a uniform grid advance cos/sin of each
component by a rotation (angle-addition recurrence, 4 multiplications per point), re-anchored
with exact cos/sin every 256 points, so their error stays ~1e-13 relative.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

__all__ = [
    "elevation",
    "elevation_line",
    "elevation_series",
    "interp_line",
    "pressure",
    "velocity",
]

_ANCHOR = 256  # points between exact cos/sin evaluations in the rotation recurrence
_UNIFORM_RTOL = 1e-12


@njit(cache=True, error_model="numpy")
def elevation(
    t: float,
    x: float,
    y: float,
    omega: np.ndarray,
    amp: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    cos_b: float,
    sin_b: float,
) -> float:
    """η(x, y, t) = Σ a_i cos(k_i (x cos β + y sin β) − ω_i t + φ_i), m (eq. 1).

    t in s; x, y in m (earth axes); arrays (n,) as in the module docstring.
    """
    s = x * cos_b + y * sin_b
    eta = 0.0
    for i in range(omega.shape[0]):
        eta += amp[i] * math.cos(k[i] * s - omega[i] * t + phase[i])
    return eta


@njit(cache=True, error_model="numpy")
def _add_harmonic(a: float, th0: float, dth: float, out: np.ndarray) -> None:
    """out[j] += a cos(th0 + j dth), j = 0 … len(out)−1, by re-anchored rotation."""
    n = out.shape[0]
    cd = math.cos(dth)
    sd = math.sin(dth)
    j = 0
    while j < n:
        th = th0 + j * dth
        c = math.cos(th)
        s = math.sin(th)
        stop = min(j + _ANCHOR, n)
        while j < stop:
            out[j] += a * c
            c, s = c * cd - s * sd, s * cd + c * sd
            j += 1


@njit(cache=True, error_model="numpy")
def _add_harmonics4(
    a0: float, a1: float, a2: float, a3: float,
    t0: float, t1: float, t2: float, t3: float,
    d0: float, d1: float, d2: float, d3: float,
    out: np.ndarray,
) -> None:
    """:func:`_add_harmonic` for four components (amplitudes a, start phases t, steps d) at once.

    Four independent rotation chains per point hide the latency of each chain's multiply-add
    dependency (about 3x faster than one component at a time).
    """
    n = out.shape[0]
    cd0, sd0 = math.cos(d0), math.sin(d0)
    cd1, sd1 = math.cos(d1), math.sin(d1)
    cd2, sd2 = math.cos(d2), math.sin(d2)
    cd3, sd3 = math.cos(d3), math.sin(d3)
    j = 0
    while j < n:
        c0, s0 = math.cos(t0 + j * d0), math.sin(t0 + j * d0)
        c1, s1 = math.cos(t1 + j * d1), math.sin(t1 + j * d1)
        c2, s2 = math.cos(t2 + j * d2), math.sin(t2 + j * d2)
        c3, s3 = math.cos(t3 + j * d3), math.sin(t3 + j * d3)
        stop = min(j + _ANCHOR, n)
        while j < stop:
            out[j] += (a0 * c0 + a1 * c1) + (a2 * c2 + a3 * c3)
            c0, s0 = c0 * cd0 - s0 * sd0, s0 * cd0 + c0 * sd0
            c1, s1 = c1 * cd1 - s1 * sd1, s1 * cd1 + c1 * sd1
            c2, s2 = c2 * cd2 - s2 * sd2, s2 * cd2 + c2 * sd2
            c3, s3 = c3 * cd3 - s3 * sd3, s3 * cd3 + c3 * sd3
            j += 1


@njit(cache=True, error_model="numpy")
def _sum_uniform(
    q0: float,
    dq: float,
    r: float,
    kq: np.ndarray,
    kr: np.ndarray,
    amp: np.ndarray,
    phase: np.ndarray,
    out: np.ndarray,
) -> None:
    """out[j] += Σ_i a_i cos(kq_i (q0 + j dq) + kr_i r + φ_i) on a uniform grid in q.

    Along s at time t: q = s, kq = k, r = −t, kr = ω. In time at position s: q = t, kq = −ω,
    r = s, kr = k.
    """
    n = kq.shape[0]
    i = 0
    while i + 4 <= n:
        _add_harmonics4(
            amp[i], amp[i + 1], amp[i + 2], amp[i + 3],
            kq[i] * q0 + kr[i] * r + phase[i], kq[i + 1] * q0 + kr[i + 1] * r + phase[i + 1],
            kq[i + 2] * q0 + kr[i + 2] * r + phase[i + 2],
            kq[i + 3] * q0 + kr[i + 3] * r + phase[i + 3],
            kq[i] * dq, kq[i + 1] * dq, kq[i + 2] * dq, kq[i + 3] * dq,
            out,
        )
        i += 4
    while i < n:
        _add_harmonic(amp[i], kq[i] * q0 + kr[i] * r + phase[i], kq[i] * dq, out)
        i += 1


@njit(cache=True, error_model="numpy")
def _is_uniform(s: np.ndarray) -> bool:
    n = s.shape[0]
    if n < 3:
        return True
    ds = (s[n - 1] - s[0]) / (n - 1)
    tol = _UNIFORM_RTOL * (abs(s[0]) + abs(s[n - 1]) + abs(ds))
    for j in range(n):  # noqa: SIM110 - numba does not compile all() over a generator
        if abs(s[j] - (s[0] + j * ds)) > tol:
            return False
    return True


@njit(cache=True, error_model="numpy")
def elevation_line(
    t: float,
    s: np.ndarray,
    omega: np.ndarray,
    amp: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    out: np.ndarray,
) -> None:
    """η on a 1-D grid along the direction of travel: out[j] = Σ a_i cos(k_i s_j − ω_i t + φ_i).

    ``s`` (n_s,) positions s = x cos β + y sin β, m; ``out`` (n_s,) is overwritten, m. Design §8:
    evaluate once per integrator stage, then :func:`interp_line` at each point needed. A
    uniform ``s`` (e.g. ``np.linspace``) uses the rotation recurrence; any other grid is summed
    directly.
    """
    n_s = s.shape[0]
    for j in range(n_s):
        out[j] = 0.0
    if n_s == 0:
        return
    if _is_uniform(s):
        ds = (s[n_s - 1] - s[0]) / (n_s - 1) if n_s > 1 else 0.0
        _sum_uniform(s[0], ds, -t, k, omega, amp, phase, out)
    else:
        for i in range(omega.shape[0]):
            c = phase[i] - omega[i] * t
            for j in range(n_s):
                out[j] += amp[i] * math.cos(k[i] * s[j] + c)


@njit(cache=True, error_model="numpy")
def elevation_series(
    times: np.ndarray,
    x: float,
    y: float,
    omega: np.ndarray,
    amp: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    cos_b: float,
    sin_b: float,
    out: np.ndarray,
) -> None:
    """η(x, y, t_j) at one point for times ``times`` (n_t,) s; ``out`` (n_t,) overwritten, m."""
    n_t = times.shape[0]
    for j in range(n_t):
        out[j] = 0.0
    if n_t == 0:
        return
    s = x * cos_b + y * sin_b
    if _is_uniform(times):
        dt = (times[n_t - 1] - times[0]) / (n_t - 1) if n_t > 1 else 0.0
        _sum_uniform(times[0], dt, s, -omega, k, amp, phase, out)
    else:
        for i in range(omega.shape[0]):
            c = k[i] * s + phase[i]
            for j in range(n_t):
                out[j] += amp[i] * math.cos(c - omega[i] * times[j])


@njit(cache=True, error_model="numpy")
def interp_line(s0: float, ds: float, eta_line: np.ndarray, s: float) -> float:
    """Linear interpolation of ``eta_line`` (grid s_j = s0 + j ds, m; ds > 0) at s (m).

    Outside the grid the end value is returned (the caller sizes the grid to cover the ship).
    Error ≤ (ds²/8) max|∂²η/∂s²| ≤ (ds²/8) Σ a_i k_i².
    """
    n = eta_line.shape[0]
    if n == 1:
        return eta_line[0]
    u = (s - s0) / ds
    if u <= 0.0:
        return eta_line[0]
    if u >= n - 1:
        return eta_line[n - 1]
    j = int(u)
    f = u - j
    return eta_line[j] + f * (eta_line[j + 1] - eta_line[j])


@njit(cache=True, error_model="numpy")
def _stretched(z: float, eta: float, depth: float) -> float:
    """Wheeler's z' (eq. 4), clipped at the sea bed z' ≥ −h."""
    if math.isinf(depth):
        return z - eta
    zp = (z - eta) * depth / (depth + eta)
    return max(zp, -depth)


@njit(cache=True, error_model="numpy")
def pressure(
    t: float,
    x: float,
    y: float,
    z: float,
    rho: float,
    g: float,
    omega: np.ndarray,
    amp: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    cos_b: float,
    sin_b: float,
    depth: float,
) -> float:
    """Total (hydrostatic + linear dynamic) pressure at (x, y, z, t), Pa gauge; 0 above η.

    p = ρ g Σ a_i f_i(z') cos θ_i − ρ g z (eq. 2) with Wheeler-stretched z' (eq. 4), so that
    p(z = η) = 0. ρ in kg/m³, g in m/s², z in m (z up, calm water 0), depth in m or ``inf``.
    """
    s = x * cos_b + y * sin_b
    eta = 0.0
    for i in range(omega.shape[0]):
        eta += amp[i] * math.cos(k[i] * s - omega[i] * t + phase[i])
    if z > eta:
        return 0.0
    zp = _stretched(z, eta, depth)
    deep = math.isinf(depth)
    acc = 0.0
    for i in range(omega.shape[0]):
        ki = k[i]
        if ki == 0.0:
            continue
        f = math.exp(ki * zp)
        if not deep:
            f *= (1.0 + math.exp(-2.0 * ki * (zp + depth))) / (1.0 + math.exp(-2.0 * ki * depth))
        acc += amp[i] * f * math.cos(ki * s - omega[i] * t + phase[i])
    return rho * g * (acc - z)


@njit(cache=True, error_model="numpy")
def velocity(
    t: float,
    x: float,
    y: float,
    z: float,
    omega: np.ndarray,
    amp: np.ndarray,
    k: np.ndarray,
    phase: np.ndarray,
    cos_b: float,
    sin_b: float,
    depth: float,
    out3: np.ndarray,
) -> None:
    """Water particle velocity (u_x, u_y, w) at (x, y, z, t), m/s, into ``out3`` (3,).

    Eq. (3) with Wheeler-stretched z' (eq. 4); u_h is along the direction of travel, resolved
    into earth x, y by (cos β, sin β); w positive up. Zero above the surface η.
    """
    s = x * cos_b + y * sin_b
    eta = 0.0
    for i in range(omega.shape[0]):
        eta += amp[i] * math.cos(k[i] * s - omega[i] * t + phase[i])
    out3[0] = 0.0
    out3[1] = 0.0
    out3[2] = 0.0
    if z > eta:
        return
    zp = _stretched(z, eta, depth)
    deep = math.isinf(depth)
    uh = 0.0
    w = 0.0
    for i in range(omega.shape[0]):
        ki = k[i]
        if ki == 0.0:
            continue
        e = math.exp(ki * zp)
        if deep:
            fh = e
            fv = e
        else:
            b = math.exp(-2.0 * ki * (zp + depth))
            d = 1.0 - math.exp(-2.0 * ki * depth)
            fh = e * (1.0 + b) / d
            fv = e * (1.0 - b) / d
        th = ki * s - omega[i] * t + phase[i]
        aw = amp[i] * omega[i]
        uh += aw * fh * math.cos(th)
        w += aw * fv * math.sin(th)
    out3[0] = uh * cos_b
    out3[1] = uh * sin_b
    out3[2] = w
