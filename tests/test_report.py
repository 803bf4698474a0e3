"""The validation-report generator (docs/make_report.py): its paper-values file and helpers.

The paper values are checked against statements in the route study's own text
(../shared/seeds/001_ab7b6f2ac3b82ea2.txt, section 5 and the abstract), so a typing error that
contradicts the text fails here. The heavy parts of the generator (the study run) are not run.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def mr():
    spec = importlib.util.spec_from_file_location("make_report", ROOT / "docs" / "make_report.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def paper(mr):
    return mr.load_paper_values()


def test_paper_values_shape(mr, paper):
    """Four route directions x four brake powers in each of Tables 4-8."""
    assert paper["brake_power_kw"] == [686, 1225, 2150, 3724]
    assert set(paper["tables"]) == {"table4", "table5", "table6", "table7", "table8"}
    for table in paper["tables"].values():
        assert sorted(table["values"]) == sorted(mr.ROUTE_KEYS)
        assert all(len(v) == 4 for v in table["values"].values())


def test_paper_values_match_the_text(paper):
    """Statements of the route study's text about its tables hold for the typed-in values.

    * Sec. 5: "The constant brake powers of 686, 1225, 2150, and 3724 kW correspond to
      calm-water speeds of 10, 12, 14, and 16 knots".
    * Sec. 5: Table 4 "mean fuel savings in percent decrease with increasing power".
    * Abstract: Orkney to Iceland, 14 kn calm-water power: 22 %.
    * Sec. 5: aborted voyages "between 0 and 4% of the total number of simulated voyages".
    * Sec. 5: retraction "a maximum of 13% for the southbound Bay of Biscay route ... 3724 kW".
    * Sec. 5: out of water "much less than one percent".
    """
    cw = paper["calm_water"]
    assert cw["speed_kn"] == [10, 12, 14, 16]
    assert cw["brake_power_kw"] == paper["brake_power_kw"]
    t = paper["tables"]
    for vals in t["table4"]["values"].values():
        assert all(b <= a for a, b in zip(vals, vals[1:], strict=False))
    assert t["table4"]["values"]["A forward"][2] == paper["headline"]["mean_saving_pct"] == 22
    for vals in t["table6"]["values"].values():
        assert all(0 <= 100 * a / (1000 + a) <= 4 for a in vals)
    ret = t["table7"]["values"]
    assert max(max(v) for v in ret.values()) == 13 == ret["B reverse"][3]
    assert all(0 < x < 1 for v in t["table8"]["values"].values() for x in v)


def test_markdown_table(mr):
    text = mr.markdown_table(["a", "b"], [["x", 1], ["y", 2]])
    lines = text.splitlines()
    assert lines[0] == "| a | b |"
    assert lines[1] == "|:--|--:|"
    assert lines[3] == "| y | 2 |"
    with pytest.raises(ValueError):
        mr.markdown_table(["a", "b"], [["x"]])
    with pytest.raises(ValueError):
        mr.markdown_table(["a", "b"], [["x", 1]], align="l")


def test_fmt_and_percent_diff(mr):
    assert mr.fmt(1.234, 1) == "1.2"
    assert mr.fmt(float("nan")) == "-"
    assert mr.fmt(None) == "-"
    assert mr.percent_diff(110.0, 100.0) == pytest.approx(10.0)
    assert math.isnan(mr.percent_diff(1.0, 0.0))


def test_is_strictly_decreasing(mr):
    assert mr.is_strictly_decreasing([38, 29, 22, 16])
    assert not mr.is_strictly_decreasing([5, 5, 5, 6])
    assert not mr.is_strictly_decreasing([3.0, np.nan, 1.0])
    assert not mr.is_strictly_decreasing([1.0])


def test_pivot_and_side_by_side(mr, paper):
    """Summary rows are placed under the right route key and power, and the paper beside them."""
    rows = []
    for r, d in (("A", "forward"), ("B", "reverse")):
        for p, m in zip([686.0, 1225.0, 2150.0, 3724.0], [40.0, 30.0, 20.0, 10.0], strict=True):
            rows.append(dict(route=r, direction=d, brake_power_kw=p, thrust_model=mr.MODEL_2,
                             zero_thrust=False, mean_saving_pct=m + (d == "reverse")))  # fmt: skip
    rows.append(dict(route="A", direction="forward", brake_power_kw=686.0, thrust_model=mr.MODEL_2,
                     zero_thrust=True, mean_saving_pct=-99.0))  # fmt: skip
    s = pd.DataFrame(rows)
    cells = mr.pivot_cells(s, "mean_saving_pct", paper["brake_power_kw"])
    assert cells["A forward"] == [40.0, 30.0, 20.0, 10.0]
    assert cells["B reverse"] == [41.0, 31.0, 21.0, 11.0]
    assert "A reverse" not in cells
    text = mr.side_by_side(cells, paper["tables"]["table4"]["values"], paper["brake_power_kw"])
    a_fwd = next(line for line in text.splitlines() if line.startswith("| A forward"))
    assert a_fwd == "| A forward | 40.0 | 38 | 30.0 | 29 | 20.0 | 22 | 10.0 | 16 |"
    a_rev = next(line for line in text.splitlines() if line.startswith("| A reverse"))
    assert a_rev.count(" - ") == 4  # ours missing, paper present


def test_ensemble_table4_band_and_members_reaching_the_paper(mr, paper):
    """The banded Table 4 prints baseline [min, max] beside the paper's value, and names a
    member whose mean reaches the paper's value (and only that one)."""
    from types import SimpleNamespace

    powers = [float(p) for p in paper["brake_power_kw"]]
    key = dict(route="A", direction="forward", thrust_model=mr.MODEL_2, zero_thrust=False)
    summ = pd.DataFrame([dict(key, brake_power_kw=p, mean_saving_pct=10.0, n_voyages=50,
                              ensemble_min_saving_pct=5.0, ensemble_max_saving_pct=40.0 + i)
                         for i, p in enumerate(powers)]
                        + [dict(key, zero_thrust=True, brake_power_kw=p, mean_saving_pct=4.0,
                                n_voyages=50) for p in powers])  # fmt: skip
    rows = [dict(key, member="baseline", brake_power_kw=p, mean_saving_pct=10.0) for p in powers]
    rows += [dict(key, member="low", brake_power_kw=p, mean_saving_pct=5.0) for p in powers]
    rows += [dict(key, member="high", brake_power_kw=p, mean_saving_pct=40.0 + i)
             for i, p in enumerate(powers)]  # fmt: skip
    for r in rows:
        r["delta_mean_saving_pct"] = r["mean_saving_pct"] - 10.0
    rep = SimpleNamespace(parts=[], add=lambda t: rep.parts.append(t))
    res = SimpleNamespace(summary=summ, ensemble=pd.DataFrame(rows))
    out = mr.section_ensemble_table4(rep, res, paper)
    text = "".join(rep.parts)
    name = next(
        r["name"] for r in paper["routes"] if (r["route"], r["direction"]) == ("A", "forward")
    )
    a_fwd = next(line for line in text.splitlines() if line.startswith(f"| {name} "))
    assert a_fwd.startswith(f"| {name} | 10.0 [5.0, 40.0] | 38 | 10.0 [5.0, 41.0] | 29 |")
    assert out["reach"] == [f"high (A forward, {p:g} kW)" for p in powers]
    assert "low" not in " ".join(out["reach"])
    # the paper (38, 29, 22, 16 %) less our damping part 4 % over our thrust part 10 - 4 %
    assert "thrust part 2.0 to 5.7 times ours" in text, text
    assert "'high' in 4 of 4 cells" in text


def test_table4_of_three_models_or_a_note_without_model_3(mr, paper, tmp_path):
    """Table 4 of models 1, 2 and 3 beside the paper: each model's mean saving in its own
    column, the paper's value after them; without model-3 rows the section says so and shows
    models 1 and 2 (the shipped tables may predate model 3)."""
    powers = [float(p) for p in paper["brake_power_kw"]]
    names = {mr.route_key(r["route"], r["direction"]): r["name"] for r in paper["routes"]}
    level = {"quasi-static": 1.0, "leishman-beddoes": 2.0, "two-way": 3.0}
    rows = [
        dict(thrust_model=m, zero_thrust=False, route=k.split()[0], direction=k.split()[1],
             brake_power_kw=p, mean_saving_pct=v + j / 10)
        for m, v in level.items() for k in mr.ROUTE_KEYS for j, p in enumerate(powers)
    ]  # fmt: skip
    s = pd.DataFrame(rows)
    rep = mr.Report(tmp_path)
    mr.section_table4_models(rep, s, paper, powers, names)
    text = "\n".join(rep.parts)
    line = next(x for x in text.splitlines() if x.startswith(f"| {names['A forward']} |"))
    cells = [c.strip() for c in line.strip("|").split("|")][1:]
    ref = paper["tables"]["table4"]["values"]["A forward"]
    assert cells[:4] == ["1.0", "2.0", "3.0", mr.fmt(ref[0])]
    assert cells[4:8] == ["1.1", "2.1", "3.1", mr.fmt(ref[1])]
    rep = mr.Report(tmp_path)
    mr.section_table4_models(rep, s[s.thrust_model != "two-way"], paper, powers, names)
    text = "\n".join(rep.parts)
    assert "not in these results" in text and "model 3" not in text.split("\n| ")[1]
