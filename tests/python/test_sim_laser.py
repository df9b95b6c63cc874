"""The scan sensor, sectors, acceleration limits, the Jackal preset and path guidance
(docs/sim.md). References: a brute-force double-precision cast in numpy, Box2D's ray casts."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import iaofc.fuzzy as fuzzy
import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.sim.episode import episode_options


def clutter_map(seed=0, spacing=1.4, jitter=0.2, radius=0.1, name="easy-clutter"):
    """Cylinder clutter in a BARN-sized field (8 x 16 m): a jittered grid over y in [6, 12],
    start below, goal above. Gaps are at least spacing - 2 jitter - 2 radius wide."""
    rng = np.random.default_rng(seed)
    xs = np.arange(0.9, 7.2, spacing)
    ys = np.arange(6.0, 12.0, spacing)
    obs = [np.array([x, y]) + rng.uniform(-jitter, jitter, 2) for y in ys for x in xs]
    return {"name": name, "size": [8.0, 16.0], "start": [4.0, 4.0, 90.0], "goal": [4.0, 14.0],
            "start_goal_clearance": 0.3,
            "obstacles": [{"type": "circle", "center": [float(c[0]), float(c[1])], "radius": radius} for c in obs]}


def mixed_map():
    """Circles, a rotated rectangle, a concave polygon and two moving obstacles."""
    d = clutter_map(1, spacing=1.0, jitter=0.2, radius=0.15, name="mixed")
    d["obstacles"] += [{"type": "rect", "center": [6.0, 3.0], "size": [0.8, 0.3], "angle": 30.0},
                       {"type": "polygon", "points": [[1.0, 2.0], [2.5, 2.0], [2.5, 3.0], [1.8, 2.4], [1.0, 3.0]]}]
    d["dynamic"] = [{"shape": {"type": "circle", "center": [2.0, 13.0], "radius": 0.3}, "velocity": [0.5, 0.0]},
                    {"shape": {"type": "rect", "center": [6.0, 14.5], "size": [0.6, 0.3]}, "velocity": [-0.4, 0.0]}]
    return sim.load_map(d)


def robot_config(beams=1081, fov=270.0, rng_=30.0, offset=0.12, radius=0.267):
    r = _sim.RobotConfig()
    r.radius = radius
    las = r.laser
    las.beams, las.fov_deg, las.range, las.offset = beams, fov, rng_, offset
    r.laser = las
    return r


def reference_scan(m, pose, t, beams, fov, max_range, offset):
    """Brute force in numpy: every beam against every circle, edge, wall and moving shape."""
    x, y, th = pose
    o = np.array([x + offset * math.cos(th), y + offset * math.sin(th)])
    if beams == 1:  # one beam: straight ahead
        ang = np.array([th])
    elif fov >= 360:  # a full circle: n gaps, from -180
        ang = th + np.radians(-180 + np.arange(beams) * fov / beams)
    else:
        ang = th + np.radians(-fov / 2 + np.arange(beams) * fov / (beams - 1))
    u = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    best = np.full(beams, max_range)
    who = np.full(beams, -1)

    def circle(c, r, oid):
        w = np.asarray(c) - o
        b = u @ w
        disc = b * b - (w @ w - r * r)
        tt = np.where(disc >= 0, b - np.sqrt(np.maximum(disc, 0)), np.inf)
        hit = (tt >= 0) & (tt < best)
        best[hit] = tt[hit]
        who[hit] = oid

    def segment(a, b, oid):
        a, b = np.asarray(a, float), np.asarray(b, float)
        e = b - a
        p = a - o
        den = u[:, 0] * e[1] - u[:, 1] * e[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (p[0] * e[1] - p[1] * e[0]) / den
            s = (p[0] * u[:, 1] - p[1] * u[:, 0]) / den
        hit = (den != 0) & (tt >= 0) & (s >= 0) & (s <= 1) & (tt < best)
        best[hit] = tt[hit]
        who[hit] = oid

    def outline(shape):
        if shape["type"] == "polygon":
            return np.array(shape["points"], float)
        (cx, cy), (w, h), a = shape["center"], shape["size"], math.radians(shape.get("angle", 0.0))
        corners = np.array([[-w / 2, -h / 2], [w / 2, -h / 2], [w / 2, h / 2], [-w / 2, h / 2]])
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        return corners @ rot.T + [cx, cy]

    def shape(sh, oid, disp=(0.0, 0.0)):
        if sh["type"] == "circle":
            circle(np.add(sh["center"], disp), sh["radius"], oid)
        else:
            pts = outline(sh) + disp
            for k in range(len(pts)):
                segment(pts[k], pts[(k + 1) % len(pts)], oid)

    for i, sh in enumerate(m.obstacles):
        shape(sh, i)
    for j, d in enumerate(m.dynamic):
        shape(d["shape"], (1 << 20) + j, tuple(np.multiply(d["velocity"], t)))
    W, H = m.size
    for a, b in [((0, 0), (W, 0)), ((W, 0), (W, H)), ((W, H), (0, H)), ((0, H), (0, 0))]:
        segment(a, b, -2)
    return best, who


def free_poses(world, n, rng, size=(8.0, 16.0), radius=0.267):
    out = []
    while len(out) < n:
        x, y, th = rng.uniform(0.3, size[0] - 0.3), rng.uniform(0.3, size[1] - 0.3), rng.uniform(-math.pi, math.pi)
        if not world.disc_collides([x, y], radius):
            out.append((x, y, th))
    return out


@pytest.fixture(params=["auto", "baseline"])
def kernels(request):
    """Runs a test on the widest beam kernels this CPU has and on the baseline ones."""
    _sim.force_baseline_laser_kernels(request.param == "baseline")
    yield _sim.laser_kernels()
    _sim.force_baseline_laser_kernels(False)


@pytest.mark.parametrize("beams, fov", [(1081, 270.0), (360, 360.0), (37, 90.0)])
def test_scan_equals_numpy_brute_force(beams, fov, kernels):
    m = mixed_map()
    w = _sim.World(m.native)
    r = robot_config(beams, fov, 12.0)
    rng = np.random.default_rng(3)
    for k, pose in enumerate(free_poses(w, 12, rng)):
        t = 0.5 * k
        w.set_time(t)
        got, ids = w.scan(pose, r)
        want, who = reference_scan(m, pose, t, beams, fov, 12.0, 0.12)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(ids.astype(int), who)
        assert (who == -2).any() or (who >= 0).any()  # the poses see something


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), beams=st.sampled_from([1, 2, 37, 360, 1081]),
       fov=st.sampled_from([10.0, 90.0, 270.0, 360.0]), max_range=st.sampled_from([0.5, 3.0, 30.0]),
       offset=st.sampled_from([0.0, 0.12, -0.2]))
def test_scan_equals_brute_force_on_random_scenes(seed, beams, fov, max_range, offset):
    for baseline in (False, True):
        _sim.force_baseline_laser_kernels(baseline)
        try:
            _random_scene_matches_brute_force(seed, beams, fov, max_range, offset)
        finally:
            _sim.force_baseline_laser_kernels(False)


def _random_scene_matches_brute_force(seed, beams, fov, max_range, offset):
    # Random scenes: touching, overlapping and small circles, rotated rectangles, a triangle;
    # random free poses (some next to an obstacle), every laser geometry.
    rng = np.random.default_rng(seed)
    obs = [{"type": "circle", "center": [float(x), float(y)], "radius": float(r)}
           for x, y, r in zip(rng.uniform(0.5, 7.5, 40), rng.uniform(0.5, 15.5, 40), rng.choice([0.05, 0.075, 0.3], 40))]
    obs += [{"type": "circle", "center": [2.0 + 0.15 * k, 9.0], "radius": 0.075} for k in range(8)]  # a touching row
    obs += [{"type": "rect", "center": [float(x), float(y)], "size": [0.6, 0.2], "angle": float(a)}
            for x, y, a in zip(rng.uniform(1, 7, 3), rng.uniform(1, 15, 3), rng.uniform(0, 180, 3))]
    obs.append({"type": "polygon", "points": [[5.0, 12.0], [6.0, 12.5], [5.2, 13.0]]})
    d = {"name": "random", "size": [8.0, 16.0], "start": [0.3, 0.3, 0.0], "goal": [7.7, 15.7],
         "start_goal_clearance": 0.0, "obstacles": obs}
    m = sim.load_map(d)
    w = _sim.World(m.native)
    r = robot_config(beams, fov, max_range, offset=offset, radius=0.25)
    for pose in free_poses(w, 4, rng, radius=0.25):
        got, ids = w.scan(pose, r)
        want, who = reference_scan(m, pose, 0.0, beams, fov, max_range, offset)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(ids.astype(int), who)


def test_beam_kernels_give_the_same_bits_on_barn_worlds():
    # The AVX2 kernels (where the CPU has them) and the baseline ones: the same scans, bit for
    # bit, ranges and ids, on BARN clutter from free poses (some next to a cylinder).
    from iaofc.sim import barn

    rng = np.random.default_rng(11)
    scans = {False: [], True: []}
    for i in (0, 77, 150, 299):
        m = barn.world(i)
        w = _sim.World(m.native)
        r = robot_config()
        poses = free_poses(w, 25, rng, size=m.size)
        for baseline in (False, True):
            _sim.force_baseline_laser_kernels(baseline)
            try:
                scans[baseline] += [w.scan(p, r) for p in poses]
            finally:
                _sim.force_baseline_laser_kernels(False)
    for (d0, i0), (d1, i1) in zip(scans[False], scans[True]):
        assert np.array_equal(np.asarray(d0).view(np.uint64), np.asarray(d1).view(np.uint64))
        assert np.array_equal(i0, i1)
    assert _sim.laser_kernels() in ("avx2", "baseline")


def test_scan_ties_go_to_the_first_in_the_map_from_every_cell(kernels):
    # Two circles mirrored about a beam meet it at exactly the same distance. A scan visits the
    # circles in its cell's near-to-far order, not the map's, so from half of these sensor
    # positions the second circle of the map comes first: the first must still take the beam,
    # as in the brute force (map order, strictly nearer takes). Beam 1 of 3 over 90 degrees
    # points exactly along the heading, 0.
    r = robot_config(3, 90.0, 30.0)
    for k in range(60):
        y0 = 6.0 + 0.013 * k
        d = {"name": "mirror", "size": [8.0, 16.0], "start": [1.0, 1.0, 0.0], "goal": [7.0, 15.0],
             "start_goal_clearance": 0.0,
             "obstacles": [{"type": "circle", "center": [6.0, y0 + 0.3], "radius": 0.35},
                           {"type": "circle", "center": [6.0, y0 - 0.3], "radius": 0.35}]}
        m = sim.load_map(d)
        got, ids = _sim.World(m.native).scan((2.0, y0, 0.0), r)
        want, who = reference_scan(m, (2.0, y0, 0.0), 0.0, 3, 90.0, 30.0, 0.12)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert who[1] == 0 and int(ids[1]) == 0, y0


def test_scan_of_an_empty_map_from_near_the_walls_and_corners(kernels):
    # No obstacles: every beam ends on the boundary. Poses next to the walls and in the corners,
    # every heading (the sensor inside: outside the map a scan is not defined); against the
    # brute force.
    d = {"name": "empty", "size": [8.0, 16.0], "start": [1.0, 1.0, 0.0], "goal": [7.0, 15.0],
         "start_goal_clearance": 0.0, "obstacles": []}
    m = sim.load_map(d)
    w = _sim.World(m.native)
    r = robot_config(1081, 270.0, 30.0)
    rng = np.random.default_rng(9)
    near = [0.001, 0.05, 0.3]
    poses = [(x, y, float(th)) for x in near + [4.0] + [8 - e for e in near] for y in near + [8.0] + [16 - e for e in near]
             for th in rng.uniform(-math.pi, math.pi, 3)]
    poses += [(4.0, 8.0, k * math.pi / 4) for k in range(-4, 5)]
    inside = [p for p in poses if 0 < p[0] + 0.12 * math.cos(p[2]) < 8 and 0 < p[1] + 0.12 * math.sin(p[2]) < 16]
    assert len(inside) > 80
    for pose in inside:
        got, ids = w.scan(pose, r)
        want, who = reference_scan(m, pose, 0.0, 1081, 270.0, 30.0, 0.12)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
        assert np.array_equal(ids.astype(int), who)


def test_scans_from_many_threads_at_once_equal_scans_alone():
    # A World's scans share its per-cell circle orders, built on the first scan from each cell.
    # Eight threads scan a fresh World at once from poses all over the map (so they build cells
    # concurrently); every scan equals the same scan done alone on another World.
    from concurrent.futures import ThreadPoolExecutor
    from iaofc.sim import barn

    m = barn.world(42)
    r = robot_config()
    alone = _sim.World(m.native)
    poses = free_poses(alone, 160, np.random.default_rng(4), size=m.size)
    want = [alone.scan(p, r) for p in poses]
    shared = _sim.World(m.native)
    chunks = [poses[k::8] for k in range(8)]
    with ThreadPoolExecutor(8) as ex:
        got = list(ex.map(lambda ps: [shared.scan(p, r) for p in ps], chunks))
    for k, part in enumerate(got):
        for (d0, i0), (d1, i1) in zip(part, want[k::8]):
            assert np.array_equal(np.asarray(d0).view(np.uint64), np.asarray(d1).view(np.uint64))
            assert np.array_equal(i0, i1)


@pytest.mark.parametrize("pose", [(math.nan, 1.0, 0.0), (1.0, math.inf, 0.0), (1.0, 1.0, -math.inf)])
def test_scan_refuses_a_non_finite_pose(pose):
    w = _sim.World(mixed_map().native)
    with pytest.raises(ValueError, match="scan: pose must be finite"):
        w.scan(pose, robot_config())


def test_scan_against_box2d_ray_casts():
    # Box2D casts in float (coordinates of ~50 Box2D units here, float eps 6e-8: about 2e-6 m):
    # a beam agrees to about 1e-5 m, except near grazing incidence, where the float error of
    # the discriminant is amplified to about sqrt(2 r * 2e-6) ~ 5e-4 m and float and double may
    # even disagree on hit or miss. So 1e-9 is not reachable against Box2D; the exact
    # reference is the numpy test above.
    m = sim.load_map(clutter_map(5, spacing=0.6, jitter=0.15, radius=0.075))
    w = _sim.World(m.native)
    assert w.scale == pytest.approx(50 / 16)
    r = robot_config(1081, 270.0, 30.0)
    rng = np.random.default_rng(0)
    diffs, grazing, total = [], 0, 0
    for pose in free_poses(w, 10, rng):
        got, ids = w.scan(pose, r)
        ox, oy = pose[0] + 0.12 * math.cos(pose[2]), pose[1] + 0.12 * math.sin(pose[2])
        for k in range(0, 1081, 3):
            d, oid = w.cast_ray([ox, oy], pose[2] + math.radians(-135 + 0.25 * k), 30.0)
            total += 1
            if oid == int(ids[k]):
                diffs.append(abs(d - got[k]))
            else:
                grazing += 1
    diffs = np.array(diffs)
    assert diffs.max() < 1e-3
    assert np.median(diffs) < 2e-5 and np.quantile(diffs, 0.99) < 1e-4
    assert grazing / total < 0.01


def test_sectors_see_a_thin_obstacle_between_the_rays():
    # A post at 30 degrees: between the front ray (0) and the left ray (45); only a sector sees it.
    d = {"name": "post", "size": [8.0, 8.0], "start": [2.0, 4.0, 0.0], "goal": [7.0, 4.0],
         "start_goal_clearance": 0.3,
         "obstacles": [{"type": "circle", "center": [2.0 + 1.2 * math.cos(math.radians(30)),
                                                     4.0 + 1.2 * math.sin(math.radians(30))], "radius": 0.05}]}
    base = dict(radius=0.267, ray_range=2.5, max_steps=1, goal_tolerance=1.0)
    rays = sim.run_episode(d, fuzzy.paper_controller(1), trace=True, **base).trace
    laser = sim.run_episode(d, fuzzy.paper_controller(1), trace=True, sensor="laser", laser_offset=0.0,
                            trace_scan=True, **base).trace
    assert rays["DistanceFrontLeft"][0] == 1.0 and rays["DistanceFront"][0] == 1.0
    # Sector of 45 degrees centred on +45: the post (at 30) is in it; its reading from the rim.
    assert laser["DistanceFrontLeft"][0] == pytest.approx((1.2 - 0.05 - 0.267) / 2.5, abs=1e-3)
    # The readings are the minimum of the scan over each sector (numpy over the traced scan).
    scan = laser["scan"][0]
    ang = np.radians(-135 + 0.25 * np.arange(1081))
    reading = np.clip((scan - 0.267) / 2.5, 0, 1)
    for key, centre in [("DistanceFrontLeft", 45), ("DistanceFront", 0), ("DistanceFrontRight", -45)]:
        sector = np.abs(np.degrees(ang) - centre) <= 22.5 + 1e-9
        assert laser[key][0] == pytest.approx(reading[sector].min(), abs=1e-12)


def test_three_rays_default_unchanged():
    # Pinned from main before the laser existed (x86-64, glibc): the default three-ray loop's
    # traces are bit-identical. Explicit robot="paper", sensor="rays", guidance="goal" too.
    import hashlib
    h = hashlib.sha256()
    ctrls = [fuzzy.paper_controller(1), sim.DWA(), sim.APF()]
    b = sim.run_batch(["static-simple", "dynamic"], ctrls, seeds=[1], trace=True, noise_sigma=0.05, dropout=0.1)
    for c in b.episodes:
        for per_map in c:
            for e in per_map:
                for k in ("x", "y", "theta", "v", "omega", "DistanceFront", "DistanceFrontLeft",
                          "DistanceFrontRight", "Turn"):
                    h.update(np.ascontiguousarray(e.trace[k]).tobytes())
    assert h.hexdigest() == "f8a9e13bc449f2b5445795360aa217cacc2f294cd97a311f6a90617991a05a37"
    a = sim.run_episode("static-complex", fuzzy.paper_controller(1), trace=True)
    e = sim.run_episode("static-complex", fuzzy.paper_controller(1), trace=True, robot="paper",
                        sensor="rays", guidance="goal")
    assert a.trace.keys() == e.trace.keys()
    for k in a.trace:
        np.testing.assert_array_equal(a.trace[k], e.trace[k])


def test_acceleration_limits_respected():
    for ctrl in (fuzzy.paper_controller(1), sim.DWA(), sim.APF()):
        e = sim.run_episode("static-simple", ctrl, trace=True, v_accel=20.0, omega_accel=3.0)
        v = np.concatenate([[0.0], e.trace["v"]])
        w = np.concatenate([[0.0], e.trace["omega"]])
        assert np.all(np.abs(np.diff(v)) <= 20.0 * 0.1 + 1e-12)
        assert np.all(np.abs(np.diff(w)) <= 3.0 * 0.1 + 1e-12)
        free = sim.run_episode("static-simple", ctrl, trace=True)
        assert np.abs(np.diff(np.concatenate([[0.0], free.trace["omega"]]))).max() > 0.3 + 1e-9


def test_jackal_preset_and_overrides():
    o = episode_options(robot="jackal")
    assert (o.robot.radius, o.robot.v_max, o.robot.dt) == (0.267, 2.0, 0.05)
    assert (o.robot.laser.beams, o.robot.laser.fov_deg, o.robot.laser.range) == (1081, 270.0, 30.0)
    assert o.goal_tolerance == 1.0 and o.max_steps * o.robot.dt == pytest.approx(100.0)
    o = episode_options(robot="jackal", v_max=1.0, beams=541, sensor="laser")
    assert o.robot.v_max == 1.0 and o.robot.laser.beams == 541
    assert episode_options(robot="jackal", sensor="rays").robot.laser.beams == 0


def test_path_guidance_reaches_the_goal_on_easy_clutter():
    m = sim.load_map(clutter_map(0))
    assert sim.run_episode(m, sim.APF(), robot="jackal", guidance="path").outcome == "goal"
    e = sim.run_episode(m, fuzzy.paper_controller(1), robot="jackal", guidance="path", trace=True)
    assert e.outcome == "goal"
    # The look-ahead point is on the planned path, 1.5 m ahead of the (monotone) progress.
    la = np.column_stack([e.trace["lookahead_x"], e.trace["lookahead_y"]])
    assert la.shape == (e.steps, 2) and np.all(np.diff(la[:, 1]) > -0.5)
    path = np.array(_sim.World(m.native).guidance_path(0.367, 0.367 / 4))
    assert np.allclose(path[0], m.start) and np.allclose(path[-1], m.goal)
    # Every segment keeps the planning clearance from every cylinder (exact, numpy).
    cs = np.array([o["center"] for o in m.obstacles])
    for a, b in zip(path[:-1], path[1:]):
        ab = b - a
        f = np.clip(((cs - a) @ ab) / (ab @ ab), 0, 1)
        dist = np.hypot(*(a + f[:, None] * ab - cs).T) - 0.1
        assert dist.min() >= 0.367 - 1e-9


def test_one_and_two_threads_identical_with_laser_and_path():
    maps = [clutter_map(0), clutter_map(2)]
    ctrls = [fuzzy.paper_controller(1), sim.APF()]
    kw = dict(robot="jackal", guidance="path", max_steps=150, trace=True)
    a = sim.run_batch(maps, ctrls, seeds=[0, 1], threads=1, **kw)
    b = sim.run_batch(maps, ctrls, seeds=[0, 1], threads=2, **kw)
    np.testing.assert_array_equal(a.cost, b.cost)
    for i in range(2):
        for j in range(2):
            for s in range(2):
                ta, tb = a.episodes[i][j][s].trace, b.episodes[i][j][s].trace
                for k in ("x", "y", "DistanceFront", "lookahead_x"):
                    np.testing.assert_array_equal(ta[k], tb[k])
    # Noise differs between seeds (runs of one world differ by their seed).
    assert not np.array_equal(a.episodes[0][0][0].trace["DistanceFront"], a.episodes[0][0][1].trace["DistanceFront"])


@pytest.mark.parametrize("kw, match", [
    (dict(sensor="laser", beams=0), "^beams"),
    (dict(sensor="laser", fov_deg=400.0), "^fov_deg"),
    (dict(sensor="laser", laser_range=-1.0), "^laser_range"),
    (dict(sensor="laser", laser_offset=6.0), "^laser_offset"),
    (dict(sensor="laser", sector_deg=-1.0), "^sector_deg"),
    (dict(sensor="sonar"), "^sensor"),
    (dict(guidance="map"), "^guidance"),
    (dict(robot="husky"), "^robot"),
    (dict(v_accel=0.0), "^v_accel"),
    (dict(omega_accel=float("nan")), "^omega_accel"),
    (dict(guidance="path", lookahead=0.0), "^lookahead"),
    (dict(guidance="path", path_margin=-1.0), "^path_margin"),
    (dict(guidance="path", path_resolution=float("inf")), "^path_resolution"),
    (dict(guidance="path", path_inflation=-0.1), "^path_inflation"),
    (dict(guidance="path", path_inflation=0.5, path_inflation_weight=-1.0), "^path_inflation_weight"),
    (dict(path_inflation=0.5), "^path_inflation: a guidance option needs guidance='path'"),
    (dict(beams=100), "^beams: a laser option needs sensor='laser'"),
    (dict(lookahead=2.0), "^lookahead: a guidance option needs guidance='path'"),
])
def test_bad_options_refused_by_name(kw, match):
    with pytest.raises(ValueError, match=match):
        sim.run_episode("static-simple", fuzzy.paper_controller(1), **kw)


def test_no_path_names_the_map():
    d = clutter_map(0)
    d["name"] = "walled"
    d["obstacles"] = [{"type": "rect", "center": [4.0, 8.0], "size": [8.0 - 0.1, 0.5]}]
    with pytest.raises(ValueError, match="no path from start to goal on map 'walled'"):
        sim.run_episode(d, sim.APF(), robot="jackal", guidance="path")


def test_start_goal_clearance_and_scale():
    d = clutter_map(0)
    m = sim.load_map(d)
    assert m.start_goal_clearance == 0.3 and sim.load_map(m.to_dict()) == m
    assert _sim.World(sim.load_map("static-simple").native).scale == 0.1
    d["start"] = [4.0, 0.2, 90.0]
    with pytest.raises(ValueError, match="^start: must be at least 0.3 from the map edge"):
        sim.load_map(d)
    d["start_goal_clearance"] = "x"
    with pytest.raises(ValueError, match="^start_goal_clearance: expected a number"):
        sim.load_map(d)
    d["start_goal_clearance"] = -1.0
    with pytest.raises(ValueError, match="^start_goal_clearance: must be"):
        sim.load_map(d)
    assert "start_goal_clearance" not in sim.load_map("static-simple").to_dict()


def test_laser_noise_is_gaussian_against_scipy():
    # End to end: the traced noisy scans minus the noiseless scans from the same poses, over
    # sigma, are N(0, 1) draws (KS test against scipy's normal, mean, variance, tails); the
    # dropout rate is the one asked for.
    from scipy import stats

    m = sim.load_map(clutter_map(3))
    w = _sim.World(m.native)
    o = episode_options(robot="jackal")
    sigma_units, ray_range = 0.02, o.robot.ray_range
    sigma = sigma_units * ray_range
    e = sim.run_episode(m, sim.APF(), robot="jackal", trace=True, trace_scan=True, max_steps=120,
                        noise_sigma=sigma_units, dropout=0.05)
    z, dropped, hits = [], 0, 0
    for t in range(e.steps):
        pose = (e.trace["x"][t], e.trace["y"][t], e.trace["theta"][t])
        clean, ids = w.scan(pose, o.robot)
        noisy = e.trace["scan"][t]
        ret = ids != -1
        hits += ret.sum()
        gone = ret & (noisy == o.robot.laser.range)
        dropped += gone.sum()
        ok = ret & ~gone & (clean > 10 * sigma) & (clean < o.robot.laser.range - 10 * sigma)
        z.append((noisy[ok] - clean[ok]) / sigma)
        assert np.array_equal(noisy[~ret], clean[~ret])  # misses stay misses
    z = np.concatenate(z)
    assert z.size > 50000
    assert stats.kstest(z, "norm").pvalue > 1e-3
    assert abs(z.mean()) < 5 / math.sqrt(z.size) and abs(z.var() - 1) < 0.02
    for k in (2.0, 3.0):
        p = 2 * stats.norm.sf(k)
        assert abs(np.mean(np.abs(z) > k) - p) < 5 * math.sqrt(p / z.size)
    assert abs(dropped / hits - 0.05) < 0.005
