"""The safety shield (shield_horizon > 0, cpp/iaofc/sim/shield.cpp): each command's sweep of the
body checked against the scan's points, replaced when it would touch one.

References: hand-built maps with the hand-computed geometry of the Jackal's body (half sizes
0.229 x 0.2078 m about its centre, corners 0.309 m out at 42.2 degrees), a constant command
from a Python policy, and the same runs without the shield.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc.sim import barn
from iaofc.sim.maps import load_map

# The challenge's Jackal with an ideal drive (so that the executed command is the checked one)
# and a noiseless laser.
JACKAL = dict(robot="jackal_challenge", tau_v=0.0, tau_omega=0.0, latency=0, noise_sigma=0.0, sensor_hz=0.0)


def _room(obstacles, start=(1.0, 1.0), goal=(3.5, 1.0)):
    return load_map({"name": "room", "size": [4.0, 2.0], "start": list(start), "goal": list(goal),
                     "start_heading": 0.0, "start_goal_clearance": 0.0, "obstacles": obstacles})


def _constant(v, w):
    return sim.PolicyController(lambda obs: np.tile(np.float32([v, w]), (obs.shape[0], 1)), name="const")


def _policy_action(v_frac: float, w_frac: float):
    # PolicyController actions in [-1, 1]: v = (a0 + 1) / 2 v_max forward-only, a0 v_max when the
    # robot may reverse (jackal_challenge may); omega = a1 omega_max.
    return _constant(v_frac, w_frac)


def test_off_by_default_and_off_is_the_same_episode():
    m = barn.world(5)
    # tuned's options without its shield (they turn it on)
    kw = barn.protocol_options(**{k: v for k, v in barn.tuned_options("tuned").items() if not k.startswith("shield_")})
    a = sim.run_episode(m, barn.controller("tuned"), trace=True, **kw)
    b = sim.run_episode(m, barn.controller("tuned"), trace=True, shield_horizon=0.0, **kw)
    assert a.shield_steps == 0 and np.array_equal(a.trace["x"], b.trace["x"]) and a.cost == b.cost


def test_it_stops_the_body_short_of_a_wall_it_would_hit():
    # A wall whose face is at x = 1.6: the body's front (centre + 0.229) starts 0.371 m from it.
    m = _room([{"type": "rect", "center": [1.65, 1.0], "size": [0.1, 2.0]}])
    go = _policy_action(0.25, 0.0)  # 0.25 * 2.0 m/s = 0.5 m/s straight on
    bare = sim.run_episode(m, go, max_steps=60, trace=True, **JACKAL)
    assert bare.outcome == "collision"
    e = sim.run_episode(m, go, max_steps=60, trace=True, shield_horizon=0.3, **JACKAL)
    assert e.outcome == "timeout" and e.shield_steps > 0
    front = e.final_pose[0] + 0.229
    # Stopped within the margin plus one horizon's travel of the face, and not through it.
    assert 1.6 - (0.02 + 0.5 * 0.3) - 1e-9 <= front < 1.6 - 0.02 + 1e-9


def test_it_stops_a_turn_in_place_before_a_corner_reaches_the_wall():
    # Wall face 0.28 m to the left of the centre (y = 1.28), parallel to the heading: turning in
    # place sweeps the front-left corner (0.309 m out at 42.2 deg) onto it after about 0.40 rad.
    m = _room([{"type": "rect", "center": [2.0, 1.33], "size": [4.0, 0.1]}])
    turn = _policy_action(0.0, 0.25)  # v = 0 (a0 = 0 with reverse), omega = 1 rad/s
    bare = sim.run_episode(m, turn, max_steps=40, trace=True, **JACKAL)
    assert bare.outcome == "collision"
    hit_at = math.asin(0.28 / math.hypot(0.229, 0.2078)) - math.atan2(0.2078, 0.229)
    assert bare.final_pose[2] == pytest.approx(hit_at, abs=0.03)
    e = sim.run_episode(m, turn, max_steps=40, trace=True, shield_horizon=0.3, **JACKAL)
    assert e.outcome == "timeout" and e.shield_steps > 0
    theta = e.final_pose[2]
    # With the 0.02 m margin the corner stops short: sin(42.2 deg + theta) * 0.309 < 0.28.
    assert theta < hit_at and math.hypot(0.229, 0.2078) * math.sin(math.atan2(0.2078, 0.229) + theta) < 0.28


def test_it_backs_out_when_every_forward_choice_hits():
    # A pocket: walls ahead and on both sides close to the body; the command drives into it.
    m = _room([{"type": "rect", "center": [1.5, 1.0], "size": [0.1, 1.0]},
               {"type": "rect", "center": [1.0, 1.27], "size": [1.0, 0.06]},
               {"type": "rect", "center": [1.0, 0.73], "size": [1.0, 0.06]}], start=(1.1, 1.0))
    go = _policy_action(0.1, 0.5)
    e = sim.run_episode(m, go, max_steps=40, trace=True, shield_horizon=0.3, shield_escape=0.2, **JACKAL)
    assert e.outcome != "collision" and e.shield_steps > 0
    assert np.min(e.trace["v"]) == pytest.approx(-0.2)  # backed at shield_reverse


def test_it_needs_a_scan_and_valid_options():
    with pytest.raises(ValueError, match="shield_horizon"):
        sim.run_episode("static-simple", "table1", shield_horizon=0.3)  # the paper's three rays
    for k, v in [("shield_horizon", -1.0), ("shield_horizon", math.nan), ("shield_margin", -0.1),
                 ("shield_reverse", -1.0), ("shield_escape", math.inf)]:
        with pytest.raises(ValueError, match=k):
            sim.run_episode(barn.world(5), "tuned", max_steps=5, **{**JACKAL, "shield_horizon": 0.3, k: v})


def test_threads_give_the_same_shielded_runs():
    ms = [barn.world(i) for i in (47, 56, 79)]  # train worlds where the tuned controller collides unshielded
    kw = barn.protocol_options(**{**barn.tuned_options("tuned"), "shield_horizon": 0.3, "shield_escape": 0.2})
    one = sim.run_batch(ms, [barn.controller("tuned")], [0, 1], threads=1, **kw)
    two = sim.run_batch(ms, [barn.controller("tuned")], [0, 1], threads=2, **kw)
    assert np.array_equal(one.mean_cost(), two.mean_cost())
    assert sum(one[0, i, k].shield_steps for i in range(3) for k in range(2)) > 0  # the shield acted
    assert [one[0, i, k].shield_steps for i in range(3) for k in range(2)] == \
        [two[0, i, k].shield_steps for i in range(3) for k in range(2)]
