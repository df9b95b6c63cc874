"""The sensor registry (sensor.cpp's sensor_kinds(), docs/sim.md "Sensors"): one source for the
kinds' names in Python and Gymnasium, sensor_options checked by name, the rule when no kind is
named, and the generic reading (_sim.sense) equal to each kind's own parts."""
import numpy as np
import pytest

import iaofc.sim as sim
from iaofc._core import sim as _sim
from iaofc.sim.episode import episode_options


def test_the_choices_are_the_registry():
    names = [k["name"] for k in _sim.sensor_kinds()]
    assert names[:2] == ["rays", "laser"]
    assert list(sim.SENSOR_KINDS) == names
    gym = pytest.importorskip("iaofc.gym")
    assert gym.SENSORS == tuple(names)
    with pytest.raises(ValueError, match="^sensor: expected one of " + ", ".join(names) + ", got 'sonar'"):
        episode_options(sensor="sonar")
    with pytest.raises(ValueError, match="sensor"):
        gym.NavigationEnv(sensor="sonar")
    for k in _sim.sensor_kinds():
        assert k["description"]
        for o in k["options"]:
            assert set(o) == {"name", "default", "description", "choices", "min", "max"}


def test_unnamed_keeps_the_rule_and_named_wins():
    r = _sim.RobotConfig()
    assert r.sensor == "" and r.sensor_options == {}
    assert episode_options().robot.sensor == ""  # the rays, by the rule
    assert episode_options(sensor="laser").robot.sensor == "laser"
    # A laser with beams but sensor="rays" named natively: the rays.
    m = sim.load_map("static-simple")
    w = _sim.World(m.native)
    las = r.laser
    las.beams = 16
    r.laser = las
    assert _sim.sense(w, [50.0, 50.0, 0.0], r)["kind"] == "laser"
    r.sensor = "rays"
    assert _sim.sense(w, [50.0, 50.0, 0.0], r)["kind"] == "rays"
    r.sensor = "sonar"
    with pytest.raises(ValueError, match="^sensor: unknown kind 'sonar'; kinds: 'rays' 'laser'"):
        _sim.sense(w, [50.0, 50.0, 0.0], r)


@pytest.mark.parametrize("opts, error, match", [
    (3, TypeError, "^sensor_options: expected a dict"),
    ({1: 2.0}, TypeError, "^sensor_options: option names are strings"),
    ({"x": True}, TypeError, r"^sensor_options\['x'\]: expected a number or a string, got True"),
    ({"x": None}, TypeError, r"^sensor_options\['x'\]"),
    ({"x": 1.0}, ValueError, r"^sensor 'rays': unknown option 'x' \(it takes no options\)"),
])
def test_sensor_options_are_checked_by_name(opts, error, match):
    with pytest.raises(error, match=match):
        episode_options(sensor_options=opts)


def test_the_laser_takes_no_sensor_options():
    with pytest.raises(ValueError, match=r"^sensor 'laser': unknown option 'beams' \(it takes no options\)"):
        episode_options(sensor="laser", sensor_options={"beams": 10})


def test_the_generic_reading_is_each_kinds_own():
    m = sim.load_map("static-simple")
    w = _sim.World(m.native)
    pose = [60.0, 40.0, 0.7]
    rays = episode_options(noise_sigma=0.0).robot
    s = _sim.sense(w, pose, rays)
    want, ids = w.sense(pose, rays)
    assert s["kind"] == "rays" and s["scan_beams"] == 0 and "range" not in s
    assert list(s["rays"]) == list(want) and list(s["ray_obstacles"]) == list(ids)
    laser = episode_options(sensor="laser", beams=90, fov_deg=180.0, laser_range=80.0).robot
    s = _sim.sense(w, pose, laser)
    rng, who = w.scan(pose, laser)
    assert s["kind"] == "laser" and s["scan_beams"] == 90 and s["scan_range"] == 80.0
    assert np.array_equal(s["range"], rng) and np.array_equal(s["obstacle"], who)
    assert s["points"].shape == (int((who != -1).sum()), 2)
    # Seeded noise: the same (seed, step), the same reading.
    a = _sim.sense(w, pose, laser, 0.05, 0.1, 4, 2)
    b = _sim.sense(w, pose, laser, 0.05, 0.1, 4, 2)
    assert np.array_equal(a["range"], b["range"]) and not np.array_equal(a["range"], rng)


def test_include_scan_and_the_costmap_need_a_scan_sensor():
    with pytest.raises(ValueError, match="needs sensor='laser' or another scan sensor"):
        sim.vector_env.VectorStepper([sim.load_map("static-simple")], 1, include_scan=True)
    with pytest.raises(ValueError, match="needs sensor='laser' or another scan sensor"):
        episode_options(robot="jackal", sensor="rays", guidance="costmap")
