"""BARN under the challenge's conditions (issue 19 items 4 and 6): the two metric formulas, the
protocol's defaults, the conditions line and the known-map labels."""
from __future__ import annotations

import math

import numpy as np
import pytest

from iaofc.sim import barn


def _metric_reference(success, t, ot, lower):
    # run.py: OT / clip(T, lower OT, 8 OT) for a success, 0 otherwise (by hand, per run).
    if not success:
        return 0.0
    return ot / min(max(t, lower * ot), 8 * ot)


@pytest.mark.parametrize("t", [0.5, 1.0, 2.5, 3.0, 4.0, 6.0, 9.0, 100.0])
def test_both_metric_formulas_against_run_py_by_hand(t):
    ot = 1.5
    for lower in (2.0, 4.0):
        got = float(barn.navigation_metric(True, t * ot, ot, lower))
        assert got == pytest.approx(_metric_reference(True, t * ot, ot, lower), rel=1e-15)
    assert float(barn.navigation_metric(True, 0.1, ot)) == 0.5  # the 2 OT clip's best
    assert float(barn.navigation_metric(True, 0.1, ot, 4.0)) == 0.25  # the published row's best
    assert float(barn.navigation_metric(False, 3.0, ot, 4.0)) == 0.0
    with pytest.raises(ValueError, match="lower"):
        barn.navigation_metric(True, 1.0, 1.0, 9.0)


def test_every_run_and_summary_carry_both_metrics():
    r = barn.evaluate("table1", worlds=[0, 6], runs=2, progress=False, threads=1)
    for run in r.runs:
        ok = run["outcome"] == "goal"
        assert run["metric"] == pytest.approx(_metric_reference(ok, run["time"], run["optimal_time"], 2.0))
        assert run["metric_4ot"] == pytest.approx(_metric_reference(ok, run["time"], run["optimal_time"], 4.0))
        assert run["metric_4ot"] <= run["metric"]
    per_world = [np.mean([x["metric_4ot"] for x in r.runs if x["world"] == w]) for w in (0, 6)]
    assert r.summary["Avg Metric 4OT"] == pytest.approx(np.mean(per_world))
    assert "metric_4ot" in r.to_csv(per="run").splitlines()[0].split(",")
    assert "metric_4ot" in r.to_csv(per="world").splitlines()[0].split(",")


def test_the_published_row_is_shown_under_its_own_formula():
    assert math.isnan(barn.PUBLISHED_DWA["Avg Metric"])  # never published under the 2 OT clip
    assert barn.PUBLISHED_DWA["Avg Metric 4OT"] == 0.1693
    r = barn.evaluate("table1", worlds=[0], runs=1, progress=False, threads=1)
    md = r.to_markdown()
    head, published = md.splitlines()[2], md.splitlines()[-1]
    assert "Avg Metric 4OT" in head and "Avg Metric" in head
    cells = [c.strip() for c in published.split("|")]
    assert cells[cells.index("Gazebo + move_base") + 2:cells.index("Gazebo + move_base") + 4] == ["n/a", "0.1693"]


def test_the_protocol_defaults_are_the_challenges_conditions():
    kw = barn.protocol_options()
    assert (kw["robot"], kw["guidance"]) == ("jackal_challenge_skid", "costmap") == (barn.DEFAULT_ROBOT,
                                                                                     barn.DEFAULT_GUIDANCE)
    from iaofc.sim.episode import episode_options

    o = episode_options(0, **kw)
    assert o.robot.footprint == "jackal" and o.robot.reverse and o.robot.laser.beams == 720
    assert o.robot.sensor_hz == 50 and o.clock_distance == pytest.approx(0.1)
    assert o.robot.icr_offset == pytest.approx(0.05)  # the skid's centre of rotation, calibrated on train worlds
    assert o.noise.sigma * o.robot.ray_range == pytest.approx(0.001)  # the UST-10's 1 mm
    assert o.max_steps == 2000 and o.goal_tolerance == 1.0  # 100 s at 20 Hz, 1 m
    # A longer reading range keeps the sensor's noise in metres (the simulator's is relative).
    o5 = episode_options(0, **barn.protocol_options(ray_range=5.0))
    assert o5.noise.sigma * o5.robot.ray_range == pytest.approx(0.001)
    o_old = episode_options(0, **barn.protocol_options(robot="jackal", guidance="path", ray_range=5.0))
    assert o_old.noise.sigma * o_old.robot.ray_range == pytest.approx(0.02)  # the 'jackal' preset's 2 cm
    r = barn.evaluate("table1", worlds=[0], runs=1, progress=False, threads=1)
    assert r.options["guidance"] == "costmap" and r.guidance == "costmap" and r.robot == "jackal_challenge_skid"


def test_the_conditions_line_names_a_known_map():
    line = barn.conditions(barn.protocol_options())
    assert "jackal_challenge_skid" in line and "chassis + wheels" in line and "720 beams" in line
    assert "ICR 0.05 m ahead" in line
    assert "costmap sensed from the laser, replanned at 5 Hz" in line and "clock from 0.1 m" in line
    assert "KNOWN MAP" not in line
    known = barn.conditions(barn.protocol_options(**barn.tuned_options("tuned_known_map")))
    assert "KNOWN MAP" in known and "disc r=0.267 m" in known and "ideal drive" in known
    r = barn.evaluate("table1", worlds=[0], runs=1, progress=False, threads=1, guidance="path")
    assert r.to_markdown().startswith("Conditions: ") and "KNOWN MAP" in r.to_markdown().splitlines()[0]


def test_tuned_controllers_and_their_options():
    assert set(barn.TUNED_CONTROLLERS) == {"tuned", "tuned_known_map", "tuned_shield"}
    known = barn.tuned_options("tuned_known_map")
    assert (known["robot"], known["guidance"]) == ("jackal", "path")
    # tuned: reported with the options of iaofc reproduce barn, the safety shield on, under the
    # defaults; tuned_shield (its start) under the robot it was tuned and reported with.
    from iaofc.reproduce.barn import OPTIONS, PROFILES

    assert barn.tuned_options("tuned") == OPTIONS and OPTIONS["shield_horizon"] > 0 and "robot" not in OPTIONS
    assert barn.tuned_options("tuned_shield")["robot"] == "jackal_challenge" != barn.DEFAULT_ROBOT
    assert barn.tuned_options("tuned_shield")["shield_horizon"] > 0 and PROFILES["paper"].start == "tuned_shield"
    with pytest.raises(ValueError, match="tuned_options: expected one of tuned, tuned_known_map, tuned_shield"):
        barn.tuned_options("tuned_elsewhere")
    from iaofc.sim.controllers import CONTROLLERS

    assert "KNOWN MAP" in CONTROLLERS["tuned_known_map"].description


def test_reproduce_all_barn_table_part(tmp_path, monkeypatch):
    import csv

    from iaofc.reproduce import barn_table, runner

    assert "barn_table" in runner.PART_ORDER["all"]
    monkeypatch.setitem(barn_table.BUDGET, "quick", (1, 1))  # one test world, one run a controller
    report = barn_table.run(tmp_path, profile="quick", progress=False)
    rows = list(csv.DictReader(open(tmp_path / "table.csv")))
    names = [r["controller"] for r in rows]
    assert names[0] == "tuned" and "tuned_known_map" in names and names[-1] == "move_base DWA (published)"
    cond = {r["controller"]: r["conditions"] for r in rows}
    assert cond["tuned"] == "challenge" and cond["tuned_known_map"] == "KNOWN MAP"
    s = runner._read_summary(tmp_path)
    assert s["worlds"] == 1 and "KNOWN MAP" in s["conditions"]["tuned_known_map"]
    row = barn_table.summary_row(s)
    assert "(1 x 1)" in row[0] and "tuned_known_map" in row[3] and "KNOWN MAP" in row[3]
    assert "known map" in report.read_text()
    # The rows are `iaofc reproduce barn`'s: the untuned baselines with its BASELINE_OPTIONS (v_max
    # 1.5, no shield), not evaluate's defaults; a shipped tuned controller with its own options.
    from iaofc.reproduce import barn as rb

    assert rb.report_options("table1") == rb.BASELINE_OPTIONS and rb.report_options("move_base") == {}
    assert rb.report_options("tuned") == barn.tuned_options("tuned")
    assert rb.report_options("table1", tuned={"table1": None}) == rb.OPTIONS
    ref = barn.evaluate("table1", barn.worlds("test")[:1], runs=1, seed=0, progress=False, **rb.BASELINE_OPTIONS)
    got = next(r for r in rows if r["controller"] == "table1")
    assert float(got["Avg Metric"]) == pytest.approx(ref.summary["Avg Metric"], abs=1e-12)
    assert float(got["Avg Success"]) == ref.summary["Avg Success"]
    assert s["conditions"]["table1"] == ref.conditions


def test_dynabarn_defaults_are_barns():
    from iaofc.sim import dynabarn

    r = dynabarn.evaluate("table1", worlds=[0], runs=1, progress=False, threads=1)
    assert (r.robot, r.guidance) == (barn.DEFAULT_ROBOT, barn.DEFAULT_GUIDANCE)
    assert r.options["robot"] == "jackal_challenge_skid" and "KNOWN MAP" not in r.conditions
