"""`iaofc dynabarn` (the report's files, contents and figures), `iaofc reproduce dynabarn` (its
files, its controller list, the Wilcoxon test against scipy) and iaofc/DynaBARN-v0."""
from __future__ import annotations

import csv
import io
import json
import math
import warnings

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from scipy.stats import wilcoxon

from iaofc.cli import main
from iaofc.sim import barn, dynabarn, dynabarn_report

matplotlib.use("Agg")

WORLDS = [3, 25, 45]  # one of each difficulty


def _rows(text):
    return list(csv.DictReader(io.StringIO(text)))


@pytest.fixture(scope="module")
def small_result():
    return dynabarn.evaluate(barn.controller("apf"), worlds=WORLDS, runs=2, guidance="goal", progress=False)


def test_dynabarn_writes_the_report(tmp_path, capsys, small_result):
    out = tmp_path / "rep"
    # guidance "goal": quick (no planning); the protocol's defaults are tested in test_sim_dynabarn.py
    rc = main(["dynabarn", "--controller", "apf", "--worlds", ",".join(map(str, WORLDS)), "--runs", "2",
               "--guidance", "goal", "--out", str(out), "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "| hard |" in text and f"wrote {out / 'report.md'}" in text
    assert sorted(p.name for p in out.iterdir()) == sorted(dynabarn_report.REPORT_FILES)
    for name in dynabarn_report.REPORT_FILES:
        assert (out / name).stat().st_size > 0
    md = (out / "report.md").read_text()
    assert "OT = 10 s" in md and "0.125" in md and "not a score" in md
    for d in ("all", "easy", "medium", "hard"):
        assert f"| {d} |" in md
    # the files hold the same runs as the protocol called directly
    runs = _rows((out / "runs.csv").read_text())
    assert [(int(r["world"]), r["outcome"], float(r["time"]), float(r["phase"])) for r in runs] == \
        [(r["world"], r["outcome"], r["time"], r["phase"]) for r in small_result.runs]
    per_world = _rows((out / "per_world.csv").read_text())
    assert [int(r["world"]) for r in per_world] == WORLDS
    for r in per_world:  # the per-world CSV is the mean of the run CSV
        mine = [float(x["metric"]) for x in runs if x["world"] == r["world"]]
        assert float(r["metric"]) == pytest.approx(sum(mine) / len(mine))
    from PIL import Image

    gif = Image.open(out / "run.gif")
    assert gif.n_frames > 10


def test_without_matplotlib_the_data_files_are_written_and_one_line_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(dynabarn_report, "can_plot", lambda: False)
    out = tmp_path / "rep"
    assert main(["dynabarn", "--controller", "apf", "--worlds", "3", "--runs", "1", "--guidance", "goal",
                 "--out", str(out), "--no-progress"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "iaofc[plot]" in err[0] and "matplotlib" in err[0]
    assert sorted(p.name for p in out.iterdir()) == ["per_world.csv", "report.md", "runs.csv"]
    assert "no figures" in (out / "report.md").read_text()


def test_the_figures_are_figures_and_draw_the_obstacles_loops(small_result):
    fig = dynabarn_report.plot_by_difficulty(small_result)
    plt.close(fig)  # (later tests check that reports leave no figure open)
    bars = fig.axes[1].patches  # the metric panel: all, easy, medium, hard
    assert [b.get_height() for b in bars] == pytest.approx(
        [small_result.summary["Avg Metric"]] + [small_result.by_difficulty[d]["Avg Metric"]
                                                 for d in ("easy", "medium", "hard")])
    ep = dynabarn_report.traced_runs(small_result, barn.controller("apf"), [(45, 1)])[0]
    assert ep.outcome == small_result.runs[-1]["outcome"] and ep.phase == small_result.runs[-1]["phase"]
    m = dynabarn.world(45)
    fig = dynabarn_report.plot_montage([(m, ep, "hard")])
    plt.close(fig)
    assert isinstance(fig, matplotlib.figure.Figure)
    # every obstacle's loop is drawn (red) and passes through that obstacle's keyframes
    loops = dynabarn_report.obstacle_loops(m, samples=400)
    assert len(loops) == len(m.dynamic)
    for loop, d in zip(loops, m.dynamic):
        k = np.asarray(d["keyframes"])[:, 1:]
        near = np.min(np.linalg.norm(loop[:, None, :] - k[None], axis=2), axis=0)
        assert np.all(near < 0.5)  # 400 samples over one loop pass every keyframe closely
        assert np.allclose(loop[0], k[0]) and np.allclose(loop[-1], k[-1])
    red = [ln for ln in fig.axes[0].lines if ln.get_color() == "tab:red" and len(ln.get_xdata()) == 200]
    assert len(red) == len(m.dynamic)
    # where the obstacles are drawn at the run's end is where the run had them (its trace)
    at_end = dynabarn_report._obstacles_at(m, ep, float(ep.trace["time"][-1]))
    assert ep.time < ep.trace["time"][-1]  # the run's clock started after 0.1 m, the obstacles' did not
    assert np.allclose(at_end, np.column_stack([ep.trace["dynamic_x"][-1], ep.trace["dynamic_y"][-1]]))


def test_montage_and_gif_choices():
    rows = [{"world": w, "run": r, "seed": r, "outcome": o, "time": 20.0, "metric": m, "path_length": 1.0,
             "min_clearance": 0.1, "optimal_time": 10.0, "steps": 1, "phase": 0.0}
            for w, r, o, m in ((0, 0, "goal", 0.5), (0, 1, "collision", 0.0), (1, 0, "collision", 0.0),
                               (1, 1, "collision", 0.0), (45, 0, "collision", 0.0), (45, 1, "goal", 0.5))]
    res = dynabarn.DynaBarnResult.from_runs(rows, controller="x", runs_per_world=2, run_seeds=[0, 1])
    assert dynabarn_report.montage_choice(res) == [(0, 0, "easy, best"), (1, 0, "easy, worst"),
                                                   (45, 0, "hard, best")]
    # a successful run on the world with the most obstacles among those with a success
    assert len(dynabarn.world(45).dynamic) > len(dynabarn.world(0).dynamic)
    assert dynabarn_report.gif_choice(res) == (45, 1)


@pytest.mark.parametrize("argv, msg", [
    (["--controller", "mpc"], "controller"),
    (["--worlds", "1,x"], "--worlds"),
    (["--worlds", "60"], "0-59"),
    (["--worlds", "extreme"], "--worlds"),
    (["--runs", "0"], "--runs"),
    (["--threads", "0"], "--threads"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "v_max"], "--set"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "warp=9"], "warp"),
    (["--controller", "apf", "--guidance", "goal", "--worlds", "1", "--set", "phase=-1"], "phase"),
])
def test_bad_arguments_exit_2(tmp_path, capsys, argv, msg):
    assert main(["dynabarn", *argv, "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("iaofc: error:") and msg in err[0]
    assert not (tmp_path / "o").exists()


def test_set_phase_fixes_every_runs_phase(tmp_path):
    out = tmp_path / "rep"
    assert main(["dynabarn", "--controller", "apf", "--worlds", "easy", "--runs", "2", "--guidance", "goal",
                 "--set", "phase=12.5", "--out", str(out), "--no-progress"]) == 0
    runs = _rows((out / "runs.csv").read_text())
    assert len(runs) == 40 and {float(r["phase"]) for r in runs} == {12.5}


# ---- iaofc reproduce dynabarn

def test_wilcoxon_over_worlds_is_scipys_test():
    from iaofc.reproduce.dynabarn import wilcoxon_over_worlds

    iao = [0.30, 0.25, 0.00, 0.41, 0.50, 0.12, 0.33, 0.20, 0.00, 0.45, 0.38, 0.29]
    ao = [0.20, 0.25, 0.10, 0.30, 0.35, 0.02, 0.31, 0.05, 0.00, 0.40, 0.39, 0.10]
    w = wilcoxon_over_worlds(iao, ao)
    ref2 = wilcoxon(iao, ao, zero_method="wilcox", alternative="two-sided")
    ref1 = wilcoxon(iao, ao, zero_method="wilcox", alternative="greater")
    assert w["statistic"] == ref2.statistic and w["pvalue"] == ref2.pvalue
    assert w["pvalue_greater"] == ref1.pvalue
    assert (w["higher"], w["equal"], w["lower"]) == (8, 2, 2)
    assert w["verdict"] == "a better" and ref1.pvalue < 0.05
    # reversed, AO is the better one; equal tables have no difference at all
    assert wilcoxon_over_worlds(ao, iao)["verdict"] == "b better"
    same = wilcoxon_over_worlds(iao, iao)
    assert same["verdict"] == "no difference" and same["pvalue"] == 1.0 and math.isnan(same["statistic"])
    close = wilcoxon_over_worlds([0.1, 0.2, 0.3, 0.4], [0.2, 0.1, 0.35, 0.38])
    assert close["verdict"] == "no significant difference"
    with pytest.raises(ValueError, match="equal-length"):
        wilcoxon_over_worlds([1.0, 2.0], [1.0])


def test_the_controller_list_picks_move_base_from_the_registry(monkeypatch):
    from iaofc.reproduce import dynabarn as rd
    from iaofc.sim import controllers

    base = ["table1", "type1", "IAO-tuned", "AO-tuned", "apf", "dwa"]
    reg = dict(controllers.CONTROLLERS)
    reg.pop("move_base", None)
    monkeypatch.setattr(controllers, "CONTROLLERS", reg)
    assert rd.controller_names() == base
    monkeypatch.setattr(controllers, "CONTROLLERS", {**reg, "move_base": reg["dwa"]})
    assert rd.controller_names() == [*base, "move_base"]


def test_reproduce_dynabarn_writes_its_files(tmp_path):
    from iaofc.reproduce import dynabarn as rd

    p = rd.DynaBarnProfile("smoke", pop_size=2, max_iter=1, tune_worlds=1, tune_runs=1, test_runs=1,
                           test_worlds=[0, 1, 20, 40])
    report = rd.run(tmp_path, profile=p, progress=False)
    md = report.read_text()
    assert "IAO vs AO" in md and "Wilcoxon" in md and "dynabarn-train-easy-0" in md
    for name in ("iao_dynabarn.fis", "ao_dynabarn.fis"):
        assert (tmp_path / name).read_text().startswith("[System]")
    rows = _rows((tmp_path / "summary.csv").read_text())
    names = rd.controller_names()
    assert [r["controller"] for r in rows] == [n for n in names for _ in range(4)]
    assert [r["worlds"] for r in rows[:4]] == ["all", "easy", "medium", "hard"]
    # the test in wilcoxon.json is scipy's on the per-world metrics of per_world.csv
    pw = _rows((tmp_path / "per_world.csv").read_text())
    a = [float(r["metric"]) for r in pw if r["controller"] == "IAO-tuned"]
    b = [float(r["metric"]) for r in pw if r["controller"] == "AO-tuned"]
    w = json.loads((tmp_path / "wilcoxon.json").read_text())
    assert w["n"] == 4 and w["mean_a"] == pytest.approx(np.mean(a)) and w["mean_b"] == pytest.approx(np.mean(b))
    if any(x != y for x, y in zip(a, b)):
        assert w["pvalue"] == pytest.approx(wilcoxon(a, b, zero_method="wilcox").pvalue)
    # the saved IAO controller scores as the summary says
    res = dynabarn.evaluate(barn.controller(tmp_path / "iao_dynabarn.fis"), [0, 1, 20, 40], runs=1,
                            progress=False, **rd.OPTIONS)
    iao = [r for r in rows if r["controller"] == "IAO-tuned" and r["worlds"] == "all"][0]
    assert float(iao["Avg Success"]) == res.summary["Avg Success"]
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["iao_beats_ao"] == (w["verdict"] == "a better")


def test_dynabarn_is_part_of_reproduce_all_and_its_summary_row(tmp_path):
    from iaofc.reproduce import runner

    assert "dynabarn" in runner.PART_ORDER["all"] and runner.PART_ORDER["dynabarn"] == ("dynabarn",)
    (tmp_path / "dynabarn").mkdir()
    w = {"n": 60, "higher": 30, "equal": 10, "lower": 20, "mean_a": 0.2, "mean_b": 0.15, "statistic": 300.0,
         "pvalue": 0.01, "pvalue_greater": 0.005, "verdict": "a better", "alpha": 0.05}
    (tmp_path / "dynabarn" / "summary.json").write_text(json.dumps(
        {"profile": {"pop_size": 12, "max_iter": 12, "test_runs": 10}, "wilcoxon": w, "iao_beats_ao": True}))
    text = runner.summary_section(tmp_path, ("dynabarn",), "paper")
    assert "DynaBARN" in text and "p = 0.01" in text and "| yes |" in text


# ---- iaofc/DynaBARN-v0

def test_dynabarn_env_is_registered_on_the_generated_train_worlds():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env

    import iaofc.gym  # noqa: F401  (registers the ids)

    assert "iaofc/DynaBARN-v0" in gym.registry
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make("iaofc/DynaBARN-v0", train_worlds=4)
        check_env(env.unwrapped, skip_render_check=True)
    u = env.unwrapped
    assert [m.name for m in u.maps] == [w.name for w in dynabarn.train_worlds(4)]
    assert not {m.name for m in u.maps} & {w.name for w in dynabarn.worlds("all")}
    assert all(m.dynamic and "keyframes" in m.dynamic[0] for m in u.maps)
    o = u._s.options
    assert o.goal_tolerance == dynabarn.SUCCESS_RADIUS and u.observation_space.shape == (6,)
    assert (u._cfg.robot, u._cfg.guidance) == ("jackal_challenge_skid", "costmap")  # the challenge's conditions
    # the same seed, the same episode (obstacle phase included)
    a = [env.reset(seed=5)[0]] + [env.step(np.array([1.0, 0.1], np.float32))[0] for _ in range(5)]
    b = [env.reset(seed=5)[0]] + [env.step(np.array([1.0, 0.1], np.float32))[0] for _ in range(5)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    vec = gym.make_vec("iaofc/DynaBARN-v0", num_envs=2, vectorization_mode="vector_entry_point", train_worlds=2)
    assert vec.reset(seed=0)[0].shape == (2, 6)
    with pytest.raises(TypeError, match="map_or_maps"):
        gym.make("iaofc/DynaBARN-v0", map_or_maps="static-simple")
    with pytest.raises(ValueError, match="train_worlds"):
        gym.make("iaofc/DynaBARN-v0", train_worlds=0)
    with pytest.raises(ValueError, match="train_seed"):
        gym.make("iaofc/DynaBARN-v0", train_seed=-1)
