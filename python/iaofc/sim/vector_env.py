"""The native vector stepper from Python: N navigation episodes advanced together, one native
call per step (OpenMP, GIL released), into arrays allocated once (cpp/iaofc/sim/vector_env.hpp).

Used by :class:`iaofc.gym.NavigationVectorEnv` / :class:`iaofc.gym.NavigationEnv`. docs/gym.md describes the
observation, the action scaling, the default reward, the seeding and the autoreset.
"""
from __future__ import annotations

import numbers
from typing import Any, Sequence

import numpy as np

from .._checks import is_int, to_float
from .._core import sim as _sim
from .._core.fuzzy import MAX_BATCH_THREADS as _MAX_THREADS
from .episode import OPTION_NAMES, episode_options
from .maps import Map, builtin_maps, load_map

__all__ = ["VectorStepper", "OBS_NAMES", "METRIC_NAMES", "OUTCOMES", "REWARD_NAMES", "LASER_NAMES",
           "reward_weights", "laser_config", "resolve_maps"]

OBS_NAMES = tuple(_sim.VECTOR_OBS_NAMES)  # the row's columns, defined once in vector_env.hpp
METRIC_NAMES = ("outcome", "steps", "time", "path_length", "cost", "min_clearance", "mean_clearance",
                "heading_smoothness", "omega_smoothness", "final_distance")
OUTCOMES = ("goal", "collision", "timeout")
REWARD_NAMES = ("progress", "collision", "time", "goal")
assert len(OBS_NAMES) == _sim.VECTOR_OBS_DIM and len(METRIC_NAMES) == _sim.VECTOR_NUM_METRICS


def reward_weights(weights: Any = None) -> Any:
    """Native RewardWeights from None (the defaults) or a dict with keys in REWARD_NAMES."""
    w = _sim.RewardWeights()
    if weights is None:
        return w
    if not isinstance(weights, dict):
        raise TypeError(f"reward: expected None, a dict of weights or a callable, got {type(weights).__name__}")
    for k, v in weights.items():
        if k not in REWARD_NAMES:
            raise TypeError(f"reward: unknown weight {k!r} (weights: {', '.join(REWARD_NAMES)})")
        if not isinstance(v, numbers.Real) or isinstance(v, bool):
            raise TypeError(f"reward.{k}: expected a number, got {v!r}")
        setattr(w, k, to_float(v))
    w.validate()
    return w


LASER_NAMES = ("beams", "fov_deg", "range", "offset", "sector_deg")
DEFAULT_LASER = {"beams": 1081, "fov_deg": 270.0}


def laser_config(laser: dict, default_range: float) -> Any:
    """Native LaserConfig from a dict with keys in LASER_NAMES (defaults: 1081 beams over 270
    degrees, range = the robot's ray_range, offset 0, sectors of ray_angle_deg)."""
    if not isinstance(laser, dict):
        raise TypeError(f"laser: expected a dict of laser options, got {type(laser).__name__}")
    c = _sim.LaserConfig()
    values = {**DEFAULT_LASER, "range": default_range, **laser}
    for k, v in values.items():
        if k not in LASER_NAMES:
            raise TypeError(f"laser: unknown option {k!r} (options: {', '.join(LASER_NAMES)})")
        if k == "beams":
            v = _check_int("laser.beams", v, 1, 100_000)
        elif not isinstance(v, numbers.Real) or isinstance(v, bool):
            raise TypeError(f"laser.{k}: expected a number, got {v!r}")
        else:
            v = to_float(v)
        setattr(c, k, v)
    return c


def resolve_maps(map_or_maps: Any) -> list[Map]:
    """None: the built-in maps; a Map, name, path or dict: that map; a sequence: those maps."""
    if map_or_maps is None:
        return [load_map(n) for n in builtin_maps()]
    if isinstance(map_or_maps, (str, Map, dict)) or hasattr(map_or_maps, "__fspath__"):
        return [map_or_maps if isinstance(map_or_maps, Map) else load_map(map_or_maps)]
    if not isinstance(map_or_maps, Sequence) or isinstance(map_or_maps, bytes):
        raise TypeError(f"map_or_maps: expected a map, a sequence of maps or None, got {type(map_or_maps).__name__}")
    if len(map_or_maps) == 0:
        raise ValueError("map_or_maps: need at least one map")
    out = []
    for k, m in enumerate(map_or_maps):
        try:
            out.append(m if isinstance(m, Map) else load_map(m))
        except (TypeError, ValueError) as e:
            raise type(e)(f"map_or_maps[{k}]: {e}") from None
    return out


def _check_int(name: str, value: Any, lo: int, hi: int) -> int:
    if not is_int(value):
        raise TypeError(f"{name}: expected an int, got {value!r}")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{name}: must be in [{lo}, {hi}], got {value}")
    return int(value)


class VectorStepper:
    """N environments over ``maps`` with the episode options of :func:`iaofc.sim.run_batch`.

    ``autoreset=True``: NEXT_STEP (a step after an episode's end resets that environment);
    False: an ended environment waits for :meth:`reset`. Buffers (``obs``, ``reward``,
    ``terminated``, ``truncated``, ``ended``, ``autoreset``, ``metrics``, ``distance``,
    ``prev_distance``) are allocated once and overwritten by every step.
    """

    def __init__(self, maps: Sequence[Map], num_envs: int, *, autoreset: bool = True, reward: Any = None,
                 threads: int | None = None, laser: dict | None = None, include_scan: bool = False,
                 guidance: str = "goal", **options: Any):
        self.maps = list(maps)
        self.num_envs = _check_int("num_envs", num_envs, 1, 1 << 24)
        if threads is not None:
            threads = _check_int("threads", threads, 1, _MAX_THREADS)
        for k in options:
            if k not in OPTION_NAMES:
                raise TypeError(f"unknown option {k!r} (options: {', '.join(OPTION_NAMES)})")
        self.options = episode_options(0, **options)
        if guidance != "goal":  # checked by name natively ('goal' or 'path')
            self.options.guidance = guidance
        if laser is not None:
            r = self.options.robot
            r.laser = laser_config(laser, default_range=r.ray_range)
            self.options.robot = r
            self.options.validate()
        self.weights = reward if isinstance(reward, _sim.RewardWeights) else reward_weights(reward)
        self.native = _sim.VectorEnv([m.native for m in self.maps], self.options, self.weights, self.num_envs,
                                     bool(autoreset), threads or 0, bool(include_scan))
        n = self.num_envs
        self.obs_dim = self.native.obs_dim
        self.obs = np.zeros((n, self.obs_dim), np.float32)
        self.reward = np.zeros(n)
        self.terminated = np.zeros(n, bool)
        self.truncated = np.zeros(n, bool)
        self.ended = np.zeros(n, bool)
        self.autoreset = np.zeros(n, bool)
        self.metrics = np.zeros((n, _sim.VECTOR_NUM_METRICS))
        self.distance = np.zeros(n)
        self.prev_distance = np.zeros(n)
        self.map_names = [m.name for m in self.maps]
        self._actions = np.zeros((n, 2), np.float32)
        # Checked once and kept by the native env: a step passes only the actions.
        self.native.bind_outputs(self.obs, self.reward, self.terminated, self.truncated, self.ended, self.autoreset,
                                 self.metrics, self.distance, self.prev_distance)

    def reset(self, indices: Any = None, seeds: Any = None, maps: Any = None) -> np.ndarray:
        """Resets ``indices`` (default: all) with episode ``seeds`` (one each; None: each
        environment's next episode) on ``maps`` (map indices, -1 to draw from the seed; None:
        all drawn). Returns ``obs`` (all rows; the reset ones rewritten)."""
        ids = np.arange(self.num_envs, dtype=np.int64) if indices is None else np.asarray(indices, dtype=np.int64)
        ids = np.ascontiguousarray(ids.reshape(-1))
        s = None
        if seeds is not None:
            s = np.asarray(seeds)
            if s.shape != ids.shape or s.dtype.kind not in "iu":
                raise ValueError(f"seeds: expected {ids.size} integers, got {seeds!r}")
            if s.size and (s.min() < 0 if s.dtype.kind == "i" else False):
                raise ValueError("seeds: must be >= 0")
            s = np.ascontiguousarray(s.astype(np.uint64))
        mp = None
        if maps is not None:
            mp = np.ascontiguousarray(np.broadcast_to(np.asarray(maps, dtype=np.int64), ids.shape))
        self.native.reset(ids, s, mp, self.obs)
        return self.obs

    def step(self, actions: Any) -> None:
        """Advances every environment one period with ``actions`` (N x 2, normalised v, omega)."""
        a = np.asarray(actions, dtype=np.float32)
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions: expected shape ({self.num_envs}, 2), got {a.shape}")
        if not a.flags.c_contiguous:
            a = np.ascontiguousarray(a)
        self.native.step(a)

    def episodes(self) -> tuple[np.ndarray, np.ndarray]:
        """(map index, episode seed) of every environment's current episode, as new arrays."""
        maps = np.empty(self.num_envs, np.int64)  # every entry written natively
        seeds = np.empty(self.num_envs, np.uint64)
        self.native.episodes(maps, seeds)
        return maps, seeds

    def pose(self, i: int) -> tuple[float, float, float]:
        x, y, theta = self.native.pose(int(i))
        return float(x), float(y), float(theta)

    def map_index(self, i: int) -> int:
        return self.native.map_index(int(i))

    def episode_seed(self, i: int) -> int:
        return self.native.episode_seed(int(i))

    def metrics_dict(self, i: int) -> dict:
        """The metrics of environment i's episode that ended at the last step (plain values)."""
        row = self.metrics[i]
        d: dict[str, Any] = {"outcome": OUTCOMES[int(row[0])]}
        for k, name in enumerate(METRIC_NAMES[1:], start=1):
            d[name] = int(row[k]) if name == "steps" else float(row[k])
        d["map"] = self.map_names[self.map_index(i)]
        d["episode_seed"] = np.uint64(self.episode_seed(i))
        return d
