"""Model 3 for a batch of sea states: the compiled two-way loop and its statistics.

:func:`run_two_way` runs the Cummins hull of :mod:`.time_domain` with the foils' forces fed
back at every step, for one ship, speed, heading and realisation and a batch of significant
wave heights (one independent ship each; the realisation's phases are shared across Hs as in
the one-way tables), in the compiled loop of :mod:`._coupled_kernel`. It is the same
computation as :func:`.time_domain.integrate` with a :class:`.time_domain.FoilFeedback` (tested
equal), without the Python step.

Start-up: the hull's wave force is ramped in over ``ramp_s`` (``(1 - cos)/2``); the foils see
the full incident wave from the start; the statistics and the record start after
``n_start`` steps.

Thrust: the mean of the foils' total chordwise + normal force along the ship's x axis
(``foil_thrust_n``, the projection of the one-way tables, :mod:`wavefoil_routes.tables.thrust`:
chord at the fixed pitch setting) and along the horizontal (``foil_thrust_horizontal_n``, chord
turned by the ship's pitch; the quantity of :class:`.time_domain.FoilFeedback`). The two differ
by the mean of the normal force times the pitch angle (docs/two_way.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import NotImplementedPhysicsError, UserInputError
from ..foil.kinematics import (
    SectionKinematicsGeometry,
    UnitSeriesGenerator,
    quasi_static_table,
    unit_coefficients,
)
from ..foil.leishman_beddoes import (  # the kernel's private setup, shared on purpose
    _FRESH,
    _PAMAX,
    _PBL1,
    _PBL2,
    _PUMIN,
    _Q,
    _W,
    LBState,
    _section_constants,
    _setup,
)  # fmt: skip
from ..seastate.realisation import WaveComponents
from ._coupled_kernel import N_SEC_ACC, N_SHIP_ACC, STEP_METHODS, coupled_chunk, modal_step
from .state_space import RadiationFit
from .strip_theory import StripModel, solve_motions
from .time_domain import cummins_system

__all__ = ["FoilOptions", "TwoWayResult", "run_two_way", "CHUNK", "FORCE_MODELS"]

#: Steps per chunk of the compiled loop (the result does not depend on it).
CHUNK = 4096
#: Force models inside the loop.
FORCE_MODELS = ("leishman-beddoes", "quasi-static")


@dataclass(frozen=True)
class FoilOptions:
    """Section and force-model options of the foils in the loop."""

    section: str = "naca0015"
    reynolds_number: float | None = None
    constants: object = None
    unsteady_lift: str = "lifting-line"
    large_angle: str = "static"
    force_model: str = "leishman-beddoes"
    emergence_depth_m: float = 0.0


@dataclass
class TwoWayResult:
    """Statistics per Hs of the batch (arrays ``(n_hs,)``, SI) and the motion record.

    ``motion`` is ``(n_record, n_hs, 2)`` heave [m] and pitch [rad] at ``t_s`` (absolute
    times of the realisation); ``history`` (with ``histories=True``, first Hs only) holds
    ``alpha``, ``inflow``, ``submerged`` ``(n_record, n_sections)`` and ``thrust``
    ``(n_record,)`` (horizontal).
    """

    foil_thrust_n: NDArray
    foil_thrust_horizontal_n: NDArray
    emerged_time_frac: NDArray
    aoa_mean_rad: NDArray
    aoa_std_rad: NDArray
    aoa_abs_max_rad: NDArray
    heave_std_m: NDArray
    pitch_std_rad: NDArray
    motion: NDArray
    t_s: NDArray
    history: dict | None = None


def run_two_way(
    model: StripModel,
    fit: RadiationFit,
    geom: SectionKinematicsGeometry,
    comps: WaveComponents,
    hs: NDArray,
    speed_m_s: float,
    heading_rad: float,
    dt_s: float,
    n_start: int,
    n_record: int,
    foil: FoilOptions = FoilOptions(),
    ramp_s: float = 60.0,
    histories: bool = False,
    chunk: int = CHUNK,
    method: str = "exponential",
) -> TwoWayResult:
    """Model 3 for a batch of Hs (module notes).

    Parameters
    ----------
    model, fit
        Strip model of the hull and its fitted radiation memory.
    geom
        Foil sections (weights > 1 for mirrored sections).
    comps
        Components of one realisation ``(1, N)``, for unit Hs when ``hs`` scales them (the
        amplitudes are multiplied by each ``hs``).
    hs
        Scale of the components per ship of the batch (Hs for unit-Hs components). [-]
    speed_m_s, heading_rad
        Ship speed [m/s] and mean relative heading [rad].
    dt_s, n_start, n_record
        Time step [s], steps discarded, steps of the record.
    foil
        Foil options.
    ramp_s
        Ramp of the hull's wave force. [s]
    histories
        Keep the per-step series of the first Hs.
    chunk
        Steps per call of the compiled loop.
    method
        Step of the hull (:func:`._coupled_kernel.modal_step`): ``"exponential"`` (exact for
        the quadratically interpolated wave force, stable at any step) or ``"rk4"`` (the
        Runge-Kutta step of :func:`.time_domain.integrate`, ``dt |lambda| < 2.5`` checked).
    """
    if foil.force_model not in FORCE_MODELS:
        raise UserInputError(f"force model {foil.force_model!r}: expected one of {FORCE_MODELS}")
    hs = np.ascontiguousarray(np.atleast_1d(np.asarray(hs, float)))
    nh, ns = hs.size, geom.size
    nb = nh * ns
    system = cummins_system(model, fit, speed_m_s)
    if method not in STEP_METHODS:
        raise UserInputError(f"step method {method!r}: expected one of {STEP_METHODS}")
    if method == "rk4":
        lam = np.abs(np.linalg.eigvals(system.a)).max()
        if dt_s * lam > 2.5:
            raise UserInputError(
                f"time step {dt_s} s too long for the fastest pole |lambda| = {lam:.3g} 1/s "
                f"(need dt < {2.5 / lam:.3g} s)"
            )
    modal = modal_step(system.a, system.b, dt_s, method)
    if modal is None:
        raise NotImplementedPhysicsError(
            "the Cummins system's eigenvectors are too ill-conditioned for the modal step"
        )
    lam_p, m0, mh, m1, vout = modal
    # wave inputs: hull force at half steps, section kinematics at steps (zero RAOs)
    beta = heading_rad + comps.dtheta[0]
    om_e = comps.encounter(heading_rad, speed_m_s)[0]
    sol = solve_motions(model, speed_m_s, beta, comps.omega[0])
    amp = comps.amplitude[0] * np.exp(1j * comps.phase[0])
    coef_f = np.stack([amp * sol.excitation[0], amp * sol.excitation[1]], axis=1)
    zero = np.zeros(comps.omega.shape[1], complex)
    we, coef_w = unit_coefficients(
        comps.omega[0], comps.amplitude[0], comps.phase[0], beta, speed_m_s, zero, zero, geom,
        None if comps.omega_e is None else comps.omega_e[0],
    )  # fmt: skip
    gen_f = UnitSeriesGenerator(om_e, coef_f, 0.5 * dt_s, 2 * chunk + 1)
    gen_w = UnitSeriesGenerator(we, coef_w, dt_s, chunk)
    # force models
    chord_b = np.ascontiguousarray(np.tile(geom.chord_m, nh))
    _, _, _, _, _, _, _, _, kh, inv_pia, par, data, _ = _setup(
        np.zeros((1, nb)), np.ones((1, nb)), dt_s, chord_b, foil.section, geom.aspect_ratio,
        None, None, foil.constants, None, foil.reynolds_number, foil.unsteady_lift,
        foil.large_angle,
    )  # fmt: skip
    do_span = not (np.all(kh == 1.0) and np.all(inv_pia == 0.0))
    ones, zeros = np.ones(nb), np.zeros(nb)
    sec2d = _section_constants(0, nb, chord_b, ones if do_span else kh,
                                   zeros if do_span else inv_pia)  # fmt: skip
    st = LBState.new(nb).values
    span_prev = np.ascontiguousarray(st[[_W, _Q, _FRESH]].copy())
    if foil.force_model == "quasi-static":
        qs_cn, qs_cc = quasi_static_table(foil.section, geom.aspect_ratio, foil.reynolds_number)
        model_id = 1
    else:
        qs_cn, qs_cc, model_id = np.zeros(1), np.zeros(1), 0
    # accumulators
    z = np.zeros((nh, lam_p.size), complex)
    ship_acc = np.zeros((nh, N_SHIP_ACC))
    sec_acc = np.zeros((nb, N_SEC_ACC))
    motion = np.zeros((n_record, nh, 2))
    rows = n_record if histories else 1
    hist = (np.zeros((rows, ns)), np.zeros((rows, ns)), np.zeros((rows, ns), np.bool_),
            np.zeros(rows))  # fmt: skip
    area = np.ascontiguousarray(geom.chord_m * geom.width_m)
    n_total = n_start + n_record
    for n0 in range(0, n_total, chunk):
        m = min(chunk, n_total - n0)
        fh = gen_f.chunk_at(2 * n0, 2 * m + 1)
        th = (2 * n0 + np.arange(2 * m + 1)) * (0.5 * dt_s)
        ramp = np.where(th < ramp_s, 0.5 * (1.0 - np.cos(np.pi * th / ramp_s)), 1.0)
        wave = gen_w.chunk_at(n0, m)
        coupled_chunk(
            m, n0, n_start, lam_p, m0, mh, m1, vout, fh, ramp, wave, hs, z,
            float(speed_m_s), geom.pitch_setting_rad, float(model.rho),
            float(foil.emergence_depth_m), geom.x_m, geom.z_m, geom.normal_y, geom.normal_z,
            chord_b, area, geom.weight, model_id, qs_cn, qs_cc, par, float(dt_s), data.dyn,
            data.stat, st, do_span, kh, inv_pia, sec2d, par[_PAMAX], par[_PUMIN],
            par[_PBL1], par[_PBL2], data.h, span_prev, ship_acc, sec_acc, motion, *hist,
        )  # fmt: skip
    nrec = max(n_record, 1)
    sa = sec_acc.reshape(nh, ns, N_SEC_ACC)
    nwet = sa[..., 0].sum(1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(nwet > 0, sa[..., 1].sum(1) / nwet, 0.0)
        var = np.where(nwet > 0, sa[..., 2].sum(1) / nwet - mean**2, 0.0)
    h_mean, p_mean = ship_acc[:, 4] / nrec, ship_acc[:, 6] / nrec
    out = TwoWayResult(
        foil_thrust_n=ship_acc[:, 0] / nrec,
        foil_thrust_horizontal_n=ship_acc[:, 1] / nrec,
        emerged_time_frac=ship_acc[:, 2] / nrec,
        aoa_mean_rad=mean,
        aoa_std_rad=np.sqrt(np.maximum(var, 0.0)),
        aoa_abs_max_rad=sa[..., 3].max(1),
        heave_std_m=np.sqrt(np.maximum(ship_acc[:, 5] / nrec - h_mean**2, 0.0)),
        pitch_std_rad=np.sqrt(np.maximum(ship_acc[:, 7] / nrec - p_mean**2, 0.0)),
        motion=motion,
        t_s=(n_start + np.arange(n_record)) * dt_s,
    )
    if histories:
        out.history = {"alpha": hist[0], "inflow": hist[1], "submerged": hist[2],
                       "thrust": hist[3]}  # fmt: skip
    return out
