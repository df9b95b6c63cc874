"""`iaofc barn`: the report's files and their contents; bad arguments exit 2 with one line."""
from __future__ import annotations

import csv
import io

import matplotlib
import pytest

from iaofc.cli import main
from iaofc.sim import barn, barn_report

matplotlib.use("Agg")


def test_barn_writes_the_report(tmp_path, capsys):
    out = tmp_path / "rep"
    # guidance "goal": quick (no planning); the protocol's defaults are tested in test_sim_barn.py
    rc = main(["barn", "--controller", "apf", "--worlds", "18,6,12,24", "--runs", "2", "--guidance", "goal",
               "--out", str(out), "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "Gazebo + move_base" in text and f"wrote {out / 'report.md'}" in text
    for name in ("report.md", "per_world.csv", "runs.csv", "per_world.png", "montage.png"):
        assert (out / name).stat().st_size > 0
    assert not list(out.glob(".*.tmp"))  # atomic writes leave no temporary files
    md = (out / "report.md").read_text()
    assert "| DWA (published) | Gazebo + move_base | 33.47 | n/a | 0.1693 | 0.8800 | 0.0480 | 0.0720 |" in md
    assert "kinematic 2-D simulator" in md
    # the challenge's conditions by default, stated in one line before the table
    assert "Conditions: robot jackal_challenge_skid (chassis + wheels;" in md and "guidance: goal direction only" in md
    rows = list(csv.DictReader(io.StringIO((out / "per_world.csv").read_text())))
    assert [int(r["world"]) for r in rows] == [18, 6, 12, 24]
    runs = list(csv.DictReader(io.StringIO((out / "runs.csv").read_text())))
    assert len(runs) == 8
    # the per-world CSV is the mean of the run CSV
    for r in rows:
        mine = [float(x["metric"]) for x in runs if x["world"] == r["world"]]
        assert float(r["metric"]) == pytest.approx(sum(mine) / len(mine))


def test_easiest_and_hardest_and_the_figures():
    rows = [{"world": w, "run": 0, "seed": 0, "outcome": o, "time": t, "metric": m, "path_length": 1.0,
             "min_clearance": 0.1, "optimal_time": 6.0}
            for w, o, t, m in ((0, "goal", 20.0, 0.3), (6, "collision", 3.0, 0.0), (12, "goal", 12.0, 0.5),
                               (18, "timeout", 100.0, 0.0), (24, "goal", 40.0, 0.15))]
    res = barn.BarnResult.from_runs(rows, controller="x", runs_per_world=1)
    easy, hard = barn_report.easiest_and_hardest(res, k=2)
    assert easy == [12, 0] and hard == [18, 6]  # ties (metric 0) broken by success, then index
    fig = barn_report.plot_per_world(res)
    assert len(fig.axes) == 2 and len(fig.axes[1].lines[0].get_xdata()) == 5
    import matplotlib.pyplot as plt

    plt.close(fig)  # test_cli_report_sets checks that no figure is left open


@pytest.mark.parametrize("argv, msg", [
    (["--controller", "mpc"], "controller"),
    (["--worlds", "1,x"], "--worlds"),
    (["--worlds", "300"], "index"),
    (["--runs", "0"], "--runs"),
    (["--controller", "apf", "--guidance", "goal", "--robot", "husky", "--worlds", "1"], "robot"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "v_max"], "--set"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "warp=9"], "warp"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "v_max=-1"], "v_max"),
])
def test_bad_arguments_exit_2(tmp_path, capsys, argv, msg):
    assert main(["barn", *argv, "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("iaofc: error:") and msg in err[0]


def test_set_passes_episode_options(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["barn", "--controller", "apf", "--worlds", "18", "--runs", "1", "--guidance", "goal",
                 "--set", "v_max=1.0", "--set", "clearance=true", "--out", str(out), "--no-progress"]) == 0
    runs = list(csv.DictReader(io.StringIO((out / "runs.csv").read_text())))
    ref = barn.evaluate(barn.controller("apf"), [18], runs=1, guidance="goal", v_max=1.0, progress=False)
    other = barn.evaluate(barn.controller("apf"), [18], runs=1, guidance="goal", progress=False)
    assert float(runs[0]["time"]) == pytest.approx(ref.runs[0]["time"])
    assert ref.runs[0]["time"] != other.runs[0]["time"]


def test_the_shipped_tuned_controller_runs_with_its_options(tmp_path):
    from iaofc.fuzzy import paper_controller
    from iaofc.reproduce import barn as rb

    assert barn.tuned_options() == rb.OPTIONS  # the shipped file states the options it is reported with
    tuned = barn.controller("tuned")
    assert tuned.system.to_fis() != paper_controller(1).to_fis()  # it is tuned
    out = tmp_path / "rep"
    assert main(["barn", "--controller", "tuned", "--worlds", "1,2", "--runs", "1", "--out", str(out),
                 "--no-progress"]) == 0
    runs = list(csv.DictReader(io.StringIO((out / "runs.csv").read_text())))
    ref = barn.evaluate(tuned, [1, 2], runs=1, progress=False, **barn.tuned_options())
    assert [r["outcome"] for r in runs] == [r["outcome"] for r in ref.runs]
    assert [float(r["time"]) for r in runs] == pytest.approx([r["time"] for r in ref.runs])
