"""The static free-space check (sim.path_exists / sim.free_space_path) and random_map's
ensure_path: hand-built maps whose answer follows from their geometry, and a plain-Python
occupancy grid + BFS written here as the independent reference."""
import math
from collections import deque

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import iaofc.sim as sim


def _open(**extra):
    return {"name": "open", "size": [500, 500], "start": [10, 10], "goal": [450, 450], **extra}


def _wall(a, w):
    """A wall 20 thick across the map at y = 240..260 with a gap [a, a + w] (none if w <= 0)."""
    if w <= 0:
        return _open(obstacles=[{"type": "rect", "center": [250, 250], "size": [500, 20]}])
    b = a + w
    return _open(obstacles=[{"type": "rect", "center": [a / 2, 250], "size": [a, 20]},
                            {"type": "rect", "center": [(b + 500) / 2, 250], "size": [500 - b, 20]}])


def _ring(gap):
    """A square frame 10 thick around the goal (250, 250), inner side 60, a gap in the top side."""
    obs = [{"type": "rect", "center": [250, 215], "size": [70, 10]},
           {"type": "rect", "center": [215, 250], "size": [10, 70]},
           {"type": "rect", "center": [285, 250], "size": [10, 70]}]
    if gap <= 0:
        obs.append({"type": "rect", "center": [250, 285], "size": [70, 10]})
    else:
        l = (70 - gap) / 2
        obs += [{"type": "rect", "center": [215 + l / 2, 285], "size": [l, 10]},
                {"type": "rect", "center": [285 - l / 2, 285], "size": [l, 10]}]
    return {**_open(obstacles=obs), "goal": [250, 250]}


# ---------------------------------------------------------------- the reference, in plain Python

def _seg_dist(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    L = ax * ax + ay * ay
    t = 0.0 if L == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / L))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def _inside(p, poly):
    x, y, inside = p[0], p[1], False
    for (x1, y1), (x2, y2) in zip(poly, poly[1:] + poly[:1]):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def _outline(o):
    if o["type"] == "polygon":
        return [tuple(p) for p in o["points"]]
    (cx, cy), (w, h), a = o["center"], o["size"], math.radians(o.get("angle", 0.0))
    c, s = math.cos(a), math.sin(a)
    return [(cx + c * dx - s * dy, cy + s * dx + c * dy)
            for dx, dy in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]


def _distance(o, p):
    if o["type"] == "circle":
        return max(0.0, math.hypot(p[0] - o["center"][0], p[1] - o["center"][1]) - o["radius"])
    poly = _outline(o)
    if _inside(p, poly):
        return 0.0
    return min(_seg_dist(p, a, b) for a, b in zip(poly, poly[1:] + poly[:1]))


def _bbox(o):
    if o["type"] == "circle":
        (x, y), r = o["center"], o["radius"]
        return x - r, x + r, y - r, y + r
    xs, ys = zip(*_outline(o))
    return min(xs), max(xs), min(ys), max(ys)


def _clearance_at(m, p):
    W, H = m.size
    d = min(p[0], W - p[0], p[1], H - p[1])
    return min([d] + [_distance(o, p) for o in m.obstacles])


def reference_path_exists(m, c, h):
    """The documented check: cells of W/ceil(W/h) x H/ceil(H/h), blocked when the centre is
    closer than c to an obstacle or an edge; start and goal c clear, each joined to the free
    cells among the 2 x 2 centres around it; 4-connected BFS (the same reachability as
    8-connected steps that never cut a blocked corner)."""
    W, H = m.size
    nx, ny = max(1, math.ceil(W / h)), max(1, math.ceil(H / h))
    hx, hy = W / nx, H / ny
    centre = lambda i, j: ((i + 0.5) * hx, (j + 0.5) * hy)  # noqa: E731
    blocked = [[min(*centre(i, j), W - centre(i, j)[0], H - centre(i, j)[1]) < c for i in range(nx)]
               for j in range(ny)]
    for o in m.obstacles:
        x0, x1, y0, y1 = _bbox(o)
        for j in range(ny):
            for i in range(nx):
                x, y = centre(i, j)
                if not blocked[j][i] and x0 - c <= x <= x1 + c and y0 - c <= y <= y1 + c:
                    blocked[j][i] = _distance(o, (x, y)) < c

    def around(p):
        i0 = min(max(math.floor(p[0] / hx - 0.5), 0), nx - 1)
        j0 = min(max(math.floor(p[1] / hy - 0.5), 0), ny - 1)
        return {(i, j) for j in (j0, min(j0 + 1, ny - 1)) for i in (i0, min(i0 + 1, nx - 1))
                if not blocked[j][i]}

    if _clearance_at(m, m.start) < c or _clearance_at(m, m.goal) < c:
        return False
    sources, targets = around(m.start), around(m.goal)
    seen, queue = set(sources), deque(sources)
    while queue:
        i, j = queue.popleft()
        if (i, j) in targets:
            return True
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < nx and 0 <= b < ny and not blocked[b][a] and (a, b) not in seen:
                seen.add((a, b))
                queue.append((a, b))
    return False


def _check_polyline(m, p, c, h):
    assert p is not None and p.ndim == 2 and p.shape[1] == 2 and len(p) >= 3
    assert tuple(p[0]) == m.start and tuple(p[-1]) == m.goal
    steps = np.hypot(*np.diff(p, axis=0).T)
    assert steps.max() <= h * math.sqrt(2) + 1e-9
    for q in p:
        assert _clearance_at(m, q) >= c
    for a, b in zip(p[:-1], p[1:]):
        for t in (0.25, 0.5, 0.75):
            assert _clearance_at(m, a + t * (b - a)) >= c - h / math.sqrt(2) - 1e-9


# ---------------------------------------------------------------- hand-built maps

def test_exported_with_documented_defaults():
    assert {"path_exists", "free_space_path"} <= set(sim.__all__)
    assert sim.maps.DEFAULT_PATH_CLEARANCE == 7.0 and sim.maps.DEFAULT_PATH_RESOLUTION == 2.0


def test_open_map_has_a_path():
    m = sim.load_map(_open())
    assert sim.path_exists(m) and reference_path_exists(m, 7.0, 10.0)
    _check_polyline(m, sim.free_space_path(m), 7.0, 2.0)
    _check_polyline(m, sim.free_space_path(m, resolution=5.0), 7.0, 5.0)


def test_wall_without_a_gap_has_no_path():
    m = sim.load_map(_wall(0, 0))
    for c in (0.5, 5.0, 7.0):
        assert not sim.path_exists(m, clearance=c)
    assert sim.free_space_path(m) is None
    assert not reference_path_exists(m, 7.0, 5.0)


@pytest.mark.parametrize("c,h", [(7.0, 2.0), (4.0, 1.0), (7.0, 5.0)])
def test_gap_wider_than_twice_the_clearance_is_passable_narrower_is_not(c, h):
    wide = sim.load_map(_wall(201.3, 2 * c + h + 0.25))
    narrow = sim.load_map(_wall(201.3, 2 * c - 0.25))
    assert sim.path_exists(wide, c, h) and reference_path_exists(wide, c, h)
    assert not sim.path_exists(narrow, c, h) and not reference_path_exists(narrow, c, h)
    p = sim.free_space_path(wide, c, h)
    _check_polyline(wide, p, c, h)
    in_gap = (p[:, 1] > 240) & (p[:, 1] < 260)
    assert in_gap.any() and np.all((p[in_gap, 0] > 201.3) & (p[in_gap, 0] < 201.3 + 2 * c + h))


def test_ring_around_the_goal():
    assert not sim.path_exists(_ring(0))
    assert not sim.path_exists(_ring(13))  # narrower than 2 x 7
    assert sim.path_exists(_ring(20)) and reference_path_exists(sim.load_map(_ring(20)), 7.0, 2.0)
    m = sim.load_map(_ring(20))
    _check_polyline(m, sim.free_space_path(m), 7.0, 2.0)


def test_moving_obstacles_are_ignored_and_ends_must_be_clear():
    car = {"shape": {"type": "rect", "center": [250, 250], "size": [500, 20]}, "velocity": [0, 0]}
    assert sim.path_exists(_open(dynamic=[car]))
    near = {**_open(), "start": [6, 6]}  # a valid start, 6 from the edges
    assert not sim.path_exists(near) and sim.path_exists(near, clearance=6.0)


def test_builtin_maps_have_paths():
    for name in sim.builtin_maps():
        assert sim.path_exists(name), name


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), "7", True, None])
def test_bad_arguments_raise_value_error_naming_them(bad):
    with pytest.raises(ValueError, match="^clearance: "):
        sim.path_exists("static-simple", clearance=bad)
    with pytest.raises(ValueError, match="^resolution: "):
        sim.free_space_path("static-simple", resolution=bad)
    with pytest.raises(ValueError, match="^path_clearance: "):
        sim.random_map(1, path_clearance=bad)
    with pytest.raises(ValueError, match="^path_resolution: "):
        sim.random_map(1, path_resolution=bad)


def test_too_fine_a_grid_and_impossible_options_raise():
    with pytest.raises(ValueError, match="coarser resolution"):
        sim.path_exists("static-simple", resolution=0.01)
    with pytest.raises(ValueError, match="path_clearance: start is 6 from the map edge"):
        sim.random_map(1, start=(6, 6))
    assert sim.random_map(1, start=(6, 6), path_clearance=6.0).start == (6.0, 6.0)
    # A 30-high corridor: every obstacle (>= 20 across) blocks a path 12 clear of the edges.
    corridor = dict(size=(500, 30), start=(12, 15), goal=(488, 15), min_size=20, max_size=28,
                    num_obstacles=5, free_radius=5, path_clearance=12)
    with pytest.raises(ValueError, match="ensure_path: none of 100 maps drawn for seed 3.*num_obstacles 5"):
        sim.random_map(3, **corridor)
    assert len(sim.random_map(3, ensure_path=False, **{**corridor}).obstacles) == 5


# ---------------------------------------------------------------- random maps

def test_native_check_equals_the_reference_on_random_maps():
    # Dense maps without ensure_path, so that both answers occur.
    answers = []
    for seed in range(10):
        m = sim.random_map(seed, num_obstacles=80, ensure_path=False)
        for c, h in ((7.0, 5.0), (3.0, 10.0)):
            native = sim.path_exists(m, c, h)
            assert native == reference_path_exists(m, c, h), (seed, c, h)
            answers.append(native)
    assert any(answers) and not all(answers)


def test_ensure_path_changes_only_maps_without_a_path():
    # The default options' seeds 0..49: only seed 4's first draw is walled in.
    for seed in range(50):
        first = sim.random_map(seed, ensure_path=False)
        m = sim.random_map(seed)
        assert (m == first) == sim.path_exists(first), seed
    assert not sim.path_exists(sim.random_map(4, ensure_path=False))
    assert sim.random_map(4) != sim.random_map(4, ensure_path=False)
    # The generalisation experiment's maps (seeds 1000, 1001, ...) all had a path already.
    for seed in range(1000, 1020):
        assert sim.random_map(seed) == sim.random_map(seed, ensure_path=False)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**64 - 1), n=st.integers(0, 80), dynamic=st.integers(0, 2))
def test_random_maps_with_ensure_path_have_a_path_and_are_seeded(seed, n, dynamic):
    m = sim.random_map(seed, num_obstacles=n, num_dynamic=dynamic)
    assert sim.path_exists(m)
    assert m == sim.random_map(seed, num_obstacles=n, num_dynamic=dynamic)
    assert len(m.obstacles) <= n and len(m.dynamic) == dynamic
    p = sim.free_space_path(m)
    for q in p[:: max(1, len(p) // 20)]:
        assert _clearance_at(m, q) >= sim.maps.DEFAULT_PATH_CLEARANCE


@pytest.mark.parametrize("kwargs, message", [
    (dict(num_obstacles=2**40), "^num_obstacles: expected a non-negative integer"),
    (dict(num_obstacles="3"), "^num_obstacles: expected a non-negative integer"),
    (dict(num_obstacles=-1), "^num_obstacles: "),
    (dict(num_dynamic=1.5), "^num_dynamic: expected a non-negative integer"),
    (dict(min_size=10**400), "^min_size: must be finite"),
    (dict(max_size=float("nan")), "^max_size: must be finite"),
    (dict(size=(500,)), r"^size: expected a list of 2 numbers"),
    (dict(size="ab"), r"^size: expected a list of 2 numbers"),
    (dict(start=(10, float("inf"))), r"^start\[1\]: must be finite"),
    (dict(goal=(450, "x")), r"^goal\[1\]: expected a number"),
    (dict(ensure_path="yes"), "^ensure_path: expected True or False"),
    (dict(size=(1e5, 1e5), goal=(9e4, 9e4)), "^path_resolution: 2 gives more than"),
])
def test_random_map_arguments_are_checked_by_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sim.random_map(1, **kwargs)


def test_random_map_accepts_numpy_arguments():
    import numpy as np

    a = sim.random_map(2, size=np.array([500.0, 500.0]), num_obstacles=np.int64(10))
    assert a.to_json() == sim.random_map(2, size=(500, 500), num_obstacles=10).to_json()
