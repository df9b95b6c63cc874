"""Maps: JSON loading with validation that names the JSON path of the first problem,
the built-in maps, the seeded random map generator, and the free-space check (native)."""
from __future__ import annotations

import json
import math
import numbers
import os
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from .._checks import is_int, text as text_arg, to_float
from .._core import sim as _sim

__all__ = ["Map", "load_map", "builtin_maps", "random_map", "path_exists", "free_space_path",
           "DEFAULT_PATH_CLEARANCE", "DEFAULT_PATH_RESOLUTION"]

#: Default clearance of the free-space check: the default robot radius (5) plus a margin of 2.
DEFAULT_PATH_CLEARANCE: float = _sim.DEFAULT_PATH_CLEARANCE
#: Default cell size of the free-space check's occupancy grid, map units.
DEFAULT_PATH_RESOLUTION: float = _sim.DEFAULT_PATH_RESOLUTION

_MAPS_DIR = Path(__file__).resolve().parent.parent / "data" / "maps"
_SHAPE_TYPES = ("polygon", "circle", "rect")
_MODES = ("once", "bounce", "loop")


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _number(d: dict, key: str, path: str, default: Any = None) -> float:
    if key not in d:
        if default is not None:
            return float(default)
        raise ValueError(f"{path}.{key}: missing")
    v = d[key]
    if not _is_number(v):
        raise ValueError(f"{path}.{key}: expected a number, got {type(v).__name__}")
    return to_float(v)


def _point(v: Any, path: str, lengths: Iterable[int] = (2,)) -> list[float]:
    lengths = tuple(lengths)
    if not isinstance(v, (list, tuple)) or len(v) not in lengths:
        want = " or ".join(str(n) for n in lengths)
        raise ValueError(f"{path}: expected a list of {want} numbers")
    for i, x in enumerate(v):
        if not _is_number(x):
            raise ValueError(f"{path}[{i}]: expected a number, got {type(x).__name__}")
    return [to_float(x) for x in v]


def _points(v: Any, path: str) -> list[list[float]]:
    if not isinstance(v, (list, tuple)):
        raise ValueError(f"{path}: expected a list of [x, y] points")
    return [_point(p, f"{path}[{i}]") for i, p in enumerate(v)]


def _shape(d: Any, path: str) -> tuple[dict, Any]:
    """Checks JSON types of one shape; returns (normalised dict, native Shape)."""
    if not isinstance(d, dict):
        raise ValueError(f"{path}: expected an object")
    t = d.get("type")
    if t not in _SHAPE_TYPES:
        raise ValueError(f"{path}.type: expected one of {', '.join(_SHAPE_TYPES)}, got {t!r}")
    if t == "polygon":
        if "points" not in d:
            raise ValueError(f"{path}.points: missing")
        pts = _points(d["points"], f"{path}.points")
        return {"type": t, "points": pts}, _sim.Shape.polygon(pts)
    if "center" not in d:
        raise ValueError(f"{path}.center: missing")
    c = _point(d["center"], f"{path}.center")
    if t == "circle":
        r = _number(d, "radius", path)
        return {"type": t, "center": c, "radius": r}, _sim.Shape.circle(c, r)
    if "size" not in d:
        raise ValueError(f"{path}.size: missing")
    size = _point(d["size"], f"{path}.size")
    angle = _number(d, "angle", path, default=0.0)
    return {"type": t, "center": c, "size": size, "angle": angle}, _sim.Shape.rect(c, size, angle)


def _build(data: Any) -> tuple[dict, Any]:
    """JSON object -> (normalised dict, validated native map). Raises ValueError(path: problem)."""
    if not isinstance(data, dict):
        raise ValueError("map: expected a JSON object")
    name = data.get("name", "map")
    if not isinstance(name, str):
        raise ValueError(f"name: expected a string, got {type(name).__name__}")
    text_arg(name, "name")
    for key in ("size", "goal"):
        if key not in data:
            raise ValueError(f"{key}: missing")
    size = _point(data["size"], "size")
    start = _point(data.get("start", [10.0, 10.0]), "start", (2, 3))
    goal = _point(data["goal"], "goal")
    heading = start[2] if len(start) == 3 else None
    out: dict[str, Any] = {"name": name, "size": size, "start": start, "goal": goal,
                           "obstacles": [], "dynamic": []}
    if "origin" in data:  # informational: where (0, 0) of this map is in the frame it came from
        out["origin"] = _point(data["origin"], "origin")
        for i, v in enumerate(out["origin"]):
            if not math.isfinite(v):
                raise ValueError(f"origin[{i}]: must be finite, got {v!r}")
    native = _sim.Map(name, size, start[:2], heading, goal)
    if "start_goal_clearance" in data:  # optional: default 5 map units (the paper's maps)
        sgc = data["start_goal_clearance"]
        if not _is_number(sgc):
            raise ValueError(f"start_goal_clearance: expected a number, got {type(sgc).__name__}")
        sgc = to_float(sgc)
        out["start_goal_clearance"] = sgc
        native.start_goal_clearance = sgc
    if "optimal_time" in data:  # optional: the reference time of the "barn" episode cost
        ot = data["optimal_time"]
        if not _is_number(ot):
            raise ValueError(f"optimal_time: expected a number, got {type(ot).__name__}")
        ot = to_float(ot)
        if not (math.isfinite(ot) and ot > 0):
            raise ValueError(f"optimal_time: must be a finite number > 0, got {ot!r}")
        out["optimal_time"] = ot
        native.optimal_time = ot
    obstacles = data.get("obstacles", [])
    if not isinstance(obstacles, list):
        raise ValueError("obstacles: expected a list")
    for i, o in enumerate(obstacles):
        d, s = _shape(o, f"obstacles[{i}]")
        out["obstacles"].append(d)
        native.add_obstacle(s)
    dynamic = data.get("dynamic", [])
    if not isinstance(dynamic, list):
        raise ValueError("dynamic: expected a list")
    for j, o in enumerate(dynamic):
        path = f"dynamic[{j}]"
        if not isinstance(o, dict):
            raise ValueError(f"{path}: expected an object")
        if "shape" not in o:
            raise ValueError(f"{path}.shape: missing")
        d, s = _shape(o["shape"], f"{path}.shape")
        if sum(k in o for k in ("velocity", "waypoints", "keyframes")) != 1:
            raise ValueError(f"{path}: give exactly one of 'velocity', 'waypoints' or 'keyframes'")
        if "keyframes" in o:
            keys = _keyframes(o["keyframes"], f"{path}.keyframes")
            duration = _number(o, "duration", path) if "duration" in o else keys[-1][0]
            out["dynamic"].append({"shape": d, "keyframes": keys, "duration": duration})
            native.add_keyframed(s, keys, duration)
        elif "velocity" in o:
            v = _point(o["velocity"], f"{path}.velocity")
            out["dynamic"].append({"shape": d, "velocity": v})
            native.add_moving(s, v)
        else:
            wps = _points(o["waypoints"], f"{path}.waypoints")
            speed = _number(o, "speed", path)
            mode = o.get("mode", "once")
            if mode not in _MODES:
                raise ValueError(f"{path}.mode: expected one of {', '.join(_MODES)}, got {mode!r}")
            out["dynamic"].append({"shape": d, "waypoints": wps, "speed": speed, "mode": mode})
            native.add_path_follower(s, wps, speed, mode)
    native.validate()  # geometry: C++ names the same JSON paths
    return out, native


def _keyframes(v: Any, path: str) -> list[list[float]]:
    """[[t, x, y], ...] as floats (the native check names times, order and positions)."""
    if not isinstance(v, list) or len(v) < 2:
        raise ValueError(f"{path}: expected a list of at least 2 [t, x, y] keyframes")
    return [list(_point(k, f"{path}[{i}]", (3,))) for i, k in enumerate(v)]


def _shape_dict(s: Any) -> dict:
    if s.kind == "polygon":
        return {"type": "polygon", "points": [list(p) for p in s.points]}
    if s.kind == "circle":
        return {"type": "circle", "center": list(s.center), "radius": s.radius}
    return {"type": "rect", "center": list(s.center), "size": list(s.size), "angle": s.angle}


def _dict_from_native(m: Any) -> dict:
    start = list(m.start) + ([m.heading] if m.heading is not None else [])
    dyn = []
    for d in m.dynamic:
        if d.mode == "velocity":
            dyn.append({"shape": _shape_dict(d.shape), "velocity": list(d.velocity)})
        elif d.mode == "keyframes":
            dyn.append({"shape": _shape_dict(d.shape), "keyframes": [list(k) for k in d.keyframes],
                        "duration": d.duration})
        else:
            dyn.append({"shape": _shape_dict(d.shape), "waypoints": [list(p) for p in d.waypoints],
                        "speed": d.speed, "mode": d.mode})
    out = {"name": m.name, "size": list(m.size), "start": start, "goal": list(m.goal),
           "obstacles": [_shape_dict(s) for s in m.obstacles], "dynamic": dyn}
    if m.start_goal_clearance != _sim.DEFAULT_START_GOAL_CLEARANCE:
        out["start_goal_clearance"] = m.start_goal_clearance
    if not math.isnan(m.optimal_time):
        out["optimal_time"] = m.optimal_time
    return out


class Map:
    """A validated navigation map (map units; see docs/sim.md for the JSON format).

    Build with :func:`load_map`, :meth:`from_dict`, or :func:`random_map`. Immutable.
    """

    __slots__ = ("_data", "_native")

    def __init__(self, data: dict, native: Any):
        self._data = data
        self._native = native

    @classmethod
    def from_dict(cls, data: Any) -> "Map":
        """Validate a JSON-like dict; ValueError names the JSON path of the first problem."""
        d, n = _build(data)
        return cls(d, n)

    @classmethod
    def from_native(cls, native: Any) -> "Map":
        """Wrap a native ``iaofc._core.sim.Map`` (validated first)."""
        native.validate()
        return cls(_dict_from_native(native), native)

    _from_native = from_native

    name = property(lambda self: self._data["name"])
    size = property(lambda self: tuple(self._data["size"]))
    start = property(lambda self: tuple(self._data["start"][:2]))
    goal = property(lambda self: tuple(self._data["goal"]))
    start_heading = property(lambda self: self._native.start_heading, doc="radians")
    obstacles = property(lambda self: [dict(o) for o in self._data["obstacles"]])
    dynamic = property(lambda self: [dict(o) for o in self._data["dynamic"]])
    native = property(lambda self: self._native, doc="The native iaofc._core.sim.Map.")
    origin = property(lambda self: tuple(self._data.get("origin", (0.0, 0.0))),
                      doc="Where this map's (0, 0) lies in the frame it was made from (e.g. a Gazebo "
                          "world's); (0, 0) unless the map JSON has an 'origin'. Informational only.")

    def to_world(self, xy: Any) -> np.ndarray:
        """Map-frame points (..., 2) in the frame the map came from: xy + origin."""
        return np.asarray(xy, dtype=float) + np.asarray(self.origin)

    def from_world(self, xy: Any) -> np.ndarray:
        """Points (..., 2) of the frame the map came from, in the map frame: xy - origin."""
        return np.asarray(xy, dtype=float) - np.asarray(self.origin)
    start_goal_clearance = property(lambda self: self._native.start_goal_clearance,
                                    doc="How far start and goal must be from obstacles and edges.")
    optimal_time = property(lambda self: self._native.optimal_time,
                            doc="Seconds of a reference run (the 'barn' cost's OT; NaN if none).")

    def to_dict(self) -> dict:
        return json.loads(json.dumps(self._data))

    def to_json(self, indent: int | None = 2) -> str:
        """The map as JSON text that :func:`load_map` reads back to the same map."""
        return json.dumps(self._data, indent=indent)

    def convex_pieces(self, index: int) -> list[list[tuple[float, float]]]:
        """The convex pieces (at most 8 vertices) Box2D gets for static obstacle ``index``."""
        return [list(map(tuple, p)) for p in self._native.obstacles[index].convex_pieces()]

    def dynamic_displacement(self, index: int, t: float) -> tuple[float, float]:
        """How far dynamic obstacle ``index`` has moved from its initial pose at time t (s)."""
        if not isinstance(t, (int, float, np.integer, np.floating)) or isinstance(t, bool):
            raise TypeError(f"t: expected a number of seconds, got {type(t).__name__}")
        if not math.isfinite(to_float(t)):
            raise ValueError(f"t: must be finite, got {t!r}")
        return tuple(self._native.dynamic[index].displacement(float(t)))

    def dynamic_positions(self, index: int, t: Any) -> np.ndarray:
        """Where dynamic obstacle ``index``'s reference point is at the world times ``t`` (s):
        an (n, 2) array, computed natively (keyframed obstacles as Gazebo plays them back)."""
        times = np.ascontiguousarray(np.atleast_1d(np.asarray(t, dtype=float)))
        if times.ndim != 1:
            raise ValueError(f"t: expected a number or a 1-D array of seconds, got shape {times.shape}")
        if not np.all(np.isfinite(times)):
            raise ValueError("t: must be finite")
        return self._native.dynamic[index].positions(times)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Map) and self._data == other._data

    def __repr__(self) -> str:
        return (f"Map({self.name!r}, size={self.size}, {len(self._data['obstacles'])} obstacles, "
                f"{len(self._data['dynamic'])} dynamic)")


def builtin_maps() -> list[str]:
    """Names of the maps shipped with iaofc (package data, python/iaofc/data/maps)."""
    return sorted(p.stem for p in _MAPS_DIR.glob("*.json"))


def load_map(source: "str | os.PathLike | dict | Map") -> Map:
    """Load a map: a built-in name (see :func:`builtin_maps`), a JSON file path, a dict (or a
    Map, or a native map, returned as a Map).

    Raises ValueError naming the JSON path of the first problem (e.g.
    ``obstacles[3].points: self-intersecting (edges 2 and 5)``); nothing is loaded on error.
    """
    if isinstance(source, Map):
        return source
    if isinstance(source, _sim.Map):
        return Map.from_native(source)
    if isinstance(source, dict):
        return Map.from_dict(source)
    if not isinstance(source, (str, os.PathLike)):
        raise TypeError(f"load_map: expected a map name, a path or a dict, got {type(source).__name__}")
    name = os.fspath(source)
    if isinstance(source, str) and name in builtin_maps():
        raw = (_MAPS_DIR / f"{name}.json").read_bytes()
        where = f"built-in map {name!r}"
    else:
        p = Path(name)
        if not p.is_file():
            raise ValueError(f"no such map: {name!r} (not a file, and not one of {', '.join(builtin_maps())})")
        raw = p.read_bytes()
        where = str(p)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        line = raw.count(b"\n", 0, e.start) + 1
        raise ValueError(f"{where}: not UTF-8 text (byte 0x{raw[e.start]:02x} at offset {e.start}, "
                         f"line {line}); map files are UTF-8 JSON") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{where}: invalid JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
    except RecursionError:
        raise ValueError(f"{where}: invalid JSON: nested too deeply") from None
    return Map.from_dict(data)


def _real(value: Any, name: str) -> float:
    """A finite real number, or ValueError naming the argument."""
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise ValueError(f"{name}: expected a number, got {type(value).__name__}")
    v = to_float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return v


def _positive(value: Any, name: str) -> float:
    """A finite real number > 0, or ValueError naming the argument."""
    v = _real(value, name)
    if v <= 0:
        raise ValueError(f"{name}: must be a finite number > 0, got {value!r}")
    return v


def _count(value: Any, name: str) -> int:
    """A non-negative integer that fits the native int (the native layer checks its range)."""
    if not isinstance(value, numbers.Integral) or isinstance(value, bool) or not 0 <= value < 2**31:
        raise ValueError(f"{name}: expected a non-negative integer, got {value!r}")
    return int(value)


def _pair(value: Any, name: str) -> tuple[float, float]:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    x, y = _point(value, name)
    return _real(x, f"{name}[0]"), _real(y, f"{name}[1]")


def random_map(seed: int, *, num_obstacles: int = 15, min_size: float = 20.0, max_size: float = 70.0,
               concave_fraction: float = 0.3, num_dynamic: int = 0, dynamic_speed: float = 20.0,
               free_radius: float = 25.0, size: tuple[float, float] = (500.0, 500.0),
               start: tuple[float, float] = (10.0, 10.0), goal: tuple[float, float] = (450.0, 450.0),
               ensure_path: bool = True, path_clearance: float = DEFAULT_PATH_CLEARANCE,
               path_resolution: float = DEFAULT_PATH_RESOLUTION) -> Map:
    """A random valid map from a seeded Philox stream: the same seed gives the same map.

    Circles, rotated rectangles, convex polygons and (``concave_fraction`` of them) concave
    star-shaped polygons of diameters in [min_size, max_size]; nothing within
    ``free_radius`` of start or goal. ``num_dynamic`` 40 x 20 cars bounce along random segments.

    With ``ensure_path`` (the default) the map has a path from start to goal around its static
    obstacles: :func:`path_exists` with ``path_clearance`` (default 7: the default robot's
    radius 5 plus a margin) and ``path_resolution``. Draws that fail are replaced by the next
    deterministic sub-stream of the same seed (still the same map for the same seed; a seed
    whose first draw passes gives the map it gives with ``ensure_path=False``); after 100
    failed draws, ValueError names the options to change. Moving obstacles are not considered
    (a car may still block the path at some moment).
    """
    if not is_int(seed) or seed < 0 or seed >= 2**64:
        raise ValueError(f"seed: expected an integer in [0, 2**64), got {seed!r}")
    o = _sim.RandomMapOptions()
    o.size = _pair(size, "size")
    o.start = _pair(start, "start")
    o.goal = _pair(goal, "goal")
    o.num_obstacles = _count(num_obstacles, "num_obstacles")
    o.min_size = _real(min_size, "min_size")
    o.max_size = _real(max_size, "max_size")
    o.concave_fraction = _real(concave_fraction, "concave_fraction")
    o.num_dynamic = _count(num_dynamic, "num_dynamic")
    o.dynamic_speed = _real(dynamic_speed, "dynamic_speed")
    o.free_radius = _real(free_radius, "free_radius")
    if not isinstance(ensure_path, (bool, np.bool_)):
        raise ValueError(f"ensure_path: expected True or False, got {ensure_path!r}")
    o.ensure_path = bool(ensure_path)
    o.path_clearance = _positive(path_clearance, "path_clearance")
    o.path_resolution = _positive(path_resolution, "path_resolution")
    return Map._from_native(_sim.random_map(seed, o))


def _free_space(world_map: Any, clearance: Any, resolution: Any, path: bool) -> tuple[bool, list]:
    c = _positive(clearance, "clearance")
    h = _positive(resolution, "resolution")
    return _sim.free_space_path(load_map(world_map).native, c, h, path)


def path_exists(world_map: "str | os.PathLike | dict | Map", clearance: float = DEFAULT_PATH_CLEARANCE,
                resolution: float = DEFAULT_PATH_RESOLUTION) -> bool:
    """Whether a path leads from the map's start to its goal keeping ``clearance`` from every
    static obstacle and the map's edges (moving obstacles are ignored).

    The check is native: an occupancy grid of cells at most ``resolution`` a side, a cell
    blocked when its centre is closer than ``clearance`` to an obstacle or an edge, searched
    breadth-first from the start to the goal; start and goal must themselves be ``clearance``
    clear. Exact up to the grid: a reported path keeps at least clearance - resolution/sqrt(2),
    and a disc of radius clearance + resolution/sqrt(2) that can get through is always found.
    ``world_map`` is anything :func:`load_map` takes. ValueError for a clearance or resolution
    that is not a finite number > 0, or a grid of more than 20 million cells.
    """
    return bool(_free_space(world_map, clearance, resolution, False)[0])


def free_space_path(world_map: "str | os.PathLike | dict | Map", clearance: float = DEFAULT_PATH_CLEARANCE,
                    resolution: float = DEFAULT_PATH_RESOLUTION) -> "np.ndarray | None":
    """The path :func:`path_exists` found, as a (k, 2) array: the start, the centres of the
    grid cells it crosses (8-connected, fewest steps, never cutting a blocked corner), the
    goal; None when there is none. Handy for plots; not a smooth or shortest path."""
    ok, pts = _free_space(world_map, clearance, resolution, True)
    return np.asarray(pts, dtype=float).reshape(-1, 2) if ok else None
