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
    "Block",
    "CaseInputs",
    "BLOCK_MODELS",
    "block_components",
    "record_plan",
    "batch_standard_error",
    "converged",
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


@dataclass(frozen=True)
class Block:
    """One batch of a case: an independent realisation, ``steps`` steps of ``dt_s``, run for the
    significant wave heights ``hs_m`` still active (not yet converged).

    What a thrust model's runner (:data:`BLOCK_MODELS`) is given; everything else of the case
    (heading, speed, geometry, RAOs, settings, foil options) is in ``case``.
    """

    case: CaseInputs
    index: int
    comps: WaveComponents
    dt_s: float
    steps: int
    hs_m: NDArray


@dataclass(frozen=True)
class CaseInputs:
    """The values of a (Tp, heading, speed) case shared by all its blocks."""

    tp_s: float
    heading_rad: float
    speed_m_s: float
    geom: SectionKinematicsGeometry
    rao: RaoFunction
    settings: TablesConfig
    foil: FoilModelSpec


def block_components(case: CaseInputs, k: int, record_s: float) -> WaveComponents:
    """Unit-Hs wave components of block ``k`` of a case: the ``k``-th child of the sea state's
    seed (:func:`~wavefoil_routes.seastate.realisation.sea_state_seed`), so block ``k`` is the
    same whatever the number of blocks, and blocks ``0 .. n - 1`` are the ``n_realisations``
    realisations of :func:`case_components`."""
    st = case.settings
    parent = sea_state_seed(st.seed, case.tp_s, case.heading_rad, case.speed_m_s)
    ss = np.random.SeedSequence(parent.entropy, spawn_key=(*parent.spawn_key, k))
    band = (st.n_components, st.omega_lo_frac, st.omega_hi_frac)
    if st.realisation == "periodic":
        return pm_components_periodic(
            1.0, case.tp_s, case.heading_rad, case.speed_m_s, record_s, ss, *band
        )
    return pm_components(1.0, case.tp_s, [ss], *band, st.spreading_s)


class _OneWayBlock:
    """Models 1 and 2 over one block (one-way: the kinematics do not depend on the foil
    forces, so the unit-Hs series of the block is synthesised once, scaled to every active Hs
    and streamed through the inflow kernel, which evaluates model 1, and L-B)."""

    MODELS = (QUASI_STATIC.name, LEISHMAN_BEDDOES.name)

    def __init__(self, block: Block, models: tuple[str, ...]):
        c = block.case
        g, hs, foil = c.geom, block.hs_m, c.foil
        ns, nh = g.size, hs.size
        nb = ns * nh
        self.nh, self.ns = nh, ns
        self.acc = np.zeros((nb, 4))
        self.dry = np.zeros(nh)
        self.ship_sq = np.zeros(2)
        qs = None
        if QUASI_STATIC.name in models:
            cn_t, cc_t = _qs_table(foil.section, g.aspect_ratio, foil.reynolds_number)
            qs = (cn_t, cc_t, np.zeros((nb, 2)))
        run_lb = LEISHMAN_BEDDOES.name in models
        lb_stats = None
        if run_lb:
            from ..foil.leishman_beddoes import LBState, leishman_beddoes_stats

            lb_state = LBState.new(nb)
            chord = np.tile(g.chord_m, nh)
        steps, dt = block.steps, block.dt_s
        gen = series_generator(
            block.comps, c.heading_rad, c.speed_m_s, g, c.rao, dt, min(CHUNK_STEPS, steps)
        )
        n0 = 0
        while n0 < steps:
            n = min(CHUNK_STEPS, steps - n0)
            series = gen.chunk_at(n0, n)
            self.ship_sq += np.sum(series[:, -3:-1] ** 2, axis=0)
            alpha, uin, qrate, wet = inflow(
                series, hs, c.speed_m_s, g, c.settings.emergence_depth_m, self.acc, self.dry, qs
            )
            if run_lb:
                lb_stats = leishman_beddoes_stats(
                    alpha, uin, dt, chord, section=foil.section, aspect_ratio=g.aspect_ratio,
                    submerged=wet, pitch_rate_rad_s=qrate, constants=foil.constants,
                    state=lb_state, stats=lb_stats, reynolds_number=foil.reynolds_number,
                    unsteady_lift=foil.unsteady_lift, large_angle=foil.large_angle,
                )  # fmt: skip
            n0 += n
        self.means = {}
        if run_lb:
            self.means[LEISHMAN_BEDDOES.name] = (lb_stats.mean_u2c_cc, lb_stats.mean_u2c_cn)
        if qs is not None:
            self.means[QUASI_STATIC.name] = (qs[2][:, 0] / steps, qs[2][:, 1] / steps)

    def thrust_n(self, block: Block, model: str) -> NDArray:
        """Block-mean thrust of ``model`` per active Hs. [N]"""
        g, foil = block.case.geom, block.case.foil
        th = g.pitch_setting_rad
        w = np.tile(g.weight * g.width_m, self.nh).reshape(self.nh, self.ns)
        fc = self.means[model][0].reshape(self.nh, self.ns)
        fn_ = self.means[model][1].reshape(self.nh, self.ns)
        fx = fc * np.cos(th) - fn_ * g.normal_z[None, :] * np.sin(th)
        return 0.5 * foil.water_density_kg_m3 * np.sum(w * fx, axis=1)


#: Thrust models that run their own simulation per block: ``name -> runner(block) -> (n_hs,)``
#: block-mean thrust [N] of the active Hs of ``block`` (:class:`Block`). A model whose
#: kinematics depend on its forces (two-way) plugs in here; models 1 and 2 share the one-way
#: pass of :class:`_OneWayBlock` instead.
BLOCK_MODELS: dict[str, Callable[[Block], NDArray]] = {}


def record_plan(
    tp_s: float, heading_rad: float, speed_m_s: float, chord_min_m: float, settings: TablesConfig
) -> tuple[float, int, int, int]:
    """Time step, steps per batch, and the least and most batches of a case.

    The shortest record (:func:`time_base`) is split into ``n_realisations`` batches, each an
    independent realisation; the record grows by whole batches up to ``record_max_factor``
    times the shortest (docs/tables.md section 5).

    Returns
    -------
    dt_s : float
        Time step. [s]
    steps : int
        Steps per batch. [-]
    min_batches, max_batches : int
        Batches of the shortest and the longest record. [-]
    """
    dt, n_steps = time_base(tp_s, heading_rad, speed_m_s, chord_min_m, settings)
    k = settings.n_realisations
    return dt, int(math.ceil(n_steps / k)), k, int(round(k * settings.record_max_factor))


def batch_standard_error(block_means: NDArray) -> NDArray:
    """Batch-means standard error of the mean over the first axis (independent batches of equal
    length): ``std(ddof=1) / sqrt(k)``; NaN for fewer than two batches. [units of the input]"""
    k = block_means.shape[0]
    if k < 2:
        return np.full(block_means.shape[1:], np.nan)
    return np.std(block_means, axis=0, ddof=1) / np.sqrt(k)


def converged(mean: NDArray, se: NDArray, settings: TablesConfig) -> NDArray:
    """Whether a standard error meets the settings' target: below ``thrust_se_rel`` of
    ``|mean|`` or below ``thrust_se_abs_n``. [bool]"""
    return (se < settings.thrust_se_rel * np.abs(mean)) | (se < settings.thrust_se_abs_n)


def case_thrust(
    hs_m: NDArray,
    tp_s: float,
    heading_rad: float,
    speed_m_s: float,
    geom: SectionKinematicsGeometry,
    rao: RaoFunction,
    settings: TablesConfig,
    foil: FoilModelSpec = FoilModelSpec(),
    models: tuple[str, ...] = THRUST_MODELS.names,
) -> dict[str, NDArray]:
    """Mean thrust and kinematic statistics of one (Tp, heading, speed) for a batch of Hs.

    The record is run batch by batch (:func:`record_plan`); after the shortest record, and after
    every further batch, the Hs whose batch-means standard error meets the target for every
    model (:func:`converged`) stop, the others run on, up to the longest record. ``Hs = 0`` is
    calm water: steady, one batch, standard error 0.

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
        Table settings (realisation, time base, emergence, convergence).
    foil
        Section and model options.
    models
        Thrust models to run.

    Returns
    -------
    dict of numpy.ndarray
        ``foil_thrust_n`` and ``foil_thrust_se_n`` as ``{model: (n_hs,)}`` [N], the statistics
        of the module docstring, ``n_steps`` and ``converged`` per Hs, each ``(n_hs,)``, and
        ``dt_s``.
    """
    hs = np.atleast_1d(np.asarray(hs_m, dtype=float))
    beta0 = float(fold_heading(heading_rad))
    mirror = settings.spreading_s is None and abs(np.sin(beta0)) < 1e-9
    g = geom.take(np.flatnonzero(geom.y_m > 0), 2.0) if mirror else geom
    THRUST_MODELS.check_all(models)
    one_way = tuple(m for m in models if m in _OneWayBlock.MODELS)
    not_run = sorted(set(models) - set(one_way) - set(BLOCK_MODELS))
    if not_run:
        raise NotImplementedPhysicsError(f"thrust model(s) {not_run} are not run per sea state yet")

    dt, steps, k_min, k_max = record_plan(tp_s, beta0, speed_m_s, float(g.chord_m.min()), settings)
    case = CaseInputs(tp_s, beta0, speed_m_s, g, rao, settings, foil)
    nh, ns = hs.size, g.size
    means = {m: np.full((k_max, nh), np.nan) for m in models}
    acc = np.zeros((nh, 4))  # wet section-steps, sum alpha, sum alpha^2, max |alpha|
    dry = np.zeros(nh)
    ship_sq = np.zeros((nh, 2))
    blocks = np.zeros(nh, dtype=np.int64)
    active = hs > 0
    calm = ~active  # steady: one batch is exact
    done = np.zeros(nh, bool)
    for k in range(k_max):
        run = active | (calm & (k == 0))
        if not run.any():
            break
        idx = np.flatnonzero(run)
        block = Block(case, k, block_components(case, k, steps * dt), dt, steps, hs[idx])
        ow = _OneWayBlock(block, one_way) if one_way else None
        for m in models:
            means[m][k, idx] = ow.thrust_n(block, m) if m in one_way else BLOCK_MODELS[m](block)
        if ow is not None:
            a = ow.acc.reshape(idx.size, ns, 4)
            acc[idx, 0] += a[:, :, 0].sum(axis=1)
            acc[idx, 1] += a[:, :, 1].sum(axis=1)
            acc[idx, 2] += a[:, :, 2].sum(axis=1)
            acc[idx, 3] = np.maximum(acc[idx, 3], a[:, :, 3].max(axis=1))
            dry[idx] += ow.dry
            ship_sq[idx] += ow.ship_sq
        blocks[idx] += 1
        if k + 1 >= k_min:
            ok = np.ones(idx.size, bool)
            for m in models:
                x = means[m][: k + 1, idx]
                ok &= converged(x.mean(axis=0), batch_standard_error(x), settings)
            done[idx[ok]] = True
            active &= ~done
    done |= calm

    out: dict = {"foil_thrust_n": {}, "foil_thrust_se_n": {}}
    for m in models:
        x = means[m]
        out["foil_thrust_n"][m] = np.array([np.mean(x[: blocks[i], i]) for i in range(nh)])
        se = np.array([batch_standard_error(x[: blocks[i], i : i + 1])[0] for i in range(nh)])
        out["foil_thrust_se_n"][m] = np.where(calm, 0.0, se)
    n_steps = blocks * steps
    out["emerged_time_frac"] = dry / n_steps
    nwet, s1, s2 = acc[:, 0], acc[:, 1], acc[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(nwet > 0, s1 / nwet, 0.0)
        var = np.where(nwet > 0, s2 / nwet - mean**2, 0.0)
    out["aoa_mean_rad"] = mean
    out["aoa_std_rad"] = np.sqrt(np.maximum(var, 0.0))
    out["aoa_abs_max_rad"] = acc[:, 3]
    unit_std = np.sqrt(ship_sq / n_steps[:, None])
    out["heave_std_m"] = hs * unit_std[:, 0]
    out["pitch_std_rad"] = hs * unit_std[:, 1]
    out["dt_s"] = dt
    out["n_steps"] = n_steps
    out["converged"] = done
    return out
