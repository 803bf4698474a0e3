"""Benchmark: build the full default performance tables of the case vessel on 2 cores.

Figures: ``table_build_s`` (wall time of ``build_tables`` with 2 jobs, hydrodynamics included),
``table_grid_points`` (sea-state nodes Hs x Tp x heading x speed, each with both thrust
models), ``table_record_steps`` (time steps of the records summed over the nodes, over the number
of Hs values: with a fixed record, as before the adaptive record, the steps summed over the
(Tp, heading, speed) cases) and ``table_unconverged_nodes`` (nodes whose standard error missed
the target at the longest record). Target (issue 16): at most 35 s.
"""

from __future__ import annotations

import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def run() -> dict:
    from wavefoil_routes.config import TablesConfig, load_ship
    from wavefoil_routes.tables.build import build_tables

    ship = load_ship(REPO / "configs" / "ship" / "general_cargo.yaml")
    settings = TablesConfig()
    t0 = time.perf_counter()
    models = ("quasi-static", "leishman-beddoes")  # models 1 + 2 (model 3: bench_model3.py)
    ds = build_tables(ship, settings, jobs=2, progress=False, models=models)
    elapsed = time.perf_counter() - t0
    points = int(
        ds.sizes["hs_m"] * ds.sizes["tp_s"] * ds.sizes["heading_deg"] * ds.sizes["speed_kn"]
    )
    return {
        "table_build_s": round(elapsed, 1),
        "table_grid_points": points,
        "table_record_steps": int(ds["record_steps"].sum()) // ds.sizes["hs_m"],
        "table_unconverged_nodes": int((ds["record_converged"] == 0).sum()),
    }


if __name__ == "__main__":
    print(run())
