"""Controllers written in Python (issue 21, item 3): a subclass of iaofc.sim.Controller goes through
the native trampoline wherever a native controller goes, each episode drives its own clone, calls
into Python hold the GIL (threads and OpenMP threads take turns), and errors come back by name.
One registry of controller names serves as_controller, barn.controller and the docs."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc import _controllers
from iaofc._core import sim as _cs
from iaofc.sim.controllers import CONTROLLERS, ControllerPreset

MAPS = ["static-simple", "dynamic"]


class Constant(sim.Controller):
    """Drives straight at v, counting its episodes and steps (state the clones must keep apart)."""

    def __init__(self, v: float = 12.0):
        super().__init__(name="constant")
        self.v = v
        self.resets = 0
        self.steps = 0
        self.context = None

    def reset(self, context):
        self.resets += 1
        self.steps = 0
        self.context = context

    def command(self, obs):
        self.steps += 1
        assert obs.step == self.steps - 1  # one call per step, in order
        return (self.v, 0.0)


class Steer(sim.Controller):
    """Turns towards the goal, slowing near obstacles (from the observation's readings)."""

    def command(self, obs):
        v = 30.0 * min(1.0, max(0.2, min(obs.dfront, obs.dleft, obs.dright) / 0.5))
        return _cs.Command(v, -2.0 * obs.angle_goal)


def test_a_python_controller_drives_the_straight_line_the_geometry_gives():
    ep = sim.run_episode("static-simple", Constant(12.0), trace=True, max_steps=40)
    tr = ep.trace
    # Constant (v, 0): the heading never changes and each step covers v * dt.
    assert np.all(tr["theta"] == tr["theta"][0])
    step = np.hypot(np.diff(tr["x"]), np.diff(tr["y"]))
    dt = _cs.EpisodeOptions().robot.dt
    assert step[:-1] == pytest.approx(12.0 * dt, rel=1e-9)
    assert np.all(tr["v"] == 12.0) and np.all(tr["omega"] == 0.0)
    assert ep.controller == "constant"


def test_the_callers_object_is_never_changed_and_each_episode_gets_its_clone():
    c = Constant()
    b = sim.run_batch(MAPS, [c], seeds=[0, 1, 2], threads=2, max_steps=50)
    assert c.resets == 0 and c.steps == 0  # episodes drove clones
    assert b.shape == (1, 2, 3)
    one = sim.run_batch(MAPS, [c], seeds=[0, 1, 2], threads=1, max_steps=50)
    assert np.array_equal(b.cost, one.cost) and np.array_equal(b.steps, one.steps)
    # The context handed to reset() is the episode's (a clone returned to us by clone()).
    twin = c.clone()
    assert twin is not c and isinstance(twin, Constant) and twin.v == c.v
    sim.run_episode("static-simple", twin)
    assert twin.resets == 0  # run_episode clones too


def test_reset_gets_the_episode_context():
    seen = []

    class Probe(Constant):
        def clone(self):
            twin = Constant.clone(self)
            seen.append(twin)
            return twin

    m = sim.load_map("static-simple")
    sim.run_episode(m, Probe(), max_steps=5)
    (twin,) = seen
    ctx = twin.context
    assert twin.resets == 1 and twin.steps == 5
    assert ctx.robot.v_max == _cs.EpisodeOptions().robot.v_max
    assert tuple(ctx.goal) == pytest.approx(tuple(m.goal)) and tuple(ctx.start) == pytest.approx(tuple(m.start))


def test_python_and_native_controllers_share_one_batch_deterministically():
    mixed = [Steer(), "table1", sim.DWA()]
    a = sim.run_batch(MAPS, mixed, seeds=[0, 5], threads=1, noise_sigma=0.02, max_steps=400)
    b = sim.run_batch(MAPS, mixed, seeds=[0, 5], threads=2, noise_sigma=0.02, max_steps=400)
    assert np.array_equal(a.cost, b.cost) and np.array_equal(a.path_length, b.path_length)
    alone = sim.run_batch(MAPS, ["table1", sim.DWA()], seeds=[0, 5], threads=2, noise_sigma=0.02, max_steps=400)
    assert np.array_equal(alone.cost, a.cost[1:])  # the native ones are unchanged beside it
    assert a[0, 0, 0].controller == "Steer"
    assert set(a.outcome[0].ravel()) & {"goal", "collision"}


def test_one_python_controller_shared_by_threads_gives_the_serial_episodes():
    c = Steer()
    serial = [sim.run_episode("dynamic", c, seed=s, noise_sigma=0.05, max_steps=300).cost for s in range(6)]
    out = [None] * 6
    errors = []

    def work(s):
        try:
            out[s] = sim.run_episode("dynamic", c, seed=s, noise_sigma=0.05, max_steps=300).cost
        except BaseException as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(s,)) for s in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not errors and not any(t.is_alive() for t in threads)
    assert out == serial


def test_errors_from_python_come_back_by_name_without_a_deadlock():
    class Bad(sim.Controller):
        def command(self, obs):
            return "fast"

    with pytest.raises(TypeError, match="controller Bad: command.. must return a Command or"):
        sim.run_episode("static-simple", Bad())

    class Boom(sim.Controller):
        def command(self, obs):
            if obs.step == 3:
                raise ZeroDivisionError("boom at step 3")
            return (1.0, 0.0)

    for threads in (1, 2):
        with pytest.raises(ZeroDivisionError, match="boom at step 3"):
            sim.run_batch(MAPS, [Boom()], seeds=range(8), threads=threads)

    class Selfish(sim.Controller):
        def command(self, obs):
            return (1.0, 0.0)

        def clone(self):
            return self

    with pytest.raises(ValueError, match="Selfish: clone.. returned the controller itself"):
        sim.run_episode("static-simple", Selfish())

    class Bare(_cs.Controller):  # the native base alone: no clone()
        def command(self, obs):
            return (1.0, 0.0)

    with pytest.raises(TypeError, match="Bare: a Python controller needs clone"):
        sim.run_episode("static-simple", Bare())
    assert Bare().name == "Bare"

    class Silent(sim.Controller):
        pass

    with pytest.raises(NotImplementedError, match="Silent must define command"):
        sim.run_episode("static-simple", Silent())
    with pytest.raises(TypeError, match="name must be a str"):
        Constant().name = 3


def test_laser_scans_reach_python_as_copies():
    kept = []

    class Keep(sim.Controller):
        def command(self, obs):
            kept.append(obs)
            return (5.0, 0.0)

        def clone(self):
            return self.__class__()

    sim.run_episode("static-simple", Keep(), sensor="laser", beams=64, max_steps=3)
    assert len(kept) == 3
    scans = [o.scan for o in kept]  # read after the episode: each observation owns its scan
    assert all(s.shape == (64,) and np.all(np.isfinite(s)) for s in scans)
    assert kept[0].row().shape == (1, 6) and kept[0].row().dtype == np.float32
    assert sim.run_episode("static-simple", Steer(), max_steps=3).steps == 3


# ------------------------------------------------------------------ the registry of names

def test_every_registered_name_builds_a_controller_that_drives():
    assert set(_controllers.SYSTEM_PRESETS) <= set(CONTROLLERS)
    for name, preset in CONTROLLERS.items():
        assert isinstance(preset, ControllerPreset) and preset.name == name and preset.description
        native = sim.as_controller(name)
        assert isinstance(native, _cs.Controller)
        m, kw = "static-simple", {}
        if name == "move_base":  # BARN's metres and a scan (docs/sim.md, "move_base")
            m = sim.load_map({"name": "free", "size": [8.0, 16.0], "start": [4.0, 2.0], "goal": [4.0, 14.0],
                              "start_goal_clearance": 0.3,
                              "obstacles": []})
            kw = dict(robot="jackal_challenge", sensor="laser")
        ep = sim.run_episode(m, name, max_steps=20, **kw)
        assert ep.steps >= 1
    assert sim.as_controller("TABLE1").name == sim.as_controller("table1").name


def test_barn_and_the_registry_agree():
    barn = pytest.importorskip("iaofc.sim.barn")
    assert tuple(barn.CONTROLLERS) == tuple(CONTROLLERS)
    for name in CONTROLLERS:
        c = barn.controller(name)
        assert isinstance(sim.as_controller(c), _cs.Controller)
    # BARN scales the baselines' lengths from map units to metres where they are not derived
    d = sim.DWA().params
    if not math.isnan(d.clearance_cap):
        assert barn.controller("dwa").params.clearance_cap == pytest.approx(d.clearance_cap * 0.267 / 5)
    names = ", ".join(CONTROLLERS)  # every registry name, in its order
    assert names.startswith("table1, table7, tuned, tuned_known_map, tuned_shield, type1, dwa, apf")
    with pytest.raises(ValueError, match=f"expected one of {names} or a .fis file"):
        barn.controller("mpc")


def test_an_unknown_name_lists_the_registry(tmp_path):
    with pytest.raises(TypeError, match=f"controllers by name: {', '.join(CONTROLLERS)}"):
        sim.run_episode("static-simple", str(tmp_path / "nope.fis"))
    with pytest.raises(FileNotFoundError, match="a preset: 'table1', 'table7', 'tuned'"):
        _controllers.load_system(str(tmp_path / "nope.fis"))
