"""The compiled speed solve of the march gives the speeds of the numpy models, bit for bit.

The reference is the package's own numpy path: ``speed_for_power`` on Hollenbach's calm-water
resistance, Blendermann's wind resistance and the tables' added resistance (each tested against
published numbers in test_resistance.py, test_wind.py and test_tables_lookup.py). The compiled
kernel re-expresses the same operations in the same order, so the speeds must be equal, not
merely close; and ships whose models have no compiled form must fall back to numpy.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wavefoil_routes.config import load_ship
from wavefoil_routes.ship.resistance import speed_for_power
from wavefoil_routes.tables.lookup import PerformanceTables
from wavefoil_routes.voyage._march_kernel import ship_kernel, solve_speeds
from wavefoil_routes.voyage.inputs import ShipPhysics


@pytest.fixture(scope="module")
def ship(configs):
    return load_ship(configs / "ship" / "general_cargo.yaml")


@pytest.fixture(scope="module")
def tables(ship):
    return PerformanceTables.open(ship)


def _sea_states(n, seed=7):
    rng = np.random.default_rng(seed)
    return dict(
        hs=rng.uniform(0.0, 8.0, n),
        tp=rng.uniform(3.0, 22.0, n),
        beta=rng.uniform(0.0, np.pi, n),
        course=rng.uniform(-np.pi, 2 * np.pi, n),
        ws=np.where(rng.random(n) < 0.1, 0.0, rng.uniform(0.0, 30.0, n)),
        wd=rng.uniform(0.0, 2 * np.pi, n),
        p=rng.choice([0.0, 686e3, 1225e3, 2150e3, 3724e3, 9e6], n),
    )


def _both(ship, tables, s):
    phys = ShipPhysics.from_ship(ship, v_max_m_s=tables.coverage["speed_m_s"][1])
    prof = tables.speed_profiles(s["hs"], s["tp"], s["beta"])

    def r(v):
        wave = prof.at("added_resistance_n", v)
        return (
            phys.calm_resistance(v) + phys.wind_resistance(v, s["course"], s["ws"], s["wd"]) + wave
        )

    ref = speed_for_power(s["p"], r, phys.eta_d, phys.eta_s, phys.v_max_m_s)
    opt = speed_for_power.__kwdefaults__
    got, n_bad = solve_speeds(
        s["p"], phys.eta_d, phys.eta_s, phys.v_max_m_s, np.asarray(phys.kernel),
        s["course"], s["ws"], s["wd"], prof.speed_nodes_m_s, prof.at_nodes("added_resistance_n"),
        opt["xtol_m_s"], opt["rtol_power"], opt["max_iter"],
    )  # fmt: skip
    return ref, got, n_bad


@pytest.mark.parametrize(
    ("own_air_drag", "curve", "rho"), [(True, "minimum", None), (False, "mean", 1000.0)]
)
def test_kernel_speeds_equal_the_numpy_solve(ship, tables, own_air_drag, curve, rho):
    """Random sea states, winds from all sides, zero and too-high powers: equal speeds (NaN
    alike); with and without the ship's own air drag, Hollenbach's minimum and mean curves (the
    mean one has the Fn_krit factor), the default and a fresh-water density."""
    wind = ship.wind.model_copy(update={"include_own_air_drag": own_air_drag})
    res = ship.resistance.model_copy(update={"hollenbach_curve": curve})
    update = {"wind": wind, "resistance": res}
    if rho is not None:
        update["water_density_kg_m3"] = rho
    ship = ship.model_copy(update=update)
    ref, got, n_bad = _both(ship, tables, _sea_states(3000))
    assert n_bad == 0
    assert np.isnan(ref).any() and (ref == 0).any()  # the sample reaches both edge cases
    np.testing.assert_array_equal(got, ref)


def test_ships_without_a_compiled_model_fall_back(ship):
    """A tabulated resistance curve or an ITTC C_X table has no kernel: the numpy path is used."""
    ittc = ship.wind.model_copy(update={"cx_curve": "ittc2021_general_cargo_laden"})
    assert ship_kernel(ship) is not None
    assert ship_kernel(ship.model_copy(update={"wind": ittc})) is None
    res = ship.resistance.model_copy(update={"method": "table"})
    assert ship_kernel(ship.model_copy(update={"resistance": res})) is None
    assert dataclasses.replace(ShipPhysics.from_ship(ship), kernel=None).kernel is None


def test_fast_remainder_is_numpys_to_the_bit():
    """The kernel's ``_mod`` (subtraction within one period instead of ``fmod``) is
    ``numpy.mod`` bit for bit, signed zeros, period edges, NaN and infinities included."""
    import numba

    from wavefoil_routes.voyage._march_kernel import _mod

    @numba.njit
    def many(a, b):
        out = np.empty(a.size)
        for i in range(a.size):
            out[i] = _mod(a[i], b)
        return out

    b = 2.0 * np.pi
    edges = [0.0, -0.0, b, -b, 2 * b, -2 * b, np.nextafter(b, 0.0), np.nextafter(2 * b, 0.0),
             np.nextafter(-b, 0.0), np.nan, np.inf, -np.inf, 1e300, -1e-320, 5e-324]  # fmt: skip
    a = np.concatenate([np.random.default_rng(0).uniform(-30.0, 30.0, 100_000), edges])
    with np.errstate(invalid="ignore"):
        ref = np.mod(a, b)
    np.testing.assert_array_equal(many(a, b).view(np.int64), ref.view(np.int64))
