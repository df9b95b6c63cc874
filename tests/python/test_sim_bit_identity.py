"""Bit-identity of the simulator's existing defaults across refactors (issue 21's house step).

Each fixture runs episodes with traces and hashes every result and trace array (bytes of
float64, so one flipped bit changes the hash). The hashes below were recorded on main before
the Sensor / Robot seams and the Jackal body / drive went in; a change of any default's
behaviour fails here. Regenerate only for an intended change of behaviour:

    PYTHONPATH=python:build/dev python tests/python/test_sim_bit_identity.py
"""
from __future__ import annotations

import hashlib
import sys

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc.fuzzy import paper_controller

def _h(*parts) -> str:
    m = hashlib.sha256()
    for p in parts:
        if isinstance(p, np.ndarray):
            m.update(str(p.dtype).encode() + str(p.shape).encode())
            m.update(np.ascontiguousarray(p).tobytes())
        else:
            m.update(repr(p).encode())
    return m.hexdigest()[:16]


_RESULT = ("outcome", "steps", "time", "path_length", "cost", "min_clearance", "mean_clearance",
           "heading_smoothness", "omega_smoothness", "final_distance")


def _episode_hash(e) -> str:
    parts = [getattr(e, k) for k in _RESULT] + [tuple(e.final_pose)]
    if e.trace is not None:
        for k in sorted(e.trace):
            parts += [k, np.asarray(e.trace[k])]
    return _h(*parts)


def _batch_hash(maps, controllers, seeds, **opts) -> str:
    r = sim.run_batch(maps, controllers, seeds, threads=2, trace=True, **opts)
    return _h(*[_episode_hash(r[c, m, s]) for c in range(r.shape[0]) for m in range(r.shape[1])
                for s in range(r.shape[2])])


def _controllers():
    return [sim.FuzzyController(paper_controller(1)), sim.FuzzyController(paper_controller(1), type1=True),
            sim.DWA(), sim.APF()]


def _vector_env_hash(**opts) -> str:
    from iaofc.sim.vector_env import VectorStepper, resolve_maps

    vs = VectorStepper(resolve_maps(sim.builtin_maps()[:3]), 4, threads=2, **opts)
    rng = np.random.default_rng(5)
    parts = [vs.reset(seeds=np.arange(4, dtype=np.uint64)).copy()]
    for _ in range(120):
        vs.step(rng.uniform(-1, 1, (4, 2)).astype(np.float32))
        parts += [vs.obs.copy(), vs.reward.copy(), vs.terminated.copy(), vs.truncated.copy(), vs.metrics.copy()]
    return _h(*parts)


# The run fields the BARN hashes were recorded with (later fields, e.g. metric_4ot and phase, are
# derived or new and not part of the recorded behaviour).
_BARN_FIELDS = ("world", "run", "seed", "outcome", "time", "metric", "path_length", "min_clearance",
                "optimal_time", "steps")


def _barn_hash(controller: str, worlds=(0, 150, 299), runs: int = 2, **conditions) -> str:
    from iaofc.sim import barn

    # The protocol as it was recorded (the 'jackal' preset with the known map's path) unless given.
    kw = conditions or {"robot": "jackal", "guidance": "path"}
    res = barn.evaluate(barn.controller(controller), worlds=list(worlds), runs=runs, threads=2, progress=False, **kw)
    return _h(*[tuple(sorted((k, run[k]) for k in _BARN_FIELDS
                             if not isinstance(run[k], float) or run[k] == run[k])) for run in res.runs])


def _tuned_options() -> dict:
    from iaofc.sim import barn

    return {"robot": barn.DEFAULT_ROBOT, "guidance": barn.DEFAULT_GUIDANCE, **barn.tuned_options("tuned")}


FIXTURES = {
    "static_maps_controllers": lambda: _batch_hash(sim.builtin_maps()[:4], _controllers(), [0, 1]),
    "noise_dropout": lambda: _batch_hash(sim.builtin_maps()[:2], _controllers()[:1], [3], noise_sigma=0.02,
                                         dropout=0.05),
    "dynamic_map": lambda: _batch_hash([sim.random_map(7, num_dynamic=3)], _controllers(), [0]),
    "laser_paper": lambda: _batch_hash(sim.builtin_maps()[:2], _controllers(), [0], sensor="laser", beams=181,
                                       noise_sigma=0.01, trace_scan=True),
    "accel_limits": lambda: _batch_hash(sim.builtin_maps()[:2], _controllers()[:3], [0], v_accel=40.0,
                                        omega_accel=8.0),
    "vector_env_rays": lambda: _vector_env_hash(),
    "vector_env_laser": lambda: _vector_env_hash(laser={"beams": 90}, include_scan=True),
    "barn_table1": lambda: _barn_hash("table1"),
    "barn_dwa": lambda: _barn_hash("dwa"),
    "barn_apf": lambda: _barn_hash("apf"),
    # The challenge's conditions (recorded when they became the protocol's defaults; the shipped
    # tuned controller was tuned under them, so `reproduce barn` regenerating it depends on this).
    "barn_challenge_table1": lambda: _barn_hash("table1", robot="jackal_challenge", guidance="costmap"),
    # The defaults from 2026-12-24 (the skid's drift) and the shipped tuned controller with its
    # options (the shield on): `reproduce barn` regenerating it depends on these episodes.
    "barn_skid_table1": lambda: _barn_hash("table1", robot="jackal_challenge_skid", guidance="costmap"),
    "barn_skid_tuned": lambda: _barn_hash("tuned", **_tuned_options()),
    # move_base, the calibrated baseline (its results moved once unnoticed: pinned since).
    "barn_skid_move_base": lambda: _barn_hash("move_base", worlds=(0, 150), runs=1, robot="jackal_challenge_skid",
                                              guidance="costmap"),
}

RECORDED = {
    'accel_limits': 'a08209eb43b2d6d6',
    'barn_apf': 'bf43024b7fd3ebf2',
    'barn_challenge_table1': '809733f5a0636003',
    'barn_dwa': '841105df77996e8e',
    'barn_skid_move_base': 'b0854083a19f7f9c',
    'barn_skid_table1': '68f46c159a7c0c75',
    'barn_skid_tuned': 'f7d1bad6a2687abe',
    'barn_table1': '7bd59ecabc49ead4',
    'dynamic_map': '78384838fd4cc97d',
    'laser_paper': '1ec6d4add0489cb5',
    'noise_dropout': '29a3856cc9a2a36d',
    'static_maps_controllers': '204787c7cf944360',
    'vector_env_laser': '951489814447902d',
    'vector_env_rays': 'd4578e5c6d84d7cd',
}


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_fixture_hash(name):
    if name not in RECORDED:
        pytest.skip("no recorded hash")
    if name.startswith("barn_"):
        pytest.importorskip("iaofc.sim.barn")
    assert FIXTURES[name]() == RECORDED[name]


if __name__ == "__main__":
    out = {k: FIXTURES[k]() for k in sorted(FIXTURES) if len(sys.argv) < 2 or k in sys.argv[1:]}
    for k, v in out.items():
        print(f"    {k!r}: {v!r},")
