"""Finite-span corrections of section (2-D) foil coefficients.

Two lift-slope formulas for an elliptically loaded wing of aspect ratio ``A``, both taking the
section lift slope ``a0`` [1/rad]:

* Prandtl's lifting line, ``a = a0 / (1 + a0 / (pi A))``. The route study used it for the foil
  lift in the frequency-domain seakeeping (VERES) input; the seakeeping model imports
  :func:`prandtl_lift_slope` for the same purpose.
* Helmbold (1942), ``a = a0 / (sqrt(1 + (a0 / (pi A))**2) + a0 / (pi A))``, which tends to the
  lifting line at large ``A`` and to slender-wing theory ``pi A / 2`` at small ``A``. The route
  study used it in the dynamic-stall force model, and so do we (:func:`finite_span_correction`).

The 3-D correction of a section result follows section 4.4 of the route study: the section normal
and chordwise coefficients are turned into lift and drag, the lift is scaled by the Helmbold
slope ratio ``a / a0``, the induced drag ``CL**2 / (pi A)`` of the elliptic wing is added, and the
result is turned back into normal and chordwise coefficients with the geometric angle of attack.
In attached flow this is lifting-line theory: the lift vector tilts back by the elliptic induced
angle ``alpha_i = CL / (pi A)``, so the chordwise (thrust) coefficient becomes
``CL (alpha - alpha_i)`` instead of the section's ``a0 alpha**2``.

All angles in radians; coefficients are dimensionless and refer to the local chord.

References
----------
Helmbold, H. B. (1942). Der unverwundene Ellipsenflügel als tragende Fläche. Jahrbuch der
    deutschen Luftfahrtforschung, I 111-113.
Faltinsen, O. M. (2005). Hydrodynamics of High-Speed Marine Vehicles, ch. 6. Cambridge Univ. Press.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import UserInputError

__all__ = [
    "prandtl_lift_slope",
    "helmbold_lift_slope",
    "helmbold_lift_ratio",
    "induced_angle",
    "induced_drag",
    "aspect_ratio",
    "finite_span_correction",
    "TWO_PI",
]

TWO_PI = 2.0 * np.pi


def _check_aspect_ratio(aspect_ratio: ArrayLike) -> NDArray[np.float64]:
    a = np.asarray(aspect_ratio, dtype=float)
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise UserInputError(f"aspect_ratio must be finite and > 0 (got {aspect_ratio!r})")
    return a


def prandtl_lift_slope(aspect_ratio: ArrayLike, a0: ArrayLike = TWO_PI) -> NDArray[np.float64]:
    """Lift slope of an elliptic wing by Prandtl's lifting-line theory.

    Parameters
    ----------
    aspect_ratio
        Effective aspect ratio ``A = b**2 / S`` (with any reflection plane already counted). [-]
    a0
        Section (2-D) lift slope. [1/rad]

    Returns
    -------
    numpy.ndarray
        3-D lift slope ``dCL/dalpha = a0 / (1 + a0 / (pi A))``. [1/rad]

    Notes
    -----
    With ``a0 = 2 pi`` this is the familiar ``2 pi A / (A + 2)``.
    """
    a = _check_aspect_ratio(aspect_ratio)
    a0 = np.asarray(a0, dtype=float)
    return a0 / (1.0 + a0 / (np.pi * a))


def helmbold_lift_slope(aspect_ratio: ArrayLike, a0: ArrayLike = TWO_PI) -> NDArray[np.float64]:
    """Lift slope of an elliptic wing by Helmbold's formula.

    Parameters
    ----------
    aspect_ratio
        Effective aspect ratio ``A``. [-]
    a0
        Section (2-D) lift slope. [1/rad]

    Returns
    -------
    numpy.ndarray
        ``dCL/dalpha = a0 / (sqrt(1 + (a0 / (pi A))**2) + a0 / (pi A))``. [1/rad]

    Notes
    -----
    With ``a0 = 2 pi`` this is ``2 pi A / (2 + sqrt(A**2 + 4))``. It tends to Prandtl's slope as
    ``A -> inf`` and to the slender-wing slope ``pi A / 2`` as ``A -> 0``.
    """
    a = _check_aspect_ratio(aspect_ratio)
    a0 = np.asarray(a0, dtype=float)
    x = a0 / (np.pi * a)
    return a0 / (np.sqrt(1.0 + x * x) + x)


def helmbold_lift_ratio(aspect_ratio: ArrayLike, a0: ArrayLike = TWO_PI) -> NDArray[np.float64]:
    """Ratio of Helmbold's 3-D lift slope to the section slope, ``a / a0``. [-]"""
    return helmbold_lift_slope(aspect_ratio, a0) / np.asarray(a0, dtype=float)


def induced_angle(cl: ArrayLike, aspect_ratio: ArrayLike) -> NDArray[np.float64]:
    """Induced angle of an elliptically loaded wing, ``alpha_i = CL / (pi A)``. [rad]

    Parameters
    ----------
    cl
        Wing (3-D) lift coefficient. [-]
    aspect_ratio
        Effective aspect ratio. [-]
    """
    return np.asarray(cl, dtype=float) / (np.pi * _check_aspect_ratio(aspect_ratio))


def induced_drag(
    cl: ArrayLike, aspect_ratio: ArrayLike, span_efficiency: float = 1.0
) -> NDArray[np.float64]:
    """Induced drag coefficient ``CDi = CL**2 / (pi e A)``. [-]

    Parameters
    ----------
    cl
        Wing (3-D) lift coefficient. [-]
    aspect_ratio
        Effective aspect ratio. [-]
    span_efficiency
        Oswald/span efficiency ``e``; 1 for elliptic loading. [-]
    """
    if not 0 < span_efficiency <= 1:
        raise UserInputError(f"span_efficiency must be in (0, 1] (got {span_efficiency})")
    cl = np.asarray(cl, dtype=float)
    return cl * cl / (np.pi * span_efficiency * _check_aspect_ratio(aspect_ratio))


def aspect_ratio(
    span_m: float, root_chord_m: float, tip_chord_m: float, root_on_wall: bool = True
) -> float:
    """Effective aspect ratio of a straight-tapered foil.

    Parameters
    ----------
    span_m
        Span of one foil, root to tip. [m]
    root_chord_m, tip_chord_m
        Chords at root and tip. [m]
    root_on_wall
        True: the root sits on a reflection plane (the hull), so the foil and its image form a
        wing of span ``2 b`` and area ``2 S``, ``A = 2 b**2 / S``. False: free root,
        ``A = b**2 / S``.

    Returns
    -------
    float
        Effective aspect ratio. [-]

    Notes
    -----
    For the route study's foil (b = 8.5 m, chords 3.2/2.0 m, S = 22.1 m^2): 6.54 with the hull as
    a mirror, 3.27 with a free root.
    """
    if min(span_m, root_chord_m, tip_chord_m) <= 0:
        raise UserInputError("span_m, root_chord_m and tip_chord_m must be > 0")
    area = 0.5 * (root_chord_m + tip_chord_m) * span_m
    ar = span_m * span_m / area
    return float(2.0 * ar if root_on_wall else ar)


def finite_span_correction(
    cn: ArrayLike,
    cc: ArrayLike,
    alpha_rad: ArrayLike,
    aspect_ratio: ArrayLike,
    a0: ArrayLike = TWO_PI,
    span_efficiency: float = 1.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Turn section normal/chordwise coefficients into finite-span ones (Helmbold).

    Parameters
    ----------
    cn, cc
        Section normal and chordwise force coefficients (chordwise positive towards the leading
        edge). [-]
    alpha_rad
        Geometric angle of attack, between the inflow and the chord. [rad]
    aspect_ratio
        Effective aspect ratio (``inf`` leaves the coefficients 2-D). [-]
    a0
        Section lift slope used in Helmbold's ratio. [1/rad]
    span_efficiency
        Span efficiency ``e`` in the induced drag. [-]

    Returns
    -------
    cn3, cc3, cl3, cd3 : numpy.ndarray
        Finite-span normal, chordwise, lift and drag coefficients. [-]

    Notes
    -----
    ``cl2 = cn cos a + cc sin a``, ``cd2 = cn sin a - cc cos a``;
    ``cl3 = (a_H / a0) cl2`` with Helmbold's slope ``a_H``; ``cd3 = cd2 + cl3**2 / (pi e A)``;
    ``cn3 = cl3 cos a + cd3 sin a``, ``cc3 = cl3 sin a - cd3 cos a``.
    Odd/even symmetry is kept: ``cn3`` is odd in ``alpha``, ``cc3`` even.
    """
    cn = np.asarray(cn, dtype=float)
    cc = np.asarray(cc, dtype=float)
    a = np.asarray(alpha_rad, dtype=float)
    ar = np.asarray(aspect_ratio, dtype=float)
    ca, sa = np.cos(a), np.sin(a)
    cl2 = cn * ca + cc * sa
    cd2 = cn * sa - cc * ca
    if np.all(np.isinf(ar)):
        return cn.copy(), cc.copy(), cl2, cd2
    k = helmbold_lift_ratio(ar, a0)
    cl3 = k * cl2
    cd3 = cd2 + induced_drag(cl3, ar, span_efficiency)
    return cl3 * ca + cd3 * sa, cl3 * sa - cd3 * ca, cl3, cd3
