"""DynaBARN, the BARN challenge's 60 dynamic-obstacle worlds (docs/dynabarn.md), as maps.

The worlds ship inside the package (``iaofc/data/dynabarn/dynabarn-worlds.json.xz``: every moving
obstacle's keyframes, recovered from the challenge's compiled Gazebo plugins; MIT licence in
``iaofc/data/dynabarn/LICENSE``). Each moving obstacle is a cylinder of radius 0.5 m on a looping
keyframed path that the simulator plays back as Gazebo 9 does (a Catmull-Rom Hermite spline by
keyframe index; the obstacle jumps back to its first keyframe when its loop wraps), so its
position at a time is the benchmark's, quirks included (speed spikes next to short segments,
curves that leave the field, the jump).

Frames: DynaBARN's world frame is metres, the field x, y in [-10, 10], walled at x = -10 and
y = +-10 and open at x = +10; the robot starts at (11, 0) facing -x and the goal is (-9, 0). A
map's frame is [0, 26] x [0, 24]: the world frame shifted by (+12, +12) (``ORIGIN`` = (-12, -12)),
room for the start outside the open side and for the curves that leave the field. The map's
edges play no part: nothing reaches them (the robot can only enter the field from the open side,
as in Gazebo's unbounded plane).

Where the obstacles are when the robot starts (their *phase*) is not recorded by the challenge:
Gazebo's animations run from the world's load, the robot's clock starts later. An episode's
``phase`` option (seconds of world time at the start) sets it; by default it is drawn per run
from the run's seed, uniform over an hour (docs/dynabarn.md, "Phase").
"""
from __future__ import annotations

import functools
import json
import lzma
import math
from pathlib import Path
from typing import Any

import numpy as np

from .maps import Map

__all__ = ["world", "worlds", "difficulty", "keyframes", "to_dynabarn", "from_dynabarn", "NUM_WORLDS",
           "DIFFICULTIES", "START", "START_HEADING_DEG", "GOAL", "ORIGIN", "SIZE", "OBSTACLE_RADIUS",
           "OPTIMAL_TIME", "SUCCESS_RADIUS", "TIME_LIMIT", "CHALLENGE_INDEX_BASE"]

NUM_WORLDS: int = 60
#: The challenge's own indices of these worlds are 300-359 (world i here is its 300 + i).
CHALLENGE_INDEX_BASE: int = 300
#: Worlds by difficulty (the generator's three speed bands and obstacle counts).
DIFFICULTIES: dict[str, range] = {"easy": range(0, 20), "medium": range(20, 40), "hard": range(40, 60)}
#: Start (x, y) and heading in DynaBARN's world frame (run.py: (11, 0), 3.14 rad), and the goal.
START: tuple[float, float] = (11.0, 0.0)
START_HEADING_DEG: float = math.degrees(3.14)
GOAL: tuple[float, float] = (-9.0, 0.0)
#: Where the map's (0, 0) is in the world frame (map = world - ORIGIN), and the map's size.
ORIGIN: tuple[float, float] = (-12.0, -12.0)
SIZE: tuple[float, float] = (26.0, 24.0)
OBSTACLE_RADIUS: float = 0.5
#: The intended metric's OT: the straight start-goal distance (20 m) at the Jackal's 2 m/s.
#: (run.py's own figure is broken for these worlds: every success scores 0.125; docs/dynabarn.md.)
OPTIMAL_TIME: float = 10.0
SUCCESS_RADIUS: float = 1.0
TIME_LIMIT: float = 100.0

_DATA = Path(__file__).resolve().parent.parent / "data" / "dynabarn" / "dynabarn-worlds.json.xz"
# The three static walls (world frame): centre and size of each 1 m high box.
_WALLS = (((-10.0, 0.0), (0.5, 20.0)), ((0.0, 10.0), (20.0, 0.5)), ((0.0, -10.0), (20.0, 0.5)))


@functools.lru_cache(maxsize=1)
def _records() -> dict:
    with lzma.open(_DATA, "rt", encoding="utf-8") as f:
        return json.load(f)


def _index(i: Any) -> int:
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
        raise TypeError(f"world: expected an integer index 0-{NUM_WORLDS - 1}, got {type(i).__name__}")
    if not 0 <= int(i) < NUM_WORLDS:
        raise ValueError(f"world: DynaBARN has worlds 0-{NUM_WORLDS - 1}, got {int(i)}")
    return int(i)


def to_dynabarn(xy: Any) -> np.ndarray:
    """Map-frame points -> DynaBARN's world frame (metres)."""
    return np.asarray(xy, dtype=float) + np.asarray(ORIGIN)


def from_dynabarn(xy: Any) -> np.ndarray:
    """DynaBARN world-frame points -> the map frame."""
    return np.asarray(xy, dtype=float) - np.asarray(ORIGIN)


def difficulty(i: int) -> str:
    """``"easy"`` (worlds 0-19), ``"medium"`` (20-39) or ``"hard"`` (40-59)."""
    i = _index(i)
    return next(name for name, r in DIFFICULTIES.items() if i in r)


def keyframes(i: int) -> list[np.ndarray]:
    """World i's moving obstacles' keyframes in the world frame, one (k, 3) array [t, x, y] each."""
    return [np.array(o["keyframes"], dtype=float) for o in _records()[str(_index(i))]["moving"]]


def _map_dict(i: int) -> dict:
    rec = _records()[str(i)]
    ox, oy = ORIGIN

    def shift(p: Any) -> list[float]:
        return [float(p[0]) - ox, float(p[1]) - oy]

    dynamic = []
    for o in rec["moving"]:
        keys = [[float(t), float(x) - ox, float(y) - oy] for t, x, y in o["keyframes"]]
        dynamic.append({"shape": {"type": "circle", "center": keys[0][1:], "radius": float(o["radius"])},
                        "keyframes": keys, "duration": float(o["duration"])})
    return {
        "name": f"dynabarn-{i}",
        "size": list(SIZE),
        "origin": list(ORIGIN),
        "start": shift(rec["start"]) + [START_HEADING_DEG],
        "goal": shift(rec["goal"]),
        "obstacles": [{"type": "rect", "center": shift(c), "size": list(s)} for c, s in _WALLS],
        "dynamic": dynamic,
        # The challenge places start and goal; moving obstacles cross the goal and pass 1 m from
        # the start, wherever their phase puts them, so no clearance is asked of either.
        "start_goal_clearance": 0.0,
        "optimal_time": OPTIMAL_TIME,
    }


@functools.lru_cache(maxsize=NUM_WORLDS)
def _world(i: int) -> Map:
    return Map.from_dict(_map_dict(i))


def world(i: int) -> Map:
    """DynaBARN world i (0-59) as a :class:`~iaofc.sim.Map`: the three walls, start, goal and the
    moving obstacles (keyframed, played back as Gazebo does). Maps are immutable and cached."""
    return _world(_index(i))


def worlds(split: str = "all") -> list[Map]:
    """The worlds of one difficulty (``"easy"``, ``"medium"``, ``"hard"``) or ``"all"`` 60."""
    if split == "all":
        return [world(i) for i in range(NUM_WORLDS)]
    if split not in DIFFICULTIES:
        raise ValueError(f"split: expected 'easy', 'medium', 'hard' or 'all', got {split!r}")
    return [world(i) for i in DIFFICULTIES[split]]
