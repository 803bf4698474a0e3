"""Ratios of the spectral mean periods to the peak period under the Pierson-Moskowitz spectrum.

A hindcast that carries no peak period (some ERA-Interim and CMEMS downloads) still carries mean
periods. The performance tables are built on Pierson-Moskowitz seas parametrised by Tp, so the
reader converts a mean period to the Tp of the PM spectrum that has that mean period, and says so
in the output metadata (``period_kind``).

Notes
-----
Write the PM spectrum as S(w) = A w^-5 exp(-B w^-4) (any A; B = 5/4 w_p^4). Its moments
m_n = int_0^inf w^n S(w) dw follow with x = B w^-4 as

    m_n = (A / 4) B^((n - 4) / 4) Gamma((4 - n) / 4),

so with T_p = 2 pi / w_p = 2 pi (5 / (4 B))^(1/4):

    T_m01  = 2 pi m0 / m1        = T_p (4/5)^(1/4) / Gamma(3/4)          = 0.77177 T_p
    T_m02  = 2 pi sqrt(m0 / m2)  = T_p (4/5)^(1/4) / Gamma(1/2)^(1/2)    = 0.71037 T_p
    T_m-10 = 2 pi m-1 / m0       = T_p (4/5)^(1/4) Gamma(5/4)            = 0.85722 T_p

(m_{-1} is finite: its Gamma argument 5/4 is positive). tests/test_hindcast_periods.py checks the
three ratios against a numerical integration of the spectrum.
"""

from __future__ import annotations

from math import gamma

import numpy as np

__all__ = ["TM01_OVER_TP", "TM02_OVER_TP", "TM10_OVER_TP", "PERIOD_RATIO", "tp_from_mean_period"]

_K = (4.0 / 5.0) ** 0.25
#: T_m01 / T_p for the Pierson-Moskowitz spectrum. [-]
TM01_OVER_TP = _K / gamma(0.75)
#: T_m02 (zero-crossing) / T_p for the Pierson-Moskowitz spectrum. [-]
TM02_OVER_TP = _K / gamma(0.5) ** 0.5
#: T_m-1,0 (energy period, ERA5 ``mwp``) / T_p for the Pierson-Moskowitz spectrum. [-]
TM10_OVER_TP = _K * gamma(1.25)

#: Ratio mean period / T_p by period kind.
PERIOD_RATIO = {"tm01": TM01_OVER_TP, "tm02": TM02_OVER_TP, "tm10": TM10_OVER_TP}


def tp_from_mean_period(period_s: np.ndarray, kind: str) -> np.ndarray:
    """Peak period of the Pierson-Moskowitz spectrum that has the given mean period.

    Parameters
    ----------
    period_s
        Mean wave period of kind ``kind``. [s]
    kind
        ``"tm01"`` (m0/m1), ``"tm02"`` (sqrt(m0/m2), zero-crossing) or ``"tm10"`` (m-1/m0).

    Returns
    -------
    numpy.ndarray
        Peak period T_p. [s]
    """
    try:
        ratio = PERIOD_RATIO[kind]
    except KeyError:
        raise ValueError(
            f"unknown mean-period kind {kind!r}; use one of {sorted(PERIOD_RATIO)}"
        ) from None
    return np.asarray(period_s, dtype=float) / ratio
