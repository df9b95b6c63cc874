"""Issue 20.19: numpy integers are taken wherever an int is (``threads=np.int64(2)`` was refused
where ``runs=np.int64(1)`` was accepted): one shared check, ``iaofc._checks.is_int``, and the
same results as with Python ints. Bools stay refused."""
from __future__ import annotations

import numpy as np
import pytest

from iaofc import sim
from iaofc._checks import is_int

i64, u64 = np.int64, np.uint64


def test_the_shared_check():
    assert all(is_int(v) for v in (0, 2**70, i64(2), np.int32(-1), u64(3), np.uint8(1)))
    assert not any(is_int(v) for v in (True, np.bool_(True), 2.0, np.float64(2), "2", None))


def test_run_batch_takes_numpy_threads_seeds_and_steps():
    m = sim.load_map("static-simple")
    ref = sim.run_batch(m, "table1", [0, 1], threads=2, max_steps=400)
    got = sim.run_batch(m, "table1", [i64(0), u64(1)], threads=i64(2), max_steps=i64(400))
    assert [e.cost for e in got.episodes[0][0]] == [e.cost for e in ref.episodes[0][0]]
    for bad in (True, 2.0):
        with pytest.raises(ValueError, match="threads"):
            sim.run_batch(m, "table1", [0], threads=bad, max_steps=10)


def test_episode_map_and_controller_ints():
    ref = sim.run_episode("static-simple", "table1", seed=3, max_steps=300, beams=181, sensor="laser")
    got = sim.run_episode("static-simple", "table1", seed=i64(3), max_steps=i64(300), beams=np.int32(181),
                          sensor="laser")
    assert got.cost == ref.cost
    assert sim.random_map(i64(5)).to_dict() == sim.random_map(5).to_dict()
    with pytest.raises(ValueError, match="seed"):
        sim.random_map(True)
    a = sim.run_episode("static-simple", sim.DWA(v_samples=i64(5), horizon=i64(2)), max_steps=50)
    b = sim.run_episode("static-simple", sim.DWA(v_samples=5, horizon=2.0), max_steps=50)
    assert a.cost == b.cost


def test_gym_environments_take_numpy_ints():
    from iaofc import gym as igym

    v = igym.NavigationVectorEnv(i64(2), "static-simple", threads=i64(1), max_steps=i64(20))
    w = igym.NavigationVectorEnv(2, "static-simple", threads=1, max_steps=20)
    assert np.array_equal(v.reset(seed=i64(4))[0], w.reset(seed=4)[0])
    e = igym.NavigationEnv("static-simple")
    e.reset(seed=u64(4), options={"map": i64(0)})
