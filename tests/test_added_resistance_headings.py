"""Added resistance at every heading: pressure-integration motion part, limits, references.

Sources of the independent numbers are in each docstring. Headings: 0 following, 180 head seas.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wavefoil_routes.config import load_ship
from wavefoil_routes.constants import KNOT, RHO_WATER, G
from wavefoil_routes.errors import NotImplementedPhysicsError
from wavefoil_routes.seakeeping.added_resistance import (
    added_resistance_qtf,
    faltinsen_reflection,
    gerritsma_beukelman,
    liu_papanikolaou,
    pressure_integration,
)
from wavefoil_routes.seakeeping.strip_theory import ship_strip_model, solve_motions, strip_model
from wavefoil_routes.ship.hull import Hull, hull_from_offsets, offsets_from_stations

HEADINGS_DEG = [0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0]


@pytest.fixture(scope="module")
def ship(configs):
    return load_ship(configs / "ship" / "general_cargo.yaml")


@pytest.fixture(scope="module")
def model(ship):
    return ship_strip_model(ship)


def _pm(omega: np.ndarray, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectrum for Hs = 1 m, peak period tp (ITTC form)."""
    wp = 2 * np.pi / tp
    return 5.0 / 16.0 * wp**4 / omega**5 * np.exp(-1.25 * (wp / omega) ** 4)


def _box_hull(length: float, beam: float, n_wall: int = 201) -> Hull:
    """Rectangular waterline with square (wall) ends; each wall resolved by ``n_wall`` points
    (stations 1e-9 m apart, so the walls are normal to x)."""
    wall = np.linspace(0.0, 0.5 * beam, n_wall)
    eps = 1e-9 * np.arange(n_wall)
    x = np.concatenate(
        [-length / 2 - eps[::-1], np.linspace(-length / 2, length / 2, 41)[1:-1], length / 2 + eps]
    )
    b = np.concatenate([wall, np.full(39, beam / 2), wall[::-1]])
    z = np.zeros(x.size)
    return Hull(
        name="box",
        x_m=x,
        half_breadth_m=b,
        draught_m=np.full(x.size, 5.0),
        area_m2=2 * b * 5.0,
        kb_section_m=z,
        girth_m=z,
        x_ap_m=-length / 2,
        lpp_m=length,
        draught_design_m=5.0,
        beam_m=beam,
        source="test",
        wetted_surface_m2=0.0,
    )


def _prescribed(heave, pitch, omega, heading, omega_e=0.0):
    return SimpleNamespace(
        heave=np.asarray(heave, complex),
        pitch=np.asarray(pitch, complex),
        omega_rad_s=np.asarray(omega, float),
        heading_rad=np.asarray(heading, float),
        omega_e_rad_s=np.asarray(omega_e, float),
        foil_heave_force=0j,
    )


@pytest.mark.parametrize("heading_deg", [180.0, 135.0, 60.0, 0.0])
def test_box_wall_ends_closed_form(heading_deg):
    """Box waterline (length L, beam B, square ends), prescribed heave h, no pitch: only the
    end walls carry a longitudinal band force, (rho g / 4) int |zeta(x_w, y) - h|^2 dy at the
    bow wall minus the same at the stern wall (hydrostatic pressure between the calm waterline
    and the relative elevation; mean of the square = |.|^2 / 2). Closed form of the y-integral:
    with zeta = exp(-i (a + c y)), a = k x_w cos(beta), c = k sin(beta),
    int |zeta - h|^2 dy = B (1 + |h|^2) - 2 Re(h conj(e^{-ia}) ...) = B (1 + |h|^2)
    - 2 B Re(conj(h) e^{-ia}) sinc(c B / 2); head and following seas (c = 0) reduce to
    R = rho g B sin(k L cos(beta) / 2) Im(h)."""
    L, B, omega = 100.0, 20.0, 0.9
    hull = _box_hull(L, B)
    model = SimpleNamespace(hull=hull, rho=RHO_WATER, g=G, mass_kg=0.0)
    h = 0.3 - 0.4j
    beta = np.deg2rad(heading_deg)
    r = float(pressure_integration(model, _prescribed(h, 0.0, omega, beta)))
    k = omega**2 / G

    def wall(xw: float) -> float:
        sinc = np.sinc(k * np.sin(beta) * B / 2 / np.pi)
        a = k * xw * np.cos(beta)
        return B * (1 + abs(h) ** 2) - 2 * B * np.real(np.conj(h) * np.exp(-1j * a)) * sinc

    expected = 0.25 * RHO_WATER * G * (wall(L / 2) - wall(-L / 2))
    assert r == pytest.approx(expected, rel=1e-4)
    if np.isclose(np.sin(beta), 0.0):
        head_form = RHO_WATER * G * B * np.sin(k * L * np.cos(beta) / 2) * h.imag
        assert r == pytest.approx(head_form, rel=1e-4)


def test_restrained_ship_motion_part_vanishes(model):
    """A ship held fixed (no heave, no pitch): the undisturbed wave has unit amplitude all
    round the closed waterline, whose n_x integrates to zero, and nothing is tilted; the motion
    part is zero at any heading and frequency (short-wave end of the formulation: all the added
    resistance is then reflection, as in VERES)."""
    beta = np.deg2rad(np.array(HEADINGS_DEG))[:, None]
    omega = np.array([0.5, 1.0, 2.0, 3.0])[None, :]
    sol = _prescribed(np.zeros((7, 4)), np.zeros((7, 4)), omega, beta, omega_e=omega)
    r = pressure_integration(model, sol)
    scale = 0.5 * RHO_WATER * G * model.hull.beam_m
    assert np.all(np.abs(r) < 1e-9 * scale)


@pytest.mark.parametrize("foils", [False, True])
def test_short_waves_reflection_dominates(ship, model, foils):
    """lambda = 6.8 m (omega 3 rad/s, lambda/L 0.07): the ship hardly moves, so the motion part
    is below 2 % of the Faltinsen reflection part at every heading from which the bow or the
    side is lit (head to beam)."""
    beta = np.deg2rad([90.0, 120.0, 150.0, 180.0])
    for u in (0.0, 12 * KNOT):
        sol = solve_motions(model, u, beta, 3.0, with_foils=foils)
        rm = pressure_integration(model, sol)
        rr = faltinsen_reflection(model.hull, u, beta, 3.0)
        assert np.all(np.abs(rm) < 0.02 * rr)


@pytest.mark.parametrize("foils", [False, True])
def test_long_wave_limit_all_headings(ship, foils):
    """omega 0.05 rad/s (lambda 25 km): the ship follows the surface, zeta_r -> 0 and the
    encounter frequency -> 0, so the QTF tends to zero at every heading (below 0.1 % of the
    head-sea peak)."""
    omega = np.array([0.05, 0.6, 0.8, 1.0, 1.2])
    q = added_resistance_qtf(ship, [0.0, 12 * KNOT], np.deg2rad(HEADINGS_DEG), omega, foils)
    peak = np.abs(q).max()
    assert np.all(np.abs(q[..., 0]) < 1e-3 * peak)


@pytest.mark.parametrize("foils", [False, True])
def test_port_starboard_symmetry(ship, foils):
    """Waves from port (beta) and starboard (-beta, or 360 - beta) give the same QTF."""
    omega = np.linspace(0.3, 2.0, 18)
    h = np.deg2rad([20.0, 70.0, 110.0, 160.0])
    a = added_resistance_qtf(ship, [9 * KNOT], h, omega, foils)
    b = added_resistance_qtf(ship, [9 * KNOT], -h, omega, foils)
    c = added_resistance_qtf(ship, [9 * KNOT], 2 * np.pi - h, omega, foils)
    np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9 * np.abs(a).max())
    np.testing.assert_allclose(c, a, rtol=1e-9, atol=1e-9 * np.abs(a).max())


@pytest.mark.parametrize("foils", [False, True])
def test_continuous_across_beam_seas(ship, foils):
    """No switch at 90 deg: the change of the QTF over the 1-deg step 89.5 -> 90.5 deg is no
    larger than 1.5 x the larger of the neighbouring 1-deg steps (88.5 -> 89.5, 90.5 -> 91.5)
    plus 0.1 % of the head-sea peak, at every frequency (a jump would stand out; the former
    model set the motion part to 0 abaft the beam, a jump of up to 100 %)."""
    omega = np.linspace(0.3, 2.0, 69)
    for kn in (6.0, 12.0, 18.0):
        h = np.deg2rad([88.5, 89.5, 90.5, 91.5, 180.0])
        q = added_resistance_qtf(ship, [kn * KNOT], h, omega, foils)[0]
        d = np.abs(np.diff(q[:4], axis=0))
        assert np.all(d[1] <= 1.5 * np.maximum(d[0], d[2]) + 1e-3 * q[4].max())


@pytest.mark.parametrize("speed_kn", [12.0, 18.0])
def test_no_singularity_at_zero_encounter_frequency(ship, model, speed_kn):
    """Following seas, frequencies straddling omega_e = 0 (U cos(beta) = g / omega: the ship
    rides with the waves; omega_e changes sign there). The motion part has no 1/omega_e factor,
    so the QTF stays finite: |QTF| below the head-sea peak at the same speed on a grid that puts
    points within 1e-4 rad/s of omega_e = 0, and omega_e really changes sign on it. (The
    strip-theory motions themselves jump there, so the QTF is bounded but not continuous at
    omega_e = 0; docs/seakeeping.md section 5.)"""
    u = speed_kn * KNOT
    w0 = G / u  # omega_e = 0 in following seas
    omega = np.concatenate([w0 + np.linspace(-0.1, 0.1, 201), [w0 - 1e-5, w0 + 1e-5]])
    sol = solve_motions(model, u, 0.0, omega, with_foils=True)
    assert sol.omega_e_rad_s.min() < 0 < sol.omega_e_rad_s.max()
    assert np.abs(sol.omega_e_rad_s).min() < 1e-4
    head = added_resistance_qtf(ship, [u], [np.pi], np.linspace(0.3, 2.0, 86), False).max()
    for foils in (False, True):
        q = added_resistance_qtf(ship, [u], [0.0], omega, foils)[0, 0]
        assert np.all(np.isfinite(q))
        assert np.abs(q).max() < head


@pytest.mark.parametrize(("speed_kn", "bound"), [(12.0, 0.005), (18.0, 0.07)])
def test_zero_encounter_band_changes_following_sea_mean_little(ship, speed_kn, bound):
    """The jump of the strip-theory motions at omega_e = 0 (docs/seakeeping.md section 5: the
    STF speed terms ``U^2 B33 / omega_e^2`` in B55 and ``-U / (i omega_e) sum h`` in the pitch
    excitation keep a finite, sign-odd limit) is confined to the band ``|omega_e| < U / L``
    (strip theory's forward-speed terms assume ``omega_e L / U >> 1``). Replacing the QTF in that
    band by a straight line across it changes the long-crested following-sea mean (PM, Tp 6 and
    9.1 s, bare hull and with foils) by at most 0.24 % at 12 kn and 5.7 % at 18 kn (bare hull,
    Tp 6 s; with foils <= 0.8 %); asserted: below 0.5 % and 7 %."""
    u = speed_kn * KNOT
    omega = np.linspace(0.2, 2.5, 1151)
    band = np.abs(omega - omega**2 * u / G) < u / ship.hull.lpp_m
    assert band.sum() > 10
    for foils in (False, True):
        q = added_resistance_qtf(ship, [u], [0.0], omega, foils)[0, 0]
        qb = q.copy()
        qb[band] = np.interp(omega[band], omega[~band], q[~band])
        for tp in (6.0, 9.1):
            r, rb = _irregular(q, omega, tp), _irregular(qb, omega, tp)
            assert abs(r - rb) < bound * abs(rb)


def test_zero_wave_amplitude_and_quadratic(ship, model):
    """The mean added resistance of a set of wave components (the time-domain route,
    ``simulate.added_resistance_from_record``, with the strip theory's own RAOs) is zero for
    zero amplitudes and scales with the amplitude squared (x2 -> x4), at head, beam and
    following seas, with foils: a mean second-order force."""
    from wavefoil_routes.seakeeping.simulate import added_resistance_from_record
    from wavefoil_routes.seastate.realisation import WaveComponents

    omega = np.linspace(0.4, 1.6, 13)[None]
    u = 12 * KNOT
    for beta in (np.pi, 0.5 * np.pi, 0.0):
        sol = solve_motions(model, u, beta, omega[0], with_foils=True)
        r = []
        for a in (0.0, 1.0, 2.0):
            comps = WaveComponents(
                omega=omega,
                amplitude=np.full(omega.shape, a),
                phase=np.zeros(omega.shape),
                dtheta=np.zeros(omega.shape),
            )
            r.append(added_resistance_from_record(model, comps, beta, u, sol.heave, sol.pitch))
        assert r[0] == 0.0
        assert abs(r[1]) > 0
        assert r[2] == pytest.approx(4.0 * r[1], rel=1e-12)


def test_gerritsma_beukelman_refuses_abaft_beam(model):
    """The radiated-energy prefactor -k cos(beta) / (2 omega_e) is not valid from abaft the
    beam: a clear error, not a number."""
    sol = solve_motions(model, 6.0, np.deg2rad(45.0), 0.8)
    with pytest.raises(NotImplementedPhysicsError):
        gerritsma_beukelman(model, sol)


def _irregular(q: np.ndarray, omega: np.ndarray, tp: float = 9.1) -> float:
    """Long-crested mean added resistance per Hs^2: 2 int QTF S dw (route study Eq. 4)."""
    return float(2 * np.trapezoid(q * _pm(omega, tp), omega))


@pytest.mark.parametrize("speed_kn", [12.0, 15.0, 18.0])
def test_head_seas_vs_gerritsma_beukelman(model, speed_kn):
    """Head seas, bare hull, long-crested PM sea Tp 9.1 s, 12-18 kn (Fn 0.20-0.30): the new
    motion part (Boese pressure integration) within 10 % of the former Gerritsma-Beukelman motion
    part on the same motions, where the two should agree (near resonance both are dominated by
    the resonant heave and pitch). Measured here PI / GB = 0.94 / 0.94 / 0.91 (peaks 1.19 /
    1.11 / 1.03). Below 12 kn they are not expected to agree: see the two tests below."""
    omega = np.geomspace(0.2, 2.5, 200)
    sol = solve_motions(model, speed_kn * KNOT, np.pi, omega)
    ratio = _irregular(pressure_integration(model, sol), omega) / _irregular(
        gerritsma_beukelman(model, sol), omega
    )
    assert abs(ratio - 1.0) < 0.10


def _gb_without_speed_damping(model, sol) -> np.ndarray:
    """GB with ``b33`` in place of ``b33 - U da33/dx`` (same motions, same 1/omega_e floor)."""
    wt = model.weights[:, None]
    k = sol.omega_rad_s**2 / model.g
    we = np.maximum(np.abs(sol.omega_e_rad_s), 0.02 * np.sqrt(model.g / model.hull.lwl_m))
    energy = np.sum(wt * sol.b33 * np.abs(sol.v_rel) ** 2, axis=0)
    return k / (2.0 * we) * energy


def test_head_seas_9kn_difference_is_gb_speed_damping(model):
    """9 kn head seas (Fn 0.15), PM Tp 9.1 s: PI / GB = 0.89, outside 10 %. The expected
    difference is GB's speed-dependent damping term ``-U da33/dx`` (Gerritsma & Beukelman's
    ``b* = b - U da/dx``, which has no counterpart in the waterline pressure integral): without
    it GB falls by 0.99 kN/m^2 per Hs^2 and PI / GB = 0.98. Asserted: the full GB ratio is
    below 0.92 and the ratio without the speed term within 5 % of 1."""
    omega = np.geomspace(0.2, 2.5, 200)
    sol = solve_motions(model, 9.0 * KNOT, np.pi, omega)
    pi = _irregular(pressure_integration(model, sol), omega)
    assert pi / _irregular(gerritsma_beukelman(model, sol), omega) < 0.92
    assert abs(pi / _irregular(_gb_without_speed_damping(model, sol), omega) - 1.0) < 0.05


@pytest.mark.parametrize("speed_kn", [0.0, 3.0, 6.0])
def test_low_speed_head_seas_pi_below_gb_near_measured(ship, model, speed_kn):
    """0-6 kn head seas (Fn <= 0.10), bare hull, PM Tp 9.1 s. Expected difference: GB's energy
    integral weights the wave-orbital part of the relative velocity, so a *restrained* ship
    already gets 14.2 / 11.2 / 8.9 kN/m^2 per Hs^2 from GB at 0 / 3 / 6 kn and GB grows as the
    speed falls, while the pressure integration of a restrained ship is exactly 0 (test above)
    and falls with the speed. Measured PI / GB = 0.24 / 0.53 / 0.75. The independent check is
    Liu & Papanikolaou (2020), a regression of measured added resistance: L&P / (PI + reflection)
    = 0.87 / 0.96 / 1.08, L&P / (GB + reflection) = 0.23 / 0.53 / 0.83. Asserted: PI / GB < 0.85
    and L&P within 15 % of PI + reflection."""
    omega = np.geomspace(0.2, 2.5, 200)
    u = speed_kn * KNOT
    sol = solve_motions(model, u, np.pi, omega)
    pi = pressure_integration(model, sol)
    gb = gerritsma_beukelman(model, sol)
    refl = faltinsen_reflection(model.hull, u, np.pi, omega)
    h = ship.hull
    cb = h.displacement_m3 / (h.lpp_m * h.beam_m * h.draught_m)
    lp = liu_papanikolaou(h.lpp_m, h.beam_m, h.draught_m, cb, u, np.pi, omega)
    assert _irregular(pi, omega) / _irregular(gb, omega) < 0.85
    assert abs(_irregular(lp, omega) / _irregular(pi + refl, omega) - 1.0) < 0.15


#: Liu & Papanikolaou (2020) / ours, long-crested PM Tp 9.1 s, bare hull, 12 kn (docs table)
_LP_OBLIQUE = {180.0: 1.41, 150.0: 1.28, 120.0: 1.45}


@pytest.mark.parametrize("heading_deg", [180.0, 150.0, 120.0])
def test_oblique_vs_liu_papanikolaou(ship, heading_deg):
    """Oblique bow seas, bare hull, 12 kn, long-crested PM Tp 9.1 s: within a factor 1.5 of
    Liu & Papanikolaou (2020), a regression of measured added resistance at arbitrary headings
    (independent of our code; case vessel Lpp, B, T, CB on Lpp 0.663, kyy 0.25). Measured
    here: L&P / ours = 1.41 (180), 1.28 (150), 1.45 (120); in beam seas 3.55 (ours has no sway
    and roll; not asserted). No measured oblique set for a hull with public lines was found."""
    omega = np.linspace(0.3, 2.0, 341)
    beta = np.deg2rad(heading_deg)
    ours = added_resistance_qtf(ship, [12 * KNOT], [beta], omega, False)[0, 0]
    h = ship.hull
    cb = h.displacement_m3 / (h.lpp_m * h.beam_m * h.draught_m)
    lp = liu_papanikolaou(h.lpp_m, h.beam_m, h.draught_m, cb, 12 * KNOT, beta, omega)
    ratio = _irregular(lp, omega) / _irregular(ours, omega)
    assert 1 / 1.5 < ratio < 1.5


def test_foils_save_in_following_and_quartering_seas(ship):
    """The foils damp pitch wherever the ship has speed, so with the motion part alive abaft
    the beam the with-foil mean added resistance is lower in quartering and following seas too
    (long-crested PM Tp 9.1 s, 12 kn; the former model gave exactly the same value with and
    without foils there, because only the foil-independent reflection part was left)."""
    omega = np.geomspace(0.2, 2.5, 200)
    h = np.deg2rad([0.0, 45.0])
    q0 = added_resistance_qtf(ship, [12 * KNOT], h, omega, False)[0]
    q1 = added_resistance_qtf(ship, [12 * KNOT], h, omega, True)[0]
    for j in range(h.size):
        r0, r1 = _irregular(q0[j], omega), _irregular(q1[j], omega)
        assert r0 > 0
        assert r1 < 0.95 * r0


def test_short_crested_saving_in_following_seas(ship):
    """Short-crested seas (cos^2s spreading, s = 1, as the tables integrate them): the mean
    added resistance per Hs^2 with foils is lower than without at mean headings 0 and 45 deg
    (route-study round trips meet these on the return leg), and the spread value at 0 deg lies
    within the range of the long-crested values over the 0-90 deg sector it averages."""
    from wavefoil_routes.tables.build import irregular_added_resistance

    hh = np.deg2rad(np.arange(0.0, 180.1, 7.5))
    omega = np.geomspace(0.2, 2.5, 120)
    q0 = added_resistance_qtf(ship, [12 * KNOT], hh, omega, False)
    q1 = added_resistance_qtf(ship, [12 * KNOT], hh, omega, True)
    mean_h = np.deg2rad([0.0, 45.0])
    r0 = irregular_added_resistance(q0, omega, hh, np.array([9.1]), mean_h, spreading_s=1.0)
    r1 = irregular_added_resistance(q1, omega, hh, np.array([9.1]), mean_h, spreading_s=1.0)
    assert np.all(r0 > 0)
    assert np.all(r1[0, :, 0] < 0.95 * r0[0, :, 0])
    lc = irregular_added_resistance(q0, omega, hh, np.array([9.1]), hh[hh <= np.pi / 2])
    assert lc[0, :, 0].min() <= r0[0, 0, 0] <= lc[0, :, 0].max()


def _journee_miss(hull: str, fn: float, ratio: float):
    reason = f"Wigley {hull} Fn {fn}: peak {ratio} x Journee's measured value (strip theory)"
    return pytest.param(hull, fn, marks=pytest.mark.xfail(strict=True, reason=reason))


@pytest.mark.parametrize(
    ("hull", "fn"),
    [
        _journee_miss("I", 0.3, 1.59),
        _journee_miss("I", 0.4, 3.21),
        _journee_miss("III", 0.3, 1.71),
        ("III", 0.4),
    ],
)
def test_wigley_head_sea_peak_vs_journee(reference, hull, fn):
    """Measured head-sea added-resistance peaks of Journee (1992) (Wigley I and III, L 3 m,
    B 0.3 m, fresh water, k_yy 0.25 L; transcribed values in tests/data/hydro/validation,
    normalised by rho g zeta^2 B^2 / L as that file assumes): our peak (pressure integration +
    reflection, lambda/L 0.5-2.5) within a factor 1.5. Measured here: 1.59 / 3.21 / 1.71 / 1.45
    x Journee for I 0.3 / I 0.4 / III 0.3 / III 0.4 (GB + reflection: 1.64 / 3.95 / 1.67 / 1.68);
    strip theory over-predicts the peak of these slender hulls near resonance, as the michell
    notes report for GB."""
    import pandas as pd

    val = reference / "hydro/validation"
    ref = pd.read_csv(val / "wigley_journee1992_selected.csv", comment="#")
    measured = float(
        ref[(ref.hull == hull) & (ref.Fn == fn) & (ref.quantity == "Raw_peak")].value.iloc[0]
    )
    off = pd.read_csv(val / "wigley_journee_offsets.csv", comment="#")
    length, draught, beam = 3.0, 0.1875, 0.3
    o = off[off.hull == hull]
    df = pd.DataFrame({"x_m": o.x + 1.5, "z_m": draught - o.z, "half_breadth_m": o.y})
    m = strip_model(hull_from_offsets(df, draught, length), 0.25 * length, rho=1000.0)
    omega = np.sqrt(2 * np.pi * G / (np.linspace(0.5, 2.5, 201) * length))
    u = fn * np.sqrt(G * length)
    sol = solve_motions(m, u, np.pi, omega)
    q = pressure_integration(m, sol) + faltinsen_reflection(m.hull, u, np.pi, omega, rho=1000.0)
    ratio = q.max() / (1000.0 * G * beam**2 / length) / measured
    assert 1 / 1.5 < ratio < 1.5


@pytest.fixture(scope="module")
def s175(reference):
    """S175 strip model from the VERES run's own sections (tests/data/hydro/validation), each
    station's half-breadths put on common waterlines 0-11 m (zero below its lowest point), in
    sea water, r55 = 42.0 m as in that run."""
    import pandas as pd

    off = pd.read_csv(reference / "hydro/validation/s175_shipx_offsets.csv", comment="#")
    off = off.assign(x_m=off.x_m + 87.5)  # from midship to the AP
    offsets = offsets_from_stations(off, np.linspace(0.0, 11.0, 45))  # waterlines 0-11 m
    hull = hull_from_offsets(offsets, 9.5, 175.0)
    return strip_model(hull, 42.0, rho=1025.0, g=9.81)


#: ours / VERES, mean per Hs^2 in a long-crested PM sea Tp 11 s (docs/seakeeping.md section 6)
_S175_MISS = {(120.0, 10.0): 0.51, (120.0, 15.0): 0.51, (120.0, 20.0): 0.50}


def _s175_case(heading_deg: float, speed_kn: float):
    if (heading_deg, speed_kn) in _S175_MISS:
        r = _S175_MISS[(heading_deg, speed_kn)]
        reason = f"S175 {heading_deg} deg {speed_kn} kn: ours / VERES = {r} (motions: roll, heave)"
        mark = pytest.mark.xfail(strict=True, reason=reason)
        return pytest.param(heading_deg, speed_kn, marks=mark)
    return pytest.param(heading_deg, speed_kn)


@pytest.mark.parametrize(
    ("heading_deg", "speed_kn"),
    [_s175_case(h, v) for h in (180.0, 150.0, 120.0) for v in (10.0, 15.0, 20.0)],
)
def test_s175_oblique_vs_veres(reference, s175, heading_deg, speed_kn):
    """S175 container ship in head and bow-quartering seas against VERES 4.02.3, the strip
    theory of the route study (benchmark computed by VERES with Gerritsma-Beukelman plus its
    short-wave term; the regular-wave QTFs and the hull sections are those of the ShipX run
    stored in cybergalactic/MSS, tests/data/PROVENANCE.md). Mean added resistance per Hs^2 in
    a long-crested PM sea, Tp 11 s (peak lambda/L 1.08), ours (pressure integration +
    Faltinsen reflection) within 25 % of VERES. Measured here: 1.01 / 1.03 / 0.98 (180 deg),
    0.78 / 0.82 / 0.81 (150 deg) at 10 / 15 / 20 kn; at 120 deg 0.51 / 0.51 / 0.50 (strict
    xfail: VERES' heave resonance is 1.23-1.37 x ours there and it rolls (2-3.4 x the wave
    slope), its GB including the sway/roll radiated energy; our heave-pitch model has no roll;
    with GB on our motions the ratio is still 0.54-0.63). Abaft the beam VERES' GB values turn
    negative and grow as omega_e -> 0 (-16 rho g B^2/L at 20 kn following), so they are no
    benchmark there (docs/seakeeping.md)."""
    import pandas as pd

    m = s175
    val = reference / "hydro/validation"
    ref = pd.read_csv(val / "s175_veres_gb_added_resistance.csv", comment="#")
    r = ref[(ref.speed_kn == speed_kn) & (ref.heading_veres_deg == 180.0 - heading_deg)]
    r = r.sort_values("omega_rad_s")
    norm = 1025.0 * 9.81 * 25.4**2 / 175.0
    omega = np.linspace(0.2, 2.0, 181)
    u, beta = speed_kn * KNOT, np.deg2rad(heading_deg)
    sol = solve_motions(m, u, beta, omega)
    ours = pressure_integration(m, sol) + faltinsen_reflection(
        m.hull, u, beta, omega, rho=1025.0, g=9.81
    )
    veres = np.interp(omega, r.omega_rad_s, r.raw) * norm
    ratio = _irregular(ours, omega, 11.0) / _irregular(veres, omega, 11.0)
    assert abs(ratio - 1.0) < 0.25
