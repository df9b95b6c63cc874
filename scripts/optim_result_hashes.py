"""Hashes of optimizer results, one line per run: compare two builds for bit-identical results.

Run it with each build on the same machine and diff the outputs (the hashes cover x, fun and the
history of each run; libm's functions enter the results, so compare on one machine):

    PYTHONPATH=python:build/old python scripts/optim_result_hashes.py > old.txt
    PYTHONPATH=python:build/dev python scripts/optim_result_hashes.py > new.txt
    diff old.txt new.txt

Covered: AO, IAO, GWO, PSO, WOA, DE and the three AO ablations on seven functions, two seeds, both AO
variants; run_many; AO and IAO over several dimensions (odd ones and vector-loop tails); one and two
threads.
"""
from __future__ import annotations

import hashlib

import numpy as np

from iaofc import benchmarks, optim

METHODS = ["AO", "IAO", "GWO", "PSO", "WOA", "DE", "AO+spiral", "AO+danger", "AO+OBL"]
FUNCTIONS = ["F1", "F5", "F9", "F10", "F12", "F15", "F21"]


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=np.float64)).tobytes())
    return h.hexdigest()[:16]


def main() -> None:
    for threads in (1, 2):
        optim.set_num_threads(threads)
        for method in METHODS:
            for name in FUNCTIONS:
                f = benchmarks.get(name)
                for seed in (0, 7):
                    variants = [{}, {"variant": "equations"}] if method in ("AO", "IAO") else [{}]
                    for opts in variants:
                        r = optim.minimize(f, method=method, pop_size=30, max_iter=120, seed=seed, **opts)
                        print(threads, method, name, seed, opts, digest(r.x, [r.fun], r.history), r.nfev)
        for method in ("AO", "IAO"):
            m = optim.run_many(benchmarks.get("F5"), method, runs=4, max_iter=60, seed=3)
            print(threads, "run_many", method, digest(m["fun"], m["x"], m["history"]))
        for dim in (1, 3, 7, 30, 33):
            for method in ("AO", "IAO"):
                r = optim.minimize(benchmarks.get("F1", dim=dim), method=method, pop_size=13, max_iter=80, seed=5)
                print(threads, f"D{dim}", method, digest(r.x, [r.fun], r.history))


if __name__ == "__main__":
    main()
