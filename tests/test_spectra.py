"""Wave spectra and their discretisation, checked against references (docs/references.md, Waves).

Independent checks integrate S(ω) with ``scipy.integrate.quad`` here, not with the package's
own closed-form-plus-Gauss–Legendre integrals.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from shipstab_cli.waves.discretise import (
    component_moment,
    equal_energy_frequencies,
    equal_spacing,
    randomised_bins,
    repeat_period,
    repeat_period_warning,
)
from shipstab_cli.waves.spectra import (
    bretschneider,
    ittc,
    jonswap,
    jonswap_normalisation,
    moments,
    pierson_moskowitz,
    spectral_moment,
    spectrum,
    t_m01,
    t_m02,
    t_m10,
)

HS, TP = 4.0, 8.0
WP = 2.0 * math.pi / TP


def quad_moment(s, n: float, lo: float = 0.0, hi: float = math.inf, wp: float = WP) -> float:
    """∫_lo^hi ωⁿ S(ω) dω by adaptive quadrature, the peak region split out."""
    breaks = sorted(
        {lo, hi, *(b for b in (0.5 * wp, 0.9 * wp, wp, 1.1 * wp, 2 * wp) if lo < b < hi)}
    )
    total = 0.0
    for a, b in zip(breaks[:-1], breaks[1:], strict=True):
        value, _ = quad(lambda w: w**n * float(s(w)), a, b, limit=500, epsabs=0.0, epsrel=1e-12)
        total += value
    return total


# ---------------------------------------------------------------------------------------------
# normalisation and point values
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 7.0])
def test_jonswap_m0_is_hs2_over_16(gamma: float) -> None:
    m0 = quad_moment(lambda w: jonswap(w, HS, TP, gamma), 0)
    assert m0 == pytest.approx(HS**2 / 16.0, rel=1e-6)
    # the package's own moment agrees with the independent quadrature much more tightly
    assert moments("jonswap", HS, TP, gamma, orders=(0,))[0] == pytest.approx(m0, rel=1e-10)


def test_goda_factor_overstates_m0_at_gamma_3p3() -> None:
    """References: the Goda factor 1 − 0.287 ln γ overstates m0 by +0.24 % at γ = 3.3."""
    excess = (1.0 - 0.287 * math.log(3.3)) / jonswap_normalisation(3.3) - 1.0
    assert excess == pytest.approx(0.0024, abs=0.00005)


@pytest.mark.parametrize(
    ("f_hz", "s_f"),
    [
        (0.08, 0.141958),
        (0.10, 3.86141),
        (0.125, 24.7999),
        (0.15, 6.38256),
        (0.20, 2.06714),
        (0.30, 0.317239),
    ],
)
def test_jonswap_reference_values_per_hz(f_hz: float, s_f: float) -> None:
    """Hs 4 m, Tp 8 s, γ 3.3, exact normalisation: S(f) = 2π S(ω) in m²/Hz."""
    value = 2.0 * math.pi * float(jonswap(2.0 * math.pi * f_hz, HS, TP, 3.3))
    assert value == pytest.approx(s_f, rel=1e-4)


def test_gamma_one_is_pierson_moskowitz_pointwise() -> None:
    w = np.linspace(0.0, 6.0, 2001)
    np.testing.assert_allclose(jonswap(w, HS, TP, 1.0), pierson_moskowitz(w, HS, TP), rtol=1e-14)
    np.testing.assert_array_equal(bretschneider(w, HS, TP), pierson_moskowitz(w, HS, TP))
    assert ittc is pierson_moskowitz


def test_pierson_moskowitz_closed_form_and_m0() -> None:
    w = 0.9
    expected = 5.0 / 16.0 * HS**2 * WP**4 * w**-5 * math.exp(-1.25 * (WP / w) ** 4)
    assert float(pierson_moskowitz(w, HS, TP)) == pytest.approx(expected, rel=1e-14)
    m0 = quad_moment(lambda x: pierson_moskowitz(x, HS, TP), 0)
    assert m0 == pytest.approx(HS**2 / 16.0, rel=1e-9)


def test_spectrum_dispatch_and_names() -> None:
    w = np.array([0.5, 0.785, 1.2])
    np.testing.assert_array_equal(spectrum("jonswap", w, HS, TP, 2.0), jonswap(w, HS, TP, 2.0))
    pm = pierson_moskowitz(w, HS, TP)
    np.testing.assert_array_equal(spectrum("pierson-moskowitz", w, HS, TP), pm)
    np.testing.assert_array_equal(spectrum("bretschneider", w, HS, TP, gamma=5.0), pm)
    for bad in ("regular", "JONSWAP", "pm"):
        with pytest.raises(ValueError, match="unknown spectrum"):
            spectrum(bad, w, HS, TP)


def test_spectrum_is_zero_at_and_below_zero_frequency() -> None:
    s = jonswap(np.array([-1.0, 0.0, 1e-3]), HS, TP)
    assert np.all(s == 0.0)
    assert np.all(np.isfinite(s))


def test_bad_inputs_raise() -> None:
    with pytest.raises(ValueError):
        jonswap(1.0, HS, 0.0)
    with pytest.raises(ValueError):
        jonswap(1.0, -1.0, TP)
    with pytest.raises(ValueError):
        jonswap(1.0, HS, TP, gamma=0.0)
    with pytest.raises(ValueError, match="diverges"):
        moments("jonswap", HS, TP, orders=(4,))


# ---------------------------------------------------------------------------------------------
# moments and periods
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
@pytest.mark.parametrize(("lo", "hi"), [(0.0, math.inf), (0.3, 2.5), (0.8, 0.8300)])
def test_moments_agree_with_independent_quadrature(gamma: float, lo: float, hi: float) -> None:
    got = moments("jonswap", HS, TP, gamma, orders=(-1, 0, 1, 2), omega_min=lo, omega_max=hi)
    for n in (-1, 0, 1, 2):
        ref = quad_moment(lambda w, g=gamma: jonswap(w, HS, TP, g), n, lo, hi)
        assert got[n] == pytest.approx(ref, rel=1e-9), n


def test_pierson_moskowitz_periods_closed_form() -> None:
    """PM: m_n ∝ B^((n−4)/4) Γ((4−n)/4) ωpⁿ (B = 5/4), so Tp/Tz = (5π/4)^¼ = 1.407716."""
    m = moments("pierson-moskowitz", HS, TP, orders=(-1, 0, 1, 2))
    b = 1.25
    assert TP / t_m02(m[0], m[2]) == pytest.approx((b * math.pi) ** 0.25, rel=1e-12)
    t1 = 2.0 * math.pi / WP / b**0.25 / math.gamma(0.75)
    assert t_m01(m[0], m[1]) == pytest.approx(t1, rel=1e-12)
    t_1 = 2.0 * math.pi / WP * math.gamma(1.25) / b**0.25
    assert t_m10(m[-1], m[0]) == pytest.approx(t_1, rel=1e-12)


def test_jonswap_tp_over_tz_reference() -> None:
    """references.md: JONSWAP γ 3.3 (σ 0.07/0.09), Tp/Tz = 1.2863 by exact integration of
    m0/m2 over 0 < ω < ∞ (it once quoted 1.2854, a truncated-range value)."""
    m = moments("jonswap", HS, TP, 3.3, orders=(0, 2))
    assert TP / t_m02(m[0], m[2]) == pytest.approx(1.2863, abs=0.00005)


def test_jonswap_tp_over_tz_exact_value() -> None:
    """The exact continuous value, from the independent quadrature (not the package's)."""
    s = lambda w: jonswap(w, HS, TP, 3.3)  # noqa: E731
    ratio = TP / (2.0 * math.pi * math.sqrt(quad_moment(s, 0) / quad_moment(s, 2)))
    m = moments("jonswap", HS, TP, 3.3, orders=(0, 2))
    assert TP / t_m02(m[0], m[2]) == pytest.approx(ratio, rel=1e-10)
    assert ratio == pytest.approx(1.28634, abs=5e-6)


# Papanikolaou 1997 (seed 000), Table 2: Hs 4 m, Tp 8 s, continuous T₋₁ = 7.29048 s,
# T₁ = 6.86722 s; approach B (20 equal-energy components) T₋₁ = 7.28516 s, T₁ = 6.86722 s.
PAPANIKOLAOU_T_1, PAPANIKOLAOU_T1, PAPANIKOLAOU_B_T_1 = 7.29048, 6.86722, 7.28516
# The JONSWAP γ 3.3 frequency range that gives both continuous values, solved from them
# (2 equations, 2 unknowns; rad/s). The paper's discretisation range; its numbers are lost.
PAPANIKOLAOU_RANGE = (0.4948537, 2.2051258)


@pytest.mark.parametrize(
    ("name", "gamma"), [("pierson-moskowitz", 1.0), ("jonswap", 3.3), ("jonswap", 1.0)]
)
def test_papanikolaou_not_the_untruncated_spectra(name: str, gamma: float) -> None:
    """Neither PM/ITTC nor JONSWAP γ 3.3 over 0 … ∞ gives Papanikolaou's continuous periods.

    PM: T₋₁ 6.8578, T₁ 6.1742 s; JONSWAP γ 3.3: T₋₁ 7.2264, T₁ 6.6746 s (T₋₁/T₁ 1.0827 vs
    1.0616). No frequency range makes PM fit both; see the next two tests for JONSWAP.
    """
    m = moments(name, HS, TP, gamma)
    assert abs(t_m10(m[-1], m[0]) - PAPANIKOLAOU_T_1) > 0.05
    assert abs(t_m01(m[0], m[1]) - PAPANIKOLAOU_T1) > 0.15


def test_papanikolaou_continuous_periods_jonswap_over_range() -> None:
    """JONSWAP γ 3.3 over [0.49485, 2.20513] rad/s: T₋₁ 7.29048, T₁ 6.86722 s (a fit)."""
    lo, hi = PAPANIKOLAOU_RANGE
    m = moments("jonswap", HS, TP, 3.3, omega_min=lo, omega_max=hi)
    assert t_m10(m[-1], m[0]) == pytest.approx(PAPANIKOLAOU_T_1, abs=1e-4)
    assert t_m01(m[0], m[1]) == pytest.approx(PAPANIKOLAOU_T1, abs=1e-4)


def test_papanikolaou_approach_b_discrete_periods() -> None:
    """The independent check: 20 equal-energy components at the bins' energy centroids over
    that range (approach B, no tails) give the paper's *discrete* T₋₁ = 7.28516 s (measured
    7.28514 s) and the unchanged T₁ = 6.86722 s (exact for centroids)."""
    lo, hi = PAPANIKOLAOU_RANGE
    w, a = equal_energy_frequencies(
        "jonswap", HS, TP, 3.3, 20, omega_min=lo, omega_max=hi, include_tails=False
    )
    m_1, m0, m1 = (component_moment(w, a, n) for n in (-1, 0, 1))
    assert t_m10(m_1, m0) == pytest.approx(PAPANIKOLAOU_B_T_1, abs=1e-4)
    assert t_m01(m0, m1) == pytest.approx(PAPANIKOLAOU_T1, abs=1e-4)


def test_sampled_spectral_moment_converges() -> None:
    w = np.linspace(0.05, 40.0, 400_001)
    s = jonswap(w, HS, TP, 3.3)
    assert spectral_moment(w, s, 0) == pytest.approx(HS**2 / 16.0, rel=2e-4)
    m1 = moments("jonswap", HS, TP, 3.3, orders=(1,), omega_max=40.0)[1]
    assert spectral_moment(w, s, 1) == pytest.approx(m1, rel=1e-7)


# ---------------------------------------------------------------------------------------------
# discretisation
# ---------------------------------------------------------------------------------------------

M0 = HS**2 / 16.0


@pytest.mark.parametrize(("lo", "hi"), [(None, None), (0.4, 2.5)])
def test_equal_energy_carries_m0(lo: float | None, hi: float | None) -> None:
    w, a = equal_energy_frequencies("jonswap", HS, TP, 3.3, 120, omega_min=lo, omega_max=hi)
    assert w.shape == a.shape == (120,)
    assert w.dtype == a.dtype == np.float64 and w.flags.c_contiguous
    assert np.all(np.diff(w) > 0.0)
    energy = float(np.sum(a**2 / 2.0))
    assert energy == pytest.approx(M0, rel=1e-3)  # the acceptance bound
    assert energy == pytest.approx(M0, rel=1e-12)  # what it actually does


def test_equal_energy_bins_are_equal_and_centroids_keep_m1() -> None:
    w, a = equal_energy_frequencies("jonswap", HS, TP, 3.3, 120)
    np.testing.assert_allclose(a**2 / 2.0, M0 / 120, rtol=1e-12)
    m1 = moments("jonswap", HS, TP, 3.3, orders=(1,))[1]
    assert component_moment(w, a, 1) == pytest.approx(m1, rel=1e-12)
    # the energy centroid of the bin with the peak lies near ωp
    assert np.min(np.abs(w - WP)) < 0.01


def test_randomised_bins_carry_m0_and_stay_in_their_bins() -> None:
    lo, hi = 0.3, 3.0
    w, a = randomised_bins(
        "jonswap", HS, TP, 3.3, 120, np.random.default_rng(7), omega_min=lo, omega_max=hi
    )
    assert float(np.sum(a**2 / 2.0)) == pytest.approx(M0, rel=1e-3)
    assert float(np.sum(a**2 / 2.0)) == pytest.approx(M0, rel=1e-12)
    edges = np.linspace(lo, hi, 121)
    assert np.all((w >= edges[:-1]) & (w < edges[1:]))
    w2, a2 = randomised_bins(
        "jonswap", HS, TP, 3.3, 120, np.random.default_rng(7), omega_min=lo, omega_max=hi
    )
    np.testing.assert_array_equal(w, w2)
    np.testing.assert_array_equal(a, a2)
    w3, _ = randomised_bins(
        "jonswap", HS, TP, 3.3, 120, np.random.default_rng(8), omega_min=lo, omega_max=hi
    )
    assert not np.array_equal(w, w3)
    assert math.isinf(repeat_period(w))
    with pytest.raises(TypeError):
        randomised_bins("jonswap", HS, TP, 3.3, 120, 7)  # type: ignore[arg-type]


def test_equal_spacing_carries_m0_and_repeats() -> None:
    w, a = equal_spacing("pierson-moskowitz", HS, TP, 1.0, 120)
    assert float(np.sum(a**2 / 2.0)) == pytest.approx(M0, rel=1e-12)
    dw = (5.0 - 0.5) * WP / 120
    np.testing.assert_allclose(np.diff(w), dw, rtol=1e-9)
    assert repeat_period(w) == pytest.approx(2.0 * math.pi / dw, rel=1e-9)
    message = repeat_period_warning(w, 1800.0)
    assert message is not None and "repeats" in message


def test_repeat_period_threshold_for_a_30_minute_record() -> None:
    """References: a 30-min record needs Δω < 0.0035 rad/s with equal spacing."""
    fine = 0.3 + 0.0034 * np.arange(500)
    coarse = 0.3 + 0.0036 * np.arange(500)
    assert repeat_period(fine) > 1800.0
    assert repeat_period_warning(fine, 1800.0) is None
    assert repeat_period(coarse) < 1800.0
    assert repeat_period_warning(coarse, 1800.0) is not None
    w, _ = equal_energy_frequencies("jonswap", HS, TP, 3.3, 120)
    assert math.isinf(repeat_period(w))
    assert repeat_period(np.array([0.5])) == pytest.approx(2.0 * math.pi / 0.5)
