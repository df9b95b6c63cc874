"""The move_base baseline from Python: its registry name, its parameters, its need of a scan, and
bit-identical BARN runs for any thread count."""
from __future__ import annotations

import math

import pytest

from iaofc.sim import CONTROLLERS, MoveBase, barn
from iaofc.sim.controllers import controller

CONDITIONS = dict(robot="jackal_challenge", guidance="costmap", footprint="jackal", sensor="laser",
                  clock_distance=0.1)


def test_registered_by_name():
    assert "move_base" in CONTROLLERS
    assert "move_base" in barn.CONTROLLERS
    c = barn.controller("move_base")
    assert isinstance(c, MoveBase)
    assert c.native.name == "move_base"
    assert isinstance(controller("move_base"), MoveBase)


def test_parameters_are_the_challenge_s_and_checked():
    p = MoveBase().params
    lp = p.local
    assert (lp.max_vel_x, lp.min_vel_x, lp.max_vel_theta, lp.min_in_place_vel_theta) == (0.5, 0.1, 1.57, 0.314)
    assert (lp.sim_time, lp.vx_samples, lp.vtheta_samples, lp.escape_vel) == (2.0, 6, 20, -0.5)
    assert (lp.pdist_scale, lp.gdist_scale, lp.occdist_scale) == (0.75, 1.0, 0.1)
    assert (p.controller_patience, p.planner_patience, p.inflation_radius) == (15.0, 5.0, 0.3)
    assert math.isclose(lp.half_length, 0.31) and math.isclose(lp.half_width, 0.265)
    m = MoveBase(occdist_scale=0.05, controller_patience=10, reset_clears=True)
    assert m.params.local.occdist_scale == 0.05 and m.params.controller_patience == 10 and m.params.reset_clears
    with pytest.raises(TypeError, match="nonsense"):
        MoveBase(nonsense=1)
    with pytest.raises(ValueError, match="max_vel_x"):
        MoveBase(max_vel_x=-1)


def test_needs_the_laser():
    w = barn.worlds("train")[0]
    with pytest.raises(ValueError, match="sensor='laser'"):
        barn.evaluate(barn.controller("move_base"), worlds=[w], runs=1, progress=False, robot="jackal_challenge",
                      guidance="goal", sensor="rays")


def test_same_runs_for_one_and_two_threads():
    ws = barn.worlds("train")[:2]
    a = barn.evaluate(barn.controller("move_base"), worlds=ws, runs=1, threads=1, progress=False, **CONDITIONS)
    b = barn.evaluate(barn.controller("move_base"), worlds=ws, runs=1, threads=2, progress=False, **CONDITIONS)
    for ra, rb in zip(a["runs"], b["runs"]):
        assert ra["outcome"] == rb["outcome"]
        assert ra["time"] == rb["time"] and ra["path_length"] == rb["path_length"]
