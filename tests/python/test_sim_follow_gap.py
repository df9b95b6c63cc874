"""The Follow-the-Gap controller (registry kind "follow_gap", docs/sim.md "Follow the Gap") against
a plain numpy implementation of the same rules on hand-built scans (fed through probe_controller),
the gap centre and FGM's blend checked by hand, and deterministic episodes by name on a paper map
and a BARN train world."""
from __future__ import annotations

import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _cs
from iaofc.sim.episode import episode_options
from iaofc.sim.controllers import NativeController

DEG = math.pi / 180
R, V_MAX, RAY_RANGE = 5.0, 30.0, 100.0  # the paper's robot (defaults of EpisodeOptions)
DEFAULTS = dict(margin=0.5 * R, gap_threshold=4 * R, alpha=6 * R, beta=1.0, heading_gain=2.0,
                slow_distance=4 * R, min_fraction=0.2)


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def reference(ranges, hits, angles, rims, pose, goal, front_angle, p):
    """FGM's rules in numpy: (omega, v) and the gap centre (None: no gap)."""
    r, hits, a, rims = (np.asarray(x, float) for x in (ranges, hits, angles, rims))
    hits = hits.astype(bool)
    free, nearest = r.copy(), None
    if hits.any():
        nearest = int(np.flatnonzero(hits)[np.argmin(r[hits])])  # argmin: the first of equals
        px, py = r[nearest] * math.cos(a[nearest]), r[nearest] * math.sin(a[nearest])
        along = np.cos(a) * px + np.sin(a) * py
        across = np.abs(np.cos(a) * py - np.sin(a) * px)
        free[(along > 0) & (across <= R + p["margin"])] = 0.0
    phi_goal = wrap(math.atan2(goal[1] - pose[1], goal[0] - pose[0]) - pose[2])
    ok = np.concatenate([[False], free > p["gap_threshold"], [False]])
    starts = np.flatnonzero(ok[1:] & ~ok[:-1])
    ends = np.flatnonzero(ok[:-1] & ~ok[1:]) - 1
    gaps = sorted(((-(e - s), abs(0.5 * (a[s] + a[e]) - phi_goal), s, e) for s, e in zip(starts, ends)))
    centre = 0.5 * (a[gaps[0][2]] + a[gaps[0][3]]) if gaps else None
    phi_gap = centre if gaps else a[int(np.argmax(free))]
    if nearest is None:
        phi = phi_goal
    else:
        w = p["alpha"] / r[nearest]
        phi = (w * phi_gap + p["beta"] * phi_goal) / (w + p["beta"])
    sector = np.abs(a) <= front_angle + 1e-12
    clear = (r - rims)[sector].min()
    v = V_MAX * min(1.0, max(p["min_fraction"], clear / p["slow_distance"])) * max(0.0, math.cos(phi))
    return p["heading_gain"] * phi, v, centre


def laser_robot(beams=181, fov=180.0):
    return episode_options(sensor="laser", beams=beams, fov_deg=fov).robot


def probe(robot, observations, **options):
    c = NativeController("follow_gap", **options)
    return _cs.probe_controller(c.native, robot, [0.0, 0.0], [100.0, 0.0], 0.0, observations)


def wall_with_openings(openings, post=None, wall=15.0, miss=30.0):
    """181 beams over 180 degrees (beam k at k - 90 degrees): a wall at `wall`, misses over each
    (lo, hi) opening in degrees, and a post (angle, range) if given."""
    deg = np.arange(181) - 90.0
    r = np.full(181, wall)
    for lo, hi in openings:
        r[(deg >= lo) & (deg <= hi)] = miss
    if post:
        r[deg == post[0]] = post[1]
    return r


def test_a_wall_with_one_opening_steers_into_it_by_hand():
    robot = laser_robot()
    assert robot.radius == R and robot.laser.range == 30.0 and robot.ray_angle_deg == 45.0
    ranges = wall_with_openings([(30, 45)], post=(-40, 12.0))
    o = _cs.Observation(pose=[0.0, 0.0, 0.0], goal=[100.0, 0.0], scan=ranges.tolist())
    # beta = 0: phi is the gap's centre alone, (30 + 45) / 2 degrees.
    (c,) = probe(robot, [o], beta=0.0)
    assert c.omega / 2.0 == pytest.approx(37.5 * DEG, abs=1e-12)
    # FGM's blend by hand: d_min = 12 (the post), alpha = 6 r = 30, goal bearing 0:
    # phi = (30 / 12 * 37.5 deg + 1 * 0) / (30 / 12 + 1) = 26.7857... degrees.
    (c,) = probe(robot, [o])
    phi = (30 / 12 * 37.5 * DEG) / (30 / 12 + 1)
    assert c.omega == pytest.approx(2.0 * phi, abs=1e-12)
    # v: the front sector (+-45 deg) sees the post 12 - 5 = 7 from the rim: 30 * 7 / 20 * cos(phi).
    assert c.v == pytest.approx(30.0 * 7.0 / 20.0 * math.cos(phi), rel=1e-12)


def test_the_bubble_removes_a_wider_opening_beside_the_nearest_point():
    robot = laser_robot()
    # Opening B (-30..-5, 26 beams) is wider than A (30..45) but lies in the post's bubble:
    # |a - (-40 deg)| <= asin(7.5 / 12) = 38.7 deg. Without the post, B is the widest gap.
    with_post = wall_with_openings([(30, 45), (-30, -5)], post=(-40, 12.0))
    without = wall_with_openings([(30, 45), (-30, -5)])
    obs = [_cs.Observation(pose=[0.0, 0.0, 0.0], goal=[100.0, 0.0], scan=s.tolist()) for s in (with_post, without)]
    a, b = probe(robot, obs, beta=0.0)
    assert a.omega / 2.0 == pytest.approx(37.5 * DEG, abs=1e-12)
    assert b.omega / 2.0 == pytest.approx(-17.5 * DEG, abs=1e-12)


def test_the_three_readings_are_a_three_beam_scan_by_hand():
    robot = _cs.EpisodeOptions().robot  # no laser: the readings DLF, DF, DRF at +45, 0, -45 degrees
    # Ranges from the centre r + reading * ray_range: front 15 (nearest, in its bubble), right 35,
    # left 105 (a miss). Both sides are one-beam gaps; the goal (bearing -90) picks the right one.
    o = _cs.Observation(pose=[0.0, 0.0, 0.0], goal=[0.0, -100.0], dleft=1.0, dfront=0.1, dright=0.3)
    c = NativeController("follow_gap")
    (cmd,) = _cs.probe_controller(c.native, robot, [0.0, 0.0], [0.0, -100.0], 0.0, [o])
    phi = (30 / 15 * -45 * DEG + -90 * DEG) / (30 / 15 + 1)  # -60 degrees
    assert cmd.omega == pytest.approx(2.0 * phi, abs=1e-12)
    assert cmd.v == pytest.approx(30.0 * 10.0 / 20.0 * math.cos(phi), rel=1e-12)  # front clearance 10


@pytest.mark.parametrize("case", range(16))
def test_random_scans_match_the_numpy_reference(case):
    rng = np.random.default_rng(case)
    beams = int(rng.integers(5, 200))
    fov = float(rng.uniform(60.0, 270.0))
    robot = laser_robot(beams, fov)
    a = -0.5 * fov * DEG + np.arange(beams) * (fov * DEG / (beams - 1))  # docs/sim.md's beam layout
    # Piecewise walls (so that gaps of several beams occur), a little rough; the farthest are misses.
    cuts = np.sort(rng.integers(0, beams, 6))
    levels = rng.uniform(2.0, 32.0, 7)
    ranges = np.clip(levels[np.searchsorted(cuts, np.arange(beams), side="right")] + rng.uniform(-0.5, 0.5, beams),
                     1.0, 30.0)
    pose = [float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)), float(rng.uniform(-3, 3))]
    goal = [float(rng.uniform(-50, 50)), float(rng.uniform(-50, 50))]
    options = {k: float(v * rng.uniform(0.5, 2.0)) for k, v in DEFAULTS.items() if k != "min_fraction"}
    p = {**DEFAULTS, **options}
    o = _cs.Observation(pose=pose, goal=goal, scan=ranges.tolist())
    c = NativeController("follow_gap", **options)
    (cmd,) = _cs.probe_controller(c.native, robot, pose[:2], goal, pose[2], [o])
    omega, v, _ = reference(ranges, ranges < 30.0, a, np.full(beams, R), pose, goal, 45 * DEG, p)
    assert cmd.omega == pytest.approx(omega, abs=1e-12) and cmd.v == pytest.approx(v, abs=1e-12)
    # and the three readings of the same step
    reads = rng.uniform(0.0, 1.0, 3)
    reads[rng.random(3) < 0.3] = 1.0
    o3 = _cs.Observation(pose=pose, goal=goal, dleft=reads[0], dfront=reads[1], dright=reads[2])
    (cmd3,) = _cs.probe_controller(c.native, _cs.EpisodeOptions().robot, pose[:2], goal, pose[2], [o3])
    r3 = R + reads[::-1] * RAY_RANGE  # right, front, left
    omega3, v3, _ = reference(r3, reads[::-1] < 1.0, [-45 * DEG, 0.0, 45 * DEG], [R] * 3, pose, goal, 45 * DEG, p)
    assert cmd3.omega == pytest.approx(omega3, abs=1e-12) and cmd3.v == pytest.approx(v3, abs=1e-12)


def test_a_free_scan_heads_for_the_goal_and_bad_options_are_named():
    robot = laser_robot()
    o = _cs.Observation(pose=[0.0, 0.0, 0.0], goal=[100.0, 100.0], scan=[30.0] * 181)
    (c,) = probe(robot, [o])  # no return: phi = the goal's bearing (45 degrees), full speed * cos
    assert c.omega == pytest.approx(2.0 * 45 * DEG, abs=1e-12)
    assert c.v == pytest.approx(30.0 * math.cos(45 * DEG), rel=1e-12)
    with pytest.raises(ValueError, match=r"controller 'follow_gap': option 'min_fraction' = 2 is outside \[0, 1\]"):
        NativeController("follow_gap", min_fraction=2)
    with pytest.raises(ValueError, match="controller 'follow_gap': unknown option 'gain'"):
        NativeController("follow_gap", gain=1.0)


@pytest.mark.parametrize("sensor", [{}, {"sensor": "laser", "beams": 181}])
def test_episodes_by_name_on_a_paper_map_are_deterministic(sensor):
    a = sim.run_episode("static-simple", "follow_gap", seed=3, trace=True, noise_sigma=0.02, **sensor)
    b = sim.run_episode("static-simple", "follow_gap", seed=3, trace=True, noise_sigma=0.02, **sensor)
    assert a.controller == "follow_gap" and a.steps > 50
    assert np.array_equal(a.trace["x"], b.trace["x"]) and np.array_equal(a.trace["omega"], b.trace["omega"])
    if sensor:
        assert a.outcome == "goal"  # docs/sim.md: with a scan it reaches the built-in maps' goals
    one = sim.run_batch(sim.builtin_maps(), ["follow_gap"], seeds=[0, 1], threads=1, noise_sigma=0.02, **sensor)
    two = sim.run_batch(sim.builtin_maps(), ["follow_gap"], seeds=[0, 1], threads=2, noise_sigma=0.02, **sensor)
    assert np.array_equal(one.cost, two.cost) and np.array_equal(one.path_length, two.path_length)


def test_episodes_by_name_on_a_barn_train_world_are_deterministic():
    barn = pytest.importorskip("iaofc.sim.barn")
    w = barn.world(5)  # a train world (5 % 6 != 0)
    kw = dict(robot="jackal_challenge", max_steps=400)
    a = sim.run_episode(w, barn.controller("follow_gap"), seed=7, trace=True, **kw)
    b = sim.run_episode(w, "follow_gap", seed=7, trace=True, **kw)
    assert a.steps > 20 and episode_options(robot="jackal_challenge").robot.laser.beams > 0  # on the laser
    assert np.array_equal(a.trace["x"], b.trace["x"]) and np.array_equal(a.trace["v"], b.trace["v"])
    one = sim.run_batch([w, barn.world(7)], ["follow_gap"], seeds=[1, 2], threads=1, **kw)
    two = sim.run_batch([w, barn.world(7)], ["follow_gap"], seeds=[1, 2], threads=2, **kw)
    assert np.array_equal(one.cost, two.cost) and np.array_equal(one.steps, two.steps)
