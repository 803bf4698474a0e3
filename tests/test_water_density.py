"""`water_density_kg_m3` of a ship config reaches every hydrodynamic force of that ship.

Independent check: in potential flow and in Hollenbach's C_T method every water force is
rho times a function of geometry and kinematics (restoring rho g Awp, added mass and damping,
wave exciting force, foil lift 1/2 rho U^2 S CL, R_T = 1/2 rho V^2 S C_T), while the mass of a
floating ship is rho V. So changing rho scales the forces by the density ratio and leaves the
RAOs (force / mass balance) unchanged.
"""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from wavefoil_routes.cli import main
from wavefoil_routes.config import load_ship
from wavefoil_routes.seakeeping.strip_theory import compute_raos, ship_strip_model
from wavefoil_routes.ship.resistance import calm_water_resistance
from wavefoil_routes.tables.store import SHIPPED_TABLES_DIR, table_path

RATIO = 1000.0 / 1025.0


@pytest.fixture(scope="module")
def ships(configs, tmp_path_factory):
    """The case vessel in sea water (shipped config) and the same ship in fresh water."""
    sea = configs / "ship" / "general_cargo.yaml"
    data = yaml.safe_load(sea.read_text())
    data["water_density_kg_m3"] = 1000
    fresh = tmp_path_factory.mktemp("rho") / "fresh.yaml"
    fresh.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_ship(sea), load_ship(fresh), fresh


def test_default_is_sea_water_and_keeps_table_keys(ships):
    """Default 1025 kg/m^3; a config without the key keeps its hash, so the shipped tables are
    still found; a config that sets another density has another table key."""
    sea, fresh, _ = ships
    assert sea.water_density_kg_m3 == 1025.0
    assert table_path(sea, SHIPPED_TABLES_DIR).is_file()
    assert table_path(fresh, SHIPPED_TABLES_DIR) != table_path(sea, SHIPPED_TABLES_DIR)
    assert fresh.model_dump()["water_density_kg_m3"] == 1000.0


def test_calm_water_resistance_scales_with_density(ships, capsys):
    """Hollenbach R_T = 1/2 rho V^2 S C_T: ratio 1000/1025 at every speed (API and CLI)."""
    sea, fresh, fresh_file = ships
    v = np.array([3.0, 5.0, 7.0])
    np.testing.assert_allclose(
        calm_water_resistance(fresh, v), RATIO * calm_water_resistance(sea, v), rtol=1e-12
    )
    main(["ship", "power", str(fresh_file), "--speed-kn", "12", "--format", "csv"])
    out = capsys.readouterr().out.splitlines()[1].split(",")
    assert float(out[1]) * 1e3 == pytest.approx(
        RATIO * calm_water_resistance(sea, [12 * 1852 / 3600])[0], rel=1e-5
    )


def test_strip_theory_forces_scale_and_raos_do_not(ships):
    """Restoring and 2-D coefficients scale with rho; heave and pitch RAOs, with the foils'
    lift at 12 kn included, are unchanged."""
    sea, fresh, _ = ships
    ms, mf = ship_strip_model(sea), ship_strip_model(fresh)
    assert mf.rho == 1000.0 and ms.rho == 1025.0
    assert mf.c33 == pytest.approx(RATIO * ms.c33, rel=1e-12)
    om = np.linspace(0.3, 1.5, 7)
    for a, b in zip(mf.coefficients(om), ms.coefficients(om), strict=True):
        np.testing.assert_allclose(a, RATIO * b, rtol=1e-10)
    kw = dict(speed_m_s=[0.0, 6.0], heading_rad=[np.pi, 2.0], omega_rad_s=om, foils=True)
    ra, rb = compute_raos(fresh, **kw), compute_raos(sea, **kw)
    np.testing.assert_allclose(ra.heave.values, rb.heave.values, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ra.pitch.values, rb.pitch.values, rtol=1e-9, atol=1e-12)


def test_density_out_of_range_is_a_config_error(capsys, ships, tmp_path):
    """A density in g/l or t/m^3 (1.025) is exit 2 naming the key."""
    _, _, fresh_file = ships
    data = yaml.safe_load(fresh_file.read_text())
    data["water_density_kg_m3"] = 1.025
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(data))
    assert main(["config", "check", str(f)]) == 2
    err = capsys.readouterr().err
    assert "'water_density_kg_m3': Input should be greater than or equal to 990" in err


def test_foil_thrust_and_added_resistance_scale_with_density(ships):
    """One sea state from scratch (Hs 3 m, Tp 8 s, head seas, 9 kn; short record): the foil
    thrust of both models (1/2 rho U^2 c C) and the added resistance (rho g zeta^2 ...) scale
    by the density ratio, as the motions they rest on do not change. Model 3 (two-way) too in
    theory (hull mass, radiation, restoring and foil forces all scale with the density, so its
    coupled motions do not change), but through a new radiation fit of the scaled coefficients,
    which is not scale-invariant (other poles; memory functions within 0.1 % of the scaled
    ones): measured 1.1e-4, allowed 1e-3."""
    from wavefoil_routes.config import TablesConfig
    from wavefoil_routes.constants import KNOT
    from wavefoil_routes.tables.build import direct_sea_state

    sea, fresh, _ = ships
    settings = TablesConfig(
        tp_s=[4.0, 8.0, 12.0], n_components=24, record_peak_periods=20, record_min_s=0.0,
        n_omega_hydro=60,
    )  # fmt: skip
    a = direct_sea_state(fresh, 3.0, 8.0, np.pi, 9 * KNOT, settings)
    b = direct_sea_state(sea, 3.0, 8.0, np.pi, 9 * KNOT, settings)
    for m in b["foil_thrust_n"]:
        rel = 1e-3 if m == "two-way" else 1e-9
        assert a["foil_thrust_n"][m] == pytest.approx(RATIO * b["foil_thrust_n"][m], rel=rel)
    for k in ("added_resistance_n", "added_resistance_foils_n"):
        assert a[k] == pytest.approx(RATIO * b[k], rel=1e-9)
