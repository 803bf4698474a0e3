"""Pierson-Moskowitz spectrum, period conversions and spreading.

Independent references: numerical quadrature of the spectrum (scipy.integrate.quad), the
definition Hs = 4 sqrt(m0), the Tz-form of PM quoted in ../shared/reference/hydro/
ADDED_RESISTANCE.md section 5, and the textbook ratios Tz/Tp = 0.710, Tm01/Tp = 0.772
(e.g. DNV-RP-C205 (2019) section 3.5.5.4 for gamma = 1, which is PM).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from wavefoil_routes.errors import UserInputError
from wavefoil_routes.seastate.spectrum import (
    period_from_tp,
    pierson_moskowitz,
    spectral_moment,
    spreading_function,
    spreading_quadrature,
    tp_from_period,
)


def _moment(n: int, hs: float, tp: float) -> float:
    f = lambda w: w**n * float(pierson_moskowitz(w, hs, tp))  # noqa: E731
    wp = 2 * np.pi / tp
    return sum(quad(f, a, b, limit=200)[0] for a, b in [(0, wp), (wp, 10 * wp), (10 * wp, np.inf)])


@pytest.mark.parametrize("hs,tp", [(1.0, 5.0), (3.5, 9.1), (8.0, 18.0)])
def test_m0_is_hs_squared_over_16(hs, tp):
    """Hs = 4 sqrt(m0) by definition of the significant wave height."""
    assert _moment(0, hs, tp) == pytest.approx(hs**2 / 16, rel=1e-6)


@pytest.mark.parametrize("n", [-1, 0, 1, 2])
def test_closed_form_moments_match_quadrature(n):
    """The Gamma-function moments equal numerical integration of S(omega)."""
    assert float(spectral_moment(n, 2.5, 9.1)) == pytest.approx(_moment(n, 2.5, 9.1), rel=1e-6)


def test_period_ratios_against_quadrature_and_textbook():
    """Tz, Tm01 and Tm-10 from quadrature; the PM ratios 0.710 and 0.772 (DNV-RP-C205)."""
    tp = 9.1
    m = {n: _moment(n, 1.0, tp) for n in (-1, 0, 1, 2)}
    tz = 2 * np.pi * np.sqrt(m[0] / m[2])
    tm01 = 2 * np.pi * m[0] / m[1]
    tm_10 = 2 * np.pi * m[-1] / m[0]
    assert float(period_from_tp(tp, "tz")) == pytest.approx(tz, rel=1e-6)
    assert float(period_from_tp(tp, "tm01")) == pytest.approx(tm01, rel=1e-6)
    assert float(period_from_tp(tp, "tm-10")) == pytest.approx(tm_10, rel=1e-6)
    assert tz / tp == pytest.approx(0.710, abs=1e-3)
    assert tm01 / tp == pytest.approx(0.772, abs=1e-3)
    for kind, t in [("tz", tz), ("tm02", tz), ("tm01", tm01), ("tm_10", tm_10), ("tp", tp)]:
        assert float(tp_from_period(t, kind)) == pytest.approx(tp, rel=1e-6)


def test_tz_form_of_pm_is_the_same_spectrum():
    """S = 4 pi^3 Hs^2 / Tz^4 w^-5 exp(-16 pi^3 / (Tz^4 w^4)) (ADDED_RESISTANCE.md section 5)."""
    hs, tp = 3.0, 10.0
    tz = float(period_from_tp(tp, "tz"))
    w = np.linspace(0.2, 3.0, 50)
    ref = 4 * np.pi**3 * hs**2 / tz**4 * w**-5 * np.exp(-16 * np.pi**3 / (tz**4 * w**4))
    np.testing.assert_allclose(pierson_moskowitz(w, hs, tp), ref, rtol=1e-10)


def test_peak_is_at_tp_and_zero_at_zero_frequency():
    """dS/domega = 0 at omega_p = 2 pi / Tp; S(0) = 0."""
    w = np.linspace(0.3, 1.2, 90001)
    s = pierson_moskowitz(w, 2.0, 9.1)
    assert w[np.argmax(s)] == pytest.approx(2 * np.pi / 9.1, abs=2e-5)
    assert float(pierson_moskowitz(0.0, 2.0, 9.1)) == 0.0


@pytest.mark.parametrize("s", [0.75, 1.0, 4.0])
def test_spreading_integrates_to_one(s):
    """The cos^2s normalisation makes D a probability density; s = 1 gives (2/pi) cos^2."""
    total = quad(lambda d: float(spreading_function(d, s)), -np.pi, np.pi, points=[-1.5708, 1.5708])
    assert total[0] == pytest.approx(1.0, rel=1e-6)
    assert float(spreading_function(0.3, 1.0)) == pytest.approx(2 / np.pi * np.cos(0.3) ** 2)
    offs, w = spreading_quadrature(s, 15)
    assert w.sum() == pytest.approx(1.0) and np.allclose(offs, -offs[::-1])


def test_long_crested_quadrature_is_one_direction():
    offs, w = spreading_quadrature(None)
    assert offs.tolist() == [0.0] and w.tolist() == [1.0]


def test_bad_input_is_a_clear_error():
    with pytest.raises(UserInputError, match="tp_s"):
        pierson_moskowitz(1.0, 1.0, -3.0)
    with pytest.raises(UserInputError, match="period kind"):
        tp_from_period(5.0, "t13")
    with pytest.raises(UserInputError, match="diverges"):
        spectral_moment(4, 1.0, 8.0)
