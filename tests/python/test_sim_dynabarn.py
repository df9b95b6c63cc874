"""DynaBARN: the shipped worlds, Gazebo's keyframe playback against an independent numpy
implementation of ../shared/spec/dynabarn.md's formulas, its quirks, the phase, and collisions
with keyframed obstacles (including one that jumps onto the robot when its loop wraps)."""
import math

import numpy as np
import pytest

import iaofc
from iaofc.sim import dynabarn, run_batch, run_episode
from iaofc.sim.maps import Map
from iaofc.sim.policy import PolicyController


# ---- the spec's playback, written independently of the C++ (vectorised over times)
def tangents(p):
    n = len(p)
    m = np.zeros_like(p)
    m[1:-1] = 0.5 * (p[2:] - p[:-2])
    if np.all(np.abs(p[0] - p[-1]) <= 1e-3):  # closed path
        m[0] = m[-1] = 0.5 * (p[1] - p[n - 2])
    else:
        m[0] = 0.5 * (p[1] - p[0])
        m[-1] = 0.5 * (p[-1] - p[-2])
    return m


def spec_positions(keys, duration, t):
    keys = np.asarray(keys, float)
    kt, p = keys[:, 0], keys[:, 1:]
    m = tangents(p)
    tau = np.mod(np.asarray(t, float), duration)
    nxt = np.searchsorted(kt, tau, side="left")  # lower bound
    out = np.empty((len(tau), 2))
    past = nxt >= len(kt)
    out[past] = p[-1]
    on_key = ~past & ((nxt == 0) | (kt[np.minimum(nxt, len(kt) - 1)] == tau))
    out[on_key] = p[np.minimum(nxt[on_key], len(kt) - 1)]
    mid = ~past & ~on_key
    i = nxt[mid] - 1
    u = (tau[mid] - kt[i]) / (kt[i + 1] - kt[i])
    h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
    h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
    val = h00[:, None] * p[i] + h10[:, None] * m[i] + h01[:, None] * p[i + 1] + h11[:, None] * m[i + 1]
    val[np.abs(u) <= 1e-6] = p[i][np.abs(u) <= 1e-6]
    out[mid] = val
    return out


def test_worlds_load_with_their_data():
    ws = dynabarn.worlds("all")
    assert len(ws) == 60
    counts = {name: [len(w.dynamic) for w in dynabarn.worlds(name)] for name in ("easy", "medium", "hard")}
    assert min(counts["easy"]) >= 5 and max(counts["easy"]) <= 14
    assert min(counts["medium"]) >= 15 and max(counts["medium"]) <= 19
    assert min(counts["hard"]) >= 20 and max(counts["hard"]) <= 24
    assert sum(sum(c) for c in counts.values()) == 963
    w = dynabarn.world(0)
    assert w.start == pytest.approx(tuple(dynabarn.from_dynabarn((11.0, 0.0))))
    assert w.goal == pytest.approx(tuple(dynabarn.from_dynabarn((-9.0, 0.0))))
    assert len(w.obstacles) == 3 and w.optimal_time == 10.0
    assert dynabarn.difficulty(0) == "easy" and dynabarn.difficulty(25) == "medium" and dynabarn.difficulty(59) == "hard"
    assert dynabarn.world(3) is dynabarn.world(3)
    with pytest.raises(ValueError, match="0-59"):
        dynabarn.world(60)
    with pytest.raises(ValueError, match="split"):
        dynabarn.worlds("test")
    # The licence ships beside the data.
    from pathlib import Path
    lic = Path(dynabarn.__file__).resolve().parent.parent / "data" / "dynabarn" / "LICENSE"
    assert "MIT" in lic.read_text() or "Permission is hereby granted" in lic.read_text()


def test_playback_matches_the_spec_for_every_obstacle():
    rng = np.random.default_rng(0)
    worst = 0.0
    for i in range(60):
        w = dynabarn.world(i)
        for j, keys in enumerate(dynabarn.keyframes(i)):
            dur = w.dynamic[j]["duration"]
            # random times over several loops, every keyframe time exactly, both sides of the wrap
            t = np.concatenate([rng.uniform(0, 5 * dur, 300), keys[:, 0], keys[:, 0] + dur,
                                [dur - 1e-9, dur, dur + 1e-9, 3 * dur - 1e-7]])
            got = dynabarn.to_dynabarn(w.dynamic_positions(j, t))
            want = spec_positions(keys, dur, t)
            worst = max(worst, float(np.max(np.abs(got - want))))
    assert worst < 1e-9, worst


def test_quirks_speed_spikes_curves_off_the_field_and_the_wrap():
    peak_over_chord, off_field = [], 0.0
    for i in range(60):
        w = dynabarn.world(i)
        for j, keys in enumerate(dynabarn.keyframes(i)):
            dur = w.dynamic[j]["duration"]
            t = np.linspace(0, dur, 20001)[:-1]
            p = dynabarn.to_dynabarn(w.dynamic_positions(j, t))
            speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / (t[1] - t[0])
            chord = np.linalg.norm(np.diff(keys[:, 1:], axis=0), axis=1) / np.diff(keys[:, 0])
            peak_over_chord.append(speed.max() / chord.max())
            off_field = max(off_field, float(np.max(np.abs(p)) - 10.0))
            # the wrap: just before the end at the last keyframe, at the end back at the first
            before, at = dynabarn.to_dynabarn(w.dynamic_positions(j, [dur - 1e-9, dur]))
            assert np.allclose(before, keys[-1, 1:], atol=1e-6) and np.allclose(at, keys[0, 1:])
    assert max(peak_over_chord) > 5.0      # speed spikes next to short segments
    assert off_field > 0.5                 # curves that leave the field
    # every obstacle's speed stays below the bound the collision sweep uses (checked natively:
    # the sweep's sub-steps follow from it; here the sampled peak must not exceed the chord x 30)
    assert max(peak_over_chord) < 60.0


def _keyframed_map(keys, duration=None, robot_at=(5.0, 5.0), goal=(9.0, 9.0)):
    keys = [list(map(float, k)) for k in keys]
    d = {"shape": {"type": "circle", "center": keys[0][1:], "radius": 0.5}, "keyframes": keys}
    if duration is not None:
        d["duration"] = duration
    return Map.from_dict({"name": "kf", "size": [10.0, 10.0], "start": [*robot_at, 0.0], "goal": list(goal),
                          "start_goal_clearance": 0.0, "dynamic": [d]})


def test_closed_path_has_continuous_velocity_across_the_wrap():
    keys = [[0, 2, 2], [1, 4, 2], [2, 4, 4], [3, 2, 4], [4, 2, 2]]
    m = _keyframed_map(keys, robot_at=(8.0, 8.0), goal=(9.0, 1.0))
    eps = 1e-6
    a, b, c = m.dynamic_positions(0, [4 - eps, 4.0, 4 + eps])
    v_in, v_out = (b - a) / eps, (c - b) / eps
    assert np.allclose(v_in, v_out, atol=1e-3)  # m_0 = m_{n-1} = (p_1 - p_{n-2}) / 2
    assert np.allclose(v_out, np.array([4 - 2, 2 - 4]) / 2, atol=1e-3)  # per unit u, segment 1 s


def test_keyframe_validation_names_the_item():
    with pytest.raises(ValueError, match=r"dynamic\[0\]\.keyframes\[2\]\.t"):
        _keyframed_map([[0, 2, 2], [1, 3, 3], [1, 4, 4]])
    with pytest.raises(ValueError, match=r"keyframes\[0\]\.t"):
        _keyframed_map([[0.5, 2, 2], [1, 3, 3]])
    with pytest.raises(ValueError, match="duration"):
        _keyframed_map([[0, 2, 2], [1, 3, 3]], duration=0.5)
    with pytest.raises(ValueError, match=r"keyframes\[1\]"):
        _keyframed_map([[0, 2, 2], [1, float("nan"), 3]])
    with pytest.raises(ValueError, match=r"keyframes\[1\]: outside the map"):
        _keyframed_map([[0, 2, 2], [1, 30, 3]])
    with pytest.raises(ValueError, match="exactly one of"):
        Map.from_dict({"size": [10, 10], "goal": [9, 9], "start_goal_clearance": 0.0,
                       "dynamic": [{"shape": {"type": "circle", "center": [2, 2], "radius": 0.5},
                                    "keyframes": [[0, 2, 2], [1, 3, 3]], "velocity": [1, 0]}]})
    # JSON round trip keeps the keyframes
    m = _keyframed_map([[0, 2, 2], [1, 3, 3], [2.5, 4, 2]], duration=3.0)
    assert Map.from_dict(m.to_dict()).dynamic[0]["keyframes"] == [[0, 2, 2], [1, 3, 3], [2.5, 4, 2]]


def _still(obs):
    return np.tile(np.array([-1.0, 0.0], np.float32), (len(obs), 1))  # v = 0, omega = 0


def test_an_obstacle_that_jumps_onto_the_robot_collides():
    # Starts on the robot's spot, drives away; at world time 10 its loop wraps it back there.
    keys = [[0, 5, 5], [5, 5, 8.5], [10, 8.5, 8.5]]
    m = _keyframed_map(keys, robot_at=(5.0, 5.0), goal=(1.0, 1.0))
    still = PolicyController(_still, name="still")
    opts = dict(robot="jackal", max_steps=400, goal_tolerance=0.5)
    b = run_batch([m], [still], seeds=[0], phase=2.0, **opts)
    e = b.episodes[0][0][0]
    assert e.outcome == "collision" and e.phase == 2.0
    jackal_dt = iaofc.sim.episode.episode_options(0, robot="jackal").robot.dt
    assert e.time == pytest.approx(8.0, abs=2 * jackal_dt)  # world time 10 = 2 + 8
    # from phase 0 the obstacle starts on the robot: a collision at once
    e0 = run_batch([m], [still], seeds=[0], phase=0.0, **opts).episodes[0][0][0]
    assert e0.outcome == "collision" and e0.steps <= 1
    # an obstacle sweeping across a standing robot between two samples is still caught (swept)
    fast = _keyframed_map([[0, 1, 5], [0.3, 9, 5], [10, 9, 9]], robot_at=(5.0, 5.0), goal=(1.0, 9.0))
    ef = run_batch([fast], [still], seeds=[0], phase=0.01, **opts).episodes[0][0][0]
    assert ef.outcome == "collision" and ef.time < 0.5


def test_phase_is_drawn_from_the_seed_or_fixed():
    w = dynabarn.world(5)
    fis = iaofc.fuzzy.paper_controller(table=1)
    opts = iaofc.sim.barn.protocol_options(guidance="goal")
    b = run_batch([w], [fis], seeds=[1, 2, 1], **opts)
    p = [e.phase for e in b.episodes[0][0]]
    assert p[0] == p[2] and p[0] != p[1] and all(0 <= x < 3600 for x in p)
    fixed = run_batch([w], [fis], seeds=[1, 2], phase=12.5, **opts)
    assert [e.phase for e in fixed.episodes[0][0]] == [12.5, 12.5]
    # maps without keyframed obstacles start at phase 0 whatever the seed (their results unchanged)
    dyn = iaofc.sim.load_map("dynamic")
    assert run_episode(dyn, fis, seed=7).phase == 0.0
    # many seeds spread the phase over [0, 3600): a rough uniformity check
    phases = np.array([e.phase for e in run_batch([w], [fis], seeds=range(200), max_steps=1, **{
        k: v for k, v in opts.items() if k != "max_steps"}).episodes[0][0]])
    assert 0.3 < np.mean(phases) / 3600 < 0.7 and phases.std() / 3600 > 0.2
    with pytest.raises(ValueError, match="phase"):
        run_batch([w], [fis], seeds=[0], phase=-1.0, **opts)


def test_dynabarn_batches_are_deterministic_across_threads():
    ws = dynabarn.worlds("hard")[:4]
    fis = iaofc.fuzzy.paper_controller(table=1)
    opts = iaofc.sim.barn.protocol_options(guidance="goal")
    one = run_batch(ws, [fis], seeds=range(3), threads=1, **opts)
    two = run_batch(ws, [fis], seeds=range(3), threads=2, **opts)
    assert np.array_equal(one.cost, two.cost) and np.array_equal(one.time, two.time)
    assert math.isfinite(float(one.cost.sum()))


def test_generated_train_worlds_follow_the_recipe_and_never_reuse_the_benchmark():
    shipped = {tuple(map(tuple, np.round(k, 2).tolist())) for i in range(60) for k in dynabarn.keyframes(i)}
    ws = dynabarn.train_worlds(12, seed=3)
    assert [w.name for w in ws[:3]] == ["dynabarn-train-easy-3145728", "dynabarn-train-medium-3145729",
                                          "dynabarn-train-hard-3145730"]
    assert dynabarn.train_worlds(12, seed=3)[5] is ws[5]  # deterministic and cached
    for k, w in enumerate(ws):
        diff = ("easy", "medium", "hard")[k % 3]
        lo, hi = dynabarn.COUNTS[diff]
        assert lo <= len(w.dynamic) <= hi
        vlo, vhi = dynabarn.SPEEDS[diff]
        for o in w.dynamic:
            keys = np.array(o["keyframes"])
            world_keys = np.column_stack([keys[:, 0], dynabarn.to_dynabarn(keys[:, 1:])])
            assert tuple(map(tuple, np.round(world_keys, 2).tolist())) not in shipped
            t, xy = world_keys[:, 0], world_keys[:, 1:]
            assert t[0] == 0 and np.all(np.diff(t) > 0) and o["duration"] == t[-1]
            assert np.all(np.abs(xy) <= 10 + 1e-9)
            for end in (xy[0], xy[-1]):  # both ends on the field's border
                assert np.isclose(np.max(np.abs(end)), 10.0, atol=0.011)
            # chord speeds in the band, up to the times' rounding to 0.01 s
            seg, dt = np.linalg.norm(np.diff(xy, axis=0), axis=1), np.diff(t)
            assert np.all(seg / np.maximum(dt - 0.0101, 1e-9) >= vlo - 1e-9)
            assert np.all(seg / (dt + 0.0101) <= vhi + 1e-9)
    assert dynabarn.generate_keyframes("hard", 1) != dynabarn.generate_keyframes("hard", 2)
    with pytest.raises(ValueError, match="difficulty"):
        dynabarn.generate_keyframes("extreme", 0)


def test_protocol_reports_overall_and_per_difficulty_with_the_intended_metric():
    c = iaofc.fuzzy.paper_controller(table=1)
    r = dynabarn.evaluate(c, worlds=[0, 25, 45], runs=2, progress=False)
    assert [p["world"] for p in r.per_world] == [0, 25, 45]
    assert set(r.by_difficulty) == {"easy", "medium", "hard"}
    assert r.by_difficulty["hard"]["Avg Success"] == r.per_world[2]["success"]
    for row in r.runs:  # OT = 10 s: a success scores 10 / clip(T, 20, 80), a failure 0
        want = 10.0 / min(max(row["time"], 20.0), 80.0) if row["outcome"] == "goal" else 0.0
        assert row["metric"] == pytest.approx(want) and row["optimal_time"] == 10.0
        assert 0 <= row["phase"] < 3600
    assert "phase" in r.to_csv("run").splitlines()[0]
    assert "| hard |" in r.to_markdown()
    # the same arguments give the same result on 1 and 2 threads; runs differ by phase
    r1 = dynabarn.evaluate(c, worlds=[0, 25, 45], runs=2, progress=False, threads=1)
    assert r1.runs == r.runs
    assert r.runs[0]["phase"] != r.runs[1]["phase"]
    # generated worlds are run as given, labelled by name
    g = dynabarn.evaluate(c, worlds=dynabarn.train_worlds(2), runs=1, progress=False)
    assert [p["world"] for p in g.per_world] == ["dynabarn-train-easy-0", "dynabarn-train-medium-1"]
    with pytest.raises(ValueError, match="twice"):
        dynabarn.evaluate(c, worlds=[1, 1], runs=1, progress=False)
    with pytest.raises(ValueError, match="worlds"):
        dynabarn.evaluate(c, worlds={1: 2}, runs=1, progress=False)
