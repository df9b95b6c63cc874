"""BARN: the shipped worlds (counts, frame, reference paths), the challenge's metric and summary
against hand computations, the protocol end to end (deterministic for any thread count)."""
import io
import math
import os
import tarfile
from pathlib import Path

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc.sim import barn

ARCHIVE = Path(sim.__file__).resolve().parent.parent / "data" / "barn" / "barn-worlds.tar.xz"


def shipped_member(name):
    """One file of the shipped archive, read independently of iaofc.sim.barn."""
    with tarfile.open(ARCHIVE, "r:xz") as tar:
        return tar.extractfile(f"barn/{name}").read()


def test_splits():
    test, train, all_ = barn.worlds("test"), barn.worlds("train"), barn.worlds("all")
    assert test.indices == [6 * k for k in range(50)] and test.indices[-1] == 294
    assert len(train) == 250 and not set(train.indices) & set(test.indices)
    assert sorted(train.indices + test.indices) == all_.indices == list(range(300))
    with pytest.raises(ValueError, match="split"):
        barn.worlds("val")


def test_worlds_is_a_lazy_sequence_of_maps():
    train = barn.worlds("train")
    first = train[:3]  # a slice reads nothing yet and is again a BarnWorlds
    assert isinstance(first, barn.BarnWorlds) and first.indices == [1, 2, 3] and len(first) == 3
    assert "3 worlds: 1, 2, 3" in repr(first)
    w = first[1]
    assert isinstance(w, barn.BarnWorld) and isinstance(w, sim.Map) and w.index == 2
    assert w is barn.world(2)  # one parse per process: the cache hands out the same map
    assert [m.index for m in first] == [1, 2, 3] and first[-1].index == 3
    assert train[::125].indices == [1, 151]
    with pytest.raises(IndexError):
        first[3]
    with pytest.raises(ValueError, match="BARN world index"):
        barn.BarnWorlds([300])


def test_optimal_time_is_a_map_key():
    w = barn.world(7)
    assert w.to_dict()["optimal_time"] == barn.optimal_time(7) == w.native.optimal_time
    assert sim.load_map(w.to_dict()).optimal_time == w.optimal_time
    assert math.isnan(sim.load_map("static-simple").optimal_time)
    assert "optimal_time" not in sim.load_map("static-simple").to_dict()
    for bad in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(ValueError, match="optimal_time"):
            sim.load_map(dict(w.to_dict(), optimal_time=bad))
    with pytest.raises(ValueError, match="optimal_time: expected a number"):
        sim.load_map(dict(w.to_dict(), optimal_time="5"))


def test_licence_ships_with_the_data():
    text = (ARCHIVE.parent / "LICENSE").read_text()
    assert "MIT License" in text and "Zifan Xu" in text


def test_world_frame_start_goal_and_counts():
    w = barn.world(0)
    assert isinstance(w, sim.Map) and w.index == 0
    assert w.size == (8.0, 16.0) and w.origin == (-6.25, -1.0)
    assert w.start == (4.0, 4.0) and w.goal == (4.0, 14.0)
    assert w.start_heading == pytest.approx(math.pi / 2)
    assert len(w.obstacles) == 209 and len(barn.world(150).obstacles) == 292
    assert all(o["type"] == "circle" and o["radius"] == 0.075 for o in w.obstacles)
    # the first cylinder of world_0.world: <pose frame=''>-0.075000 0.075000 ...
    np.testing.assert_allclose(w.to_world(w.obstacles[0]["center"]), (-0.075, 0.075))
    np.testing.assert_allclose(barn.to_barn(w.start), barn.START)
    np.testing.assert_allclose(barn.from_barn([barn.GOAL, (-6.25, -1.0)]), [w.goal, (0, 0)])
    assert barn.world(0) is w  # cached
    with pytest.raises(ValueError, match="index"):
        barn.world(300)


def test_cylinder_centres_lie_on_the_documented_grid():
    # spec: centres on a 0.15 m grid, x in [-4.425, -0.075], y in [0.075, 9.525]
    c = barn.to_barn([o["center"] for o in barn.world(42).obstacles])
    assert c[:, 0].min() >= -4.425 - 1e-9 and c[:, 0].max() <= -0.075 + 1e-9
    assert c[:, 1].min() >= 0.075 - 1e-9 and c[:, 1].max() <= 9.525 + 1e-9
    np.testing.assert_allclose((c - (-0.075, 0.075)) / 0.15, np.round((c - (-0.075, 0.075)) / 0.15), atol=1e-6)


def test_reference_path_frames_against_the_npy():
    cells = np.load(io.BytesIO(shipped_member("path_0.npy")))
    geo = barn.reference_path(0, "geometry")
    met = barn.reference_path(0, "metric")
    np.testing.assert_allclose(geo, np.column_stack([0.15 * cells[:, 0] - 4.425, 0.15 * cells[:, 1] + 5.175]))
    np.testing.assert_allclose(met, geo + (-0.15, -0.1))
    w = barn.world(0)
    np.testing.assert_allclose(w.path, geo - (-6.25, -1.0))
    np.testing.assert_allclose(w.metric_path[0], w.start)
    np.testing.assert_allclose(w.metric_path[-1], w.goal)
    with pytest.raises(ValueError, match="frame"):
        barn.reference_path(0, "gazebo")


@pytest.mark.parametrize("i", [0, 1, 150, 299])
def test_geometry_frame_path_keeps_its_clearance(i):
    # spec: in the generator's frame every path cell keeps >= 0.375 m from every cylinder surface
    w = barn.world(i)
    c = np.array([o["center"] for o in w.obstacles])
    d = np.linalg.norm(w.path[:, None, :] - c[None, :, :], axis=2) - 0.075
    assert d.min() >= 0.375 - 1e-9


def test_optimal_time_by_hand():
    cells = np.load(io.BytesIO(shipped_member("path_7.npy")))
    pts = [(-2.25, 3.0)] + [(0.15 * x - 4.575, 0.15 * y + 5.075) for x, y in cells] + [(-2.25, 13.0)]
    length = sum(math.dist(a, b) for a, b in zip(pts[:-1], pts[1:]))
    assert barn.optimal_time(7) == pytest.approx(length / 2.0, rel=1e-12)
    assert barn.world(7).optimal_time == barn.optimal_time(7)


def test_navigation_metric_by_hand():
    ot = 10.0
    # T below 2 OT is clipped to 2 OT (0.5, the best score), above 8 OT to 8 OT
    assert barn.navigation_metric(True, 5.0, ot) == pytest.approx(0.5)
    assert barn.navigation_metric(True, 20.0, ot) == pytest.approx(0.5)
    assert barn.navigation_metric(True, 30.0, ot) == pytest.approx(1 / 3)
    assert barn.navigation_metric(True, 50.0, ot) == pytest.approx(0.2)
    assert barn.navigation_metric(True, 100.0, ot) == pytest.approx(0.125)
    assert barn.navigation_metric(False, 30.0, ot) == 0.0
    assert barn.navigation_metric(False, math.nan, ot) == 0.0
    np.testing.assert_allclose(barn.navigation_metric([True, True, False], [12.0, 40.0, 40.0], [5.0, 5.0, 5.0]),
                               [5 / 12, 5 / 40, 0.0])


def run(world, r, outcome, time, ot=10.0):
    ok = outcome == "goal"
    return {"world": world, "run": r, "seed": r, "outcome": outcome, "time": time,
            "metric": float(barn.navigation_metric(ok, time, ot)), "path_length": 1.0,
            "min_clearance": 0.1, "optimal_time": ot, "steps": int(time / 0.05)}


def test_summary_by_hand():
    rows = [run(0, 0, "goal", 30.0), run(0, 1, "goal", 50.0), run(0, 2, "collision", 3.0), run(0, 3, "timeout", 100.0),
            run(6, 0, "collision", 2.0), run(6, 1, "collision", 4.0), run(6, 2, "timeout", 100.0), run(6, 3, "timeout", 100.0),
            run(12, 0, "goal", 20.0), run(12, 1, "goal", 20.0), run(12, 2, "goal", 40.0), run(12, 3, "goal", 20.0)]
    res = barn.BarnResult.from_runs(rows, controller="x", runs_per_world=4)
    w0, w6, w12 = res.per_world
    # world 0: success 2/4, collision 1/4, timeout 1/4, time over successes (30 + 50) / 2,
    # metric (1/3 + 1/5 + 0 + 0) / 4
    assert (w0["success"], w0["collision"], w0["timeout"], w0["time"]) == (0.5, 0.25, 0.25, 40.0)
    assert w0["metric"] == pytest.approx((1 / 3 + 0.2) / 4)
    assert math.isnan(w6["time"]) and w6["metric"] == 0.0 and w6["collision"] == 0.5
    assert w12["time"] == 25.0 and w12["metric"] == pytest.approx((0.5 * 3 + 0.25) / 4)
    s = res.summary
    assert s["Avg Time"] == pytest.approx((40.0 + 25.0) / 2)  # worlds with a success only
    assert s["Avg Metric"] == pytest.approx(((1 / 3 + 0.2) / 4 + 0 + (1.75 / 4)) / 3)
    assert s["Avg Success"] == pytest.approx((0.5 + 0 + 1) / 3)
    assert s["Avg Collision"] == pytest.approx((0.25 + 0.5 + 0) / 3)
    assert s["Avg Timeout"] == pytest.approx((0.25 + 0.5 + 0) / 3)
    assert s["Avg Success"] + s["Avg Collision"] + s["Avg Timeout"] == pytest.approx(1.0)
    md = res.to_markdown()
    assert "| x | iaofc (kinematic 2-D) | 32.50 |" in md and "Gazebo + move_base | 33.47 | n/a | 0.1693 | 0.8800" in md
    assert md.startswith("Conditions: not recorded")
    csv = res.to_csv("world").splitlines()
    assert csv[0].startswith("world,runs,success") and csv[2].split(",")[5] == ""  # NaN time: empty
    assert len(res.to_csv("run").splitlines()) == 13


# Options every current build has (explicit metres); the protocol fixes tolerance and time limit.
DEV = dict(robot=None, guidance="goal", radius=0.267, v_max=2.0, ray_range=30.0)


def test_evaluate_end_to_end_and_thread_independent():
    ctrl = barn.controller("table1")
    a = barn.evaluate(ctrl, worlds=[18, 6], runs=3, seed=1, threads=1, progress=False, **DEV)
    b = barn.evaluate(ctrl, worlds=[18, 6], runs=3, seed=1, threads=2, progress=False, **DEV)
    key = lambda r: [(x["world"], x["run"], x["outcome"], x["time"], x["path_length"]) for x in r.runs]  # noqa: E731
    assert key(a) == key(b)
    assert [r["world"] for r in a.runs] == [18] * 3 + [6] * 3 and a.worlds == [18, 6]
    assert a.options["goal_tolerance"] == 1.0 and a.options["max_steps"] == 1000
    assert a.run_seeds == [2**20, 2**20 + 1, 2**20 + 2]
    for r in a.runs:  # each row's metric is the formula on its own outcome and time
        ok = r["outcome"] == "goal"
        assert r["metric"] == pytest.approx(float(barn.navigation_metric(ok, r["time"], barn.optimal_time(r["world"]))))
        assert r["time"] <= barn.TIME_LIMIT + 1e-9
    # a run replayed with the recorded options gives the same episode
    ep = sim.run_batch([barn.world(18)], [ctrl], [a.run_seeds[1]], **a.options).episodes[0][0][0]
    assert (ep.outcome, ep.time) == (a.runs[1]["outcome"], a.runs[1]["time"])


def test_evaluate_refuses_what_the_protocol_fixes():
    ctrl = barn.controller("table1")
    with pytest.raises(ValueError, match="goal_tolerance: fixed by the BARN protocol"):
        barn.evaluate(ctrl, worlds=[1], runs=1, progress=False, goal_tolerance=0.5, **DEV)
    with pytest.raises(ValueError, match="runs"):
        barn.evaluate(ctrl, worlds=[1], runs=0, progress=False, **DEV)
    # the time limit is 100 s whatever the control period
    r = barn.evaluate(ctrl, worlds=[1], runs=1, progress=False, dt=0.05, **DEV)
    assert r.options["max_steps"] == 2000 and r.runs[0]["time"] <= 100.0 + 1e-9
    with pytest.raises(ValueError, match="worlds"):
        barn.evaluate(ctrl, worlds="validation", runs=1, progress=False, **DEV)
    with pytest.raises(ValueError, match="controller"):
        barn.controller("mpc")


def test_root_reads_a_checkout(tmp_path):
    d = tmp_path / "worlds" / "BARN"
    (d / "path_files").mkdir(parents=True)
    (d / "world_5.world").write_bytes(shipped_member("world_5.world"))
    (d / "path_files" / "path_5.npy").write_bytes(shipped_member("path_5.npy"))
    w = barn.world(5, root=tmp_path)
    assert w == barn.world(5) and w is not barn.world(5)
    np.testing.assert_array_equal(w.path, barn.world(5).path)
    with pytest.raises(ValueError, match="world_6.world"):
        barn.world(6, root=tmp_path)
    (d / "world_7.world").write_text("<sdf><world name='w'><model name='m'>")
    with pytest.raises(ValueError, match=r"no path_7\.npy"):  # both files are found first
        barn.world(7, root=tmp_path)
    (d / "path_files" / "path_7.npy").write_bytes(shipped_member("path_7.npy"))
    with pytest.raises(ValueError, match=r"world_7\.world: malformed XML"):
        barn.world(7, root=tmp_path)


def test_map_origin_round_trips_and_is_checked():
    d = barn.world(3).to_dict()
    assert d["origin"] == [-6.25, -1.0] and d["start_goal_clearance"] == 0.3
    assert sim.load_map(d) == barn.world(3) and sim.load_map(d).origin == (-6.25, -1.0)
    assert sim.load_map("static-simple").origin == (0.0, 0.0)
    for bad, msg in (([1.0], "origin"), (["a", 1], r"origin\[0\]"), ([math.inf, 0], r"origin\[0\]: must be finite")):
        with pytest.raises(ValueError, match=msg):
            sim.load_map(dict(d, origin=bad))


@pytest.mark.slow
def test_all_shipped_worlds_load():
    counts = []
    for w in barn.worlds("all"):
        counts.append(len(w.obstacles))
        assert w.optimal_time > 5.0 - 1e-9  # at least the straight 10 m at 2 m/s
    assert counts[0] == 209 and counts[150] == 292 and min(counts) > 100


def test_barn_cost_against_the_metric_by_hand():
    # cost="barn": 1 - 2 x the challenge's metric for a success, 1 + remaining share for a failure
    w = barn.world(18)
    ctrl = barn.controller("apf")
    kw = barn.protocol_options()
    for seed in range(2):
        ep = sim.run_episode(w, ctrl, seed=seed, cost="barn", **kw)
        if ep.success:
            ot = w.optimal_time
            assert ep.cost == pytest.approx(1 - 2 * ot / min(max(ep.time, 2 * ot), 8 * ot), rel=1e-12)
            assert 0.0 <= ep.cost <= 0.75
        else:
            assert ep.cost == pytest.approx(1 + min(1.0, ep.final_distance / 10.0), rel=1e-12)
    # a failure by hand: a run stopped after 20 steps is a timeout with most of the way left
    ep = sim.run_episode(w, ctrl, cost="barn", **dict(kw, max_steps=20))
    assert ep.outcome == "timeout"
    assert ep.cost == pytest.approx(1 + ep.final_distance / 10.0) and 1.5 < ep.cost <= 2.0
    with pytest.raises(ValueError, match="cost"):
        sim.run_episode(w, ctrl, cost="metric", **kw)


def test_protocol_options_are_the_presets_with_the_protocol():
    kw = barn.protocol_options()
    assert kw["robot"] == "jackal_challenge_skid" and kw["guidance"] == "costmap"
    assert kw["goal_tolerance"] == 1.0 and kw["max_steps"] == 2000  # 100 s at the preset's 20 Hz
    from iaofc.sim.episode import episode_options

    o = episode_options(0, **kw)
    assert o.robot.laser.beams == 720 and o.guidance == "costmap"
    assert "noise_sigma" not in kw and o.noise.sigma * o.robot.ray_range == pytest.approx(0.001)  # 1 mm
    assert barn.protocol_options(ray_range=5.0)["noise_sigma"] == pytest.approx(0.001 / 5.0)
    old = barn.protocol_options(robot="jackal", guidance="path", ray_range=5.0)
    assert old["noise_sigma"] == 0.02 / 5.0  # the earlier protocol's, bit for bit
    assert barn.protocol_options(dt=0.1)["max_steps"] == 1000
    assert barn.protocol_options(noise_sigma=0.0)["noise_sigma"] == 0.0
    with pytest.raises(ValueError, match="max_steps: fixed by the BARN protocol"):
        barn.protocol_options(max_steps=10)
    with pytest.raises(TypeError, match="unknown option"):
        barn.protocol_options(speed=3)


def test_evaluate_defaults_are_the_protocol_and_take_worlds_sequences():
    ctrl = barn.controller("apf")
    a = barn.evaluate(ctrl, worlds=barn.worlds("train")[:2], runs=2, progress=False, threads=2)
    assert a.worlds == [1, 2] and a.robot == "jackal_challenge_skid" and a.guidance == "costmap"
    assert a.options == barn.protocol_options()
    b = barn.evaluate(ctrl, worlds=[barn.world(1), 2], runs=2, progress=False, threads=1)
    assert [(r["outcome"], r["time"]) for r in a.runs] == [(r["outcome"], r["time"]) for r in b.runs]
    # replayed through run_batch with the recorded options: the same episode
    ep = sim.run_batch([barn.world(2)], [ctrl], [a.run_seeds[1]], **a.options).episodes[0][0][0]
    assert (ep.outcome, ep.time, ep.steps) == (a.runs[3]["outcome"], a.runs[3]["time"], a.runs[3]["steps"])


def test_tune_on_barn_worlds_with_the_protocol_keywords():
    import iaofc
    from iaofc.fuzzy import paper_controller

    kw = barn.protocol_options(v_max=1.2, ray_range=5.0)
    ws = barn.worlds("train")[:2]
    r = iaofc.tune(paper_controller(1), ws, pop_size=3, max_iter=1, progress=False, threads=2,
                   cost="barn", **kw)
    # the start controller's cost is the mean barn cost of the same episodes run one by one
    by_hand = [sim.run_episode(w, paper_controller(1), seed=0, cost="barn", **kw).cost for w in ws]
    assert r.initial_cost == pytest.approx(float(np.mean(by_hand)), rel=1e-12)
    assert r.cost <= r.initial_cost and r.maps == ["barn-1", "barn-2"]
    e = iaofc.tuning.evaluate_controller(r.controller, ws, cost="barn", **kw)
    assert e["cost"] == pytest.approx(r.cost, rel=1e-12)
    with pytest.raises(ValueError, match="cost"):
        iaofc.tune(paper_controller(1), ws, pop_size=2, max_iter=1, progress=False, cost="x", **kw)


@pytest.mark.slow
def test_reproduce_barn_part_writes_its_files(tmp_path):
    from iaofc.reproduce import barn as rb

    p = rb.BarnProfile("smoke", pop_size=2, max_iter=1, tune_worlds=1, tune_runs=1, test_runs=1, test_worlds=1)
    report = rb.run(tmp_path, profile=p, progress=False)
    assert (tmp_path / "iaofc_barn.fis").read_text().startswith("[System]")
    import json
    assert json.loads((tmp_path / "options.json").read_text()) == rb.OPTIONS
    assert f"--set lookahead={rb.OPTIONS['lookahead']}" in report.read_text()
    assert "Conditions" in report.read_text() or "jackal_challenge" in report.read_text()
    rows = (tmp_path / "summary.csv").read_text().splitlines()
    assert rows[0].startswith("controller,simulator,Avg Time,Avg Metric,Avg Metric 4OT,Avg Success")
    names = [r.split(",")[0] for r in rows[1:]]
    assert names == ["table1", "type1", "dwa", "apf", "move_base", "IAO-tuned", "AO-tuned", "DWA (published)"]
    assert "Gazebo + move_base" in report.read_text()
    # the saved controller is the IAO-tuned one: it scores as the summary says on world 0
    res = barn.evaluate(barn.controller(tmp_path / "iaofc_barn.fis"), [0], runs=1, progress=False, **rb.OPTIONS)
    iao = [r.split(",") for r in rows[1:] if r.startswith("IAO-tuned")][0]
    assert float(iao[5]) == res.summary["Avg Success"]


def test_barn_imports_no_layer_above_it():
    # iaofc.sim.barn sits in the sim layer: it may import sim, fuzzy and the neutral private
    # modules (iaofc._controllers, ...), never iaofc.tuning / reproduce / cli (parsed, not grepped).
    import ast

    folder = Path(barn.__file__).parent
    files = sorted(folder.glob("*.py"))
    assert len(files) >= 7
    for f in files:
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom):
                # resolve the relative import against iaofc.sim.barn.<module>
                base = ["iaofc", "sim", "barn"][: 3 - (node.level - 1)] if node.level else []
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod + "." + a.name for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            for n in names:
                assert not n.startswith(("iaofc.tuning", "iaofc.reproduce", "iaofc.cli", "iaofc.gym")), \
                    f"{f.name} imports {n}"


# ------------------------------------------------------------------ a checkout (root=) read as it is now

def checkout(folder, i, world_of=None, path_of=None):
    """A BARN checkout under ``folder`` whose world i holds shipped world ``world_of``'s file and
    path ``path_of``'s (default: i's own)."""
    d = folder / "worlds" / "BARN"
    (d / "path_files").mkdir(parents=True, exist_ok=True)
    (d / f"world_{i}.world").write_bytes(shipped_member(f"world_{i if world_of is None else world_of}.world"))
    (d / "path_files" / f"path_{i}.npy").write_bytes(shipped_member(f"path_{i if path_of is None else path_of}.npy"))
    return d


def test_a_map_given_is_the_map_evaluated(tmp_path):
    # world 5 of this checkout holds shipped world 6 (obstacles and path): evaluating it must run
    # world 6's geometry, not the shipped world 5 of the same index.
    checkout(tmp_path, 5, world_of=6, path_of=6)
    w = barn.world(5, root=tmp_path)
    assert w.index == 5 and w.optimal_time == barn.optimal_time(6) != barn.optimal_time(5)
    ctrl = barn.controller("table1")
    kw = dict(runs=2, seed=3, progress=False, threads=1, **DEV)
    got = barn.evaluate(ctrl, worlds=[w], **kw)
    want = barn.evaluate(ctrl, worlds=[6], **kw)
    assert got.worlds == [5] and got.per_world[0]["optimal_time"] == barn.optimal_time(6)
    assert [(r["outcome"], r["time"], r["steps"]) for r in got.runs] == \
        [(r["outcome"], r["time"], r["steps"]) for r in want.runs]
    # the same through a BarnWorlds of the checkout, and a lone map
    assert barn.evaluate(ctrl, worlds=barn.BarnWorlds([5], tmp_path), **kw).runs == got.runs
    assert barn.evaluate(ctrl, worlds=w, **kw).runs == got.runs


def test_checkout_cache_follows_the_file(tmp_path, monkeypatch):
    d = checkout(tmp_path, 0)
    w1 = barn.world(0, root=tmp_path)
    assert barn.world(0, root=tmp_path) is w1  # unchanged files: the cached map
    # one more cylinder in the file: a fresh parse, not the cached map
    f = d / "world_0.world"
    extra = ("<model name='extra_cyl'><static>1</static><pose>-3.0 7.5 0 0 0 0</pose><link name='l'>"
             "<collision name='c'><geometry><cylinder><radius>0.075</radius><length>1</length></cylinder>"
             "</geometry></collision></link></model>")
    text = f.read_text()
    k = text.index("<model ")
    f.write_text(text[:k] + extra + text[k:])
    w2 = barn.world(0, root=tmp_path)
    assert w2 is not w1 and len(w2.obstacles) == len(w1.obstacles) + 1 == 210
    # a new path file: a new optimal time
    (d / "path_files" / "path_0.npy").write_bytes(shipped_member("path_1.npy"))
    assert barn.optimal_time(0, root=tmp_path) == barn.optimal_time(1)
    assert barn.world(0, root=tmp_path).optimal_time == barn.optimal_time(1)
    # root="." is the folder it names now, not the one it named when first read
    other = tmp_path / "other"
    checkout(other, 0, world_of=2, path_of=2)
    monkeypatch.chdir(tmp_path)
    a = barn.world(0, root=".")
    monkeypatch.chdir(other)
    b = barn.world(0, root=".")
    assert len(a.obstacles) == 210 and len(b.obstacles) == len(barn.world(2).obstacles)
    assert b.optimal_time == barn.optimal_time(2)


def write_npy(path, a, **kw):
    buf = io.BytesIO()
    np.save(buf, a, **kw)
    path.write_bytes(buf.getvalue())


@pytest.mark.parametrize("case", ["outside", "negative", "float", "gap", "start_row", "end_row", "shape"])
def test_checkout_path_files_are_checked(tmp_path, case):
    d = checkout(tmp_path, 5)
    cells = np.load(io.BytesIO(shipped_member("path_5.npy")))
    bad, msg = {
        "outside": (np.array([[10**15, 10**15]]), "outside the 30 x 30 grid"),
        "negative": (cells - [cells[:, 0].min() + 1, 0], "outside the 30 x 30 grid"),
        "float": (cells.astype(float), "integer"),
        "gap": (np.delete(cells, range(len(cells) // 2, len(cells) // 2 + 5), axis=0), "not connected"),
        "start_row": (cells[np.argmax(cells[:, 1] > 0):], "bottom row"),
        "end_row": (cells[:np.argmax(cells[:, 1] == 29)], "top row"),
        "shape": (cells.ravel(), r"\(n, 2\)"),
    }[case]
    if case == "gap":  # the cut leaves a jump of more than one cell
        assert np.abs(np.diff(bad, axis=0)).max() > 1
    write_npy(d / "path_files" / "path_5.npy", bad)
    with pytest.raises(ValueError, match=rf"path_5\.npy: .*{msg}"):
        barn.world(5, root=tmp_path)
    with pytest.raises(ValueError, match=r"path_5\.npy"):
        barn.optimal_time(5, root=tmp_path)


def test_the_shipped_paths_pass_the_path_check():
    # every shipped path: cells in the grid, 8-connected steps, bottom row to top row (by hand)
    for i in (0, 1, 150, 299):
        c = np.load(io.BytesIO(shipped_member(f"path_{i}.npy")))
        assert c.min() >= 0 and c.max() < 30 and c[0, 1] == 0 and c[-1, 1] == 29
        assert np.abs(np.diff(c, axis=0)).max() <= 1
        np.testing.assert_array_equal(barn.reference_path(i), barn.reference_path(i))


def test_checkout_npy_that_is_not_an_array_is_refused_clearly(tmp_path):
    d = checkout(tmp_path, 5)
    p = d / "path_files" / "path_5.npy"
    write_npy(p, np.array([{"x": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(ValueError, match=r"path_5\.npy: .*Python objects"):
        barn.world(5, root=tmp_path)
    p.write_bytes(np.random.default_rng(0).bytes(500))
    with pytest.raises(ValueError, match=r"path_5\.npy: not a \.npy file"):
        barn.world(5, root=tmp_path)
    p.write_bytes(shipped_member("path_5.npy")[:100])  # truncated
    with pytest.raises(ValueError, match=r"path_5\.npy"):
        barn.world(5, root=tmp_path)


def test_checkout_files_are_read_as_regular_files_with_the_cap(tmp_path, monkeypatch):
    import threading

    import iaofc.sim.gazebo as gz

    d = checkout(tmp_path, 5)
    size = (d / "world_5.world").stat().st_size
    monkeypatch.setattr(gz, "MAX_WORLD_BYTES", size - 1)
    with pytest.raises(ValueError, match=rf"world_5\.world: larger than {size - 1} bytes"):
        barn.world(5, root=tmp_path)
    monkeypatch.setattr(gz, "MAX_WORLD_BYTES", size)
    assert len(barn.world(5, root=tmp_path).obstacles) == len(barn.world(5).obstacles)
    if hasattr(os, "mkfifo"):
        checkout(tmp_path, 8)
        (d / "world_8.world").unlink()
        os.mkfifo(d / "world_8.world")
        out = {}

        def load():
            try:
                barn.world(8, root=tmp_path)
            except ValueError as e:
                out["e"] = e

        t = threading.Thread(target=load, daemon=True)
        t.start()
        t.join(60)
        assert not t.is_alive(), "barn.world blocked on a FIFO"
        assert "world_8.world: not a regular file" in str(out.get("e"))


# ------------------------------------------------------------------ worlds= as evaluate reads it

def test_evaluate_refuses_duplicate_and_unordered_worlds():
    ctrl = barn.controller("table1")
    kw = dict(runs=1, progress=False, **DEV)
    for ws in ([1, 1], [barn.world(1), 1], (2, 1, 2), np.array([3, 3])):
        with pytest.raises(ValueError, match=r"worlds: world \d+ is given twice"):
            barn.evaluate(ctrl, worlds=ws, **kw)
    for ws in ({1: 2}, {1, 2}, frozenset([1])):
        with pytest.raises(ValueError, match="worlds: expected"):
            barn.evaluate(ctrl, worlds=ws, **kw)
    with pytest.raises(ValueError, match="worlds: empty"):
        barn.evaluate(ctrl, worlds=[], **kw)
