"""Hull geometry and hydrostatics: sections from an offsets file or a parametric hull.

A :class:`Hull` is a set of transverse sections along the waterline, each with its waterline
half-breadth ``b``, local draught ``T`` and immersed area ``A``; strip theory needs nothing more.
Sections are placed in the seakeeping axes of the conventions: ``x`` forward from the
longitudinal centre of buoyancy (taken equal to the LCG), on the calm waterline.

Two sources:

* :func:`hull_from_offsets` - stations x waterlines half-breadths, e.g. read by
  :func:`read_offsets` from a CSV with the layout documented there;
* :func:`parametric_hull` - for ships whose lines are not public (the route study's case vessel):
  sectional-area curve and waterline from power-law forms that reproduce CP, CWP and the LCB on
  the waterline length, midship area coefficient CM, and Lewis-form sections (see
  :mod:`wavefoil_routes.ship.lewis`). Where a Lewis form cannot carry a section's area
  coefficient (fine, wide ends), the local draught is reduced (a cut-up/forefoot), which keeps
  the section area, hence the volume and the waterplane.

Form coefficients are referred to the waterline length ``Lwl``, ``B`` and ``T``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.optimize import brentq, fsolve

from ..config import HullConfig
from ..errors import UserInputError
from .lewis import LewisForm, lewis_contour, lewis_form, lewis_sigma_limits

__all__ = [
    "Hull",
    "parametric_hull",
    "hull_from_offsets",
    "offsets_from_stations",
    "read_offsets",
    "wigley_offsets",
    "hull_from_config",
    "hydrostatics",
    "OFFSETS_COLUMNS",
]

#: Required columns of an offsets CSV (see :func:`read_offsets`).
OFFSETS_COLUMNS = ("x_m", "z_m", "half_breadth_m")


@dataclass(frozen=True)
class Hull:
    """Sections of a hull at one loading condition.

    All arrays have one entry per station, ordered from aft to forward.
    """

    name: str
    x_m: NDArray[np.float64]  #: station position, forward of the LCB [m]
    half_breadth_m: NDArray[np.float64]  #: waterline half-breadth b [m]
    draught_m: NDArray[np.float64]  #: local draught T(x) [m]
    area_m2: NDArray[np.float64]  #: immersed section area A (both sides) [m^2]
    kb_section_m: NDArray[np.float64]  #: depth of each section's centroid below the WL [m]
    girth_m: NDArray[np.float64]  #: wetted girth of each section (both sides) [m]
    x_ap_m: float  #: position of the aft perpendicular in these axes [m]
    lpp_m: float  #: length between perpendiculars [m]
    draught_design_m: float  #: draught amidships [m]
    beam_m: float  #: maximum waterline breadth [m]
    source: str  #: "parametric" or the offsets file
    wetted_surface_m2: float  #: from the 3-D surface of the sections [m^2]

    @property
    def lewis(self) -> LewisForm:
        """Lewis forms of the sections (same order)."""
        return lewis_form(self.half_breadth_m, self.draught_m, self.area_m2)

    @property
    def lwl_m(self) -> float:
        """Waterline length, between the first and last section with a beam. [m]"""
        live = np.nonzero(self.half_breadth_m > 0)[0]
        lo, hi = max(live[0] - 1, 0), min(live[-1] + 1, self.x_m.size - 1)
        return float(self.x_m[hi] - self.x_m[lo])

    def half_breadth_at(self, x_m: float, depth_m: float) -> float:
        """Half-breadth of the hull at ``x`` (ship axes) and ``depth`` below the waterline. [m]

        Interpolated between the Lewis contours of the neighbouring stations; 0 below the keel.
        """
        theta = np.linspace(0.0, 0.5 * np.pi, 400)
        xh, yd = lewis_contour(self.lewis, theta)
        out = np.zeros(self.x_m.size)
        for i in range(self.x_m.size):
            if self.half_breadth_m[i] <= 0 or depth_m > yd[i].max():
                continue
            order = np.argsort(yd[i])
            out[i] = np.interp(depth_m, yd[i][order], xh[i][order])
        return float(np.interp(x_m, self.x_m, out))


# ----------------------------------------------------------------------------------------------
# Geometry of Lewis-form sections
# ----------------------------------------------------------------------------------------------


def _lewis_geometry(form: LewisForm, n_theta: int = 64) -> tuple[NDArray, NDArray, NDArray]:
    """Contour points (half section), girth and centroid depth of Lewis sections."""
    theta = np.linspace(0.0, 0.5 * np.pi, n_theta)
    xh, yd = lewis_contour(form, theta)
    seg = np.hypot(np.diff(xh, axis=-1), np.diff(yd, axis=-1))
    girth = 2.0 * seg.sum(axis=-1)
    # centroid depth of the half section (area between the contour, the centre plane and the WL)
    dxh = np.diff(xh, axis=-1)
    ym = 0.5 * (yd[..., 1:] + yd[..., :-1])
    area_half = np.sum(ym * dxh, axis=-1)
    moment = np.sum(0.5 * ym * ym * dxh, axis=-1)
    kb = np.where(area_half > 0, moment / np.where(area_half > 0, area_half, 1.0), 0.0)
    return np.stack([xh, yd]), girth, kb


def _surface_area(x: NDArray, xh: NDArray, yd: NDArray) -> float:
    """Wetted area of both sides of a surface given as contours ``(xh, yd)`` at stations ``x``."""
    pts = np.stack([np.broadcast_to(x[:, None], xh.shape), xh, yd], axis=-1)
    d1 = pts[1:, 1:] - pts[:-1, :-1]
    d2 = pts[1:, :-1] - pts[:-1, 1:]
    return float(2.0 * 0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1).sum())


def _power_form_coefficient(n: float) -> float:
    return n / (n + 1.0)


def _cut_up_draught(b: NDArray, a: NDArray, t_design: float) -> NDArray:
    """Largest draught <= ``t_design`` at which a Lewis form carries area ``a``, beam ``2b``."""
    t = np.full(b.shape, t_design)
    for i in np.nonzero((b > 0) & (a > 0))[0]:

        def excess(tt: float, i: int = i) -> float:
            smin, _ = lewis_sigma_limits(b[i] / tt)
            return a[i] / (2.0 * b[i] * tt) - float(smin) * 1.03

        if excess(t_design) >= 0:
            continue
        lo = 1e-3 * t_design
        if excess(lo) < 0:  # pragma: no cover - cannot happen for a > 0
            continue
        t[i] = brentq(excess, lo, t_design, xtol=1e-6)
    return t


def parametric_hull(
    lpp_m: float,
    lwl_m: float,
    beam_m: float,
    draught_m: float,
    cb: float,
    cm: float,
    cwp: float,
    lcb_from_ap_m: float | None = None,
    aft_overhang_m: float | None = None,
    waterline_fore_aft_split: float = 0.06,
    n_stations: int = 81,
    name: str = "parametric",
) -> Hull:
    """A hull generated from main particulars (power-law forms, Lewis sections).

    Parameters
    ----------
    lpp_m, lwl_m, beam_m, draught_m
        Main dimensions. [m]
    cb, cm, cwp
        Block, midship-area and waterplane-area coefficients on ``Lwl``, ``B``, ``T``. [-]
        (The prismatic coefficient follows as ``cb / cm``.)
    lcb_from_ap_m
        LCB forward of the AP; default the middle of the waterline. [m]
    aft_overhang_m
        Length of waterline aft of the AP; default half of ``Lwl - Lpp``. [m]
    waterline_fore_aft_split
        The waterline coefficient of the fore body is ``cwp - split`` and of the aft body
        ``cwp + split`` (fuller stern, finer bow). [-]
    n_stations
        Number of stations along the waterline (ends included). [-]
    name
        Label. [-]

    Returns
    -------
    Hull

    Notes
    -----
    With ``xi`` in [0, 1] along the waterline from its aft end and the maximum section at
    ``xi_m``, the sectional-area curve is ``A/A_M = 1 - |t|**n_a`` aft and ``1 - |t|**n_f``
    forward, ``t = (xi - xi_m)/xi_m`` or ``(xi - xi_m)/(1 - xi_m)``; ``n_a``, ``n_f`` and
    ``xi_m`` solve CP, the LCB and ``ln(n_a/n_f) = ln(m_a/m_f)/4`` (the sectional-area curve is
    a quarter as asymmetric, in log exponent, as the waterline). The waterline is
    ``b/b_M = 1 - |t|**m`` with ``m/(m+1)`` the fore- and aft-body waterline coefficients.
    """
    if not 0.3 < cb <= cm <= 1.0:
        raise UserInputError(f"need 0.3 < cb <= cm <= 1 (got cb={cb}, cm={cm})")
    if not cb < cwp <= 1.0:
        raise UserInputError(f"need cb < cwp <= 1 (got cb={cb}, cwp={cwp})")
    cp = cb / cm
    over = 0.5 * (lwl_m - lpp_m) if aft_overhang_m is None else aft_overhang_m
    x_aft_from_ap = -over
    lcb = (x_aft_from_ap + 0.5 * lwl_m) if lcb_from_ap_m is None else lcb_from_ap_m
    xi_lcb = (lcb - x_aft_from_ap) / lwl_m

    cw_f = cwp - waterline_fore_aft_split
    cw_a = cwp + waterline_fore_aft_split
    if not (0.5 < cw_f < 1.0 and 0.5 < cw_a < 1.0):
        raise UserInputError(
            "waterline_fore_aft_split leaves a waterline coefficient outside 0.5-1"
        )
    m_f, m_a = cw_f / (1 - cw_f), cw_a / (1 - cw_a)

    def sac_equations(p: NDArray) -> list[float]:
        n_a, n_f, xi_m = p
        cpa = _power_form_coefficient(n_a)
        cpf = _power_form_coefficient(n_f)
        area = xi_m * cpa + (1 - xi_m) * cpf
        mom = xi_m**2 * (0.5 - 1.0 / ((n_a + 1) * (n_a + 2))) + (1 - xi_m) * (
            xi_m * cpf + (1 - xi_m) * (0.5 - 1.0 / (n_f + 2))
        )
        return [area - cp, mom / area - xi_lcb, np.log(n_a / n_f) - 0.25 * np.log(m_a / m_f)]

    n_a, n_f, xi_m = fsolve(sac_equations, [1.6, 1.6, 0.5], xtol=1e-12)
    if not (n_a > 0.2 and n_f > 0.2 and 0.2 < xi_m < 0.8):
        raise UserInputError(
            f"cannot build a sectional-area curve for CP={cp:.3f} and LCB at {xi_lcb:.3f} Lwl"
        )
    # fore/aft waterline coefficients must also integrate to cwp about the same xi_m
    for _ in range(50):
        cw_now = xi_m * _power_form_coefficient(m_a) + (1 - xi_m) * _power_form_coefficient(m_f)
        if abs(cw_now - cwp) < 1e-12:
            break
        scale = 1 + 2.0 * (cwp - cw_now)
        m_a *= scale
        m_f *= scale

    xi = np.linspace(0.0, 1.0, n_stations)
    aft = xi <= xi_m
    t = np.where(aft, (xi_m - xi) / xi_m, (xi - xi_m) / (1 - xi_m))
    sac = 1.0 - t ** np.where(aft, n_a, n_f)
    wl = 1.0 - t ** np.where(aft, m_a, m_f)
    b_max = 0.5 * beam_m
    area = cm * beam_m * draught_m * np.clip(sac, 0.0, None)
    b = b_max * np.clip(wl, 0.0, None)
    area[[0, -1]] = 0.0
    b[[0, -1]] = 0.0
    t_loc = _cut_up_draught(b, area, draught_m)
    x_from_ap = x_aft_from_ap + xi * lwl_m
    x = x_from_ap - lcb
    return _hull_from_lewis_sections(
        name, x, b, t_loc, area, x_ap_m=-lcb, lpp_m=lpp_m, draught_m=draught_m, beam_m=beam_m
    )


def _hull_from_lewis_sections(
    name: str,
    x: NDArray,
    b: NDArray,
    t: NDArray,
    area: NDArray,
    x_ap_m: float,
    lpp_m: float,
    draught_m: float,
    beam_m: float,
) -> Hull:
    form = lewis_form(b, t, area)
    (xh, yd), girth, kb = _lewis_geometry(form)
    girth = np.where(b > 0, girth, 0.0)
    return Hull(
        name=name,
        x_m=x,
        half_breadth_m=b,
        draught_m=t,
        area_m2=area,
        kb_section_m=kb,
        girth_m=girth,
        x_ap_m=float(x_ap_m),
        lpp_m=float(lpp_m),
        draught_design_m=float(draught_m),
        beam_m=float(beam_m),
        source="parametric",
        wetted_surface_m2=_surface_area(x, xh, yd),
    )


# ----------------------------------------------------------------------------------------------
# Offsets
# ----------------------------------------------------------------------------------------------


def read_offsets(path: Path | str) -> pd.DataFrame:
    """Read an offsets CSV.

    Layout: one row per (station, waterline) point, ``#`` comment lines allowed, columns

    * ``x_m`` - station position forward of the aft perpendicular [m];
    * ``z_m`` - height of the waterline above the baseline (keel) [m];
    * ``half_breadth_m`` - half-breadth of the moulded surface there [m].

    Every station must list the same waterlines, from the baseline up to at least the draught.
    Extra columns are ignored.
    """
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path}: offsets file not found")
    try:
        df = pd.read_csv(path, comment="#")
    except Exception as exc:  # pandas raises several types
        raise UserInputError(f"{path}: not a readable CSV ({exc})") from None
    missing = [c for c in OFFSETS_COLUMNS if c not in df.columns]
    if missing:
        raise UserInputError(f"{path}: missing column(s) {', '.join(missing)}")
    if (df["half_breadth_m"] < 0).any() or df[list(OFFSETS_COLUMNS)].isna().any().any():
        raise UserInputError(f"{path}: half_breadth_m must be >= 0 and no value may be empty")
    return df[list(OFFSETS_COLUMNS)].astype(float)


def wigley_offsets(
    length_m: float,
    beam_m: float,
    draught_m: float,
    variant: str = "III",
    n_x: int = 41,
    n_z: int = 21,
) -> pd.DataFrame:
    """Offsets of Journee's (1992) Wigley hulls in the layout of :func:`read_offsets`.

    ``y = B/2 (1 - zeta**2)(1 - xi**2)(1 + 0.2 xi**2)
    + B/2 alpha zeta**2 (1 - zeta**8)(1 - xi**2)**4``
    with ``xi = 2x/L``, ``zeta = z/T`` (depth), and ``alpha = 1`` for variants I/II, 0 for III/IV.
    """
    alpha = {"I": 1.0, "II": 1.0, "III": 0.0, "IV": 0.0}.get(variant)
    if alpha is None:
        raise UserInputError(f"unknown Wigley variant {variant!r} (I, II, III, IV)")
    xs = np.linspace(-0.5 * length_m, 0.5 * length_m, n_x)
    zs = np.linspace(0.0, draught_m, n_z)  # above the keel
    xg, zg = np.meshgrid(xs, zs, indexing="ij")
    xi = 2.0 * xg / length_m
    ze = (draught_m - zg) / draught_m
    y = (
        0.5
        * beam_m
        * (
            (1 - ze**2) * (1 - xi**2) * (1 + 0.2 * xi**2)
            + alpha * ze**2 * (1 - ze**8) * (1 - xi**2) ** 4
        )
    )
    return pd.DataFrame(
        {
            "x_m": (xg + 0.5 * length_m).ravel(),
            "z_m": zg.ravel(),
            "half_breadth_m": np.clip(y, 0.0, None).ravel(),
        }
    )


def offsets_from_stations(points: pd.DataFrame, waterlines_z_m: NDArray) -> pd.DataFrame:
    """An offsets table (:data:`OFFSETS_COLUMNS`) from section points given station by station.

    A lines plan or a seakeeping code's export gives each station its own points; the strip
    theory needs stations x common waterlines. Each station's half-breadths are interpolated
    linearly onto ``waterlines_z_m``, zero below its lowest point (a rising keel line) and held
    at its highest point above it.

    Parameters
    ----------
    points
        Columns ``station``, ``x_m`` (one value per station), ``z_m`` above the baseline and
        ``y_m`` (half-breadth). [-, m, m, m]
    waterlines_z_m
        Common waterlines, increasing, from the baseline (0) to at least the draught. [m]
    """
    zs = np.asarray(waterlines_z_m, dtype=float)
    parts = []
    for _, st in points.groupby("station", sort=True):
        st = st.sort_values("z_m")
        y = np.interp(zs, st["z_m"].to_numpy(), st["y_m"].to_numpy(), left=0.0)
        parts.append(pd.DataFrame({"x_m": st["x_m"].iloc[0], "z_m": zs, "half_breadth_m": y}))
    return pd.concat(parts, ignore_index=True)


def hull_from_offsets(
    offsets: pd.DataFrame,
    draught_m: float,
    lpp_m: float,
    name: str = "offsets",
    source: str = "offsets",
) -> Hull:
    """Sections (b, T, A) from an offsets table; the origin is put at the computed LCB.

    Parameters
    ----------
    offsets
        Table with the columns of :data:`OFFSETS_COLUMNS` (``x_m`` from the AP, ``z_m`` above
        the baseline).
    draught_m
        Draught of the calm waterline above the baseline. [m]
    lpp_m
        Length between perpendiculars. [m]
    """
    df = offsets.sort_values(["x_m", "z_m"])
    xs = np.unique(df["x_m"].to_numpy())
    zs = np.unique(df["z_m"].to_numpy())
    if zs.min() > 1e-9 * max(draught_m, 1.0) or zs.max() < draught_m * (1 - 1e-9):
        raise UserInputError(
            f"offsets: waterlines must span the baseline (z=0) to the draught {draught_m} m"
        )
    try:
        y = df.pivot_table(index="x_m", columns="z_m", values="half_breadth_m").to_numpy()
    except Exception as exc:  # pragma: no cover
        raise UserInputError(f"offsets: cannot arrange as stations x waterlines ({exc})") from None
    if np.isnan(y).any():
        raise UserInputError("offsets: every station must list the same waterlines")
    # resample each station onto a fine vertical grid up to the draught
    zf = np.linspace(0.0, draught_m, 61)
    yf = np.array([np.interp(zf, zs, row) for row in y])
    depth = draught_m - zf  # below the waterline
    b = yf[:, -1]
    area = 2.0 * np.trapezoid(yf, zf, axis=1)
    moment = 2.0 * np.trapezoid(yf * depth, zf, axis=1)
    kb = np.where(area > 0, moment / np.where(area > 0, area, 1.0), 0.0)
    # local draught: lowest point with a breadth
    has = yf > 1e-9 * max(b.max(), 1e-9)
    t_loc = np.where(has.any(axis=1), draught_m - zf[np.argmax(has, axis=1)], 0.0)
    # the keel point itself (first z with y>0 might sit on a flat bottom)
    t_loc = np.where(yf[:, 0] > 0, draught_m, t_loc)
    girth = np.zeros(xs.size)
    xh_list = []
    yd_list = []
    for i in range(xs.size):
        xh = np.concatenate([[0.0], yf[i]])
        yd = np.concatenate([[depth[0]], depth])
        xh_list.append(xh)
        yd_list.append(yd)
        girth[i] = 2.0 * np.hypot(np.diff(xh), np.diff(yd)).sum() * (b[i] > 0 or area[i] > 0)
    vol = np.trapezoid(area, xs)
    if vol <= 0:
        raise UserInputError("offsets: the immersed volume is zero")
    lcb = np.trapezoid(area * xs, xs) / vol
    x = xs - lcb
    return Hull(
        name=name,
        x_m=x,
        half_breadth_m=b,
        draught_m=t_loc,
        area_m2=area,
        kb_section_m=kb,
        girth_m=girth,
        x_ap_m=float(-lcb),
        lpp_m=float(lpp_m),
        draught_design_m=float(draught_m),
        beam_m=float(2 * yf.max()),
        source=source,
        wetted_surface_m2=_surface_area(x, np.array(xh_list), np.array(yd_list)),
    )


@functools.lru_cache(maxsize=32)
def _hull_from_config_cached(key: str, cfg_json: str) -> Hull:
    cfg = HullConfig.model_validate_json(cfg_json)
    if cfg.offsets_file is not None:
        df = read_offsets(cfg.offsets_file)
        return hull_from_offsets(
            df, cfg.draught_m, cfg.lpp_m, name=key, source=str(cfg.offsets_file)
        )
    return parametric_hull(
        lpp_m=cfg.lpp_m,
        lwl_m=cfg.lwl_m,
        beam_m=cfg.beam_m,
        draught_m=cfg.draught_m,
        cb=cfg.cb,
        cm=cfg.cm,
        cwp=cfg.cwp,
        lcb_from_ap_m=cfg.lcb_from_ap_m,
        name=key,
    )


def hull_from_config(hull: HullConfig, name: str = "hull") -> Hull:
    """The :class:`Hull` of a hull config: its offsets file if given, else the parametric hull.

    Cached on the config's content.
    """
    return _hull_from_config_cached(name, hull.model_dump_json())


# ----------------------------------------------------------------------------------------------
# Hydrostatics
# ----------------------------------------------------------------------------------------------


def hydrostatics(hull: Hull, kg_m: float | None = None) -> dict[str, float]:
    """Hydrostatic particulars of a hull at its calm waterline.

    Parameters
    ----------
    hull
        The hull.
    kg_m
        Vertical centre of gravity above the baseline; default: on the waterline (``KG = T``). [m]

    Returns
    -------
    dict
        ``volume_m3``, ``waterplane_area_m2``, ``wetted_surface_m2``, ``lcb_from_ap_m``,
        ``lcf_from_ap_m``, ``lcf_m`` (in ship axes), ``kb_m``, ``bm_l_m``, ``gm_l_m``,
        ``i_l_m4`` (waterplane second moment about the LCF), ``lwl_m``, ``cb``, ``cp``, ``cm``,
        ``cwp`` (on Lwl, B, T) and ``first_moment_waterplane_m3`` (about the origin).
    """
    x, b, a = hull.x_m, hull.half_breadth_m, hull.area_m2
    t = hull.draught_design_m
    vol = float(np.trapezoid(a, x))
    awp = float(np.trapezoid(2 * b, x))
    m1 = float(np.trapezoid(2 * b * x, x))
    lcf = m1 / awp
    i_origin = float(np.trapezoid(2 * b * x * x, x))
    i_l = i_origin - awp * lcf * lcf
    depth_b = float(np.trapezoid(a * hull.kb_section_m, x)) / vol  # centroid depth below WL
    kb = t - depth_b
    bm_l = i_l / vol
    kg = t if kg_m is None else kg_m
    lcb = float(np.trapezoid(a * x, x)) / vol
    lwl = hull.lwl_m
    a_mid = float(a.max())
    return {
        "volume_m3": vol,
        "waterplane_area_m2": awp,
        "wetted_surface_m2": hull.wetted_surface_m2,
        "lcb_from_ap_m": lcb - hull.x_ap_m,
        "lcf_from_ap_m": lcf - hull.x_ap_m,
        "lcf_m": lcf,
        "kb_m": kb,
        "bm_l_m": bm_l,
        "gm_l_m": kb + bm_l - kg,
        "i_l_m4": i_l,
        "first_moment_waterplane_m3": m1,
        "lwl_m": lwl,
        "cb": vol / (lwl * hull.beam_m * t),
        "cp": vol / (lwl * a_mid),
        "cm": a_mid / (hull.beam_m * t),
        "cwp": awp / (lwl * hull.beam_m),
    }
