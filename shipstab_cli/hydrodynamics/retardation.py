"""Retardation functions K_ij(t), their checks against the frequency domain, and state-space fits.

Cummins (1962) writes the linear radiation force of a body moving in the time domain as

    F_i(t) = −A∞_ij ẍ_j(t) − ∫₀^t K_ij(τ) ẋ_j(t − τ) dτ,                          (1)

with Ogilvie's (1964) relations to the frequency-domain coefficients:

    K_ij(t) = (2/π) ∫₀^∞ B_ij(ω) cos ωt dω,                                       (2)
    B_ij(ω) = ∫₀^∞ K_ij(t) cos ωt dt,                                            (3)
    A_ij(ω) = A∞_ij − (1/ω) ∫₀^∞ K_ij(t) sin ωt dt.                               (4)

Transform (2) from tabulated B (:func:`retardation_kernel`):

* B(0) = 0 is added (zero speed, 3-D body: the radiated energy flux vanishes as ω → 0) and B is
  interpolated shape-preservingly (PCHIP) onto a fine grid Δω_f ≈ 0.01 rad/s up to ω_N, the
  last tabulated frequency;
* beyond ω_N the *tail* B(ω) = B(ω_N) (ω_N/ω)^p on a geometric grid to ``tail_extent`` · ω_N
  (default 10; beyond, with p = 4, only B(ω_N) ω_N/(3·10³) of area is dropped). p is fitted
  per coefficient to the last four tabulated points (:func:`tail_exponents`, clamped to
  [2, 8]; 4 where they change sign or grow) or given (``tail_power``). The decay is algebraic
  for surface-piercing bodies: a wall-sided hull in surge/sway radiates like a piston
  wavemaker, B ∝ ω⁻³, while heave of a flat bottom decays like e^{−2kT}, i.e. faster than any
  fitted power over the tail; ``tail="none"`` truncates at ω_N
  instead: the error is then the missing ∫_{ω_N}^∞ B dω (in K(0)) plus an oscillation
  (2/π) B(ω_N) sin(ω_N t)/t;
* the integral of the piecewise-linear function through the fine grid times cos ωt is taken
  *exactly* (Filon-type segment formula), so there is no aliasing in t and the only errors are
  the interpolation of B and the tail model.

Checks (3) and (4) (:func:`damping_from_kernel`, :func:`added_mass_from_kernel`) integrate the
piecewise-linear K(t) exactly to T_mem; the truncation error is of order |K(T_mem)|/ω.
Against Capytaine (``tests/test_ogilvie.py``: 2 × 1 × 0.4 m box, band to kT = 4, A∞ from the
ω = ∞ solve) (3) returns B within 0.05 % of max|B| and (4) A within 0.4 % of |A(ω)| over the
whole band for heave, roll and pitch; surge, sway and yaw, whose B still is 28–45 % of its peak
at kT = 4 (B ∝ ω⁻³ only asymptotically), depend on the tail model: 1–7 % of |A(ω)|. The data
must be free of irregular frequencies (B ≥ 0): a lid that leaves part of the waterplane open,
or lies too close to the surface, puts spikes into A and B that no transform can reconcile.

State-space approximation (:func:`fit_state_space`): K(t) ≈ C e^{At} B with A real, stable,
block-diagonal in real modal form (1×1 blocks λ < 0 for real poles, 2×2 blocks
[[σ, ω₀], [−ω₀, σ]] with σ < 0 for complex pairs), B = 1 (or [1, 0]) per block. Poles by the
matrix-pencil method on uniformly sampled K (Hua & Sarkar 1990; Prony-type, cf. Duclos et al.
2001, Taghipour, Perez & Moan 2008), unstable or too slow poles reflected, residues by linear
least squares on the full grid. Then μ(t) = ∫K(τ)u(t−τ)dτ = C z with ż = A z + B u, u = ẋ_j.
The fitted pair's frequency response is H(ω) = C (iωI − A)^{-1} B = ∫₀^∞ K e^{−iωt} dt, so
B_fit(ω) = Re H and A_fit(ω) = A∞ + Im H / ω.

:func:`build_radiation_model` fits every significant K_ij and packs the result in
:class:`RadiationModel` (flat float64 arrays for a numba integrator); pairs whose fit stays
above the tolerance are flagged for direct convolution with the tabulated kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from .. import _jitcache  # noqa: F401  (numba's cache: stamped by every kernel source)

_trapezoid = getattr(np, "trapezoid", None) or np.trapz  # numpy < 2 has only trapz

DEFAULT_T_MAX = 40.0
"""Default memory T_mem of the kernels, s full scale."""
DEFAULT_DT = 0.05
"""Default kernel time step, s."""
RK4_MEMORY_RADIUS = 2.0
"""|λ|·h bound on the memory poles for RK4 of step h (its stability region holds the left
half-disc of radius 2.61; 2.0 leaves room for the coupling to the body)."""
PASSIVITY_OMEGA = np.concatenate([np.geomspace(1e-3, 0.2, 40), np.linspace(0.2, 3.0, 120)[1:]])
"""Grid (× the last tabulated ω) on which diagonal fits must keep B_fit ≥ 0."""


# -- exact transforms of piecewise-linear functions ----------------------------------------
def _pl_transform(x: np.ndarray, y: np.ndarray, w: np.ndarray, kind: str) -> np.ndarray:
    """∫_{x₀}^{x_M} y(x) cos(w x) dx (``kind="cos"``) or … sin(w x) dx (``"sin"``) for the
    piecewise-linear y through the nodes, exactly.

    x : (M+1,) increasing nodes; y : (M+1, P) values; w : (nw,) ≥ 0. Returns (nw, P).

    Per segment with slope s_k: ∫ y cos = [y sin(wx)/w] + s [cos(wx)/w²] and
    ∫ y sin = [−y cos(wx)/w] + s [sin(wx)/w²]; summed, the second terms become
    Σ_k c_k cos(w x_k)/w² with c_0 = −s_0, c_k = s_{k−1} − s_k, c_M = s_{M−1}.
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    y2 = y.reshape(y.shape[0], -1)
    w = np.atleast_1d(np.asarray(w, dtype=np.float64))
    s = np.diff(y2, axis=0) / np.diff(x)[:, None]
    c = np.zeros_like(y2)
    c[0] = -s[0]
    c[-1] += s[-1]
    c[1:-1] = s[:-1] - s[1:]
    out = np.empty((w.size, y2.shape[1]))
    zero = w == 0.0
    if np.any(zero):
        val = _trapezoid(y2, x, axis=0) if kind == "cos" else np.zeros(y2.shape[1])
        out[zero] = val
    wz = w[~zero]
    if wz.size:
        arg = np.outer(wz, x)  # (nw, M+1)
        if kind == "cos":
            edge = (np.outer(np.sin(wz * x[-1]), y2[-1]) - np.outer(np.sin(wz * x[0]), y2[0]))
            out[~zero] = edge / wz[:, None] + (np.cos(arg) @ c) / wz[:, None] ** 2
        else:
            edge = (-np.outer(np.cos(wz * x[-1]), y2[-1]) + np.outer(np.cos(wz * x[0]), y2[0]))
            out[~zero] = edge / wz[:, None] + (np.sin(arg) @ c) / wz[:, None] ** 2
    return out.reshape((w.size,) + y.shape[1:])


def time_grid(t_max: float = DEFAULT_T_MAX, dt: float = DEFAULT_DT) -> np.ndarray:
    """t = 0, dt, …, t_max (s), shape (round(t_max/dt) + 1,)."""
    n = int(round(t_max / dt))
    return np.arange(n + 1) * dt


def tail_exponents(omega: np.ndarray, b: np.ndarray, n_last: int = 4,
                   bounds: tuple[float, float] = (2.0, 8.0), default: float = 4.0) -> np.ndarray:
    """Exponent p of the tail B ∝ ω^{−p} of each column of ``b`` (nω, P): the least-squares
    slope of −ln|B| against ln ω over the last ``n_last`` tabulated points, clamped to
    ``bounds``; ``default`` where those points change sign or grow. Returns (P,)."""
    omega = np.asarray(omega, dtype=np.float64)
    b2 = np.asarray(b, dtype=np.float64).reshape(omega.size, -1)
    out = np.full(b2.shape[1], default)
    n_last = min(n_last, int(np.count_nonzero(omega > 0)))
    if n_last < 2:
        return out
    lw = np.log(omega[-n_last:])
    for c in range(b2.shape[1]):
        v = b2[-n_last:, c]
        if np.all(v > 0) or np.all(v < 0):
            slope = -np.polyfit(lw, np.log(np.abs(v)), 1)[0]
            if slope > 0:
                out[c] = min(max(slope, bounds[0]), bounds[1])
    return out


def _fine_b(omega: np.ndarray, b: np.ndarray, tail: str, tail_power: float | str,
            tail_extent: float, d_omega: float) -> tuple[np.ndarray, np.ndarray]:
    """B on the fine frequency grid of :func:`retardation_kernel`: (w (M,), B (M, P))."""
    from scipy.interpolate import PchipInterpolator

    omega = np.asarray(omega, dtype=np.float64)
    b2 = np.asarray(b, dtype=np.float64).reshape(omega.size, -1)
    if omega[0] > 0:
        omega = np.concatenate([[0.0], omega])
        b2 = np.concatenate([np.zeros((1, b2.shape[1])), b2])
    wn = omega[-1]
    n_fine = max(int(math.ceil(wn / d_omega)), 4 * omega.size)
    wf = np.linspace(0.0, wn, n_fine + 1)
    bf = PchipInterpolator(omega, b2, axis=0)(wf)
    if tail == "power":
        n_tail = 400
        wt = wn * np.geomspace(1.0, tail_extent, n_tail + 1)[1:]
        p = (tail_exponents(omega, b2) if tail_power == "auto"
             else np.full(b2.shape[1], float(tail_power)))
        bt = b2[-1][None, :] * (wn / wt[:, None]) ** p[None, :]
        wf = np.concatenate([wf, wt])
        bf = np.concatenate([bf, bt])
    elif tail != "none":
        raise ValueError(f"tail must be 'power' or 'none', got {tail!r}")
    return wf, bf


def retardation_kernel(
    omega: np.ndarray,
    damping: np.ndarray,
    t: np.ndarray | None = None,
    t_max: float = DEFAULT_T_MAX,
    dt: float = DEFAULT_DT,
    tail: str = "power",
    tail_power: float | str = "auto",
    tail_extent: float = 10.0,
    d_omega: float = 0.01,
) -> tuple[np.ndarray, np.ndarray]:
    """K(t) = (2/π) ∫₀^∞ B(ω) cos ωt dω from tabulated B (equation (2) of the module).

    Parameters
    ----------
    omega : (nω,) increasing, rad/s (> 0; B(0) = 0 is added).
    damping : (nω, ...) B(ω), e.g. (nω, 6, 6) kg/s…; any trailing shape.
    t : time grid, s; default :func:`time_grid` (t_max, dt).
    tail, tail_power, tail_extent : high-frequency model beyond the last ω (module docstring).
    d_omega : fine interpolation step, rad/s.

    Returns (t (nt,), K (nt, ...)) with K in N·s⁻¹·s⁻¹ units of B per second (kg/s²,
    kg·m/s², kg·m²/s²).
    """
    if t is None:
        t = time_grid(t_max, dt)
    t = np.asarray(t, dtype=np.float64)
    b = np.asarray(damping, dtype=np.float64)
    wf, bf = _fine_b(omega, b, tail, tail_power, tail_extent, d_omega)
    k = (2.0 / math.pi) * _pl_transform(wf, bf, t, "cos")
    return t, k.reshape((t.size,) + b.shape[1:])


def damping_from_kernel(t: np.ndarray, K: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """B(ω) = ∫₀^T K(t) cos ωt dt (equation (3)), K piecewise linear on ``t``.

    t : (nt,) s; K : (nt, ...); omega : (nω,) rad/s. Returns (nω, ...).
    """
    return _pl_transform(t, K, omega, "cos")


def added_mass_from_kernel(t: np.ndarray, K: np.ndarray, omega: np.ndarray,
                           a_inf: np.ndarray | float) -> np.ndarray:
    """A(ω) = A∞ − (1/ω) ∫₀^T K(t) sin ωt dt (Ogilvie's relation, equation (4)).

    t : (nt,) s; K : (nt, ...); omega : (nω,) rad/s, > 0; a_inf : broadcastable to K[0].
    Returns (nω, ...).
    """
    omega = np.asarray(omega, dtype=np.float64)
    s = _pl_transform(t, K, omega, "sin")
    shape = (omega.size,) + (1,) * (s.ndim - 1)
    return np.asarray(a_inf) - s / omega.reshape(shape)


def estimate_added_mass_inf(omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray,
                            t_max: float = 60.0, dt: float = DEFAULT_DT) -> np.ndarray:
    """A∞ estimated from A(ω), B(ω) by (4): the median over the upper half of the tabulated
    frequencies of A(ω) + (1/ω)∫K sin ωt dt. Used when a file has no ω = ∞ row.

    omega : (nω,); added_mass, damping : (nω, ...). Returns A∞, shape (...).
    """
    t, k = retardation_kernel(omega, damping, t_max=t_max, dt=dt)
    s = _pl_transform(t, k, omega, "sin")
    shape = (omega.size,) + (1,) * (s.ndim - 1)
    est = np.asarray(added_mass) + s / np.asarray(omega).reshape(shape)
    return np.median(est[omega.size // 2:], axis=0)


# -- state-space fit -----------------------------------------------------------------------
def _pencil_poles(y: np.ndarray, dt: float, order: int) -> np.ndarray:
    """Continuous-time poles λ (complex, (≤ order,)) of y_n = Σ r e^{λ n dt} (matrix pencil)."""
    n = y.size
    L = max(order + 1, n // 3)
    L = min(L, n - order - 1)
    Y = np.lib.stride_tricks.sliding_window_view(y, L + 1)  # (n − L, L + 1) Hankel
    _, _, vh = np.linalg.svd(Y, full_matrices=False)
    V = vh[:order].conj().T  # (L+1, order)
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    z = z[np.abs(z) > 1e-300]
    return np.log(z.astype(np.complex128)) / dt


def _stable_modes(lam: np.ndarray, t_span: float,
                  max_rate: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Real poles (m1,) and complex poles with Im > 0 (m2,) from a pencil's pole set, with
    Re λ forced ≤ −0.5/t_span (unstable or non-decaying poles reflected and bounded) and, with
    ``max_rate`` (rad/s), |λ| ≤ max_rate (faster poles scaled onto that circle, direction kept).
    """
    re_max = -0.5 / t_span
    tol = 1e-6
    real = []
    cplx = []
    for v in lam:
        r = min(-abs(v.real), re_max)
        is_real = abs(v.imag) <= tol * max(1.0, abs(v))
        w = complex(r, 0.0 if is_real else abs(v.imag))
        if max_rate is not None and abs(w) > max_rate:
            w *= max_rate / abs(w)
        if is_real:
            real.append(w.real)
        elif v.imag > 0:
            cplx.append(w)
    # A pole of the pencil with negative real z (Im = π/dt) has no partner: keep it once.
    return np.unique(np.round(np.array(real, dtype=float), 12)), np.array(cplx, complex)


def _modal_basis(t: np.ndarray, real: np.ndarray, cplx: np.ndarray) -> np.ndarray:
    """Columns e^{λt} (real poles), e^{σt}cos ω₀t and −e^{σt} sin ω₀t (pairs): (nt, n)."""
    cols = [np.exp(r * t) for r in real]
    for c in cplx:
        e = np.exp(c.real * t)
        cols.append(e * np.cos(c.imag * t))
        cols.append(-e * np.sin(c.imag * t))
    return np.stack(cols, axis=1) if cols else np.zeros((t.size, 0))


def _assemble(real: np.ndarray, cplx: np.ndarray, coef: np.ndarray):
    n = real.size + 2 * cplx.size
    A = np.zeros((n, n))
    B = np.zeros(n)
    C = np.asarray(coef, dtype=np.float64).copy()
    k = 0
    for r in real:
        A[k, k] = r
        B[k] = 1.0
        k += 1
    for c in cplx:
        A[k, k] = A[k + 1, k + 1] = c.real
        A[k, k + 1] = c.imag
        A[k + 1, k] = -c.imag
        B[k] = 1.0
        k += 2
    return A, B, C


def fit_state_space(t: np.ndarray, K: np.ndarray, order: int,
                    n_samples: int = 300,
                    zero_dc: bool = False,
                    max_rate: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Real stable (A (n, n), B (n,), C (n,)) with K(t) ≈ C e^{At} B, n ≈ ``order``.

    t : (nt,) uniform grid from 0, s; K : (nt,). The poles come from the matrix pencil of K
    resampled to about ``n_samples`` points; each complex pair becomes one 2×2 block, so n can
    exceed ``order`` by one when the pencil returns an odd number of complex poles. Residues C
    minimise ‖K − C e^{At} B‖₂ on the full grid, with ``zero_dc`` subject to
    ∫₀^∞ C e^{At} B dt = B_fit(0) = 0 (:func:`_zero_dc`). All eigenvalues of A have
    Re ≤ −0.5/t[-1] and, with ``max_rate`` (rad/s), |λ| ≤ max_rate: an explicit integrator of
    step h is stable on the memory states only for λh inside its stability region (RK4: the
    left half-disc of radius 2.61), so the time domain bounds the poles by its step
    (:data:`RK4_MEMORY_RADIUS`); the residues are then fitted to the bounded poles.
    """
    t = np.asarray(t, dtype=np.float64)
    K = np.asarray(K, dtype=np.float64)
    if order < 1:
        raise ValueError("order must be >= 1")
    step = max(1, (t.size - 1) // n_samples)
    ts, ks = t[::step], K[::step]
    dt = ts[1] - ts[0]
    lam = _pencil_poles(ks, dt, min(order, ks.size // 2 - 1))
    real, cplx = _stable_modes(lam, float(t[-1]), max_rate)
    phi = _modal_basis(t, real, cplx)
    coef, *_ = np.linalg.lstsq(phi, K, rcond=None)
    if zero_dc:
        coef = _zero_dc(phi, coef, _modal_integrals(real, cplx))
    return _assemble(real, cplx, coef)


def _modal_integrals(real: np.ndarray, cplx: np.ndarray) -> np.ndarray:
    """∫₀^∞ of each column of :func:`_modal_basis` (all poles stable), shape (n,)."""
    g = [-1.0 / r for r in real]
    for c in cplx:
        m = c.real ** 2 + c.imag ** 2
        g += [-c.real / m, -c.imag / m]
    return np.array(g, dtype=np.float64)


def _zero_dc(phi: np.ndarray, coef: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Residues minimising ‖Φc − K‖₂ subject to g·c = 0, from the unconstrained ``coef``.

    g·c = ∫₀^∞ K_fit dt = H(0) = B_fit(0): radiation damping vanishes as ω → 0 in deep water
    (no waves radiate at zero frequency; Newman 1977 §6.17), and a fit that leaves it non-zero
    at the slow end — where the memory window does not constrain the poles — can give a
    coupled 6-DOF model negative damping at the periods of the horizontal springs.
    Constrained least squares by the normal equations: c = c₀ − M⁻¹g (g·c₀)/(g·M⁻¹g), M = ΦᵀΦ.
    """
    if g.size == 0:
        return coef
    m = phi.T @ phi
    mg = np.linalg.lstsq(m, g, rcond=None)[0]
    den = float(g @ mg)
    if den <= 0.0:
        return coef
    return coef - mg * (float(g @ coef) / den)


def kernel_from_state_space(t: np.ndarray, A: np.ndarray, B: np.ndarray,
                            C: np.ndarray) -> np.ndarray:
    """C e^{At} B on ``t`` (nt,), via the eigen-decomposition of A. Returns (nt,)."""
    lam, V = np.linalg.eig(A)
    w = np.linalg.solve(V, B.astype(complex))
    g = (C.astype(complex) @ V) * w
    return np.real(np.exp(np.outer(t, lam)) @ g)


def frequency_response(A: np.ndarray, B: np.ndarray, C: np.ndarray,
                       omega: np.ndarray) -> np.ndarray:
    """H(ω) = C (iωI − A)^{-1} B = ∫₀^∞ C e^{At} B e^{−iωt} dt, shape (nω,) complex."""
    n = A.shape[0]
    out = np.empty(len(omega), dtype=np.complex128)
    for k, w in enumerate(omega):
        out[k] = C @ np.linalg.solve(1j * w * np.eye(n) - A, B.astype(complex))
    return out


def fit_errors(t: np.ndarray, K: np.ndarray, A: np.ndarray, B: np.ndarray, C: np.ndarray,
               omega: np.ndarray | None = None, b_tab: np.ndarray | None = None,
               a_tab: np.ndarray | None = None, a_inf: float = 0.0) -> dict:
    """Errors of a fit: ``l2_time`` = ‖K_fit − K‖₂/‖K‖₂ on t; with the tabulated B (and A)
    at ``omega``: ``b_max_rel`` = max|B_fit − B| / max|B| and ``a_max_rel`` =
    max|A_fit − A| / max|A| (A_fit = A∞ + Im H/ω); ``max_real_eig`` of A (< 0 stable)."""
    kf = kernel_from_state_space(t, A, B, C)
    nk = float(np.linalg.norm(K))
    rep = {
        "order": int(A.shape[0]),
        "l2_time": float(np.linalg.norm(kf - K) / nk) if nk > 0 else 0.0,
        "max_real_eig": float(np.max(np.linalg.eigvals(A).real)) if A.size else -np.inf,
    }
    if omega is not None and b_tab is not None:
        h = frequency_response(A, B, C, omega)
        nb = float(np.max(np.abs(b_tab)))
        rep["b_max_rel"] = float(np.max(np.abs(h.real - b_tab)) / nb) if nb > 0 else 0.0
        if a_tab is not None:
            af = a_inf + h.imag / np.asarray(omega)
            na = float(np.max(np.abs(a_tab)))
            rep["a_max_rel"] = float(np.max(np.abs(af - a_tab)) / na) if na > 0 else 0.0
    return rep


def fit_kernel_auto(t: np.ndarray, K: np.ndarray, max_order: int = 12, tol: float = 0.05,
                    min_order: int = 2, passive_omega: np.ndarray | None = None,
                    passive_tol: float = 0.005, max_rate: float | None = None):
    """Lowest order (min_order … max_order) whose ``l2_time`` error is ≤ ``tol``, else the
    best one tried. Returns (A, B, C, errors dict).

    With ``passive_omega`` (rad/s, for a diagonal kernel K_ii) the fit has zero static damping
    (``zero_dc`` of :func:`fit_state_space`) and an order is accepted only if
    its damping B_fit(ω) = Re H(ω) stays ≥ −``passive_tol`` · max|B_fit| on that grid
    (``b_fit_min_rel`` in the errors): a diagonal memory with negative damping at some
    frequency feeds energy into a mode there (Taghipour, Perez & Moan 2008 ask for passive
    radiation models). If no order meets both, the fit within ``tol`` with the least
    negative B wins (else the smallest ``l2_time``). ``max_rate``: see :func:`fit_state_space`.
    """
    best = None
    best_key = None
    for order in range(min_order, max_order + 1):
        A, B, C = fit_state_space(t, K, order, zero_dc=passive_omega is not None,
                                  max_rate=max_rate)
        err = fit_errors(t, K, A, B, C)
        violation = 0.0
        if passive_omega is not None:
            h = frequency_response(A, B, C, passive_omega).real
            scale = float(np.max(np.abs(h))) or 1.0
            err["b_fit_min_rel"] = float(np.min(h)) / scale
            violation = max(0.0, -err["b_fit_min_rel"] - passive_tol)
        within = err["l2_time"] <= tol
        if within and violation == 0.0:
            return A, B, C, err
        # within tolerance first, then the least negative damping, then the smallest error
        key = (not within, violation, err["l2_time"])
        if best is None or key < best_key:
            best, best_key = (A, B, C, err), key
    assert best is not None
    return best


# -- the model for the time domain ---------------------------------------------------------
@dataclass
class RadiationModel:
    """Radiation memory for the numba integrator (all arrays contiguous float64 / int64).

    For every significant ordered pair (i, j) (force DOF i, velocity DOF j) one block of
    states z with ż = A_blk z + B_blk ẋ_j and μ_ij = C_blk z, so that
    F_i^rad = −Σ_j A∞_ij ẍ_j − Σ_blocks μ_ij (equation (1)).

    Attributes
    ----------
    a_inf : (6, 6) A∞, SI.
    t : (nt,) kernel time grid, s. kernel : (nt, 6, 6) K_ij(t) (tabulated, for convolution).
    ss_a : (ns, ns) block-diagonal state matrix (dense, for generic use).
    ss_diag, ss_off : (ns,) compact form: ż_s = ss_diag[s] z_s + ss_off[s] z_{ss_partner[s]}
        + ss_b[s] ẋ_{ss_in[s]}; ``ss_partner`` (ns,) int64, −1 for a 1×1 block.
    ss_b, ss_c : (ns,) input and output vectors; μ_i = Σ_{s: ss_out[s]=i} ss_c[s] z_s.
    ss_in, ss_out : (ns,) int64 velocity DOF and force DOF of each state.
    pair_i, pair_j : (np,) int64 the ordered pairs; pair_start : (np + 1,) their first state.
    pair_convolution : (np,) bool, the pairs left to direct convolution with ``kernel``
        (fit error above tolerance); they have no states.
    method : "state-space" if every pair is fitted, "mixed" or "convolution" otherwise.
    report : per-pair fit errors and settings (:meth:`fit_report`).
    """

    a_inf: np.ndarray
    t: np.ndarray
    kernel: np.ndarray
    ss_a: np.ndarray
    ss_diag: np.ndarray
    ss_off: np.ndarray
    ss_partner: np.ndarray
    ss_b: np.ndarray
    ss_c: np.ndarray
    ss_in: np.ndarray
    ss_out: np.ndarray
    pair_i: np.ndarray
    pair_j: np.ndarray
    pair_start: np.ndarray
    pair_convolution: np.ndarray
    method: str
    report: dict = field(default_factory=dict)

    @property
    def n_states(self) -> int:
        return int(self.ss_b.size)

    def fit_report(self) -> dict:
        """Settings and, per pair "i,j" (DOF names), order and errors (l2_time, b_max_rel,
        a_max_rel, max_real_eig) and whether it is convolved instead."""
        return self.report


def significant_pairs(K: np.ndarray, rel_tol: float = 0.01) -> list[tuple[int, int]]:
    """Ordered pairs (i, j) with max_t|K_ij| ≥ rel_tol · √(max|K_ii| max|K_jj|) (diagonal pairs
    with any non-zero kernel). K : (nt, 6, 6)."""
    peak = np.max(np.abs(K), axis=0)
    d = np.diag(peak)
    pairs = []
    for i in range(6):
        for j in range(6):
            if i == j:
                if d[i] > 0:
                    pairs.append((i, j))
            elif d[i] > 0 and d[j] > 0 and peak[i, j] >= rel_tol * math.sqrt(d[i] * d[j]):
                pairs.append((i, j))
    return pairs


def build_radiation_model(
    db,
    t_max: float = DEFAULT_T_MAX,
    dt: float = DEFAULT_DT,
    max_order: int = 20,
    tol: float = 0.02,
    coupling_tol: float = 0.05,
    tail: str = "power",
    max_rate: float | None = None,
) -> RadiationModel:
    """Kernels and state-space fits for a :class:`~.database.HydroDatabase`.

    B is symmetrised, B ← (B + Bᵀ)/2 (zero speed: B_ij = B_ji, Newman 1977 §6.18), so K_ij =
    K_ji and one fit serves both ordered pairs. Pairs are those of :func:`significant_pairs`
    (``coupling_tol``). A pair whose best fit up to ``max_order`` has ``l2_time`` > ``tol``
    is left to convolution.

    Errors per pair (``fit_report()["pairs"]``): ``l2_time`` (fit vs K), ``b_max_rel`` (B of the
    fit vs the tabulated B, relative to max|B|), ``a_max_rel`` (A∞ + Im H/ω vs the Ogilvie A(ω)
    of the kernel itself: the fit's own error), ``a_max_rel_vs_table`` (vs Capytaine's A(ω):
    adds the data's departure from Kramers–Kronig consistency, i.e. the unknown B beyond the
    last frequency), ``max_real_eig``, ``order``. ``max_rate`` (rad/s) bounds every pole,
    |λ| ≤ max_rate (:func:`fit_state_space`); the time domain passes
    ``RK4_MEMORY_RADIUS / time_step``.
    """
    from .bem import DOFS

    b = 0.5 * (db.damping + np.transpose(db.damping, (0, 2, 1)))
    a = 0.5 * (db.added_mass + np.transpose(db.added_mass, (0, 2, 1)))
    t, K = retardation_kernel(db.omega, b, t_max=t_max, dt=dt, tail=tail)
    a_kernel = added_mass_from_kernel(t, K, db.omega, db.added_mass_inf)
    pairs = significant_pairs(K, coupling_tol)
    omega_scale = float(db.omega[-1])
    fits: dict[tuple[int, int], tuple] = {}
    report: dict = {"t_max_s": t_max, "dt_s": dt, "tol_l2_time": tol, "tail": tail,
                    "coupling_tol": coupling_tol, "max_rate_rad_s": max_rate, "pairs": {}}
    blocks = []
    conv = []
    for i, j in pairs:
        key = (min(i, j), max(i, j))
        if key not in fits:
            A, B, C, err = fit_kernel_auto(
                t, K[:, i, j], max_order=max_order, tol=tol,
                passive_omega=PASSIVITY_OMEGA * omega_scale if i == j else None,
                max_rate=max_rate)
            ainf = float(db.added_mass_inf[i, j])
            err.update(fit_errors(t, K[:, i, j], A, B, C, db.omega, b[:, i, j],
                                  a_kernel[:, i, j], ainf))
            h = frequency_response(A, B, C, db.omega)
            na = float(np.max(np.abs(a[:, i, j])))
            err["a_max_rel_vs_table"] = (
                float(np.max(np.abs(ainf + h.imag / db.omega - a[:, i, j])) / na)
                if na > 0 else 0.0)
            fits[key] = (A, B, C, err)
        A, B, C, err = fits[key]
        use_conv = err["l2_time"] > tol
        report["pairs"][f"{DOFS[i]},{DOFS[j]}"] = {**err, "convolution": bool(use_conv)}
        conv.append(use_conv)
        blocks.append(None if use_conv else (A, B, C))
    ns = sum(blk[0].shape[0] for blk in blocks if blk is not None)
    ss_a = np.zeros((ns, ns))
    ss_diag, ss_off = np.zeros(ns), np.zeros(ns)
    ss_partner = np.full(ns, -1, dtype=np.int64)
    ss_b, ss_c = np.zeros(ns), np.zeros(ns)
    ss_in, ss_out = np.zeros(ns, dtype=np.int64), np.zeros(ns, dtype=np.int64)
    pair_start = np.zeros(len(pairs) + 1, dtype=np.int64)
    k = 0
    for p, ((i, j), blk) in enumerate(zip(pairs, blocks, strict=True)):
        pair_start[p] = k
        if blk is not None:
            A, B, C = blk
            n = A.shape[0]
            ss_a[k:k + n, k:k + n] = A
            for s in range(n):
                ss_diag[k + s] = A[s, s]
                if s + 1 < n and A[s, s + 1] != 0.0:
                    ss_partner[k + s], ss_off[k + s] = k + s + 1, A[s, s + 1]
                if s > 0 and A[s, s - 1] != 0.0:
                    ss_partner[k + s], ss_off[k + s] = k + s - 1, A[s, s - 1]
            ss_b[k:k + n], ss_c[k:k + n] = B, C
            ss_in[k:k + n], ss_out[k:k + n] = j, i
            k += n
    pair_start[-1] = k
    conv_arr = np.array(conv, dtype=bool)
    method = ("state-space" if not conv_arr.any()
              else "convolution" if conv_arr.all() else "mixed")
    report["method"] = method
    report["n_states"] = int(ns)
    return RadiationModel(
        a_inf=np.ascontiguousarray(db.added_mass_inf, dtype=np.float64),
        t=t, kernel=np.ascontiguousarray(K), ss_a=ss_a, ss_diag=ss_diag, ss_off=ss_off,
        ss_partner=ss_partner, ss_b=ss_b, ss_c=ss_c, ss_in=ss_in, ss_out=ss_out,
        pair_i=np.array([p[0] for p in pairs], dtype=np.int64),
        pair_j=np.array([p[1] for p in pairs], dtype=np.int64),
        pair_start=pair_start, pair_convolution=conv_arr, method=method, report=report,
    )


@nb.njit(cache=True, error_model="numpy")
def radiation_states_rhs(
    z: np.ndarray,
    xdot: np.ndarray,
    ss_diag: np.ndarray,
    ss_off: np.ndarray,
    ss_partner: np.ndarray,
    ss_b: np.ndarray,
    ss_c: np.ndarray,
    ss_in: np.ndarray,
    ss_out: np.ndarray,
    dz: np.ndarray,
    mu: np.ndarray,
) -> None:
    """State derivative and memory force of a :class:`RadiationModel` (no allocation).

    z, dz : (ns,) states and their derivatives; xdot : (6,) body velocities (m/s, rad/s,
    Capytaine DOF order at G); mu : (6,) receives μ_i = Σ_j ∫K_ij(τ) ẋ_j(t − τ) dτ, so that the
    radiation memory force is −mu.
    """
    for i in range(6):
        mu[i] = 0.0
    for s in range(z.shape[0]):
        d = ss_diag[s] * z[s] + ss_b[s] * xdot[ss_in[s]]
        p = ss_partner[s]
        if p >= 0:
            d += ss_off[s] * z[p]
        dz[s] = d
        mu[ss_out[s]] += ss_c[s] * z[s]
