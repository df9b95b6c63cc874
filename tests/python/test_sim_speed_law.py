"""The fuzzy speed law as an episode option (slow_distance, min_fraction): it overrides the
controller's own law for that episode, so that a .fis file (which cannot carry the law) runs
with the law it was tuned with."""
import numpy as np
import pytest

import iaofc
from iaofc.tuning import evaluate_controller
from iaofc import fuzzy, sim
from iaofc.sim.controllers import FuzzyController


def _trace(ep):
    return np.column_stack([ep.trace["x"], ep.trace["y"]])


def test_episode_law_equals_the_controller_law():
    sys1 = fuzzy.paper_controller(1)
    own = sim.run_episode("static-complex", FuzzyController(sys1, slow_distance=0.3, min_fraction=0.0), trace=True)
    by_option = sim.run_episode("static-complex", FuzzyController(sys1), slow_distance=0.3, min_fraction=0.0,
                                trace=True)
    default = sim.run_episode("static-complex", FuzzyController(sys1), trace=True)
    assert own.steps == by_option.steps
    assert np.array_equal(_trace(own), _trace(by_option))
    assert not (own.steps == default.steps and np.array_equal(_trace(own), _trace(default)))


def test_speed_law_bounds_the_speed():
    # v = v_max * clamp(d_min / slow_distance, min_fraction, 1): with min_fraction 1 the robot
    # always drives at v_max; with a huge slow_distance and min_fraction 0.1, never above
    # v_max * max(0.1, 1 / slow_distance).
    fast = sim.run_episode("static-simple", fuzzy.paper_controller(1), min_fraction=1.0, trace=True)
    v = np.hypot(np.diff(fast.trace["x"]), np.diff(fast.trace["y"])) / 0.1
    # chords of the arcs: within 1e-3 of v_max (the last step stops at the goal)
    assert np.allclose(v[:-1], 30.0, rtol=1e-3) and v.max() <= 30.0 + 1e-9
    slow = sim.run_episode("static-simple", fuzzy.paper_controller(1), slow_distance=20.0, min_fraction=0.1,
                           trace=True, max_steps=50)
    v = np.hypot(np.diff(slow.trace["x"]), np.diff(slow.trace["y"])) / 0.1
    assert v.max() <= 30.0 * 0.1 + 1e-9  # readings are <= 1, so d_min / 20 < 0.1 everywhere


@pytest.mark.parametrize("kw, match", [
    (dict(slow_distance=0.0), "^slow_distance"),
    (dict(slow_distance=float("inf")), "^slow_distance"),
    (dict(min_fraction=1.5), "^min_fraction"),
    (dict(min_fraction=float("nan")), None),  # NaN: the controller's own law
])
def test_bad_speed_law_refused(kw, match):
    if match is None:
        sim.run_episode("static-simple", fuzzy.paper_controller(1), max_steps=5, **kw)
        return
    with pytest.raises(ValueError, match=match):
        sim.run_episode("static-simple", fuzzy.paper_controller(1), **kw)


def test_tune_runs_the_law_it_is_given():
    c = fuzzy.paper_controller(1)
    r = iaofc.tune(c, ["static-simple"], pop_size=4, max_iter=1, seed=0, progress=False, min_fraction=1.0)
    e = evaluate_controller(c, ["static-simple"], min_fraction=1.0)
    plain = evaluate_controller(c, ["static-simple"])
    assert r.initial_cost == pytest.approx(e["cost"], rel=1e-12)
    assert e["cost"] != plain["cost"]
