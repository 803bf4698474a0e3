"""Linear frequency-domain lift of the bow foils in the heave-pitch equations (one-way, as VERES).

Each spanwise foil section ``j`` (see :mod:`wavefoil_routes.foil.geometry`) feels the normal
component of the water velocity relative to it,

    w_n = n . (u_wave - u_section),

with ``u_wave`` the incident-wave orbital velocity at the section's depth and ``u_section`` the
section's velocity including the apparent inflow change of a pitched hull at speed. For heave
and pitch only (no sway, roll, yaw) the section's effective vertical velocity is

    V_j = i omega_e (eta3 - x_j eta5) + U eta5

(bow-down pitch at forward speed presents the foil nose-down to the inflow). The normal force of
the section is the circulatory lift of a thin aerofoil with Theodorsen's lift-deficiency
function, with Prandtl's finite-span lift slope,

    F_n,j = 1/2 rho U^2 S_j (dC_L/d alpha) C(k_j) w_n / U,    k_j = omega_e c_j / (2 U),

acting along the foil normal ``n = (0, +-sin gamma, cos gamma)`` (span slope ``gamma``): its
vertical part ``F_n n_z`` enters heave and ``-x_j F_n n_z`` pitch. Moving the motion-dependent
part to the left-hand side gives the foil damping (``Re C``), added mass (``Im C``), a pitch-heave
coupling and a (destabilising, the foils being forward) pitch stiffness; the wave part is the
foil's wave excitation. As in the route study (and VERES), there is no chordwise force, no stall,
no non-circulatory added mass and no lift at zero speed; free-surface and hull interference on
the foil are neglected.

References
----------
Theodorsen, T. (1935). General theory of aerodynamic instability and the mechanism of flutter.
    NACA Report 496.
Boeckmann, E. (2015). Wave propulsion of ships. PhD thesis, NTNU (the VERES foil model).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import hankel2

from ..foil.finite_span import prandtl_lift_slope
from ..foil.geometry import FoilSections

__all__ = ["theodorsen", "FoilTerms", "foil_terms"]


def theodorsen(k: ArrayLike) -> NDArray[np.complex128]:
    """Theodorsen's lift-deficiency function ``C(k)`` for a time factor ``exp(i omega t)``.

    Parameters
    ----------
    k
        Reduced frequency ``omega c / (2 U)``, >= 0. [-]

    Returns
    -------
    numpy.ndarray
        ``C(k) = H1(k) / (H1(k) + i H0(k))`` with Hankel functions of the second kind; ``C(0) = 1``,
        ``C -> 1/2`` as ``k -> inf``. [-]
    """
    k = np.asarray(k, dtype=float)
    out = np.ones(k.shape, dtype=complex)
    pos = k > 1e-8
    kk = k[pos]
    h1 = hankel2(1, kk)
    h0 = hankel2(0, kk)
    out[pos] = h1 / (h1 + 1j * h0)
    return out


@dataclass(frozen=True)
class FoilTerms:
    """Foil contributions to ``Z eta = F`` (arrays broadcast over the solution grid)."""

    z33: NDArray[np.complex128]
    z35: NDArray[np.complex128]
    z53: NDArray[np.complex128]
    z55: NDArray[np.complex128]
    f3: NDArray[np.complex128]  #: wave excitation per unit wave amplitude [N/m]
    f5: NDArray[np.complex128]  #: [N m/m]


def foil_terms(
    fs: FoilSections,
    speed_m_s: NDArray[np.float64],
    omega_e_rad_s: NDArray[np.float64],
    omega_rad_s: NDArray[np.float64],
    heading_rad: NDArray[np.float64],
    sign: NDArray[np.float64],
    rho: float,
    g: float,
) -> FoilTerms:
    """Foil impedance and wave excitation on a grid.

    Parameters
    ----------
    fs
        Foil sections.
    speed_m_s, omega_e_rad_s, omega_rad_s, heading_rad, sign
        Arrays of one shape ``P``: ship speed [m/s], *absolute value* of the encounter frequency
        used as the solution frequency [rad/s], wave frequency [rad/s], relative heading [rad] and
        the sign of the true encounter frequency (for ``omega_e < 0`` the wave is conjugated so
        that the problem is solved at ``|omega_e|``; see :mod:`.strip_theory`). [-]
    rho, g
        Water density [kg/m^3] and gravity [m/s^2].

    Returns
    -------
    FoilTerms
        Arrays of shape ``P``.
    """
    u = speed_m_s[..., None]
    we = omega_e_rad_s[..., None]
    w0 = omega_rad_s[..., None]
    beta = heading_rad[..., None]
    s = sign[..., None]
    k = w0 * w0 / g
    slope = prandtl_lift_slope(fs.aspect_ratio)
    kred = np.where(u > 0, we * fs.chord_m / (2.0 * np.maximum(u, 1e-12)), 0.0)
    cq = 0.5 * rho * u * fs.area_m2 * slope * theodorsen(kred)  # N per (m/s) of normal velocity
    nz = fs.normal[:, 2]
    ny = fs.normal[:, 1]
    x = fs.x_m
    # incident wave at the section, per unit amplitude (conjugated when sign < 0)
    phase = np.exp(-1j * s * k * (x * np.cos(beta) + fs.y_m * np.sin(beta)))
    decay = np.exp(k * fs.z_m)
    w_vert = 1j * s * w0 * decay * phase
    v_lat = w0 * np.sin(beta) * decay * phase
    wn = nz * w_vert + ny * v_lat
    cz = cq * nz * nz
    return FoilTerms(
        z33=np.sum(cz * 1j * we, axis=-1),
        z35=np.sum(cz * (u - 1j * we * x), axis=-1),
        z53=np.sum(-x * cz * 1j * we, axis=-1),
        z55=np.sum(-x * cz * (u - 1j * we * x), axis=-1),
        f3=np.sum(cq * nz * wn, axis=-1),
        f5=np.sum(-x * cq * nz * wn, axis=-1),
    )
