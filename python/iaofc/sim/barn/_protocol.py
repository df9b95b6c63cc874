"""The challenge's test protocol: :func:`protocol_options` and :func:`evaluate`."""
from __future__ import annotations

import math
import time as _time
from collections.abc import Iterable, Mapping, Set
from typing import Any

import numpy as np

from ._archive import _index, _root
from ._metric import navigation_metric
from ._result import BarnResult
from ._worlds import BarnWorld, BarnWorlds, _split, world

#: The protocol: success = centre within 1 m of the goal; 100 s of simulated time; 2 m/s for OT.
SUCCESS_RADIUS: float = 1.0
TIME_LIMIT: float = 100.0
#: The challenge's conditions (docs/barn.md, "Conditions"): the Jackal as run.py runs it (its
#: chassis and wheels, control.yaml's drive with lag and latency, the skid's centre of rotation
#: 0.05 m ahead as calibrated against the challenge's Gazebo log on train worlds, the simulated
#: UST-10 with its 1 mm noise, the clock from 0.1 m), knowing only its sensors: the costmap
#: sensed from the laser. ``"jackal_challenge"`` is the same robot turning exactly in place.
DEFAULT_ROBOT: str = "jackal_challenge_skid"
DEFAULT_GUIDANCE: str = "costmap"

_OUTCOMES = ("goal", "collision", "timeout")


def protocol_options(robot: Any = DEFAULT_ROBOT, guidance: Any = DEFAULT_GUIDANCE, **options: Any) -> dict:
    """The episode keywords of the BARN protocol, as :func:`evaluate` gives them to
    :func:`iaofc.sim.run_batch` (and as ``iaofc.tune`` takes them, so tuning sees the same
    episodes): ``robot`` (default: the challenge's Jackal, ``"jackal_challenge_skid"``), ``guidance``
    (default: ``"costmap"``, sensed from the laser; ``"path"`` is the *known map*), the other
    ``options``, the protocol's success radius (1 m, as ``goal_tolerance``) and time limit
    (100 s, as ``max_steps`` = 100 s / dt with the dt the episodes will use). The sensor noise
    is the robot preset's in metres (the UST-10's 1 mm for ``jackal_challenge_skid``, 2 cm for
    ``jackal``), i.e. ``noise_sigma`` rescaled when ``ray_range`` is changed, unless given."""
    from ..episode import episode_options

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
    if "noise_sigma" not in kw:
        # The simulator's noise is in units of ray_range: keep the preset's noise in metres
        # when ray_range is changed (a reading range is not a sensor's accuracy).
        preset = episode_options(0, **({"robot": kw["robot"]} if "robot" in kw else {}))
        if float(robot_cfg.ray_range) != float(preset.robot.ray_range):
            kw["noise_sigma"] = float(preset.noise.sigma) * float(preset.robot.ray_range) / float(robot_cfg.ray_range)
    kw["goal_tolerance"] = SUCCESS_RADIUS
    kw["max_steps"] = max(1, int(math.floor(TIME_LIMIT / float(robot_cfg.dt) + 1e-9)))
    episode_options(0, **kw)
    return kw


def _world_list(ws: Any, root: str | None) -> list[BarnWorld | tuple[int, str | None]]:
    """What evaluate runs, in order, for its ``worlds``: a split name, a BarnWorlds, BarnWorld
    maps (run as given: a checkout's map is that checkout's), an index or indices (read from
    ``root``). Each entry is a map or (index, root) to read; a world given twice is refused
    (rows and means are per world number), as are unordered collections (a dict, a set)."""
    bad = (f"worlds: expected 'test', 'train', 'all', worlds(...), BARN world maps or indices "
           f"(in a list or tuple), got {ws!r}")
    items: list[Any]
    if isinstance(ws, str):
        if ws not in ("test", "train", "all"):
            raise ValueError(bad)
        items = _split(ws)
    elif isinstance(ws, BarnWorlds):
        if root is not None and ws.root is not None and ws.root != root:
            raise ValueError(f"worlds were read from {ws.root!r} but root={root!r}")
        root = root if root is not None else ws.root
        items = ws.indices
    elif isinstance(ws, BarnWorld) or (isinstance(ws, (int, np.integer)) and not isinstance(ws, bool)):
        items = [ws]
    elif isinstance(ws, (Mapping, Set)) or not isinstance(ws, Iterable):
        raise ValueError(bad)
    else:
        items = list(ws)
    out: list[BarnWorld | tuple[int, str | None]] = []
    seen: set[int] = set()
    for w in items:
        entry = w if isinstance(w, BarnWorld) else (_index(w), root)
        i = entry.index if isinstance(entry, BarnWorld) else entry[0]
        if i in seen:
            raise ValueError(f"worlds: world {i} is given twice (results are per world; "
                             "use runs= for more runs of one world)")
        seen.add(i)
        out.append(entry)
    if not out:
        raise ValueError("worlds: empty")
    return out


def run_protocol(maps: list, labels: list, native: Any, seeds: list[int], options: dict, *,
                 threads: int | None = None, progress: bool = True, desc: str = "") -> tuple[list[dict], float]:
    """The runs of a protocol: ``native`` on every map with every seed, a few maps per native
    call, judged by the challenge's metric against each map's ``optimal_time``; returns one
    row per run (world = the map's label, run, seed, outcome, time, metric, metric_4ot, path_length,
    min_clearance, optimal_time, steps, phase) and the seconds the episodes took. Shared by
    BARN's and DynaBARN's protocols (docs/barn.md, docs/dynabarn.md)."""
    from ..episode import run_batch

    runs = len(seeds)
    group = max(1, math.ceil(64 / runs))  # enough episodes per native call for every thread
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(maps), desc=desc, unit="world", leave=False)
    rows: list[dict] = []
    t0 = _time.perf_counter()
    try:
        for lo in range(0, len(maps), group):
            chunk = maps[lo:lo + group]
            b = run_batch(chunk, [native], seeds, threads=threads, **options)
            for k, m in enumerate(chunk):
                for r, s in enumerate(seeds):
                    e = b.episodes[0][k][r]
                    ok = e.outcome == "goal"
                    rows.append({"world": labels[lo + k], "run": r, "seed": s, "outcome": e.outcome,
                                 "time": float(e.time),
                                 "metric": float(navigation_metric(ok, e.time, m.optimal_time)),
                                 "metric_4ot": float(navigation_metric(ok, e.time, m.optimal_time, 4.0)),
                                 "path_length": float(e.path_length),
                                 "min_clearance": float(e.min_clearance),
                                 "optimal_time": m.optimal_time, "steps": int(e.steps),
                                 "phase": float(e.phase)})
            if bar is not None:
                bar.update(len(chunk))
    finally:
        if bar is not None:
            bar.close()
    unknown = {r["outcome"] for r in rows} - set(_OUTCOMES)
    if unknown:  # a new outcome of the simulator must be mapped onto the protocol's three
        raise RuntimeError(f"protocol: unexpected episode outcome(s) {sorted(unknown)}")
    return rows, _time.perf_counter() - t0


def run_seeds(seed: int, runs: int) -> list[int]:
    """The episode (sensor-noise) seeds of runs 0...runs-1 under protocol seed ``seed``:
    seed * 2**20 + run, so that two protocol seeds never share a run's noise."""
    return [seed * 2**20 + r for r in range(runs)]


def evaluate(controller: Any, worlds: Any = "test", runs: int = 10, seed: int = 0,
             robot: Any = DEFAULT_ROBOT, guidance: Any = DEFAULT_GUIDANCE, threads: int | None = None,
             progress: bool = True, root: Any = None, **options: Any) -> BarnResult:
    """Run the BARN challenge's protocol: ``runs`` runs of ``controller`` on each world, judged
    as the challenge's run.py does (docs/barn.md, "Protocol").

    ``worlds``: ``"test"`` (the 50 test worlds), ``"train"``, ``"all"``, a :class:`BarnWorlds`
    (e.g. ``worlds("train")[:10]``), BARN world maps, an index or a list of indices.
    ``robot`` (default ``"jackal_challenge_skid"``), ``guidance`` (default ``"costmap"``: the robot
    knows only its sensors; ``"path"`` hands it the true map's path, a *known map* result) and
    the other ``options`` (``sensor``, ``noise_sigma``, ``dt``, ...) go to
    :func:`iaofc.sim.run_batch`; the protocol fixes the success radius (1 m, as
    ``goal_tolerance``) and the time limit (100 s, as ``max_steps`` = 100 s / dt).
    The runs of one world differ by their sensor-noise seed (:func:`run_seeds`); the noise is
    the robot preset's unless given. Everything runs natively in
    parallel (``threads``: OpenMP's default), a few worlds per call; same arguments, same
    result for any thread count. ``progress`` shows a bar over worlds.
    """
    from ..controllers import as_controller

    ws = _world_list(worlds, _root(root))
    if not isinstance(runs, (int, np.integer)) or isinstance(runs, bool) or not 1 <= runs <= 2**20:
        raise ValueError(f"runs: expected an integer in [1, 2**20], got {runs!r}")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= seed < 2**43:
        raise ValueError(f"seed: expected an integer in [0, 2**43), got {seed!r}")
    kw = protocol_options(robot, guidance, **options)
    native = as_controller(controller)
    seeds = run_seeds(int(seed), int(runs))
    t_load = _time.perf_counter()
    # parsed once per process, then cached (a checkout's again when its files change)
    maps = [w if isinstance(w, BarnWorld) else world(*w) for w in ws]
    load_time = _time.perf_counter() - t_load
    rows, wall_time = run_protocol(maps, [m.index for m in maps], native, seeds, kw, threads=threads,
                                   progress=progress, desc=f"BARN {native.name}")
    return BarnResult.from_runs(rows, controller=native.name, options=dict(kw), seed=int(seed),
                                runs_per_world=int(runs), run_seeds=seeds,
                                wall_time=wall_time, load_time=load_time,
                                robot=robot, guidance=guidance)
