"""The depth camera row (sensor="depth_row", docs/sim.md): pinhole column angles, depth along the
optical axis, the blind zone, the stereo noise growing with z^2, seeded scans, its options, and
episodes and the Gymnasium envs on it. References: hand-computed geometry (a wall perpendicular to
the heading, a cylinder in the blind zone) and Intel's depth RMS formula."""
import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.sim.episode import episode_options

X0, Y0, OFFSET = 1.0, 6.0, 0.1  # the robot's centre (heading +x) and the camera's mount ahead of it


def wall_map(d, obstacles=()):
    """A 12 m high field whose right boundary is a wall perpendicular to the heading, d from the camera."""
    return sim.load_map({"name": "wall", "size": [X0 + OFFSET + d, 12.0], "start": [X0, Y0, 0.0],
                         "goal": [X0 + OFFSET + d - 0.5, Y0], "start_goal_clearance": 0.0,
                         "obstacles": list(obstacles)})


def robot(**opts):
    return episode_options(robot="jackal", sensor="depth_row", sensor_options={"offset": OFFSET, **opts}).robot


def read(m, r, seed=0, step=0, dropout=0.0):
    w = _sim.World(m.native)
    return _sim.sense(w, [X0, Y0, 0.0], r, 0.0, dropout, seed, step)


def pinhole_angles(n, fov_deg):
    """Column k's centre u = k + 1/2 at angle atan((u - n/2) / f), f = (n/2) / tan(fov/2)."""
    f = 0.5 * n / math.tan(math.radians(fov_deg) / 2)
    return np.arctan((np.arange(n) + 0.5 - 0.5 * n) / f)


def test_the_kind_is_registered_with_its_options():
    kinds = sim.SENSOR_KINDS
    assert "depth_row" in kinds and kinds["depth_row"]["description"]
    opts = {o["name"]: o["default"] for o in kinds["depth_row"]["options"]}
    assert opts == {"columns": 848.0, "fov_deg": 87.0, "min_depth": 0.3, "max_depth": 10.0, "offset": 0.0,
                    "baseline": 0.05, "subpixel": 0.08, "image_width": 848.0, "sector_deg": 0.0}
    r = robot(columns=16)
    assert _sim.sensor_options(r)["columns"] == 16.0 and _sim.sensor_options(r)["fov_deg"] == 87.0


@pytest.mark.parametrize("d, n, fov", [(2.0, 64, 87.0), (3.5, 101, 60.0), (1.2, 7, 120.0)])
def test_a_perpendicular_wall_reads_its_depth_in_every_column(d, n, fov):
    r = robot(columns=n, fov_deg=fov, subpixel=0.0)
    s = read(wall_map(d), r)
    a = pinhole_angles(n, fov)
    assert s["kind"] == "depth_row" and s["scan_beams"] == n
    assert s["scan_range"] == pytest.approx(10.0 / math.cos(a[0]), rel=1e-12)  # the outer column's reach
    assert np.array_equal(s["obstacle"], np.full(n, -2.0))  # every column sees the boundary wall
    # Range d / cos(angle) (Box2D's float ray casts: about 1e-6 m), so z = d in every column.
    np.testing.assert_allclose(s["range"], d / np.cos(a), rtol=0, atol=2e-5)
    np.testing.assert_allclose(s["range"] * np.cos(a), d, rtol=0, atol=2e-5)
    # The columns' directions are the pinhole's: evenly spaced in tan (the image plane), not in angle.
    o = np.asarray(s["origin"])
    assert o == pytest.approx([X0 + OFFSET, Y0])
    pts = s["points"]
    assert pts.shape == (n, 2)
    got = np.arctan2(pts[:, 1] - o[1], pts[:, 0] - o[0])
    np.testing.assert_allclose(got, a, rtol=0, atol=1e-9)
    np.testing.assert_allclose(pts[:, 0], X0 + OFFSET + d, rtol=0, atol=2e-5)
    if n > 2:
        np.testing.assert_allclose(np.diff(np.tan(a)), np.diff(np.tan(a))[0], rtol=1e-9)
        assert np.ptp(np.diff(a)) > 1e-4  # so not a laser's even angles
    # The three readings: per sector (+45, 0, -45 degrees, 45 wide, clipped to the field of view)
    # the least (range - rim) / ray_range, the rim being the robot's disc seen from the camera.
    radius, ray_range, side = r.radius, r.ray_range, math.radians(r.ray_angle_deg)
    rim = -OFFSET * np.cos(a) + np.sqrt((OFFSET * np.cos(a)) ** 2 - OFFSET**2 + radius**2)
    for i, centre in enumerate((side, 0.0, -side)):
        cols = np.abs(a - centre) <= side / 2 + 1e-12
        if not cols.any():
            cols = np.arange(n) == np.argmin(np.abs(a - centre))
        want = np.clip((d / np.cos(a[cols]) - rim[cols]) / ray_range, 0, 1).min()
        assert s["rays"][i] == pytest.approx(want, abs=1e-5)
        assert s["ray_obstacles"][i] == (-2 if want < 1 else -1)


def test_beyond_the_maximum_depth_is_no_return():
    r = robot(columns=32, max_depth=3.0, subpixel=0.0)
    s = read(wall_map(4.0), r)
    a = pinhole_angles(32, 87.0)
    assert np.all(s["obstacle"] == -1) and s["points"].shape == (0, 2)
    np.testing.assert_array_equal(s["range"], np.full(32, 3.0 / math.cos(a[0])))
    assert list(s["rays"]) == [1.0, 1.0, 1.0]
    # Inside it: seen.
    assert np.all(read(wall_map(2.9), r)["obstacle"] == -2)


def test_an_obstacle_in_the_blind_zone_is_not_seen_and_hides_what_is_behind():
    # A cylinder of radius 0.05 whose near side is 0.2 ahead of the camera (inside min_depth 0.3),
    # a wall 2 m away behind it.
    post = {"type": "circle", "center": [X0 + OFFSET + 0.25, Y0], "radius": 0.05}
    m = wall_map(2.0, [post])
    n = 64
    a = pinhole_angles(n, 87.0)
    # The columns whose ray meets the cylinder: |sin(angle)| * 0.25 < 0.05.
    behind = np.abs(np.sin(a)) * 0.25 < 0.05 - 1e-3
    clear = np.abs(np.sin(a)) * 0.25 > 0.05 + 1e-3
    assert behind.sum() >= 8 and clear.sum() >= 40
    s = read(m, robot(columns=n, subpixel=0.0))
    assert np.all(s["obstacle"][behind] == -1)  # no return: neither the cylinder nor the wall
    np.testing.assert_array_equal(s["range"][behind], s["scan_range"])
    assert np.all(s["obstacle"][clear] == -2)
    assert s["points"].shape == (int((s["obstacle"] != -1).sum()), 2)
    # With a smaller blind zone the same cylinder is seen, at its depth (0.2 m ahead at the centre).
    s = read(m, robot(columns=n, subpixel=0.0, min_depth=0.1))
    assert np.all(s["obstacle"][behind] == 0)
    z = s["range"][behind] * np.cos(a[behind])
    assert z.min() == pytest.approx(0.2, abs=2e-3) and z.max() < 0.25


def _depth_errors(d, steps):
    r = robot()  # the D435 defaults: 848 columns, subpixel 0.08, baseline 0.05 m
    m = wall_map(d)
    w = _sim.World(m.native)
    a = pinhole_angles(848, 87.0)
    out = []
    for step in range(steps):
        s = _sim.sense(w, [X0, Y0, 0.0], r, 0.0, 0.0, 11, step)
        assert np.all(s["obstacle"] == -2)
        out.append(s["range"] * np.cos(a) - d)
    return np.concatenate(out)


def test_the_depth_noise_grows_with_the_square_of_the_depth():
    # Intel's depth RMS: sigma_z = z^2 subpixel / (f_px baseline), f_px = (848 / 2) / tan(87 / 2 deg).
    f_px = 424.0 / math.tan(math.radians(43.5))
    for d in (2.0, 4.0):
        e = _depth_errors(d, 20)  # 16960 columns
        sigma = d * d * 0.08 / (f_px * 0.05)
        assert np.std(e) == pytest.approx(sigma, rel=0.03)
        assert abs(np.mean(e)) < 4 * sigma / math.sqrt(e.size)
    ratio = np.std(_depth_errors(4.0, 10)) / np.std(_depth_errors(2.0, 10))
    assert ratio == pytest.approx(4.0, rel=0.05)  # (4 / 2)^2


def test_the_same_seed_gives_the_same_scan():
    m = wall_map(3.0, [{"type": "circle", "center": [3.0, 6.5], "radius": 0.2}])
    r = robot(columns=200)
    a, b = read(m, r, seed=5, step=9), read(m, r, seed=5, step=9)
    assert np.array_equal(a["range"], b["range"]) and np.array_equal(a["obstacle"], b["obstacle"])
    assert np.array_equal(a["points"], b["points"]) and list(a["rays"]) == list(b["rays"])
    assert not np.array_equal(a["range"], read(m, r, seed=6, step=9)["range"])
    assert not np.array_equal(a["range"], read(m, r, seed=5, step=10)["range"])
    # The episode's dropout drops columns (no return), by the same draws.
    c = read(m, r, seed=5, step=9, dropout=0.5)
    lost = (c["obstacle"] == -1) & (a["obstacle"] != -1)
    assert 60 < lost.sum() < 140
    assert np.array_equal(c["range"][~lost], a["range"][~lost])


@pytest.mark.parametrize("opts, error, match", [
    ({"fov_deg": 0}, ValueError, r"^sensor 'depth_row': option 'fov_deg' = 0 is outside \[1, 179\]"),
    ({"columns": -3}, ValueError, r"^sensor 'depth_row': option 'columns' = -3 is outside"),
    ({"columns": 2.5}, ValueError, r"^sensor 'depth_row': option 'columns' must be an integer"),
    ({"colour": 1}, ValueError, r"^sensor 'depth_row': unknown option 'colour'; valid options: columns"),
    ({"min_depth": 12.0}, ValueError, r"^sensor 'depth_row': option 'min_depth' = 12 must be below 'max_depth' = 10"),
    ({"offset": 0.3}, ValueError, r"^sensor 'depth_row': option 'offset' = 0.3 must be inside the robot"),
    ({"columns": "many"}, ValueError, r"^sensor 'depth_row': option 'columns' must be a number"),
    ({"columns": [1]}, TypeError, r"^sensor_options\['columns'\]: expected a number or a string"),
])
def test_a_bad_option_is_refused_by_name(opts, error, match):
    with pytest.raises(error, match=match):
        episode_options(robot="jackal", sensor="depth_row", sensor_options=opts)


def test_laser_options_need_the_laser():
    with pytest.raises(ValueError, match="^beams: a laser option needs sensor='laser'"):
        episode_options(robot="jackal", sensor="depth_row", beams=10)


def _clutter():
    rng = np.random.default_rng(2)
    obs = [{"type": "circle", "center": [float(x + rng.uniform(-0.2, 0.2)), float(y)], "radius": 0.1}
           for y in (6.0, 8.0, 10.0) for x in (1.5, 3.5, 5.5, 7.0)]
    return {"name": "depth-clutter", "size": [8.0, 16.0], "start": [4.0, 3.0, 90.0], "goal": [4.0, 13.0],
            "start_goal_clearance": 0.5, "obstacles": obs}


@pytest.mark.parametrize("controller", ["dwa", "apf", "table1"])
def test_an_episode_runs_on_the_depth_row(controller):
    kw = dict(robot="jackal", sensor="depth_row", sensor_options={"columns": 120, "offset": 0.12}, max_steps=1500)
    ep = sim.run_episode(_clutter(), controller, seed=3, trace=True, trace_scan=True, **kw)
    assert ep.outcome == "goal" and ep.steps > 10  # around the cylinders it sees in the row
    scan = ep.trace["scan"]
    assert scan.shape == (ep.steps, 120)
    assert ((scan < scan.max()).sum(axis=1) > 0).any()  # some step had returns
    again = sim.run_episode(_clutter(), controller, seed=3, **kw)
    assert (again.outcome, again.steps, again.path_length) == (ep.outcome, ep.steps, ep.path_length)


def test_the_gymnasium_envs_carry_the_row():
    gym_envs = pytest.importorskip("iaofc.gym")
    assert "depth_row" in gym_envs.SENSORS
    env = gym_envs.NavigationEnv(_clutter(), sensor="depth_row", include_scan=True, robot="jackal",
                                 sensor_options={"columns": 40})
    assert env.observation_space.shape == (6 + 40,)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    for _ in range(20):
        obs, *_ = env.step(np.array([0.5, 0.0], np.float32))
        assert env.observation_space.contains(obs)
    assert (obs[6:] < 1).any() and (obs[6:] == 1).any()  # returns and no returns, over scan_range
    venv = gym_envs.NavigationVectorEnv(3, _clutter(), sensor="depth_row", include_scan=True, robot="jackal",
                                        sensor_options={"columns": 24, "max_depth": 5.0})
    obs, _ = venv.reset(seed=2)
    assert obs.shape == (3, 6 + 24) and venv.single_observation_space.contains(obs[0])
