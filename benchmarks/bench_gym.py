"""Benchmark: env-steps per second of iaofc.gym.NavigationVectorEnv (all robots in one native call
per step) against gymnasium.vector.SyncVectorEnv over iaofc.gym.NavigationEnv (a Python loop
over single environments, the usual way to vectorise an env), side by side.

Both run the default environment (the paper's robot, three rays, the built-in maps, NEXT_STEP
autoreset) with the same pre-drawn random actions, so every step includes the episode ends
and autoresets of a random policy. The native env is timed on 1 and 2 threads, and so is its
bare native stepper (iaofc.sim.vector_env.VectorStepper.step: the one native call, without the
Python wrapper's copies and info arrays); the 1081-beam laser is timed when this build has it
(sensor="laser"). Prints the figures (best of 3 runs: env-steps per wall-clock second and per
CPU-second of the process, the per-core figure less sensitive to other load) and the ratio.

    python benchmarks/bench_gym.py [--envs 1024] [--steps 200] [--laser-steps 20] [--sync-envs 1024]
                                   [--sync-steps 10]
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np
import gymnasium as gym

import iaofc.gym as igym
import iaofc.sim as sim


def actions(num_envs: int, k: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, (k, num_envs, 2)).astype(np.float32)
    a[..., 0] = np.abs(a[..., 0])
    return a


def rate(env, acts: np.ndarray, repeats: int = 3, step=None) -> tuple[float, float]:
    """Best of `repeats`: (env-steps per wall second, per CPU second). step: what to time
    (default env.step)."""
    env.reset(seed=0)
    step = step or env.step
    for a in acts[:5]:  # warm up (Worlds are built on first use)
        step(a)
    n = acts.shape[0] * acts.shape[1]
    best_wall = best_cpu = 0.0
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        for a in acts:
            step(a)
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        best_wall, best_cpu = max(best_wall, n / dt), max(best_cpu, n / dc)
    return best_wall, best_cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=1024)
    ap.add_argument("--steps", type=int, default=200, help="vector steps per timed run (native)")
    ap.add_argument("--laser-steps", type=int, default=20, help="vector steps per timed run (laser)")
    ap.add_argument("--sync-envs", type=int, default=1024)
    ap.add_argument("--sync-steps", type=int, default=10, help="vector steps per timed run (SyncVectorEnv)")
    args = ap.parse_args()
    t_start = time.perf_counter()
    maps = [sim.load_map(n) for n in sim.builtin_maps()]  # loaded once, shared by every env
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; {args.envs} envs, "
          f"three rays, built-in maps, random actions")
    acts = actions(args.envs, args.steps)
    rows = []
    for threads in (1, 2):
        env = igym.NavigationVectorEnv(args.envs, maps, threads=threads)
        wall, cpu = rate(env, acts)
        rows.append((f"NavigationVectorEnv, {threads} thread{'s' * (threads > 1)}", wall, cpu))
    for threads in (1, 2):
        env = igym.NavigationVectorEnv(args.envs, maps, threads=threads)
        wall, cpu = rate(env, acts, step=env._s.step)
        rows.append((f"  its bare native stepper, {threads} thread{'s' * (threads > 1)}", wall, cpu))
    try:  # the paper's robot with a 1081-beam laser over 270 degrees (range = ray_range)
        env = igym.NavigationVectorEnv(args.envs, maps, sensor="laser", laser={"beams": 1081}, threads=2)
    except ValueError as e:
        print(f"1081-beam laser: not timed ({e})")
    else:
        wall, cpu = rate(env, acts[:args.laser_steps])
        rows.append(("NavigationVectorEnv, 1081-beam laser, 2 threads", wall, cpu))
        env = igym.NavigationVectorEnv(args.envs, maps, sensor="laser", laser={"beams": 1081}, include_scan=True,
                                       threads=2)
        wall, cpu = rate(env, acts[:args.laser_steps])
        rows.append(("  the same, with the scan in the observation", wall, cpu))
    sync = gym.vector.SyncVectorEnv([lambda: igym.NavigationEnv(maps) for _ in range(args.sync_envs)])
    sacts = actions(args.sync_envs, args.sync_steps, seed=1)
    s_wall, s_cpu = rate(sync, sacts)
    rows.append((f"SyncVectorEnv over NavigationEnv ({args.sync_envs} envs)", s_wall, s_cpu))
    print(f"{'':56s} {'env-steps/s':>14s} {'per CPU-s':>12s}")
    for name, wall, cpu in rows:
        print(f"{name:56s} {wall:14,.0f} {cpu:12,.0f}")
    best = max(r[1] for r in rows[:2])
    print(f"ratio NavigationVectorEnv (2 threads) / SyncVectorEnv: {rows[1][1] / s_wall:,.0f}x wall-clock, "
          f"{rows[1][2] / s_cpu:,.0f}x per CPU-second; target 1,000,000 env-steps/s: "
          f"{'met' if best >= 1e6 else 'not met'} ({best:,.0f})")
    print(f"load average {os.getloadavg()[0]:.1f} at the end; total {time.perf_counter() - t_start:.1f} s")


if __name__ == "__main__":
    main()
