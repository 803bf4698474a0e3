"""Mean foil thrust per sea state, models 1 (quasi-static) and 2 (Leishman-Beddoes), one-way.

One *case* is a (Tp, heading, speed) with a batch of significant wave heights: the unit-Hs
kinematic series of :mod:`wavefoil_routes.foil.kinematics` are streamed chunk by chunk, scaled to
every Hs, and reduced without storing histories. Model 2 runs through
:func:`wavefoil_routes.foil.leishman_beddoes.leishman_beddoes_stats` (its state carried from
chunk to chunk); model 1, which has no memory, is evaluated inside the kinematics kernel from a
0.01-deg table of :func:`wavefoil_routes.foil.quasi_static.quasi_static` (tested equal to
``quasi_static_stats`` on the same series). Per Hs:

* ``foil_thrust_n``: time-mean chordwise force of all sections, both foils, along the ship's x
  axis, ``sum_s 1/2 rho ds_s mean(U^2 c cc)`` (with a pitch setting ``theta_f`` the normal force
  adds ``-sin(theta_f) n_z`` of itself) [N];
* ``emerged_time_frac``: fraction of the steps with any section out of water [-];
* ``aoa_mean_rad``, ``aoa_std_rad``, ``aoa_abs_max_rad``: angle of attack over the wetted steps
  of all sections [rad];
* ``heave_std_m``, ``pitch_std_rad``: standard deviation of the ship's heave and pitch [m, rad].

Realisations (:func:`case_components`): by default one per case, periodic on its record
(encounter frequencies on the record's harmonics, so its second moments are exact whatever the
seed); the record may be split into ``n_realisations`` independent realisations (children
``SeedSequence.spawn`` of the sea state's seed), each periodic on its own part and starting the
dynamic-stall state afresh.

Time base of a case (deterministic in the case's values, so any sub-grid reproduces it):
``dt = min(max_step_s, T_e / steps_per_encounter_period, max_semichords_per_step c_min /
(2 (U + 2 m/s)))`` with ``T_e`` the shortest encounter period of the components up to 2.5
omega_p, and a record of ``max(record_min_s, record_peak_periods T_ref)`` with ``T_ref = Tp``
by default; ``record_encounter_cap`` > 1 lets ``T_ref`` be the encounter period of the spectral
peak, up to that many Tp (long in following seas at speed; with the periodic realisation the
accuracy does not need it, docs/tables.md section 5).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from ..config import TablesConfig
from ..constants import RHO_WATER, G
from ..errors import NotImplementedPhysicsError
from ..foil.kinematics import (
    SectionKinematicsGeometry,
    UnitSeriesGenerator,
    inflow,
    unit_coefficients,
)
from ..registry import LEISHMAN_BEDDOES, QUASI_STATIC, THRUST_MODELS
from ..seastate.realisation import (
    WaveComponents,
    pm_components,
    pm_components_periodic,
    sea_state_seed,
)
from .lookup import fold_heading

__all__ = [
    "FoilModelSpec",
    "time_base",
    "case_components",
    "series_generator",
    "case_thrust",
    "CHUNK_STEPS",
    "U_ORBITAL_REF_M_S",
]

#: Steps per streamed chunk (fixed: the result must not depend on it, and it does not).
CHUNK_STEPS = 4096
#: Orbital-velocity allowance added to the ship speed when sizing the semichord step. [m/s]
U_ORBITAL_REF_M_S = 2.0

RaoFunction = Callable[[NDArray, NDArray], tuple[NDArray, NDArray]]


@dataclass(frozen=True)
class FoilModelSpec:
    """The foil section and force-model options shared by every case of a ship."""

    section: str = "naca0015"
    reynolds_number: float | None = None
    constants: dict | None = None
    water_density_kg_m3: float = RHO_WATER
    unsteady_lift: str = "lifting-line"
    large_angle: str = "static"


def time_base(
    tp_s: float, heading_rad: float, speed_m_s: float, chord_min_m: float, settings: TablesConfig
) -> tuple[float, int]:
    """Time step and number of steps of a case (see the module docstring).

    Returns
    -------
    dt_s : float
        Time step. [s]
    n_steps : int
        Number of steps of the record. [-]
    """
    wp = 2 * np.pi / tp_s
    w = wp * np.linspace(settings.omega_lo_frac, min(2.5, settings.omega_hi_frac), 64)
    we = np.abs(w - w**2 / G * speed_m_s * np.cos(heading_rad)).max()
    dt = min(
        settings.max_step_s,
        2 * np.pi / (we * settings.steps_per_encounter_period),
        settings.max_semichords_per_step * chord_min_m / (2 * (speed_m_s + U_ORBITAL_REF_M_S)),
    )
    wep = abs(wp - wp**2 / G * speed_m_s * np.cos(heading_rad))  # encounter peak frequency
    t_ref = min(max(2 * np.pi / max(wep, 1e-12), tp_s), settings.record_encounter_cap * tp_s)
    record = max(settings.record_min_s, settings.record_peak_periods * t_ref)
    return float(dt), int(math.ceil(record / dt))


def case_components(
    tp_s: float, heading_rad: float, speed_m_s: float, record_s: float, settings: TablesConfig
) -> list[WaveComponents]:
    """Unit-Hs wave components of each of a case's ``n_realisations`` realisations.

    ``settings.realisation`` ``"periodic"`` (long-crested only): encounter frequencies on the
    harmonics of the realisation's record ``record_s``
    (:func:`~wavefoil_routes.seastate.realisation.pm_components_periodic`); ``"random-frequency"``:
    one random frequency per logarithmic bin of absolute frequency
    (:func:`~wavefoil_routes.seastate.realisation.pm_components`). Seeds are the children of the
    sea state's seed (:func:`~wavefoil_routes.seastate.realisation.sea_state_seed`).
    """
    seeds = sea_state_seed(settings.seed, tp_s, heading_rad, speed_m_s).spawn(
        settings.n_realisations
    )
    band = (settings.n_components, settings.omega_lo_frac, settings.omega_hi_frac)
    if settings.realisation == "periodic":
        return [
            pm_components_periodic(1.0, tp_s, heading_rad, speed_m_s, record_s, ss, *band)
            for ss in seeds
        ]
    comps = pm_components(
        1.0, tp_s, seeds, settings.n_components, settings.omega_lo_frac,
        settings.omega_hi_frac, settings.spreading_s,
    )  # fmt: skip
    return [
        WaveComponents(comps.omega[[r]], comps.amplitude[[r]], comps.phase[[r]], comps.dtheta[[r]])
        for r in range(len(seeds))
    ]


def series_generator(
    comps: WaveComponents,
    heading_rad: float,
    speed_m_s: float,
    geom: SectionKinematicsGeometry,
    rao: RaoFunction,
    dt_s: float,
    chunk: int,
) -> UnitSeriesGenerator:
    """The unit-Hs kinematic series of one realisation (``comps`` of one sea state, ``(1, n)``):
    RAOs with foils at each component's frequency and relative heading, the coefficients of
    :func:`~wavefoil_routes.foil.kinematics.unit_coefficients` at the components' encounter
    frequencies, evaluated ``chunk`` steps of ``dt_s`` at a time."""
    omega, beta = comps.omega[0], heading_rad + comps.dtheta[0]
    h3, h5 = rao(omega, fold_heading(beta))
    omega_e = comps.encounter(heading_rad, speed_m_s)[0]
    _, coef = unit_coefficients(
        omega, comps.amplitude[0], comps.phase[0], beta, speed_m_s, h3, h5, geom, omega_e
    )
    return UnitSeriesGenerator(omega_e, coef, dt_s, chunk)


@lru_cache(maxsize=8)
def _qs_table(section: str, aspect_ratio: float, reynolds_number: float | None):
    from ..foil.kinematics import quasi_static_table

    return quasi_static_table(section, aspect_ratio, reynolds_number)


def case_thrust(
    hs_m: NDArray,
    tp_s: float,
    heading_rad: float,
    speed_m_s: float,
    geom: SectionKinematicsGeometry,
    rao: RaoFunction,
    settings: TablesConfig,
    foil: FoilModelSpec = FoilModelSpec(),
    models: tuple[str, ...] = (QUASI_STATIC.name, LEISHMAN_BEDDOES.name),
) -> dict[str, NDArray]:
    """Mean thrust and kinematic statistics of one (Tp, heading, speed) for a batch of Hs.

    Parameters
    ----------
    hs_m
        Significant wave heights, ``(n_hs,)``. [m]
    tp_s
        Peak period. [s]
    heading_rad
        Mean relative wave heading (0 following, pi head seas). [rad]
    speed_m_s
        Ship speed. [m/s]
    geom
        Foil sections (both foils).
    rao
        ``rao(omega, beta) -> (heave, pitch)``: complex RAOs of the ship with foils at this speed
        for component frequencies [rad/s] and relative headings [rad] (arrays of one shape).
    settings
        Table settings (realisation, time base, emergence).
    foil
        Section and model options.
    models
        Thrust models to run (the one-way ones; model 3 is :mod:`.two_way`).

    Returns
    -------
    dict of numpy.ndarray
        ``foil_thrust_n`` as ``{model: (n_hs,)}`` and the statistics of the module docstring,
        each ``(n_hs,)``.
    """
    hs = np.atleast_1d(np.asarray(hs_m, dtype=float))
    beta0 = float(fold_heading(heading_rad))
    mirror = settings.spreading_s is None and abs(np.sin(beta0)) < 1e-9
    g = geom.take(np.flatnonzero(geom.y_m > 0), 2.0) if mirror else geom

    dt, n_steps = time_base(tp_s, beta0, speed_m_s, float(g.chord_m.min()), settings)
    n_real = settings.n_realisations
    steps_each = int(math.ceil(n_steps / n_real))
    ns, nh = g.size, hs.size
    nb = ns * nh
    chord = np.tile(g.chord_m, nh)
    acc = np.zeros((nb, 4))
    dry = np.zeros(nh)
    THRUST_MODELS.check_all(models)
    not_run = sorted(set(models) - {QUASI_STATIC.name, LEISHMAN_BEDDOES.name})
    if not_run:
        raise NotImplementedPhysicsError(f"thrust model(s) {not_run} are not run per sea state yet")
    run_lb, run_qs = LEISHMAN_BEDDOES.name in models, QUASI_STATIC.name in models
    qs = None
    if run_qs:
        cn_t, cc_t = _qs_table(foil.section, g.aspect_ratio, foil.reynolds_number)
        qs = (cn_t, cc_t, np.zeros((nb, 2)))
    lb_stats = None
    if run_lb:
        from ..foil.leishman_beddoes import LBState, leishman_beddoes_stats
    ship_sq = np.zeros(2)
    for comps in case_components(tp_s, beta0, speed_m_s, steps_each * dt, settings):
        gen = series_generator(comps, beta0, speed_m_s, g, rao, dt, min(CHUNK_STEPS, steps_each))
        lb_state = LBState.new(nb) if run_lb else None  # each realisation starts afresh
        n0 = 0
        while n0 < steps_each:
            n = min(CHUNK_STEPS, steps_each - n0)
            series = gen.chunk_at(n0, n)
            ship_sq += np.sum(series[:, -3:-1] ** 2, axis=0)
            alpha, uin, qrate, wet = inflow(
                series, hs, speed_m_s, g, settings.emergence_depth_m, acc, dry, qs
            )
            if run_lb:
                lb_stats = leishman_beddoes_stats(
                    alpha, uin, dt, chord, section=foil.section, aspect_ratio=g.aspect_ratio,
                    submerged=wet, pitch_rate_rad_s=qrate, constants=foil.constants,
                    state=lb_state, stats=lb_stats, reynolds_number=foil.reynolds_number,
                    unsteady_lift=foil.unsteady_lift, large_angle=foil.large_angle,
                )  # fmt: skip
            n0 += n
    n_steps = steps_each * n_real

    means = {}
    if run_lb:
        means[LEISHMAN_BEDDOES.name] = (lb_stats.mean_u2c_cc, lb_stats.mean_u2c_cn)
    if run_qs:
        means[QUASI_STATIC.name] = (qs[2][:, 0] / n_steps, qs[2][:, 1] / n_steps)
    th = g.pitch_setting_rad
    w = np.tile(g.weight * g.width_m, nh).reshape(nh, ns)
    nz = g.normal_z[None, :]
    out: dict = {"foil_thrust_n": {}}
    for m in models:
        fc = means[m][0].reshape(nh, ns)
        fn_ = means[m][1].reshape(nh, ns)
        fx = fc * np.cos(th) - fn_ * nz * np.sin(th)
        out["foil_thrust_n"][m] = 0.5 * foil.water_density_kg_m3 * np.sum(w * fx, axis=1)
    out["emerged_time_frac"] = dry / n_steps
    nwet = acc[:, 0].reshape(nh, ns).sum(axis=1)
    s1 = acc[:, 1].reshape(nh, ns).sum(axis=1)
    s2 = acc[:, 2].reshape(nh, ns).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(nwet > 0, s1 / nwet, 0.0)
        var = np.where(nwet > 0, s2 / nwet - mean**2, 0.0)
    out["aoa_mean_rad"] = mean
    out["aoa_std_rad"] = np.sqrt(np.maximum(var, 0.0))
    out["aoa_abs_max_rad"] = acc[:, 3].reshape(nh, ns).max(axis=1)
    unit_std = np.sqrt(ship_sq / n_steps)
    out["heave_std_m"] = hs * unit_std[0]
    out["pitch_std_rad"] = hs * unit_std[1]
    out["dt_s"] = dt
    out["n_steps"] = n_steps
    return out
