"""Physical constants and unit conversions.

Everything inside the package is SI (m, s, kg, N, W, rad). Knots, degrees, kW and nautical miles
appear only at the edges: configs, CLI options and output columns, whose names carry the unit
(``speed_kn``, ``heading_deg``, ``brake_power_kw``).
"""

from __future__ import annotations

import numpy as np

#: Standard gravity. [m/s^2]
G = 9.80665
#: Sea-water density at 15 degC (ITTC 7.5-02-01-03). [kg/m^3]
RHO_WATER = 1025.0
#: Kinematic viscosity of sea water at 15 degC (ITTC 7.5-02-01-03). [m^2/s]
NU_WATER = 1.18831e-6
#: Air density at 15 degC, sea level (ISO 2533). [kg/m^3]
RHO_AIR = 1.225

#: One international knot. [m/s]
KNOT = 1852.0 / 3600.0
#: One international nautical mile. [m]
NAUTICAL_MILE = 1852.0


def kn_to_m_s(v_kn):
    """Speed in knots to metres per second. [kn] -> [m/s]"""
    return np.asarray(v_kn, dtype=float) * KNOT


def m_s_to_kn(v):
    """Speed in metres per second to knots. [m/s] -> [kn]"""
    return np.asarray(v, dtype=float) / KNOT


def kw_to_w(p_kw):
    """Power in kilowatts to watts. [kW] -> [W]"""
    return np.asarray(p_kw, dtype=float) * 1e3


def w_to_kw(p):
    """Power in watts to kilowatts. [W] -> [kW]"""
    return np.asarray(p, dtype=float) * 1e-3
