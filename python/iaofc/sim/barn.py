"""BARN, the Benchmark for Autonomous Robot Navigation (docs/barn.md): its 300 worlds as maps,
the optimal paths, and the challenge's test protocol (:func:`evaluate`).

The worlds and path files ship inside the package (``iaofc/data/barn/barn-worlds.tar.xz``,
unchanged from the challenge's repository, MIT licence in ``iaofc/data/barn/LICENSE``); the
archive is read once, on first use, and each world is parsed (with :func:`load_gazebo_world`'s
safe parser) when first asked for and cached.

Frames: BARN's worlds are in metres in the Gazebo frame. A map's frame is [0, 8] x [0, 16]: the
Gazebo frame shifted by (+6.25, +1.0), i.e. bounds x in [-6.25, 1.75], y in [-1, 15]
(``Map.origin`` = (-6.25, -1.0); :func:`to_barn` / :func:`from_barn` convert).
"""
from __future__ import annotations

import functools
import io
import math
import os
import re
import tarfile
import time as _time
import zlib
from pathlib import Path
from collections.abc import Sequence
from typing import Any, Iterable

import numpy as np

from .controllers import CONTROLLERS as _REGISTRY
from .gazebo import world_from_bytes
from .maps import Map

__all__ = ["world", "worlds", "reference_path", "optimal_path", "optimal_time", "navigation_metric",
           "to_barn", "from_barn", "evaluate", "BarnResult", "BarnWorld", "NUM_WORLDS", "START", "GOAL",
           "START_HEADING_DEG", "BOUNDS", "ORIGIN", "SUCCESS_RADIUS", "TIME_LIMIT", "OPTIMAL_SPEED",
           "START_GOAL_CLEARANCE", "PUBLISHED_DWA", "PROTOCOL_NOISE", "protocol_options", "controller", "CONTROLLERS",
           "tuned_options", "run_seeds", "SUMMARY_KEYS", "BarnWorlds"]

NUM_WORLDS: int = 300
#: Start and goal in BARN's (Gazebo) frame, metres; the start faces +y (run.py: 1.57 rad).
START: tuple[float, float] = (-2.25, 3.0)
START_HEADING_DEG: float = 90.0
GOAL: tuple[float, float] = (-2.25, 13.0)
#: The map's extent in BARN's frame: (x_min, x_max, y_min, y_max).
BOUNDS: tuple[float, float, float, float] = (-6.25, 1.75, -1.0, 15.0)
#: Where the map's (0, 0) is in BARN's frame (map = BARN - ORIGIN).
ORIGIN: tuple[float, float] = (BOUNDS[0], BOUNDS[2])
#: The protocol: success = centre within 1 m of the goal; 100 s of simulated time; 2 m/s for OT.
SUCCESS_RADIUS: float = 1.0
TIME_LIMIT: float = 100.0
OPTIMAL_SPEED: float = 2.0
#: Start and goal must keep this much (m) from every obstacle and edge (the map key).
START_GOAL_CLEARANCE: float = 0.3
#: The protocol's range noise (metres, one standard deviation per reading; the UST-10LX's
#: stated accuracy is +-40 mm): evaluate() passes noise_sigma = PROTOCOL_NOISE / ray_range
#: (the simulator's noise is in units of the readings' range) unless told otherwise.
PROTOCOL_NOISE: float = 0.02
#: The challenge's published baseline: ROS move_base + DWA in Gazebo, 50 test worlds x 10 runs.
PUBLISHED_DWA: dict = {"Avg Time": 33.47, "Avg Metric": 0.1693, "Avg Success": 0.88,
                       "Avg Collision": 0.048, "Avg Timeout": 0.072}

_CELL = 0.15  # path grid cell (2 x the cylinder radius 0.075), metres
# path cell (x, y) -> BARN frame: the generator's (where the cells are) and the challenge's
# scripts' (run.py, for the metric's path length): one cell off in x, 0.1 m in y.
_CELL_FRAMES = {"geometry": (-4.425, 5.175), "metric": (-4.575, 5.075)}
_DATA = Path(__file__).resolve().parent.parent / "data" / "barn"
_ARCHIVE = _DATA / "barn-worlds.tar.xz"
_MEMBER = re.compile(r"(?:^|/)(world|path)_(\d+)\.(world|npy)$")
_MAX_PATH_CELLS = 100_000


def _index(i: Any) -> int:
    if not isinstance(i, (int, np.integer)) or isinstance(i, bool) or not 0 <= i < NUM_WORLDS:
        raise ValueError(f"BARN world index: expected an integer in [0, {NUM_WORLDS}), got {i!r}")
    return int(i)


def _split(split: str) -> list[int]:
    if split == "test":
        return list(range(0, NUM_WORLDS, 6))
    if split == "train":
        return [i for i in range(NUM_WORLDS) if i % 6 != 0]
    if split == "all":
        return list(range(NUM_WORLDS))
    raise ValueError(f"split: expected 'test', 'train' or 'all', got {split!r}")


class BarnWorlds(Sequence):
    """A sequence of BARN worlds, each a :class:`BarnWorld` loaded (and cached) when first
    indexed. ``indices``: the world numbers; slicing gives another ``BarnWorlds``, so
    ``iaofc.tune(c, worlds("train")[:5], ...)`` reads only those five worlds."""

    __slots__ = ("_indices", "_root")

    def __init__(self, indices: Iterable[int], root: Any = None):
        self._indices = tuple(_index(i) for i in indices)
        self._root = _root(root)

    indices = property(lambda self: list(self._indices), doc="The world numbers (0...299).")
    root = property(lambda self: self._root, doc="The BARN checkout read, or None (the shipped data).")

    def __len__(self) -> int:
        return len(self._indices)

    def __getitem__(self, k: Any) -> Any:
        if isinstance(k, slice):
            return BarnWorlds(self._indices[k], self._root)
        return world(self._indices[k], self._root)

    def __repr__(self) -> str:
        ix = self._indices
        shown = ", ".join(map(str, ix)) if len(ix) <= 6 else f"{ix[0]}, {ix[1]}, ..., {ix[-1]}"
        return f"BarnWorlds({len(ix)} worlds: {shown})"


def worlds(split: str = "test", root: Any = None) -> BarnWorlds:
    """The worlds of a split as a :class:`BarnWorlds` sequence (maps loaded lazily;
    ``.indices`` the numbers): ``"test"`` the challenge's 50 (0, 6, ..., 294), ``"train"``
    the other 250, ``"all"`` 0...299. This is the one source of the test list: tune and
    choose options on ``"train"`` only."""
    return BarnWorlds(_split(split), root)


# ------------------------------------------------------------------ data

@functools.lru_cache(maxsize=1)
def _shipped() -> tuple[dict, dict]:
    """The shipped archive read once: ({i: zlib-compressed world XML}, {i: path cells})."""
    world_bytes: dict[int, bytes] = {}
    paths: dict[int, np.ndarray] = {}
    with tarfile.open(_ARCHIVE, "r:xz") as tar:
        for member in tar:
            m = _MEMBER.search(member.name)
            if not member.isfile() or not m:
                continue
            f = tar.extractfile(member)
            if f is None:
                continue
            data = f.read()
            k = int(m.group(2))
            if m.group(1) == "world":
                world_bytes[k] = zlib.compress(data, 1)  # 162 MB of XML kept in ~10 MB
            else:
                paths[k] = _cells(data, f"{_ARCHIVE}:{member.name}")
    return world_bytes, paths


def _cells(data: bytes, where: str) -> np.ndarray:
    try:
        a = np.load(io.BytesIO(data), allow_pickle=False)
    except (ValueError, OSError, EOFError) as e:
        raise ValueError(f"{where}: not a .npy array: {e}") from None
    if (a.ndim != 2 or a.shape[1] != 2 or not 1 <= a.shape[0] <= _MAX_PATH_CELLS
            or not np.issubdtype(a.dtype, np.integer)):
        raise ValueError(f"{where}: expected an (n, 2) integer array of path cells, got {a.dtype} {a.shape}")
    return a.astype(np.int64)


def _find(root: Path, names: Sequence[str]) -> Path:
    for n in names:
        p = root / n
        if p.is_file():
            return p
    raise ValueError(f"{root}: no {Path(names[0]).name} (looked for {', '.join(names)})")


# A BARN checkout: the dataset's own layout or the challenge's (jackal_helper/worlds/BARN/...).
_WORLD_DIRS = ("", "worlds/", "worlds/BARN/", "jackal_helper/worlds/BARN/", "barn/")
_PATH_DIRS = ("", "path_files/", "worlds/path_files/", "worlds/BARN/path_files/",
              "jackal_helper/worlds/BARN/path_files/", "barn/")


def _world_bytes(i: int, root: str | None) -> tuple[bytes, str]:
    if root is None:
        return zlib.decompress(_shipped()[0][i]), f"BARN world_{i}.world (shipped)"
    p = _find(Path(root), [f"{d}world_{i}.world" for d in _WORLD_DIRS])
    return p.read_bytes(), str(p)


@functools.lru_cache(maxsize=None)
def _path_cells(i: int, root: str | None) -> np.ndarray:
    if root is None:
        a = _shipped()[1].get(i)
        if a is None:
            raise ValueError(f"BARN path_{i}.npy missing from {_ARCHIVE}")
        return a
    p = _find(Path(root), [f"{d}path_{i}.npy" for d in _PATH_DIRS])
    return _cells(p.read_bytes(), str(p))


def _root(root: Any) -> str | None:
    return None if root is None else os.fspath(root)


# ------------------------------------------------------------------ frames and paths

def to_barn(xy: Any) -> np.ndarray:
    """Map-frame points (..., 2) in BARN's (Gazebo) frame: xy + ORIGIN."""
    return np.asarray(xy, dtype=float) + np.asarray(ORIGIN)


def from_barn(xy: Any) -> np.ndarray:
    """BARN-frame points (..., 2) in the map frame: xy - ORIGIN."""
    return np.asarray(xy, dtype=float) - np.asarray(ORIGIN)


def reference_path(i: int, frame: str = "geometry", root: Any = None) -> np.ndarray:
    """World i's precomputed path (path_i.npy) as an (n, 2) array of cell centres in BARN's
    frame. ``frame="geometry"``: where the cells are (the generator's frame, 0.15 x - 4.425,
    0.15 y + 5.175; keeps >= 0.375 m from every cylinder); ``"metric"``: the challenge's scripts'
    conversion (0.15 x - 4.575, 0.15 y + 5.075), used only for the metric's optimal time."""
    if frame not in _CELL_FRAMES:
        raise ValueError(f"frame: expected 'geometry' or 'metric', got {frame!r}")
    cells = _path_cells(_index(i), _root(root))
    x0, y0 = _CELL_FRAMES[frame]
    return np.column_stack([_CELL * cells[:, 0] + x0, _CELL * cells[:, 1] + y0])


def optimal_path(i: int, root: Any = None) -> np.ndarray:
    """The path the metric measures, in BARN's frame: start, every cell (metric frame), goal."""
    return np.vstack([START, reference_path(i, "metric", root), GOAL])


def optimal_time(i: int, root: Any = None) -> float:
    """OT of world i: the length of :func:`optimal_path` at 2 m/s (seconds)."""
    p = optimal_path(i, root)
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)) / OPTIMAL_SPEED)


def navigation_metric(success: Any, time: Any, optimal_time: Any) -> np.ndarray:
    """The challenge's score of a run: success * OT / clip(T, 2 OT, 8 OT) (at most 0.5).
    Broadcasts over arrays; a failed run scores 0 whatever its time (NaN times included)."""
    s = np.asarray(success, dtype=bool)
    ot = np.asarray(optimal_time, dtype=float)
    t = np.asarray(time, dtype=float)
    score = ot / np.clip(np.where(s, t, 8 * ot), 2 * ot, 8 * ot)
    return np.where(s, score, 0.0)


class BarnWorld(Map):
    """A BARN world as a :class:`Map` (map frame, metres) with its reference path.

    ``index``; ``path``: the reference path's cells (geometry frame) in map coordinates;
    ``metric_path``: start, cells (metric frame), goal in map coordinates; ``optimal_time``: OT
    (also in the map's JSON, so the ``cost="barn"`` episode cost uses it).
    """

    __slots__ = ("_index", "_path", "_metric_path")
    _index: int
    _path: np.ndarray
    _metric_path: np.ndarray

    index = property(lambda self: self._index)
    path = property(lambda self: self._path.copy())
    metric_path = property(lambda self: self._metric_path.copy())


@functools.lru_cache(maxsize=None)
def _world(i: int, root: str | None) -> BarnWorld:
    data, where = _world_bytes(i, root)
    # The importer validates the world in BARN's frame (models, numbers, start/goal inside a model).
    m = world_from_bytes(data, where, start=(*START, START_HEADING_DEG), goal=GOAL, bounds=BOUNDS,
                         name=f"barn-{i}", extra={"start_goal_clearance": START_GOAL_CLEARANCE})
    ot = optimal_time(i, root)  # > 0: the path runs from start to goal, 10 m apart
    m._data["optimal_time"] = ot
    m.native.optimal_time = ot
    w = BarnWorld(m._data, m.native)  # the validated map, not built a second time
    w._index = i
    w._path = from_barn(reference_path(i, "geometry", root))
    w._metric_path = from_barn(optimal_path(i, root))
    for a in (w._path, w._metric_path):
        a.flags.writeable = False
    return w


def world(i: int, root: Any = None) -> BarnWorld:
    """BARN world i (0...299) as a ready map: its cylinders as circles, the challenge's start
    (heading +y) and goal, the agreed bounds, and its reference path (see :class:`BarnWorld`).
    ``root``: a BARN checkout to read instead of the shipped data (world_i.world and
    path_i.npy, or its worlds/BARN/ and path_files/ folders)."""
    return _world(_index(i), _root(root))


# ------------------------------------------------------------------ controllers

#: Names :func:`controller` knows (the CLI's --controller choices besides a .fis file).
CONTROLLERS = tuple(_REGISTRY)  # the registry of iaofc.sim.controllers
_TUNED = "iaofc_barn"  # data/barn/iaofc_barn.fis and .json: the shipped IAO-tuned controller


def tuned_options() -> dict:
    """The episode options the shipped ``tuned`` controller is reported with (docs/barn.md,
    "Measured results"; ``iaofc.reproduce.barn.OPTIONS`` when it was tuned): pass them to
    :func:`evaluate` with ``controller("tuned")`` to get its row again."""
    import json

    return dict(json.loads((_DATA / f"{_TUNED}.json").read_text())["options"])
# DWA's and APF's defaults are in the paper's map units (robot radius 5); on BARN (metres) their
# lengths are scaled by the ratio of robot radii, 0.267 / 5.
_LENGTH_SCALE = 0.267 / 5.0


def controller(name: "str | os.PathLike") -> Any:
    """A controller for BARN by name (:data:`iaofc.sim.controllers.CONTROLLERS`: ``table1`` (the
    paper's IT2 Table 1), ``table7``, ``type1`` (Table 1's type-1 version), ``dwa`` / ``apf`` (the
    baselines with their length parameters scaled from map units to metres by 0.267 / 5, unless
    the simulator derives them from the robot itself), ``tuned`` (the shipped IAO-tuned Table 1 of
    docs/barn.md; run it with :func:`tuned_options`)), or a path to a ``.fis`` file."""
    from .._controllers import load_system
    from .controllers import FuzzyController
    from .controllers import controller as by_name

    s = os.fspath(name)
    if isinstance(s, str) and s in _REGISTRY:
        return by_name(s, length_scale=_LENGTH_SCALE)
    if s.endswith(".fis") or Path(s).is_file():
        return FuzzyController(load_system(s))
    raise ValueError(f"controller: expected one of {', '.join(CONTROLLERS)} or a .fis file, got {s!r}")


# ------------------------------------------------------------------ the protocol

_OUTCOMES = ("goal", "collision", "timeout")


def protocol_options(robot: Any = "jackal", guidance: Any = "path", **options: Any) -> dict:
    """The episode keywords of the BARN protocol, as :func:`evaluate` gives them to
    :func:`iaofc.sim.run_batch` (and as ``iaofc.tune`` takes them, so tuning sees the same
    episodes): ``robot``, ``guidance``, the other ``options``, the protocol's success radius
    (1 m, as ``goal_tolerance``) and time limit (100 s, as ``max_steps`` = 100 s / dt with the
    dt the episodes will use), the sensor noise: ``noise_sigma`` = :data:`PROTOCOL_NOISE`
    metres over the readings' range (``ray_range``) unless given."""
    from .episode import episode_options

    for k in ("goal_tolerance", "max_steps"):
        if k in options:
            raise ValueError(f"{k}: fixed by the BARN protocol (success within {SUCCESS_RADIUS} m, "
                             f"{TIME_LIMIT:g} s); not an option of evaluate")
    kw = dict(options)
    if robot is not None:
        kw["robot"] = robot
    if guidance is not None:
        kw["guidance"] = guidance
    robot_cfg = episode_options(0, **kw).robot  # validates the options, naming the bad one
    kw.setdefault("noise_sigma", PROTOCOL_NOISE / float(robot_cfg.ray_range))
    kw["goal_tolerance"] = SUCCESS_RADIUS
    kw["max_steps"] = max(1, int(math.floor(TIME_LIMIT / float(robot_cfg.dt) + 1e-9)))
    episode_options(0, **kw)
    return kw


def _world_list(ws: Any, root: str | None) -> tuple[list[int], str | None]:
    """(indices, root) of evaluate's ``worlds``: a split name, a BarnWorlds, BarnWorld maps,
    an index or indices."""
    bad = f"worlds: expected 'test', 'train', 'all', worlds(...), BARN world maps or indices, got {ws!r}"
    if isinstance(ws, str):
        if ws not in ("test", "train", "all"):
            raise ValueError(bad)
        return _split(ws), root
    if isinstance(ws, BarnWorlds):
        if root is not None and ws.root is not None and ws.root != root:
            raise ValueError(f"worlds were read from {ws.root!r} but root={root!r}")
        out, root = ws.indices, root if root is not None else ws.root
    elif isinstance(ws, BarnWorld):
        out = [ws.index]
    elif isinstance(ws, (int, np.integer)) and not isinstance(ws, bool):
        out = [_index(ws)]
    else:
        try:
            out = [w.index if isinstance(w, BarnWorld) else _index(w) for w in ws]
        except TypeError:
            raise ValueError(bad) from None
    if not out:
        raise ValueError("worlds: empty")
    return out, root


def run_seeds(seed: int, runs: int) -> list[int]:
    """The episode (sensor-noise) seeds of runs 0...runs-1 under protocol seed ``seed``:
    seed * 2**20 + run, so that two protocol seeds never share a run's noise."""
    return [seed * 2**20 + r for r in range(runs)]


_RUN_FIELDS = ("world", "run", "seed", "outcome", "time", "metric", "path_length", "min_clearance",
               "optimal_time", "steps")
_WORLD_FIELDS = ("world", "runs", "success", "collision", "timeout", "time", "metric", "path_length",
                 "min_clearance", "optimal_time")
SUMMARY_KEYS = ("Avg Time", "Avg Metric", "Avg Success", "Avg Collision", "Avg Timeout")


class BarnResult(dict):
    """The protocol's result (a dict with attribute access, like scipy's OptimizeResult).

    ``runs``: one dict per run (world, run, seed, outcome, time, metric, path_length,
    min_clearance, optimal_time, steps); ``per_world``: per world the means over its runs (time over
    successful runs, NaN if none); ``summary``: the means over worlds (Avg Time over the worlds
    with a success); ``controller``, ``worlds``, ``options`` (the keywords run_batch got, so a
    run can be replayed: ``run_batch(world, controller, [run_seeds[r]], **options)``),
    ``run_seeds``, ``seed``, ``runs_per_world``, ``robot``, ``guidance``, ``wall_time`` (seconds
    running the episodes) and ``load_time`` (seconds reading worlds not yet cached).
    """

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    @classmethod
    def from_runs(cls, runs: list[dict], **meta: Any) -> "BarnResult":
        """Per-world means and the summary of run rows (world, outcome, time, metric, ...)."""
        order: list[int] = []
        by_world: dict[int, list[dict]] = {}
        for r in runs:
            if r["world"] not in by_world:
                order.append(r["world"])
                by_world[r["world"]] = []
            by_world[r["world"]].append(r)
        per_world = []
        for w in order:
            rs = by_world[w]
            ok = [r for r in rs if r["outcome"] == "goal"]
            per_world.append({
                "world": w, "runs": len(rs),
                "success": len(ok) / len(rs),
                "collision": sum(r["outcome"] == "collision" for r in rs) / len(rs),
                "timeout": sum(r["outcome"] == "timeout" for r in rs) / len(rs),
                "time": float(np.mean([r["time"] for r in ok])) if ok else math.nan,
                "metric": float(np.mean([r["metric"] for r in rs])),
                "path_length": float(np.mean([r["path_length"] for r in rs])),
                "min_clearance": float(np.nanmean([r["min_clearance"] for r in rs]))
                if any(not math.isnan(r["min_clearance"]) for r in rs) else math.nan,
                "optimal_time": rs[0]["optimal_time"],
            })
        times = [p["time"] for p in per_world if not math.isnan(p["time"])]
        summary = {
            "Avg Time": float(np.mean(times)) if times else math.nan,
            "Avg Metric": float(np.mean([p["metric"] for p in per_world])),
            "Avg Success": float(np.mean([p["success"] for p in per_world])),
            "Avg Collision": float(np.mean([p["collision"] for p in per_world])),
            "Avg Timeout": float(np.mean([p["timeout"] for p in per_world])),
        }
        return cls(runs=runs, per_world=per_world, summary=summary, worlds=order, **meta)

    def to_markdown(self, baseline: bool = True) -> str:
        """The summary as a Markdown table (with the published DWA row when ``baseline``)."""
        head = "| controller | simulator | " + " | ".join(SUMMARY_KEYS) + " |"
        lines = [head, "|" + "---|" * (len(SUMMARY_KEYS) + 2)]
        s = self["summary"]
        lines.append(f"| {self.get('controller', '?')} | iaofc (kinematic 2-D) | "
                     + " | ".join(_fmt(s[k], k) for k in SUMMARY_KEYS) + " |")
        if baseline:
            lines.append("| DWA (published) | Gazebo + move_base | "
                         + " | ".join(_fmt(PUBLISHED_DWA[k], k) for k in SUMMARY_KEYS) + " |")
        return "\n".join(lines) + "\n"

    def to_csv(self, per: str = "world") -> str:
        """CSV text: ``per="world"`` one row per world (means), ``"run"`` one row per run."""
        if per not in ("world", "run"):
            raise ValueError(f"per: expected 'world' or 'run', got {per!r}")
        fields, rows = (_WORLD_FIELDS, self["per_world"]) if per == "world" else (_RUN_FIELDS, self["runs"])
        out = [",".join(fields)]
        for r in rows:
            out.append(",".join(_csv(r[f]) for f in fields))
        return "\n".join(out) + "\n"

    def __repr__(self) -> str:
        s = self["summary"]
        return (f"BarnResult({self.get('controller', '?')!r}, {len(self['per_world'])} worlds x "
                f"{len(self['runs']) // max(1, len(self['per_world']))} runs: "
                + ", ".join(f"{k} {_fmt(s[k], k)}" for k in SUMMARY_KEYS) + ")")


def _fmt(v: float, key: str) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "n/a"
    return f"{v:.2f}" if key == "Avg Time" else f"{v:.4f}"


def _csv(v: Any) -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def evaluate(controller: Any, worlds: Any = "test", runs: int = 10, seed: int = 0,
             robot: Any = "jackal", guidance: Any = "path", threads: int | None = None,
             progress: bool = True, root: Any = None, **options: Any) -> BarnResult:
    """Run the BARN challenge's protocol: ``runs`` runs of ``controller`` on each world, judged
    as the challenge's run.py does (docs/barn.md, "Protocol").

    ``worlds``: ``"test"`` (the 50 test worlds), ``"train"``, ``"all"``, a :class:`BarnWorlds`
    (e.g. ``worlds("train")[:10]``), BARN world maps, an index or a list of indices.
    ``robot``, ``guidance`` and the other ``options`` (``sensor``, ``noise_sigma``, ``dt``, ...)
    go to :func:`iaofc.sim.run_batch`; the protocol fixes the success radius (1 m, as
    ``goal_tolerance``) and the time limit (100 s, as ``max_steps`` = 100 s / dt).
    The runs of one world differ by their sensor-noise seed (:func:`run_seeds`); the noise is
    the protocol's (:func:`protocol_options`) unless given. Everything runs natively in
    parallel (``threads``: OpenMP's default), a few worlds per call; same arguments, same
    result for any thread count. ``progress`` shows a bar over worlds.
    """
    from .controllers import as_controller
    from .episode import run_batch

    ws, root = _world_list(worlds, _root(root))
    if not isinstance(runs, (int, np.integer)) or isinstance(runs, bool) or not 1 <= runs <= 2**20:
        raise ValueError(f"runs: expected an integer in [1, 2**20], got {runs!r}")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= seed < 2**43:
        raise ValueError(f"seed: expected an integer in [0, 2**43), got {seed!r}")
    kw = protocol_options(robot, guidance, **options)
    native = as_controller(controller)
    seeds = run_seeds(int(seed), int(runs))
    t_load = _time.perf_counter()
    maps = [world(i, root) for i in ws]  # parsed once per process, then cached
    load_time = _time.perf_counter() - t_load
    group = max(1, math.ceil(64 / runs))  # enough episodes per native call for every thread
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(ws), desc=f"BARN {native.name}", unit="world", leave=False)
    rows: list[dict] = []
    t0 = _time.perf_counter()
    try:
        for lo in range(0, len(maps), group):
            chunk = maps[lo:lo + group]
            b = run_batch(chunk, [native], seeds, threads=threads, **kw)
            for k, m in enumerate(chunk):
                for r, s in enumerate(seeds):
                    e = b.episodes[0][k][r]
                    ok = e.outcome == "goal"
                    rows.append({"world": m.index, "run": r, "seed": s, "outcome": e.outcome,
                                 "time": float(e.time),
                                 "metric": float(navigation_metric(ok, e.time, m.optimal_time)),
                                 "path_length": float(e.path_length),
                                 "min_clearance": float(e.min_clearance),
                                 "optimal_time": m.optimal_time, "steps": int(e.steps)})
            if bar is not None:
                bar.update(len(chunk))
    finally:
        if bar is not None:
            bar.close()
    unknown = {r["outcome"] for r in rows} - set(_OUTCOMES)
    if unknown:  # a new outcome of the simulator must be mapped onto the protocol's three
        raise RuntimeError(f"BARN protocol: unexpected episode outcome(s) {sorted(unknown)}")
    return BarnResult.from_runs(rows, controller=native.name, options=dict(kw), seed=int(seed),
                                runs_per_world=int(runs), run_seeds=seeds,
                                wall_time=_time.perf_counter() - t0, load_time=load_time,
                                robot=robot, guidance=guidance)
