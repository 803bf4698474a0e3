"""One sea state in the time domain (model 3 so far): the record and its statistics.

Builds the wave components (regular, or the seeded long-crested Pierson-Moskowitz realisation
periodic on the record: :func:`wavefoil_routes.seastate.realisation.pm_components_periodic`
with the sea state's seed from :func:`~wavefoil_routes.seastate.realisation.sea_state_seed`,
the tables' construction), the Cummins system of the ship at the speed
(:mod:`.time_domain`), and integrates it with the foils' forces computed at every step from the
simulated motion (:class:`.time_domain.FoilFeedback`).

Added resistance from the simulated motions (:func:`added_resistance_from_record`): the
realisation is periodic on the record, every component sits on its own harmonic of the record's
fundamental frequency, so projecting the record on ``exp(i omega_e,j t)``
(:func:`record_transfer_functions`) gives each component's complex response exactly for a
linear system and, for the nonlinear coupled one, its describing function at that component
(the part of the response coherent with the component; the rest is not used) — the
cross-spectrum / wave-spectrum estimate at the record's resolution. These effective heave and
pitch transfer functions replace the RAOs in the frequency-domain formulation
(:func:`.added_resistance.qtf_from_solution`: Gerritsma-Beukelman with the relative velocity of
the sections, plus the short-wave reflection part, which does not depend on the motions), and
the mean is ``sum_j QTF_j a_j**2``. Thrust models: ``"two-way"`` (model 3:
the foils' forces fed back at every step, by default from the Leishman-Beddoes dynamic-stall
model, or from model 1's quasi-static coefficients with ``coupled_forces="quasi-static"``) and
``"none"`` (foils retracted, bare hull). The one-way models ``"quasi-static"`` and
``"leishman-beddoes"`` (ship motion from the RAOs, models 1 and 2) are run by the tables and
``foil oscillate``; here they raise NotImplementedPhysicsError.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from ..config import ShipConfig
from ..constants import KNOT
from ..errors import NotImplementedPhysicsError, UserInputError
from ..foil.geometry import foil_sections
from ..foil.kinematics import geometry_from_sections
from ..seastate.realisation import WaveComponents, elevation, pm_components_periodic, sea_state_seed
from .added_resistance import qtf_from_solution
from .coupled import FoilOptions, run_two_way
from .state_space import fit_radiation
from .strip_theory import StripModel, ship_strip_model, solve_motions
from .time_domain import cummins_system, integrate, wave_force

__all__ = [
    "SeaStateRun",
    "simulate_sea_state",
    "record_transfer_functions",
    "harmonic_amplitudes",
    "added_resistance_from_record",
    "THRUST_MODEL_CHOICES",
    "COUPLED_FORCES",
]

#: Thrust models accepted; the one-way models 1 and 2 raise NotImplementedPhysicsError here.
THRUST_MODEL_CHOICES = ("two-way", "none", "quasi-static", "leishman-beddoes")
#: Foil force models inside the coupled loop.
COUPLED_FORCES = ("leishman-beddoes", "quasi-static")

_RAMP_S = 60.0


@dataclass(frozen=True)
class SeaStateRun:
    """A simulated record: ``series`` (time series, SI units) and ``stats`` (one row)."""

    series: xr.Dataset
    stats: dict[str, float]


def simulate_sea_state(
    ship: ShipConfig,
    speed_m_s: float,
    heading_rad: float,
    thrust_model: str = "two-way",
    hs_m: float | None = None,
    tp_s: float | None = None,
    wave_amplitude_m: float | None = None,
    wave_period_s: float | None = None,
    duration_s: float = 1200.0,
    seed: int = 20000101,
    dt_s: float = 0.04,
    n_components: int = 100,
    coupled_forces: str = "leishman-beddoes",
) -> SeaStateRun:
    """Simulate one sea state (irregular: ``hs_m, tp_s``; regular: ``wave_amplitude_m,
    wave_period_s``) and return the record and its statistics.

    Parameters
    ----------
    ship
        Ship config (with ``foils`` unless ``foil_model == "none"``).
    speed_m_s, heading_rad
        Ship speed [m/s] and relative heading (pi head seas) [rad].
    thrust_model
        ``"two-way"`` or ``"none"`` (:data:`THRUST_MODEL_CHOICES`; module notes).
    hs_m, tp_s
        Significant wave height [m] and peak period [s] of a PM sea.
    wave_amplitude_m, wave_period_s
        Regular wave instead (crest at the origin at ``t = 0``). [m], [s]
    duration_s
        Record after a start-up of 60 s (ramped wave force) plus 60 s discarded. [s]
    seed
        Base seed (as ``tables.seed``). [-]
    dt_s
        Time step. [s]
    n_components
        Components of the irregular sea. [-]
    coupled_forces
        Foil force model inside the loop (:data:`COUPLED_FORCES`).

    Returns
    -------
    SeaStateRun
        Statistics over the record: ``mean_thrust_kn`` (foils, along x), ``heave_std_m``,
        ``pitch_std_deg``, ``added_resistance_kn`` (irregular seas, from the record: module
        notes), ``alpha_mean_deg`` / ``alpha_std_deg`` / ``alpha_max_deg`` (wet
        steps of all sections), ``emergence_fraction`` (steps with any section dry).
    """
    if thrust_model not in THRUST_MODEL_CHOICES:
        raise UserInputError(
            f"thrust model {thrust_model!r}: expected one of {THRUST_MODEL_CHOICES}"
        )
    if coupled_forces not in COUPLED_FORCES:
        raise UserInputError(f"coupled forces {coupled_forces!r}: expected one of {COUPLED_FORCES}")
    if thrust_model in ("quasi-static", "leishman-beddoes"):
        raise NotImplementedPhysicsError(
            f"thrust model {thrust_model!r} (one-way, motions from the RAOs) is not implemented in "
            "the time-domain simulation yet; use 'two-way' or 'none' (or the tables / foil "
            "oscillate for the one-way models)"
        )
    if thrust_model != "none" and ship.foils is None:
        raise UserInputError(f"{ship.name}: thrust model {thrust_model!r} needs a 'foils' section")
    if duration_s <= 0 or dt_s <= 0:
        raise UserInputError("duration_s and dt_s must be > 0")
    regular = wave_amplitude_m is not None or wave_period_s is not None
    if regular:
        if wave_amplitude_m is None or wave_period_s is None or wave_period_s <= 0:
            raise UserInputError("a regular wave needs wave_amplitude_m and wave_period_s > 0")
        comps = WaveComponents(
            *(np.array([[v]]) for v in (2 * np.pi / wave_period_s, wave_amplitude_m, 0.0, 0.0))
        )
    else:
        if hs_m is None or tp_s is None or hs_m < 0 or tp_s <= 0:
            raise UserInputError("an irregular sea needs hs_m >= 0 and tp_s > 0")
        ss = sea_state_seed(seed, tp_s, heading_rad, speed_m_s).spawn(1)[0]
        comps = pm_components_periodic(
            hs_m, tp_s, heading_rad, speed_m_s, duration_s, ss, n_components
        )
    model = ship_strip_model(ship)
    fit = fit_radiation(model)
    t_start = 2 * _RAMP_S
    n_rec = int(round(duration_s / dt_s))
    if not regular and abs(n_rec * dt_s - duration_s) > 1e-9 * duration_s:
        raise UserInputError(f"duration_s {duration_s} must be a multiple of dt_s {dt_s}")
    n = int(round(t_start / dt_s)) + n_rec
    th = np.arange(2 * n + 1) * dt_s / 2
    t = th[::2]
    keep = np.arange(n) >= n - n_rec
    tk = t[:-1][keep] - t_start
    fs = None
    if thrust_model == "two-way":
        fs = foil_sections(ship)
        geom = geometry_from_sections(fs, np.radians(ship.foils.pitch_deg))
        opts = FoilOptions(
            section=ship.foils.section, unsteady_lift=ship.foils.unsteady_lift,
            large_angle=ship.foils.large_angle, force_model=coupled_forces,
        )  # fmt: skip
        run = run_two_way(model, fit, geom, comps, np.ones(1), speed_m_s, heading_rad, dt_s,
                          n - n_rec, n_rec, opts, ramp_s=_RAMP_S, histories=True)  # fmt: skip
        motion = run.motion[:, 0]
    else:
        force = wave_force(model, comps, speed_m_s, heading_rad, th)[0]
        force *= np.where(th < _RAMP_S, 0.5 * (1.0 - np.cos(np.pi * th / _RAMP_S)), 1.0)[:, None]
        system = cummins_system(model, fit, speed_m_s)
        y = integrate(system.a[None], system.b[None], dt_s, force[:, None])[:, 0]
        motion = y[:-1][keep, :2]
    data = {
        "heave": (("time",), motion[:, 0], {"units": "m", "long_name": "heave (up)"}),
        "pitch": (("time",), motion[:, 1], {"units": "rad", "long_name": "pitch (bow down)"}),
    }
    stats = {
        "heave_std_m": float(motion[:, 0].std()),
        "pitch_std_deg": float(np.degrees(motion[:, 1].std())),
    }
    if not regular:
        h3, h5 = record_transfer_functions(motion, t[:-1][keep], comps, heading_rad, speed_m_s)
        raw = added_resistance_from_record(model, comps, heading_rad, speed_m_s, h3, h5)
        stats["added_resistance_kn"] = raw / 1e3
    if fs is not None:
        hist = run.history
        data["wave_at_foil"] = (
            ("time",),
            elevation(comps, heading_rad, speed_m_s, t[:-1][keep], float(geom.x_m.mean()))[0],
            {"units": "m", "long_name": "incident elevation above the mean foil position"},
        )
        a = hist["alpha"]
        wet = hist["submerged"]
        data["alpha"] = (("time", "section"), a, {"units": "rad", "long_name": "angle of attack"})
        data["inflow_speed"] = (("time", "section"), hist["inflow"], {"units": "m/s"})
        data["submerged"] = (("time", "section"), wet.astype(np.int8), {"units": "1"})
        data["thrust"] = (("time",), hist["thrust"], {"units": "N",
                          "long_name": "foil thrust, horizontal"})  # fmt: skip
        aw = a[wet]
        stats |= {
            "mean_thrust_kn": float(run.foil_thrust_n[0] / 1e3),
            "mean_thrust_horizontal_kn": float(run.foil_thrust_horizontal_n[0] / 1e3),
            "alpha_mean_deg": float(np.degrees(aw.mean())) if aw.size else float("nan"),
            "alpha_std_deg": float(np.degrees(aw.std())) if aw.size else float("nan"),
            "alpha_max_deg": float(np.degrees(np.abs(aw).max())) if aw.size else float("nan"),
            "emergence_fraction": float(np.mean(~wet.all(axis=1))),
        }
    ds = xr.Dataset(
        data,
        coords={"time": ("time", tk, {"units": "s"})},
        attrs={
            "ship": ship.name,
            "thrust_model": thrust_model,
            "coupled_forces": coupled_forces if thrust_model == "two-way" else "",
            "speed_kn": speed_m_s / KNOT,
            "heading_deg": float(np.degrees(heading_rad)),
            "sea": (
                f"regular a={wave_amplitude_m} m T={wave_period_s} s"
                if regular
                else f"PM Hs={hs_m} m Tp={tp_s} s seed={seed}"
            ),
            "method": "Cummins equations, vector-fitted STF radiation memory (docs/two_way.md)",
        },
    )
    return SeaStateRun(series=ds, stats=stats)


def harmonic_amplitudes(
    t_s: np.ndarray, y: np.ndarray, omega_e_rad_s: np.ndarray, t_from_s: float
) -> np.ndarray:
    """Complex amplitudes of regular-wave records, by least squares over ``t >= t_from_s``.

    Parameters
    ----------
    t_s
        Times ``(n_t,)``. [s]
    y
        Records ``(n_t, n)``, column ``j`` oscillating at ``omega_e_rad_s[j]`` (plus a mean).
    omega_e_rad_s
        Encounter frequency of each record ``(n,)``. [rad/s]
    t_from_s
        Start of the fitted window (after the transient). [s]

    Returns
    -------
    numpy.ndarray
        Complex ``(n,)``, time factor ``exp(i omega_e t)`` (the strip theory's convention), in
        the units of ``y``.
    """
    sel = t_s >= t_from_s
    out = []
    for j in range(y.shape[1]):
        wt = omega_e_rad_s[j] * t_s[sel]
        basis = np.stack([np.cos(wt), np.sin(wt), np.ones(sel.sum())], axis=1)
        c = np.linalg.lstsq(basis, y[sel, j], rcond=None)[0]
        out.append(c[0] - 1j * c[1])
    return np.array(out)


def record_transfer_functions(
    motions: np.ndarray,
    t_s: np.ndarray,
    comps: WaveComponents,
    heading_rad: float,
    speed_m_s: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Heave and pitch transfer functions of each component, projected from a record.

    Parameters
    ----------
    motions
        ``(n_t, 2)`` heave [m] and pitch [rad] at equally spaced times spanning exactly the
        period the components are harmonics of.
    t_s
        Times (absolute: the components' phases refer to ``t = 0``). [s]
    comps
        Components ``(1, N)``.
    heading_rad, speed_m_s
        Mean relative heading [rad] and speed [m/s].

    Returns
    -------
    heave, pitch : numpy.ndarray
        Complex ``(N,)`` per unit wave amplitude, the strip theory's convention ([m/m], [rad/m]).
    """
    we = comps.encounter(heading_rad, speed_m_s)[0]
    e = np.exp(-1j * we[:, None] * np.asarray(t_s, float)[None])  # (N, T)
    amp = 2.0 * (e @ np.asarray(motions, float)) / motions.shape[0]  # (N, 2)
    a = comps.amplitude[0] * np.exp(1j * comps.phase[0])
    return amp[:, 0] / a, amp[:, 1] / a


def added_resistance_from_record(
    model: StripModel,
    comps: WaveComponents,
    heading_rad: float,
    speed_m_s: float,
    heave: np.ndarray,
    pitch: np.ndarray,
) -> float:
    """Mean added resistance of a sea state with given heave and pitch transfer functions. [N]

    The frequency-domain formulation (:func:`.added_resistance.qtf_from_solution`) with the
    strip theory's RAOs replaced by ``heave``, ``pitch`` (module notes): the sections' relative
    vertical velocity is rebuilt from them, ``V_rel = V_sec - w_orbital``.
    """
    beta = heading_rad + comps.dtheta[0]
    sol = solve_motions(model, speed_m_s, beta, comps.omega[0])
    neg = sol.omega_e_rad_s < 0
    wmin = 0.02 * np.sqrt(model.g / model.hull.lwl_m)
    we = np.maximum(np.abs(sol.omega_e_rad_s), wmin)
    x = model.hull.x_m[:, None]

    def v_sec(h3, h5):  # in the |omega_e| frame of the solution
        h3, h5 = np.where(neg, np.conj(h3), h3), np.where(neg, np.conj(h5), h5)
        return 1j * we * (h3 - x * h5) + speed_m_s * h5

    v_rel = sol.v_rel + v_sec(heave, pitch) - v_sec(sol.heave, sol.pitch)
    new = replace(sol, heave=heave, pitch=pitch, v_rel=v_rel)
    return float(np.sum(qtf_from_solution(model, new) * comps.amplitude[0] ** 2))
