"""iaofc.tune: improves the paper's controller, deterministic, resumable, interruptible, and the
same through any executor (threads, spawned processes, a Dask cluster)."""
from __future__ import annotations

import concurrent.futures as cf
import math
import pickle
import re

import numpy as np
import pytest

import iaofc
from iaofc.fuzzy import paper_controller
from iaofc.tuning import TuneResult, evaluate_controller, load_checkpoint, process_pool, tune
from iaofc.tuning import inputs as _inputs

SMALL = dict(pop_size=8, max_iter=4, progress=False)


def _spec_cost(metrics, world_map, v_max=30.0):
    """The cost of spec simulation.md (Cost), from an episode's metrics, written independently."""
    m = _inputs.load_map(world_map)
    (sx, sy), (gx, gy) = m.start, m.goal
    s_ref = math.hypot(gx - sx, gy - sy)
    t_ref = s_ref / v_max
    if metrics["outcome"] == "goal":
        return metrics["time"] / t_ref + metrics["path_length"] / s_ref
    return 10.0 + 10.0 * metrics["final_distance"] / s_ref


@pytest.fixture(scope="module")
def tuned():
    return tune(paper_controller(1), "static-complex", pop_size=10, max_iter=5, seed=0,
                progress=False)


def test_tuning_improves_table1_on_static_complex(tuned):
    start = evaluate_controller(paper_controller(1), "static-complex")
    assert tuned.initial_cost == pytest.approx(start["cost"])
    assert tuned.cost < start["cost"]
    # Independent check of the reported cost: rerun the tuned controller's episode and apply
    # the spec's formula to its metrics.
    metrics = iaofc.sim.run_episode(_inputs.load_map("static-complex"), tuned.controller).metrics()
    assert tuned.cost == pytest.approx(_spec_cost(metrics, "static-complex"), rel=1e-12)
    assert tuned.metrics["static-complex"]["path_length"] == pytest.approx(metrics["path_length"])
    # Convergence history: one entry per iteration, never increasing, ends at the cost.
    h = np.asarray(tuned.history)
    assert len(h) == tuned.nit == 5
    assert np.all(np.diff(h) <= 0) and h[-1] == tuned.cost
    assert tuned.nfev > 10 * 5
    assert isinstance(tuned.controller, iaofc.fuzzy.FuzzySystem)
    assert len(tuned.table()) == 22 and tuned.table()[0][:3] == ["DistanceFront", "Low", "Gaussmf"]
    assert "| DistanceFront | Low | Gaussmf |" in tuned.table_markdown()


@pytest.mark.parametrize("content, why", [
    (bytes(range(256)), "not UTF-8"),
    (b"[" * 200_000, "nested too deeply"),  # json.loads raises RecursionError on this
    (b'{"cost": 1', "invalid JSON"),
    (b"[1, 2]", "no 'controller_fis'"),
    (b'{"controller_fis": "[System]\\nName=x"}', "line 2: expected a quoted string"),
])
def test_result_load_names_the_file_of_anything_else(tmp_path, content, why):
    p = tmp_path / "r.json"
    p.write_bytes(content)
    with pytest.raises(ValueError, match=rf"^{re.escape(str(p))}: not a tuning result.*{why}"):
        TuneResult.load(p)


def test_result_round_trips(tuned, tmp_path):
    p = tuned.save(tmp_path / "r.json")
    back = TuneResult.load(p)
    assert back.cost == tuned.cost and np.array_equal(back.x, tuned.x)
    assert back.controller == tuned.controller
    clone = pickle.loads(pickle.dumps(tuned))
    assert clone.controller == tuned.controller and clone.metrics == tuned.metrics
    fis = tuned.save_controller(tmp_path / "t.fis")
    again = evaluate_controller(str(fis), "static-complex")
    assert again["cost"] == tuned.cost  # the .fis round trip is exact
    assert '"table7"' in tuned.to_json()


def test_same_seed_same_result_and_thread_count_independent():
    a = tune("table1", "static-simple", seed=3, threads=1, **SMALL)
    b = tune("table1", "static-simple", seed=3, threads=2, **SMALL)
    c = tune("table1", "static-simple", seed=4, threads=2, **SMALL)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.history, b.history)
    assert a.nfev == b.nfev
    assert not np.array_equal(a.x, c.x)


def test_checkpoint_resume_equals_uninterrupted(tmp_path):
    full = tune("table1", "static-complex", seed=1, **SMALL)
    ck = tmp_path / "run.ckpt"
    seen = []

    def stop_at_2(info):
        seen.append(info["iteration"])
        if info["iteration"] >= 2:
            raise KeyboardInterrupt

    part = tune("table1", "static-complex", seed=1, checkpoint=ck, callback=stop_at_2,
                checkpoint_every=1, **SMALL)
    assert part.interrupted and part.nit == 2 and not part.success
    assert ck.exists() and load_checkpoint(ck)["meta"]["iterations"] == 2
    resumed = tune("table1", "static-complex", seed=1, checkpoint=ck, **SMALL)
    assert not resumed.interrupted
    assert np.array_equal(resumed.x, full.x)
    assert np.array_equal(resumed.history, full.history)
    assert resumed.nfev == full.nfev
    assert resumed.evaluated < full.nfev  # the first two iterations were replayed, not re-run
    # A checkpoint from another configuration is refused, naming what differs.
    with pytest.raises(ValueError, match="pop_size"):
        tune("table1", "static-complex", seed=1, checkpoint=ck, pop_size=9, max_iter=4,
             progress=False)


def test_start_controller_seeds_the_population_so_the_result_is_never_worse(tmp_path):
    # The full box (search_radius=0): random controllers rarely reach the goal, so without the seed
    # a small budget ends worse than the start; with it the result can only be as good or better.
    kw = dict(search_radius=0.0, pop_size=6, max_iter=2, seed=0, progress=False)
    ck = tmp_path / "seeded.ckpt"
    seeded = tune(paper_controller(1), "static-complex", checkpoint=ck, **kw)
    start = evaluate_controller(paper_controller(1), "static-complex")["cost"]
    assert seeded.initial_cost == pytest.approx(start)
    assert seeded.cost <= start
    # the start controller is the first candidate the optimizer evaluated
    assert load_checkpoint(ck)["values"][0] == pytest.approx(start, rel=1e-12)
    random_start = tune(paper_controller(1), "static-complex", seed_start=False, **kw)
    assert random_start.cost > seeded.cost
    # a checkpoint written with the seed is not resumed by an unseeded run
    with pytest.raises(ValueError, match="seed_start"):
        tune(paper_controller(1), "static-complex", checkpoint=ck, seed_start=False, **kw)
    # the same holds for the default (radius 0.1) search and the ablation algorithms
    for method in ("IAO", "PSOGWO"):
        r = tune("table1", "static-simple", method=method, pop_size=4, max_iter=2, progress=False)
        assert r.cost <= r.initial_cost


def test_ctrl_c_keeps_best_so_far():
    calls = []

    def interrupt(info):
        calls.append(info)
        if len(calls) == 3:
            raise KeyboardInterrupt

    r = tune("table1", "static-complex", seed=2, callback=interrupt, pop_size=8, max_iter=50,
             progress=False)
    assert r.interrupted and r.nit < 50
    assert math.isfinite(r.cost) and r.cost <= r.initial_cost + 20
    assert r.cost == min(c["cost"] for c in calls)


def test_executors_give_the_serial_result():
    serial = tune("table1", "static-simple", seed=5, repeats=2, **SMALL)
    with cf.ThreadPoolExecutor(2) as ex:
        threaded = tune("table1", "static-simple", seed=5, repeats=2, executor=ex, **SMALL)
    assert [r["cost"] for r in serial.runs] == [r["cost"] for r in threaded.runs]
    assert np.array_equal(serial.x, threaded.x)
    assert len(serial.runs) == 2 and serial.cost == min(r["cost"] for r in serial.runs)
    assert serial.runs[0]["x"] != serial.runs[1]["x"]  # repeats differ (run keys 0, 1)


def test_spawned_process_pool():
    pool = process_pool(2)
    assert pool._mp_context.get_start_method() == "spawn"
    with pool:
        r = tune("table1", "static-simple", seed=5, repeats=2, executor=pool, **SMALL)
    serial = tune("table1", "static-simple", seed=5, repeats=2, **SMALL)
    assert [x["cost"] for x in r.runs] == [x["cost"] for x in serial.runs]
    with pytest.raises(ValueError):
        process_pool(0)


def test_dask_local_cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        r = tune("table1", "static-simple", seed=5, repeats=2, executor=client, **SMALL)
    serial = tune("table1", "static-simple", seed=5, repeats=2, **SMALL)
    assert [x["cost"] for x in r.runs] == [x["cost"] for x in serial.runs]
    assert np.array_equal(r.x, serial.x)


def test_bad_input_names_the_problem(tmp_path):
    with pytest.raises(ValueError, match="NoSuchMethod"):
        tune("table1", "static-simple", method="NoSuchMethod", **SMALL)
    with pytest.raises(ValueError, match=r"maps\[1\]"):
        tune("table1", ["static-simple", "no-such-map"], **SMALL)
    with pytest.raises(ValueError, match="pop_size"):
        tune("table1", "static-simple", pop_size=1, max_iter=2, progress=False)
    with pytest.raises(FileNotFoundError, match="nope.fis"):
        tune(str(tmp_path / "nope.fis"), "static-simple", **SMALL)
    with pytest.raises(ValueError, match="freeze"):
        tune("table1", "static-simple", freeze=["Nope.*"], **SMALL)
    with pytest.raises(TypeError, match="option"):
        tune("table1", "static-simple", bogus=[1], **SMALL)


def test_lanes_say_where_the_threads_went():
    # 1 thread: IAO's three batches an iteration (no speculation on one thread); 2 threads: the
    # guessed main step rides on the perturbation's batch from the quiet iterations on.
    one = tune("table1", "static-simple", seed=3, threads=1, **SMALL)
    two = tune("table1", "static-simple", seed=3, threads=2, **SMALL)
    assert one.lanes["threads"] == 1 and two.lanes["threads"] == 2
    assert one.lanes["batches"] == 1 + 3 * one.nit
    assert two.lanes["batches"] <= one.lanes["batches"]
    for r in (one, two):
        lanes = r.lanes
        assert len(lanes["lane_seconds"]) == lanes["threads"]
        assert all(0.0 < v <= lanes["batch_seconds"] for v in lanes["lane_seconds"])
        assert lanes["batch_seconds"] <= r.wall_time
        expect = sum(lanes["lane_seconds"]) / (lanes["threads"] * lanes["batch_seconds"])
        assert lanes["busy_fraction"] == pytest.approx(expect, rel=1e-12)
        assert 0.0 < lanes["busy_fraction"] <= 1.0


def test_lane_use_counts_batches_and_resets():
    from iaofc import sim
    from iaofc._core import tuning as _ct
    from iaofc.tuning import ParameterSpace

    space = ParameterSpace(paper_controller(1), radius=0.1)
    o = _ct.NavigationOptions()
    o.episode = sim.episode.episode_options(0, max_steps=300)
    o.seeds, o.threads = [0, 1], 2
    prob = _ct.NavigationProblem(space.native, [sim.load_map("static-simple").native], o)
    u = prob.lane_use()
    assert (u.batches, u.batch_seconds, list(u.lane_seconds), u.busy_fraction) == (0, 0.0, [0.0, 0.0], 0.0)
    X = np.vstack([space.encode()] * 3)
    prob.evaluate(X)
    prob.evaluate(X[:1])  # two episodes (two seeds): both lanes
    u = prob.lane_use()
    assert u.batches == 2 and len(u.lane_seconds) == 2 and all(v > 0 for v in u.lane_seconds)
    assert sum(u.lane_seconds) <= 2 * u.batch_seconds
    prob.reset_lane_use()
    assert prob.lane_use().batches == 0 and list(prob.lane_use().lane_seconds) == [0.0, 0.0]


def test_log_hashes_off_changes_nothing_but_the_log():
    from iaofc import sim
    from iaofc._core import tuning as _ct
    from iaofc.tuning import ParameterSpace
    from iaofc.tuning._tune import save_checkpoint

    space = ParameterSpace(paper_controller(1), radius=0.1)
    o = _ct.NavigationOptions()
    o.episode = sim.episode.episode_options(0, max_steps=300)
    o.seeds, o.threads = [0], 2
    prob = _ct.NavigationProblem(space.native, [sim.load_map("static-simple").native], o)
    runs = []
    for on in (True, False):
        run = _ct.TuningRun(prob, "IAO", 8, 4, 3)
        assert run.log_hashes
        run.log_hashes = on
        run.step(4)
        runs.append(run)
        with pytest.raises(ValueError, match="log_hashes: the run has already started"):
            run.log_hashes = True
    (s1, h1, v1, _), (s2, h2, v2, _) = runs[0].get_log(), runs[1].get_log()
    assert np.array_equal(s1, s2) and np.array_equal(v1, v2) and len(h1) == len(s1) and len(h2) == 0
    assert runs[0].best_f == runs[1].best_f and np.array_equal(runs[0].best_x, runs[1].best_x)
    with pytest.raises(RuntimeError, match="keeps no batch hashes"):
        save_checkpoint("unused.npz", {}, runs[1])
