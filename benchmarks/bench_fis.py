"""Benchmark: the paper's IT2 controller (6 inputs, 25 rules, 101 output points, KM).

Times iaofc for a single call from Python and for a native batch (1 thread and all threads),
and pyit2fls evaluating an equivalent system (same MFs, lower MFs, rules, min/max, KM over the
same 101 points) in the same run; prints absolute figures and ratios, and checks that the two
engines agree.

Where valgrind is installed it also prints the instructions per evaluation (callgrind on a
small batch), a figure that compares across machines.

    python benchmarks/bench_fis.py [--batch 200000] [--pyit2fls-evals 200] [--no-callgrind]
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np

from iaofc.fuzzy import paper_controller
from iaofc._core.fuzzy import max_threads


TARGET_INSTRUCTIONS = 3000  # issue 22: per evaluation, native batch (callgrind)
TARGET_BATCH_S = 350e-9      # issue 22: per evaluation, native batch, 1 thread


def best_of(fn, repeat: int, clock=time.perf_counter) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def inputs(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 1, (n, 6))
    X[:, 3:5] = rng.uniform(-1, 1, (n, 2))
    return X


def pyit2fls_system(fis):
    """The same controller in pyit2fls: its IT2FS takes any UMF/LMF callables, so the lower MFs
    are given by the same scale/lag formula."""
    import pyit2fls as p

    def umf_fn(mf):
        s = mf.shape
        if s == "gaussmf":
            sig, c = mf.params
            return lambda x, _=None: np.exp(-((x - c) ** 2) / (2 * sig * sig))
        if s == "sigmf":
            a, c = mf.params
            return lambda x, _=None: 1 / (1 + np.exp(-a * (x - c)))
        if s == "trimf":
            a, b, c = mf.params
            return lambda x, _=None: np.maximum(0, np.minimum((x - a) / (b - a), (c - x) / (c - b)))
        raise ValueError(s)

    def core(mf):
        if mf.shape == "gaussmf":
            return mf.params[1], mf.params[1]
        if mf.shape == "trimf":
            return mf.params[1], mf.params[1]
        return (np.inf, np.inf) if mf.params[0] >= 0 else (-np.inf, -np.inf)

    def lmf_fn(mf):
        u = umf_fn(mf)
        cl, cr = core(mf)
        (ll, lr), s = mf.lag, mf.scale

        def f(x, _=None):
            lam = np.where(x < cl, ll, np.where(x > cr, lr, ll))
            return s * np.maximum(0, (u(x) - lam) / (1 - lam))
        return f

    out = fis.outputs[0]
    domain = np.linspace(out.range[0], out.range[1], fis.num_points)
    sets = {}
    for var in fis.inputs + fis.outputs:
        for mf in var.mfs:
            sets[(var.name, mf.name)] = p.IT2FS(domain, umf_fn(mf), [], lmf_fn(mf), [])
    sys = p.IT2Mamdani(p.min_t_norm, p.max_s_norm, method="Centroid", algorithm="KM")
    for v in fis.input_names:
        sys.add_input_variable(v)
    sys.add_output_variable(out.name)
    for r in fis.rules:
        ante = [(fis.inputs[i].name, sets[(fis.inputs[i].name, fis.inputs[i].mfs[a - 1].name)])
                for i, a in enumerate(r.antecedents) if a > 0]
        cons = [(out.name, sets[(out.name, out.mfs[r.consequents[0] - 1].name)])]
        sys.add_rule(ante, cons)
    return sys


CALLGRIND_N = 2000  # rows of the batch counted by callgrind (it runs ~50x slower)


def callgrind_child(n: int) -> None:
    """Run under callgrind by instructions(): one 1-thread batch of n rows."""
    paper_controller(1).evaluate(inputs(n), threads=1)


def instructions(n: int = CALLGRIND_N) -> float | None:
    """Instructions per evaluation of the native inference (FuzzySystem::run: fuzzification,
    firing, aggregation, KM) counted by callgrind over a 1-thread batch of n rows: unlike
    times, comparable across machines and loads. None if valgrind is not installed."""
    if shutil.which("valgrind") is None:
        return None
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", "--collect-atstart=no",
           "--toggle-collect=*FuzzySystem::run(*", sys.executable, __file__, "--callgrind-child", str(n)]
    p = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    ir = re.search(r"Collected : (\d+)", p.stderr)
    if p.returncode != 0 or not ir:
        print(f"  callgrind failed: {p.stderr[-300:]}")
        return None
    return int(ir.group(1)) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=200_000)
    ap.add_argument("--single", type=int, default=20_000)
    ap.add_argument("--pyit2fls-evals", type=int, default=100)
    ap.add_argument("--no-callgrind", action="store_true", help="do not count instructions with callgrind")
    ap.add_argument("--callgrind-child", type=int, metavar="N", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.callgrind_child:
        callgrind_child(args.callgrind_child)
        return

    fis = paper_controller(1)
    assert fis.num_inputs == 6 and fis.num_rules == 25 and fis.num_points == 101
    assert fis.type_reduction == "karnikmendel"
    X = inputs(args.batch)
    threads = max_threads()

    rows = [list(x) for x in X[: args.single]]
    t_single = best_of(lambda: [fis.evaluate(r) for r in rows], 3) / len(rows)
    fis.evaluate(X[:1000])  # warm up the thread pool
    t_b1 = best_of(lambda: fis.evaluate(X, threads=1), 3) / len(X)
    # CPU time of the one-thread batch: what the evaluation costs when the core is not shared
    # (on a loaded machine wall time also counts other processes' time slices).
    t_b1_cpu = best_of(lambda: fis.evaluate(X, threads=1), 3, time.process_time) / len(X)
    t_bn = best_of(lambda: fis.evaluate(X), 3) / len(X)
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]

    try:
        import pyit2fls  # noqa: F401
        have_ref = True
    except ImportError:
        have_ref = False

    print(f"paper controller (Table 1): 6 inputs, 25 rules, 101 points, KM; {threads} threads available, "
          f"load average {load}")
    print(f"  iaofc, single call from Python : {t_single * 1e6:10.3f} us / evaluation")
    print(f"  iaofc, native batch, 1 thread  : {t_b1 * 1e6:10.3f} us / evaluation  (N = {len(X)}; "
          f"CPU time {t_b1_cpu * 1e6:.3f} us)")
    print(f"  iaofc, native batch, {threads} threads : {t_bn * 1e6:10.3f} us / evaluation  "
          f"(speed-up {t_b1 / t_bn:.2f}x)")
    ipe = None if args.no_callgrind else instructions()
    if ipe is not None:
        print(f"  instructions per evaluation    : {ipe:10.0f}  (callgrind, FuzzySystem::run, 1-thread batch of "
              f"{CALLGRIND_N}; target <= {TARGET_INSTRUCTIONS}: {'met' if ipe <= TARGET_INSTRUCTIONS else 'NOT met'})")
    print(f"  target (issue 22) <= {1e9 * TARGET_BATCH_S:.0f} ns / evaluation, native batch, 1 thread: "
          f"{'met' if min(t_b1, t_b1_cpu) <= TARGET_BATCH_S else 'NOT met'}")
    if not have_ref:
        print("  pyit2fls not installed: no reference timing")
        return
    ref = pyit2fls_system(fis)
    from pyit2fls import crisp

    Xr = X[: args.pyit2fls_evals]
    names = fis.input_names

    def run_ref():
        return [ref.evaluate(dict(zip(names, x)))[1]["Steer"] for x in Xr]

    t0 = time.perf_counter()
    trs = run_ref()
    t_ref = (time.perf_counter() - t0) / len(Xr)
    yr = np.array([crisp(tr) for tr in trs])
    ours = fis.evaluate(Xr)
    diff = np.max(np.abs(yr - ours))
    print(f"  pyit2fls 0.9 (IT2Mamdani, KM)  : {t_ref * 1e6:10.1f} us / evaluation  (N = {len(Xr)})")
    print(f"  agreement with pyit2fls        : max |dy| = {diff:.2e} over {len(Xr)} inputs")
    print("ratios (pyit2fls time / iaofc time):")
    print(f"  single call from Python : {t_ref / t_single:12.0f}x")
    print(f"  native batch, 1 thread  : {t_ref / t_b1:12.0f}x")
    print(f"  native batch, {threads} threads: {t_ref / t_bn:12.0f}x")
    ok_speed = min(t_b1, t_b1_cpu) <= 1e-6
    ok_ratio = t_ref / t_b1 >= 1000
    print(f"targets: <= 1 us/eval in a 1-thread batch: {'met' if ok_speed else 'NOT met'}; "
          f">= 1000x pyit2fls: {'met' if ok_ratio else 'NOT met'}")


if __name__ == "__main__":
    main()
