"""Plots return Figures with the expected content; the report writes its files."""
import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.figure import Figure

from iaofc.fuzzy import paper_controller, plot_membership, plot_output
from iaofc.reproduce.controller import SITUATIONS, run, situation_table


def test_plot_membership_one_panel_per_variable():
    fis = paper_controller(7)
    fig = plot_membership(fis)
    assert isinstance(fig, Figure)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 7
    df = visible[0]
    assert "DistanceFront" in df.get_title()
    assert len(df.get_legend().get_texts()) == 3
    # Upper curve of the first MF equals the engine's membership on the plotted x.
    line = df.get_lines()[0]
    up, _ = fis.membership("DistanceFront", "Low", line.get_xdata())
    np.testing.assert_allclose(line.get_ydata(), up)
    assert len(plot_membership(fis, ["Steer"]).axes) == 1


def test_plot_output_marks_the_interval():
    fis = paper_controller(1)
    x = [1, 1, 1, -0.25, 0, 0.05]
    fig = plot_output(fis, x)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    _, yl, yr = fis.evaluate(x, interval=True)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(f"[{yl:.3f}, {yr:.3f}]" in s for s in labels)


def test_report_run_writes_files(tmp_path, capsys):
    paths = run(tmp_path / "out")
    names = sorted(p.name for p in paths)
    assert names == ["membership_table1.png", "membership_table7.png", "output_aggregation.png", "situations.txt"]
    for p in paths:
        assert p.stat().st_size > 100
    text = (tmp_path / "out" / "situations.txt").read_text()
    assert text.count("\n") == len(SITUATIONS) + 2
    assert "Table 7" in capsys.readouterr().out
    t = situation_table({"T1": paper_controller(1)})
    assert "obstacle close on the left" in t
