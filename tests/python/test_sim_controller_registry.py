"""The seam for native controllers (issue 21): the C++ registry of kinds (controller_registry.hpp)
reached from Python with no per-kind binding (NativeController, CONTROLLERS), and the generic probe
(controller_probe.hpp) that feeds given observations to any controller: replaying an episode's own
observations through it gives back that episode's commands, bit for bit."""
from __future__ import annotations

import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _cs
from iaofc.sim.controllers import CONTROLLERS, NativeController, controller_kinds


class Replay(sim.Controller):
    """Drives an episode's recorded commands again, keeping the observations it is given."""

    def __init__(self, v, omega, seen):
        super().__init__(name="replay")
        self.v, self.omega, self.seen = v, omega, seen

    def command(self, obs):
        self.seen.append(obs)
        return (float(self.v[obs.step]), float(self.omega[obs.step]))

    def clone(self):
        return Replay(self.v, self.omega, self.seen)  # shares the list: the caller reads it


@pytest.mark.parametrize("sensor", [{}, {"sensor": "laser", "beams": 64}])
def test_the_probe_gives_back_an_episodes_commands_from_its_observations(sensor):
    m = sim.load_map("static-simple")
    ep = sim.run_episode(m, "dwa", trace=True, max_steps=60, **sensor)
    v, w = ep.trace["v"], ep.trace["omega"]
    seen: list = []
    again = sim.run_episode(m, Replay(v, w, seen), trace=True, max_steps=60, **sensor)
    assert np.array_equal(again.trace["x"], ep.trace["x"])  # the same episode, so the same observations
    assert len(seen) == len(v) and (seen[0].scan is not None) == bool(sensor)
    robot = sim.episode.episode_options(**sensor).robot
    cmds = _cs.probe_controller(sim.DWA().native, robot, m.start, m.goal, m.start_heading, seen,
                                m.native)
    pv = np.clip([c.v for c in cmds], 0.0, robot.v_max)  # the loop's clamps (the trace records them)
    pw = np.clip([c.omega for c in cmds], -robot.omega_max, robot.omega_max)
    assert np.array_equal(pv, v) and np.array_equal(pw, w)


def test_a_hand_built_observation_reaches_a_python_controller():
    got = []

    class Look(sim.Controller):
        def command(self, obs):
            got.append((obs.pose, obs.goal, obs.dleft, obs.dfront, obs.dright, obs.step))
            return (1.0, -0.5)

        def clone(self):
            return self  # probe clones: this one records for the test (its list is shared anyway)

    robot = _cs.EpisodeOptions().robot
    o = _cs.Observation(pose=[1.0, 2.0, 0.5], goal=[10.0, 2.0], dleft=0.25, dfront=1.0, dright=0.75, step=3)
    with pytest.raises(ValueError, match="returned the controller itself"):
        _cs.probe_controller(Look(), robot, [1.0, 2.0], [10.0, 2.0], 0.5, [o])

    class Look2(Look):
        def clone(self):
            return Look2()

    (c,) = _cs.probe_controller(Look2(), robot, [1.0, 2.0], [10.0, 2.0], 0.5, [o])
    assert (c.v, c.omega) == (1.0, -0.5)
    assert got == [([1.0, 2.0, 0.5], [10.0, 2.0], 0.25, 1.0, 0.75, 3)]


def test_the_probe_names_a_scan_of_the_wrong_length():
    robot = sim.episode.episode_options(sensor="laser", beams=16).robot
    good = _cs.Observation(pose=[0.0, 0.0, 0.0], goal=[5.0, 0.0], scan=[10.0] * 16)
    bad = _cs.Observation(pose=[0.0, 0.0, 0.0], goal=[5.0, 0.0], scan=[10.0] * 15)
    with pytest.raises(ValueError, match=r"observations\[1\].scan: expected 16 ranges"):
        _cs.probe_controller(sim.DWA().native, robot, [0.0, 0.0], [5.0, 0.0], 0.0, [good, bad])
    rays = _cs.EpisodeOptions().robot  # no laser: a scan is refused
    with pytest.raises(ValueError, match=r"observations\[0\].scan: expected 0 ranges"):
        _cs.probe_controller(sim.DWA().native, rays, [0.0, 0.0], [5.0, 0.0], 0.0, [good])


def test_unknown_kinds_are_named_with_the_list():
    kinds = ", ".join(controller_kinds()) or "none"
    with pytest.raises(ValueError, match=rf"controller 'mpc': not a native controller kind \(kinds: {kinds}\)"):
        NativeController("mpc")
    with pytest.raises(ValueError, match="controller 'mpc'"):
        _cs.make_controller("mpc", {})
    with pytest.raises(TypeError, match="kind: expected a string"):
        NativeController(3)


def test_every_registry_kind_is_a_controller_name_after_the_typed_ones():
    kinds = controller_kinds()
    names = list(CONTROLLERS)
    assert names[len(names) - len(kinds):] == list(kinds)  # last, in the registry's order
    for kind, info in kinds.items():
        assert CONTROLLERS[kind].description == info["description"] and info["description"]
        c = CONTROLLERS[kind].build()
        assert isinstance(c, NativeController) and c.kind == kind and isinstance(c.native, _cs.Controller)
        for opt, spec in info["options"].items():  # each option is a number (or a str with choices)
            assert spec["description"], (kind, opt)
            with pytest.raises(ValueError, match=f"controller '{kind}': option '{opt}'"):
                NativeController(kind, **{opt: "?" if not isinstance(spec["default"], str) else 1e300})
        with pytest.raises(ValueError, match=f"controller '{kind}': unknown option 'nope'"):
            NativeController(kind, nope=1.0)
        with pytest.raises(TypeError, match=f"controller '{kind}': option 'x' must be a number or a str"):
            NativeController(kind, x=True)
