"""Hull geometry and hydrostatics: generated case-vessel hull, offsets, Wigley, box barge."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from wavefoil_routes.config import load_ship
from wavefoil_routes.errors import UserInputError
from wavefoil_routes.ship.hull import (
    hull_from_config,
    hull_from_offsets,
    hydrostatics,
    read_offsets,
    wigley_offsets,
)
from wavefoil_routes.ship.lewis import lewis_contour, lewis_form

# Route study (shared/seeds/001...), Table 1.
TABLE1 = {
    "volume_m3": 7706.41,
    "wetted_surface_m2": 2588.62,
    "waterplane_area_m2": 1687.55,
    "cb": 0.612,
    "cp": 0.616,
    "cm": 0.993,
    "cwp": 0.816,
}


@pytest.fixture(scope="module")
def case_hydrostatics(cargo_yaml):
    ship = load_ship(cargo_yaml)
    return hydrostatics(hull_from_config(ship.hull, ship.name))


@pytest.mark.parametrize(
    "key, tol",
    [
        ("waterplane_area_m2", 0.01),
        ("cb", 0.01),
        ("cp", 0.01),
        ("cm", 0.01),
        ("cwp", 0.01),
        # Table 1 is 1.5 % inconsistent: CB * Lwl * B * T = 7590.7 m3 < 7706.41 m3. The generated
        # hull keeps CB (moulded), so its volume is 1.5 % below Table 1.
        ("volume_m3", 0.02),
    ],
)
def test_generated_hull_reproduces_table1(case_hydrostatics, key, tol):
    """Generated case-vessel hull vs the route study's Table 1 (within 1 %, volume 2 %)."""
    assert case_hydrostatics[key] == pytest.approx(TABLE1[key], rel=tol)


@pytest.mark.xfail(
    strict=True,
    reason="generated hull (no bulb, skeg or appendages) has S = 2384 m2, 7.9 % below Table 1; "
    "smooth-hull estimates give 2352-2426 m2; bulb/skeg/girth candidates add at most ~4 % "
    "(docs/seakeeping.md section 1)",
)
def test_generated_hull_wetted_surface_table1(case_hydrostatics):
    """Wetted surface of the generated hull vs Table 1 (2588.62 m2) within 2 %."""
    assert case_hydrostatics["wetted_surface_m2"] == pytest.approx(
        TABLE1["wetted_surface_m2"], rel=0.02
    )


def test_generated_hull_wetted_surface_holtrop(case_hydrostatics):
    """Wetted surface vs Holtrop & Mennen's (1982) regression for a hull without bulb, 3 %.

    S = L (2T + B) sqrt(CM) (0.453 + 0.4425 CB - 0.2862 CM - 0.003467 B/T + 0.3696 CWP).
    """
    L, B, T, cb, cm, cwp = 106.61, 19.39, 6.0, 0.612, 0.993, 0.816
    s = (
        L
        * (2 * T + B)
        * np.sqrt(cm)
        * (0.453 + 0.4425 * cb - 0.2862 * cm - 0.003467 * B / T + 0.3696 * cwp)
    )
    assert case_hydrostatics["wetted_surface_m2"] == pytest.approx(s, rel=0.03)


def test_box_barge_hydrostatics():
    """Box barge L x B x T: V = LBT, Awp = LB, KB = T/2, BM_L = L^2 / (12 T) (exact)."""
    L, B, T = 100.0, 20.0, 5.0
    xs = np.linspace(0, L, 51)
    zs = np.linspace(0, T + 1, 13)
    x, z = np.meshgrid(xs, zs, indexing="ij")
    df = pd.DataFrame({"x_m": x.ravel(), "z_m": z.ravel(), "half_breadth_m": B / 2})
    hs = hydrostatics(hull_from_offsets(df, T, L))
    assert hs["volume_m3"] == pytest.approx(L * B * T, rel=1e-9)
    assert hs["waterplane_area_m2"] == pytest.approx(L * B, rel=1e-9)
    assert hs["kb_m"] == pytest.approx(T / 2, rel=1e-6)
    assert hs["bm_l_m"] == pytest.approx(L**2 / (12 * T), rel=1e-3)
    assert hs["lcb_from_ap_m"] == pytest.approx(L / 2)
    assert hs["wetted_surface_m2"] == pytest.approx(L * (B + 2 * T), rel=1e-9)


@pytest.mark.parametrize(
    "variant, volume", [("I", 0.0946), ("II", 0.1892), ("III", 0.0780), ("IV", 0.1560)]
)
def test_wigley_offsets_volume(reference, variant, volume):
    """Wigley hulls from the reference offsets vs Journee (1992) displacements, within 1 %."""
    off = pd.read_csv(reference / "hydro/validation/wigley_journee_offsets.csv", comment="#")
    o = off[off.hull == variant]
    t = 0.1875
    df = pd.DataFrame({"x_m": o.x + 1.5, "z_m": t - o.z, "half_breadth_m": o.y})
    hs = hydrostatics(hull_from_offsets(df, t, 3.0))
    # 21 stations x 11 waterlines: trapezoid rule, hence 1 %
    assert hs["volume_m3"] == pytest.approx(volume, rel=0.01)


def test_wigley_analytic_matches_reference_offsets(reference):
    """The package's analytic Wigley offsets equal the reference table (computed independently)."""
    off = pd.read_csv(reference / "hydro/validation/wigley_journee_offsets.csv", comment="#")
    for variant in ("I", "III"):
        o = off[off.hull == variant]
        ours = wigley_offsets(3.0, 0.3, 0.1875, variant, n_x=21, n_z=11)
        mine = ours.assign(z_below=0.1875 - ours.z_m, x_mid=ours.x_m - 1.5)
        y_ref = o.sort_values(["x", "z"]).y.to_numpy()
        y_our = mine.sort_values(["x_mid", "z_below"]).half_breadth_m.to_numpy()
        np.testing.assert_allclose(y_our, y_ref, atol=2e-6)


def test_lewis_contour_area_and_circle():
    """Lewis forms: a circle for H = 1, sigma = pi/4; the contour encloses the requested area."""
    f = lewis_form([1.0], [1.0], [np.pi / 2])
    assert f.a1[0] == pytest.approx(0.0, abs=1e-12)
    assert f.a3[0] == pytest.approx(0.0, abs=1e-12)
    b, t = np.array([9.7, 5.0, 3.0]), np.array([6.0, 6.0, 6.0])
    sigma = np.array([0.95, 0.7, 0.6])
    f = lewis_form(b, t, sigma * 2 * b * t)
    th = np.linspace(0, np.pi / 2, 4001)
    xh, yd = lewis_contour(f, th)
    area = 2 * np.trapezoid(yd, xh, axis=-1)
    np.testing.assert_allclose(area, sigma * 2 * b * t, rtol=1e-4)
    np.testing.assert_allclose(xh[:, -1], b, rtol=1e-12)  # waterline half-beam
    np.testing.assert_allclose(yd[:, 0], t, rtol=1e-12)  # keel depth


def test_read_offsets_errors(tmp_path):
    """Missing columns or files are a one-line UserInputError naming the file."""
    p = tmp_path / "bad.csv"
    p.write_text("x_m,z_m\n0,0\n")
    with pytest.raises(UserInputError, match="half_breadth_m"):
        read_offsets(p)
    with pytest.raises(UserInputError, match="not found"):
        read_offsets(tmp_path / "nope.csv")


def test_offsets_file_in_ship_config(tmp_path, cargo_yaml):
    """A ship config naming an offsets CSV (relative path) gets its hull from the file: a box
    barge 100 x 20 x 5 m has V = 10000 m3 and Awp = 2000 m2."""
    import yaml

    xs = np.linspace(0, 100, 41)
    zs = np.linspace(0, 6, 7)
    x, z = np.meshgrid(xs, zs, indexing="ij")
    pd.DataFrame({"x_m": x.ravel(), "z_m": z.ravel(), "half_breadth_m": 10.0}).to_csv(
        tmp_path / "barge.csv", index=False
    )
    data = yaml.safe_load(cargo_yaml.read_text())
    data["hull"].update(
        lpp_m=100.0, lwl_m=100.0, beam_m=20.0, draught_m=5.0, offsets_file="barge.csv"
    )
    data.pop("foils")
    path = tmp_path / "barge.yaml"
    path.write_text(yaml.safe_dump(data))
    ship = load_ship(path)
    hs = hydrostatics(hull_from_config(ship.hull, ship.name))
    assert hs["volume_m3"] == pytest.approx(10000.0, rel=1e-9)
    assert hs["waterplane_area_m2"] == pytest.approx(2000.0, rel=1e-9)


def test_offsets_from_stations_puts_stations_on_common_waterlines():
    """Station-by-station section points (as a lines plan gives them) on common waterlines: a
    box section given by its corners comes out at its full half-breadth at every waterline
    from its lowest point up, and 0 below a raised keel point (linear interpolation, the
    geometry of a straight side)."""
    import pandas as pd

    from wavefoil_routes.ship.hull import OFFSETS_COLUMNS, offsets_from_stations

    points = pd.DataFrame({
        "station": [1, 1, 2, 2, 2],
        "x_m": [10.0, 10.0, 0.0, 0.0, 0.0],
        "z_m": [0.0, 6.0, 1.0, 3.0, 5.0],
        "y_m": [4.0, 4.0, 0.0, 2.0, 2.0],
    })  # fmt: skip
    zs = np.array([0.0, 0.5, 2.0, 4.0, 6.0])
    out = offsets_from_stations(points, zs)
    assert tuple(out.columns) == OFFSETS_COLUMNS
    box = out[out.x_m == 10.0]
    np.testing.assert_array_equal(box.half_breadth_m, 4.0)
    v = out[out.x_m == 0.0].set_index("z_m").half_breadth_m
    assert v[0.0] == 0.0 and v[0.5] == 0.0  # below the station's lowest point
    assert v[2.0] == 1.0 and v[4.0] == 2.0 and v[6.0] == 2.0  # straight flank, held at the top
