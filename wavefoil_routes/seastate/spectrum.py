"""Wave spectra: Pierson-Moskowitz in (Hs, Tp), period conversions, directional spreading.

The frequency spectrum is one-sided in circular frequency, ``S(omega)`` [m^2 s/rad], with
``m_n = int_0^inf omega^n S(omega) d omega`` and ``m0 = Hs^2 / 16``.

Pierson-Moskowitz (the ITTC/ISSC two-parameter form, written with the peak period)::

    S(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega_p / omega)^4),  omega_p = 2 pi / Tp

Its spectral moments have a closed form (substitute ``x = 5/4 (omega_p/omega)^4``)::

    m_n = m0 (5/4)^(n/4) omega_p^n Gamma(1 - n/4),   n < 4

so every characteristic period is a fixed multiple of Tp:

=========  ================================  =============================
period     definition                        ratio to Tp
=========  ================================  =============================
Tm-10      2 pi m_-1 / m0  (energy period)    (4/5)^(1/4) Gamma(5/4) = 0.8572
Tm01       2 pi m0 / m1    (mean period)      (4/5)^(1/4) / Gamma(3/4) = 0.7718
Tz = Tm02  2 pi sqrt(m0 / m2)                 (4/5)^(1/4) pi^(-1/4) = 0.7104
=========  ================================  =============================

These are the conversions a hindcast needs (ERA5 gives Tm01, Tm02 and Tm-10; the route study's
ECMWF data gave Tz). With Tz, the same spectrum is the form quoted in the route study's sources,
``S = (4 pi^3 Hs^2 / Tz^4) omega^-5 exp(-16 pi^3 / (Tz^4 omega^4))``.

Directional spreading, when asked for, is the cosine-power law about the mean direction,
``D(dtheta) = 2^(2s) Gamma(s+1)^2 / (pi Gamma(2s+1)) cos^(2s)(dtheta)`` for ``|dtheta| <= pi/2``
(zero outside), which integrates to one; ``s = 1`` gives ``(2/pi) cos^2``. Long-crested seas
(``s = None``) are the default, as in the route study.

References
----------
Pierson, W. J. and Moskowitz, L. (1964). A proposed spectral form for fully developed wind seas.
    J. Geophys. Res. 69(24), 5181-5190.
ITTC (2017). Recommended procedure 7.5-02-07-02.1, Seakeeping experiments, section on spectra.
Faltinsen, O. M. (1990). Sea Loads on Ships and Offshore Structures, ch. 2. Cambridge Univ. Press.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import gamma

from ..errors import UserInputError

__all__ = [
    "pierson_moskowitz",
    "spectral_moment",
    "PERIOD_RATIO_TO_TP",
    "tp_from_period",
    "period_from_tp",
    "spreading_function",
    "spreading_quadrature",
]

PeriodName = Literal["tp", "tz", "tm01", "tm02", "tm-10", "tm_10"]

_Q = (4.0 / 5.0) ** 0.25  # (omega_p / B^(1/4)) with B = (5/4) omega_p^4

#: Characteristic period / peak period of the Pierson-Moskowitz spectrum (exact, see module doc).
PERIOD_RATIO_TO_TP: dict[str, float] = {
    "tp": 1.0,
    "tm-10": float(_Q * gamma(1.25)),
    "tm01": float(_Q / gamma(0.75)),
    "tz": float(_Q * np.pi**-0.25),
}
PERIOD_RATIO_TO_TP["tm_10"] = PERIOD_RATIO_TO_TP["tm-10"]
PERIOD_RATIO_TO_TP["tm02"] = PERIOD_RATIO_TO_TP["tz"]


def _positive(name: str, value: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise UserInputError(f"{name} must be finite and > 0 (got {value!r})")
    return a


def pierson_moskowitz(omega_rad_s: ArrayLike, hs_m: ArrayLike, tp_s: ArrayLike) -> NDArray:
    """Pierson-Moskowitz frequency spectrum.

    Parameters
    ----------
    omega_rad_s
        Circular wave frequency, >= 0; broadcasts with ``hs_m`` and ``tp_s``. [rad/s]
    hs_m
        Significant wave height ``4 sqrt(m0)``, >= 0. [m]
    tp_s
        Spectral peak period. [s]

    Returns
    -------
    numpy.ndarray
        One-sided spectral density ``S(omega)``; zero at ``omega = 0``. [m^2 s/rad]
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    hs = np.asarray(hs_m, dtype=float)
    if np.any(omega < 0) or not np.all(np.isfinite(omega)):
        raise UserInputError("omega_rad_s must be finite and >= 0")
    if np.any(hs < 0) or not np.all(np.isfinite(hs)):
        raise UserInputError(f"hs_m must be finite and >= 0 (got {hs_m!r})")
    wp = 2.0 * np.pi / _positive("tp_s", tp_s)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        r4 = (wp / omega) ** 4
        s = (5.0 / 16.0) * hs**2 * wp**4 / omega**5 * np.exp(-1.25 * r4)
    return np.where(omega > 0, s, 0.0)


def spectral_moment(n: float, hs_m: ArrayLike, tp_s: ArrayLike) -> NDArray:
    """Closed-form spectral moment ``m_n`` of the Pierson-Moskowitz spectrum.

    Parameters
    ----------
    n
        Order of the moment, ``n < 4`` (higher moments diverge). [-]
    hs_m, tp_s
        Significant wave height [m] and peak period [s].

    Returns
    -------
    numpy.ndarray
        ``m_n``. [m^2 (rad/s)^n]
    """
    if n >= 4:
        raise UserInputError(f"the Pierson-Moskowitz moment m_{n} diverges (need n < 4)")
    hs = np.asarray(hs_m, dtype=float)
    wp = 2.0 * np.pi / _positive("tp_s", tp_s)
    return hs**2 / 16.0 * 1.25 ** (n / 4.0) * wp**n * gamma(1.0 - n / 4.0)


def _ratio(kind: str) -> float:
    key = kind.lower()
    if key not in PERIOD_RATIO_TO_TP:
        valid = ", ".join(sorted(PERIOD_RATIO_TO_TP))
        raise UserInputError(f"unknown wave period kind '{kind}' (valid: {valid})")
    return PERIOD_RATIO_TO_TP[key]


def tp_from_period(period_s: ArrayLike, kind: PeriodName | str) -> NDArray:
    """Peak period of the Pierson-Moskowitz spectrum that has the given characteristic period.

    Parameters
    ----------
    period_s
        The characteristic period. [s]
    kind
        ``"tz"`` (= ``"tm02"``), ``"tm01"``, ``"tm-10"`` (= ``"tm_10"``) or ``"tp"``.

    Returns
    -------
    numpy.ndarray
        Peak period ``Tp``. [s]
    """
    return _positive(f"period_s ({kind})", period_s) / _ratio(kind)


def period_from_tp(tp_s: ArrayLike, kind: PeriodName | str) -> NDArray:
    """Characteristic period ``kind`` (see :func:`tp_from_period`) of a PM spectrum of peak ``Tp``.

    Returns
    -------
    numpy.ndarray
        The period. [s]
    """
    return _positive("tp_s", tp_s) * _ratio(kind)


def _spreading_norm(s: float) -> float:
    return float(2.0 ** (2 * s) * gamma(s + 1.0) ** 2 / (np.pi * gamma(2 * s + 1.0)))


def spreading_function(dtheta_rad: ArrayLike, s: float) -> NDArray:
    """Cosine-power directional spreading ``D(dtheta)`` (see module notes).

    Parameters
    ----------
    dtheta_rad
        Direction of travel of a component relative to the mean direction. [rad]
    s
        Spreading exponent, > 0 (``s = 1``: wind sea). [-]

    Returns
    -------
    numpy.ndarray
        ``D``, integrating to one over ``-pi..pi``. [1/rad]
    """
    if not s > 0:
        raise UserInputError(f"spreading exponent s must be > 0 (got {s!r})")
    d = np.angle(np.exp(1j * np.asarray(dtheta_rad, dtype=float)))  # wrap to -pi..pi
    c = np.cos(d)
    return np.where(np.abs(d) <= np.pi / 2, _spreading_norm(s) * np.clip(c, 0, None) ** (2 * s), 0)


def spreading_quadrature(s: float | None, n: int = 15) -> tuple[NDArray, NDArray]:
    """Directions and weights that discretise the spreading function.

    Midpoint rule on ``n`` equal sectors of ``-pi/2..pi/2``, the weights renormalised to sum to
    one exactly, so that a long-crested sea and a spread sea carry the same energy.

    Parameters
    ----------
    s
        Spreading exponent, or ``None`` for a long-crested sea (one direction, weight 1).
    n
        Number of directions (odd keeps the mean direction on a node). [-]

    Returns
    -------
    offsets_rad, weights
        Direction offsets from the mean direction [rad] and their weights [-], shape ``(n,)``.
    """
    if s is None:
        return np.zeros(1), np.ones(1)
    if n < 1:
        raise UserInputError(f"number of spreading directions must be >= 1 (got {n})")
    edges = np.linspace(-np.pi / 2, np.pi / 2, n + 1)
    mid = 0.5 * (edges[1:] + edges[:-1])
    w = spreading_function(mid, s) * np.diff(edges)
    return mid, w / w.sum()
