"""Per-cell statistics: histograms, summary, bootstrap interval, convergence.

Expected values are analytic: order statistics of an evenly spaced sample, the normal-theory
interval of a mean (mean +- 1.96 s / sqrt(n)) that the percentile bootstrap approaches for large n,
time weighting by hand, and running means of a known sequence.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from wavefoil_routes.voyage import statistics as st


def _voyages(saving, duration=None, retracted=None, key=("A", "forward", 2150.0, "lb", False)):
    n = len(saving)
    duration = np.ones(n) if duration is None else np.asarray(duration, float)
    retracted = np.zeros(n) if retracted is None else np.asarray(retracted, float)
    e = np.full(n, 1000.0)
    df = pd.DataFrame(
        {
            "route": key[0], "direction": key[1], "brake_power_kw": key[2],
            "thrust_model": key[3], "zero_thrust": key[4], "route_name": "x",
            "voyage": np.arange(n), "n_aborted_before": np.zeros(n, int),
            "start_time_utc": pd.Timestamp("2000-01-01"), "duration_h": duration,
            "distance_nm": 600.0, "mean_speed_kn": 600.0 / duration,
            "energy_no_foils_kwh": e, "energy_foils_kwh": e * (1 - np.asarray(saving) / 100),
            "saving_pct": np.asarray(saving, float), "retracted_time_pct": retracted,
            "emerged_time_pct": retracted / 10, "fuel_no_foils_t": e * 190e-6,
            "fuel_foils_t": e * (1 - np.asarray(saving) / 100) * 190e-6,
            "co2_no_foils_t": e * 190e-6 * 3.206,
            "co2_foils_t": e * (1 - np.asarray(saving) / 100) * 190e-6 * 3.206,
        }
    )  # fmt: skip
    return df[st.VOYAGE_COLUMNS]


def test_summary_order_statistics_of_even_sample():
    """Savings 0, 1, ..., 100 %: mean = median = 50, p10 = 10, p90 = 90 (linear quantiles)."""
    s = st.summary(_voyages(np.arange(101.0)), seed=1)
    row = s.iloc[0]
    assert row["n_voyages"] == 101
    assert row["mean_saving_pct"] == pytest.approx(50.0)
    assert row["median_saving_pct"] == pytest.approx(50.0)
    assert row["p10_saving_pct"] == pytest.approx(10.0)
    assert row["p90_saving_pct"] == pytest.approx(90.0)
    assert list(s.columns[:5]) == st.KEY_COLUMNS


def test_time_weighted_shares():
    """Voyages of 1 h (100 % retracted) and 3 h (0 %): 25 % of sailing time retracted."""
    s = st.summary(_voyages([10.0, 20.0], duration=[1.0, 3.0], retracted=[100.0, 0.0]))
    assert s["retracted_time_pct"].iloc[0] == pytest.approx(25.0)
    assert s["emerged_time_pct"].iloc[0] == pytest.approx(2.5)
    # Equal energies: the aggregate saving is the plain mean here.
    assert s["aggregate_saving_pct"].iloc[0] == pytest.approx(15.0)


def test_bootstrap_interval_matches_normal_theory_and_is_seeded():
    """n = 400 normal savings: the 95 % interval is mean +- 1.96 s / sqrt(n) within ~10 %."""
    x = np.random.default_rng(3).normal(20.0, 5.0, 400)
    lo, hi = st.bootstrap_mean_ci(x, seed=7)
    half = 1.96 * x.std(ddof=1) / np.sqrt(x.size)
    assert (hi - lo) / 2 == pytest.approx(half, rel=0.1)
    assert (lo + hi) / 2 == pytest.approx(x.mean(), abs=0.2 * half)
    assert st.bootstrap_mean_ci(x, seed=7) == (lo, hi)
    assert st.bootstrap_mean_ci(x, seed=8) != (lo, hi)
    assert st.bootstrap_mean_ci(np.array([4.0]), seed=0) == (4.0, 4.0)


def test_histogram_bins_and_counts():
    """2-point bins from 0 to 100; [low, high) with the last bin closed; counts sum to n."""
    h = st.histograms(_voyages([0.0, 1.9, 2.0, 3.0, 99.0, 100.0]), bin_pct=2.0)
    assert len(h) == 50
    np.testing.assert_allclose(h["bin_high_pct"] - h["bin_low_pct"], 2.0)
    counts = dict(zip(h["bin_low_pct"], h["n_voyages"], strict=True))
    assert counts[0.0] == 2 and counts[2.0] == 2 and counts[98.0] == 2
    assert h["n_voyages"].sum() == 6
    assert h["share_pct"].sum() == pytest.approx(100.0)


def test_convergence_running_mean():
    """Running mean of 1, 2, ..., n at the reported counts is (k + 1) / 2; the last is n."""
    n = 250
    c = st.convergence(_voyages(np.arange(1.0, n + 1)), n_points=50)
    k = c["n_voyages"].to_numpy()
    np.testing.assert_allclose(c["mean_saving_pct"], (k + 1) / 2)
    assert k[-1] == n and np.all(np.diff(k) > 0)
    # Standard error of the first k of 1..k: sqrt(k (k + 1) / 12 / k).
    np.testing.assert_allclose(c["sem_pct"].iloc[-1], np.sqrt(n * (n + 1) / 12 / n))


def test_cells_are_separate():
    """Two cells give two summary rows, each with its own statistics."""
    a = _voyages([10.0, 12.0])
    b = _voyages([30.0, 50.0], key=("B", "reverse", 686.0, "lb", True))
    s = st.summary(pd.concat([a, b], ignore_index=True))
    assert s.set_index("route")["mean_saving_pct"].to_dict() == {"A": 11.0, "B": 40.0}
