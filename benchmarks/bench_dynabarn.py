"""Benchmark: DynaBARN's obstacle playback and its protocol.

1. Obstacle positions (Gazebo's keyframe playback, cpp/iaofc/sim/keyframe_path.cpp): ns per
   position, natively over 10^6 random times of every obstacle of three worlds, beside the same
   positions from a vectorised numpy implementation of the spec's rules (the tests' reference),
   measured side by side in this run; the ratio is native over numpy.
2. The protocol: ``dynabarn.evaluate`` of the shipped tuned controller (with the options it is
   reported with) on the 60 worlds x 10 runs (600 runs) on 1 and 2 threads: wall seconds, CPU
   seconds, runs per second; beside BARN's protocol of the same controller on its 50 test worlds x
   the same runs (``barn.evaluate``, the reference), measured in the same run: the ratio is
   DynaBARN's seconds per run over BARN's.

Targets (issue 24, item 8): an obstacle position <= 50 ns; the 600-run protocol <= 60 s wall on
2 cores. The machine's load is printed before and after (others may share it).

    python benchmarks/bench_dynabarn.py [--runs 10] [--controller tuned] [--positions-only] [--no-reference] [--threads 1,2]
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
    native_s = numpy_s = native_cpu = numpy_cpu = 0.0
    count = 0
    for i in (0, 30, 59):
        w = dynabarn.world(i)
        for j, keys in enumerate(dynabarn.keyframes(i)):
            dur = w.dynamic[j]["duration"]
            t = rng.uniform(0, 20 * dur, n // 20)
            w.dynamic_positions(j, t[:1000])  # warm up
            t0, c0 = time.perf_counter(), time.process_time()
            w.dynamic_positions(j, t)
            native_s += time.perf_counter() - t0
            native_cpu += time.process_time() - c0
            t0, c0 = time.perf_counter(), time.process_time()
            spec_positions(keys, dur, t)
            numpy_s += time.perf_counter() - t0
            numpy_cpu += time.process_time() - c0
            count += len(t)
    # One thread computes the positions: its CPU time is what a position costs; the wall time
    # also holds the time other processes had the core (a shared machine's load).
    ns, ns_cpu = native_s / count * 1e9, native_cpu / count * 1e9
    print(f"obstacle position: native {ns:.1f} ns wall ({ns_cpu:.1f} ns CPU), numpy reference "
          f"{numpy_s / count * 1e9:.1f} ns wall ({numpy_cpu / count * 1e9:.1f} ns CPU) per position "
          f"({count:,} positions); numpy / native = {numpy_s / native_s:.1f}x wall, "
          f"{numpy_cpu / max(native_cpu, 1e-12):.1f}x CPU; target <= 50 ns: {'met' if ns <= 50 else 'NOT met'} "
          f"(wall), {'met' if ns_cpu <= 50 else 'NOT met'} (CPU)")


def bench_protocol(controller: str, runs: int, reference: bool = True, thread_counts: tuple = (1, 2),
                   guidance: str | None = None) -> None:
    from iaofc.sim import barn

    fis = barn.controller(controller)
    options = barn.tuned_options(controller) if controller in barn.TUNED_CONTROLLERS else {}
    if guidance is None and "path_inflation" in options:
        guidance = "path"  # options of the known map's planner (the shipped file's, as reported)
    if guidance is not None:
        options["guidance"] = guidance
    print(f"controller {controller!r}, options {options}"
          + (" (guidance 'path': KNOWN MAP)" if options.get("guidance") == "path" else ""), flush=True)
    n = 60 * runs
    for threads in thread_counts:
        t0, c0 = time.perf_counter(), time.process_time()
        res = dynabarn.evaluate(fis, worlds="all", runs=runs, threads=threads, progress=False, **options)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        target = f"; target <= 60 s on 2 cores: {'met' if wall <= 60 else 'NOT met'}" if threads == 2 else ""
        print(f"DynaBARN protocol {n} runs, {threads} thread(s): {wall:.1f} s wall, {cpu:.1f} s CPU, "
              f"{n / wall:.1f} runs/s; Avg Success {res.summary['Avg Success']:.3f}{target}", flush=True)
        if reference:
            t0, c0 = time.perf_counter(), time.process_time()
            ref = barn.evaluate(fis, worlds="test", runs=runs, threads=threads, progress=False, **options)
            bwall, bcpu = time.perf_counter() - t0, time.process_time() - c0
            m = 50 * runs
            print(f"  reference: BARN protocol {m} runs, {threads} thread(s): {bwall:.1f} s wall, "
                  f"{bcpu:.1f} s CPU, {m / bwall:.1f} runs/s (Avg Success {ref.summary['Avg Success']:.3f}); "
                  f"DynaBARN / BARN seconds per run = {(wall / n) / (bwall / m):.2f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--controller", default="tuned")
    ap.add_argument("--positions-only", action="store_true")
    ap.add_argument("--no-reference", action="store_true", help="skip BARN's protocol (the reference)")
    ap.add_argument("--threads", default="1,2", help="thread counts of the protocol runs (default: 1,2)")
    ap.add_argument("--guidance", default=None,
                    help="the protocol's guidance (default: the protocol's; 'path' when the tuned options need it)")
    a = ap.parse_args()
    print(f"load {os.getloadavg()[0]:.2f} (1-min average), {os.cpu_count()} CPUs", flush=True)
    bench_positions()
    if not a.positions_only:
        bench_protocol(a.controller, a.runs, reference=not a.no_reference,
                       thread_counts=tuple(int(t) for t in a.threads.split(",")), guidance=a.guidance)
    print(f"load {os.getloadavg()[0]:.2f} (1-min average) at the end")


if __name__ == "__main__":
    main()
