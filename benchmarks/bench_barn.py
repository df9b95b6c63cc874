"""Benchmark: the laser scan and the control loop on BARN worlds.

1. The 1081-beam scan of the Jackal's UST-10 (270 deg, 30 m) from 200 free poses per world:
   iaofc's analytic scan (World.scan) against the same 1081 beams cast one by one with Box2D
   (World.cast_ray), side by side, in CPU microseconds per scan (best of several passes; CPU
   time, so other load on a shared machine counts less), with the beam kernels this CPU runs
   (AVX2 where it has it) and with the baseline ones; and from poses along the world's reference
   path every 5 cm (what an episode sees). Target: <= 10 us per scan.
2. Control steps per second with the laser: run_batch with robot="jackal", guidance="path" and
   the Table 1 controller (and APF) on the worlds, 1 and 2 threads, per CPU second and wall.
3. With --protocol: the wall time of BARN's full test protocol (50 test worlds x 10 runs,
   barn.evaluate's defaults plus the options docs/barn.md's rows are reported with,
   iaofc.reproduce.barn.OPTIONS; --options defaults for evaluate's defaults alone) per
   controller on --threads threads (target: <= 30 s per controller
   on 2 cores), with the CPU time of the process, the steps simulated and the summary; the
   worlds are parsed first and timed apart.
4. With --protocol --costmap: the same with guidance="costmap" (the costmap sensed from the
   laser, replanned at replan_hz; the known map's planner options path_* are dropped from the
   options), and the per-step breakdown of CPU time (scan, costmap update, planning, control,
   collision; EpisodeResult.profile, thread CPU seconds) over the first --profile-runs runs of
   every test world, with the plans per episode and cells expanded per plan (target: the full
   protocol <= 60 s wall on 2 cores, goal 30 s).

    python benchmarks/bench_barn.py [--worlds 0 150 299] [--poses 200]
    python benchmarks/bench_barn.py --protocol [--runs 10] [--threads 2] [--controllers table1,type1,apf,dwa]
        [--options reported|defaults] [--costmap [--replan-hz 5] [--profile-runs 2]]
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

import iaofc.sim as sim
from iaofc.sim import barn
from iaofc._core import sim as _sim
from iaofc.fuzzy import paper_controller


def free_poses(world, n, rng):
    out = []
    while len(out) < n:
        x, y, th = rng.uniform(0.3, 7.7), rng.uniform(0.3, 15.7), rng.uniform(-math.pi, math.pi)
        if not world.disc_collides([x, y], 0.267):
            out.append((x, y, th))
    return out


def path_poses(m, step=0.05):
    """Poses along the world's reference path from start to goal, every `step` m, heading along
    it: what an episode's scans see (a scan's cost depends on where the sensor is)."""
    pts = [np.asarray(m.start, float)] + [np.asarray(q, float) for q in m.path] + [np.asarray(m.goal, float)]
    out = []
    for a, b in zip(pts[:-1], pts[1:]):
        length = float(np.linalg.norm(b - a))
        if length < 1e-9:
            continue
        th = math.atan2(b[1] - a[1], b[0] - a[0])
        out += [(float(q[0]), float(q[1]), th) for q in (a + (b - a) * t / length for t in np.arange(0, length, step))]
    return out


def jackal_robot():
    o = sim.episode.episode_options(robot="jackal")
    return o.robot


def step_rate(maps, ctrl, threads, seeds=8, guidance="path"):
    """(steps per wall second, per CPU second, steps, success rate); includes planning the path
    once per (world, thread) and building the Worlds (about 70 ms a world)."""
    t0, c0 = time.perf_counter(), time.process_time()
    r = sim.run_batch(maps, [ctrl], seeds=range(seeds), threads=threads, robot="jackal", guidance=guidance)
    dt, dc = time.perf_counter() - t0, time.process_time() - c0
    steps = int(r.steps.sum())
    return steps / dt, steps / dc, steps, r.success_rate()[0]


def protocol_times(runs: int, threads: int, controllers: str, n_worlds: int = 50, options: str = "reported",
                   costmap: bool = False, replan_hz: float | None = None, profile_runs: int = 2) -> None:
    """Part 3: barn.evaluate on the test worlds per controller, wall and CPU seconds (part 4
    with costmap: guidance="costmap" and the per-step breakdown)."""
    import os

    from iaofc.reproduce.barn import OPTIONS

    extra = dict(OPTIONS) if options == "reported" else {}
    if costmap:
        extra = {k: v for k, v in extra.items() if not k.startswith("path_")}
        extra["guidance"] = "costmap"
        if replan_hz is not None:
            extra["replan_hz"] = replan_hz
    print(f"options: {extra or 'barn.evaluate defaults'}")

    ws = barn.worlds("test")[:n_worlds]
    t0, c0 = time.perf_counter(), time.process_time()
    _ = [w for w in ws]
    print(f"parsing {len(ws)} test worlds: {time.perf_counter() - t0:.1f} s wall, "
          f"{time.process_time() - c0:.1f} s CPU (once per process); load average {os.getloadavg()[0]:.1f}")
    print("| controller | worlds x runs | wall s | CPU s | steps | Avg Success | Avg Metric |")
    print("|---|---|---|---|---|---|---|")
    for name in controllers.split(","):
        c = barn.controller(name.strip())
        t0, c0 = time.perf_counter(), time.process_time()
        r = barn.evaluate(c, ws, runs=runs, threads=threads, progress=False, **extra)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        steps = sum(x["steps"] for x in r.runs)
        print(f"| {name} | {len(ws)} x {runs} | {wall:.1f} | {cpu:.1f} | {steps} | "
              f"{r.summary['Avg Success']:.3f} | {r.summary['Avg Metric']:.4f} |", flush=True)
        if costmap:
            first3 = [x for x in r.runs if x["run"] < 3]
            ok = [x["outcome"] == "goal" for x in first3]
            per_world: dict[int, list[float]] = {}
            for x in first3:
                per_world.setdefault(x["world"], []).append(x["metric"])
            print(f"  runs 0-{min(3, runs) - 1} only ({len(ws)} x {min(3, runs)}): Avg Success {np.mean(ok):.3f}, "
                  f"Avg Metric {np.mean([np.mean(v) for v in per_world.values()]):.4f}")
            costmap_breakdown(c, ws, r, min(profile_runs, runs), threads)


def costmap_breakdown(ctrl, ws, result, runs: int, threads: int) -> None:
    """The protocol's first `runs` runs of every world again with profile=True: CPU
    microseconds per step in each phase (thread CPU time, so other load counts less)."""
    kw = dict(result.options, profile=True)
    t0 = time.perf_counter()
    b = sim.run_batch(list(ws), [ctrl], result.run_seeds[:runs], threads=threads, **kw)
    eps = [e for per_m in b.episodes[0] for e in per_m]
    steps = sum(e.steps for e in eps)
    phases = {k: sum(e.profile[k] for e in eps) / steps * 1e6 for k in sim.episode.PROFILE_PHASES}
    plans = sum(e.plans for e in eps)
    print(f"  per-step CPU breakdown ({len(eps)} episodes, {steps} steps, {time.perf_counter() - t0:.1f} s wall): "
          + ", ".join(f"{k} {v:.1f} us" for k, v in phases.items())
          + f"; total {sum(phases.values()):.1f} us")
    print(f"  plans per episode {plans / len(eps):.1f} ({sum(e.triggered_plans for e in eps) / len(eps):.1f} "
          f"triggered, {sum(e.failed_plans for e in eps)} failed in all), "
          f"{sum(e.expanded_cells for e in eps) / max(1, plans):.0f} cells expanded per plan, "
          f"{phases['planning'] * steps / max(1, plans):.0f} us per plan", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", type=int, nargs="+", default=[0, 150, 299])
    ap.add_argument("--poses", type=int, default=200)
    ap.add_argument("--protocol", action="store_true", help="part 3 only: the full test protocol per controller")
    ap.add_argument("--runs", type=int, default=10, help="--protocol: runs per test world")
    ap.add_argument("--threads", type=int, default=2, help="--protocol: threads")
    ap.add_argument("--test-worlds", type=int, default=50, help="--protocol: the first k test worlds (50: all)")
    ap.add_argument("--options", choices=("reported", "defaults"), default="reported",
                    help="--protocol: docs/barn.md's OPTIONS (reported) or barn.evaluate's defaults alone")
    ap.add_argument("--controllers", default="table1,type1,apf,dwa",
                    help="--protocol: names for barn.controller or .fis paths, comma-separated")
    ap.add_argument("--costmap", action="store_true",
                    help="--protocol: guidance='costmap' (sensed costmap, replanning) with the per-step breakdown")
    ap.add_argument("--replan-hz", type=float, default=None, help="--costmap: replan_hz (default: the simulator's)")
    ap.add_argument("--profile-runs", type=int, default=2, help="--costmap: runs per world timed per phase")
    args = ap.parse_args()
    if args.protocol:
        protocol_times(args.runs, args.threads, args.controllers, args.test_worlds, args.options,
                       args.costmap, args.replan_hz, args.profile_runs)
        return
    robot = jackal_robot()
    rng = np.random.default_rng(0)
    maps = []
    kernels = _sim.laser_kernels()
    print(f"1081-beam scan (UST-10: 270 deg, 30 m), CPU us per scan, best of passes; kernels: {kernels}")
    print(f"{'world':>14} {'obstacles':>9} {'iaofc scan':>11} {'baseline':>10} {'Box2D rays':>11} {'ratio':>7} "
          f"{'on the path':>12}")
    for i in args.worlds:
        m = barn.world(i)
        maps.append(m)
        w = _sim.World(m.native)
        poses = free_poses(w, args.poses, rng)
        t_scan = _sim.time_scans(w, robot, poses, 10)
        _sim.force_baseline_laser_kernels(True)
        t_base = _sim.time_scans(w, robot, poses, 10)
        _sim.force_baseline_laser_kernels(False)
        t_box = _sim.time_scans(w, robot, poses[: max(10, args.poses // 10)], 3, box2d=True)
        t_path = _sim.time_scans(w, robot, path_poses(m), 10)
        print(f"{m.name:>14} {len(m.obstacles):>9} {t_scan * 1e6:>9.1f} us {t_base * 1e6:>7.1f} us "
              f"{t_box * 1e6:>8.0f} us {t_box / t_scan:>6.1f}x {t_path * 1e6:>9.1f} us")
    print()
    print("control steps with the laser (robot='jackal', guidance='path'), 8 noise seeds per world "
          "(planning and World building included)")
    for guidance in ("path", "goal"):
        for name, ctrl in (("Table 1", paper_controller(1)), ("APF", sim.APF())):
            for threads in (1, 2):
                wall, cpu, steps, succ = step_rate(maps, ctrl, threads, guidance=guidance)
                print(f"  {guidance:4} {name:8} {threads} thread(s): {cpu:>9,.0f} steps per CPU-second, "
                      f"{wall:>9,.0f} per wall-second ({steps} steps, success {succ:.2f})")
    print("  (guidance='goal' plans nothing: the difference is the one-off planning, ~70 ms a world and thread)")


if __name__ == "__main__":
    main()
