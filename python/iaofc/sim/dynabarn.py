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

from .barn._result import SUMMARY_KEYS, BarnResult, summarise
from .maps import Map

__all__ = ["world", "worlds", "difficulty", "keyframes", "generate_keyframes", "generated_world", "train_worlds",
           "evaluate", "DynaBarnResult",
           "COUNTS", "SPEEDS", "to_dynabarn", "from_dynabarn", "NUM_WORLDS",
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
    return _map_dict_of(_records()[str(i)], f"dynabarn-{i}")


def _map_dict_of(rec: dict, name: str) -> dict:
    ox, oy = ORIGIN

    def shift(p: Any) -> list[float]:
        return [float(p[0]) - ox, float(p[1]) - oy]

    dynamic = []
    for o in rec["moving"]:
        keys = [[float(t), float(x) - ox, float(y) - oy] for t, x, y in o["keyframes"]]
        dynamic.append({"shape": {"type": "circle", "center": keys[0][1:], "radius": float(o["radius"])},
                        "keyframes": keys, "duration": float(o["duration"])})
    return {
        "name": name,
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


# ---- generated train worlds (DynaBARN has no train split; its 60 worlds are for reporting)

#: Obstacle counts and chord-speed bands (m/s, on the generator's 0.1 m/s grid) per difficulty,
#: as the 60 worlds have them.
COUNTS: dict[str, tuple[int, int]] = {"easy": (5, 14), "medium": (15, 19), "hard": (20, 24)}
SPEEDS: dict[str, tuple[float, float]] = {"easy": (0.5, 0.9), "medium": (1.0, 1.4), "hard": (1.5, 1.9)}
_GRID = -10.0 + np.arange(10) * 20.0 / 9.0  # the x (or y) samples every path has inside the field
_TRAIN_KEY = 0x44594E42  # "DYNB": the generator's stream, apart from every other seed use


@functools.lru_cache(maxsize=1)
def _shipped_keysets() -> frozenset:
    return frozenset(tuple(map(tuple, np.round(np.array(o["keyframes"]), 2).tolist()))
                     for w in _records().values() for o in w["moving"])


def _border_crossing(coef: np.ndarray, a: float, b: float) -> float:
    """x in [a, b] where |f(x)| reaches 10, f inside at a and outside at b (bisection)."""
    c = [float(v) for v in coef]

    def f(x: float) -> float:  # Horner, on floats (np.polyval per point is 20x slower)
        y = 0.0
        for v in c:
            y = y * x + v
        return y

    for _ in range(60):
        mid = 0.5 * (a + b)
        if abs(f(mid)) <= 10.0:
            a = mid
        else:
            b = mid
    return a


def _path(rng: np.random.Generator) -> np.ndarray | None:
    """One path across the field as (x, y) keyframes, or None to draw again: a polynomial
    through 2-5 integer control points, followed across its longest stretch inside the field,
    sampled at the grid and the control points, 2 decimals."""
    m = int(rng.choice([2, 3, 4, 5], p=[0.15, 0.3, 0.28, 0.27]))
    cx = rng.choice(np.arange(-9, 10), size=m, replace=False).astype(float)
    cy = rng.integers(-9, 10, size=m).astype(float)
    coef = np.polyfit(cx, cy, m - 1)
    xs = np.linspace(-10.0, 10.0, 4001)
    inside = np.abs(np.polyval(coef, xs)) <= 10.0
    # The stretch inside the field that holds most control points.
    edges = np.diff(np.concatenate([[0], inside.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    if len(starts) == 0:
        return None
    held = [int(np.sum((cx >= xs[a]) & (cx <= xs[b]))) for a, b in zip(starts, ends)]
    k = int(np.argmax(held))
    best = (held[k], int(starts[k]), int(ends[k]))
    if best[0] == 0:
        return None
    _, i0, i1 = best
    a = xs[i0] if i0 == 0 else _border_crossing(coef, xs[i0], xs[i0 - 1])
    b = xs[i1] if i1 == len(xs) - 1 else _border_crossing(coef, xs[i1], xs[i1 + 1])
    x = np.unique(np.round(np.concatenate([[a, b], _GRID[(_GRID > a) & (_GRID < b)], cx[(cx > a) & (cx < b)]]), 2))
    y = np.clip(np.polyval(coef, x), -10.0, 10.0)
    for e in (0, -1):  # an end inside the field's x range is a border crossing: on the border
        if abs(x[e]) < 10.0:
            y[e] = math.copysign(10.0, y[e])
    p = np.round(np.column_stack([x, y]), 2)
    if len(p) < 3 or np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) < 5.0:
        return None
    if rng.random() < 0.5:
        p = p[::-1]
    if rng.random() < 0.1:  # a tenth of the worlds' paths run along y instead of x
        p = p[:, ::-1]
    return p


def _keyframes_for(p: np.ndarray, band: tuple[float, float], rng: np.random.Generator) -> list[list[float]]:
    """Times for path p: each segment at a chord speed on the 0.1 m/s grid within the band
    (a base speed per obstacle, each segment within 0.1 m/s of it), 2 decimals."""
    grid = np.round(np.arange(band[0], band[1] + 1e-9, 0.1), 1)
    base = int(rng.integers(0, len(grid)))
    t = [0.0]
    for seg in np.linalg.norm(np.diff(p, axis=0), axis=1):
        v = grid[min(len(grid) - 1, max(0, base + int(rng.integers(-1, 2))))]
        t.append(float(max(round(t[-1] + seg / v, 2), round(t[-1] + 0.01, 2))))
    return [[float(tk), float(x), float(y)] for tk, (x, y) in zip(t, p)]


def generate_keyframes(difficulty: str, seed: int) -> list[list[list[float]]]:
    """The moving obstacles' keyframes ([[t, x, y], ...] each, world frame) of one generated
    DynaBARN-like world: the 60 worlds' recipe as their data imply it (module docstring,
    docs/dynabarn.md), never one of their keyframe sets. Deterministic in (difficulty, seed)."""
    if difficulty not in COUNTS:
        raise ValueError(f"difficulty: expected 'easy', 'medium' or 'hard', got {difficulty!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**63:
        raise ValueError(f"seed: expected an integer in [0, 2**63), got {seed!r}")
    rng = np.random.default_rng([_TRAIN_KEY, list(COUNTS).index(difficulty), int(seed)])
    n = int(rng.integers(COUNTS[difficulty][0], COUNTS[difficulty][1] + 1))
    shipped = _shipped_keysets()
    out: list[list[list[float]]] = []
    while len(out) < n:
        p = _path(rng)
        if p is None:
            continue
        keys = _keyframes_for(p, SPEEDS[difficulty], rng)
        if tuple(map(tuple, keys)) not in shipped:
            out.append(keys)
    return out


@functools.lru_cache(maxsize=256)
def generated_world(difficulty: str, seed: int) -> Map:
    """A DynaBARN-like world (the 60 worlds' walls, start and goal; generated moving obstacles)
    for training and tuning: :func:`generate_keyframes` as a map (cached: maps are immutable)."""
    keysets = generate_keyframes(difficulty, seed)
    moving = [{"keyframes": k, "duration": k[-1][0], "radius": OBSTACLE_RADIUS} for k in keysets]
    rec = {"start": [*START, 3.14], "goal": list(GOAL), "moving": moving}
    return Map.from_dict(_map_dict_of(rec, f"dynabarn-train-{difficulty}-{int(seed)}"))


def train_worlds(n: int = 60, seed: int = 0) -> list[Map]:
    """``n`` generated train worlds, difficulties in turn (easy, medium, hard, easy, ...), world
    k from seed ``seed * 2**20 + k``: DynaBARN has no train split, so tune on these."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 2**20:
        raise ValueError(f"n: expected an integer in [1, 2**20], got {n!r}")
    names = list(COUNTS)
    return [generated_world(names[k % 3], int(seed) * 2**20 + k) for k in range(int(n))]


# ---- the protocol

class DynaBarnResult(BarnResult):
    """DynaBARN's protocol result: :class:`~iaofc.sim.barn.BarnResult`'s fields (runs, per_world,
    summary, ...; ``world`` is the DynaBARN index 0-59 or a generated world's name) plus
    ``by_difficulty``: the summary of the easy, medium and hard worlds run. Every run records
    its ``phase``. The metric is the intended one (OT = 10 s; docs/dynabarn.md)."""

    run_fields = (*BarnResult.run_fields, "phase")

    @classmethod
    def from_runs(cls, runs: list[dict], **meta: Any) -> "DynaBarnResult":
        r = super().from_runs(runs, **meta)
        groups: dict[str, list[dict]] = {}
        for p in r["per_world"]:
            if isinstance(p["world"], (int, np.integer)):
                groups.setdefault(difficulty(int(p["world"])), []).append(p)
        r["by_difficulty"] = {d: summarise(groups[d]) for d in DIFFICULTIES if d in groups}
        return r  # type: ignore[return-value]

    def to_markdown(self, baseline: bool = False) -> str:
        """The summary overall and per difficulty as a Markdown table (no published rows exist)."""
        lines = ["| controller | worlds | " + " | ".join(SUMMARY_KEYS) + " |",
                 "|" + "---|" * (len(SUMMARY_KEYS) + 2)]
        rows = [("all", self["summary"])] + list(self.get("by_difficulty", {}).items())
        for name, s in rows:
            lines.append(f"| {self.get('controller', '?')} | {name} | "
                         + " | ".join(_cell(s[k], k) for k in SUMMARY_KEYS) + " |")
        return "\n".join(lines) + "\n"


def _cell(v: float, key: str) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "n/a"
    return f"{v:.2f}" if key == "Avg Time" else f"{v:.4f}"


def _world_entries(ws: Any) -> tuple[list[Map], list[Any]]:
    """(maps, labels) of evaluate's ``worlds``: a split name, an index, indices, or maps."""
    bad = f"worlds: expected 'all', 'easy', 'medium', 'hard', indices 0-59 or maps (a list), got {ws!r}"
    if isinstance(ws, str):
        if ws != "all" and ws not in DIFFICULTIES:
            raise ValueError(bad)
        idx = list(range(NUM_WORLDS)) if ws == "all" else list(DIFFICULTIES[ws])
        return [world(i) for i in idx], idx
    if isinstance(ws, Map) or (isinstance(ws, (int, np.integer)) and not isinstance(ws, bool)):
        ws = [ws]
    if isinstance(ws, (dict, set, frozenset)) or not isinstance(ws, (list, tuple, range)):
        raise ValueError(bad)
    maps, labels = [], []
    for w in ws:
        if isinstance(w, Map):
            maps.append(w)
            name = w.name
            labels.append(int(name.split("-")[1]) if name.startswith("dynabarn-") and name[9:].isdigit() else name)
        else:
            maps.append(world(w))
            labels.append(_index(w))
    if not maps:
        raise ValueError("worlds: empty")
    if len(set(labels)) != len(labels):
        raise ValueError("worlds: a world is given twice (results are per world; use runs= for more runs)")
    return maps, labels


def evaluate(controller: Any, worlds: Any = "all", runs: int = 10, seed: int = 0, robot: Any = None,
             guidance: Any = None, threads: int | None = None, progress: bool = True,
             **options: Any) -> DynaBarnResult:
    """Run DynaBARN's protocol: ``runs`` runs of ``controller`` on each world with BARN's
    conditions (:func:`iaofc.sim.barn.protocol_options`: the same robot, sensor, noise, success
    radius 1 m and 100 s), judged by the intended metric (OT = 10 s; run.py's own figure is
    broken for these worlds, docs/dynabarn.md).

    ``worlds``: ``"all"`` (the 60), ``"easy"``, ``"medium"``, ``"hard"``, indices 0-59, or maps
    (e.g. :func:`train_worlds`). ``robot`` and ``guidance``: :func:`iaofc.sim.barn.evaluate`'s by
    default (the challenge's conditions: ``"jackal_challenge_skid"``, ``"costmap"``).
    The runs of one world differ by their seed (:func:`iaofc.sim.barn.run_seeds`): the sensor
    noise and the obstacles' phase (drawn from it unless ``phase=`` is given). Same arguments,
    same result for any thread count.
    """
    import inspect

    from . import barn
    from .controllers import as_controller

    maps, labels = _world_entries(worlds)
    if not isinstance(runs, (int, np.integer)) or isinstance(runs, bool) or not 1 <= runs <= 2**20:
        raise ValueError(f"runs: expected an integer in [1, 2**20], got {runs!r}")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= seed < 2**43:
        raise ValueError(f"seed: expected an integer in [0, 2**43), got {seed!r}")
    defaults = inspect.signature(barn.evaluate).parameters  # BARN's defaults, whatever they are
    if robot is None:
        robot = defaults["robot"].default
    if guidance is None:
        guidance = defaults["guidance"].default
    kw = barn.protocol_options(robot, guidance, **options)
    native = as_controller(controller)
    seeds = barn.run_seeds(int(seed), int(runs))
    rows, wall = barn.run_protocol(maps, labels, native, seeds, kw, threads=threads, progress=progress,
                                   desc=f"DynaBARN {native.name}")
    return DynaBarnResult.from_runs(rows, controller=native.name, options=dict(kw), seed=int(seed),
                                    runs_per_world=int(runs), run_seeds=seeds, wall_time=wall,
                                    robot=robot, guidance=guidance)
