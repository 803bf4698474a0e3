"""Static section coefficients: packaged tables (NACA 0015, Sheldahl & Klimas 1981) and user CSVs.

A :class:`SectionTable` holds ``cl(alpha)`` and ``cd(alpha)`` of one section at one Reynolds
number and answers lookups at any angle in radians, wrapped into (-pi, pi]. Between tabulated
angles it interpolates linearly (this is what reproduces the route study's "C_C < 0 for 29-49 deg"
from the Re = 1e7 table). A symmetric section is stored from 0 deg up and mirrored:
``cl(-a) = -cl(a)``, ``cd(-a) = cd(a)``, so ``cn`` is odd and ``cc`` even in ``alpha``.

Force coefficients refer to the chord: ``cn = cl cos a + cd sin a`` (normal, positive on the
suction side for positive ``a``) and ``cc = cl sin a - cd cos a`` (chordwise, positive towards the
leading edge, i.e. thrust for a foil whose chord lies along the ship's course).

Packaged sections
-----------------
``naca0015``: Sheldahl & Klimas (1981), SAND80-2114, 0-180 deg at Re = 1e4, 2e4, 4e4, 8e4, 1.6e5,
3.6e5, 7e5, 1e6, 2e6, 5e6 and 1e7 (``data/airfoils/naca0015_sheldahl_klimas.csv``, which cites
the source). Other Reynolds numbers are interpolated linearly in ``log10(Re)`` between the two
bracketing tables, angle by angle; outside 1e4..1e7 the nearest table is used. The default is
Re = 1e7 (:data:`DEFAULT_REYNOLDS`), the table the route study used: at service speed the foil
runs at ``U c / nu`` of about 1.6e7, above the highest table, so a computed Re would pick the
1e7 table anyway there.

User sections
-------------
A CSV file with columns ``alpha_deg, cl, cd`` (``#`` comment lines allowed). ``alpha_deg`` must be
strictly increasing, within [-180, 180], and either start at 0 (a symmetric section, mirrored to
negative angles) or span negative and positive angles (used as given). No NaN; ``cd >= 0``.
Lookups outside the tabulated range raise :class:`SectionRangeError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from ..errors import UserInputError

__all__ = [
    "DEFAULT_REYNOLDS",
    "PACKAGED_SECTIONS",
    "SectionTable",
    "SectionRangeError",
    "load_section",
    "read_section_csv",
    "packaged_reynolds_numbers",
    "wrap_angle",
]

#: Reynolds number used when none is given (the route study's table). [-]
DEFAULT_REYNOLDS = 1.0e7
#: Angle range over which the lift and normal-force slopes are fitted through the origin. [deg]
SLOPE_FIT_DEG = 8.0

PACKAGED_SECTIONS: dict[str, str] = {
    "naca0015": "naca0015_sheldahl_klimas.csv",
}


class SectionRangeError(UserInputError):
    """An angle of attack outside the angles a section table covers."""


def wrap_angle(alpha_rad: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles into (-pi, pi]. [rad]"""
    a = np.asarray(alpha_rad, dtype=float)
    w = np.mod(a + np.pi, 2.0 * np.pi) - np.pi
    return np.where(w == -np.pi, np.pi, w)


@dataclass(frozen=True, eq=False)
class SectionTable:
    """Static lift and drag of a section at one Reynolds number.

    Attributes
    ----------
    name
        Section name or CSV path.
    alpha_deg
        Tabulated angles, strictly increasing. For a symmetric section they start at 0. [deg]
    cl, cd
        Lift and drag coefficients at ``alpha_deg``. [-]
    symmetric
        True if only 0 deg and up is stored and negative angles are mirrored.
    reynolds_number
        Reynolds number of the table, or None if unknown (user CSV). [-]
    source
        Where the numbers come from.
    """

    name: str
    alpha_deg: NDArray[np.float64]
    cl: NDArray[np.float64]
    cd: NDArray[np.float64]
    symmetric: bool = True
    reynolds_number: float | None = None
    source: str = ""
    _alpha_rad: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("alpha_deg", "cl", "cd"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        a = np.deg2rad(self.alpha_deg)
        a.setflags(write=False)
        object.__setattr__(self, "_alpha_rad", a)

    # ---- range ---------------------------------------------------------------------------
    @property
    def alpha_min_deg(self) -> float:
        """Lowest angle covered (mirrored for a symmetric section). [deg]"""
        return -float(self.alpha_deg[-1]) if self.symmetric else float(self.alpha_deg[0])

    @property
    def alpha_max_deg(self) -> float:
        """Highest angle covered. [deg]"""
        return float(self.alpha_deg[-1])

    @property
    def covers_full_circle(self) -> bool:
        """True if the table covers every angle from -180 to 180 deg."""
        return self.alpha_min_deg <= -180.0 + 1e-9 and self.alpha_max_deg >= 180.0 - 1e-9

    def check_range(self, alpha_rad: ArrayLike, what: str = "alpha") -> None:
        """Raise :class:`SectionRangeError` if any angle is outside the table. [rad]"""
        if self.covers_full_circle:
            return
        a = np.rad2deg(wrap_angle(alpha_rad))
        lo, hi = self.alpha_min_deg, self.alpha_max_deg
        if a.size and (np.nanmin(a) < lo - 1e-9 or np.nanmax(a) > hi + 1e-9):
            raise SectionRangeError(
                f"section '{self.name}' covers {what} from {lo:g} to {hi:g} deg; got "
                f"{np.nanmin(a):.3g} .. {np.nanmax(a):.3g} deg"
            )

    # ---- lookups -------------------------------------------------------------------------
    def lift_drag(self, alpha_rad: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Lift and drag coefficients at ``alpha_rad`` (wrapped, checked against the range).

        Parameters
        ----------
        alpha_rad
            Angle of attack. [rad]

        Returns
        -------
        cl, cd : numpy.ndarray
            Same shape as ``alpha_rad``. [-]
        """
        a = wrap_angle(alpha_rad)
        self.check_range(a)
        if self.symmetric:
            s = np.where(a < 0, -1.0, 1.0)
            aa = np.abs(a)
            return s * np.interp(aa, self._alpha_rad, self.cl), np.interp(
                aa, self._alpha_rad, self.cd
            )
        return np.interp(a, self._alpha_rad, self.cl), np.interp(a, self._alpha_rad, self.cd)

    def normal_chordwise(
        self, alpha_rad: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Normal and chordwise force coefficients ``cn, cc`` at ``alpha_rad``. [-]

        ``cn = cl cos a + cd sin a``; ``cc = cl sin a - cd cos a`` (positive towards the leading
        edge).
        """
        a = wrap_angle(alpha_rad)
        cl, cd = self.lift_drag(a)
        ca, sa = np.cos(a), np.sin(a)
        return cl * ca + cd * sa, cl * sa - cd * ca

    # ---- derived constants ---------------------------------------------------------------
    def _slope(self, values: NDArray[np.float64]) -> float:
        a = np.deg2rad(np.linspace(0.0, min(SLOPE_FIT_DEG, self.alpha_max_deg), 33))[1:]
        return float(np.sum(a * values(a)) / np.sum(a * a))

    @property
    def lift_slope(self) -> float:
        """Least-squares ``dcl/dalpha`` through the origin over 0-8 deg. [1/rad]"""
        return self._slope(lambda a: self.lift_drag(a)[0])

    @property
    def normal_slope(self) -> float:
        """Least-squares ``dcn/dalpha`` through the origin over 0-8 deg. [1/rad]"""
        return self._slope(lambda a: self.normal_chordwise(a)[0])

    @property
    def cd0(self) -> float:
        """Drag coefficient at zero angle. [-]"""
        return float(self.lift_drag(0.0)[1])


# --------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------


@lru_cache(maxsize=8)
def _packaged_frame(file_name: str) -> pd.DataFrame:
    path = resources.files("wavefoil_routes") / "data" / "airfoils" / file_name
    with resources.as_file(path) as p:
        return pd.read_csv(p, comment="#")


def packaged_reynolds_numbers(name: str = "naca0015") -> NDArray[np.float64]:
    """Reynolds numbers of the tables packaged for section ``name``. [-]"""
    df = _packaged_frame(_packaged_file(name))
    return np.sort(df["re"].unique().astype(float))


def _packaged_file(name: str) -> str:
    key = name.strip().lower()
    if key not in PACKAGED_SECTIONS:
        valid = ", ".join(sorted(PACKAGED_SECTIONS))
        raise UserInputError(
            f"unknown section '{name}': use one of {valid} or the path of a CSV file with "
            "columns alpha_deg, cl, cd"
        )
    return PACKAGED_SECTIONS[key]


def _packaged_section(name: str, reynolds_number: float | None) -> SectionTable:
    re = DEFAULT_REYNOLDS if reynolds_number is None else float(reynolds_number)
    if not np.isfinite(re) or re <= 0:
        raise UserInputError(f"reynolds_number must be > 0 (got {reynolds_number!r})")
    return _packaged_section_cached(name.strip().lower(), re)


@lru_cache(maxsize=64)
def _packaged_section_cached(name: str, re: float) -> SectionTable:
    df = _packaged_frame(_packaged_file(name))
    res = np.sort(df["re"].unique().astype(float))
    tables = {r: g.sort_values("alpha_deg") for r, g in df.groupby("re")}
    alpha = tables[res[0]]["alpha_deg"].to_numpy(float)
    if re <= res[0] or re >= res[-1]:
        g = tables[res[0] if re <= res[0] else res[-1]]
        cl, cd = g["cl"].to_numpy(float), g["cd"].to_numpy(float)
    else:
        i = int(np.searchsorted(res, re)) - 1
        w = (np.log10(re) - np.log10(res[i])) / (np.log10(res[i + 1]) - np.log10(res[i]))
        lo, hi = tables[res[i]], tables[res[i + 1]]
        cl = (1 - w) * lo["cl"].to_numpy(float) + w * hi["cl"].to_numpy(float)
        cd = (1 - w) * lo["cd"].to_numpy(float) + w * hi["cd"].to_numpy(float)
    return SectionTable(
        name=name,
        alpha_deg=alpha,
        cl=cl,
        cd=cd,
        symmetric=True,
        reynolds_number=re,
        source="Sheldahl & Klimas (1981), SAND80-2114",
    )


def read_section_csv(path: str | Path) -> SectionTable:
    """Read and check a user section table (CSV with columns ``alpha_deg, cl, cd``).

    Parameters
    ----------
    path
        CSV file; ``#`` lines are comments.

    Returns
    -------
    SectionTable

    Raises
    ------
    UserInputError
        Missing file or columns, NaN, non-increasing or out-of-range angles, negative drag.
    """
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path}: section CSV not found")
    try:
        df = pd.read_csv(path, comment="#", skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise UserInputError(f"{path}: not a readable CSV ({exc})") from None
    df.columns = [str(c).strip().lower() for c in df.columns]
    missing = [c for c in ("alpha_deg", "cl", "cd") if c not in df.columns]
    if missing:
        raise UserInputError(f"{path}: missing column(s) {', '.join(missing)}")
    try:
        vals = {
            c: pd.to_numeric(df[c], errors="raise").to_numpy(float)
            for c in ("alpha_deg", "cl", "cd")
        }
    except (ValueError, TypeError):
        raise UserInputError(f"{path}: alpha_deg, cl and cd must be numbers") from None
    a, cl, cd = vals["alpha_deg"], vals["cl"], vals["cd"]
    if len(a) < 3:
        raise UserInputError(f"{path}: needs at least 3 rows (got {len(a)})")
    for name, v in vals.items():
        bad = np.flatnonzero(~np.isfinite(v))
        if bad.size:
            raise UserInputError(f"{path}: {name} is NaN or infinite on data row {bad[0] + 1}")
    steps = np.flatnonzero(np.diff(a) <= 0)
    if steps.size:
        r = steps[0] + 2
        raise UserInputError(f"{path}: alpha_deg must increase strictly (row {r}: {a[r - 1]:g})")
    if a[0] < -180 or a[-1] > 180:
        raise UserInputError(f"{path}: alpha_deg must lie within -180..180 deg")
    if a[0] > 0 or (a[0] < 0 and a[-1] <= 0):
        raise UserInputError(
            f"{path}: alpha_deg must start at 0 (symmetric section) or span negative and "
            f"positive angles (got {a[0]:g} .. {a[-1]:g} deg)"
        )
    if np.any(cd < 0):
        raise UserInputError(f"{path}: cd must be >= 0 (row {np.flatnonzero(cd < 0)[0] + 1})")
    if np.any(np.abs(cl) > 5) or np.any(cd > 5):
        raise UserInputError(f"{path}: |cl| or cd above 5; are the columns in coefficients?")
    symmetric = a[0] == 0
    if symmetric and abs(cl[0]) > 1e-3:
        raise UserInputError(
            f"{path}: a table starting at 0 deg is taken as symmetric and needs cl(0) = 0 "
            f"(got {cl[0]:g})"
        )
    return SectionTable(
        name=str(path), alpha_deg=a, cl=cl, cd=cd, symmetric=bool(symmetric), source=str(path)
    )


def load_section(name_or_path: str | Path, reynolds_number: float | None = None) -> SectionTable:
    """A section table by packaged name (``"naca0015"``) or CSV path.

    Parameters
    ----------
    name_or_path
        Packaged section name, or a path ending in ``.csv``.
    reynolds_number
        Reynolds number for packaged sections; None gives :data:`DEFAULT_REYNOLDS` (1e7).
        Ignored for a CSV (its table is taken as given). [-]

    Returns
    -------
    SectionTable
    """
    if isinstance(name_or_path, SectionTable):
        return name_or_path
    s = str(name_or_path)
    if s.lower().endswith(".csv") or Path(s).is_file():
        p = Path(s)
        if p.is_file():  # cached on (path, size, mtime): kernels may be called chunk by chunk
            st = p.stat()
            return _read_csv_cached(str(p.resolve()), st.st_size, st.st_mtime_ns)
        return read_section_csv(s)
    return _packaged_section(s, reynolds_number)


@lru_cache(maxsize=16)
def _read_csv_cached(path: str, size: int, mtime_ns: int) -> SectionTable:
    return read_section_csv(path)
