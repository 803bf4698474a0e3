"""What the study and table figures show: axes, labels, lines and bars, the plotted numbers.

Independent numbers: the voyage counts of the study's own tables (the histogram bars of a
cell add up to its number of voyages; the convergence curve ends on the study's mean saving);
constant performance tables (thrust, added resistance per Hs^2 and emerged fraction constant,
so every curve of them is flat at that value); linear interpolation between table nodes (the
node markers lie on the drawn curve).
"""

from __future__ import annotations

import numpy as np
import pytest

from wavefoil_routes.plots import convergence_figure, histogram_figure, plot_study
from wavefoil_routes.study import load_study, run_study
from wavefoil_routes.tables.plots import plot_added_resistance_and_emergence, plot_thrust_and_power


@pytest.fixture(scope="module")
def study_result(tmp_path_factory, write_hindcast, constant_tables, write_study):
    """A small study on both directions of route B (4 voyages each) with constant tables."""
    root = tmp_path_factory.mktemp("plots")
    hc = write_hindcast(
        root / "sea.nc", hs=lambda t, la, lo: 1.5 + 0.5 * np.cos(la / 4.0), tp=9.0, u10=3.0
    )
    study = load_study(write_study(root, hc, routes=(("B", ["forward", "reverse"]),), n_voyages=4))
    return run_study(study, tables=constant_tables(3000.0, 1500.0, 12e3, 0.01))


def _labels(ax):
    return ax.get_xlabel(), ax.get_ylabel()


def test_histogram_panels_count_every_voyage(study_result):
    """One panel per route direction, labelled; the bars of a panel add up to the cell's voyages
    (summary table) and the mean-saving line sits at the summary's mean."""
    fig = histogram_figure(study_result.histograms, study_result.summary)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    summary = study_result.summary.set_index("direction")
    assert len(axes) == len(summary) == 2
    for ax in axes:
        assert _labels(ax) == ("fuel saving [%]", "voyages [-]")
        direction = ax.get_title().split(":")[0].split()[1]
        assert ax.get_title().startswith("B ")
        heights = [p.get_height() for p in ax.patches]
        n_bins = (study_result.histograms["direction"] == direction).sum()
        assert len(heights) == n_bins
        assert sum(heights) == summary.loc[direction, "n_voyages"] == 4
        (mean_line,) = ax.lines
        assert mean_line.get_xdata()[0] == pytest.approx(summary.loc[direction, "mean_saving_pct"])
    assert "2150 kW, leishman-beddoes" in fig.get_suptitle()


def test_convergence_lines_end_on_the_mean_saving(study_result):
    """One labelled line per route direction over 1..n voyages; its last point is the study's
    mean saving of that cell (the mean of all n voyages)."""
    fig = convergence_figure(study_result.convergence)
    (ax,) = fig.axes
    assert _labels(ax) == ("number of voyages [-]", "mean fuel saving [%]")
    summary = study_result.summary.set_index("direction")
    assert len(ax.lines) == 2
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    for line in ax.lines:
        label = line.get_label()
        assert label in legend
        direction = label.split()[1]
        x, y = line.get_xdata(), line.get_ydata()
        np.testing.assert_array_equal(x, np.arange(1, 5))
        assert y[-1] == pytest.approx(summary.loc[direction, "mean_saving_pct"], rel=1e-9)
    assert len(ax.collections) == 2  # the +-2 standard error bands


def test_plot_study_writes_one_figure_per_kind(study_result, tmp_path, saved_figures):
    """plot_study saves the histogram and the convergence figure of the one variant."""
    paths = plot_study(
        study_result.histograms, study_result.summary, study_result.convergence, tmp_path
    )
    assert [p.name for p in paths] == [
        "histograms_2150kw_leishman-beddoes.png",
        "convergence_2150kw_leishman-beddoes.png",
    ]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in paths)
    assert len(saved_figures) == 2
    assert saved_figures[1].axes[0].get_ylabel() == "mean fuel saving [%]"


def test_thrust_and_power_figure_shows_the_table(ship, constant_tables, tmp_path, saved_figures):
    """Two rows (thrust, brake power) by one column per Hs; constant 12 kN thrust drawn flat at
    12 kN for every model (the constant tables carry models 1, 2 and 3); node markers on the
    curve; power with foils below power without."""
    tabs = constant_tables(3000.0, 1500.0, 12e3, 0.0)
    plot_thrust_and_power(ship, tabs, tmp_path / "t.png", hs_m=(2.0, 4.0), tp_s=9.0)
    (fig,) = saved_figures
    assert len(fig.axes) == 4
    top, bottom = fig.axes[:2], fig.axes[2:]
    for ax, hs in zip(top, (2.0, 4.0), strict=True):
        assert ax.get_ylabel() == "foil thrust [kN]"
        assert ax.get_title() == f"Hs = {hs:g} m, Tp = 9 s, heading 180 deg"
        curves = [ln for ln in ax.lines if ln.get_linestyle() == "-" and len(ln.get_xdata()) > 2]
        markers = [ln for ln in ax.lines if ln.get_marker() == "o"]
        assert len(curves) == len(markers) == len(tabs.thrust_models) == 3  # one per model
        for c, m in zip(curves, markers, strict=True):
            np.testing.assert_allclose(c.get_ydata(), 12.0)
            np.testing.assert_allclose(
                np.interp(m.get_xdata(), c.get_xdata(), c.get_ydata()), m.get_ydata()
            )
    for ax in bottom:
        assert _labels(ax) == ("ship speed [kn]", "required brake power [kW]")
        without = next(ln for ln in ax.lines if ln.get_label() == "without foils")
        with_foils = [ln for ln in ax.lines if ln.get_label().startswith("with foils")]
        assert len(with_foils) == 3
        for ln in with_foils:
            assert np.all(ln.get_ydata()[1:] < without.get_ydata()[1:])
    assert ship.name in fig.get_suptitle()


def test_added_resistance_and_emergence_figure(constant_tables, tmp_path, saved_figures):
    """Three labelled panels; with constant tables every added-resistance curve is flat at
    value x Hs^2 (dashed without foils, solid with), the emerged fraction flat at its value."""
    c, cf, em = 3000.0, 1500.0, 0.02
    plot_added_resistance_and_emergence(
        constant_tables(c, cf, 0.0, em), tmp_path / "a.png", hs_m=(2.0, 3.0), speed_kn=12.0
    )
    (fig,) = saved_figures
    a0, a1, a2 = fig.axes
    assert _labels(a0) == ("Tp [s]", "added resistance [kN]")
    assert _labels(a1) == ("ship speed [kn]", "added resistance [kN]")
    assert _labels(a2) == ("Hs [m]", "emerged time fraction [-]")
    for ax in (a0, a1):
        assert len(ax.lines) == 4
        for i, hs in enumerate((2.0, 3.0)):
            dashed, solid = ax.lines[2 * i], ax.lines[2 * i + 1]
            assert dashed.get_linestyle() == "--" and solid.get_linestyle() == "-"
            np.testing.assert_allclose(dashed.get_ydata(), c * hs**2 / 1e3)
            np.testing.assert_allclose(solid.get_ydata(), cf * hs**2 / 1e3)
            assert solid.get_label() == f"Hs {hs:g} m"
    assert [ln.get_label() for ln in a2.lines] == ["3 kn", "9 kn", "15 kn"]
    for ln in a2.lines:
        np.testing.assert_allclose(ln.get_ydata(), em)
