"""Model 1: quasi-static foil forces from the instantaneous angle of attack and inflow speed.

The section coefficients are read from the static table at the instantaneous angle of attack
(:class:`~.airfoil.SectionTable`, linear interpolation, any angle) and corrected for finite span
with Helmbold's formula (:func:`~.finite_span.finite_span_correction`), exactly as the dynamic
model corrects its output. It has no memory, so a batch is just an array operation and a record
can be cut into chunks anywhere. Same batched API as
:func:`~.leishman_beddoes.leishman_beddoes`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import UserInputError
from .airfoil import SectionTable, load_section
from .finite_span import finite_span_correction
from .forces import ForceCoefficients, ForceStats

__all__ = ["quasi_static", "quasi_static_stats"]


def _coefficients(alpha, section, aspect_ratio, submerged, reynolds_number):
    sec = load_section(section, reynolds_number)
    a = np.asarray(alpha, dtype=float)
    if not np.all(np.isfinite(a)):
        raise UserInputError("alpha_rad contains NaN or infinite values")
    ar = np.asarray(aspect_ratio, dtype=float)
    if np.any(ar <= 0):
        raise UserInputError("aspect_ratio must be > 0 (use numpy.inf for 2-D)")
    cn2, cc2 = sec.normal_chordwise(a)
    if np.all(np.isinf(ar)):
        ca, sa = np.cos(a), np.sin(a)
        cn, cc, cl, cd = cn2, cc2, cn2 * ca + cc2 * sa, cn2 * sa - cc2 * ca
    else:
        ar_b = np.broadcast_to(ar, np.broadcast_shapes(ar.shape, a.shape))
        fin = ~np.isinf(ar_b)
        ca, sa = np.cos(a), np.sin(a)
        cl = cn2 * ca + cc2 * sa
        cd = cn2 * sa - cc2 * ca
        cn3, cc3, cl3, cd3 = finite_span_correction(
            cn2, cc2, a, np.where(fin, ar_b, 1.0), sec.lift_slope
        )
        cn = np.where(fin, cn3, cn2)
        cc = np.where(fin, cc3, cc2)
        cl = np.where(fin, cl3, cl)
        cd = np.where(fin, cd3, cd)
    if submerged is not None:
        wet = np.broadcast_to(np.asarray(submerged, dtype=bool), cn.shape)
        cn, cc, cl, cd = (np.where(wet, x, 0.0) for x in (cn, cc, cl, cd))
    return cn, cc, cl, cd


def quasi_static(
    alpha_rad: ArrayLike,
    speed_m_s: ArrayLike | None = None,
    section: SectionTable | str = "naca0015",
    aspect_ratio: ArrayLike = np.inf,
    submerged: ArrayLike | None = None,
    reynolds_number: float | None = None,
) -> ForceCoefficients:
    """Quasi-static finite-span force coefficients of a batch of sections.

    Parameters
    ----------
    alpha_rad
        Angle of attack between the relative inflow and the chord, ``[n_steps, n_batch]`` (any
        shape). Any value; wrapped into (-pi, pi]. [rad]
    speed_m_s
        Relative inflow speed (not needed for coefficients; accepted for the shared API and
        checked to be >= 0). [m/s]
    section
        Static table or its name/CSV path.
    aspect_ratio
        Effective aspect ratio, broadcast against ``alpha_rad``; ``numpy.inf`` for 2-D. [-]
    submerged
        Boolean mask, broadcast against ``alpha_rad``; False gives zero force.
    reynolds_number
        Re of a packaged table. [-]

    Returns
    -------
    ForceCoefficients
        cn, cc, cl, cd with the shape of ``alpha_rad``. [-]
    """
    if speed_m_s is not None and np.any(np.asarray(speed_m_s, dtype=float) < 0):
        raise UserInputError("speed_m_s must be >= 0")
    return ForceCoefficients(
        *_coefficients(alpha_rad, section, aspect_ratio, submerged, reynolds_number)
    )


def quasi_static_stats(
    alpha_rad: ArrayLike,
    speed_m_s: ArrayLike,
    dt_s: float,
    chord_m: ArrayLike,
    section: SectionTable | str = "naca0015",
    aspect_ratio: ArrayLike = np.inf,
    submerged: ArrayLike | None = None,
    stats: ForceStats | None = None,
    reynolds_number: float | None = None,
) -> ForceStats:
    """Accumulate statistics of ``U^2 c cc`` and ``U^2 c cn`` over a chunk of a record.

    Parameters
    ----------
    alpha_rad, speed_m_s
        ``[n_steps, n_batch]`` angle of attack [rad] and inflow speed [m/s].
    dt_s
        Time step (the model has no memory; accepted so that both models share one call
        signature, and checked to be > 0). [s]
    chord_m
        Chord, scalar or ``[n_batch]``. [m]
    section, aspect_ratio, submerged, reynolds_number
        As in :func:`quasi_static`.
    stats
        Running sums to add to (updated in place); None starts new ones.

    Returns
    -------
    ForceStats
    """
    if not float(dt_s) > 0:
        raise UserInputError(f"dt_s must be > 0 (got {dt_s})")
    a = np.asarray(alpha_rad, dtype=float)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise UserInputError(f"alpha_rad must be [n_steps, n_batch] (got shape {a.shape})")
    u = np.broadcast_to(np.asarray(speed_m_s, dtype=float), a.shape)
    if np.any(u < 0):
        raise UserInputError("speed_m_s must be >= 0")
    c = np.broadcast_to(np.asarray(chord_m, dtype=float), (a.shape[1],))
    wet = None if submerged is None else np.broadcast_to(np.asarray(submerged, bool), a.shape)
    cn, cc, _, _ = _coefficients(a, section, aspect_ratio, wet, reynolds_number)
    if stats is None:
        stats = ForceStats(a.shape[1])
    elif stats.n_batch != a.shape[1]:
        raise UserInputError(f"stats has {stats.n_batch} sections, inputs have {a.shape[1]}")
    f2 = u * u * c
    fc, fn = f2 * cc, f2 * cn
    s = stats.sums
    s[0] += fc.sum(axis=0)
    s[1] += (fc * fc).sum(axis=0)
    s[2] += fn.sum(axis=0)
    s[3] += (fn * fn).sum(axis=0)
    s[4] += a.shape[0]
    s[5] += a.shape[0] if wet is None else wet.sum(axis=0)
    return stats
