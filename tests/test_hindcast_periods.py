"""Pierson-Moskowitz period ratios against numerical integration of the spectrum.

Reference: the PM spectrum S(w) = A w^-5 exp(-5/4 (w_p / w)^4) (Pierson & Moskowitz 1964, in
the form of e.g. DNV-RP-C205 3.5.5 with gamma = 1); moments integrated here with scipy's
adaptive quadrature, independently of the closed form in the module.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from wavefoil_routes.hindcast.periods import (
    TM01_OVER_TP,
    TM02_OVER_TP,
    TM10_OVER_TP,
    tp_from_mean_period,
)


def _moment(n: float, tp: float) -> float:
    wp = 2 * np.pi / tp

    def s(w):
        return w**n * w**-5 * np.exp(-1.25 * (wp / w) ** 4)

    val, _ = quad(s, 0.05 * wp, np.inf, limit=400, epsabs=0, epsrel=1e-12)
    return val


@pytest.mark.parametrize("tp", [6.0, 11.0])
def test_ratios_match_integrated_moments(tp):
    """Tm01 = 2pi m0/m1, Tm02 = 2pi sqrt(m0/m2), Tm-10 = 2pi m-1/m0 of the integrated PM
    spectrum equal the closed-form ratios x Tp to 1e-6."""
    m = {n: _moment(n, tp) for n in (-1, 0, 1, 2)}
    assert 2 * np.pi * m[0] / m[1] == pytest.approx(TM01_OVER_TP * tp, rel=1e-6)
    assert 2 * np.pi * np.sqrt(m[0] / m[2]) == pytest.approx(TM02_OVER_TP * tp, rel=1e-6)
    assert 2 * np.pi * m[-1] / m[0] == pytest.approx(TM10_OVER_TP * tp, rel=1e-6)


def test_published_values_and_inverse():
    """Tm01/Tp = 0.7718 (as quoted in the issue) and Tz/Tp = 0.710 (DNV-RP-C205: Tz/Tp = 0.7104
    for gamma = 1); tp_from_mean_period inverts the ratio and rejects unknown kinds."""
    assert TM01_OVER_TP == pytest.approx(0.7718, abs=5e-5)
    assert TM02_OVER_TP == pytest.approx(0.7104, abs=5e-5)
    assert tp_from_mean_period(np.array([7.718]), "tm01")[0] == pytest.approx(10.0, rel=1e-4)
    with pytest.raises(ValueError):
        tp_from_mean_period(5.0, "tm03")
