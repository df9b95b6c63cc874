"""iaofc.sim.PolicyController (a Python Controller, driven through the native trampoline): a policy
scored by run_batch / run_episode equals the same
policy driven through NavigationEnv, episode by episode; bad policies are refused by name."""
import numpy as np
import pytest

import iaofc.fuzzy as fuzzy
import iaofc.sim as sim

gym = pytest.importorskip("gymnasium")
import iaofc.gym as igym  # noqa: E402


def steer_to_goal(obs):
    """Drive towards the goal, slow down and turn away from close obstacles (row-wise)."""
    a = np.empty((len(obs), 2), np.float32)
    front = obs[:, 1]
    a[:, 0] = np.clip(2 * front - 1, -0.6, 1)
    a[:, 1] = np.clip(-3 * obs[:, 3] + 1.5 * (obs[:, 0] - obs[:, 2]) * (front < 0.8), -1, 1)
    return a


def env_rollout(map_name, seed, **options):
    env = igym.NavigationEnv(map_name, **options)
    obs, _ = env.reset(seed=seed)
    while True:
        obs, _, te, tr, info = env.step(steer_to_goal(obs[None])[0])
        if te or tr:
            return info


def test_policy_controller_in_run_batch_equals_the_env_rollout():
    maps, seeds = ["static-simple", "dynamic"], [0, 3, 11]
    opts = dict(noise_sigma=0.04, dropout=0.05, max_steps=600)
    calls = []

    def policy(obs):
        calls.append(len(obs))
        return steer_to_goal(obs)

    pc = sim.PolicyController(policy, name="steer")
    b = sim.run_batch(maps, [fuzzy.paper_controller(1), pc], seeds=seeds, **opts)
    assert b.shape == (2, 2, 3) and b[1, 0, 0].controller == "steer"
    # A PolicyController is a Controller like any other: one call per step of each episode, with
    # that episode's row.
    assert set(calls) == {1} and len(calls) == b.steps[1].sum()
    for mi, m in enumerate(maps):
        for si, s in enumerate(seeds):
            info, ep = env_rollout(m, s, **opts), b[1, mi, si]
            assert ep.outcome == info["outcome"] and ep.steps == info["steps"]
            for k in ("cost", "path_length", "time", "min_clearance", "mean_clearance", "final_distance",
                      "heading_smoothness", "omega_smoothness"):
                assert getattr(ep, k) == info[k], (m, s, k)
    # The native controller's episodes are those run_batch gives without the policy.
    alone = sim.run_batch(maps, [fuzzy.paper_controller(1)], seeds=seeds, **opts)
    assert np.array_equal(alone.cost[0], b.cost[0])
    outcomes = set(b.outcome[1].ravel())
    assert outcomes & {"goal", "collision"}, outcomes  # the policy actually drives somewhere


def test_policy_controller_in_run_episode_with_trace():
    pc = sim.PolicyController(steer_to_goal)
    ep = sim.run_episode("static-simple", pc, seed=2, trace=True)
    info = env_rollout("static-simple", 2)
    assert ep.controller == "steer_to_goal" and ep.cost == info["cost"] and ep.steps == info["steps"]
    # The trace's commands are the actions scaled: v = (a0 + 1) / 2 * v_max, omega = a1 * omega_max.
    tr = ep.trace
    obs = np.column_stack([tr["DistanceFrontLeft"], tr["DistanceFront"], tr["DistanceFrontRight"],
                           tr["AngleGoal"], tr["DistanceGoal"], tr["Turn"]]).astype(np.float32)
    a = steer_to_goal(obs).astype(np.float64)
    assert np.allclose(tr["v"], (a[:, 0] + 1) / 2 * 30, atol=1e-5)
    assert np.allclose(tr["omega"], a[:, 1] * 2, atol=1e-5)
    assert ep.path().shape == (ep.steps + 1, 2)


def test_bad_policies_are_refused_by_name():
    with pytest.raises(TypeError, match="callable"):
        sim.PolicyController(3)
    with pytest.raises(TypeError, match="name"):
        sim.PolicyController(steer_to_goal, name=5)
    bad = sim.PolicyController(lambda o: np.zeros((len(o), 3)), name="wide")
    with pytest.raises(ValueError, match="'wide'.*shape"):
        sim.run_batch(["static-simple"], [bad])
    with pytest.raises(TypeError, match="wheels"):
        sim.run_batch(["static-simple"], [sim.PolicyController(steer_to_goal)], wheels=3)
    with pytest.raises(ValueError, match="seed"):
        sim.run_episode("static-simple", sim.PolicyController(steer_to_goal), seed=-1)


def test_policy_controller_in_barn_evaluate_replays_through_the_env():
    barn = pytest.importorskip("iaofc.sim.barn")
    pc = sim.PolicyController(steer_to_goal, name="steer")
    worlds = barn.worlds("train")[:2]
    r = barn.evaluate(pc, worlds=worlds, runs=2, guidance="goal", progress=False)
    assert r.controller == "steer" and len(r.runs) == 4
    # Each run replays through NavigationEnv with the options evaluate gave run_batch.
    opts = dict(r.options)
    for row in r.runs:
        env = igym.NavigationEnv(barn.world(row["world"]), **opts)
        obs, _ = env.reset(seed=row["seed"])
        while True:
            obs, _, te, tr, info = env.step(steer_to_goal(obs[None])[0])
            if te or tr:
                break
        assert info["outcome"] == row["outcome"] and info["time"] == row["time"]
        assert info["path_length"] == row["path_length"]
