"""The optimizers' results pinned bit for bit (x, fun and history hashed), recorded with the build
of ca77914 (whose optimizers are cc4e4a2's) before issue 22's vector kernels (Philox on AVX2 lanes, batched normals, the
update's target clones): a change that moves any result, on one or two threads, fails here.
``scripts/optim_result_hashes.py`` compares two builds over many more cases.

Regenerate (only for a deliberate change of results): ``python tests/python/test_optim_pinned.py``.
"""
from __future__ import annotations

import hashlib
import sys

import numpy as np
import pytest

from iaofc import benchmarks, optim

METHODS = ["AO", "IAO", "GWO", "PSO", "WOA", "DE", "AO+spiral", "AO+danger", "AO+OBL"]


def _digest(method: str) -> str:
    h = hashlib.sha256()
    # F1 and F10 at D = 30 (the Levy step's full blocks), F1 at D = 7 and 33 (the vector loops' tails)
    for name, dim in (("F1", 30), ("F10", 30), ("F1", 7), ("F1", 33)):
        for opts in ([{}, {"variant": "equations"}] if method in ("AO", "IAO") else [{}]):
            r = optim.minimize(benchmarks.get(name, dim=dim), method=method, pop_size=13, max_iter=40, seed=5, **opts)
            for a in (r.x, [r.fun], r.history):
                h.update(np.ascontiguousarray(np.asarray(a, dtype=np.float64)).tobytes())
    return h.hexdigest()[:16]


RECORDED = {
    'AO': '2a5e512925eaccd3',
    'IAO': 'd2e92ee975160a6f',
    'GWO': '0c6bab28ed77c8d1',
    'PSO': 'd5cdceef682feef7',
    'WOA': '1c481640ff94db58',
    'DE': '2572cc8f89b483bb',
    'AO+spiral': 'f6331f3589775722',
    'AO+danger': '3478cd629cde8699',
    'AO+OBL': 'c80f4d5e2b86bd62',
}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("threads", [1, 2])
def test_results_are_pinned(method, threads):
    before = optim.num_threads()
    optim.set_num_threads(threads)
    try:
        assert _digest(method) == RECORDED[method]
    finally:
        optim.set_num_threads(before)


if __name__ == "__main__":
    for m in (sys.argv[1:] or METHODS):
        print(f"    {m!r}: {_digest(m)!r},")
