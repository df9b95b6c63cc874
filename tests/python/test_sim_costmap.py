"""guidance="costmap": the sensed costmap (marking, clearing, inflation) and its planner against
plain numpy references, the replanning trigger, determinism over threads, BARN's evaluate."""
from __future__ import annotations

import heapq
import math

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.fuzzy import paper_controller
from iaofc.sim import barn

RES = 0.05


# ------------------------------------------------------------------ numpy references

def ref_cost_at(d_cells, res=RES, inscribed=0.267, inflation=0.30, k=10.0):
    """costmap_2d's InflationLayer::computeCost, with the stencil reach in whole cells."""
    reach = math.ceil(max(inflation, inscribed) / res - 1e-9)
    if d_cells == 0:
        return 254
    if d_cells * res <= inscribed:
        return 253
    if d_cells > reach:
        return 0
    return int(252 * math.exp(-k * (d_cells * res - inscribed)))


def ref_bresenham(x0, y0, x1, y1):
    """The integer cells of costmap_2d's raytrace from (x0, y0) to (x1, y1), both included."""
    dx, dy = abs(x1 - x0), abs(y1 - y0)
    sx, sy = (1 if x1 > x0 else -1), (1 if y1 > y0 else -1)
    cells = []
    x, y = x0, y0
    if dx >= dy:
        err = dx // 2
        for _ in range(dx + 1):
            cells.append((x, y))
            x += sx
            err += dy
            if err >= dx:
                y += sy
                err -= dx
    else:
        err = dy // 2
        for _ in range(dy + 1):
            cells.append((x, y))
            y += sy
            err += dx
            if err >= dy:
                x += sx
                err -= dy
    return cells


class RefCostmap:
    """Brute force: clear every beam's cells, then mark every hit in range; costs from the
    distance of each cell to every marked cell and to the bounds."""

    def __init__(self, w, h, res=RES, obstacle_range=2.5, raytrace_range=3.0, inscribed=0.267, inflation=0.30,
                 k=10.0):
        self.nx, self.ny = math.ceil(w / res - 1e-9), math.ceil(h / res - 1e-9)
        self.res, self.ob, self.rt = res, obstacle_range, raytrace_range
        self.cost_args = dict(res=res, inscribed=inscribed, inflation=inflation, k=k)
        self.marked = np.zeros((self.ny, self.nx), np.uint8)

    def cell(self, p):
        return int(math.floor(p[0] / self.res)), int(math.floor(p[1] / self.res))

    def inside(self, i, j):
        return 0 <= i < self.nx and 0 <= j < self.ny

    def update(self, origin, hits):
        ox, oy = self.cell(origin)
        for p in hits:
            d = np.subtract(p, origin)
            r = math.hypot(*d)
            e = np.add(origin, d * (self.rt / r)) if r > self.rt else p
            for i, j in ref_bresenham(ox, oy, *self.cell(e)):
                if not self.inside(i, j):
                    break
                self.marked[j, i] = 0
        for p in hits:
            if math.hypot(*np.subtract(p, origin)) < self.ob:
                i, j = self.cell(p)
                if self.inside(i, j):
                    self.marked[j, i] = 1

    def costs(self):
        jj, ii = np.mgrid[0:self.ny, 0:self.nx]
        out = np.zeros((self.ny, self.nx), np.int64)
        edge = np.minimum.reduce([ii + 1, self.nx - ii, jj + 1, self.ny - jj])
        table = {}
        for (j, i), d in np.ndenumerate(edge):
            out[j, i] = table.setdefault(float(d), ref_cost_at(float(d), **self.cost_args))
        for mj, mi in zip(*np.nonzero(self.marked)):
            dist = np.hypot(ii - mi, jj - mj)
            near = dist <= 12
            for (j, i) in zip(*np.nonzero(near)):
                d = float(dist[j, i])
                out[j, i] = max(out[j, i], table.setdefault(d, ref_cost_at(d, **self.cost_args)))
        return out.astype(np.uint8)


def ref_plan_cost(costs, start, goal):
    """Dijkstra over the 8-connected grid with navfn's cell costs: entering a cell of cost
    c < 253 costs length * (50 + floor(0.8 c)); inscribed cells (253) only from cells >= 253;
    lethal never; diagonal steps need both side cells enterable."""
    ny, nx = costs.shape
    c = costs.astype(int).ravel()

    def enterable(u, i, j):
        if not (0 <= i < nx and 0 <= j < ny):
            return False
        v = c[j * nx + i]
        return v < 253 or (c[u] >= 253 and v == 253)

    dist = {start: 0.0}
    heap = [(0.0, start)]
    done = set()
    while heap:
        g, u = heapq.heappop(heap)
        if u in done:
            continue
        done.add(u)
        if u == goal:
            return g
        ui, uj = u % nx, u // nx
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1)):
            i, j = ui + di, uj + dj
            if not enterable(u, i, j):
                continue
            if di and dj and not (enterable(u, ui + di, uj) and enterable(u, ui, uj + dj)):
                continue
            v = j * nx + i
            step = (math.sqrt(2.0) if di and dj else 1.0) * (50 + (8 * c[v]) // 10)
            if g + step < dist.get(v, math.inf):
                dist[v] = g + step
                heapq.heappush(heap, (g + step, v))
    return None


# ------------------------------------------------------------------ marking and clearing

def wall_hits(origin, y_wall, x_range, n):
    """Hit points of beams from origin onto the horizontal wall y = y_wall."""
    xs = np.linspace(*x_range, n)
    return np.column_stack([xs, np.full(n, y_wall)])


def test_a_wall_seen_from_a_pose_is_marked_within_obstacle_range_only():
    cm = _sim.Costmap(4.0, 4.0)
    origin = (2.02, 0.52)
    hits = wall_hits(origin, 2.51, (0.1, 3.9), 200)  # 1.99 m straight ahead, up to 2.7 m aside
    cm.update(origin, hits)
    marked = cm.marked()
    dist = np.hypot(hits[:, 0] - origin[0], hits[:, 1] - origin[1])
    row = int(2.51 // RES)
    cols = {int(x // RES) for x, d in zip(hits[:, 0], dist) if d < 2.5}
    assert set(np.nonzero(marked[row])[0]) == cols  # exactly the cells of the hits in range
    assert marked.sum() == len(cols)  # and nothing else
    assert dist.max() > 2.5 and len(cols) < 76  # some hits were beyond obstacle_range


def test_clearing_removes_marks_along_the_beams_up_to_raytrace_range():
    cm = _sim.Costmap(6.0, 6.0)
    origin = (0.52, 3.02)
    cm.update(origin, np.array([[1.52, 3.02], [2.82, 3.02], [3.42, 3.02]]))  # marks at 1.0 and 2.3 m
    assert cm.marked()[60, 30] == 1 and cm.marked()[60, 56] == 1 and cm.marked()[60, 68] == 0  # 2.9 m: not marked
    # The obstacles are gone: a beam now reaches 5 m along the same row.
    cm.update(origin, np.array([[5.52, 3.02]]))
    m = cm.marked()
    assert m[60, 30] == 0 and m[60, 56] == 0  # both within raytrace_range (3 m): cleared
    assert m.sum() == 0
    # A mark beyond raytrace_range survives a beam through it.
    cm2 = _sim.Costmap(6.0, 6.0, obstacle_range=4.0)
    cm2.update(origin, np.array([[4.02, 3.02]]))  # 3.5 m: marked (obstacle_range 4)
    cm2.update(origin, np.array([[5.52, 3.02]]))
    assert cm2.marked()[60, 80] == 1


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_marking_and_clearing_match_a_brute_force_over_random_scans(seed):
    rng = np.random.default_rng(seed)
    w, h = 3.0, 2.5
    cm = _sim.Costmap(w, h)
    ref = RefCostmap(w, h)
    for _ in range(6):
        origin = rng.uniform([0.3, 0.3], [w - 0.3, h - 0.3])
        ang = rng.uniform(-math.pi, math.pi, 120)
        r = rng.uniform(0.1, 3.6, 120)
        hits = np.column_stack([origin[0] + r * np.cos(ang), origin[1] + r * np.sin(ang)])
        cm.update(tuple(origin), hits)
        ref.update(origin, hits)
        np.testing.assert_array_equal(cm.marked(), ref.marked)
    assert ref.marked.sum() > 20
    np.testing.assert_array_equal(cm.costs(), ref.costs())


# ------------------------------------------------------------------ inflation

def test_inflation_of_one_mark_against_hand_computed_distances():
    cm = _sim.Costmap(4.0, 4.0)
    cm.update((1.02, 1.02), np.array([[2.02, 2.02]]))  # marks cell (40, 40)
    c = cm.costs()
    assert c[40, 40] == 254
    assert c[40, 45] == 253 and c[45, 40] == 253  # 0.25 m <= inscribed 0.267
    assert c[44, 43] == 253  # 5 cells: 0.25 m
    # 6 cells = 0.30 m: 252 exp(-10 (0.30 - 0.267)) = 181.2 -> 181
    assert c[40, 46] == 181 == int(252 * math.exp(-10 * (0.30 - 0.267)))
    # sqrt(29) cells = 0.2693 m: just beyond the inscribed radius
    assert c[45, 42] == int(252 * math.exp(-10 * (math.sqrt(29) * 0.05 - 0.267)))
    assert c[40, 47] == 0  # 7 cells: beyond the inflation radius
    # The bounds are marked cells just outside the grid: 0.05 m from the first column.
    assert c[20, 0] == 253 and c[20, 6] == 0 and c[20, 5] == 181


def test_inflation_is_recomputed_when_a_mark_is_cleared():
    cm = _sim.Costmap(4.0, 4.0)
    cm.update((1.02, 2.02), np.array([[2.02, 2.02], [2.12, 2.02]]))
    assert cm.costs()[40, 35] == 253  # 5 cells from the first mark (cell 40)
    cm.update((1.02, 2.02), np.array([[2.17, 2.02]]))  # the beam clears cells 40 and 42, marks 43
    assert cm.costs()[40, 35] == 0  # 8 cells from the only mark left
    ref = RefCostmap(4.0, 4.0)
    ref.marked[40, 43] = 1
    np.testing.assert_array_equal(cm.marked(), ref.marked)
    np.testing.assert_array_equal(cm.costs(), ref.costs())


# ------------------------------------------------------------------ the planner

@pytest.mark.parametrize("seed", range(5))
def test_planner_cost_matches_numpy_dijkstra(seed):
    rng = np.random.default_rng(seed)
    ny, nx = 24, 31
    costs = rng.choice([0, 0, 0, 10, 100, 180, 252, 253, 254], size=(ny, nx), p=[.3, .1, .1, .1, .1, .1, .05, .1, .05])
    costs = costs.astype(np.uint8)
    start, goal = 0, ny * nx - 1
    costs.flat[start] = 253  # the robot's own cell inscribed: it may leave through inscribed cells
    costs.flat[goal] = 0
    found, cells, cost, expanded = _sim.plan_on_costs(costs, start, goal)
    ref = ref_plan_cost(costs, start, goal)
    assert found == (ref is not None)
    if ref is None:
        return
    assert cost == pytest.approx(ref, rel=1e-12)
    # The cells are a path of that cost.
    assert cells[0] == start and cells[-1] == goal
    total = 0.0
    for a, b in zip(cells[:-1], cells[1:]):
        di, dj = b % nx - a % nx, b // nx - a // nx
        assert max(abs(di), abs(dj)) == 1
        total += (math.sqrt(2.0) if di and dj else 1.0) * (50 + (8 * int(costs.flat[b])) // 10)
        assert costs.flat[b] < 254
    assert total == pytest.approx(cost, rel=1e-12)
    assert expanded <= ny * nx


def test_planner_finds_no_path_through_a_closed_wall_and_goes_around_an_open_one():
    costs = np.zeros((20, 20), np.uint8)
    costs[10, :] = 254
    found, *_ = _sim.plan_on_costs(costs, 2 * 20 + 10, 17 * 20 + 10)
    assert not found
    costs[10, 0] = 0
    found, cells, cost, _ = _sim.plan_on_costs(costs, 2 * 20 + 10, 17 * 20 + 10)
    assert found and 10 * 20 + 0 in cells
    assert cost == pytest.approx(ref_plan_cost(costs, 2 * 20 + 10, 17 * 20 + 10), rel=1e-12)


# ------------------------------------------------------------------ episodes

def wall_map(gap=False):
    """8 x 16 m, start (4, 2), goal (4, 14); a wall across at y = 8 with a gap at the left."""
    obstacles = [{"type": "rect", "center": [5.0, 8.0], "size": [6.0, 0.2]}]
    if not gap:
        obstacles.append({"type": "rect", "center": [1.2, 8.0], "size": [0.8, 0.2]})
    return sim.load_map({"name": "wall", "size": [8.0, 16.0], "start": [4.0, 2.0], "goal": [4.0, 14.0],
                         "start_goal_clearance": 0.3, "obstacles": obstacles})


def jackal(**kw):
    return dict(robot="jackal", guidance="costmap", noise_sigma=0.0, **kw)


def test_a_path_crossing_a_newly_marked_cell_is_replanned():
    m = wall_map(gap=True)
    ctrl = paper_controller(1)
    # Scheduled plans only at the start (one every 1000 s): every other plan is the trigger's.
    e = sim.run_episode(m, ctrl, trace=True, **jackal(replan_hz=1e-3))
    assert e.plans >= 2 and e.triggered_plans == e.plans - 1
    assert e.failed_plans == 0
    # The look-ahead points went around the wall's end (x < 2: the gap), not through it.
    la = np.column_stack([e.trace["lookahead_x"], e.trace["lookahead_y"]])
    near_wall = np.abs(la[:, 1] - 8.0) < 0.3
    assert near_wall.any() and (la[near_wall, 0] < 2.0).all()
    # With nothing in the way there is nothing to trigger.
    free = sim.load_map({"name": "free", "size": [8.0, 16.0], "start": [4.0, 2.0], "goal": [4.0, 14.0],
                         "start_goal_clearance": 0.3, "obstacles": []})
    e2 = sim.run_episode(free, ctrl, **jackal(replan_hz=1e-3))
    assert e2.outcome == "goal" and e2.plans == 1 and e2.triggered_plans == 0


def test_scheduled_replans_follow_replan_hz():
    free = sim.load_map({"name": "free", "size": [8.0, 16.0], "start": [4.0, 2.0], "goal": [4.0, 14.0],
                         "start_goal_clearance": 0.3, "obstacles": []})
    e = sim.run_episode(free, paper_controller(1), **jackal(replan_hz=2.0))
    # dt 0.05: plans at steps 0, 10, 20, ... (every 0.5 s) while the episode lasts.
    assert e.plans == math.ceil(e.steps / 10) and e.triggered_plans == 0
    e = sim.run_episode(free, paper_controller(1), **jackal(replan_hz=math.inf))
    assert e.plans == e.steps


def test_costmap_episodes_are_bit_identical_for_1_and_2_threads():
    maps = [barn.world(i) for i in (1, 151)]
    ctrl = barn.controller("table1")
    kw = barn.protocol_options(guidance="costmap", lookahead=0.8)
    a = sim.run_batch(maps, [ctrl], seeds=[0, 1], threads=1, trace=True, **kw)
    b = sim.run_batch(maps, [ctrl], seeds=[0, 1], threads=2, trace=True, **kw)
    for ea, eb in zip((e for pm in a.episodes[0] for e in pm), (e for pm in b.episodes[0] for e in pm)):
        assert ea.outcome == eb.outcome and ea.steps == eb.steps and ea.plans == eb.plans
        for k in ("x", "y", "theta", "lookahead_x", "lookahead_y"):
            np.testing.assert_array_equal(ea.trace[k], eb.trace[k])
    assert sum(e.plans for pm in a.episodes[0] for e in pm) > 4


def test_barn_evaluate_passes_guidance_costmap_through():
    r = barn.evaluate(barn.controller("table1"), worlds=[1, 2], runs=1, guidance="costmap", progress=False,
                      threads=1, lookahead=0.8)
    assert r.options["guidance"] == "costmap" and r.guidance == "costmap"
    assert len(r.runs) == 2
    # Replaying a run with the result's options gives the same episode.
    e = sim.run_batch([barn.world(1)], [barn.controller("table1")], [r.run_seeds[0]], **r.options).episodes[0][0][0]
    assert e.outcome == r.runs[0]["outcome"] and e.steps == r.runs[0]["steps"] and e.plans >= 1


def test_profile_reports_every_phase():
    e = sim.run_episode(wall_map(gap=True), paper_controller(1), max_steps=200, profile=True, **jackal())
    assert set(e.profile) == set(sim.episode.PROFILE_PHASES)
    assert all(v > 0 for k, v in e.profile.items() if k != "shield") and e.profile["shield"] == 0  # shield off
    s = sim.run_episode(wall_map(gap=True), paper_controller(1), max_steps=200, profile=True, shield_horizon=0.3,
                        **jackal())
    assert s.profile["shield"] > 0
    e = sim.run_episode(wall_map(gap=True), paper_controller(1), max_steps=50, **jackal())
    assert all(v == 0 for v in e.profile.values())


@pytest.mark.parametrize("kw, match", [
    (dict(robot="jackal", guidance="costmap", sensor="rays"), "needs sensor='laser'"),
    (dict(robot="jackal", guidance="costmap", path_inflation=0.6), "path_inflation: an option of the known map"),
    (dict(robot="jackal", guidance="path", replan_hz=5.0), "replan_hz: an option of the sensed costmap"),
    (dict(robot="jackal", guidance="goal", inflation_radius=0.3), "inflation_radius: a guidance option needs"),
    (dict(robot="jackal", guidance="costmap", replan_hz=0.0), "replan_hz"),
    (dict(robot="jackal", guidance="costmap", obstacle_range=-1.0), "obstacle_range"),
    (dict(robot="jackal", guidance="costmap", raytrace_range=math.nan), None),
    (dict(robot="jackal", guidance="costmap", inscribed_radius=math.inf), "inscribed_radius"),
    (dict(robot="jackal", guidance="costmap", cost_scaling_factor=-2.0), "cost_scaling_factor"),
])
def test_bad_costmap_options_are_named(kw, match):
    m = wall_map(gap=True)
    if match is None:  # NaN is the default (derived), accepted
        sim.run_episode(m, paper_controller(1), max_steps=5, **kw)
        return
    with pytest.raises(ValueError, match=match):
        sim.run_episode(m, paper_controller(1), max_steps=5, **kw)


def test_costmap_binding_rejects_bad_input():
    with pytest.raises(ValueError, match="path_resolution"):
        _sim.Costmap(4.0, 4.0, resolution=0.0)
    with pytest.raises(ValueError, match="path_resolution: the costmap would have"):
        _sim.Costmap(1e4, 1e4, resolution=0.001)
    with pytest.raises(ValueError, match="start"):
        _sim.plan_on_costs(np.zeros((3, 3), np.uint8), 9, 0)
