"""Figures and tables a reader can trust: legends off the map, the moving obstacle's start, end
and direction, a colorbar for time, labelled axes on Figures 10-12, failures said in words,
CSV numbers without float noise."""
from __future__ import annotations

from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from iaofc import sim  # noqa: E402
from iaofc.fuzzy import paper_controller  # noqa: E402
from iaofc.reproduce import benchmarks as rb  # noqa: E402
from iaofc.reproduce.report import csv_cell, markdown_table, write_csv  # noqa: E402
from iaofc.sim.plotting import plot_dynamic_track, plot_map  # noqa: E402
from iaofc.reproduce.navigation import failure_note  # noqa: E402


@pytest.fixture(scope="module")
def dynamic_episode():
    return sim.run_episode(sim.load_map("dynamic"), paper_controller(1), trace=True)


def _extent(artist, fig):
    fig.canvas.draw()
    return artist.get_window_extent(fig.canvas.get_renderer())


def test_legend_is_outside_the_map(dynamic_episode):
    fig = plot_map("dynamic", [dynamic_episode], ["IT2 Table 1"])
    ax = fig.axes[0]
    leg = ax.get_legend()
    assert leg is not None
    assert _extent(leg, fig).y1 <= _extent(ax, fig).y0 + 1  # entirely below the axes
    texts = [t.get_text() for t in ax.texts]
    assert "obstacle start" in texts and "obstacle end" in texts
    arrows = [t for t in ax.texts if t.get_text() == "" and t.arrow_patch is not None]
    assert arrows, "no direction arrow on the moving obstacle's track"
    # the arrow points the way the obstacle moved (from an earlier to a later track point)
    a = arrows[0]
    dx = dynamic_episode.trace["dynamic_x"][:, 0]
    dy = dynamic_episode.trace["dynamic_y"][:, 0]
    head, tail = np.array(a.xy), np.array(a.xyann)
    track = np.column_stack([dx, dy])
    i_head = int(np.argmin(np.linalg.norm(track - head, axis=1)))
    i_tail = int(np.argmin(np.linalg.norm(track - tail, axis=1)))
    assert np.allclose(track[i_head], head) and np.allclose(track[i_tail], tail)
    assert i_head > i_tail and not np.allclose(head, tail)


def test_dynamic_track_has_a_time_colorbar(dynamic_episode):
    fig = plot_dynamic_track("dynamic", dynamic_episode, every=2.0)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert "time of the marks (s)" in labels
    cb_ax = fig.axes[labels.index("time of the marks (s)")]
    lo, hi = cb_ax.get_ylim()
    marks_end = 2.0 * np.floor(dynamic_episode.trace["time"][-1] / 2.0)
    assert lo == pytest.approx(0.0) and hi == pytest.approx(marks_end)


def test_convergence_figures_label_every_y_axis_with_few_log_ticks():
    curves = {"F1": {"IAO": np.logspace(0, -300, 50), "AO": np.logspace(0, -100, 50)},
              "F8": {"IAO": -np.linspace(1, 2, 50), "AO": -np.linspace(1, 1.5, 50)}}
    fig = rb._convergence_figure(curves, ["F1", "F8"], ["IAO", "AO"], "t")
    panels = [ax for ax in fig.axes if ax.has_data()]
    assert len(panels) == 2 and all(ax.get_ylabel() for ax in panels)
    log_ax = panels[0]
    assert log_ax.get_yscale() == "log"
    fig.canvas.draw()
    shown = [t for t in log_ax.get_yticklabels() if t.get_text()]
    assert 2 <= len(shown) <= 7


def test_failures_are_said_in_words():
    eps = {"IT2 Table 1": SimpleNamespace(outcome="collision", time=41.2),
           "IAOFC": SimpleNamespace(outcome="goal", time=30.0),
           "DWA": SimpleNamespace(outcome="timeout", time=200.0)}
    note = failure_note(eps)
    assert "IT2 Table 1: collision after 41 s" in note and "DWA: timeout after 200 s" in note
    assert "IAOFC" not in note
    assert failure_note({"IAOFC": eps["IAOFC"]}) == ""


def test_csv_numbers_have_no_float_noise(tmp_path):
    assert 0.1 * 3 != 0.3 and csv_cell(0.1 * 3) == "0.3"
    assert csv_cell(42.300000000000004) == "42.3" and csv_cell(2.5562058625060975) == "2.55620586251"
    assert csv_cell(None) == "" and csv_cell(3) == 3 and csv_cell("a") == "a"
    p = write_csv(tmp_path / "t.csv", ["a", "b", "std"], [[42.300000000000004, 1e-12 + 1, None]])
    assert p.read_text().splitlines()[1] == "42.3,1,"
    # a standard deviation of one run is None: "–" in the Markdown table
    assert "| 42.3 | 1 | – |" in markdown_table(["a", "b", "std"], [[42.300000000000004, 1.0, None]])
