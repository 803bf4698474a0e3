"""Finite-span corrections (wavefoil_routes.foil.finite_span)."""

from __future__ import annotations

import numpy as np
import pytest

from wavefoil_routes.errors import UserInputError
from wavefoil_routes.foil.finite_span import (
    aspect_ratio,
    finite_span_correction,
    helmbold_lift_slope,
    induced_angle,
    induced_drag,
    prandtl_lift_slope,
)


def test_prandtl_closed_form():
    """Lifting line with a0 = 2 pi: dCL/da = 2 pi A / (A + 2) (Anderson, Fundamentals of
    Aerodynamics, eq. 5.69 with e = 1)."""
    a = np.array([1.0, 3.27, 6.54, 20.0])
    assert np.allclose(prandtl_lift_slope(a), 2 * np.pi * a / (a + 2), rtol=1e-12)


def test_helmbold_closed_form_and_limits():
    """Helmbold with a0 = 2 pi is 2 pi A / (2 + sqrt(A^2 + 4)) (Faltinsen 2005, ch. 6); it tends
    to the slender-wing slope pi A / 2 (Jones 1946) at small A, to the lifting line at large A."""
    a = np.array([0.5, 3.27, 6.54, 20.0])
    assert np.allclose(helmbold_lift_slope(a), 2 * np.pi * a / (2 + np.sqrt(a * a + 4)), rtol=1e-12)
    assert helmbold_lift_slope(1e-3) == pytest.approx(np.pi * 1e-3 / 2, rel=1e-3)
    big = 1e4
    assert helmbold_lift_slope(big) == pytest.approx(prandtl_lift_slope(big), rel=1e-6)
    # Helmbold always lies below the lifting line
    assert np.all(helmbold_lift_slope(a) < prandtl_lift_slope(a))


def test_case_foil_numbers():
    """Case foil of the route study, Table 2 (b 8.5 m, chords 3.2/2.0 m, S 22.1 m^2): A = 3.27
    free root and 6.54 with the hull as mirror; Helmbold slopes 3.53 and 4.66 /rad for
    a0 = 6.303 (hand calculation in ../shared/reference/foil/LB_MODEL.md section 12)."""
    assert aspect_ratio(8.5, 3.2, 2.0, root_on_wall=False) == pytest.approx(3.269, abs=1e-3)
    assert aspect_ratio(8.5, 3.2, 2.0) == pytest.approx(6.538, abs=1e-3)
    assert helmbold_lift_slope(3.269, 6.303) == pytest.approx(3.53, abs=0.01)
    assert helmbold_lift_slope(6.538, 6.303) == pytest.approx(4.66, abs=0.01)


def test_correction_is_lifting_line_in_attached_flow():
    """Thin-aerofoil section (cn = a0 a, cc = a0 a^2, no drag; Katz & Plotkin 2001, sec. 5.3) with
    elliptic downwash: the 3-D chordwise force is CL (alpha - alpha_i), alpha_i = CL / (pi A),
    i.e. the lift vector tilts back by the induced angle (lifting-line theory)."""
    a0 = 2 * np.pi
    ar = 5.0
    alpha = np.deg2rad(np.linspace(-2, 2, 9))
    cn2, cc2 = a0 * alpha, a0 * alpha**2
    cn3, cc3, cl3, cd3 = finite_span_correction(cn2, cc2, alpha, ar, a0)
    k = helmbold_lift_slope(ar, a0) / a0
    assert np.allclose(cl3, k * a0 * alpha, rtol=2e-3, atol=1e-6)
    # induced angle of the elliptic wing: alpha_i = CL / (pi A)
    assert np.allclose(cd3, cl3 * induced_angle(cl3, ar), rtol=5e-3, atol=1e-7)
    alpha_eff_ll = alpha - cl3 / (np.pi * ar)
    assert np.allclose(cc3, cl3 * alpha_eff_ll, rtol=5e-3, atol=1e-7)


def test_symmetry_and_infinite_span():
    """alpha -> -alpha: cn odd, cc even (symmetric section); A = inf returns the 2-D values."""
    alpha = np.deg2rad(np.array([5.0, 20.0, 35.0, 100.0, 170.0]))
    cn = np.array([0.5, 1.2, 1.1, 1.8, -0.2])
    cc = np.array([0.05, 0.2, -0.05, -0.1, 0.03])
    p = finite_span_correction(cn, cc, alpha, 4.0)
    m = finite_span_correction(-cn, cc, -alpha, 4.0)
    assert np.allclose(m[0], -p[0]) and np.allclose(m[1], p[1])
    same = finite_span_correction(cn, cc, alpha, np.inf)
    assert np.allclose(same[0], cn) and np.allclose(same[1], cc)


def test_bad_input():
    """Non-positive aspect ratio or span efficiency are user errors."""
    with pytest.raises(UserInputError, match="aspect_ratio"):
        prandtl_lift_slope(0.0)
    with pytest.raises(UserInputError, match="span_efficiency"):
        induced_drag(0.5, 4.0, span_efficiency=1.5)
