"""Gymnasium environments (docs/gym.md): check_env without warnings, the vector env
bit-identical to the single env step by step, NEXT_STEP autoreset, seeding, the default reward
against a hand computation, a custom reward, bad arguments refused by name."""
import math
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env, data_equivalence  # noqa: E402
from gymnasium.vector import AutoresetMode  # noqa: E402

import iaofc.gym as igym  # noqa: E402
import iaofc.sim as sim  # noqa: E402
from iaofc._core import sim as _native  # noqa: E402


def empty_map(goal=(450, 450), start=(10, 10, 0), obstacles=()):
    return {"name": "t", "size": [500, 500], "start": list(start), "goal": list(goal),
            "obstacles": list(obstacles)}


def random_actions(seed, n, shape):
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1, 1, (n, *shape)).astype(np.float32)
    a[..., 0] = np.abs(a[..., 0])  # mostly forward, so that episodes end in all three ways
    return a


@pytest.mark.parametrize("render_mode", [None, "rgb_array"])
def test_check_env_passes_without_warnings(render_mode):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make("iaofc/Navigation-v0", render_mode=render_mode)
        check_env(env.unwrapped)
        if render_mode:
            env.reset(seed=0)
            frame = env.render()
            assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
        env.close()
        # Options other than the defaults too (one map, noise, short episodes).
        check_env(igym.NavigationEnv("static-complex", noise_sigma=0.05, dropout=0.1, max_steps=50),
                  skip_render_check=True)


def test_defaults_are_the_paper_robot_with_three_rays_on_the_builtin_maps():
    env = igym.NavigationEnv()
    assert [m.name for m in env.maps] == list(sim.builtin_maps())
    assert env.observation_space.shape == (6,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,) and np.all(env.action_space.low == -1)
    o = env._s.options
    assert (o.robot.radius, o.robot.v_max, o.robot.omega_max, o.robot.ray_range, o.max_steps) == (5, 30, 2, 100, 2000)
    v = igym.NavigationVectorEnv(3)
    assert v.observation_space.shape == (3, 6) and v.action_space.shape == (3, 2)
    assert v.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


def test_vector_env_checks_like_check_env():
    """What check_env checks of an Env, for the vector env (Gymnasium has no vector checker)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = gym.make_vec("iaofc/Navigation-v0", num_envs=4, vectorization_mode="vector_entry_point")
        assert isinstance(v, igym.NavigationVectorEnv)
        o1, i1 = v.reset(seed=123)
        o2, _ = v.reset()
        o3, _ = v.reset(seed=123)
        o4, _ = v.reset()
        assert o1 in v.observation_space and o2 in v.observation_space
        assert data_equivalence(o1, o3, exact=True) and data_equivalence(o2, o4, exact=True)
        o5, i5 = v.reset(seed=456)
        assert o5 in v.observation_space  # (the built-in maps all start with nothing in sight)
        assert list(i5["episode_seed"]) == [456, 457, 458, 459] != list(i1["episode_seed"])
        v.action_space.seed(0)
        a = v.action_space.sample()
        v.reset(seed=123)
        obs, rew, term, trunc, info = v.step(a)
        assert obs in v.observation_space and obs.dtype == np.float32
        assert rew.shape == (4,) and rew.dtype == np.float64
        assert term.dtype == bool and trunc.dtype == bool and isinstance(info, dict)
        # Determinism of a step, and no returned data shared between calls.
        v.reset(seed=123)
        obs_b, rew_b, *_ = v.step(a)
        assert data_equivalence((obs, rew), (obs_b, rew_b), exact=True)
        assert not np.shares_memory(obs, obs_b) and not np.shares_memory(o1, o3)
        v.close()


def run_single(env_seed, actions, **kw):
    """A NavigationEnv driven by actions, reset() (unseeded) after each episode's end, laid out
    as the NEXT_STEP vector env would return it."""
    env = igym.NavigationEnv(**kw)
    obs, _ = env.reset(seed=env_seed)
    rows = [(obs, 0.0, False, False, None)]
    ended = False
    for a in actions:
        if ended:
            obs, _ = env.reset()
            rows.append((obs, 0.0, False, False, None))
            ended = False
            continue
        obs, r, te, tr, info = env.step(a)
        rows.append((obs, r, te, tr, info or None))
        ended = te or tr
    return rows


def test_vector_env_is_bit_identical_to_the_single_env_step_by_step():
    n, steps, seed = 5, 400, 10
    # Truncations, noise, four maps (the built-in ones and a short open run to the goal).
    short = {"name": "short", "size": [300, 300], "start": [100, 100], "goal": [200, 200]}
    kw = dict(map_or_maps=[*sim.builtin_maps(), short], max_steps=90, noise_sigma=0.03, dropout=0.05)
    acts = random_actions(1, steps, (n, 2))
    acts[:, :2, 1] *= 0.05  # two nearly straight drivers: they reach the goal of the short map
    v = igym.NavigationVectorEnv(n, **kw)
    obs, _ = v.reset(seed=seed)
    vec = [(obs, np.zeros(n), np.zeros(n, bool), np.zeros(n, bool), {})]
    for a in acts:
        vec.append(v.step(a))
    seen = {"goal": 0, "collision": 0, "timeout": 0}
    for i in range(n):
        single = run_single(seed + i, acts[:, i], **kw)
        for t, (obs, r, te, tr, info) in enumerate(single):
            vo, vr, vte, vtr, vinfo = vec[t]
            assert np.array_equal(vo[i], obs), (i, t)
            assert vr[i] == r and vte[i] == te and vtr[i] == tr, (i, t)
            if info is None:
                assert not vinfo.get("_cost", np.zeros(n, bool))[i]
                continue
            assert vinfo["_cost"][i]
            seen[info["outcome"]] += 1
            assert vinfo["outcome"][i] == info["outcome"]
            for k in ("steps", "time", "path_length", "cost", "min_clearance", "mean_clearance",
                      "heading_smoothness", "omega_smoothness", "final_distance", "episode_seed"):
                assert vinfo[k][i] == info[k], (i, t, k)
            assert v.maps[vinfo["map"][i]].name == info["map"]
    assert all(c > 0 for c in seen.values()), seen  # every kind of ending was compared


def test_results_do_not_depend_on_threads():
    n = 3 * 64  # environments enough for 3 threads (at least 64 each)
    acts = random_actions(2, 100, (n, 2))
    out = []
    for threads in (1, 2, 3):
        v = igym.NavigationVectorEnv(n, threads=threads, max_steps=60)
        assert v._s.native.threads == threads
        rows = [v.reset(seed=7)[0]]
        for a in acts:
            o, r, te, tr, _ = v.step(a)
            rows.append(np.concatenate([o.ravel(), r, te, tr]))
        out.append(np.concatenate([np.ravel(x) for x in rows]))
    assert np.array_equal(out[0], out[1]) and np.array_equal(out[0], out[2])


def test_next_step_autoreset_ignores_the_action_and_starts_the_next_episode():
    v = igym.NavigationVectorEnv(2, "static-simple", max_steps=5)
    v.reset(seed=3)
    a = np.array([[1, 0], [1, 0]], np.float32)
    for _ in range(4):
        _, _, te, tr, info = v.step(a)
        assert not (te.any() or tr.any()) and info == {}
    _, r, te, tr, info = v.step(a)
    assert tr.all() and not te.any() and info["_steps"].all() and (info["steps"] == 5).all()
    assert list(info["outcome"]) == ["timeout", "timeout"]
    # The next step resets: whatever the actions, the first observation of the next episode.
    o1, r1, te1, tr1, info1 = v.step(np.array([[1, 1], [-1, -1]], np.float32))
    assert (r1 == 0).all() and not te1.any() and not tr1.any() and info1 == {}
    single = igym.NavigationEnv("static-simple", max_steps=5)
    single.reset(seed=4)
    o_next, info_next = single.reset()
    assert np.array_equal(o1[1], o_next)
    assert info_next["episode_seed"] == _native.next_episode_seed(4, 1)
    # ... and its episode counts from there: 5 more steps to the next truncation.
    for k in range(5):
        _, _, te, tr, _ = v.step(a)
        assert tr.all() == (k == 4)


def test_reset_seeding():
    env = igym.NavigationEnv(noise_sigma=0.1)
    o1, i1 = env.reset(seed=42)
    o2, i2 = env.reset(seed=42)
    assert np.array_equal(o1, o2) and i1 == i2 == {"map": i1["map"], "episode_seed": 42}
    # An episode's map is drawn from its seed, uniformly among the maps.
    draws = np.array([_native.draw_map(s, 3) for s in range(3000)])
    assert set(draws) == {0, 1, 2} and np.all(np.abs(np.bincount(draws) - 1000) < 100)
    assert env.maps[_native.draw_map(42, 3)].name == i1["map"]
    # Unseeded resets continue the seed's sequence of episodes, the same way every time.
    seq = [env.reset()[1]["episode_seed"] for _ in range(3)]
    assert seq == [_native.next_episode_seed(42, k) for k in (1, 2, 3)]
    env.reset(seed=42)
    assert [env.reset()[1]["episode_seed"] for _ in range(3)] == seq
    assert len(set(seq + [42])) == 4
    # Vector env: env i gets seed s + i; a list gives one seed per env.
    v = igym.NavigationVectorEnv(3)
    _, info = v.reset(seed=100)
    assert list(info["episode_seed"]) == [100, 101, 102]
    _, info = v.reset(seed=[5, 9, 1])
    assert list(info["episode_seed"]) == [5, 9, 1]
    # The map can be chosen; and reset_mask resets only some envs.
    _, info = v.reset(seed=0, options={"map": "dynamic"})
    assert [v.maps[k].name for k in info["map"]] == ["dynamic"] * 3
    _, info = v.reset(seed=0, options={"map": ["dynamic", 0, "static-complex"]})
    assert [v.maps[k].name for k in info["map"]] == ["dynamic", v.maps[0].name, "static-complex"]
    _, info = v.reset(seed=0)
    _, info = v.reset(options={"reset_mask": np.array([True, False, False])})
    assert list(info["episode_seed"]) == [_native.next_episode_seed(0, 1), 1, 2]
    # Never seeded: a seed from Gymnasium's np_random, still reproducible from reset(seed=...).
    e = igym.NavigationEnv()
    _, info = e.reset()
    assert isinstance(info["episode_seed"], np.uint64)


def unicycle(q, v, w, t):
    x, y, th = q
    if abs(w * t) < 1e-9:
        return x + v * t * math.cos(th + 0.5 * w * t), y + v * t * math.sin(th + 0.5 * w * t), th + w * t
    return (x + v / w * (math.sin(th + w * t) - math.sin(th)), y - v / w * (math.cos(th + w * t) - math.cos(th)),
            th + w * t)


def test_default_reward_against_a_hand_computation():
    goal = np.array([450.0, 450.0])
    env = igym.NavigationEnv(empty_map(start=(10, 10, 0)))
    obs, _ = env.reset(seed=0)
    # At the start: heading 0, goal at 45 degrees on the left: AngleGoal = -0.25, DistanceGoal 1.
    assert obs[3] == pytest.approx(-0.25) and obs[4] == 1 and obs[5] == 0
    d_start = math.hypot(440, 440)
    q = (10.0, 10.0, 0.0)
    for a in ([0.6, 0.5], [1.0, -0.2], [0.0, 1.0], [-1.0, 0.3]):
        a0, a1 = (float(np.float32(x)) for x in a)  # the action space is float32
        v, w = (a0 + 1) / 2 * 30, a1 * 2
        q2 = unicycle(q, v, w, 0.1)
        d0, d1 = np.linalg.norm(goal - q[:2]), np.linalg.norm(goal - q2[:2])
        _, r, te, tr, _ = env.step(np.array(a, np.float32))
        assert r == pytest.approx(10 * (d0 - d1) / d_start - 0.01, abs=1e-12)
        assert not te and not tr
        q = q2
    # A collision costs 10 more; reaching the goal earns 10.
    env = igym.NavigationEnv(empty_map(start=(100, 250, 0), obstacles=[
        {"type": "rect", "center": [108.5, 250], "size": [3, 100]}]), reward={"collision": 7.5})
    env.reset(seed=0)
    _, r, te, _, info = env.step(np.array([1, 0], np.float32))
    assert te and info["outcome"] == "collision"
    # The sweep stops the disc at the first sub-step where it overlaps the wall (face x = 107):
    # past x = 102, within one sub-step (1.25) of it.
    x = info["path_length"] + 100
    assert 102 < x <= 103.25 and env._s.pose(0)[0] == pytest.approx(x)
    g = np.array([450.0, 450.0])
    prog = (np.linalg.norm(g - [100, 250]) - np.linalg.norm(g - [x, 250])) / np.linalg.norm(g - [100, 250])
    assert r == pytest.approx(10 * prog - 0.01 - 7.5, abs=1e-9)
    env = igym.NavigationEnv(empty_map(start=(100, 100, 0), goal=(112, 100)), reward={"goal": 3, "time": 0})
    env.reset(seed=0)
    _, r, te, _, info = env.step(np.array([1, 0], np.float32))  # 3 units: within 10 of the goal
    assert te and info["outcome"] == "goal"
    assert r == pytest.approx(10 * 3 / 12 + 3, abs=1e-9)


def test_custom_reward_callable_sees_the_batch_arrays():
    calls = []

    def reward(batch):
        calls.append(batch["observation"].shape)
        return -batch["distance"]

    env = igym.NavigationEnv(empty_map(), reward=reward)
    env.reset(seed=1)
    _, r, *_ = env.step(np.array([1, 0], np.float32))
    x, y, _ = env._s.pose(0)
    assert r == pytest.approx(-math.hypot(450 - x, 450 - y)) and calls == [(1, 6)]
    v = igym.NavigationVectorEnv(3, empty_map(), reward=reward, max_steps=1)
    v.reset(seed=0)
    _, r, _, tr, _ = v.step(np.zeros((3, 2), np.float32))
    assert tr.all() and (r < 0).all()
    _, r, *_ = v.step(np.zeros((3, 2), np.float32))
    assert (r == 0).all()  # autoreset steps earn nothing, whatever the callable says


def test_barn_env_is_registered_under_the_challenges_conditions(monkeypatch):
    # docs/gym.md, "Registered environments" (issue 20.20: it said BARN-v0 raised NotImplementedError)
    assert "iaofc/BARN-v0" in gym.registry
    from iaofc.gym import envs
    from iaofc.sim import barn

    train = envs.barn_train_worlds()
    assert train == barn.worlds("train").indices and len(train) == 250
    assert not set(train) & set(barn.worlds("test").indices)
    # reading all 250 worlds takes seconds: the env is built on three of them
    monkeypatch.setattr(envs, "barn_train_worlds", lambda: train[:3])
    env = gym.make("iaofc/BARN-v0", max_steps=30)
    cfg = env.unwrapped._cfg
    assert [m.name for m in cfg.maps] == [barn.world(i).name for i in train[:3]]
    assert (cfg.robot, cfg.guidance, cfg.sensor) == ("jackal_challenge_skid", "costmap", "laser")
    obs, _ = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    for _ in range(30):
        obs, r, term, trunc, _ = env.step(np.array([0.5, 0.0], np.float32))
        assert np.isfinite(r) and env.observation_space.contains(obs)
        if term or trunc:
            break
    with pytest.raises(TypeError, match="iaofc/BARN-v0 fixes guidance, robot"):
        gym.make("iaofc/BARN-v0", robot="paper", guidance="goal")


def test_the_documented_robot_presets_are_the_accepted_ones():
    # docs/gym.md points to ROBOTS (it once said robot="jackal" was refused) and docs/sim.md
    # documents every preset in its own section; each is accepted; the policy-search example's
    # docstring describes the barn.evaluate call it makes.
    import re
    from pathlib import Path

    from iaofc.gym.envs import ROBOTS

    repo = Path(__file__).resolve().parents[2]
    gym_md = (repo / "docs" / "gym.md").read_text()
    assert "NotImplementedError" not in gym_md  # BARN-v0 is made (test above)
    line = next(ln for ln in gym_md.split("\n- ") if ln.startswith("`robot`"))
    assert "iaofc.gym.ROBOTS" in line and not re.findall(r'`"(\w+)"`', line)  # names not restated
    sim_md = (repo / "docs" / "sim.md").read_text()
    sections = re.findall(r'^### .*\(`robot="(\w+)"`\)$', sim_md, flags=re.M)
    assert sorted(sections) == sorted(r for r in ROBOTS if r != "paper")
    for robot in ROBOTS:
        assert igym.NavigationEnv(robot=robot)._cfg.robot == robot
    doc = (repo / "examples" / "gym_policy_search.py").read_text().split('"""')[1]
    assert "fallback" not in doc and 'guidance="goal"' in doc
    assert 'guidance="goal"' in (repo / "examples" / "gym_policy_search.py").read_text().split('"""', 2)[2]


@pytest.mark.parametrize("kwargs, exc, match", [
    (dict(sensor="sonar"), ValueError, "sensor"),
    (dict(laser={"beams": 10}), ValueError, "laser options need sensor='laser'"),
    (dict(sensor="laser", laser={"beams": 0}), ValueError, "laser.beams"),
    (dict(sensor="laser", laser={"colour": 1}), TypeError, "colour"),
    (dict(sensor="laser", laser={"fov_deg": "wide"}), TypeError, "laser.fov_deg"),
    (dict(sensor=3), TypeError, "sensor"),
    (dict(guidance="nowhere"), ValueError, "guidance"),
    (dict(robot="rover"), ValueError, "robot"),
    (dict(robot="r2d2"), ValueError, "robot"),
    (dict(reward={"speed": 1}), TypeError, "speed"),
    (dict(reward={"time": float("nan")}), ValueError, "reward.time"),
    (dict(reward={"goal": "big"}), TypeError, "reward.goal"),
    (dict(reward=3), TypeError, "reward"),
    (dict(max_steps=0), ValueError, "max_steps"),
    (dict(max_steps=2.5), TypeError, "max_steps"),
    (dict(radius=-1), ValueError, "radius"),
    (dict(wheels=4), TypeError, "wheels"),
    (dict(include_scan=True), ValueError, "include_scan"),
    (dict(render_mode="human"), ValueError, "render_mode"),
    (dict(map_or_maps=[]), ValueError, "map_or_maps"),
    (dict(map_or_maps=["static-simple", "nope"]), ValueError, r"map_or_maps\[1\]"),
    (dict(map_or_maps=5), TypeError, "map_or_maps"),
])
def test_bad_arguments_are_refused_by_name(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        igym.NavigationEnv(**kwargs)


def test_bad_vector_and_reset_arguments_are_refused_by_name():
    for kw, exc, match in [(dict(num_envs=0), ValueError, "num_envs"), (dict(num_envs=2.0), TypeError, "num_envs"),
                           (dict(num_envs=2, threads=0), ValueError, "threads"),
                           (dict(num_envs=2, copy="yes"), TypeError, "copy"),
                           (dict(num_envs=2, render_mode="rgb_array"), ValueError, "render_mode")]:
        with pytest.raises(exc, match=match):
            igym.NavigationVectorEnv(**kw)
    env = igym.NavigationEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, np.float32))
    for kw, match in [(dict(seed=-1), "seed"), (dict(seed=1.5), "seed"), (dict(options={"map": "nope"}), "map"),
                      (dict(options={"map": 3}), "map"), (dict(options={"colour": 1}), "colour")]:
        with pytest.raises(ValueError, match=match):
            env.reset(**kw)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(3, np.float32))
    v = igym.NavigationVectorEnv(2)
    v.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        v.step(np.zeros((3, 2), np.float32))
    for kw, match in [(dict(seed=[1]), "seed"), (dict(seed=[1, -2]), r"seed\[1\]"),
                      (dict(seed=2**64 - 1), "seed"), (dict(options={"reset_mask": [1, 0]}), "reset_mask")]:
        with pytest.raises(ValueError, match=match):
            v.reset(**kw)


def test_actions_outside_the_box_are_clipped_and_nan_reads_zero():
    def first_step(a):
        env = igym.NavigationEnv(empty_map())
        env.reset(seed=0)
        return env.step(np.array(a, np.float32))[0]

    assert np.array_equal(first_step([5, -9]), first_step([1, -1]))
    assert np.array_equal(first_step([np.nan, np.nan]), first_step([0, 0]))
    # +-inf are out of range like any other value (issue 20.6): clipped, not read as NaN
    assert np.array_equal(first_step([np.inf, -np.inf]), first_step([1, -1]))
    assert np.array_equal(first_step([-np.inf, np.inf]), first_step([-1, 1]))
    assert not np.array_equal(first_step([np.inf, 0]), first_step([0, 0]))


def test_vector_actions_of_inf_are_clipped():
    v = igym.NavigationVectorEnv(3, empty_map())
    v.reset(seed=0)
    inf = np.float32(np.inf)
    obs = v.step(np.array([[inf, -inf], [1, -1], [0, 0]], np.float32))[0]
    w = igym.NavigationVectorEnv(3, empty_map())
    w.reset(seed=0)
    ref = w.step(np.array([[1, -1], [1, -1], [0, 0]], np.float32))[0]
    assert np.array_equal(obs, ref)


def test_vector_step_before_reset_raises_like_the_single_env():
    env = igym.NavigationEnv(empty_map())
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, np.float32))
    v = igym.NavigationVectorEnv(3, empty_map())
    with pytest.raises(RuntimeError, match=r"NavigationVectorEnv.step: call reset\(\) first"):
        v.step(np.zeros((3, 2), np.float32))
    # a partial reset leaves the others unstarted: still refused, naming them
    v.reset(seed=0, options={"reset_mask": np.array([True, False, True])})
    with pytest.raises(RuntimeError, match=r"\[1\] never reset"):
        v.step(np.zeros((3, 2), np.float32))
    v.reset(seed=0)
    v.step(np.zeros((3, 2), np.float32))


def test_laser_sensor_and_raw_scan():
    """sensor="laser": the readings are the scan's sectors; include_scan appends every beam."""
    kw = dict(sensor="laser", laser={"beams": 181, "fov_deg": 270}, include_scan=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(igym.NavigationEnv("static-complex", max_steps=40, **kw), skip_render_check=True)
    env = igym.NavigationEnv("static-simple", **kw)
    assert env.observation_space.shape == (6 + 181,)
    obs, _ = env.reset(seed=0)
    for _ in range(30):
        obs, *_ = env.step(np.array([1, 0.1], np.float32))
    # The beams are World.scan's noiseless ranges / laser range (no noise here).
    m = sim.load_map("static-simple")
    ranges, _ = _native.World(m.native).scan(env._s.pose(0), env._s.options.robot)
    assert np.array_equal(obs[6:], np.clip(ranges / 100.0, 0, 1).astype(np.float32))
    assert (obs[6:] < 1).any()  # something is in sight
    # The vector env with the laser is the single env, step by step.
    acts = random_actions(4, 60, (3, 2))
    v = igym.NavigationVectorEnv(3, max_steps=25, noise_sigma=0.02, **kw)
    vo = [v.reset(seed=20)[0]] + [v.step(a)[0] for a in acts]
    for i in range(3):
        single = run_single(20 + i, acts[:, i], max_steps=25, noise_sigma=0.02, **kw)
        assert all(np.array_equal(vo[t][i], row[0]) for t, row in enumerate(single))


def test_path_guidance_and_its_progress_reward():
    """guidance="path": AngleGoal / DistanceGoal refer to the look-ahead point and the share of
    the planned path left; the progress reward is the decrease of that share."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(igym.NavigationEnv("static-complex", guidance="path", max_steps=40), skip_render_check=True)
    env = igym.NavigationEnv("static-complex", guidance="path", reward={"time": 0.0})
    obs, _ = env.reset(seed=0)
    assert obs[4] == 1
    left = [1.0]
    total = 0.0
    for _ in range(20):
        obs, r, te, tr, _ = env.step(np.array([1, 0], np.float32))
        total += r
        assert r == pytest.approx(10 * (left[-1] - float(np.float32(obs[4]))), abs=1e-6) and r >= 0
        left.append(float(obs[4]))
        if te or tr:
            break
    assert total > 0 and left[-1] < 1
    v = igym.NavigationVectorEnv(2, "static-complex", guidance="path", max_steps=30)
    acts = random_actions(5, 50, (2, 2))
    vo = [v.reset(seed=3)[0]] + [v.step(a)[0] for a in acts]
    for i in range(2):
        single = run_single(3 + i, acts[:, i], map_or_maps="static-complex", guidance="path", max_steps=30)
        assert all(np.array_equal(vo[t][i], row[0]) for t, row in enumerate(single))


def test_native_step_writes_into_the_bound_arrays_only():
    """The binding checks the output arrays once (bind_outputs) and a step passes the actions
    alone: unbound or mis-shaped arrays are refused by name, and the arrays stay alive with
    the native env."""
    from iaofc.sim.vector_env import VectorStepper

    s = VectorStepper([sim.load_map(empty_map())], 2)
    nat = _native.VectorEnv([m.native for m in s.maps], s.options, s.weights, 2, True)
    with pytest.raises(ValueError, match="bind_outputs"):
        nat.step(np.zeros((2, 2), np.float32))
    outs = [np.zeros((2, 6), np.float32), np.zeros(2), *(np.zeros(2, bool) for _ in range(4)),
            np.zeros((2, _native.VECTOR_NUM_METRICS)), np.zeros(2), np.zeros(2)]
    bad = list(outs)
    bad[1] = np.zeros(3)
    with pytest.raises(ValueError, match="reward: expected shape"):
        nat.bind_outputs(*bad)
    nat.bind_outputs(*outs)
    nat.reset(np.arange(2, dtype=np.int64), np.array([0, 1], np.uint64), None, outs[0])
    obs, reward, distance = outs[0], outs[1], outs[7]
    del outs, bad
    with pytest.raises(ValueError, match="actions: expected shape"):
        nat.step(np.zeros((3, 2), np.float32))
    nat.step(np.ones((2, 2), np.float32))  # full speed, turning left
    # The first step of the empty map: progress of 30 * 0.1 along the arc, minus the time cost.
    assert np.all(reward != 0) and np.all(distance > 0)
    assert obs[0, 1] == 1.0  # nothing ahead: DF reads 1
