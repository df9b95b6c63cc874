"""Maps: built-ins, JSON round trips, validation errors naming the JSON path, random maps."""
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import iaofc.sim as sim
from iaofc._core import sim as _native


def base_map(**extra):
    d = {"name": "t", "size": [500, 500], "start": [10, 10], "goal": [450, 450], "obstacles": [], "dynamic": []}
    d.update(extra)
    return d


def test_builtin_maps_load_and_round_trip(tmp_path):
    names = sim.builtin_maps()
    assert {"static-simple", "static-complex", "dynamic"} <= set(names)
    for name in names:
        m = sim.load_map(name)
        assert m.size == (500, 500) and m.start == (10, 10) and m.goal == (450, 450)
        p = tmp_path / f"{name}.json"
        p.write_text(m.to_json())
        assert sim.load_map(p) == m
    complex_ = sim.load_map("static-complex")
    concave = [o for o in complex_.obstacles if o["type"] == "polygon"
               and len(complex_.convex_pieces(complex_.obstacles.index(o))) > 1]
    assert len(complex_.obstacles) >= 10 and len(concave) >= 3
    dyn = sim.load_map("dynamic").dynamic
    assert len(dyn) == 1 and dyn[0]["shape"]["size"] == [40, 20] and dyn[0]["speed"] == 20


def test_start_heading_defaults_to_facing_the_goal():
    m = sim.load_map(base_map())
    assert m.start_heading == pytest.approx(math.atan2(440, 440))
    m = sim.load_map(base_map(start=[10, 10, 90]))
    assert m.start_heading == pytest.approx(math.pi / 2)


BAD = [
    (base_map(obstacles=[{"type": "circle", "center": [200, 200], "radius": 10},
                         {"type": "circle", "center": [300, 300], "radius": 10},
                         {"type": "rect", "center": [100, 300], "size": [20, 20]},
                         {"type": "polygon", "points": [[100, 100], [200, 200], [200, 100], [100, 200]]}]),
     "obstacles[3].points: self-intersecting"),
    (base_map(obstacles=[{"type": "polygon", "points": [[100, 100], [float("nan"), 200], [200, 100]]}]),
     "obstacles[0].points: point 1 is not finite"),
    (base_map(obstacles=[{"type": "circle", "center": [20, 20], "radius": 10}]), "start: within 5 of obstacles[0]"),
    (base_map(obstacles=[{"type": "rect", "center": [450, 450], "size": [30, 30]}]), "goal: within 5 of obstacles[0]"),
    (base_map(obstacles=[{"type": "circle", "center": [200, 200], "radius": -3}]), "obstacles[0].radius:"),
    (base_map(obstacles=[{"type": "circle", "center": [200, 200], "radius": "big"}]),
     "obstacles[0].radius: expected a number, got str"),
    (base_map(obstacles=[{"type": "circle", "center": [200, 200], "radius": True}]),
     "obstacles[0].radius: expected a number, got bool"),
    (base_map(obstacles=[{"type": "hexagon"}]), "obstacles[0].type: expected one of"),
    (base_map(obstacles=[{"type": "polygon", "points": "abc"}]), "obstacles[0].points: expected a list"),
    (base_map(obstacles=[{"type": "polygon", "points": [[1, 2], [3]]}]), "obstacles[0].points[1]: expected a list of 2"),
    (base_map(obstacles=[{"type": "polygon", "points": [[100, 100], [200, 100]]}]), "obstacles[0].points: needs at least 3"),
    (base_map(obstacles=[{"type": "rect", "center": [490, 200], "size": [40, 10]}]), "obstacles[0].size: the rectangle extends outside"),
    (base_map(obstacles=[{"type": "polygon", "points": [[100, 100], [600, 100], [200, 200]]}]), "obstacles[0].points[1]: outside the map"),
    (base_map(obstacles=[{"type": "rect", "center": [100, 300], "size": [0, 10]}]), "obstacles[0].size:"),
    (base_map(obstacles={"a": 1}), "obstacles: expected a list"),
    # A sliver: area above the minimum, but 1e-5 thick and rotated, which Box2D's float hull
    # would collapse (and abort on); refused instead.
    (base_map(obstacles=[{"type": "polygon", "points": [[100, 100], [400, 400], [250.00001, 250]]}]),
     "obstacles[0].points: too thin"),
    (base_map(goal=[600, 100]), "goal: must be at least 5 from the map edge"),
    (base_map(goal="x"), "goal: expected a list of 2 numbers"),
    (base_map(size=[500, -1]), "size: width and height must be finite and > 0"),
    (base_map(start=[10, 10, float("inf")]), "start[2]: heading not finite"),
    (base_map(dynamic=[{"shape": {"type": "rect", "center": [300, 300], "size": [40, 20]}}]),
     "dynamic[0]: give exactly one of 'velocity', 'waypoints' or 'keyframes'"),
    (base_map(dynamic=[{"shape": {"type": "rect", "center": [300, 300], "size": [40, 20]},
                        "waypoints": [[100, 100]], "speed": 20, "mode": "teleport"}]), "dynamic[0].mode: expected one of"),
    (base_map(dynamic=[{"shape": {"type": "rect", "center": [300, 300], "size": [40, 20]},
                        "waypoints": [[100, 900]], "speed": 20, "mode": "once"}]), "dynamic[0].waypoints[0]: outside the map"),
    (base_map(dynamic=[{"shape": {"type": "rect", "center": [300, 300], "size": [40, 20]},
                        "waypoints": [[100, 100]], "speed": -1, "mode": "once"}]), "dynamic[0].speed:"),
    (base_map(dynamic=[{"shape": {"type": "circle", "center": [445, 445], "radius": 5}, "velocity": [1, 0]}]),
     "goal: within 5 of dynamic[0] at t = 0"),
    (base_map(dynamic=[{"shape": {"type": "circle", "center": [300, 300], "radius": 5}, "velocity": [1, "a"]}]),
     "dynamic[0].velocity[1]: expected a number"),
]


@pytest.mark.parametrize("data, message", BAD)
def test_validation_errors_name_the_json_path(data, message):
    with pytest.raises(ValueError) as e:
        sim.load_map(data)
    assert str(e.value).startswith(message), str(e.value)


def test_file_errors(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text('{"size": [500, 500], "goal": [450, 450],')
    with pytest.raises(ValueError, match="invalid JSON at line 1"):
        sim.load_map(p)
    with pytest.raises(ValueError, match="no such map"):
        sim.load_map("no-such-map")
    with pytest.raises(TypeError):
        sim.load_map(42)
    with pytest.raises(ValueError, match="map: expected a JSON object"):
        sim.Map.from_dict([1, 2, 3])
    # A file with NaN (Python's JSON reads it) is rejected by the native checks.
    p.write_text(json.dumps(base_map(obstacles=[{"type": "circle", "center": [200, float("nan")], "radius": 3}])))
    with pytest.raises(ValueError, match=r"obstacles\[0\].center: not finite"):
        sim.load_map(p)


def test_many_vertices_are_fine_through_decomposition():
    pts = [[250 + (60 if k % 2 else 25) * math.cos(k * math.pi / 20), 250 + (60 if k % 2 else 25) * math.sin(k * math.pi / 20)]
           for k in range(40)]
    m = sim.load_map(base_map(obstacles=[{"type": "polygon", "points": pts}]))
    pieces = m.convex_pieces(0)
    assert len(pieces) > 1 and all(3 <= len(p) <= 8 for p in pieces)
    ep = sim.run_episode(m, sim.APF(), max_steps=5)
    assert ep.steps == 5


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 500), st.floats(0, 500)), min_size=0, max_size=12),
       st.sampled_from(["polygon", "circle", "rect"]), st.floats(-50, 80))
def test_random_obstacles_raise_value_error_or_load_never_abort(points, kind, r):
    # Whatever the geometry, the loader either accepts it (and Box2D can take it: an episode
    # runs) or raises ValueError; Box2D's assertions would abort this process otherwise.
    if kind == "polygon":
        o = {"type": "polygon", "points": [list(p) for p in points]}
    elif kind == "circle":
        o = {"type": "circle", "center": list(points[0]) if points else [250, 250], "radius": r}
    else:
        o = {"type": "rect", "center": list(points[0]) if points else [250, 250], "size": [r, abs(r) / 2], "angle": r}
    try:
        m = sim.load_map(base_map(obstacles=[o]))
    except ValueError as e:
        assert str(e).split(":")[0] in ("obstacles[0].points", "obstacles[0].radius", "obstacles[0].size",
                                        "obstacles[0].center", "start", "goal") or str(e).startswith("obstacles[0].points[")
        return
    ep = sim.run_episode(m, sim.APF(), max_steps=3)
    assert ep.steps >= 0


def test_random_map_is_seeded_valid_and_keeps_start_and_goal_free():
    a = sim.random_map(3, num_obstacles=25, num_dynamic=1)
    b = sim.random_map(3, num_obstacles=25, num_dynamic=1)
    c = sim.random_map(4, num_obstacles=25, num_dynamic=1)
    assert a == b and a.to_json() == b.to_json() and a != c
    assert len(a.obstacles) == 25 and len(a.dynamic) == 1
    again = sim.load_map(json.loads(a.to_json()))  # round trip through the validating loader
    assert again == a
    assert sim.load_map(a.native) == a == sim.Map.from_native(a.native)
    w = _native.World(a.native)
    for p in (a.start, a.goal):  # rays from start and goal: only the map edge within 25
        for ang in np.linspace(0, 2 * math.pi, 90, endpoint=False):
            dist, hit = w.cast_ray(p, ang, 25.0)
            assert hit in (-1, -2), (p, ang, dist, hit)
    with pytest.raises(ValueError, match="seed"):
        sim.random_map(-1)
    with pytest.raises(ValueError, match="min_size"):
        sim.random_map(1, min_size=50, max_size=10)
