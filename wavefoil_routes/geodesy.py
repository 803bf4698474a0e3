"""Geodesy of routes: great-circle (geodesic) legs on the WGS84 ellipsoid through a route's points.

A :class:`Route` is built from a :class:`~wavefoil_routes.config.RouteConfig` and a direction.
``forward`` sails from the first point to the last (the route study's Table 3), ``reverse`` the
other way. Positions along the route are given by the distance sailed from the start, and every
function is vectorised over arrays of distances of any shape.

Courses are true directions of travel in radians, clockwise from north, in [0, 2 pi).

The geodesics are computed with :class:`pyproj.Geod` (Karney's algorithm), exact to the nanometre
on the ellipsoid. The route study calls its routes "great circle routes"; on the ellipsoid the
shortest path is the geodesic, which differs from a spherical great circle by under 0.5 % in
length on these routes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from pyproj import Geod

from .config import RouteConfig
from .errors import UserInputError

__all__ = ["Route", "WGS84"]

#: The ellipsoid of every route computation.
WGS84 = Geod(ellps="WGS84")


@dataclass(frozen=True)
class Route:
    """A route sailed in one direction: geodesic legs through ``points``.

    Parameters
    ----------
    points
        Waypoints in sailing order, (latitude, longitude) pairs. [deg N, deg E]
    name
        Label of the route and direction, e.g. ``"A forward"``.
    """

    points: tuple[tuple[float, float], ...]
    name: str = "route"
    _leg_start_m: np.ndarray = field(init=False, repr=False, compare=False)
    _leg_length_m: np.ndarray = field(init=False, repr=False, compare=False)
    _leg_azimuth_deg: np.ndarray = field(init=False, repr=False, compare=False)
    _lines: list = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
            raise UserInputError(f"route '{self.name}': needs at least two (lat, lon) points")
        lat, lon = pts[:, 0], pts[:, 1]
        az12, _, dist = WGS84.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
        dist = np.atleast_1d(np.asarray(dist, dtype=float))
        if np.any(dist <= 0):
            raise UserInputError(f"route '{self.name}': two consecutive points coincide")
        object.__setattr__(self, "_leg_length_m", dist)
        object.__setattr__(self, "_leg_start_m", np.concatenate([[0.0], np.cumsum(dist)[:-1]]))
        object.__setattr__(self, "_leg_azimuth_deg", np.atleast_1d(np.asarray(az12, float)))
        object.__setattr__(self, "_lines", [])  # the legs' geodesic lines, set up on first use

    # ----------------------------------------------------------------------------------------
    @classmethod
    def from_config(cls, cfg: RouteConfig, direction: str = "forward", name: str = "") -> Route:
        """A route from its config, sailed ``forward`` (first point to last) or ``reverse``.

        Parameters
        ----------
        cfg
            The route's config (points as [lat, lon] in degrees).
        direction
            ``"forward"`` or ``"reverse"``.
        name
            Label; default the config's forward/reverse name.
        """
        pts = [(float(a), float(b)) for a, b in cfg.points]
        if direction == "forward":
            label = name or cfg.forward_name
        elif direction == "reverse":
            pts = pts[::-1]
            label = name or cfg.reverse_name
        else:
            raise UserInputError(f"direction must be 'forward' or 'reverse' (got {direction!r})")
        return cls(tuple(pts), label)

    @classmethod
    def from_points(cls, points: Sequence[Sequence[float]], name: str = "route") -> Route:
        """A route through (lat, lon) points in degrees, in the order given."""
        return cls(tuple((float(a), float(b)) for a, b in points), name)

    def reversed(self) -> Route:
        """The same route sailed the other way."""
        return Route(self.points[::-1], f"{self.name} (reversed)")

    # ----------------------------------------------------------------------------------------
    @property
    def length_m(self) -> float:
        """Total length of the route along its geodesic legs. [m]"""
        return float(self._leg_length_m.sum())

    @property
    def leg_lengths_m(self) -> np.ndarray:
        """Length of each leg. [m]"""
        return self._leg_length_m.copy()

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(lat_min, lat_max, lon_min, lon_max) of the route, sampled every ~1 km. [deg]"""
        n = int(max(2, min(20_000, self.length_m / 1000.0)))
        _, lat, lon, _ = self.sample(n=n)
        return float(lat.min()), float(lat.max()), float(lon.min()), float(lon.max())

    def position(self, distance_m: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position and course after sailing ``distance_m`` from the start.

        Parameters
        ----------
        distance_m
            Distance sailed along the route, any shape, within [0, length_m]. [m]

        Returns
        -------
        lat_deg, lon_deg, course_rad
            Latitude [deg N], longitude [deg E, in (-180, 180]] and course (true direction of
            travel, clockwise from north, in [0, 2 pi)) [rad], each of the shape of
            ``distance_m``.
        """
        d = np.asarray(distance_m, dtype=float)
        shape = d.shape
        d = d.ravel()
        tol = 1e-6 * self.length_m + 1e-6
        if d.size and (
            not np.all(np.isfinite(d)) or d.min() < -tol or d.max() > self.length_m + tol
        ):
            raise UserInputError(
                f"route '{self.name}': distance outside 0 .. {self.length_m:.1f} m "
                f"(got {np.nanmin(d):.1f} .. {np.nanmax(d):.1f} m)"
            )
        d = np.clip(d, 0.0, self.length_m)
        leg = np.clip(
            np.searchsorted(self._leg_start_m, d, side="right") - 1, 0, len(self.points) - 2
        )
        along = np.minimum(d - self._leg_start_m[leg], self._leg_length_m[leg])
        lines = self._geodesic_lines()
        if lines is not None:  # pyproj's numbers, one compiled loop (_geodesic.py)
            from ._geodesic import positions

            lat, lon, back_az = positions(
                lines.fptr, lines.address, lines.stride, leg.astype(np.int64), along
            )
        else:
            pts = np.asarray(self.points, dtype=float)
            lon, lat, back_az = WGS84.fwd(
                pts[leg, 1], pts[leg, 0], self._leg_azimuth_deg[leg], along
            )
        course = np.deg2rad(np.mod(np.asarray(back_az, dtype=float) + 180.0, 360.0))
        course = np.where(course >= 2 * np.pi, course - 2 * np.pi, course)
        return (
            np.asarray(lat, dtype=float).reshape(shape),
            np.asarray(lon, dtype=float).reshape(shape),
            course.reshape(shape),
        )

    def _geodesic_lines(self):
        """The legs' lines for :func:`._geodesic.positions`, or None (then ``WGS84.fwd``)."""
        if not self._lines:
            from ._geodesic import lines_for

            pts = np.asarray(self.points, dtype=float)
            self._lines.append(
                lines_for(WGS84.a, WGS84.f, pts[:-1, 0], pts[:-1, 1], self._leg_azimuth_deg)
            )
        return self._lines[0]

    def sample(
        self, n: int | None = None, spacing_m: float | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Evenly spaced points from start to end (both included).

        Parameters
        ----------
        n
            Number of points (>= 2).
        spacing_m
            Largest spacing between points; the route is divided into equal parts no longer
            than this. [m] Give exactly one of ``n`` and ``spacing_m``.

        Returns
        -------
        distance_m, lat_deg, lon_deg, course_rad
            1-D arrays: distance from the start [m], latitude [deg], longitude [deg], course [rad].
        """
        if (n is None) == (spacing_m is None):
            raise UserInputError("Route.sample: give exactly one of n and spacing_m")
        if spacing_m is not None:
            if spacing_m <= 0:
                raise UserInputError(f"Route.sample: spacing_m must be > 0 (got {spacing_m})")
            n = int(np.ceil(self.length_m / spacing_m)) + 1
        if n < 2:
            raise UserInputError(f"Route.sample: n must be >= 2 (got {n})")
        dist = np.linspace(0.0, self.length_m, int(n))
        lat, lon, course = self.position(dist)
        return dist, lat, lon, course
