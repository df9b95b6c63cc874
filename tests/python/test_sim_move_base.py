"""The move_base baseline from Python: its registry name, its parameters, its need of a scan, and
bit-identical BARN runs for any thread count."""
from __future__ import annotations

import math

import numpy as np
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


# ---------------------------------------------------------------- one cycle against numpy

def _bresenham(x0, y0, x1, y1):
    dx, dy = abs(x1 - x0), abs(y1 - y0)
    sx, sy = (1 if x1 >= x0 else -1), (1 if y1 >= y0 else -1)
    cells, x, y = [], x0, y0
    if dx >= dy:
        err = dx // 2
        for _ in range(dx + 1):
            cells.append((x, y))
            err += dy
            if err >= dx:
                err -= dx
                y += sy
            x += sx
    else:
        err = dy // 2
        for _ in range(dy + 1):
            cells.append((x, y))
            err += dx
            if err >= dy:
                err -= dy
                x += sx
            y += sy
    return cells


class _Reference:
    """base_local_planner's TrajectoryPlanner (DWA mode) for one cycle from a fresh state, written
    out plainly in Python from its description (docs/sim.md, "move_base")."""

    def __init__(self, cost, res, plan, p):
        self.cost, self.res, self.p = cost, res, p
        self.ny, self.nx = cost.shape
        self.plan = plan

    def cell(self, x, y):
        i, j = math.floor(x / self.res), math.floor(y / self.res)
        return (i, j) if 0 <= i < self.nx and 0 <= j < self.ny else None

    def bfs(self, seeds, robot):
        import collections

        n = self.nx * self.ny
        dist = np.full((self.ny, self.nx), n + 1)
        mark = np.zeros((self.ny, self.nx), bool)
        q = collections.deque()
        for (i, j) in seeds:
            dist[j, i] = 0
            mark[j, i] = True
            q.append((i, j))
        while q:
            i, j = q.popleft()
            for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
                if not (0 <= a < self.nx and 0 <= b < self.ny) or mark[b, a]:
                    continue
                mark[b, a] = True
                if not robot[b, a] and self.cost[b, a] >= 253:
                    dist[b, a] = n
                    continue
                dist[b, a] = min(dist[b, a], dist[j, i] + 1)
                q.append((a, b))
        return dist

    def maps(self, q):
        p, res = self.p, self.res
        robot = np.zeros((self.ny, self.nx), bool)
        c, s = math.cos(q[2]), math.sin(q[2])
        for j in range(self.ny):
            for i in range(self.nx):
                dx, dy = (i + 0.5) * res - q[0], (j + 0.5) * res - q[1]
                if abs(c * dx + s * dy) <= p.half_length and abs(-s * dx + c * dy) <= p.half_width:
                    robot[j, i] = True
        pts = [self.plan[0]]
        for a, b in zip(self.plan[:-1], self.plan[1:]):
            d2 = (b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2
            if d2 > res * res:
                k = math.ceil(math.sqrt(d2) / res)
                pts += [(a[0] + m * (b[0] - a[0]) / k, a[1] + m * (b[1] - a[1]) / k) for m in range(1, k)]
            pts.append(b)
        cells = [self.cell(*pt) for pt in pts]
        inside = [cl for cl in cells if cl is not None]  # the plan stays in the grid here
        self.path = self.bfs(inside, robot)
        self.goal = self.bfs([inside[-1]], np.zeros_like(robot))

    def footprint(self, x, y, th):
        if self.cell(x, y) is None:
            return -3.0
        p, c, s = self.p, math.cos(th), math.sin(th)
        corners = []
        for fx, fy in ((-p.half_length, -p.half_width), (-p.half_length, p.half_width),
                       (p.half_length, p.half_width), (p.half_length, -p.half_width)):
            cl = self.cell(x + fx * c - fy * s, y + fx * s + fy * c)
            if cl is None:
                return -3.0
            corners.append(cl)
        best = 0.0
        for k in range(4):
            for (i, j) in _bresenham(*corners[k], *corners[(k + 1) % 4]):
                if self.cost[j, i] == 254:
                    return -1.0
                best = max(best, float(self.cost[j, i]))
        return best

    def rollout(self, q, vx, vth, vxs, vths):
        p = self.p
        steps = int(max(abs(vxs) * p.sim_time / p.sim_granularity, abs(vths) / p.angular_sim_granularity) + 0.5)
        steps = max(steps, 1)
        dt = p.sim_time / steps
        x, y, th, v, w = q[0], q[1], q[2], vx, vth
        occ = pd = gd = 0.0
        end = (x, y, th)
        imp = self.nx * self.ny
        for _ in range(steps):
            cl = self.cell(x, y)
            if cl is None:
                return -1.0, end
            fc = self.footprint(x, y, th)
            if fc < 0:
                return -1.0, end
            occ = max(occ, fc, float(self.cost[cl[1], cl[0]]))
            pd, gd = self.path[cl[1], cl[0]], self.goal[cl[1], cl[0]]
            if pd >= imp or gd >= imp:
                return -2.0, end
            end = (x, y, th)
            v = min(vxs, v + p.acc_lim_x * dt) if vxs >= v else max(vxs, v - p.acc_lim_x * dt)
            w = min(vths, w + p.acc_lim_theta * dt) if vths >= w else max(vths, w - p.acc_lim_theta * dt)
            x += v * math.cos(th) * dt
            y += v * math.sin(th) * dt
            th += w * dt
        return p.pdist_scale * self.res * pd + p.gdist_scale * self.res * gd + p.occdist_scale * occ, end

    def best(self, q, vx, vth):
        p = self.p
        self.maps(q)
        hi_x = max(min(p.max_vel_x, vx + p.acc_lim_x * p.sim_period), p.min_vel_x)
        lo_x = max(p.min_vel_x, vx - p.acc_lim_x * p.sim_period)
        hi_t = min(p.max_vel_theta, vth + p.acc_lim_theta * p.sim_period)
        lo_t = max(p.min_vel_theta, vth - p.acc_lim_theta * p.sim_period)
        dvx, dvt = (hi_x - lo_x) / (p.vx_samples - 1), (hi_t - lo_t) / (p.vtheta_samples - 1)
        best = (-1.0, 0.0, 0.0)
        vxs = lo_x
        for _ in range(p.vx_samples):
            vts = [0.0]
            t = lo_t
            for _ in range(p.vtheta_samples - 1):
                vts.append(t)
                t += dvt
            for vt in vts:
                c, _end = self.rollout(q, vx, vth, vxs, vt)
                if c >= 0 and (c < best[0] or best[0] < 0):
                    best = (c, vxs, vt)
            vxs += dvx
        heading = math.inf
        t = lo_t
        for _ in range(p.vtheta_samples):
            lim = max(t, p.min_in_place_vel_theta) if t > 0 else min(t, -p.min_in_place_vel_theta)
            c, end = self.rollout(q, vx, vth, 0.0, lim)
            if c >= 0 and (c <= best[0] or best[0] < 0) and (t > dvt or t < -dvt):
                cl = self.cell(end[0] + p.heading_lookahead * math.cos(end[2]),
                               end[1] + p.heading_lookahead * math.sin(end[2]))
                if cl is not None and self.goal[cl[1], cl[0]] < heading:
                    best = (c, 0.0, lim)
                    heading = self.goal[cl[1], cl[0]]
            t += dvt
        return best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_cycle_matches_a_plain_reimplementation(seed):
    from iaofc._core import sim as native

    rng = np.random.default_rng(seed)
    nx = ny = 60
    res = 0.05
    # Cylinders' marks inflated as costmap_2d does (lethal, inscribed within 0.265 m, decay to 0.30 m),
    # plus some noise in the free cells so that the occupancy term matters.
    cost = np.zeros((ny, nx), np.uint8)
    yy, xx = np.mgrid[0:ny, 0:nx]
    for _ in range(5):
        ci, cj = rng.integers(5, 55, 2)
        if abs(ci - 20) < 9 and abs(cj - 20) < 9:
            continue  # keep the robot's start free
        d = np.hypot(xx - ci, yy - cj) * res
        c = np.where(d == 0, 254, np.where(d <= 0.265, 253,
                     np.where(d <= 0.30, (252 * np.exp(-10 * (d - 0.265))).astype(int), 0)))
        cost = np.maximum(cost, c.astype(np.uint8))
    cost = np.maximum(cost, rng.integers(0, 30, cost.shape).astype(np.uint8))
    plan = [(1.0 + 0.05 * k, 1.0 + 0.03 * k + 0.2 * math.sin(0.1 * k)) for k in range(34)]
    q = (1.0, 1.0, float(rng.uniform(-1, 1)))
    vx, vth = float(rng.uniform(0, 0.5)), float(rng.uniform(-1, 1))
    p = native.TrajectoryPlannerParams()
    want = _Reference(cost, res, plan, p).best(q, vx, vth)
    got_vx, got_vth, got_cost = native.trajectory_planner_best(cost, res, np.array(plan), q, vx, vth, p)
    assert want[0] >= 0
    assert got_cost == pytest.approx(want[0], abs=1e-12)
    assert (got_vx, got_vth) == pytest.approx((want[1], want[2]), abs=1e-12)
