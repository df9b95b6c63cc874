"""Speed of controller tuning (iaofc.tune), against the targets of the project's issue 5.

1. Wall time of one IAO tuning run, population 50, 100 iterations, on static-complex, with
   2 threads. Target: <= 15 s on 2 cores.
2. Its speed-up with 2 threads over 1. Target: >= 1.7x. (Both runs give the same result,
   which is checked.) Also the speed-up of the parallel loop alone on one batch of 200
   candidates, and the speed-up the run's schedule allows at best (per-episode CPU times
   replayed into two lanes: independent of the machine's load). IAO asks for batches of 50,
   10 and 1 candidates per iteration, so every
   iteration joins the thread team three times: on a machine shared with other work the
   full-run speed-up drops far below the batch speed-up (measure on an idle machine).
   With --rounds K: K rounds, each of fresh processes, of the 2-thread speed-up (timed as above)
   beside the machine's own capacity for this work, measured in the same minutes: two
   independent 1-thread copies of the same run side by side in two processes. A 2-core VM
   does not always give its second core's full speed to either (its host shares the cores),
   and no parallel run can beat what two independent copies get. Capacity = the two copies'
   summed throughput over one copy's alone (in windows of --window s: alone, both, alone, the
   work a batch of 50 of the run's episodes, so that a window holds about a hundred).
   Efficiency = speed-up / capacity.
3. The paper profile of the path-planning reproduction (6 algorithms x 10 repeats x static
   and dynamic, population 50, 100 iterations): estimated from 10-iteration runs on each
   environment, or measured with --paper (`iaofc reproduce static` and `dynamic`, paper profile).

    PYTHONPATH=python:build/tuning python benchmarks/bench_tuning.py [--paper] [--iters 100]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import iaofc
from iaofc.reproduce import paths

TARGET_RUN_S = 15.0
TARGET_SPEEDUP = 1.7
TARGET_SPEEDUP_22 = 1.85  # issue 22, in a fresh process


def one_run(threads: int, iters: int, maps="static-complex", method="IAO"):
    t = time.perf_counter()
    r = iaofc.tune("table1", maps, method=method, pop_size=50, max_iter=iters, seed=0,
                   progress=False, threads=threads)
    return time.perf_counter() - t, r


def _makespan(jobs: list[float], lanes: int = 2) -> float:
    """Finish time of jobs claimed in order by whichever lane is free (the pool's schedule)."""
    end = [0.0] * lanes
    for d in jobs:
        k = end.index(min(end))
        end[k] += d
    return max(end)


def batch_problem(threads: int, rows: int):
    """The tuning run's problem (static-complex, the paper controller's space, no clearance),
    its space, and `rows` random candidates in its box (seed 0)."""
    from iaofc._core import tuning as ct
    from iaofc.tuning import ParameterSpace, TuneConfig
    from iaofc.tuning import inputs as _inputs

    space = ParameterSpace(iaofc.fuzzy.paper_controller(1), radius=0.1)
    maps, _ = _inputs.resolve_maps(["static-complex"])
    X = space.lower + np.random.default_rng(0).random((rows, space.dim)) * (space.upper - space.lower)
    prob = ct.NavigationProblem(space.native, maps, TuneConfig(threads=threads).navigation_options(clearance=False))
    return prob, space, X


def schedule_bound(iters: int) -> tuple[float, float]:
    """The 2-thread speed-up the run's batches allow, independent of the machine's load: the CPU
    time (thread_time) of every episode of the tuning run on one thread, replayed into two lanes
    with the pool's claim order; without and with IAO's guessed main step beside its
    one-candidate perturbation (guessed once the perturbation failed for 10 iterations, as the
    driver does). Pool and Python overheads are left out: a measured speed-up stays below it."""
    from iaofc import optim

    prob, space, _ = batch_problem(1, 0)
    opt = optim.Optimizer("IAO", bounds=np.column_stack([space.lower, space.upper]), pop_size=50,
                          max_iter=iters, seed=0, x0=space.encode()[None, :])
    batches = []  # (episode CPU times, whether the batch replaced an agent)
    while not opt.done:
        X = opt.ask()
        f, d = np.empty(len(X)), []
        for i in range(len(X)):
            t = time.thread_time()
            f[i] = prob.evaluate(X[i:i + 1])[0]
            d.append(time.thread_time() - t)
        before = opt.population[1].copy()
        opt.tell(f)
        batches.append((d, bool(np.any(opt.population[1] != before))))
    work = sum(sum(d) for d, _ in batches)
    plain = sum(_makespan(d) for d, _ in batches)
    guessed, it, last_success, k = 0.0, 0, -1000, 0
    while k < len(batches):
        d, changed = batches[k]
        if len(d) == 1:  # the perturbation; the next batch is the next iteration's main step
            it += 1
            if it - last_success > 10 and k + 1 < len(batches):
                guessed += _makespan(d + batches[k + 1][0])
                k += 1  # handed out from the guess
            else:
                guessed += _makespan(d)
            last_success = it if changed else last_success
        else:
            guessed += _makespan(d)
        k += 1
    return work / plain, work / guessed


def _timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def decompose(t1: float, r1, t2: float, r2) -> dict:
    """The 2-thread run's time in parts, from its TuneResult.lanes: how busy its threads were in
    the batches (the schedule and the pool), how much longer its episodes took than on one
    thread (the machine: a core slower while the other one runs), and the serial rest (the
    optimizer, the checkpoint log's hashes, Python); and the speed-up these give with cores that
    keep their speed (the episodes' time unchanged), which is what the code allows."""
    e1, e2 = sum(r1.lanes["lane_seconds"]), sum(r2.lanes["lane_seconds"])
    busy = r2.lanes["busy_fraction"]
    s1, s2 = t1 - r1.lanes["batch_seconds"], t2 - r2.lanes["batch_seconds"]
    return {"busy": busy, "slowdown": e2 / e1, "serial_1": s1, "serial_2": s2,
            "equal_cores": t1 / (e1 / (2 * busy) + s2)}


def _warm_up(threads=(1, 2)) -> None:
    # Imports, the thread pool, first-touch of the worlds: the first run in a process is
    # otherwise ~0.5 s slower and would bias whichever thread count goes first.
    for th in threads:
        iaofc.tune("table1", "static-complex", pop_size=10, max_iter=2, progress=False, threads=th)


def _child_speedup(iters: int, repeat: int) -> dict:
    """What a fresh bench_tuning process measures: best of `repeat` runs per thread count,
    the thread counts alternating so that both see the same minutes."""
    _warm_up()
    best: dict = {1: (float("inf"), None), 2: (float("inf"), None)}
    costs = set()
    for _ in range(repeat):
        for th in (1, 2):
            t, r = one_run(th, iters)
            best[th] = min(best[th], (t, r), key=lambda v: v[0])
            costs.add(r.cost)
    assert len(costs) == 1, "thread count changed the result"
    (t1, r1), (t2, r2) = best[1], best[2]
    return {"t1": t1, "t2": t2, **decompose(t1, r1, t2, r2)}


def _child_capacity(window: float) -> dict:
    """One of the two side-by-side copies: for each go line on stdin, evaluate a batch of 50
    candidates (the run's episodes, about 20 ms) on 1 thread again and again for `window` s,
    and report how many batches it finished and in how long."""
    prob, _, X = batch_problem(1, 50)
    prob.evaluate(X)  # warm up
    print("ready", flush=True)
    for _line in sys.stdin:
        t0 = time.perf_counter()
        n = 0
        while time.perf_counter() - t0 < window:
            prob.evaluate(X)
            n += 1
        print(json.dumps({"batches": n, "seconds": time.perf_counter() - t0}), flush=True)
    return {}


def _spawn(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, os.path.abspath(__file__), *args], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)


def _rounds(k: int, iters: int, repeat: int, window: float) -> None:
    print(f"{k} rounds of fresh processes (IAO tuning, pop 50 x {iters}, static-complex)")
    print("  round  1 thread  2 threads  speed-up | capacity (batches/s: alone, two copies, alone)  efficiency "
          "| busy  episodes x  equal cores | load")
    sp, cap, eff, busy, slow, eq = [], [], [], [], [], []
    for i in range(k):
        p = _spawn(["--child", "speedup", "--iters", str(iters), "--repeat", str(repeat)])
        out, _ = p.communicate()
        a = json.loads(out.strip().splitlines()[-1])
        pair = [_spawn(["--child", "capacity", "--window", str(window)]) for _ in range(2)]

        def go(qs):
            for q in qs:
                q.stdin.write("go\n")
                q.stdin.flush()
            return sum(r["batches"] / r["seconds"] for r in (json.loads(q.stdout.readline()) for q in qs))

        for q in pair:
            assert q.stdout.readline().strip() == "ready"
        # One copy alone (the other waits on its stdin, using no CPU), both, the one alone again.
        before, both, after = go(pair[:1]), go(pair), go(pair[:1])
        for q in pair:
            q.communicate()
        s = a["t1"] / a["t2"]
        c = both / ((before + after) / 2)
        sp.append(s)
        cap.append(c)
        eff.append(s / c)
        busy.append(a["busy"])
        slow.append(a["slowdown"])
        eq.append(a["equal_cores"])
        with open("/proc/loadavg") as f:
            load = f.read().split()[0]
        print(f"  {i + 1:5d}  {a['t1']:7.3f} s  {a['t2']:7.3f} s  {s:7.2f}x | {c:7.2f}x "
              f"({before:.0f}, {both:.0f}, {after:.0f} batches/s)"
              f"  {s / c:9.3f}  | {a['busy']:.3f}  {a['slowdown']:6.3f}  {a['equal_cores']:9.2f}x | {load}", flush=True)
    print(f"  median: speed-up {statistics.median(sp):.2f}x (range {min(sp):.2f}-{max(sp):.2f}), "
          f"capacity {statistics.median(cap):.2f}x (range {min(cap):.2f}-{max(cap):.2f}), "
          f"efficiency {statistics.median(eff):.3f}; target >= {TARGET_SPEEDUP_22}x: "
          f"met in {sum(v >= TARGET_SPEEDUP_22 for v in sp)} of {k} rounds; "
          f"capacity >= {TARGET_SPEEDUP_22}x in {sum(v >= TARGET_SPEEDUP_22 for v in cap)} of {k}")
    print(f"  median: threads busy in the batches {statistics.median(busy):.3f} (range {min(busy):.3f}-{max(busy):.3f}), "
          f"episodes {statistics.median(slow):.3f}x their 1-thread time on 2 threads "
          f"(range {min(slow):.3f}-{max(slow):.3f}), speed-up with cores that keep their speed "
          f"{statistics.median(eq):.2f}x (range {min(eq):.2f}-{max(eq):.2f})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--iters", type=int, default=100, help="iterations of the timed run (default 100)")
    ap.add_argument("--repeat", type=int, default=2, help="best of this many timed runs (default 2)")
    ap.add_argument("--paper", action="store_true", help="run the paper profile (takes a while)")
    ap.add_argument("--rounds", type=int, default=0,
                    help="only the speed-up beside the machine's capacity, in this many rounds of fresh processes")
    ap.add_argument("--window", type=float, default=2.0, help="seconds of each capacity window (default 2)")
    ap.add_argument("--child", choices=("speedup", "capacity"), help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child == "speedup":
        print(json.dumps(_child_speedup(a.iters, a.repeat)))
        return
    if a.child == "capacity":
        _child_capacity(a.window)
        return
    if a.rounds:
        _rounds(a.rounds, a.iters, a.repeat, a.window)
        return

    _warm_up()
    (t1, r1), (t2, r2) = [min((one_run(th, a.iters) for _ in range(a.repeat)), key=lambda v: v[0])
                          for th in (1, 2)]
    assert np.array_equal(r1.x, r2.x) and r1.cost == r2.cost, "thread count changed the result"
    eps = r2.nfev
    print(f"IAO tuning, pop 50 x {a.iters} iterations on static-complex: {r2.nfev} controllers, "
          f"cost {r2.initial_cost:.4g} -> {r2.cost:.4g}")
    print(f"  2 threads: {t2:.2f} s ({1e3 * t2 / eps:.2f} ms per controller evaluation)   "
          f"target <= {TARGET_RUN_S:.0f} s: ratio {t2 / TARGET_RUN_S:.2f} "
          f"[{'OK' if t2 <= TARGET_RUN_S else 'MISSED'}]")
    sp = t1 / t2
    print(f"  1 thread:  {t1:.2f} s   speed-up 2 vs 1 threads: {sp:.2f}x   target >= {TARGET_SPEEDUP}x "
          f"[{'OK' if sp >= TARGET_SPEEDUP else 'MISSED'}]")
    d = decompose(t1, r1, t2, r2)
    print(f"  the 2-thread run: threads busy in episodes {d['busy']:.3f} of the batches' time; its episodes took "
          f"{d['slowdown']:.3f}x their 1-thread time (the machine); serial rest {1e3 * d['serial_2']:.0f} ms "
          f"(1 thread {1e3 * d['serial_1']:.0f} ms); with cores that keep their speed: {d['equal_cores']:.2f}x")

    # The parallel loop alone: one batch of 200 candidates (random in the tuning box).
    tb = {}
    for th in (1, 2):
        prob, _, X = batch_problem(th, 200)
        tb[th] = min(_timed(lambda p=prob, x=X: p.evaluate(x)) for _ in range(3))
    print(f"  one batch of 200 candidates: 1 thread {1e3 * tb[1]:.0f} ms, 2 threads {1e3 * tb[2]:.0f} ms, "
          f"speed-up {tb[1] / tb[2]:.2f}x")

    plain, guessed = schedule_bound(a.iters)
    print(f"  schedule bound (per-episode CPU times replayed into 2 lanes, load-independent): "
          f"{plain:.2f}x without the guessed step, {guessed:.2f}x with it; target >= {TARGET_SPEEDUP_22}x "
          f"(issue 22) [{'reachable' if guessed >= TARGET_SPEEDUP_22 else 'not reachable'}]")
    with open("/proc/loadavg") as f:
        print(f"  load average {f.read().split()[0]} on {os.cpu_count()} CPUs (timed speed-ups need a quiet machine)")

    prof = paths.PROFILES["paper"]
    runs = len(prof.algorithms) * prof.repeats
    if a.paper:
        with tempfile.TemporaryDirectory() as d:
            t = time.perf_counter()
            for env in ("static", "dynamic"):
                paths.run(env, f"{d}/{env}", profile="paper", progress=True)
            print(f"paper profile (static + dynamic, {2 * runs} tuning runs + tables and figures): "
                  f"{time.perf_counter() - t:.0f} s")
        return
    est = 0.0
    for spec in paths.ENVIRONMENTS.values():
        t, _ = one_run(2, 10, list(spec["tune_maps"]))
        est += runs * t * prof.max_iter / 10
    print(f"paper profile estimate (static + dynamic, {2 * runs} runs of pop 50 x 100, from 10-iteration "
          f"runs, IAO's cost per iteration for every algorithm): {est:.0f} s (~{est / 60:.0f} min); "
          "measure with --paper")


if __name__ == "__main__":
    main()
