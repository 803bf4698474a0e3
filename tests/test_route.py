"""Route geometry against independent numbers.

References
----------
* Vincenty, T. (1975), "Direct and inverse solutions of geodesics on the ellipsoid with
  application of nested equations", Survey Review 23(176), 88-93: the inverse formula below is
  written from that paper, independently of pyproj (which uses Karney's algorithm).
* Route lengths 632 nmi (A) and 407 nmi (B) as great circles: ../shared/reference/metocean/
  CLIMATE.md (a spherical great circle; the WGS84 geodesic is slightly longer).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from wavefoil_routes.config import RouteConfig, load_routes
from wavefoil_routes.errors import UserInputError
from wavefoil_routes.geodesy import Route

NMI = 1852.0
A_POINTS = [(59.4841, -2.4390), (63.7457, -22.8531)]
B_POINTS = [(43.1384, -9.5786), (49.1788, -5.1311)]


def vincenty_inverse(lat1, lon1, lat2, lon2):
    """Vincenty (1975) inverse on WGS84: distance [m], initial and final azimuth [deg]."""
    a, f = 6378137.0, 1 / 298.257223563
    b = a * (1 - f)
    u1 = math.atan((1 - f) * math.tan(math.radians(lat1)))
    u2 = math.atan((1 - f) * math.tan(math.radians(lat2)))
    big_l = math.radians(lon2 - lon1)
    lam = big_l
    for _ in range(200):
        sl, cl = math.sin(lam), math.cos(lam)
        sin_s = math.hypot(
            math.cos(u2) * sl, math.cos(u1) * math.sin(u2) - math.sin(u1) * math.cos(u2) * cl
        )
        cos_s = math.sin(u1) * math.sin(u2) + math.cos(u1) * math.cos(u2) * cl
        sigma = math.atan2(sin_s, cos_s)
        sin_al = math.cos(u1) * math.cos(u2) * sl / sin_s
        cos2_al = 1 - sin_al**2
        cos_2sm = cos_s - 2 * math.sin(u1) * math.sin(u2) / cos2_al
        c = f / 16 * cos2_al * (4 + f * (4 - 3 * cos2_al))
        lam_new = big_l + (1 - c) * f * sin_al * (
            sigma + c * sin_s * (cos_2sm + c * cos_s * (-1 + 2 * cos_2sm**2))
        )
        if abs(lam_new - lam) < 1e-13:
            lam = lam_new
            break
        lam = lam_new
    u_sq = cos2_al * (a**2 - b**2) / b**2
    k1 = 1 + u_sq / 16384 * (4096 + u_sq * (-768 + u_sq * (320 - 175 * u_sq)))
    k2 = u_sq / 1024 * (256 + u_sq * (-128 + u_sq * (74 - 47 * u_sq)))
    d_sigma = (
        k2
        * sin_s
        * (
            cos_2sm
            + k2
            / 4
            * (
                cos_s * (-1 + 2 * cos_2sm**2)
                - k2 / 6 * cos_2sm * (-3 + 4 * sin_s**2) * (-3 + 4 * cos_2sm**2)
            )
        )
    )
    s = b * k1 * (sigma - d_sigma)
    sl, cl = math.sin(lam), math.cos(lam)
    az1 = math.degrees(
        math.atan2(
            math.cos(u2) * sl, math.cos(u1) * math.sin(u2) - math.sin(u1) * math.cos(u2) * cl
        )
    )
    az2 = math.degrees(
        math.atan2(
            math.cos(u1) * sl, -math.sin(u1) * math.cos(u2) + math.cos(u1) * math.sin(u2) * cl
        )
    )
    return s, az1 % 360, az2 % 360


def haversine_m(lat1, lon1, lat2, lon2, r=6371008.8):
    """Great-circle distance on a sphere of mean radius r (IUGG). [m]"""
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dp, dl = p2 - p1, np.radians(np.asarray(lon2) - np.asarray(lon1))
    h = np.sin(dp / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dl / 2) ** 2
    return 2 * r * np.arcsin(np.sqrt(h))


@pytest.mark.parametrize("pts", [A_POINTS, B_POINTS])
def test_length_matches_vincenty(pts):
    """Route length equals Vincenty's inverse distance on WGS84 to 1 mm."""
    route = Route.from_points(pts)
    s, _, _ = vincenty_inverse(*pts[0], *pts[1])
    assert route.length_m == pytest.approx(s, abs=1e-3)


@pytest.mark.parametrize("pts, nmi", [(A_POINTS, 632.0), (B_POINTS, 407.0)])
def test_length_matches_climate_md(pts, nmi):
    """CLIMATE.md gives 632 / 407 nmi (spherical great circle, whole nmi): the spherical length
    agrees to 1 nmi, the ellipsoidal one within 0.6 %."""
    route = Route.from_points(pts)
    sphere = haversine_m(*pts[0], *pts[1]) / NMI
    assert abs(sphere - nmi) <= 1.0
    assert route.length_m / NMI == pytest.approx(nmi, rel=6e-3)


def test_configured_routes(configs):
    """configs/routes.yaml builds routes of the Table 3 lengths in both directions."""
    routes = load_routes(configs / "routes.yaml").routes
    fwd = Route.from_config(routes["A"], "forward")
    rev = Route.from_config(routes["A"], "reverse")
    assert fwd.points[0] == pytest.approx(A_POINTS[0])
    assert rev.points[0] == pytest.approx(A_POINTS[1])
    assert fwd.length_m == pytest.approx(rev.length_m, rel=1e-12)
    with pytest.raises(UserInputError):
        Route.from_config(routes["A"], "sideways")


@pytest.mark.parametrize("pts", [A_POINTS, B_POINTS])
def test_positions_lie_on_the_geodesic(pts):
    """A point at distance d from the start is at Vincenty distance d from the start and
    L - d from the end, with the start course equal to Vincenty's initial azimuth and the end
    course equal to its final azimuth."""
    route = Route.from_points(pts)
    d = np.array([0.0, 0.1, 0.37, 0.5, 0.81, 1.0]) * route.length_m
    lat, lon, course = route.position(d)
    for di, la, lo in zip(d[1:-1], lat[1:-1], lon[1:-1], strict=True):
        s0, _, _ = vincenty_inverse(*pts[0], la, lo)
        s1, _, _ = vincenty_inverse(la, lo, *pts[1])
        assert s0 == pytest.approx(di, abs=1e-3)
        assert s1 == pytest.approx(route.length_m - di, abs=1e-3)
    _, az1, az2 = vincenty_inverse(*pts[0], *pts[1])
    assert np.degrees(course[0]) == pytest.approx(az1, abs=1e-7)
    assert np.degrees(course[-1]) == pytest.approx(az2, abs=1e-7)
    assert lat[-1] == pytest.approx(pts[1][0], abs=1e-9)
    assert lon[-1] == pytest.approx(pts[1][1], abs=1e-9)
    assert np.all((course >= 0) & (course < 2 * np.pi))


def test_reverse_is_forward_reversed():
    """reverse.position(L - d) is forward.position(d) with the course turned by pi."""
    cfg = RouteConfig(points=A_POINTS)
    fwd, rev = Route.from_config(cfg, "forward"), Route.from_config(cfg, "reverse")
    d = np.linspace(0, fwd.length_m, 37)
    la1, lo1, c1 = fwd.position(d)
    la2, lo2, c2 = rev.position(rev.length_m - d)
    np.testing.assert_allclose(la1, la2, atol=1e-9)
    np.testing.assert_allclose(lo1, lo2, atol=1e-9)
    turned = np.mod(c2 - c1, 2 * np.pi)
    np.testing.assert_allclose(turned, np.pi, atol=1e-9)


def test_waypoints_and_shapes():
    """Through a waypoint, the length is the sum of the two legs' Vincenty distances, the
    waypoint is reached at the first leg's length, and any input shape is kept."""
    pts = [(43.1384, -9.5786), (46.0, -8.0), (49.1788, -5.1311)]
    route = Route.from_points(pts)
    s1, _, _ = vincenty_inverse(*pts[0], *pts[1])
    s2, _, _ = vincenty_inverse(*pts[1], *pts[2])
    assert route.length_m == pytest.approx(s1 + s2, abs=2e-3)
    lat, lon, _ = route.position(s1)
    assert (float(lat), float(lon)) == pytest.approx(pts[1], abs=1e-9)
    d = np.linspace(0, route.length_m, 12).reshape(3, 4)
    lat, lon, course = route.position(d)
    assert lat.shape == lon.shape == course.shape == (3, 4)


def test_sample_and_errors():
    """sample() spans start to end with spacing no larger than asked; bad input is an error."""
    route = Route.from_points(B_POINTS)
    dist, lat, lon, _ = route.sample(spacing_m=10_000.0)
    assert dist[0] == 0 and dist[-1] == pytest.approx(route.length_m)
    assert np.max(np.diff(dist)) <= 10_000.0
    assert len(route.sample(n=5)[0]) == 5
    with pytest.raises(UserInputError):
        route.position(route.length_m * 1.01)
    with pytest.raises(UserInputError):
        route.sample()


def test_compiled_positions_are_pyprojs_to_the_bit(configs):
    """Positions through the legs' geodesic lines set up once (``_geodesic.py``, PROJ's
    ``geod_lineinit`` and ``geod_genposition``) equal ``pyproj.Geod.fwd`` bit for bit, on the
    configured routes both ways and on a random many-leg route, at the ends and leg joins too;
    a route sent to another process sets its lines up again."""
    import pickle

    routes = [
        Route.from_config(cfg, d)
        for cfg in load_routes(configs / "routes.yaml").routes.values()
        for d in ("forward", "reverse")
    ]
    rng = np.random.default_rng(4)
    pts = np.column_stack([rng.uniform(-70, 70, 9), rng.uniform(-180, 180, 9)])
    routes.append(Route.from_points(pts, "random"))
    for r in routes:
        if r._geodesic_lines() is None:
            pytest.skip("PROJ's geodesic functions are not reachable on this platform")
        d = np.concatenate([rng.uniform(0, r.length_m, 5000), [0.0, r.length_m],
                            r._leg_start_m, np.cumsum(r.leg_lengths_m)])  # fmt: skip
        got = r.position(d)
        r._lines[:] = [None]  # the pyproj path
        ref = r.position(d)
        r._lines.clear()
        for g, e in zip(got, ref, strict=True):
            np.testing.assert_array_equal(g, e)
        again = pickle.loads(pickle.dumps(r))
        for g, e in zip(again.position(d), ref, strict=True):
            np.testing.assert_array_equal(g, e)
