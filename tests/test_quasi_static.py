"""Model 1, quasi-static foil forces (wavefoil_routes.foil.quasi_static)."""

from __future__ import annotations

import numpy as np
import pytest

from wavefoil_routes.errors import UserInputError
from wavefoil_routes.foil.airfoil import load_section
from wavefoil_routes.foil.finite_span import helmbold_lift_slope
from wavefoil_routes.foil.forces import ForceStats
from wavefoil_routes.foil.quasi_static import quasi_static, quasi_static_stats

SEC = load_section("naca0015")


def test_two_d_is_the_static_table():
    """With A = inf the model returns the static Sheldahl & Klimas coefficients: at 30 deg
    cn = 0.855 cos 30 + 0.57 sin 30 and cc = 0.855 sin 30 - 0.57 cos 30 (SAND80-2114 table)."""
    out = quasi_static(np.deg2rad(30.0))
    a = np.deg2rad(30.0)
    assert out.cn == pytest.approx(0.855 * np.cos(a) + 0.57 * np.sin(a), abs=1e-12)
    assert out.cc == pytest.approx(0.855 * np.sin(a) - 0.57 * np.cos(a), abs=1e-12)
    assert out.cl == pytest.approx(0.855) and out.cd == pytest.approx(0.57)


def test_finite_span_attached_lift():
    """Attached flow (4 deg): 3-D lift = Helmbold slope x alpha (cl = 0.11/deg in the table),
    drag = cd + CL^2 / (pi A) (elliptic induced drag; Faltinsen 2005 ch. 6)."""
    a, ar = np.deg2rad(4.0), 6.54
    out = quasi_static(a, 6.0, SEC, ar)
    cl3 = helmbold_lift_slope(ar, SEC.lift_slope) * a
    assert out.cl == pytest.approx(cl3, rel=1e-9)
    assert out.cd == pytest.approx(0.0074 + cl3**2 / (np.pi * ar), rel=1e-9)


def test_submerged_mask_and_shapes():
    """Dry sections give zero; a [n_steps, n_batch] input keeps its shape; per-section aspect
    ratios broadcast along the batch."""
    a = np.deg2rad(np.array([[5.0, 10.0, 15.0], [20.0, 25.0, 30.0]]))
    wet = np.array([[True, False, True], [True, True, False]])
    ar = np.array([3.27, 6.54, np.inf])
    out = quasi_static(a, 5.0, SEC, ar, wet)
    assert out.cn.shape == (2, 3)
    assert np.all(out.cc[~wet] == 0)
    np.testing.assert_allclose(out.cn[:, 2][wet[:, 2]], SEC.normal_chordwise(a[:, 2])[0][wet[:, 2]])
    assert out.cl[0, 0] < SEC.lift_drag(a[0, 0])[0]


def test_stats_chunked_equal_whole():
    """Streaming statistics over chunks equal the time mean of U^2 c cc of the whole record."""
    rng = np.random.default_rng(0)
    a = rng.uniform(-0.6, 0.6, (500, 4))
    u = rng.uniform(3, 8, (500, 4))
    c = np.array([2.0, 2.4, 2.8, 3.2])
    full = quasi_static(a, u, SEC, 6.54)
    st = ForceStats(4)
    for lo, hi in ((0, 100), (100, 500)):
        quasi_static_stats(a[lo:hi], u[lo:hi], 0.05, c, SEC, 6.54, stats=st)
    np.testing.assert_allclose(st.mean_u2c_cc, (u**2 * c * full.cc).mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(st.std_u2c_cn, (u**2 * c * full.cn).std(axis=0), rtol=1e-8)


def test_bad_input():
    """Negative speed, NaN angle and a zero time step are user errors."""
    with pytest.raises(UserInputError, match="speed_m_s"):
        quasi_static(0.1, -1.0)
    with pytest.raises(UserInputError, match="alpha_rad"):
        quasi_static(np.nan)
    with pytest.raises(UserInputError, match="dt_s"):
        quasi_static_stats(np.zeros((3, 1)), 1.0, 0.0, 2.0)
