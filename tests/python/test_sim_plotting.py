"""Plots return Figures with the expected content; the GIF is a real animated GIF written atomically."""
import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure

import iaofc.fuzzy as fuzzy
import iaofc.sim as sim
from iaofc.sim import plotting


@pytest.fixture(scope="module")
def dynamic_episode():
    return sim.run_episode("dynamic", fuzzy.paper_controller(1), trace=True)


def test_plot_map_draws_every_path_with_its_label(dynamic_episode):
    m = sim.load_map("dynamic")
    straight = np.array([[10, 10], [450, 450]])
    fig = plotting.plot_map(m, [dynamic_episode, straight], ["table 1", "straight"])
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["table 1 (goal)", "straight"]
    xy = ax.lines[2].get_xydata()  # start marker, goal marker, then the first path
    assert np.allclose(xy[:, 0], dynamic_episode.trace["x"])
    # Obstacles (+ boundary + dynamic) are patches.
    assert len(ax.patches) >= len(m.obstacles) + 2
    with pytest.raises(ValueError, match="labels"):
        plotting.plot_map(m, [straight], ["a", "b"])
    no_trace = sim.run_episode("dynamic", fuzzy.paper_controller(1), max_steps=5)
    with pytest.raises(ValueError, match="trace=True"):
        plotting.plot_map(m, [no_trace])


def test_trace_and_track_plots(dynamic_episode):
    fig = plotting.plot_trace(dynamic_episode, ["DistanceFront", "Steer"])
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    assert np.allclose(fig.axes[1].lines[0].get_ydata(), dynamic_episode.trace["Steer"])
    with pytest.raises(ValueError, match="unknown variables"):
        plotting.plot_trace(dynamic_episode, ["Speed"])
    fig = plotting.plot_dynamic_track("dynamic", dynamic_episode)
    assert isinstance(fig, Figure)
    car = [ln for ln in fig.axes[0].lines if ln.get_label() == "moving obstacle"]
    assert len(car) == 1 and np.allclose(car[0].get_xdata(), dynamic_episode.trace["dynamic_x"][:, 0])


def test_gif(tmp_path, dynamic_episode):
    from PIL import Image

    p = plotting.animate_episode("dynamic", dynamic_episode, tmp_path / "ep.gif", max_frames=12, fps=10)
    assert p == tmp_path / "ep.gif"
    with Image.open(p) as im:
        assert im.format == "GIF" and im.n_frames == 12
    assert [f.name for f in tmp_path.iterdir()] == ["ep.gif"]  # no temporary left behind


def test_report_dynamic_writes_pictures_and_metrics(tmp_path):
    import json

    from iaofc.reproduce import navigation as report

    ctrls = {"IT2 Table 1": fuzzy.paper_controller(1), "APF": sim.APF()}
    files = report.run_dynamic(tmp_path, ctrls, gif=False)
    names = sorted(p.name for p in files)
    assert names == sorted(["dynamic_paths.png", "dynamic_trace.png", "dynamic_track.png",
                            "dynamic_metrics.csv", "dynamic_metrics.json"])
    assert all(p.stat().st_size > 0 for p in files)
    rows = json.loads((tmp_path / "dynamic_metrics.json").read_text())
    direct = sim.run_episode("dynamic", fuzzy.paper_controller(1))
    assert rows[0]["label"] == "IT2 Table 1" and rows[0]["cost"] == direct.cost


def test_report_progress_accepts_a_flag_or_a_callable(capsys):
    # `iaofc reproduce` passes progress=True to every part; the sim report must print, not call it.
    from iaofc.reproduce.navigation import progress_callback

    progress_callback(True)("static-simple")
    assert "sim: static-simple" in capsys.readouterr().out
    seen = []
    progress_callback(seen.append)("dynamic")
    assert seen == ["dynamic"]
    assert progress_callback(False) is None and progress_callback(None) is None
