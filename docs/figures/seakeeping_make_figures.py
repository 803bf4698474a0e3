"""Validation figures of docs/seakeeping.md (docs/figures/seakeeping_*.png).

Run from the repository root: ``.venv/bin/python docs/figures/seakeeping_make_figures.py [out]``.

* ``seakeeping_wigley.png`` - Wigley III/IV: A33, B33 at Fn 0.3, heave RAO at Fn 0.2/0.3, zero-speed
  heave and pitch, against Journee (1992) (needs the shared reference data);
* ``seakeeping_rao.png`` - case vessel, head seas, 0/9/18 kn, with and without foils (Fig. 7);
* ``seakeeping_qtf.png`` - case vessel added-resistance QTF in head seas at 12 kn with and without
  foils, with Liu & Papanikolaou (2020) and STAwave-2 for the bare hull;
* ``seakeeping_fig8.png`` - mean added resistance in head seas vs Tp at 12 kn and vs speed at
  Tp = 9.1 s, Hs 2.5/3.5/4.5 m, with and without foils (Fig. 8);
* ``seakeeping_qtf_heading.png`` - QTF at lambda = L_pp and the long-crested mean added
  resistance per Hs^2 (PM, Tp 9.1 s) against heading 0-180 deg at 6/12/18 kn, with and without
  foils, with Liu & Papanikolaou (2020) head to beam for the bare hull;
* ``seakeeping_s175_veres.png`` - S175 container ship at 15 kn, QTF against lambda/L at six
  headings: ours (pressure integration + reflection; GB + reflection head to beam) against the
  VERES 4.02.3 run carried in tests/data/hydro/validation (``python ... s175`` makes only this).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from wavefoil_routes.config import load_ship
from wavefoil_routes.constants import KNOT, G
from wavefoil_routes.seakeeping.added_resistance import (
    added_resistance_qtf,
    faltinsen_reflection,
    gerritsma_beukelman,
    liu_papanikolaou,
    pressure_integration,
    stawave2,
)
from wavefoil_routes.seakeeping.results import plot_fig7
from wavefoil_routes.seakeeping.strip_theory import solve_motions, strip_model
from wavefoil_routes.seastate.spectrum import pierson_moskowitz
from wavefoil_routes.ship.hull import hull_from_offsets, hydrostatics, offsets_from_stations

__all__ = ["make_figures"]


def _wigley(shared: Path, out: Path) -> None:
    import matplotlib.pyplot as plt

    val = shared / "reference/hydro/validation"
    ref = pd.read_csv(val / "wigley_journee1992_selected.csv", comment="#")
    off = pd.read_csv(val / "wigley_journee_offsets.csv", comment="#")
    length, draught = 3.0, 0.1875
    models = {}
    for v in ("III", "IV"):
        o = off[off.hull == v]
        df = pd.DataFrame({"x_m": o.x + 1.5, "z_m": draught - o.z, "half_breadth_m": o.y})
        models[v] = strip_model(hull_from_offsets(df, draught, length), 0.25 * length, rho=1000.0)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.5), constrained_layout=True)
    m = models["III"]
    vol = hydrostatics(m.hull)["volume_m3"]
    wp = np.linspace(1.5, 5.0, 60)
    a, b = m.coefficients(wp * np.sqrt(G / length))
    a33 = np.sum(m.weights[:, None] * a, 0) / (1000 * vol)
    b33 = np.sum(m.weights[:, None] * b, 0) / (1000 * vol) * np.sqrt(length / G)
    r = ref[ref.table == "2-III"]
    ax[0, 0].plot(wp, a33, "C0-", label="A33'' strip theory")
    ax[0, 0].plot(wp, b33, "C1-", label="B33'' strip theory")
    ax[0, 0].plot(
        r[r.quantity == "A33pp"].x, r[r.quantity == "A33pp"].value, "C0o", label="A33'' Journee"
    )
    ax[0, 0].plot(
        r[r.quantity == "B33pp"].x, r[r.quantity == "B33pp"].value, "C1s", label="B33'' Journee"
    )
    ax[0, 0].set(xlabel="omega_e sqrt(L/g)", title="Wigley III, Fn 0.3: heave added mass, damping")
    lam = np.linspace(0.6, 2.5, 80)
    omega = np.sqrt(2 * np.pi * G / (lam * length))
    for fn, c in ((0.2, "C0"), (0.3, "C3")):
        s = solve_motions(m, fn * np.sqrt(G * length), np.pi, omega)
        ax[0, 1].plot(lam, np.abs(s.heave), c + "-", label=f"strip theory Fn {fn}")
        rr = ref[(ref.table == "8-III") & (ref.Fn == fn)]
        ax[0, 1].plot(rr.x, rr.value, c + "o", label=f"Journee Fn {fn}")
    ax[0, 1].set(xlabel="lambda / L", ylabel="z_a / zeta_a", title="Wigley III heave, head seas")
    for v, c in (("III", "C0"), ("IV", "C2")):
        s = solve_motions(models[v], 0.0, np.pi, omega)
        rr = ref[(ref.table == f"10-{v}")]
        ax[1, 0].plot(lam, np.abs(s.heave), c + "-", label=f"{v} strip theory")
        ax[1, 0].plot(
            rr[rr.quantity == "heave"].x,
            rr[rr.quantity == "heave"].value,
            c + "o",
            label=f"{v} Journee",
        )
        ax[1, 1].plot(
            lam, np.abs(s.pitch) / (2 * np.pi / length), c + "-", label=f"{v} strip theory"
        )
        ax[1, 1].plot(
            rr[rr.quantity == "pitch"].x,
            rr[rr.quantity == "pitch"].value,
            c + "o",
            label=f"{v} Journee",
        )
    ax[1, 0].set(xlabel="lambda / L", ylabel="z_a / zeta_a", title="zero speed heave, head seas")
    ax[1, 1].set(
        xlabel="lambda / L", ylabel="theta_a / (2 pi zeta_a / L)", title="zero speed pitch"
    )
    for a_ in ax.ravel():
        a_.grid(alpha=0.3)
        a_.legend(fontsize=7)
    fig.savefig(out / "seakeeping_wigley.png", dpi=110)
    plt.close(fig)


def _qtf_heading(ship, out: Path) -> None:
    import matplotlib.pyplot as plt

    h = ship.hull
    cb_lpp = h.displacement_m3 / (h.lpp_m * h.beam_m * h.draught_m)
    heads = np.arange(0.0, 180.1, 5.0)
    beta = np.deg2rad(heads)
    omega = np.geomspace(0.2, 2.5, 200)
    w_l = np.sqrt(2 * np.pi * G / h.lpp_m)  # lambda = Lpp
    s = pierson_moskowitz(omega, 1.0, 9.1)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for kn, c in ((6, "C0"), (12, "C1"), (18, "C3")):
        u = kn * KNOT
        for foils, ls in ((False, "--"), (True, "-")):
            lab = f"{kn} kn {'foils' if foils else 'no foils'}"
            q1 = added_resistance_qtf(ship, [u], beta, [w_l], foils)[0, :, 0] / 1e3
            ax[0].plot(heads, q1, c + ls, label=lab)
            q = added_resistance_qtf(ship, [u], beta, omega, foils)[0]
            ax[1].plot(heads, 2 * np.trapezoid(q * s, omega, axis=-1) / 1e3, c + ls, label=lab)
        hb = heads[heads >= 90]
        lp = liu_papanikolaou(
            h.lpp_m, h.beam_m, h.draught_m, cb_lpp, u, np.deg2rad(hb)[:, None], omega[None]
        )
        ax[1].plot(hb, 2 * np.trapezoid(lp * s, omega, axis=-1) / 1e3, c + ":", lw=1,
                   label=f"{kn} kn Liu & Papanikolaou")  # fmt: skip
    ax[0].set(xlabel="heading [deg] (0 following, 180 head)", ylabel="R_aw / zeta_a^2 [kN/m^2]",
              title="QTF at lambda = Lpp")  # fmt: skip
    ax[1].set(xlabel="heading [deg] (0 following, 180 head)", ylabel="R_aw / Hs^2 [kN/m^2]",
              title="long-crested PM, Tp 9.1 s")  # fmt: skip
    for a_ in ax:
        a_.grid(alpha=0.3)
        a_.set_xticks(np.arange(0, 181, 30))
        a_.legend(fontsize=6)
    fig.savefig(out / "seakeeping_qtf_heading.png", dpi=110)
    plt.close(fig)


def _s175(data: Path, out: Path) -> None:
    """S175 vs VERES (data: tests/data/hydro/validation)."""
    import matplotlib.pyplot as plt

    off = pd.read_csv(data / "s175_shipx_offsets.csv", comment="#")
    ref = pd.read_csv(data / "s175_veres_gb_added_resistance.csv", comment="#")
    off = off.assign(x_m=off.x_m + 87.5)  # from midship to the AP
    offsets = offsets_from_stations(off, np.linspace(0.0, 11.0, 45))  # waterlines 0-11 m
    m = strip_model(hull_from_offsets(offsets, 9.5, 175.0), 42.0, rho=1025.0, g=9.81)
    length, norm = 175.0, 1025.0 * 9.81 * 25.4**2 / 175.0
    omega = np.linspace(0.3, 2.0, 300)
    lam = 2 * np.pi * 9.81 / omega**2 / length
    u = 15.0 * KNOT
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.5), constrained_layout=True)
    for ax, h in zip(axes.flat, (180, 150, 120, 90, 60, 0), strict=True):
        beta = np.deg2rad(h)
        sol = solve_motions(m, u, beta, omega)
        refl = faltinsen_reflection(m.hull, u, beta, omega, rho=1025.0, g=9.81)
        ax.plot(lam, (pressure_integration(m, sol) + refl) / norm, "C0-", label="ours: PI + refl.")
        if h >= 90:
            gb = gerritsma_beukelman(m, sol) + refl
            ax.plot(lam, gb / norm, "C2--", label="ours: GB + refl.")
        r = ref[(ref.speed_kn == 15) & (ref.heading_veres_deg == 180 - h)]
        lam_r = 2 * np.pi * 9.81 / r.omega_rad_s**2 / length
        ax.plot(lam_r, r.raw, "ko", ms=3, label="VERES 4.02.3 (GB)")
        ax.set(xlim=(0, 3), title=f"{h} deg (180 head), 15 kn", xlabel="lambda / Lpp")
        ax.set_ylabel("R_aw / (rho g zeta^2 B^2 / L)")
        ax.grid(alpha=0.3)
        ax.axhline(0, color="k", lw=0.5)
    axes.flat[0].legend(fontsize=7)
    fig.savefig(out / "seakeeping_s175_veres.png", dpi=110)
    plt.close(fig)


def make_figures(out: Path | str, ship_file: Path | str, shared: Path | str | None = None) -> None:
    """Write the validation figures into ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ship = load_ship(ship_file)
    if shared is not None and (Path(shared) / "reference").is_dir():
        _wigley(Path(shared), out)
    plot_fig7(ship, out / "seakeeping_rao.png")

    omega = np.linspace(0.2, 2.2, 221)
    h = ship.hull
    # the regressions are written in L = Lpp with CB = V / (Lpp B T); Table 1's CB is on Lwl
    cb_lpp = h.displacement_m3 / (h.lpp_m * h.beam_m * h.draught_m)
    fig, ax = plt.subplots(figsize=(6.5, 4.2), constrained_layout=True)
    for kn, c in ((6, "C0"), (12, "C1"), (18, "C3")):
        u = kn * KNOT
        q0 = added_resistance_qtf(ship, [u], [np.pi], omega, False)[0, 0] / 1e3
        q1 = added_resistance_qtf(ship, [u], [np.pi], omega, True)[0, 0] / 1e3
        lp = liu_papanikolaou(h.lpp_m, h.beam_m, h.draught_m, cb_lpp, u, np.pi, omega) / 1e3
        ax.plot(omega, q0, c + "--", label=f"{kn} kn no foils")
        ax.plot(omega, q1, c + "-", label=f"{kn} kn foils")
        ax.plot(omega, lp, c + ":", label=f"{kn} kn Liu & Papanikolaou")
        sta = stawave2(h.lpp_m, h.beam_m, h.draught_m, cb_lpp, u, omega) / 1e3
        ax.plot(omega, sta, c + "-.", lw=0.8, label=f"{kn} kn STAwave-2")
    ax.set(xlabel="omega [rad/s]", ylabel="R_aw / zeta_a^2 [kN/m^2]", title="head seas")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.savefig(out / "seakeeping_qtf.png", dpi=110)
    plt.close(fig)

    omega = np.linspace(0.15, 2.5, 236)
    speeds = np.arange(0.0, 18.1, 1.5)
    q0 = added_resistance_qtf(ship, speeds * KNOT, [np.pi], omega, False)[:, 0]
    q1 = added_resistance_qtf(ship, speeds * KNOT, [np.pi], omega, True)[:, 0]
    i12 = int(np.argmin(np.abs(speeds - 12)))
    tps = np.linspace(5, 16, 45)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for hs, c in ((2.5, "C0"), (3.5, "C1"), (4.5, "C3")):
        r0 = [
            2 * np.trapezoid(q0[i12] * pierson_moskowitz(omega, hs, tp), omega) / 1e3 for tp in tps
        ]
        r1 = [
            2 * np.trapezoid(q1[i12] * pierson_moskowitz(omega, hs, tp), omega) / 1e3 for tp in tps
        ]
        ax[0].plot(tps, r0, c + "--", label=f"Hs {hs} m no foils")
        ax[0].plot(tps, r1, c + "-", label=f"Hs {hs} m foils")
        s0 = 2 * np.trapezoid(q0 * pierson_moskowitz(omega, hs, 9.1), omega, axis=-1) / 1e3
        s1 = 2 * np.trapezoid(q1 * pierson_moskowitz(omega, hs, 9.1), omega, axis=-1) / 1e3
        ax[1].plot(speeds, s0, c + "--", label=f"Hs {hs} m no foils")
        ax[1].plot(speeds, s1, c + "-", label=f"Hs {hs} m foils")
    ax[0].set(xlabel="Tp [s]", ylabel="mean added resistance [kN]", title="12 kn, head seas, PM")
    ax[1].set(xlabel="speed [kn]", ylabel="mean added resistance [kN]", title="Tp 9.1 s, head seas")
    for a_ in ax:
        a_.grid(alpha=0.3)
        a_.legend(fontsize=7)
    fig.savefig(out / "seakeeping_fig8.png", dpi=110)
    plt.close(fig)
    _qtf_heading(ship, out)
    _s175(Path(__file__).resolve().parents[2] / "tests" / "data" / "hydro" / "validation", out)


if __name__ == "__main__":  # pragma: no cover
    root = Path(__file__).resolve().parents[2]  # docs/figures -> repository root
    if len(sys.argv) > 1 and sys.argv[1] == "s175":
        import matplotlib

        matplotlib.use("Agg")
        _s175(root / "tests" / "data" / "hydro" / "validation", root / "docs" / "figures")
        sys.exit(0)
    make_figures(
        sys.argv[1] if len(sys.argv) > 1 else root / "docs" / "figures",
        root / "configs" / "ship" / "general_cargo.yaml",
        root.parent / "shared",
    )
