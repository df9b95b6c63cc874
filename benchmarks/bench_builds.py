"""Benchmark: two builds of iaofc side by side, on the hot paths every refactor must keep fast.

Each workload runs in a fresh process per build (its own PYTHONPATH), old and new in turn, for
``--rounds`` rounds; each process reports the best of three repeats in CPU seconds of the
process (single-threaded workloads: CPU time does not depend on what else the machine runs).
Prints per workload the median of the rounds for each build, the ratio new / old (below 1:
faster) and the spread of the rounds (max / min), which says what "noise" is on this machine.

The workloads use only the API both builds have (iaofc 0.x since the house step 1): the paper
controller's native batch, episodes of the paper's robot with three rays (Table 1, DWA, APF),
BARN train worlds with the Jackal's laser and the known map's path, AO on F1, and a small IAO
tuning run, all on one thread.

    python benchmarks/bench_builds.py --old /path/to/old/python:/path/to/old/build \\
        [--new PATHS] [--rounds 5] [--only fis,episodes_rays]

``--new`` defaults to this checkout (python/ and build/dev/). Build an old commit with e.g.
``git worktree add /tmp/old <commit>`` and the dev build of docs/development.md.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

# One snippet per workload: it defines run() (the timed work) and UNIT / COUNT (what one call does).
WORKLOADS = {
    "fis": ("ns per evaluation", """
import numpy as np
from iaofc.fuzzy import paper_controller
fis = paper_controller(1)
lo, hi = np.array([i.range for i in fis.inputs]).T
X = np.random.default_rng(0).uniform(lo, hi, (20000, len(lo)))
fis.evaluate(X[:100], threads=1)
def run(): fis.evaluate(X, threads=1)
SCALE, COUNT = 1e9, len(X)
"""),
    "episodes_rays": ("us per control step", """
import iaofc.sim as sim
from iaofc.fuzzy import paper_controller
maps, fis = ["static-simple", "static-complex", "dynamic"], paper_controller(1)
def run():
    global COUNT
    COUNT = int(sim.run_batch(maps, [fis], [0, 1, 2, 3], threads=1).steps.sum())
SCALE, COUNT = 1e6, 1
"""),
    "episodes_dwa_apf": ("us per control step", """
import iaofc.sim as sim
maps = ["static-simple", "static-complex"]
def run():
    global COUNT
    COUNT = int(sim.run_batch(maps, [sim.DWA(), sim.APF()], [0, 1], threads=1).steps.sum())
SCALE, COUNT = 1e6, 1
"""),
    "episodes_barn_laser": ("us per control step", """
import iaofc.sim as sim
from iaofc.sim import barn
from iaofc.fuzzy import paper_controller
ms = [getattr(w, "map", w) for w in (barn.world(i) for i in (1, 2, 3, 4))]
fis = paper_controller(1)
def run():
    global COUNT
    COUNT = int(sim.run_batch(ms, [fis], [0], threads=1, robot="jackal", guidance="path").steps.sum())
SCALE, COUNT = 1e6, 1
"""),
    "optim_ao_f1": ("ns per evaluation", """
from iaofc import optim
from iaofc import benchmarks
f1 = benchmarks.get("F1", dim=30)
def run():
    global COUNT
    COUNT = optim.minimize(f1, method="AO", pop_size=30, max_iter=2000, seed=0).nfev
SCALE, COUNT = 1e9, 1
"""),
    "tune_iao": ("ms per candidate", """
import iaofc
def run():
    global COUNT
    r = iaofc.tune("table1", "static-complex", method="IAO", pop_size=10, max_iter=4, seed=0, threads=1,
                   progress=False)
    COUNT = r.nfev
SCALE, COUNT = 1e3, 1
"""),
}

CHILD = """
import json, sys, time
{snippet}
best = float("inf")
for _ in range(3):
    c0 = time.process_time()
    run()
    best = min(best, time.process_time() - c0)
import iaofc
print(json.dumps({{"seconds": best, "count": COUNT, "scale": SCALE, "version": iaofc.__version__,
                   "file": iaofc.__file__}}))
"""


def measure(paths: str, name: str) -> dict:
    env = {**os.environ, "PYTHONPATH": paths, "OMP_NUM_THREADS": "1"}
    code = CHILD.format(snippet=WORKLOADS[name][1])
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise SystemExit(f"{name} failed with PYTHONPATH={paths}:\n{out.stderr[-2000:]}")
    d = json.loads(out.stdout.strip().splitlines()[-1])
    d["per_unit"] = d["seconds"] / d["count"] * d["scale"]
    return d


def main(argv: list[str] | None = None) -> None:
    here = Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--old", required=True, help="PYTHONPATH of the old build (its python/ and build dir)")
    ap.add_argument("--new", default=f"{here / 'python'}{os.pathsep}{here / 'build' / 'dev'}",
                    help="PYTHONPATH of the new build (default: this checkout's python/ and build/dev)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--only", default="", help="comma-separated workloads (default: all): " + ", ".join(WORKLOADS))
    a = ap.parse_args(argv)
    names = [n for n in a.only.split(",") if n] or list(WORKLOADS)
    for n in names:
        if n not in WORKLOADS:
            raise SystemExit(f"--only: unknown workload {n!r} (workloads: {', '.join(WORKLOADS)})")
    print(f"old: {a.old}\nnew: {a.new}\nrounds: {a.rounds}, CPU seconds, best of 3 per process, one thread; "
          f"load {os.getloadavg()[0]:.2f} at the start")
    rows = []
    for n in names:
        old, new = [], []
        for _ in range(a.rounds):  # in turn, so a change of load hits both
            old.append(measure(a.old, n)["per_unit"])
            new.append(measure(a.new, n)["per_unit"])
        mo, mn = statistics.median(old), statistics.median(new)
        spread = max(max(old) / min(old), max(new) / min(new))
        rows.append((n, WORKLOADS[n][0], mo, mn, mn / mo, spread))
        print(f"{n:22s} {WORKLOADS[n][0]:22s} old {mo:10.3f}  new {mn:10.3f}  new/old {mn / mo:6.3f}  "
              f"(rounds' spread {spread:.3f})", flush=True)
    print(f"load {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
