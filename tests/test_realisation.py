"""Random-phase realisations of Pierson-Moskowitz seas.

References: Hs = 4 sqrt(m0) (definition); the PM closed-form moments (tested against quadrature in
test_spectrum.py); the ergodic property that a long record's sample variance tends to m0; the
Doppler relation omega_e = omega - k U cos(beta) of the conventions.
"""

from __future__ import annotations

import numpy as np
import pytest

from wavefoil_routes.constants import G
from wavefoil_routes.seastate.realisation import (
    elevation,
    encounter_frequency,
    pm_components,
    sea_state_seed,
)
from wavefoil_routes.seastate.spectrum import spectral_moment


def _seeds(n, base=7):
    return [sea_state_seed(base, 5.0 + i, 0.0, 0.0) for i in range(n)]


def test_component_variance_is_m0():
    """sum a^2/2 = m0 = Hs^2/16, less the PM energy outside 0.5-5 omega_p (0.2 %)."""
    tp = np.array([3.0, 9.1, 22.0])
    c = pm_components(2.0, tp, [sea_state_seed(1, t, 0, 0) for t in tp], n_components=80)
    outside = 1 - np.exp(-1.25 / 5**4) + np.exp(-1.25 * 2**4)
    np.testing.assert_allclose(c.variance, 0.25 * (1 - outside), rtol=1e-12)
    assert c.omega.shape == (3, 80)


def test_frequencies_randomised_within_bins_and_increasing():
    """One frequency per log bin: strictly increasing, not equally spaced (no repetition period)."""
    c = pm_components(1.0, 10.0, _seeds(1), n_components=50)
    w = c.omega[0]
    wp = 2 * np.pi / 10
    assert np.all(np.diff(w) > 0)
    assert w[0] >= 0.5 * wp and w[-1] <= 5 * wp
    ratio = np.diff(np.log(w))
    assert ratio.std() > 0.1 * ratio.mean()  # not a regular grid


def test_long_record_sample_variance_and_m2():
    """Time averages of zeta^2 and zeta_dot^2 tend to m0 and m2 (ergodicity), within 5 %."""
    hs, tp = 3.0, 8.0
    c = pm_components(hs, tp, _seeds(1), n_components=200)
    t = np.arange(0, 3600.0, 0.2)
    z = elevation(c, 0.0, 0.0, t)[0]
    assert z.var() == pytest.approx(float(spectral_moment(0, hs, tp)), rel=0.05)
    zdot = np.gradient(z, t)
    # m2 of the band 0.5-5 wp (the PM m2 has 5 % of its value above 5 wp, where the tail ~ w^-3)
    m2_band = np.sum(0.5 * c.amplitude[0] ** 2 * c.omega[0] ** 2)
    assert zdot.var() == pytest.approx(m2_band, rel=0.05)


def test_seed_depends_on_values_not_position():
    """The same (Tp, heading, speed) draws the same phases alone or in a batch; Hs scales."""
    s_a = [sea_state_seed(3, 7.0, np.pi, 4.0), sea_state_seed(3, 9.0, np.pi, 4.0)]
    s_b = [sea_state_seed(3, 9.0, np.pi, 4.0)]
    a = pm_components([1.0, 1.0], [7.0, 9.0], s_a)
    b = pm_components(2.0, 9.0, s_b)
    np.testing.assert_array_equal(a.phase[1], b.phase[0])
    np.testing.assert_array_equal(a.omega[1], b.omega[0])
    np.testing.assert_allclose(b.amplitude[0], 2 * a.amplitude[1], rtol=1e-14)
    other = pm_components(1.0, 9.0, [sea_state_seed(4, 9.0, np.pi, 4.0)])
    assert not np.allclose(other.phase[0], b.phase[0])


def test_elevation_travels_with_the_waves():
    """At zero speed a single component travels along its direction at the phase speed g/omega."""
    c = pm_components(1.0, 10.0, _seeds(1), n_components=4)
    one = type(c)(c.omega[:, :1], c.amplitude[:, :1], c.phase[:, :1], c.dtheta[:, :1])
    w = float(one.omega[0, 0])
    cp = G / w
    t = np.linspace(0, 20, 11)
    # following seas (beta = 0): the crest moves along +x at the phase speed
    z0 = elevation(one, 0.0, 0.0, 0.0, x_m=0.0)[0, 0]
    z_moving = [elevation(one, 0.0, 0.0, [ti], x_m=cp * ti)[0, 0] for ti in t]
    np.testing.assert_allclose(z_moving, z0, atol=1e-12)


def test_encounter_frequency_head_and_following():
    """Head seas raise, following seas lower the encounter frequency (Doppler)."""
    w, u = 0.8, 6.0
    k = w**2 / G
    assert float(encounter_frequency(w, np.pi, u)) == pytest.approx(w + k * u)
    assert float(encounter_frequency(w, 0.0, u)) == pytest.approx(w - k * u)
    assert float(encounter_frequency(w, np.pi / 2, u)) == pytest.approx(w)


def test_spread_directions_follow_cos2s():
    """With s = 1, E[cos^2 dtheta] = int (2/pi) cos^4 = 3/4 (within sampling error)."""
    seeds = [sea_state_seed(11, 5 + i, 0, 0) for i in range(20)]
    c = pm_components(1.0, 5 + np.arange(20.0), seeds, n_components=100, spreading_s=1.0)
    assert np.all(np.abs(c.dtheta) <= np.pi / 2)
    assert np.mean(np.cos(c.dtheta) ** 2) == pytest.approx(0.75, abs=0.02)
