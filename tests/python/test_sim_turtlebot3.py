"""The TurtleBot3 Burger preset (robot="turtlebot3_burger", robot_presets.cpp).

References: turtlebot3_description's URDF and Gazebo model and turtlebot3_navigation's
parameters (the numbers of docs/sim.md, "The TurtleBot3 Burger"), the body's corners computed
here by hand, hand-built maps for the laser's mount and the episode's limits.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.gym import ROBOTS
from iaofc.sim.episode import ROBOT_DESCRIPTIONS, ROBOT_PRESETS, episode_options
from iaofc.sim.maps import load_map

NAME = "turtlebot3_burger"


def test_the_preset_is_read_everywhere_from_its_one_definition():
    assert NAME in ROBOT_PRESETS and NAME in ROBOTS and "TurtleBot3 Burger" in ROBOT_DESCRIPTIONS[NAME]
    assert ROBOT_PRESETS[NAME]["sensor"] == "laser"


def test_the_disc_circumscribes_the_urdf_body_about_the_axle():
    # base_link's collision box 0.140 x 0.140 m centred 0.032 m behind base_footprint; wheels of
    # radius 0.033 m, 0.018 m wide, at y = +-0.08 m on the axle.
    corners = [(-0.032 + sx * 0.070, sy * 0.070) for sx in (-1, 1) for sy in (-1, 1)]
    corners += [(sx * 0.033, sy * (0.08 + 0.009)) for sx in (-1, 1) for sy in (-1, 1)]
    farthest = max(math.hypot(x, y) for x, y in corners)
    r = episode_options(0, robot=NAME).robot
    assert farthest <= r.radius < farthest + 0.001 and r.footprint == "disc"


def test_drive_laser_and_costmap_values():
    o = episode_options(0, robot=NAME, guidance="costmap")
    r = o.robot
    assert (r.v_max, r.omega_max, r.v_accel, r.omega_accel, r.dt, r.reverse) == (0.22, 2.84, 2.5, 3.2, 0.1, False)
    assert (r.laser.beams, r.laser.fov_deg, r.laser.range, r.laser.offset, r.sensor_hz) == (360, 360.0, 3.5, -0.032, 5.0)
    assert o.noise.sigma * r.ray_range == pytest.approx(0.01)
    assert (o.goal_tolerance, o.max_steps, o.lookahead) == (0.25, 1200, 0.6)
    assert (o.obstacle_range, o.raytrace_range, o.inflation_radius, o.cost_scaling_factor) == (3.0, 3.5, 0.2, 20.0)
    # Options still override the preset, and the known map's planner leaves the costmap's out.
    assert episode_options(0, robot=NAME, guidance="costmap", inflation_radius=0.3).inflation_radius == 0.3
    assert math.isnan(episode_options(0, robot=NAME, guidance="path").inflation_radius)


def _room(obstacles):
    return load_map({"name": "room", "size": [3.0, 3.0], "start": [1.5, 1.5], "goal": [2.6, 1.5],
                     "start_goal_clearance": 0.0, "obstacles": obstacles})


def test_the_lds_sees_all_round_from_behind_the_axle():
    # Walls 1 m ahead and 1 m behind the axle: the beam straight back reads 1 - 0.032 m, the beam
    # straight ahead 1 + 0.032 m (the LDS sits 0.032 m behind the axle).
    m = _room([{"type": "rect", "center": [2.55, 1.5], "size": [0.1, 3.0]},
               {"type": "rect", "center": [0.45, 1.5], "size": [0.1, 3.0]}])
    r = episode_options(0, robot=NAME, noise_sigma=0.0).robot
    ranges = np.asarray(_sim.World(m.native).scan((1.5, 1.5, 0.0), r)[0])
    assert ranges.shape == (360,)
    angles = -math.pi + 2 * math.pi / 360 * np.arange(360)  # 360 degrees: n beams, none repeated
    back, ahead = int(np.argmin(np.abs(angles + math.pi))), int(np.argmin(np.abs(angles)))
    assert ranges[back] == pytest.approx(1.0 - 0.032, abs=1e-9)
    assert ranges[ahead] == pytest.approx(1.0 + 0.032, abs=1e-9)


@pytest.mark.parametrize("guidance", ["goal", "costmap"])
def test_an_episode_keeps_the_burgers_limits(guidance):
    m = _room([{"type": "circle", "center": [2.0, 1.6], "radius": 0.1}])
    e = sim.run_episode(m, "table1", robot=NAME, guidance=guidance, trace=True, max_steps=300)
    assert e.outcome in ("goal", "collision", "timeout") and e.steps >= 10
    v, w = np.asarray(e.trace["v"]), np.asarray(e.trace["omega"])
    assert v.max() <= 0.22 + 1e-12 and v.min() >= 0.0 and np.abs(w).max() <= 2.84 + 1e-12
    assert np.abs(np.diff(v)).max() <= 2.5 * 0.1 + 1e-12 and np.abs(np.diff(w)).max() <= 3.2 * 0.1 + 1e-12
    again = sim.run_episode(m, "table1", robot=NAME, guidance=guidance, trace=True, max_steps=300)
    assert np.array_equal(again.trace["x"], e.trace["x"])
