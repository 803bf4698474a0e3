"""Regenerate the shipped-table figures and node-value table of docs/tables.md (section 7).

Run ``.venv/bin/python docs/make_tables_doc.py`` after the shipped tables change: it redraws
``docs/figures/tables_figs14_16.png`` and ``docs/figures/tables_fig8_emergence.png`` and rewrites
the table between the ``<!-- node-values -->`` markers of docs/tables.md, all from the tables
in the package (no rebuild).
"""

from __future__ import annotations

import re
from pathlib import Path

from wavefoil_routes.config import load_ship
from wavefoil_routes.tables.lookup import PerformanceTables
from wavefoil_routes.tables.plots import (
    performance_frame,
    plot_added_resistance_and_emergence,
    plot_thrust_and_power,
)

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "tables.md"
MARK = "<!-- node-values -->"


def node_table(ship, tables: PerformanceTables) -> str:
    """Markdown table of head-sea, Tp 9.1 s values at the speed nodes, Hs 2.5 / 3.5 / 4.5 m."""
    speeds = tables.ds["speed_kn"].values
    df = performance_frame(ship, tables, (2.5, 3.5, 4.5), 9.1, 180.0, speeds)
    m1 = df[df.thrust_model == "quasi-static"].set_index(["hs_m", "speed_kn"])
    m2 = df[df.thrust_model == "leishman-beddoes"].set_index(["hs_m", "speed_kn"])
    rows = [
        "| Hs [m] | V [kn] | T model 1 [kN] | T model 2 [kN] | dR [kN] | dR foils [kN] | P_B [kW] "
        "| P_B foils, m1 [kW] | P_B foils, m2 [kW] | emerged [-] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key, a in m1.iterrows():
        b = m2.loc[key]
        rows.append(
            f"| {key[0]:g} | {key[1]:g} | {a.foil_thrust_kn:.1f} | {b.foil_thrust_kn:.1f} "
            f"| {a.added_resistance_kn:.0f} | {a.added_resistance_foils_kn:.0f} "
            f"| {a.brake_power_kw:.0f} | {a.brake_power_foils_kw:.0f} "
            f"| {b.brake_power_foils_kw:.0f} | {a.emerged_time_frac:.3f} |"
        )
    return "\n".join(rows)


def main() -> None:
    ship = load_ship(ROOT / "configs" / "ship" / "general_cargo.yaml")
    tables = PerformanceTables.open(ship)
    figs = ROOT / "docs" / "figures"
    plot_thrust_and_power(ship, tables, figs / "tables_figs14_16.png")
    plot_added_resistance_and_emergence(tables, figs / "tables_fig8_emergence.png")
    text = DOC.read_text()
    pattern = re.compile(re.escape(MARK) + r".*?" + re.escape(MARK), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{DOC}: no pair of {MARK} markers")
    block = f"{MARK}\n{node_table(ship, tables)}\n{MARK}"
    DOC.write_text(pattern.sub(lambda _: block, text))
    print(f"wrote {DOC.relative_to(ROOT)} and 2 figures")


if __name__ == "__main__":
    main()
