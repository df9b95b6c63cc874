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


# ------------------------------------------------------------------ issue 20, item 17

def _png_width(fig) -> int:
    import io
    import struct

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120, bbox_inches="tight")
    return struct.unpack(">I", buf.getvalue()[16:20])[0]


def test_per_world_figure_draws_every_outcome():
    from iaofc.sim import barn, barn_report

    rows = [{"world": w, "run": r, "seed": r, "outcome": o, "time": 10.0, "metric": 0.3 if o == "goal" else 0.0,
             "path_length": 1.0, "min_clearance": 0.1, "optimal_time": 6.0}
            for w, outs in ((0, ("goal", "goal")), (114, ("timeout", "timeout")), (6, ("goal", "collision")))
            for r, o in enumerate(outs)]
    res = barn.BarnResult.from_runs(rows, controller="x", runs_per_world=2)
    fig = barn_report.plot_per_world(res)
    bars = fig.axes[0].patches
    for w in (0, 114, 6):  # every world's stacked bar reaches 1: a world of timeouts is no gap
        mine = [b for b in bars if abs(b.get_x() + b.get_width() / 2 - w) < 1e-9]
        assert sum(b.get_height() for b in mine) == pytest.approx(1.0)
    assert {t.get_text() for t in fig.axes[0].get_legend().get_texts()} == {"success", "collision", "timeout"}


def test_montage_reference_path_joins_start_and_goal():
    from iaofc.sim import barn, barn_report

    w = barn.world(42)
    line = barn_report.reference_line(w)
    assert tuple(line[0]) == pytest.approx(w.start[:2]) and tuple(line[-1]) == pytest.approx(w.goal[:2])
    # the file's path runs from the start's side: the second point is its nearer end
    assert np.hypot(*(line[1] - line[0])) <= np.hypot(*(line[-2] - line[0]))
    ep = sim.run_episode(w, barn.controller("apf"), trace=True, **barn.protocol_options(guidance="goal"))
    fig = barn_report.plot_montage([(42, ep, "easiest")])
    dotted = [ln for ln in fig.axes[0].lines if ln.get_label() == "reference path"][0]
    assert (dotted.get_xdata()[0], dotted.get_ydata()[0]) == pytest.approx(w.start[:2])
    assert (dotted.get_xdata()[-1], dotted.get_ydata()[-1]) == pytest.approx(w.goal[:2])


def test_paths_drawn_over_each_other_stay_visible():
    xy = np.column_stack([np.linspace(0, 400, 50), np.linspace(0, 400, 50)])
    fig = plot_map("static-simple", [xy] * 5, [f"c{k}" for k in range(5)])
    lines = [ln for ln in fig.axes[0].lines if ln.get_label().startswith("c")]
    styles = {(ln.get_linestyle(), ln.get_linewidth()) for ln in lines}
    assert len(styles) == 5  # the same path five times: five different strokes, not one line
    widths = [ln.get_linewidth() for ln in lines]
    assert widths == sorted(widths, reverse=True)  # the first one drawn is the widest


def test_a_long_failure_note_does_not_widen_the_figure():
    eps = {name: SimpleNamespace(outcome="collision", time=22.0)
           for name in ("IT2 Table 1", "IT2 Table 7", "T1 Table 1", "DWA")}
    fig = plot_map("static-complex", [], title="static-complex: paths" + failure_note(eps))
    plain = plot_map("static-complex", [], title="static-complex: paths")
    assert _png_width(fig) <= _png_width(plain) + 10


def test_convergence_panels_within_two_decades_label_several_ticks():
    curves = {"F17": {"IAO": np.linspace(5.0, 0.398, 50), "AO": np.linspace(2.0, 0.398, 50)},
              "F18": {"IAO": np.linspace(30.0, 3.0, 50), "AO": np.linspace(20.0, 3.0, 50)}}
    fig = rb._convergence_figure(curves, ["F17", "F18"], ["IAO", "AO"], "t")
    fig.canvas.draw()
    for ax in [a for a in fig.axes if a.has_data()]:
        lo, hi = ax.get_ylim()
        shown = [t for t in ax.get_yticklabels() if t.get_text() and lo <= t.get_position()[1] <= hi]
        assert len(shown) >= 3, [t.get_text() for t in shown]


def test_convergence_legend_is_off_the_curves():
    curves = {f: {"IAO": np.linspace(2, 1, 20), "AO": np.linspace(3, 1, 20)} for f in ("F14", "F15", "F16")}
    fig = rb._convergence_figure(curves, ["F14", "F15", "F16"], ["IAO", "AO"], "t")
    data_axes = [a for a in fig.axes if a.has_data()]
    assert all(a.get_legend() is None for a in data_axes)  # not on a panel with curves
    assert fig.legends or any(a.get_legend() is not None for a in fig.axes if not a.has_data())


def test_membership_panels_have_x_labels_and_legends_beside_the_curves():
    from iaofc.fuzzy.plotting import plot_membership

    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = plot_membership(paper_controller(1))
    canvas = FigureCanvasAgg(fig)  # the Figure is built without pyplot
    canvas.draw()
    r = canvas.get_renderer()
    panels = [a for a in fig.axes if a.get_visible() and a.has_data()]
    assert len(panels) == 7
    for ax in panels:
        assert ax.get_xlabel().startswith(ax.get_title().split(") ", 1)[1])
        leg = ax.get_legend()
        assert leg.get_window_extent(r).x0 >= ax.get_window_extent(r).x1 - 1  # right of the panel


def test_caption_says_the_failures_as_one_sentence():
    from iaofc.reproduce.figures import _caption_note

    eps = {"A": SimpleNamespace(outcome="collision", time=22.0), "B": SimpleNamespace(outcome="timeout", time=200.0)}
    assert _caption_note(failure_note(eps)) == " (did not reach the goal: A: collision after 22 s; B: timeout after 200 s)"
    assert _caption_note("") == ""


def test_convergence_curves_that_coincide_stay_visible():
    from iaofc.reproduce.figures import plot_convergence_runs

    flat = [[3.87] * 8]
    fig = plot_convergence_runs({"IAO": flat, "AO": flat, "PSOGWO": [[3.8, 3.0, 2.7] + [2.7] * 5]})
    lines = fig.axes[0].lines
    assert len({(ln.get_linestyle(), ln.get_linewidth()) for ln in lines}) == 3
