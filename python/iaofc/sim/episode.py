"""Episodes: one run of a controller on a map (:func:`run_episode`), or many at once in parallel
natively (:func:`run_batch`). Metrics and cost are defined in docs/sim.md."""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from .._checks import is_int, to_float
from .._core import sim as _sim
from .._core.fuzzy import MAX_BATCH_THREADS as _MAX_THREADS
from .controllers import as_controller
from .maps import Map, load_map

__all__ = ["Episode", "BatchResult", "run_episode", "run_batch", "episode_options", "OPTION_NAMES",
           "ROBOT_PRESETS", "SENSOR_KINDS"]

_ROBOT = ("radius", "v_max", "omega_max", "dt", "ray_range", "ray_angle_deg", "v_accel", "omega_accel",
          "slow_distance", "min_fraction", "tau_v", "tau_omega", "slip", "icr_offset", "drift_sigma",
          "sensor_hz", "shield_horizon", "shield_margin", "shield_reverse", "shield_escape")
_DRIVE_FLAGS = ("reverse", "latency")  # RobotConfig's bool and int drive options
_EPISODE_NUMBERS = ("clock_distance",)
_NOISE = {"noise_sigma": "sigma", "dropout": "dropout"}
_EPISODE = ("goal_tolerance", "max_steps", "clearance", "substep_fraction", "trace_scan", "profile", "phase")
_LASER = {"beams": "beams", "fov_deg": "fov_deg", "laser_range": "range", "laser_offset": "offset",
          "sector_deg": "sector_deg"}
_GUIDANCE = ("lookahead", "path_margin", "path_resolution", "path_inflation", "path_inflation_weight")
# guidance="path" only (the known map's planner) and guidance="costmap" only (the sensed costmap).
_PATH_ONLY = ("path_margin", "path_inflation", "path_inflation_weight")
_COSTMAP = ("obstacle_range", "raytrace_range", "inscribed_radius", "inflation_radius", "cost_scaling_factor",
            "replan_hz")
#: The registered sensors (their one definition: the registry in sensor.cpp): name -> {"description",
#: "options": the specs of the options ``sensor_options`` takes (name, default, description,
#: choices, min, max)}, in the registry's order.
SENSOR_KINDS: dict[str, dict[str, Any]] = {k["name"]: {"description": k["description"], "options": k["options"]}
                                           for k in _sim.sensor_kinds()}
_CHOICES = {"robot": None, "sensor": tuple(SENSOR_KINDS), "guidance": ("goal", "path", "costmap"),
            "cost": ("paper", "barn"), "footprint": ("disc", "jackal")}
OPTION_NAMES = (*_CHOICES, "sensor_options", *_ROBOT, *_DRIVE_FLAGS, *_NOISE, *_EPISODE, *_EPISODE_NUMBERS,
                *_LASER, *_GUIDANCE, *_COSTMAP)



def _same(a: Any, b: Any) -> bool:
    return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))


def _preset_keywords(native: Any) -> dict[str, Any]:
    """The keyword options that differ from the defaults in a native preset's EpisodeOptions."""
    d = _sim.EpisodeOptions()
    pairs = [(k, getattr(native.robot, k), getattr(d.robot, k)) for k in (*_ROBOT, *_DRIVE_FLAGS, "footprint")]
    pairs += [(k, getattr(native.robot.laser, a), getattr(d.robot.laser, a)) for k, a in _LASER.items()]
    pairs += [(k, getattr(native.noise, a), getattr(d.noise, a)) for k, a in _NOISE.items()]
    pairs += [(k, getattr(native, k), getattr(d, k)) for k in (*_EPISODE, *_EPISODE_NUMBERS, *_GUIDANCE, *_COSTMAP)]
    out: dict[str, Any] = {k: v for k, v, dv in pairs if not _same(v, dv)}
    if native.robot.laser.beams > 0:
        out["sensor"] = "laser"
    if native.robot.sensor:
        out["sensor"] = native.robot.sensor
    if native.robot.sensor_options:
        out["sensor_options"] = dict(native.robot.sensor_options)
    return out


# Robot presets (docs/sim.md, "Robot presets"): keyword options that other keywords override,
# read from their one definition in C++ (robot_presets.cpp; ROBOT_DESCRIPTIONS says what each is).
ROBOT_PRESETS: dict[str, dict[str, Any]] = {name: _preset_keywords(o) for name, _, o in _sim.robot_presets()}
#: One line on each preset.
ROBOT_DESCRIPTIONS: dict[str, str] = {name: text for name, text, _ in _sim.robot_presets()}
#: The simulator's timeout (steps), from its one definition in C++ (EpisodeOptions).
DEFAULT_MAX_STEPS: int = int(_sim.EpisodeOptions().max_steps)
_DEFAULT_BEAMS = 1081  # sensor="laser" without beams: the UST-10's count

_METRICS = ("outcome", "steps", "time", "path_length", "cost", "min_clearance", "mean_clearance",
            "heading_smoothness", "omega_smoothness", "compute_time_per_step", "final_distance",
            "plans", "triggered_plans", "failed_plans", "expanded_cells", "phase", "shield_steps")
#: The phases of EpisodeResult.profile (with profile=True), CPU seconds of the thread each.
PROFILE_PHASES = ("scan", "costmap", "planning", "control", "collision", "shield")


def _resolve(options: dict) -> dict:
    """The options with the robot preset's values under them, choices checked by name."""
    for k in options:
        if k not in OPTION_NAMES:
            raise TypeError(f"unknown option {k!r} (options: {', '.join(OPTION_NAMES)})")
    robot = options.get("robot", "paper")
    if not isinstance(robot, str) or robot not in ROBOT_PRESETS:
        raise ValueError(f"robot: expected one of {', '.join(ROBOT_PRESETS)}, got {robot!r}")
    merged = {**ROBOT_PRESETS[robot], **{k: v for k, v in options.items() if k != "robot"}}
    for k in ("sensor", "guidance", "cost", "footprint"):
        if k in merged and (not isinstance(merged[k], str) or merged[k] not in (_CHOICES[k] or ())):
            raise ValueError(f"{k}: expected one of {', '.join(_CHOICES[k])}, got {merged[k]!r}")
    sensor = merged.get("sensor", "rays")
    if sensor != "laser":
        laser_given = [k for k in _LASER if k in options]
        if sensor == "rays" and options.get("trace_scan"):  # the other kinds may scan (checked natively)
            laser_given.append("trace_scan")
        if laser_given:
            raise ValueError(f"{laser_given[0]}: a laser option needs sensor='laser'")
        for k in _LASER:
            merged.pop(k, None)
    if "sensor_options" not in options and sensor != ROBOT_PRESETS[robot].get("sensor", "rays"):
        merged.pop("sensor_options", None)  # a preset's sensor options are its own sensor's
    guidance = merged.get("guidance", "goal")
    if guidance == "goal":
        given = [k for k in (*_GUIDANCE, *_COSTMAP) if k in options]
        if given:
            need = "guidance='costmap'" if given[0] in _COSTMAP else "guidance='path' or 'costmap'"
            raise ValueError(f"{given[0]}: a guidance option needs {need}")
        for k in (*_GUIDANCE, *_COSTMAP):
            merged.pop(k, None)
    elif guidance == "path":
        given = [k for k in _COSTMAP if k in options]
        if given:
            raise ValueError(f"{given[0]}: an option of the sensed costmap, needs guidance='costmap'")
        for k in _COSTMAP:  # a preset's costmap values do not apply to the known map's planner
            merged.pop(k, None)
    else:  # costmap: the known map's planner options do not apply
        given = [k for k in _PATH_ONLY if k in options]
        if given:
            raise ValueError(f"{given[0]}: an option of the known map's planner (guidance='path'); the sensed "
                             "costmap's are obstacle_range, raytrace_range, inscribed_radius, inflation_radius, "
                             "cost_scaling_factor, replan_hz")
        for k in _PATH_ONLY:
            merged.pop(k, None)
    return merged


def _sensor_options(given: Any) -> dict[str, float | str]:
    """``sensor_options`` as the native map: names to numbers or strings (TypeError naming the bad
    item; names and values are checked natively against the kind's specs: ValueError)."""
    if not isinstance(given, dict):
        raise TypeError(f"sensor_options: expected a dict of option names to numbers or strings, got {given!r}")
    out: dict[str, float | str] = {}
    for k, v in given.items():
        if not isinstance(k, str):
            raise TypeError(f"sensor_options: option names are strings, got {k!r}")
        if isinstance(v, str):
            out[k] = v
        elif isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_)):
            out[k] = to_float(v)
        else:
            raise TypeError(f"sensor_options[{k!r}]: expected a number or a string, got {v!r}")
    return out


def episode_options(seed: int = 0, **options: Any) -> Any:
    """Native EpisodeOptions from keyword options (names in OPTION_NAMES; TypeError otherwise).

    ``robot`` (a name of ROBOT_PRESETS, robot_presets.cpp's) sets a preset that the
    other keywords override; ``footprint`` is "disc" (the disc of ``radius``) or "jackal" (its
    chassis and wheels, swept with the heading); the drive: ``reverse``, ``tau_v``, ``tau_omega``,
    ``latency`` (control periods), ``slip``, ``icr_offset`` and ``drift_sigma`` (a skid's drift on
    turns, default off); ``clock_distance`` starts the clock (and the time
    limit) once the robot is that far from its start; ``sensor`` is a registered kind (SENSOR_KINDS):
    "rays" (the paper's three rays), "laser" (beams, fov_deg, laser_range, laser_offset, sector_deg) or
    another, configured by ``sensor_options`` (a dict of its options, SENSOR_KINDS[kind]["options"]);
    ``guidance`` is "goal", "path" (the known map's
    path: lookahead, path_margin, path_resolution, path_inflation, path_inflation_weight) or
    "costmap" (replanned on a costmap sensed from a scan sensor's scans: lookahead, path_resolution as the
    cell size, obstacle_range, raytrace_range, inscribed_radius, inflation_radius,
    cost_scaling_factor, replan_hz); ``profile`` times the step's phases; ``cost`` is "paper" (the paper's cost) or "barn" (BARN's
    metric as a cost, docs/barn.md). docs/sim.md has them all."""
    o = _sim.EpisodeOptions()
    options = _resolve(options)
    sensor = options.pop("sensor", "rays")
    guidance = options.pop("guidance", "goal")
    cost = options.pop("cost", "paper")
    sensor_opts = _sensor_options(options.pop("sensor_options", {}))
    if sensor == "laser":
        options.setdefault("beams", _DEFAULT_BEAMS)
    if sensor != "rays" or sensor_opts:
        # "rays" unnamed: the native rule (the laser if it has beams), so that a laser set later
        # (VectorStepper's laser=) is the sensor, as before.
        r = o.robot
        r.sensor = sensor
        r.sensor_options = sensor_opts
        o.robot = r
    for k, v in options.items():
        if k == "phase" and v is None:  # drawn from the seed (the native default, NaN)
            continue
        if k in ("clearance", "trace_scan", "reverse", "profile"):
            if not isinstance(v, bool):
                raise TypeError(f"option {k!r} expects a bool, got {v!r}")
        elif k == "beams":
            if not is_int(v):
                raise TypeError(f"option 'beams' expects an int, got {v!r}")
            if not 1 <= v <= 100000:
                raise ValueError(f"beams: must be in [1, 100000], got {v}")
        elif k in ("max_steps", "latency"):
            if not is_int(v):
                raise TypeError(f"option {k!r} expects an int, got {v!r}")
        elif k == "footprint":
            pass  # a choice, checked by name above
        elif not isinstance(v, (int, float, np.integer, np.floating)) or isinstance(v, bool):
            raise TypeError(f"option {k!r} expects a number, got {v!r}")
        if k in _ROBOT:
            r = o.robot
            setattr(r, k, to_float(v))
            o.robot = r
        elif k in _DRIVE_FLAGS or k == "footprint":
            if k == "latency" and not 0 <= v <= 16:
                raise ValueError(f"latency: must be in [0, 16] control periods, got {v}")
            r = o.robot
            setattr(r, k, v if k != "latency" else int(v))
            o.robot = r
        elif k in _EPISODE_NUMBERS:
            setattr(o, k, to_float(v))
        elif k in _LASER:
            r = o.robot
            las = r.laser
            setattr(las, _LASER[k], int(v) if k == "beams" else to_float(v))
            r.laser = las
            o.robot = r
        elif k in _GUIDANCE or k in _COSTMAP:
            setattr(o, k, to_float(v))
        elif k in _NOISE:
            n = o.noise
            setattr(n, _NOISE[k], to_float(v))
            o.noise = n
        else:
            if k == "max_steps" and not -2**31 <= v < 2**31:
                raise ValueError(f"max_steps: must be in [1, 1e8], got {v}")
            setattr(o, k, v if k in ("clearance", "trace_scan", "profile") else (int(v) if k == "max_steps" else to_float(v)))
    o.guidance = guidance
    o.cost = cost
    if not is_int(seed) or not 0 <= int(seed) < 2**64:
        raise ValueError(f"seed: expected an integer in [0, 2**64), got {seed!r}")
    o.seed = int(seed)
    o.validate()
    return o


class Episode:
    """The outcome and metrics of one episode (and its per-step ``trace`` when asked for).

    ``trace`` maps variable names to numpy arrays: x, y, theta, time and dynamic_x / _y /
    _angle (steps + 1 rows: the pose before each step and the final one); v, omega, Steer,
    DistanceFront, DistanceFrontLeft, DistanceFrontRight, AngleGoal, Turn, DistanceGoal,
    clearance (one per step).
    """

    def __init__(self, native: Any, trace: dict | None, map_name: str, controller: str, seed: int):
        for k in _METRICS:
            setattr(self, k, getattr(native, k))
        self.final_pose = tuple(native.final_pose)
        self.profile = dict(zip(PROFILE_PHASES, native.profile))
        self.trace = trace
        self.map = map_name
        self.controller = controller
        self.seed = seed

    @property
    def success(self) -> bool:
        return self.outcome == "goal"

    def metrics(self) -> dict:
        """The metrics as a plain dict (JSON-friendly)."""
        d = {k: getattr(self, k) for k in _METRICS}
        d.update(map=self.map, controller=self.controller, seed=self.seed)
        return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in d.items()}

    def path(self) -> np.ndarray:
        """(steps + 1) x 2 array of positions (needs trace=True)."""
        if self.trace is None:
            raise ValueError("this episode was run without trace=True")
        return np.column_stack([self.trace["x"], self.trace["y"]])

    def __repr__(self) -> str:
        return (f"Episode({self.controller!r} on {self.map!r}: {self.outcome} after {self.steps} steps, "
                f"length {self.path_length:.1f}, cost {self.cost:.4f})")


def _map(m: Any) -> Map:
    return m if isinstance(m, Map) else load_map(m)


def run_episode(map: Any, controller: Any, seed: int = 0, trace: bool = False, **robot_options: Any) -> Episode:
    """Run one episode of ``controller`` (a FuzzySystem, FuzzyController, DWA, APF, a Python
    :class:`iaofc.sim.Controller` such as a PolicyController, or a name of
    :data:`iaofc.sim.controllers.CONTROLLERS`) on ``map``
    (a Map, built-in name, path or dict). ``seed`` keys the sensor noise. Options: robot
    (a name of ROBOT_PRESETS), sensor (a kind of SENSOR_KINDS: "rays", "laser", ...),
    sensor_options, guidance ("goal", "path", "costmap"),
    footprint ("disc", "jackal"), reverse, tau_v, tau_omega, latency, slip, icr_offset, drift_sigma,
    clock_distance, radius, v_max,
    omega_max, dt, v_accel, omega_accel, ray_range, ray_angle_deg, beams, fov_deg, laser_range,
    laser_offset, sector_deg, noise_sigma, dropout, goal_tolerance, max_steps, clearance,
    substep_fraction, lookahead, path_margin, path_resolution, trace_scan, cost ("paper",
    "barn") (docs/sim.md)."""
    m = _map(map)
    native = as_controller(controller)
    o = episode_options(seed, **robot_options)
    r, t = _sim.run_episode(m.native, native, o, bool(trace))
    return Episode(r, t, m.name, native.name, int(seed))


class BatchResult:
    """Episodes of every (controller, map, seed) combination.

    ``episodes[c][m][s]`` is an :class:`Episode`; ``cost``, ``path_length``, ``time``,
    ``steps``, ``min_clearance`` are arrays of shape (controllers, maps, seeds) and
    ``outcome`` an array of strings of that shape. ``mean_cost()`` averages over maps and
    seeds (the tuning cost), per controller.
    """

    def __init__(self, episodes: list, shape: tuple[int, int, int]):
        self.episodes = episodes
        self.shape = shape
        flat = [e for per_c in episodes for per_m in per_c for e in per_m]
        for k in ("cost", "path_length", "time", "steps", "min_clearance", "mean_clearance",
                  "heading_smoothness", "omega_smoothness", "compute_time_per_step", "final_distance", "phase"):
            setattr(self, k, np.array([getattr(e, k) for e in flat]).reshape(shape))
        self.outcome = np.array([e.outcome for e in flat], dtype=object).reshape(shape)

    def mean_cost(self) -> np.ndarray:
        return self.cost.reshape(self.shape[0], -1).mean(axis=1)

    def success_rate(self) -> np.ndarray:
        return (self.outcome == "goal").reshape(self.shape[0], -1).mean(axis=1)

    def __getitem__(self, idx: tuple[int, int, int]) -> Episode:
        c, m, s = idx
        return self.episodes[c][m][s]

    def __len__(self) -> int:
        return int(np.prod(self.shape))

    def __repr__(self) -> str:
        return f"BatchResult(shape={self.shape}, mean cost per controller={np.round(self.mean_cost(), 4).tolist()})"


def run_batch(maps: Sequence[Any], controllers: Sequence[Any], seeds: Sequence[int] = (0,), *,
              threads: int | None = None, trace: bool = False, **robot_options: Any) -> BatchResult:
    """Run every (controller, map, seed) episode natively in parallel (OpenMP, GIL released).

    A controller written in Python (:class:`iaofc.sim.Controller`, e.g. a PolicyController) runs
    like the native ones, a clone per thread; its Python calls take turns holding the GIL.

    Results do not depend on ``threads`` (default: OpenMP's, i.e. OMP_NUM_THREADS or all cores).
    Native work runs in calls of a few hundred episodes; Ctrl-C stops one within about 0.1 s,
    inside its running episodes (docs/threads.md, "Interrupting").
    """
    if isinstance(maps, (str, Map, dict)):
        maps = [maps]
    if not isinstance(controllers, (list, tuple)):
        controllers = [controllers]
    ms = [_map(m) for m in maps]
    natives = [as_controller(c) for c in controllers]
    seeds = list(seeds)
    if not ms or not natives or not seeds:
        raise ValueError("run_batch: need at least one map, one controller and one seed")
    for k, s in enumerate(seeds):
        if not is_int(s) or not 0 <= s < 2**64:
            raise ValueError(f"seeds[{k}]: expected an integer in [0, 2**64), got {s!r}")
    seeds = [int(s) for s in seeds]
    if threads is not None and (not is_int(threads)
                                or not 1 <= threads <= _MAX_THREADS):
        raise ValueError(f"threads: expected an int in [1, {_MAX_THREADS}], got {threads!r}")
    o = episode_options(0, **robot_options)
    native_maps = [m.native for m in ms]
    # Every (controller, map, seed) job, controller-major, run in native calls of at most
    # _CHUNK episodes (each stops within a few steps of Ctrl-C).
    jobs = [(c, mi, s) for c in range(len(natives)) for mi in range(len(ms)) for s in seeds]
    by_controller: dict[int, list] = {c: [] for c in range(len(natives))}
    for lo in range(0, len(jobs), _CHUNK):
        chunk = jobs[lo:lo + _CHUNK]
        res, traces = _sim.run_jobs(native_maps, natives, chunk, o, threads or 0, bool(trace))
        for k, (c, mi, s) in enumerate(chunk):
            by_controller[c].append(Episode(res[k], traces[k] if trace else None, ms[mi].name, natives[c].name, s))
    flat = [e for c in range(len(natives)) for e in by_controller[c]]
    it = iter(flat)
    episodes = [[[next(it) for _ in seeds] for _ in ms] for _ in natives]
    return BatchResult(episodes, (len(natives), len(ms), len(seeds)))


_CHUNK = 256
