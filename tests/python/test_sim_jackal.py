"""The Jackal's body, drive, laser and clock (issue 19 items 2-4) and the robot presets read from C++.

References: the spec's numbers (shared/spec/barn.md, "The challenge's conditions"), hand-built maps,
a plain numpy overlap test of the body boxes on densely sampled poses, and the closed-form response
of a first-order lag.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.sim.episode import ROBOT_PRESETS, episode_options
from iaofc.sim.maps import load_map

# ---------------------------------------------------------------- presets


def test_presets_come_from_cpp_and_jackal_keeps_its_values():
    assert list(ROBOT_PRESETS) == [name for name, _, _ in _sim.robot_presets()]
    assert ROBOT_PRESETS["paper"] == {}
    # The values the BARN protocol has run with (the Python dict before the presets moved to C++).
    old = {"radius": 0.267, "v_max": 2.0, "omega_max": 2.0, "dt": 0.05, "v_accel": 10.0, "omega_accel": 20.0,
           "ray_range": 2.5, "ray_angle_deg": 45.0, "sensor": "laser", "beams": 1081, "fov_deg": 270.0,
           "laser_range": 30.0, "laser_offset": 0.12, "noise_sigma": 0.008, "goal_tolerance": 1.0,
           "max_steps": 2000, "lookahead": 1.5, "path_margin": 0.05, "path_resolution": 0.05}
    a, b = episode_options(0, robot="jackal", guidance="path"), episode_options(0, guidance="path", **old)
    for k in ("radius", "v_max", "omega_max", "dt", "v_accel", "omega_accel", "ray_range", "ray_angle_deg",
              "footprint", "reverse", "tau_v", "latency", "slip"):
        assert getattr(a.robot, k) == getattr(b.robot, k), k
    for k in ("beams", "fov_deg", "range", "offset", "sector_deg"):
        assert getattr(a.robot.laser, k) == getattr(b.robot.laser, k), k
    for k in ("goal_tolerance", "max_steps", "lookahead", "path_margin", "path_resolution", "clock_distance"):
        assert getattr(a, k) == getattr(b, k), k
    assert a.noise.sigma == b.noise.sigma


def test_jackal_challenge_is_the_spec():
    o = episode_options(0, robot="jackal_challenge")
    r = o.robot
    assert (r.v_max, r.v_accel, r.omega_max, r.omega_accel, r.reverse) == (2.0, 20.0, 4.0, 25.0, True)
    assert (r.laser.beams, r.laser.fov_deg, r.laser.range, r.laser.offset) == (720, 270.0, 30.0, 0.055)
    assert o.noise.sigma * r.ray_range == pytest.approx(0.001)
    assert (r.dt, o.clock_distance, r.footprint) == (0.05, 0.1, "jackal")
    boxes = np.array(r.footprint_boxes)
    lo_x, hi_x = (boxes[:, 0] - boxes[:, 2]).min(), (boxes[:, 0] + boxes[:, 2]).max()
    lo_y, hi_y = (boxes[:, 1] - boxes[:, 3]).min(), (boxes[:, 1] + boxes[:, 3]).max()
    assert (lo_x, hi_x) == pytest.approx((-0.229, 0.229)) and (lo_y, hi_y) == pytest.approx((-0.2078, 0.2078))
    assert boxes[0].tolist() == [0.0, 0.0, 0.21, 0.155]  # chassis 0.420 x 0.310
    assert r.circumradius == pytest.approx(math.hypot(0.229, 0.2078)) and round(r.circumradius, 3) == 0.309


def test_bad_drive_and_body_options_are_named():
    for k, v, err in [("tau_v", -1.0, ValueError), ("slip", 0.0, ValueError), ("latency", 17, ValueError),
                      ("latency", 1.5, TypeError), ("clock_distance", float("nan"), ValueError),
                      ("footprint", "square", ValueError), ("reverse", 1, TypeError),
                      ("icr_offset", float("nan"), ValueError), ("drift_sigma", -0.1, ValueError)]:
        with pytest.raises(err, match=k):
            episode_options(0, **{k: v})


# ---------------------------------------------------------------- body


def _robot(footprint: str, radius: float = 0.267, dt: float = 1.0):
    r = _sim.RobotConfig()
    r.radius, r.dt, r.footprint = radius, dt, footprint
    return r


def _walls_map(obstacles, size=(4.0, 4.0)):
    return load_map({"name": "hand", "size": list(size), "start": [0.5, 2.0], "goal": [3.7, 2.0],
                     "start_goal_clearance": 0.0, "obstacles": obstacles})


def _gap_map(gap: float):
    # A wall 0.1 m thick at x in [2.0, 2.1] with a gap of `gap` centred on y = 2.
    lo, hi = 2.0 - gap / 2, 2.0 + gap / 2
    return _walls_map([{"type": "rect", "center": [2.05, lo / 2], "size": [0.1, lo]},
                       {"type": "rect", "center": [2.05, (hi + 4.0) / 2], "size": [0.1, 4.0 - hi]}])


def test_jackal_passes_a_045_gap_the_disc_cannot():
    # The spec's body is 2 x 0.2078 = 0.416 m wide: it fits 0.45 m; the 0.267 m disc (0.534 m) does not.
    w = _sim.World(_gap_map(0.45).native)
    hit_j, end = w.sweep_collides((1.0, 2.0, 0.0), 2.0, 0.0, _robot("jackal"))
    assert hit_j < 0 and end[0] == pytest.approx(3.0)
    hit_d, _ = w.sweep_collides((1.0, 2.0, 0.0), 2.0, 0.0, _robot("disc"))
    assert 0 < hit_d < 1
    # And the body does not fit a gap narrower than its width, off-centre it touches.
    assert _sim.World(_gap_map(0.40).native).sweep_collides((1.0, 2.0, 0.0), 2.0, 0.0, _robot("jackal"))[0] > 0
    assert w.sweep_collides((1.0, 2.03, 0.0), 2.0, 0.0, _robot("jackal"))[0] > 0


def test_jackal_collides_turning_in_place_028_from_a_wall():
    # A wall whose face is 0.28 m from the centre: the disc (0.267) clears it at any heading; the
    # Jackal clears it at heading 0 (half-width 0.208) but its corners reach 0.309 m when it turns.
    w = _sim.World(_walls_map([{"type": "rect", "center": [2.0, 2.28 + 0.05], "size": [3.0, 0.1]}]).native)
    q = (2.0, 2.0, 0.0)
    assert not w.body_collides(q, _robot("jackal")) and not w.body_collides(q, _robot("disc"))
    assert w.sweep_collides(q, 0.0, 2.0, _robot("disc"))[0] < 0
    hit, end = w.sweep_collides(q, 0.0, 2.0, _robot("jackal"))
    assert 0 < hit < 1 and 0.3 < end[2] < 1.6  # before the corner would point straight at the wall


def _const_episode(m, action, **opts):
    pol = sim.PolicyController(lambda obs: np.tile(np.float32(action), (obs.shape[0], 1)), name="const")
    return sim.run_episode(m, pol, max_steps=100, radius=0.267, v_max=1.0, omega_max=2.0, dt=0.05,
                           goal_tolerance=0.3, **opts)


def test_episodes_through_the_gap_and_turning_by_the_wall():
    gap = _gap_map(0.45)  # start (0.5, 2) heading to the goal (3.7, 2): straight through the gap
    assert _const_episode(gap, (1.0, 0.0), footprint="jackal").outcome == "goal"
    assert _const_episode(gap, (1.0, 0.0)).outcome == "collision"
    wall = load_map({"name": "wall", "size": [4.0, 4.0], "start": [2.0, 2.0, 0.0], "goal": [3.5, 0.5],
                     "start_goal_clearance": 0.0,
                     "obstacles": [{"type": "rect", "center": [2.0, 2.33], "size": [3.0, 0.1]}]})
    spin = (-1.0, 1.0)  # v = 0, omega = omega_max
    assert _const_episode(wall, spin, footprint="jackal").outcome == "collision"
    assert _const_episode(wall, spin).outcome == "timeout"


# A plain numpy reference: is any body box at pose (x, y, th) overlapping a circle or a convex polygon?
def _boxes_at(boxes, x, y, th):
    c, s = math.cos(th), math.sin(th)
    out = []
    for bx, by, hx, hy in boxes:
        cx, cy = x + c * bx - s * by, y + s * bx + c * by
        ux, uy = np.array([c, s]), np.array([-s, c])
        out.append((np.array([cx, cy]), ux, uy, hx, hy))
    return out


def _box_circle(b, centre, r):
    ctr, ux, uy, hx, hy = b
    d = np.asarray(centre) - ctr
    u, v = np.clip(d @ ux, -hx, hx), np.clip(d @ uy, -hy, hy)
    e = d - u * ux - v * uy
    return e @ e < r * r


def _box_poly(b, pts):
    ctr, ux, uy, hx, hy = b
    corners = np.array([ctr + sx * hx * ux + sy * hy * uy for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    pts = np.asarray(pts, float)
    axes = [ux, uy]
    for k in range(len(pts)):
        e = pts[(k + 1) % len(pts)] - pts[k]
        axes.append(np.array([e[1], -e[0]]))
    for a in axes:
        pa, pb = corners @ a, pts @ a
        if pa.max() <= pb.min() or pb.max() <= pa.min():
            return False
    return True


def _ref_overlaps(boxes, pose, circles, polys, size):
    for b in _boxes_at(boxes, *pose):
        ctr, ux, uy, hx, hy = b
        for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p = ctr + sx * hx * ux + sy * hy * uy
            if p[0] < 0 or p[1] < 0 or p[0] > size[0] or p[1] > size[1]:
                return True
        if any(_box_circle(b, c, r) for c, r in circles) or any(_box_poly(b, p) for p in polys):
            return True
    return False


def _arc(q, v, w, t):
    x, y, th = q
    if abs(w * t) < 1e-9:
        m = th + 0.5 * w * t
        return (x + v * t * math.cos(m), y + v * t * math.sin(m), th + w * t)
    r = v / w
    return (x + r * (math.sin(th + w * t) - math.sin(th)), y - r * (math.cos(th + w * t) - math.cos(th)), th + w * t)


def test_box_sweeps_against_densely_sampled_poses():
    rng = np.random.default_rng(11)
    size = (6.0, 6.0)
    frac = 0.05  # sub-steps of 0.05 * radius = 1.3 cm: shorter than the wheels' half-width (2 cm)
    step = frac * 0.267  # the sweep's sub-step length (substep_fraction * radius)
    boxes = _robot("jackal").footprint_boxes
    eroded = [(x, y, hx - step, hy - step) for x, y, hx, hy in boxes]
    assert min(min(b[2], b[3]) for b in eroded) > 0  # every box, the wheels too
    checked_hits = checked_free = 0
    for _ in range(8):
        circles = [(rng.uniform(0.5, 5.5, 2), rng.uniform(0.05, 0.3)) for _ in range(10)]
        polys = []
        for _ in range(4):  # convex quadrilaterals (rotated rectangles)
            c, (hw, hh), a = rng.uniform(0.8, 5.2, 2), rng.uniform(0.05, 0.4, 2), rng.uniform(0, math.pi)
            u, v = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
            polys.append([c - hw * u - hh * v, c + hw * u - hh * v, c + hw * u + hh * v, c - hw * u + hh * v])
        obstacles = [{"type": "circle", "center": list(c), "radius": r} for c, r in circles]
        obstacles += [{"type": "polygon", "points": [list(p) for p in pts]} for pts in polys]
        m = load_map({"name": "t", "size": list(size), "start": [0.3, 0.3], "goal": [5.7, 5.7],
                      "start_goal_clearance": 0.0, "obstacles": obstacles})
        w = _sim.World(m.native)
        robot = _robot("jackal", dt=0.5)
        for _ in range(25):
            q = (rng.uniform(0.6, 5.4), rng.uniform(0.6, 5.4), rng.uniform(-math.pi, math.pi))
            if _ref_overlaps(boxes, q, circles, polys, size):
                assert w.body_collides(q, robot)
                continue
            assert not w.body_collides(q, robot)
            v, om = rng.uniform(-2, 2), rng.uniform(-4, 4)
            hit, end = w.sweep_collides(q, v, om, robot, frac)
            dense = [_arc(q, v, om, t) for t in np.linspace(0, robot.dt, 200)]
            if hit >= 0:  # the reference agrees at the sub-step the sweep stopped at
                assert _ref_overlaps(boxes, end, circles, polys, size)
                checked_hits += 1
            else:  # no pose on the arc overlaps by more than a sub-step (the eroded body is free)
                assert not any(_ref_overlaps(eroded, p, circles, polys, size) for p in dense)
                checked_free += 1
    assert checked_hits > 15 and checked_free > 15


def test_disc_footprint_is_the_default_and_unchanged():
    r = _sim.RobotConfig()
    assert r.footprint == "disc" and r.footprint_boxes == [] and r.circumradius == r.radius
    w = _sim.World(_gap_map(0.45).native)
    r2 = _robot("disc", radius=0.2)
    assert w.body_collides((2.05, 2.0, 0.3), _robot("disc")) == w.disc_collides((2.05, 2.0), 0.267)
    assert w.sweep_collides((1.0, 2.0, 0.0), 2.0, 0.0, r2)[0] < 0


# ---------------------------------------------------------------- drive (constant commands)

_OPEN = {"name": "open", "size": [60.0, 60.0], "start": [10.0, 30.0, 0.0], "goal": [55.0, 30.0],
         "start_goal_clearance": 0.0}


def _trace(action, steps=20, **opts):
    pol = sim.PolicyController(lambda obs: np.tile(np.asarray(action, np.float32), (obs.shape[0], 1)), name="const")
    e = sim.run_episode(load_map(_OPEN), pol, trace=True, max_steps=steps, radius=0.3, v_max=2.0, omega_max=4.0,
                        dt=0.05, goal_tolerance=0.5, clearance=False, **opts)
    return e


def test_first_order_lag_matches_the_closed_form():
    tau, dt, u = 0.1, 0.05, 2.0
    e = _trace((1.0, 0.0), tau_v=tau, tau_omega=0.2)
    t = np.arange(len(e.trace["x"])) * dt
    want = u * (t - tau * (1 - np.exp(-t / tau)))  # integral of u (1 - exp(-t / tau))
    np.testing.assert_allclose(e.trace["x"] - 10.0, want, rtol=1e-12, atol=1e-12)
    assert e.path_length == pytest.approx(want[-1], rel=1e-12)


def test_latency_delays_and_slip_divides_the_turn():
    dt = 0.05
    e = _trace((-1.0, 0.5), latency=2, slip=1.5)  # v = 0, omega = 2 commanded
    th = e.trace["theta"]
    assert th[1] == th[2] == 0.0  # nothing executed for two periods
    np.testing.assert_allclose(np.diff(th)[2:], 2.0 / 1.5 * dt, rtol=1e-12)


def test_reverse_drives_backwards_only_when_allowed():
    fwd = _trace((-1.0, 0.0))  # a0 = -1 is v = 0 without reverse
    assert fwd.trace["x"][-1] == 10.0
    back = _trace((-1.0, 0.0), reverse=True)  # a0 * v_max
    assert back.trace["x"][-1] == pytest.approx(10.0 - 2.0 * 20 * 0.05)
    assert back.path_length == pytest.approx(2.0)


def test_paper_drive_is_exact():
    e = _trace((1.0, 0.25))
    np.testing.assert_allclose(np.diff(e.trace["theta"]), 1.0 * 0.05, rtol=1e-12)


# ---------------------------------------------------------------- skid drift (icr_offset, drift_sigma)

def test_icr_offset_turns_in_place_about_a_point_ahead():
    # v = 0, omega = 2 about the point d ahead of the start (10, 30) at heading 0: the centre
    # stays on the circle of radius d about (10 + d, 30), at (10 + d - d cos th, 30 - d sin th).
    d = 0.131
    e = _trace((-1.0, 0.5), icr_offset=d)
    x, y, th = (np.asarray(e.trace[k]) for k in ("x", "y", "theta"))
    np.testing.assert_allclose(np.diff(th), 2.0 * 0.05, rtol=1e-12)
    np.testing.assert_allclose(np.hypot(x - 10.0 - d, y - 30.0), d, rtol=0, atol=1e-12)
    np.testing.assert_allclose(x, 10.0 + d - d * np.cos(th), rtol=0, atol=1e-12)
    np.testing.assert_allclose(y, 30.0 - d * np.sin(th), rtol=0, atol=1e-12)
    # the distance the centre travelled: the arc d |th|
    assert e.path_length == pytest.approx(d * th[-1], rel=1e-12)


def test_icr_offset_on_an_arc_matches_a_fine_numerical_integration():
    # Body velocity (v, -d omega, omega), integrated by RK4 in 2000 sub-steps per period.
    d, v, w, dt, steps = -0.05, 1.0, -2.0, 0.05, 20  # a0 = 0 -> v = 1, a1 = -0.5 -> omega = -2
    e = _trace((0.0, -0.5), steps=steps, icr_offset=d)
    st = np.array([10.0, 30.0, 0.0])

    def f(s):
        c, sn = math.cos(s[2]), math.sin(s[2])
        vy = -d * w
        return np.array([v * c - vy * sn, v * sn + vy * c, w])
    h = dt / 2000
    want = [st.copy()]
    for _ in range(steps):
        for _ in range(2000):
            k1 = f(st)
            k2 = f(st + h / 2 * k1)
            k3 = f(st + h / 2 * k2)
            k4 = f(st + h * k3)
            st = st + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        want.append(st.copy())
    got = np.stack([e.trace["x"], e.trace["y"], e.trace["theta"]], axis=1)
    np.testing.assert_allclose(got, np.array(want), rtol=0, atol=1e-9)


def test_no_drift_is_bit_identical_and_drift_is_deterministic():
    base = _trace((0.3, 0.4), steps=40, tau_v=0.1, latency=1)
    zero = _trace((0.3, 0.4), steps=40, tau_v=0.1, latency=1, icr_offset=0.0, drift_sigma=0.0)
    for k in ("x", "y", "theta"):
        assert np.array_equal(base.trace[k], zero.trace[k])
    # drift_sigma scales with |omega|: driving straight it adds nothing, bit for bit
    straight = _trace((0.3, 0.0), steps=40)
    assert np.array_equal(straight.trace["y"], _trace((0.3, 0.0), steps=40, drift_sigma=0.5).trace["y"])
    a = _trace((-1.0, 0.5), steps=40, seed=3, drift_sigma=0.05)
    b = _trace((-1.0, 0.5), steps=40, seed=3, drift_sigma=0.05)
    c = _trace((-1.0, 0.5), steps=40, seed=4, drift_sigma=0.05)
    assert np.array_equal(a.trace["x"], b.trace["x"]) and np.array_equal(a.trace["y"], b.trace["y"])
    assert not np.array_equal(a.trace["x"], c.trace["x"])
    np.testing.assert_allclose(np.diff(a.trace["theta"]), 2.0 * 0.05, rtol=1e-12)  # the turn is not noised


def test_drift_sigma_is_a_random_walk_of_the_stated_size():
    # Turning in place at 2 rad/s, the centre takes N steps of sd (drift_sigma * 2) * dt per axis
    # (each period an arc whose chord is within (omega dt)^2 / 24 = 4e-4 of it): E|x_N - x_0|^2
    # = 2 N (drift_sigma * 2 * dt)^2.
    ds, n, runs = 0.05, 40, 300
    pol = sim.PolicyController(lambda obs: np.tile(np.float32([-1.0, 0.5]), (obs.shape[0], 1)), name="const")
    b = sim.run_batch(load_map(_OPEN), [pol], np.arange(runs), threads=2, max_steps=n, radius=0.3, v_max=2.0,
                      omega_max=4.0, dt=0.05, goal_tolerance=0.5, clearance=False, drift_sigma=ds)
    fp = np.array([e.final_pose for e in b.episodes[0][0]])
    msd = np.mean((fp[:, 0] - 10.0) ** 2 + (fp[:, 1] - 30.0) ** 2)
    want = 2 * n * (ds * 2.0 * 0.05) ** 2
    assert want * 0.8 < msd < want * 1.2  # 300 runs: the estimate's sd is want * sqrt(1 / 300) = 6 %
    one = sim.run_batch(load_map(_OPEN), [pol], np.arange(runs), threads=1, max_steps=n, radius=0.3, v_max=2.0,
                        omega_max=4.0, dt=0.05, goal_tolerance=0.5, clearance=False, drift_sigma=ds)
    assert np.array_equal(np.array([e.final_pose for e in one.episodes[0][0]]), fp)  # any thread count


def test_icr_offset_sweeps_the_body_where_it_goes():
    # A wall 0.35 m ahead of a 0.3 m disc: turning about its centre it never touches it; about a
    # point 0.131 m ahead its centre swings 0.262 m forward (at th = pi) into the wall.
    m = load_map({"name": "wall", "size": [4.0, 4.0], "start": [2.0, 2.0, 0.0], "goal": [0.5, 0.5],
                  "start_goal_clearance": 0.0,
                  "obstacles": [{"type": "rect", "center": [2.0 + 0.35 + 0.05, 2.0], "size": [0.1, 3.0]}]})
    pol = sim.PolicyController(lambda obs: np.tile(np.float32([-1.0, 1.0]), (obs.shape[0], 1)), name="spin")
    kw = dict(max_steps=100, radius=0.3, v_max=1.0, omega_max=2.0, dt=0.05, goal_tolerance=0.3)
    assert sim.run_episode(m, pol, **kw).outcome == "timeout"
    e = sim.run_episode(m, pol, trace=True, icr_offset=0.131, **kw)
    assert e.outcome == "collision"
    # the centre's x reaches 2.05 (the rim at the wall's face) at th = acos(1 - 0.05 / 0.131): in the
    # period that ends the run (one sub-step per period here: the centre moves 0.013 m in one)
    th_hit = math.acos(1 - 0.05 / 0.131)
    assert e.trace["theta"][-2] < th_hit <= e.trace["theta"][-1] + 1e-12
    assert e.trace["x"][-2] < 2.05 <= e.trace["x"][-1]


# ---------------------------------------------------------------- clock


def test_clock_starts_after_the_robot_has_moved():
    # Waits 10 periods (latency), then drives at 2 m/s: 0.1 m takes one period more.
    still = _trace((1.0, 0.0), steps=60, latency=10)
    clocked = _trace((1.0, 0.0), steps=60, latency=10, clock_distance=0.1)
    assert still.outcome == clocked.outcome == "timeout"
    assert still.time == pytest.approx(60 * 0.05)
    # The clock starts after the first step that ends 0.1 m from the start (10 still, then 0.1 m a
    # period at 2 m/s, rounding deciding between the 11th and 12th); the limit of 60 periods
    # counts from there.
    k0 = int(np.argmax(clocked.trace["x"] - 10.0 >= 0.1))
    assert k0 in (11, 12)
    assert clocked.steps == k0 + 60 and clocked.time == pytest.approx(60 * 0.05)
    assert clocked.path_length == pytest.approx(2.0 * (clocked.steps - 10) * 0.05)


def test_laser_preset_episode_runs_with_every_controller():
    m = _gap_map(0.6)
    for c in (sim.DWA(), sim.APF(), sim.FuzzyController(__import__("iaofc.fuzzy", fromlist=["x"]).paper_controller(1))):
        e = sim.run_episode(m, c, robot="jackal_challenge", max_steps=200)
        assert e.outcome in ("goal", "collision", "timeout") and e.steps >= 1


# ---------------------------------------------------------------- sensor rate


def _laser_trace(sensor_hz, steps=12):
    m = _gap_map(0.6)
    pol = sim.PolicyController(lambda obs: np.tile(np.float32([0.2, 0.6]), (obs.shape[0], 1)), name="const")
    e = sim.run_episode(m, pol, trace=True, max_steps=steps, sensor="laser", beams=90, laser_range=5.0,
                        laser_offset=0.055, radius=0.267, v_max=1.0, omega_max=2.0, dt=0.05, ray_range=2.5,
                        goal_tolerance=0.5, trace_scan=True, sensor_hz=sensor_hz)
    return m, e


def test_a_50hz_scan_at_20hz_control_is_taken_on_the_arc_where_the_robot_was():
    m, e = _laser_trace(50.0)
    w = _sim.World(m.native)
    r = episode_options(0, sensor="laser", beams=90, laser_range=5.0, laser_offset=0.055, radius=0.267,
                        ray_range=2.5).robot
    tr, dt = e.trace, 0.05
    scans = np.asarray(tr["scan"]).reshape(e.steps, 90)
    for k in range(1, e.steps):
        ts = math.floor(k * dt * 50 + 1e-9) / 50  # the latest tick at or before k dt
        q0 = (tr["x"][k - 1], tr["y"][k - 1], tr["theta"][k - 1])
        q = _arc(q0, tr["v"][k - 1], tr["omega"][k - 1], ts - (k - 1) * dt)
        want = np.asarray(w.scan(q, r)[0])
        np.testing.assert_allclose(scans[k], want, rtol=0, atol=1e-9)
    # Some of those scans were taken before the control step (0.04 s for the step at 0.05 s).
    assert not np.allclose(scans[1], np.asarray(w.scan((tr["x"][1], tr["y"][1], tr["theta"][1]), r)[0]))


def test_a_slower_sensor_repeats_its_reading():
    _, e = _laser_trace(10.0)  # a scan every other control step
    scans = np.asarray(e.trace["scan"]).reshape(e.steps, 90)
    for k in range(0, e.steps - 1, 2):
        assert np.array_equal(scans[k], scans[k + 1])
    assert not np.array_equal(scans[0], scans[2])


def test_jackal_challenge_skid_is_the_challenge_plus_the_calibrated_drift():
    # docs/barn.md, "Calibration on train worlds": icr_offset 0.05 m, nothing else changed.
    a, b = dict(ROBOT_PRESETS["jackal_challenge"]), dict(ROBOT_PRESETS["jackal_challenge_skid"])
    assert b.pop("icr_offset") == 0.05 and "icr_offset" not in a and a == b
    o = episode_options(0, robot="jackal_challenge_skid")
    assert o.robot.icr_offset == 0.05 and o.robot.drift_sigma == 0.0
