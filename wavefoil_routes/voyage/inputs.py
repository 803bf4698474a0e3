"""Inputs of the voyage simulation: rules, variants, and the protocols of the models it calls.

The marcher (:mod:`.march`) sees the world only through these: a :class:`Route`, a
:class:`SeaStateSampler`, the performance tables (:class:`TableLookup`, optionally
:class:`GriddedTables`) and the :class:`ShipPhysics` of one ship. Everything is SI (m, s, N, W,
rad); times are seconds since the Unix epoch (UTC) as float.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ..config import ShipConfig, StudyConfig

__all__ = [
    "VoyageRules",
    "FoilVariant",
    "Route",
    "SeaStateSampler",
    "TableLookup",
    "SpeedProfiles",
    "GriddedTables",
    "speed_profiles",
    "profile_maker",
    "ShipPhysics",
]


@dataclass(frozen=True)
class VoyageRules:
    """Limits and step of the voyage simulation (the route study's section 4.1).

    Attributes
    ----------
    retraction_hs_m : float
        Foils are retracted above this significant wave height. [m]
    abort_hs_m : float
        A voyage meeting a higher significant wave height is aborted and redrawn. [m]
    tp_range_s : tuple of float
        A voyage meeting a peak period outside ``[lo, hi]`` is aborted and redrawn. [s]
    time_step_s : float
        Marching time step (the last step of a voyage is shorter). [s]
    max_attempts_factor : float
        A unit of ``n`` voyages stops with an error after ``n * max_attempts_factor`` draws. [-]
    max_duration_factor : float
        A voyage longer than this many times its calm-water duration at the speed reached in
        its first step is a model failure (a ship that cannot make way). [-]
    """

    retraction_hs_m: float = 6.0
    abort_hs_m: float = 8.0
    tp_range_s: tuple[float, float] = (3.0, 22.0)
    time_step_s: float = 1800.0
    max_attempts_factor: float = 5.0
    max_duration_factor: float = 50.0

    def __post_init__(self) -> None:
        if not self.time_step_s > 0:
            raise ValueError(f"time_step_s must be > 0 (got {self.time_step_s})")
        if self.retraction_hs_m > self.abort_hs_m:
            raise ValueError("retraction_hs_m is above abort_hs_m")
        if not self.tp_range_s[0] < self.tp_range_s[1]:
            raise ValueError(f"tp_range_s {self.tp_range_s} is not increasing")

    @classmethod
    def from_study(cls, study: StudyConfig) -> VoyageRules:
        """The rules of a study config (``time_step_min`` converted to seconds)."""
        return cls(
            retraction_hs_m=study.retraction_hs_m,
            abort_hs_m=study.abort_hs_m,
            tp_range_s=(float(study.tp_range_s[0]), float(study.tp_range_s[1])),
            time_step_s=60.0 * study.time_step_min,
            max_attempts_factor=study.max_attempts_factor,
        )


@dataclass(frozen=True)
class FoilVariant:
    """How the ship with foils is modelled: thrust model, and whether the thrust is zeroed.

    ``zero_thrust=True`` keeps the motion damping of the foils (``added_resistance_foils_n``)
    but sets ``T_foils = 0`` (the route study's Table 5). ``tables``: the foil ship's own
    performance tables (its thrust, added resistance with foils and emergence), when they are
    not the march's; the ship without foils (its speed and added resistance) always sails on the
    march's tables, so foil ships of other foils can share its march (an ensemble's members).
    """

    thrust_model: str
    zero_thrust: bool = False
    tables: TableLookup | None = field(default=None, repr=False)


class Route(Protocol):
    """A route sailed in one direction (geodesy.py ``Route``)."""

    length_m: float

    def position(self, distance_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Latitude [deg], longitude [deg] and course [rad, true] at a distance along. [m]"""


class SeaStateSampler(Protocol):
    """Sea state and wind at positions and times, one value per voyage.

    Returns a mapping with ``hs`` [m], ``tp`` [s], ``wave_dir_from`` [deg true, coming from],
    ``wind_speed`` [m/s] and ``wind_dir_from`` [deg true, coming from], each the shape of the
    inputs.
    """

    def __call__(
        self, lat_deg: np.ndarray, lon_deg: np.ndarray, time_s: np.ndarray
    ) -> Mapping[str, np.ndarray]: ...


class TableLookup(Protocol):
    """Performance tables (tables/ ``PerformanceTables``).

    ``lookup`` returns ``foil_thrust_n``, ``added_resistance_n`` (no foils),
    ``added_resistance_foils_n`` and ``emerged_time_frac``, each the shape of the inputs.
    """

    def lookup(
        self,
        hs_m: np.ndarray,
        tp_s: np.ndarray,
        heading_rad: np.ndarray,
        speed_m_s: np.ndarray,
        thrust_model: str,
    ) -> Mapping[str, np.ndarray]: ...


class SpeedProfiles(Protocol):
    """Table values of a batch of sea states as functions of speed (tables/ ``SpeedProfiles``).

    ``at(name, speed_m_s, thrust_model)`` is the ``lookup`` output ``name`` at one speed per sea
    state of the batch; ``thrust_model`` matters for ``foil_thrust_n`` only.
    """

    def at(
        self, name: str, speed_m_s: np.ndarray, thrust_model: str | None = None
    ) -> np.ndarray: ...


@runtime_checkable
class GriddedTables(TableLookup, Protocol):
    """Tables on a finite grid that say what they cover (tables/ ``PerformanceTables``).

    ``speed_profiles`` gives the table values of a batch of sea states as functions of speed;
    the marcher evaluates them once per time step instead of a look-up inside every iteration
    of the speed search (the numbers are those of ``lookup``). ``coverage`` is the SI range of
    every axis (``hs_m``, ``tp_s``, ``heading_rad``, ``speed_m_s``); ``check_covers`` and
    ``check_thrust_models`` raise a ``ConfigError`` for a study the tables cannot serve.
    """

    @property
    def coverage(self) -> Mapping[str, tuple[float, float]]: ...

    def speed_profiles(
        self,
        hs_m: np.ndarray,
        tp_s: np.ndarray,
        heading_rad: np.ndarray,
        thrust_models: Sequence[str],
    ) -> SpeedProfiles: ...

    def check_covers(self, axis: str, lo: float, hi: float, key: str) -> None: ...

    def check_thrust_models(self, models: Sequence[str]) -> None: ...


@dataclass(frozen=True)
class _LookupProfiles:
    """Speed profiles of tables that only offer ``lookup``: one look-up per call."""

    tables: TableLookup
    hs_m: np.ndarray
    tp_s: np.ndarray
    heading_rad: np.ndarray
    default_model: str

    def at(self, name: str, speed_m_s: np.ndarray, thrust_model: str | None = None) -> np.ndarray:
        model = thrust_model or self.default_model
        out = self.tables.lookup(self.hs_m, self.tp_s, self.heading_rad, speed_m_s, model)
        return np.asarray(out[name], dtype=float)


def speed_profiles(
    tables: TableLookup,
    hs_m: np.ndarray,
    tp_s: np.ndarray,
    heading_rad: np.ndarray,
    thrust_models: Sequence[str],
) -> SpeedProfiles:
    """The speed profiles of a batch of sea states, from any :class:`TableLookup`.

    :meth:`GriddedTables.speed_profiles` where the tables have it, else direct look-ups (the
    fields that do not depend on the thrust model are looked up with the first model).
    """
    return profile_maker(tables)(hs_m, tp_s, heading_rad, thrust_models)


def profile_maker(tables: TableLookup) -> Callable[..., SpeedProfiles]:
    """:func:`speed_profiles` bound to one set of tables, so that the protocol check (which
    evaluates the tables' properties, ``coverage`` included) runs once, not every time step."""
    if isinstance(tables, GriddedTables):
        return tables.speed_profiles

    def lookup_profiles(hs_m, tp_s, heading_rad, thrust_models):
        return _LookupProfiles(tables, hs_m, tp_s, heading_rad, thrust_models[0])

    return lookup_profiles


@dataclass(frozen=True)
class ShipPhysics:
    """The ship-level models the marcher calls, bound to one ship.

    Built by :meth:`from_ship` from the package's ship models; tests may build one from
    analytic functions.

    Attributes
    ----------
    calm_resistance : callable
        ``R_T(V)`` [m/s] -> [N].
    wind_resistance : callable
        ``dR_wind(V, course_rad, wind_speed_m_s, wind_dir_from_rad)`` -> [N].
    speed_for_power : callable
        ``speed_for_power(P_B, resistance_fn, eta_d, eta_s, v_max_m_s)`` -> V [m/s].
    eta_d, eta_s : float
        Propulsive and transmission efficiency (eta_Dw = eta_D, as in the route study). [-]
    v_max_m_s : float
        Upper end of the speed search bracket. [m/s]
    kernel : tuple of float, optional
        The same calm-water and wind models as numbers for the compiled speed solve
        (``voyage._march_kernel.ship_kernel``); None (models without a compiled form, or
        physics built from other functions): the march solves with ``speed_for_power``.
    """

    calm_resistance: Callable[[np.ndarray], np.ndarray]
    wind_resistance: Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]
    speed_for_power: Callable[..., np.ndarray]
    eta_d: float
    eta_s: float
    v_max_m_s: float = 12.0
    kernel: tuple[float, ...] | None = field(default=None, compare=False, repr=False)

    @classmethod
    def from_ship(cls, ship: ShipConfig, v_max_m_s: float | None = None) -> ShipPhysics:
        """Bind the package's resistance, wind and power models to a ship config.

        ``v_max_m_s`` defaults to the speed at Froude number 0.45 on Lpp, far above any speed a
        displacement ship reaches at its installed power, or the last speed of a tabulated
        resistance curve if lower. The study clips it further to the tables' speed range.
        """
        from ..constants import G
        from ..ship.resistance import (
            calm_water_resistance,
            calm_water_speed_limit,
            speed_for_power,
        )
        from ..ship.wind import wind_resistance
        from ._march_kernel import ship_kernel

        propulsion = ship.require("propulsion", "brake power")
        if v_max_m_s is None:
            v_max_m_s = 0.45 * float(np.sqrt(G * ship.hull.lpp_m))
            v_max_m_s = min(v_max_m_s, float(calm_water_speed_limit(ship)))

        def calm(v: np.ndarray) -> np.ndarray:
            return calm_water_resistance(ship, v)

        def wind(v, course, ws, wd) -> np.ndarray:
            return wind_resistance(ship, v, course, ws, wd)

        return cls(
            calm_resistance=calm,
            wind_resistance=wind,
            speed_for_power=speed_for_power,
            eta_d=propulsion.eta_d,
            eta_s=propulsion.eta_s,
            v_max_m_s=v_max_m_s,
            kernel=ship_kernel(ship),
        )
