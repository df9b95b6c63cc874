"""Speed of iaofc.optim, against named references.

1. Overhead per evaluation: AO on F1 (D = 30, N = 30, T = 500) with iaofc (native
   problem; and a Python callable, per point and vectorized) against mealpy's
   OriginalAO in the same run, and IAO native. Targets (issue 22): <= 250 ns per evaluation,
   >= 400x faster than mealpy. Where valgrind is installed, also the instructions per
   evaluation of the native driver (callgrind on a 100-iteration run), which compare across
   machines.
2. Speed-up of 2 threads over 1 on an expensive native objective (F-function with
   the artificial cost knob, cost=k repeats the kernel k times).
3. With --paper: wall time of the full Tables 4-6 reproduction (paper profile:
   6 algorithms x 23 functions x 30 runs x 500 iterations, plus the shifted F1-F13),
   target <= 120 s on 2 cores.

    PYTHONPATH=python:build/optim python benchmarks/bench_optim.py [--paper] [--repeat 3]
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from iaofc import benchmarks, optim

D, N, T = 30, 30, 500
CALLGRIND_T = 100  # iterations of the run counted by callgrind (it runs ~50x slower)
TARGET_NS = 250.0  # issue 22: optimizer overhead per evaluation, AO and IAO on F1, D = 30


def best_of(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def overhead(repeat: int, callgrind: bool = True) -> None:
    f1 = benchmarks.get("F1", dim=D)
    t_nat, r = best_of(lambda: optim.minimize(f1, method="AO", pop_size=N, max_iter=T, seed=0), repeat)
    nfev = r.nfev
    t_py, rp = best_of(lambda: optim.minimize(lambda x: float(np.dot(x, x)), f1.bounds, method="AO",
                                             pop_size=N, max_iter=T, seed=0), repeat)
    t_vec, _ = best_of(lambda: optim.minimize(optim.vectorized(lambda X: np.einsum("ij,ij->i", X, X)), f1.bounds,
                                             method="AO", pop_size=N, max_iter=T, seed=0), repeat)
    print(f"AO on F1, D={D}, N={N}, T={T}: iaofc uses {nfev} evaluations")
    print(f"  iaofc native problem      {t_nat * 1e3:8.1f} ms  {t_nat / nfev * 1e6:7.3f} us/eval  best {r.fun:.3e}")
    t_iao, ri = best_of(lambda: optim.minimize(f1, method="IAO", pop_size=N, max_iter=T, seed=0), repeat)
    print(f"  iaofc native, IAO         {t_iao * 1e3:8.1f} ms  {t_iao / ri.nfev * 1e6:7.3f} us/eval  best {ri.fun:.3e}")
    for name, t, n in (("AO", t_nat, nfev), ("IAO", t_iao, ri.nfev)):
        ns = 1e9 * t / n
        print(f"  {name} overhead {ns:.0f} ns/eval: target <= {TARGET_NS:.0f} ns "
              f"[{'OK' if ns <= TARGET_NS else 'MISSED'}]")
    if callgrind:
        for name in ("AO", "IAO"):
            ipe = instructions(name)
            if ipe is None:
                print("  instructions per evaluation: valgrind not installed, skipped")
                break
            print(f"  {name}: {ipe:.0f} instructions per evaluation (callgrind, native driver, "
                  f"T = {CALLGRIND_T}, 1 thread)")
    print(f"  iaofc Python callable     {t_py * 1e3:8.1f} ms  {t_py / nfev * 1e6:7.3f} us/eval")
    print(f"  iaofc vectorized callable {t_vec * 1e3:8.1f} ms  {t_vec / nfev * 1e6:7.3f} us/eval")
    try:
        from mealpy import AO, FloatVar
    except ImportError:
        print("  mealpy not installed: skipped")
        return
    calls = [0]

    def sphere(x):
        calls[0] += 1
        return float(np.sum(x ** 2))

    def mealpy_run():
        calls[0] = 0
        problem = {"obj_func": sphere, "bounds": FloatVar(lb=[-100.0] * D, ub=[100.0] * D), "minmax": "min",
                   "log_to": None}
        return AO.OriginalAO(epoch=T, pop_size=N).solve(problem, seed=0)

    t_m, g = best_of(mealpy_run, repeat)
    m_evals = calls[0]
    print(f"  mealpy OriginalAO         {t_m * 1e3:8.1f} ms  {t_m / m_evals * 1e6:7.3f} us/eval  best "
          f"{g.target.fitness:.3e} ({m_evals} evaluations)")
    ratio = (t_m / m_evals) / (t_nat / nfev)
    print(f"  per-evaluation ratio mealpy / iaofc native: {ratio:.0f}x (target >= 400x)"
          f"; Python callable: {(t_m / m_evals) / (t_py / nfev):.1f}x")


def callgrind_child(method: str) -> None:
    """Run under callgrind by instructions(): one short run on one thread, its nfev printed."""
    optim.set_num_threads(1)
    r = optim.minimize(benchmarks.get("F1", dim=D), method=method, pop_size=N, max_iter=CALLGRIND_T, seed=0)
    print(f"nfev {r.nfev}")


def instructions(method: str) -> float | None:
    """Instructions per evaluation inside the native driver (run_iterations: the update, the
    random numbers, clipping, F1 itself), counted by callgrind on a short run: a figure that,
    unlike times, compares across machines and loads. None if valgrind is not installed."""
    if shutil.which("valgrind") is None:
        return None
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", "--collect-atstart=no",
           "--toggle-collect=*run_iterations*", sys.executable, __file__, "--callgrind-child", method]
    p = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    ir = re.search(r"Collected : (\d+)", p.stderr)
    nfev = re.search(r"nfev (\d+)", p.stdout)
    if p.returncode != 0 or not ir or not nfev:
        print(f"  callgrind failed: {p.stderr[-300:]}")
        return None
    return int(ir.group(1)) / int(nfev.group(1))


def speedup(repeat: int, cost: int) -> None:
    f = benchmarks.get("F10", dim=30, cost=cost)
    res = {}
    for n in (1, 2):
        optim.set_num_threads(n)
        res[n] = best_of(lambda: optim.minimize(f, method="IAO", pop_size=60, max_iter=60, seed=1), repeat)
    optim.set_num_threads(2)
    assert res[1][1].fun == res[2][1].fun and np.array_equal(res[1][1].x, res[2][1].x)
    t1, t2 = res[1][0], res[2][0]
    print(f"IAO on F10 (D=30, cost={cost}, N=60, T=60, {res[1][1].nfev} evaluations): "
          f"1 thread {t1:.3f} s, 2 threads {t2:.3f} s, speed-up {t1 / t2:.2f}x (identical results)")
    m = {}
    for n in (1, 2):
        optim.set_num_threads(n)
        m[n] = best_of(lambda: optim.run_many(benchmarks.get("F5"), "IAO", runs=8, max_iter=T), repeat)
    optim.set_num_threads(2)
    assert np.array_equal(m[1][1]["fun"], m[2][1]["fun"])
    print(f"run_many IAO on F5 (8 runs x {T} iterations): 1 thread {m[1][0]:.3f} s, 2 threads {m[2][0]:.3f} s, "
          f"speed-up {m[1][0] / m[2][0]:.2f}x (identical results)")


def paper_profile() -> None:
    from iaofc.reproduce import benchmarks as rb

    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        rb.run(d, profile="paper", progress=False)
        dt = time.perf_counter() - t
    print(f"Tables 4-6 reproduction, paper profile (6 algorithms x 23 functions x 30 runs x 500 iterations "
          f"+ shifted F1-F13) on {optim.num_threads()} threads: {dt:.1f} s (target <= 120 s)")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--paper", action="store_true", help="also time the full paper-profile reproduction")
    p.add_argument("--repeat", type=int, default=3, help="best of this many repetitions")
    p.add_argument("--cost", type=int, default=200, help="cost knob of the speed-up objective")
    p.add_argument("--no-callgrind", action="store_true", help="do not count instructions with callgrind")
    p.add_argument("--callgrind-child", metavar="METHOD", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.callgrind_child:
        callgrind_child(a.callgrind_child)
        return

    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} (other processes distort the "
          f"timings, the 2-thread ones most), OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY', 'unset')}")
    overhead(a.repeat, not a.no_callgrind)
    speedup(a.repeat, a.cost)
    if a.paper:
        paper_profile()


if __name__ == "__main__":
    main()
