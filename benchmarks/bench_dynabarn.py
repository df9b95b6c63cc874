"""Benchmark: DynaBARN's obstacle playback and its protocol.

1. Obstacle positions (Gazebo's keyframe playback, cpp/iaofc/sim/keyframe_path.cpp): ns per
   position, natively over 10^6 random times of every obstacle of three worlds, beside the same
   positions from a vectorised numpy implementation of the spec's rules (the tests' reference),
   measured side by side in this run; the ratio is native over numpy.
2. The protocol: ``dynabarn.evaluate`` of the shipped tuned controller on the 60 worlds x 10 runs
   (600 runs) on 1 and 2 threads: wall seconds, CPU seconds, and episodes per second.

    python benchmarks/bench_dynabarn.py [--runs 10] [--controller tuned] [--positions-only]
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

from iaofc.sim import dynabarn


def spec_positions(keys: np.ndarray, duration: float, t: np.ndarray) -> np.ndarray:
    """The spec's playback in numpy (as tests/python/test_sim_dynabarn.py writes it)."""
    kt, p = keys[:, 0], keys[:, 1:]
    m = np.zeros_like(p)
    m[1:-1] = 0.5 * (p[2:] - p[:-2])
    if np.all(np.abs(p[0] - p[-1]) <= 1e-3):
        m[0] = m[-1] = 0.5 * (p[1] - p[-2])
    else:
        m[0], m[-1] = 0.5 * (p[1] - p[0]), 0.5 * (p[-1] - p[-2])
    tau = np.mod(t, duration)
    nxt = np.clip(np.searchsorted(kt, tau, side="left"), 1, len(kt) - 1)
    i = nxt - 1
    u = (tau - kt[i]) / (kt[nxt] - kt[i])
    h = [2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2]
    return h[0][:, None] * p[i] + h[1][:, None] * m[i] + h[2][:, None] * p[nxt] + h[3][:, None] * m[nxt]


def bench_positions(n: int = 1_000_000) -> None:
    rng = np.random.default_rng(0)
    native_s = numpy_s = 0.0
    count = 0
    for i in (0, 30, 59):
        w = dynabarn.world(i)
        for j, keys in enumerate(dynabarn.keyframes(i)):
            dur = w.dynamic[j]["duration"]
            t = rng.uniform(0, 20 * dur, n // 20)
            w.dynamic_positions(j, t[:1000])  # warm up
            t0 = time.perf_counter()
            w.dynamic_positions(j, t)
            native_s += time.perf_counter() - t0
            t0 = time.perf_counter()
            spec_positions(keys, dur, t)
            numpy_s += time.perf_counter() - t0
            count += len(t)
    print(f"obstacle position: native {native_s / count * 1e9:.1f} ns, numpy reference "
          f"{numpy_s / count * 1e9:.1f} ns per position ({count:,} positions); numpy / native = "
          f"{numpy_s / native_s:.1f}x")


def bench_protocol(controller: str, runs: int) -> None:
    from iaofc.sim import barn

    fis = barn.controller(controller)
    for threads in (1, 2):
        t0, c0 = time.perf_counter(), time.process_time()
        res = dynabarn.evaluate(fis, worlds="all", runs=runs, threads=threads, progress=False)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        n = 60 * runs
        print(f"protocol {n} runs, {threads} thread(s): {wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{n / wall:.1f} runs/s; Avg Success {res.summary['Avg Success']:.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--controller", default="tuned")
    ap.add_argument("--positions-only", action="store_true")
    a = ap.parse_args()
    print(f"load {os.getloadavg()[0]:.2f}, {os.cpu_count()} CPUs")
    bench_positions()
    if not a.positions_only:
        bench_protocol(a.controller, a.runs)


if __name__ == "__main__":
    main()
