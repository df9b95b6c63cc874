"""Gymnasium environments over the native vector stepper (docs/gym.md):
:class:`NavigationEnv` (a ``gymnasium.Env``, N = 1) and :class:`NavigationVectorEnv` (a
``gymnasium.vector.VectorEnv`` stepping all N robots in one native call)."""
from __future__ import annotations

import functools
import threading
from typing import Any, Callable

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .._checks import is_int
from ..sim.episode import DEFAULT_MAX_STEPS
from ..sim.episode import ROBOT_PRESETS, SENSOR_KINDS
from ..sim.vector_env import METRIC_NAMES, OBS_NAMES, OUTCOMES, VectorStepper, resolve_maps

__all__ = ["NavigationEnv", "NavigationVectorEnv", "make_barn_env", "make_barn_vector_env",
           "make_dynabarn_env", "make_dynabarn_vector_env", "dynabarn_train_worlds",
           "SENSORS", "GUIDANCES", "ROBOTS"]

SENSORS = tuple(SENSOR_KINDS)  # their one definition: the registry in sensor.cpp
GUIDANCES = ("goal", "path", "costmap")  # costmap: sensed from a scan (sensor="laser" or another scan sensor)
ROBOTS = tuple(ROBOT_PRESETS)  # their one definition: robot_presets.cpp

_OBS_LOW = np.array([0, 0, 0, -1, 0, -1], np.float32)
_OBS_HIGH = np.ones(len(OBS_NAMES), np.float32)


def _choice(name: str, value: Any, allowed: tuple[str, ...]) -> str:
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected one of {', '.join(map(repr, allowed))}, got {value!r}")
    if value not in allowed:
        raise ValueError(f"{name}: expected one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value


class _Config:
    """The arguments both environments share, checked by name."""

    def __init__(self, map_or_maps: Any, sensor: Any, guidance: Any, robot: Any, reward: Any, max_steps: Any,
                 include_scan: Any, laser: Any, options: dict):
        self.robot = _choice("robot", robot, ROBOTS)
        if sensor is None:  # the robot's own: the paper's three rays, the Jackal's laser
            sensor = ROBOT_PRESETS[self.robot].get("sensor", "rays")
        self.sensor = _choice("sensor", sensor, SENSORS)
        self.guidance = _choice("guidance", guidance, GUIDANCES)
        if not isinstance(include_scan, bool):
            raise TypeError(f"include_scan: expected a bool, got {include_scan!r}")
        if include_scan and self.sensor == "rays":
            raise ValueError("include_scan=True needs a scan sensor such as sensor='laser' (the three-ray sensor's "
                             "scan is its three readings, already in the observation)")
        if laser is not None and self.sensor != "laser":
            raise ValueError("laser: laser options need sensor='laser'")
        self.laser = (laser or {}) if self.sensor == "laser" else None
        self.include_scan = include_scan
        if "max_steps" in options:
            raise TypeError("max_steps: pass it as the max_steps argument")
        self.maps = resolve_maps(map_or_maps)
        self.reward_fn: Callable | None = None
        weights = reward
        if callable(reward):
            self.reward_fn, weights = reward, None
        elif reward is not None and not isinstance(reward, dict):
            raise TypeError(f"reward: expected None, a dict of weights or a callable, got {type(reward).__name__}")
        self.weights = weights
        self.max_steps = max_steps
        self.options = dict(options, max_steps=max_steps, sensor=self.sensor)
        if self.robot != "paper":
            # The preset (iaofc.sim.ROBOT_PRESETS) carries its own laser; a laser dict given
            # here overrides it.
            self.options = {"robot": self.robot, **self.options}
            self.laser = laser

    def stepper(self, num_envs: int, threads: int | None) -> VectorStepper:
        s = VectorStepper(self.maps, num_envs, autoreset=True, reward=self.weights, threads=threads,
                          laser=self.laser, include_scan=self.include_scan, guidance=self.guidance,
                          **self.options)
        self.obs_dim = s.obs_dim
        return s

    def observation_space(self) -> spaces.Box:
        extra = self.obs_dim - len(_OBS_LOW)  # the scan's beams, in [0, 1]
        return spaces.Box(np.concatenate([_OBS_LOW, np.zeros(extra, np.float32)]),
                          np.concatenate([_OBS_HIGH, np.ones(extra, np.float32)]), dtype=np.float32)

    def action_space(self) -> spaces.Box:
        return spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)


def _exclusive(method: Callable) -> Callable:
    """Refuses a call while another thread is inside one of the environment's calls
    (docs/threads.md): an environment's native state is stepped by one thread at a time."""
    @functools.wraps(method)
    def call(self: Any, *args: Any, **kwargs: Any) -> Any:
        lock = self._in_use
        if not lock.acquire(blocking=False):
            raise RuntimeError(f"{type(self).__name__} is in use by another thread (its {method.__name__}() "
                               "cannot run during another call on it); use one environment per thread")
        try:
            return method(self, *args, **kwargs)
        finally:
            lock.release()
    return call


def _seed_value(name: str, seed: Any) -> int:
    if not is_int(seed) or not 0 <= int(seed) < 2**64:
        raise ValueError(f"{name}: expected an integer in [0, 2**64), got {seed!r}")
    return int(seed)


def _map_option(options: dict | None, stepper: VectorStepper, per_env: bool = False) -> Any:
    if not options:
        return None
    unknown = set(options) - {"map", "reset_mask"}
    if unknown:
        raise ValueError(f"options: unknown key(s) {sorted(unknown)} (keys: 'map', 'reset_mask')")
    m = options.get("map")
    if m is None:
        return None
    if per_env and isinstance(m, (list, tuple, np.ndarray)):  # one map per environment
        if len(m) != stepper.num_envs:
            raise ValueError(f"options['map']: expected one map per environment ({stepper.num_envs}), got {len(m)}")
        return np.array([_map_option({"map": x}, stepper) for x in m], dtype=np.int64)
    names = stepper.map_names
    if isinstance(m, str):
        if m not in names:
            raise ValueError(f"options['map']: {m!r} is not one of this environment's maps {names}")
        return names.index(m)
    if not is_int(m) or not 0 <= int(m) < len(names):
        raise ValueError(f"options['map']: expected a map name or an index in [0, {len(names)}), got {m!r}")
    return int(m)


_OUTCOME_OBJECTS = np.array(OUTCOMES, dtype=object)
# The info keys after "outcome", in their order: (metric, its mask).
_INFO_KEYS = tuple((name, "_" + name) for name in METRIC_NAMES[1:])


def _end_infos(s: VectorStepper) -> dict:
    """The infos of a vector step where some episodes ended: every metric as an array of N with
    its ``_`` mask (0, or None for ``outcome``, where the mask is False), plus map and
    episode_seed. Built from the ended rows only: new arrays every call."""
    ended = s.ended.copy()
    idx = ended.nonzero()[0]
    rows = s.metrics[idx]
    vals = np.zeros((len(METRIC_NAMES), ended.size))  # one row per metric, 0 where no episode ended
    vals[:, idx] = rows.T
    outcome = np.empty(ended.size, dtype=object)  # None
    outcome[idx] = _OUTCOME_OBJECTS[rows[:, 0].astype(np.intp)]
    infos: dict = {"outcome": outcome, "_outcome": ended}
    for (name, mask), row in zip(_INFO_KEYS, vals[1:]):
        infos[name] = row
        infos[mask] = ended
    infos["steps"] = vals[1].astype(np.int64)
    infos["map"], infos["episode_seed"] = s.episodes()
    infos["_map"] = infos["_episode_seed"] = ended
    return infos


def _apply_reward_fn(fn: Callable, s: VectorStepper, actions: np.ndarray) -> np.ndarray:
    batch = {"observation": s.obs, "action": actions, "reward": s.reward, "terminated": s.terminated,
             "truncated": s.truncated, "distance": s.distance, "previous_distance": s.prev_distance,
             "autoreset": s.autoreset}
    r = np.asarray(fn(batch), dtype=np.float64)
    if r.shape != (s.num_envs,):
        raise ValueError(f"reward: the callable returned shape {r.shape}, expected ({s.num_envs},)")
    r = r.copy()
    r[s.autoreset] = 0.0
    return r


class NavigationEnv(gym.Env):
    """One robot navigating a map (docs/gym.md), over the native vector stepper with N = 1.

    Observation: Box(6,) float32 = (DLF, DF, DRF, AngleGoal, DistanceGoal, Turn), the fuzzy
    controller's inputs (``sensor``: a kind of iaofc.sim.SENSOR_KINDS; with a scan sensor such as
    ``sensor="laser"`` the readings are the scan's three sectors; ``include_scan=True`` appends
    every beam's reading / the scan's largest range). ``laser``: a dict of laser options
    (beams=1081, fov_deg=270, range=ray_range, offset=0, sector_deg); another kind's options go
    in ``sensor_options`` (a dict).
    Action: Box(2,) in [-1, 1]: v = (a0 + 1) / 2 * v_max (a0 * v_max when the robot may reverse,
    e.g. robot="jackal_challenge"), omega = a1 * omega_max (counter-clockwise). terminated on goal or collision, truncated after
    max_steps steps; the info of the last step holds the episode's metrics (outcome, steps,
    time, path_length, cost, min/mean clearance, smoothness, final_distance, map, episode_seed).

    ``map_or_maps``: None (the built-in maps), a map (Map, name, path, dict) or a list of them;
    each episode's map is drawn from its seed (or chosen by ``reset(options={"map": name})``).
    ``reward``: None (default weights), a dict of weights (progress, collision, time, goal) or
    a callable ``fn(batch) -> rewards`` on the batch arrays (docs/gym.md). Robot and episode
    options as in :func:`iaofc.sim.run_episode` (radius, v_max, noise_sigma, ...).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, map_or_maps: Any = None, *, sensor: str | None = None, guidance: str = "goal",
                 robot: str = "paper", reward: Any = None, max_steps: int = DEFAULT_MAX_STEPS, include_scan: bool = False,
                 laser: dict | None = None, render_mode: str | None = None, **options: Any):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        self._cfg = _Config(map_or_maps, sensor, guidance, robot, reward, max_steps, include_scan, laser, options)
        self._s = self._cfg.stepper(1, 1)
        self.observation_space = self._cfg.observation_space()
        self.action_space = self._cfg.action_space()
        self.render_mode = render_mode
        self._base_seed: int | None = None
        self._needs_reset = True
        self._path: list[tuple[float, float]] = []
        self._in_use = threading.Lock()

    @property
    def maps(self) -> list:
        return self._cfg.maps

    @_exclusive
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=None if seed is None else _seed_value("seed", seed))
        m = _map_option(options, self._s)
        if options and "reset_mask" in options:
            raise ValueError("options['reset_mask']: only for NavigationVectorEnv")
        if seed is not None:
            seeds = [_seed_value("seed", seed)]
        elif self._base_seed is None:  # never seeded: a seed from Gymnasium's entropy-seeded np_random
            seeds = [int(self.np_random.integers(0, 2**63))]
        else:
            seeds = None  # the next episode of the last seed
        if seeds is not None:
            self._base_seed = seeds[0]
        self._s.reset([0], seeds, None if m is None else [m])
        self._needs_reset = False
        if self.render_mode is not None:
            self._path = [self._s.pose(0)[:2]]
        # episode_seed as np.uint64 (seeds use all 64 bits; SyncVectorEnv batches infos by type).
        return self._s.obs[0].copy(), {"map": self._s.map_names[self._s.map_index(0)],
                                       "episode_seed": np.uint64(self._s.episode_seed(0))}

    @_exclusive
    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self._needs_reset:
            raise RuntimeError("NavigationEnv.step: call reset() first (after the end of an episode too)")
        a = np.asarray(action, dtype=np.float32).reshape(1, -1)
        if a.shape != (1, 2):
            raise ValueError(f"action: expected 2 numbers (v, omega), got shape {np.shape(action)}")
        s = self._s
        s.step(a)
        r = _apply_reward_fn(self._cfg.reward_fn, s, a) if self._cfg.reward_fn else s.reward
        info: dict = {}
        if s.ended[0]:
            self._needs_reset = True
            info = s.metrics_dict(0)
        if self.render_mode is not None:
            self._path.append(s.pose(0)[:2])
        return s.obs[0].copy(), float(r[0]), bool(s.terminated[0]), bool(s.truncated[0]), info

    @_exclusive
    def render(self) -> np.ndarray | None:
        if self.render_mode != "rgb_array":
            return None
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        from ..sim.plotting import plot_map

        m = self._cfg.maps[self._s.map_index(0)]
        fig = plot_map(m, [np.asarray(self._path)] if len(self._path) > 1 else [],
                       robot_radius=self._s.options.robot.radius)
        fig.set_size_inches(4, 4)
        ax = fig.axes[0]
        x, y, th = self._s.pose(0)
        r = self._s.options.robot.radius
        import matplotlib.patches as mpatches

        ax.add_patch(mpatches.Circle((x, y), r, color="tab:blue"))
        ax.plot([x, x + 2 * r * np.cos(th)], [y, y + 2 * r * np.sin(th)], color="k", lw=1)
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        frame = np.asarray(canvas.buffer_rgba())[..., :3].copy()
        import matplotlib.pyplot as plt

        plt.close(fig)
        return frame

    @_exclusive
    def close(self) -> None:
        pass


class NavigationVectorEnv(VectorEnv):
    """``num_envs`` robots stepped together in one native call per step (OpenMP, GIL released).

    Same arguments, spaces and episodes as :class:`NavigationEnv` (environment i after
    ``reset(seed=s)`` is bit-identical to ``NavigationEnv`` reset with seed s + i). Autoreset:
    ``AutoresetMode.NEXT_STEP`` (the step after an episode's end returns the next episode's
    first observation, reward 0, not terminated or truncated; that env's action is ignored).
    ``infos`` of a step where episodes ended hold their metrics as arrays with ``_``-masks
    (``infos["cost"][i]`` valid where ``infos["_cost"][i]``). ``threads``: OpenMP threads
    (results do not depend on it). ``copy=False`` returns the internal observation buffer
    (overwritten by the next step) instead of a copy.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, map_or_maps: Any = None, *, sensor: str | None = None, guidance: str = "goal",
                 robot: str = "paper", reward: Any = None, max_steps: int = DEFAULT_MAX_STEPS, include_scan: bool = False,
                 laser: dict | None = None, threads: int | None = None, copy: bool = True,
                 render_mode: str | None = None, **options: Any):
        if render_mode is not None:
            raise ValueError(f"render_mode: NavigationVectorEnv does not render, got {render_mode!r}")
        if not isinstance(copy, bool):
            raise TypeError(f"copy: expected a bool, got {copy!r}")
        self._cfg = _Config(map_or_maps, sensor, guidance, robot, reward, max_steps, include_scan, laser, options)
        self._s = self._cfg.stepper(num_envs, threads)
        self.num_envs = self._s.num_envs
        self.single_observation_space = self._cfg.observation_space()
        self.single_action_space = self._cfg.action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self._copy = copy
        self._seeded = False
        self._ids = np.arange(self.num_envs, dtype=np.int64)
        self._started = np.zeros(self.num_envs, bool)  # reset at least once
        self._in_use = threading.Lock()

    @property
    def maps(self) -> list:
        return self._cfg.maps

    @_exclusive
    def reset(self, *, seed: int | list | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        n = self.num_envs
        if isinstance(seed, (list, tuple, np.ndarray)):
            super().reset(seed=None)
        else:
            super().reset(seed=None if seed is None else _seed_value("seed", seed))
        m = _map_option(options, self._s, per_env=True)
        ids = self._ids
        if options and options.get("reset_mask") is not None:
            mask = np.asarray(options["reset_mask"])
            if mask.shape != (n,) or mask.dtype != bool:
                raise ValueError(f"options['reset_mask']: expected a bool array of shape ({n},)")
            ids = self._ids[mask]
        if isinstance(m, np.ndarray):
            m = m[ids]
        if seed is None:
            seeds = None
            if not self._seeded:  # never seeded: base seeds from the entropy-seeded np_random
                seeds = self.np_random.integers(0, 2**63, size=n, dtype=np.int64)[ids].astype(np.uint64)
        elif isinstance(seed, (list, tuple, np.ndarray)):
            if len(seed) != n:
                raise ValueError(f"seed: expected {n} seeds, got {len(seed)}")
            seeds = np.array([_seed_value(f"seed[{i}]", s) for i, s in enumerate(seed)], dtype=np.uint64)[ids]
        else:
            s0 = _seed_value("seed", seed)
            if s0 + n > 2**64:
                raise ValueError(f"seed: seed + num_envs must be at most 2**64, got {seed}")
            seeds = (np.uint64(s0) + self._ids.astype(np.uint64))[ids]
        if seeds is not None:
            self._seeded = self._seeded or ids.size == n
        self._s.reset(ids, seeds, m)
        self._started[ids] = True
        obs = self._s.obs.copy() if self._copy else self._s.obs
        maps, seeds = self._s.episodes()
        info = {"map": maps, "_map": np.ones(n, bool), "episode_seed": seeds, "_episode_seed": np.ones(n, bool)}
        return obs, info

    @_exclusive
    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        if not self._started.all():
            never = np.flatnonzero(~self._started)
            raise RuntimeError(f"NavigationVectorEnv.step: call reset() first (environment(s) "
                               f"{never[:8].tolist()}{' ...' if never.size > 8 else ''} never reset)")
        s = self._s
        a = np.asarray(actions, dtype=np.float32)
        s.step(a)
        rew = _apply_reward_fn(self._cfg.reward_fn, s, a) if self._cfg.reward_fn else s.reward.copy()
        infos = _end_infos(s) if s.ended.any() else {}
        obs = s.obs.copy() if self._copy else s.obs
        return obs, rew, s.terminated.copy(), s.truncated.copy(), infos

    @_exclusive
    def close_extras(self, **kwargs: Any) -> None:
        pass


def barn_train_worlds() -> list[int]:
    """The BARN worlds iaofc/BARN-v0 draws from: the train split only (never the 50 test worlds)."""
    from ..sim import barn

    train, test = barn.worlds("train").indices, set(barn.worlds("test").indices)
    assert not test.intersection(train), "BARN train and test worlds overlap"
    return train


def _barn_kwargs(kwargs: dict) -> dict:
    """The challenge's conditions (barn.DEFAULT_ROBOT, barn.DEFAULT_GUIDANCE: the Jackal as run.py
    runs it, knowing only its laser) on the BARN train worlds; other keywords as NavigationEnv's."""
    from ..sim import barn

    bad = {"map_or_maps", "robot", "guidance"} & set(kwargs)
    if bad:
        raise TypeError(f"iaofc/BARN-v0 fixes {', '.join(sorted(bad))}")
    return dict(kwargs, map_or_maps=[barn.world(i) for i in barn_train_worlds()], robot=barn.DEFAULT_ROBOT,
                guidance=barn.DEFAULT_GUIDANCE, sensor=kwargs.get("sensor", "laser"))


def make_barn_env(**kwargs: Any) -> NavigationEnv:
    """iaofc/BARN-v0: the challenge's Jackal with the sensed costmap's guidance on the BARN train
    worlds."""
    return NavigationEnv(**_barn_kwargs(kwargs))


def make_barn_vector_env(num_envs: int = 1, **kwargs: Any) -> NavigationVectorEnv:
    return NavigationVectorEnv(num_envs, **_barn_kwargs(kwargs))


def dynabarn_train_worlds(n: int = 60, seed: int = 0) -> list:
    """The worlds iaofc/DynaBARN-v0 draws from: ``n`` generated DynaBARN-like train worlds
    (:func:`iaofc.sim.dynabarn.train_worlds`), never the 60 DynaBARN worlds."""
    from ..sim import dynabarn

    return dynabarn.train_worlds(n, seed=seed)


def _dynabarn_kwargs(kwargs: dict) -> dict:
    from ..sim import dynabarn

    bad = {"map_or_maps", "robot", "guidance"} & set(kwargs)
    if bad:
        raise TypeError(f"iaofc/DynaBARN-v0 fixes {', '.join(sorted(bad))} (choose the train worlds with "
                        "train_worlds=N and train_seed=S)")
    kw = dict(kwargs)
    n, seed = kw.pop("train_worlds", 60), kw.pop("train_seed", 0)
    if isinstance(n, bool) or not is_int(n) or not 1 <= int(n) <= 2**20:
        raise ValueError(f"train_worlds: expected an integer in [1, 2**20], got {n!r}")
    if isinstance(seed, bool) or not is_int(seed) or not 0 <= int(seed) < 2**43:
        raise ValueError(f"train_seed: expected an integer in [0, 2**43), got {seed!r}")
    maps = dynabarn_train_worlds(int(n), int(seed))
    # The protocol's success radius (1 m) unless given; the episode's time limit is max_steps.
    kw.setdefault("goal_tolerance", dynabarn.SUCCESS_RADIUS)
    from ..sim import barn

    return dict(kw, map_or_maps=maps, robot=barn.DEFAULT_ROBOT, guidance=barn.DEFAULT_GUIDANCE,
                sensor=kw.get("sensor", "laser"))


def make_dynabarn_env(**kwargs: Any) -> NavigationEnv:
    """iaofc/DynaBARN-v0: the challenge's conditions (as BARN-v0's) on generated
    DynaBARN-like train worlds (``train_worlds=60``, ``train_seed=0``), success within 1 m; each
    episode's obstacle phase is drawn from its seed."""
    return NavigationEnv(**_dynabarn_kwargs(kwargs))


def make_dynabarn_vector_env(num_envs: int = 1, **kwargs: Any) -> NavigationVectorEnv:
    return NavigationVectorEnv(num_envs, **_dynabarn_kwargs(kwargs))
