"""The thread-safety contract of docs/threads.md, exercised with real Python threads: objects
that may be shared are shared (and give the serial results), mutation during a GIL-released
batch never aborts or gives NaN, and objects that must not be shared refuse a second user
with RuntimeError instead of racing."""
from __future__ import annotations

import threading

import numpy as np
import pytest

import iaofc
from iaofc import optim, sim
from iaofc.fuzzy import paper_controller

N_THREADS = 6


def _in_threads(fn, n=N_THREADS):
    """Run fn(k) in n threads started together; return results, re-raise the first error."""
    out, errors = [None] * n, []
    barrier = threading.Barrier(n)

    def body(k):
        try:
            barrier.wait()
            out[k] = fn(k)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    ts = [threading.Thread(target=body, args=(k,)) for k in range(n)]
    for t in ts:
        t.start()
    for t in ts:
        t.join(60)
    assert not any(t.is_alive() for t in ts), "a thread hung"
    if errors:
        raise errors[0]
    return out


@pytest.mark.parametrize("make", [lambda: sim.DWA(), lambda: sim.APF(),
                                  lambda: sim.FuzzyController(paper_controller(1))],
                         ids=["DWA", "APF", "FuzzyController"])
def test_one_controller_shared_by_threads_gives_the_serial_costs(make):
    ctrl = make()
    seeds = list(range(N_THREADS))
    opts = dict(max_steps=120, noise_sigma=0.02)
    serial = [sim.run_episode("static-simple", ctrl, seed=s, **opts).cost for s in seeds]
    # each thread runs two episodes on the same object, interleaved with the others
    got = _in_threads(lambda k: [sim.run_episode("static-simple", ctrl, seed=seeds[k], **opts).cost
                                 for _ in range(2)])
    for k, (a, b) in enumerate(got):
        assert a == serial[k] and b == serial[k]
    # and the object itself was not changed: a fresh one gives the same again
    assert sim.run_episode("static-simple", make(), seed=0, **opts).cost == serial[0]


def test_dwa_with_the_laser_shared_by_threads_gives_the_serial_costs():
    # The Jackal's laser: DWA's per-command nearest-point lists live in each episode's clone.
    from iaofc.sim import barn

    world = barn.world(1)  # a train world
    dwa = sim.DWA()
    opts = dict(robot="jackal", guidance="path", max_steps=150, noise_sigma=0.01)

    def run(seed):
        m = sim.run_episode(world, dwa, seed=seed, **opts).metrics()
        del m["compute_time_per_step"]  # wall time, not a result
        return m

    serial = [run(s) for s in range(N_THREADS)]
    assert _in_threads(run) == serial
    assert len({m["path_length"] for m in serial}) > 1  # the seeds' noise gives different runs


def test_move_base_shared_by_threads_gives_the_serial_runs():
    # move_base keeps its costmap, plan and recovery state in each episode's clone.
    from iaofc.sim import barn

    world = barn.world(1)  # a train world
    mb = barn.controller("move_base")
    opts = dict(barn.protocol_options(), max_steps=80)  # the challenge's conditions, 4 s

    def run(seed):
        m = sim.run_episode(world, mb, seed=seed, **opts).metrics()
        del m["compute_time_per_step"]  # wall time, not a result
        return m

    serial = [run(s) for s in range(N_THREADS)]
    assert _in_threads(run) == serial
    assert len({m["path_length"] for m in serial}) > 1  # the seeds' noise gives different runs


def _rows(fis, n, seed=0):
    rng = np.random.default_rng(seed)
    lo = np.array([v.range[0] for v in fis.inputs])
    hi = np.array([v.range[1] for v in fis.inputs])
    return lo + (hi - lo) * rng.random((n, fis.num_inputs))


def test_shared_system_evaluated_by_threads_gives_the_serial_values():
    fis = paper_controller(7)
    X = _rows(fis, 3000)
    want = fis.evaluate(X, threads=1)
    singles = [fis.evaluate(X[k]) for k in range(N_THREADS)]
    got = _in_threads(lambda k: (fis.evaluate(X, threads=2), fis.evaluate(X[k])))
    for k, (batch, single) in enumerate(got):
        np.testing.assert_array_equal(batch, want)
        assert single == singles[k]


def test_mutating_a_system_during_batches_never_aborts_or_gives_nan():
    # Used to abort the interpreter (an exception escaping the OpenMP region) or give NaN.
    fis = paper_controller(1)
    X = _rows(fis, 6000, seed=1)
    lo, hi = fis.outputs[0].range
    a = fis.evaluate(X)
    stop = threading.Event()

    def mutate():
        k = 0
        while not stop.is_set():
            fis.num_points = 101 + (k % 7) * 50
            mf = fis.outputs[0].mfs[0]
            p = list(mf.params)
            p[0] *= 1.0 + 0.01 * ((k % 5) - 2)
            fis.set_mf("Steer", 0, p)
            k += 1

    m = threading.Thread(target=mutate)
    m.start()
    try:
        results = _in_threads(lambda k: [fis.evaluate(X) for _ in range(3)] + [fis.evaluate(X[k]) for k in range(50)],
                              n=3)
    finally:
        stop.set()
        m.join()
    for r in results:
        for y in r:
            y = np.asarray(y)
            assert np.isfinite(y).all() and (y >= lo).all() and (y <= hi).all()
    assert a.shape == (len(X),)


def test_a_batch_evaluates_one_state_of_the_system():
    # A native batch call copies the system first: rows of one call agree with one state.
    fis = paper_controller(1)
    X = _rows(fis, 2000, seed=2)
    states = []
    for n in (101, 301):
        fis.num_points = n
        states.append(fis.evaluate(X))
    assert not np.array_equal(states[0], states[1])
    stop = threading.Event()

    def flip():
        k = 0
        while not stop.is_set():
            fis.num_points = (101, 301)[k % 2]
            k += 1

    t = threading.Thread(target=flip)
    t.start()
    try:
        outs = [fis.evaluate(X, threads=2) for _ in range(15)]  # one native call each
    finally:
        stop.set()
        t.join()
    for y in outs:
        assert any(np.array_equal(y, s) for s in states)


def test_tuning_run_refuses_a_second_thread():
    from iaofc._core import tuning as _ct
    from iaofc.tuning import ParameterSpace

    space = ParameterSpace(paper_controller(1), radius=0.1)
    o = _ct.NavigationOptions()
    o.episode = sim.episode.episode_options(0, max_steps=2000, goal_tolerance=10.0)
    o.seeds, o.threads = [0], 1
    prob = _ct.NavigationProblem(space.native, [sim.load_map("static-complex").native], o)
    run = _ct.TuningRun(prob, "IAO", 10, 3, 1)
    running, finished, seen = threading.Event(), threading.Event(), {"refused": [], "read": 0}

    def reader():
        running.wait()
        while not finished.is_set():
            try:
                _ = (run.best_f, run.history)
                seen["read"] += 1
            except RuntimeError as e:
                seen["refused"].append(str(e))

    t = threading.Thread(target=reader)
    t.start()
    running.set()
    run.step(3)  # the reader gets the GIL while this runs natively
    finished.set()
    t.join()
    assert seen["refused"] and all("TuningRun: in use by another thread" in e for e in seen["refused"])
    assert run.iterations == 3


def test_algorithm_run_refuses_ask_from_another_thread():
    f = iaofc.benchmarks.get("F5", dim=30)
    algo = optim.Optimizer("IAO", problem=f, pop_size=40, max_iter=400, seed=0)._algo \
        if hasattr(optim.Optimizer, "_algo") else None
    if algo is None:
        from iaofc._core import optim as _co
        algo = _co.make_algorithm("IAO", f.lower, f.upper, 40, 400, -1, 0, 0, {})
    go = threading.Event()
    errors = []

    def asker():
        go.wait()
        while not algo_done[0]:
            try:
                algo.ask()
            except RuntimeError as e:
                errors.append(str(e))
                return

    algo_done = [False]
    t = threading.Thread(target=asker)
    t.start()
    go.set()
    algo.run(f, 400)
    algo_done[0] = True
    t.join()
    assert errors and "in use by another thread" in errors[0]


def test_run_many_and_minimize_from_threads_are_independent():
    f = iaofc.benchmarks.get("F9", dim=10)
    want = optim.minimize(f, method="IAO", pop_size=10, max_iter=30, seed=4).fun
    got = _in_threads(lambda k: optim.minimize(f, method="IAO", pop_size=10, max_iter=30, seed=4).fun, n=4)
    assert got == [want] * 4


def test_tune_from_threads_gives_the_serial_result():
    kw = dict(pop_size=4, max_iter=2, seed=5, progress=False, threads=1)
    want = iaofc.tune(paper_controller(1), ["static-simple"], **kw).cost
    got = _in_threads(lambda k: iaofc.tune(paper_controller(1), ["static-simple"], **kw).cost, n=3)
    assert got == [want] * 3


# Issue 20.9: one environment used by two threads at once crashed (a step's native state reset
# under it). Every environment call now refuses while another is running on the same object.
_BUSY = "is in use by another thread"


@pytest.mark.parametrize("vector", [False, True], ids=["NavigationEnv", "NavigationVectorEnv"])
def test_an_environment_refuses_a_reset_during_a_step(vector):
    # Deterministic overlap: the reward callable runs inside step() and waits there until the
    # other thread has tried its reset.
    from iaofc import gym as igym

    tried, results = threading.Event(), []
    name = "NavigationVectorEnv" if vector else "NavigationEnv"

    def reward(batch):
        tried.wait(10)
        return np.zeros(len(batch["reward"]))

    env = igym.NavigationVectorEnv(2, reward=reward) if vector else igym.NavigationEnv(reward=reward)
    env.reset(seed=0)
    action = np.zeros((2, 2) if vector else 2, np.float32)

    def other():
        for call in (lambda: env.reset(seed=1), lambda: env.step(action), env.close):
            try:
                call()
                results.append("ran")
            except RuntimeError as e:
                results.append(str(e))
        tried.set()

    t = threading.Thread(target=other)
    stepping = threading.Thread(target=lambda: env.step(action))
    stepping.start()
    while not env._in_use.locked():  # the step has begun
        pass
    t.start()
    t.join(20)
    stepping.join(20)
    assert len(results) == 3 and all(r.startswith(f"{name} {_BUSY}") for r in results), results
    env.reset(seed=2)  # usable again once the step is over
    env.step(action)


# Fresh environments over several worlds: a reset to a world not yet built while a step ran
# crashed within the first few calls (the step used the world slot the reset had just switched to).
_HAMMER = """
import sys, threading
import numpy as np
from iaofc import gym as igym
from iaofc.sim import barn

sys.setswitchinterval(1e-5)  # many switches between the threads' Python parts
vector = sys.argv[1] == "vector"
worlds = [barn.world(i) for i in (0, 6, 12, 18)]
counts = {"ran": 0, "refused": 0}
bad = []

def body(env, action, k):
    for i in range(100):
        try:
            env.step(action) if k == 0 else env.reset(seed=i)
            counts["ran"] += 1
        except RuntimeError as e:
            if "is in use by another thread" in str(e):
                counts["refused"] += 1
            elif "call reset() first" in str(e):  # the single env after an episode's end
                counts["ran"] += 1
            else:
                bad.append(repr(e))

for _ in range(15):
    env = (igym.NavigationVectorEnv(4, worlds, robot="jackal") if vector
           else igym.NavigationEnv(worlds, robot="jackal"))
    env.reset(seed=0)
    action = np.full((4, 2) if vector else 2, 0.3, np.float32)
    threads = [threading.Thread(target=body, args=(env, action, k)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
print(counts["ran"] + counts["refused"], bad)
"""


@pytest.mark.parametrize("vector", [False, True], ids=["NavigationEnv", "NavigationVectorEnv"])
def test_stepping_and_resetting_from_two_threads_never_crashes(vector):
    # In a child process, so that a crash (it was a segfault) fails this test alone.
    import os
    import subprocess
    import sys

    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    r = subprocess.run([sys.executable, "-c", _HAMMER, "vector" if vector else "single"], capture_output=True,
                       text=True, timeout=300, env=env)
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    assert r.stdout.split(maxsplit=1) == ["3000", "[]\n"]  # every call ran or was refused


def test_native_vector_env_refuses_a_second_thread():
    # The native object behind both environments (and iaofc.sim.PolicyController's episodes):
    # while a step runs natively (GIL released), reset, step and the readers are refused.
    from iaofc.sim.vector_env import VectorStepper, resolve_maps

    s = VectorStepper(resolve_maps("static-complex"), 64, sensor="laser", beams=20000, threads=1)
    s.reset(seeds=np.arange(64))
    actions = np.zeros((64, 2), np.float32)
    done, refused, other = threading.Event(), [], []

    def step():
        for _ in range(3):
            s.step(actions)
        done.set()

    t = threading.Thread(target=step)
    t.start()
    while not done.is_set():
        for call in (lambda: s.reset([0]), lambda: s.step(actions), lambda: s.pose(0), s.episodes):
            try:
                call()
            except RuntimeError as e:
                (refused if "VectorEnv: in use by another thread" in str(e) else other).append(e)
    t.join()
    assert refused and not other
    s.step(actions)  # free again


def test_navigation_problem_lane_use_read_while_batches_run():
    # lane_use() from another thread waits for the running batch (the problem's lock): every
    # snapshot is between batches, so its counts only grow and its lanes fit in its batches' time.
    from iaofc._core import tuning as _ct
    from iaofc.tuning import ParameterSpace

    space = ParameterSpace(paper_controller(1), radius=0.1)
    o = _ct.NavigationOptions()
    o.episode = sim.episode.episode_options(0, max_steps=300)
    o.seeds, o.threads = [0], 2
    prob = _ct.NavigationProblem(space.native, [sim.load_map("static-complex").native], o)
    X = np.vstack([space.encode()] * 4)
    done = threading.Event()

    def work():
        for _ in range(20):
            prob.evaluate(X)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    seen = []
    while not done.is_set():
        seen.append(prob.lane_use())
    t.join()
    seen.append(prob.lane_use())
    assert seen[-1].batches == 20
    assert all(a.batches <= b.batches for a, b in zip(seen, seen[1:]))
    for u in seen:
        assert sum(u.lane_seconds) <= 2 * u.batch_seconds + 1e-12
