"""TuneConfig: every setting of a tuning run in one frozen object.

``tune``, ``make_task`` and ``evaluate_controller`` take their settings as keywords and turn them
into a :class:`TuneConfig` (:meth:`TuneConfig.from_keywords`); the run, the executor task, the
native problem's options and the checkpoint's configuration are all derived from it. Adding a
setting is one field here.
"""
from __future__ import annotations

import dataclasses
import hashlib
import warnings
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar, Sequence

import numpy as np

from .._checks import text
from ..sim.episode import DEFAULT_MAX_STEPS  # the simulator's timeout, from C++

__all__ = ["TuneConfig", "DEFAULT_MAX_STEPS"]

# Old spellings kept for one release: old name -> new name.
DEPRECATED_NAMES = {"n_threads": "threads", "noise": "noise_sigma", "radius": "search_radius"}


def _seeds(episode_seeds: int | Sequence[int]) -> tuple[int, ...]:
    if isinstance(episode_seeds, (int, np.integer)):
        if episode_seeds < 1:
            raise ValueError(f"episode_seeds must be >= 1, got {episode_seeds}")
        return tuple(range(int(episode_seeds)))
    s = [int(v) for v in episode_seeds]
    if not s:
        raise ValueError("episode_seeds: give at least one seed")
    if any(v < 0 for v in s):
        raise ValueError(f"episode_seeds must be non-negative, got {s}")
    return tuple(s)


def _algo_options(options: dict[str, Any]) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    for k, v in options.items():
        if isinstance(v, bool):
            out[k] = float(v)
        elif isinstance(v, (int, float, np.integer, np.floating)):
            out[k] = float(v)
        elif isinstance(v, str):
            out[k] = text(v, f"option {k!r}")
        else:
            raise TypeError(f"option {k!r} must be a number or a string, got {type(v).__name__}")
    return out


@dataclass(frozen=True)
class TuneConfig:
    """The settings of one tuning run (``iaofc.tune``'s keywords, normalised).

    The optimizer: ``method``, ``pop_size``, ``max_iter``, ``seed``, ``max_evals``, ``options``
    (the algorithm's own options). The parameter space: ``params``, ``freeze``, ``split_lag``,
    ``search_radius``, ``seed_start``. The episodes: ``episode_seeds``, ``dropout``, ``max_steps``,
    ``type1``, ``episode`` (the simulator's keywords, ``iaofc.sim.episode.OPTION_NAMES``,
    ``noise_sigma`` among them). ``threads`` (None or 0: OpenMP's default) does not change
    results. ``checkpoint_every``: iterations between checkpoint writes.

    ``legacy_noise`` holds the value of the deprecated ``noise=`` keyword (0 when not given): it
    is the paper robot's sensor noise under its old name, kept apart from ``episode`` so that
    checkpoints written with it stay valid.
    """

    method: str = "IAO"
    pop_size: int = 50
    max_iter: int = 100
    seed: int = 0
    params: str = "all"
    freeze: tuple[str, ...] = ()
    split_lag: bool = False
    search_radius: float = 0.1
    seed_start: bool = True
    episode_seeds: tuple[int, ...] = (0,)
    dropout: float = 0.0
    max_steps: int = DEFAULT_MAX_STEPS
    type1: bool = False
    threads: int | None = None
    max_evals: int | None = None
    checkpoint_every: int = 5
    legacy_noise: float = 0.0
    episode: dict[str, Any] = field(default_factory=dict)
    options: dict[str, float | str] = field(default_factory=dict)

    # The settings evaluate_controller takes (the episodes'; the rest are the optimizer's).
    EPISODE_FIELDS: ClassVar[tuple[str, ...]] = ("episode_seeds", "dropout", "max_steps", "type1", "threads")

    @classmethod
    def from_keywords(cls, *, warn_stacklevel: int = 3, search: bool = True, **keywords: Any) -> "TuneConfig":
        """Split keywords into this config's fields, the simulator's episode keywords
        (``iaofc.sim.episode.OPTION_NAMES``) and the optimizer's options (the rest), normalising
        each. ``n_threads`` and ``noise`` are the deprecated spellings of ``threads`` and
        ``noise_sigma``, and ``radius`` (for a search) of ``search_radius`` (DeprecationWarning):
        ``radius`` is the robot's radius everywhere else, as it is here when ``search`` is False
        (``evaluate_controller``, which searches nothing)."""
        from ..sim.episode import OPTION_NAMES

        kw = dict(keywords)
        if search and "radius" in kw:
            warnings.warn("the keyword radius is deprecated for the search radius; use search_radius (radius is "
                          "the robot's radius, as in iaofc.sim.run_episode)", DeprecationWarning,
                          stacklevel=warn_stacklevel)
            if "search_radius" in kw:
                raise TypeError("give search_radius or radius (deprecated), not both")
            kw["search_radius"] = kw.pop("radius")
        if "n_threads" in kw:
            warnings.warn("the keyword n_threads is deprecated; use threads", DeprecationWarning,
                          stacklevel=warn_stacklevel)
            if "threads" in kw:
                raise TypeError("give threads or n_threads (deprecated), not both")
            kw["threads"] = kw.pop("n_threads")
        if "noise" in kw:
            warnings.warn("the keyword noise is deprecated; use noise_sigma", DeprecationWarning,
                          stacklevel=warn_stacklevel)
            kw["legacy_noise"] = kw.pop("noise")
        names = {f.name for f in dataclasses.fields(cls)} - {"episode", "options"}
        mine = {k: kw.pop(k) for k in list(kw) if k in names}
        episode = {k: kw.pop(k) for k in list(kw) if k in OPTION_NAMES}
        params = mine.get("params", "all")
        if isinstance(params, (list, tuple)):
            mine["params"] = ",".join(params)
        freeze = mine.get("freeze")
        mine["freeze"] = (freeze,) if isinstance(freeze, str) else tuple(freeze or ())
        if "episode_seeds" in mine:
            mine["episode_seeds"] = _seeds(mine["episode_seeds"])
        conv: dict[str, Callable[[Any], Any]] = {
                "method": lambda v: text(v, "method"), "pop_size": int, "max_iter": int, "seed": int,
                "params": str, "split_lag": bool, "search_radius": float, "seed_start": bool,
                "dropout": float, "max_steps": int, "type1": bool, "checkpoint_every": int,
                "legacy_noise": float}
        for k, f in conv.items():
            if k in mine:
                mine[k] = f(mine[k])
        return cls(**mine, episode=episode, options=_algo_options(kw))

    def validate(self) -> "TuneConfig":
        """ValueError naming the first setting out of range (what ``tune`` checks up front)."""
        from .._core.fuzzy import MAX_BATCH_THREADS

        if self.pop_size < 2:
            raise ValueError(f"pop_size must be >= 2, got {self.pop_size}")
        if self.max_iter < 1:
            raise ValueError(f"max_iter must be >= 1, got {self.max_iter}")
        if self.checkpoint_every < 1:
            raise ValueError(f"checkpoint_every must be >= 1, got {self.checkpoint_every}")
        if self.max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {self.max_steps}")
        if self.threads is not None and not 0 <= int(self.threads) <= MAX_BATCH_THREADS:
            raise ValueError(f"threads must be in [0, {MAX_BATCH_THREADS}] (0: OpenMP's default), "
                             f"got {self.threads}")
        return self

    @property
    def radius(self) -> float:
        """Deprecated: :attr:`search_radius`."""
        warnings.warn("TuneConfig.radius is deprecated; use search_radius", DeprecationWarning, stacklevel=2)
        return self.search_radius

    def replace(self, **changes: Any) -> "TuneConfig":
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ what is derived from it

    def navigation_options(self, clearance: bool) -> Any:
        """The native ``NavigationOptions`` of these episodes: exactly the episodes
        ``iaofc.sim.run_episode(**keywords)`` runs (the paper's robot without keywords)."""
        from .._core import tuning as _ct
        from ..sim.episode import episode_options

        kw = dict(self.episode)
        kw.setdefault("max_steps", int(self.max_steps))
        if self.legacy_noise:
            kw.setdefault("noise_sigma", float(self.legacy_noise))
        if self.dropout:
            kw.setdefault("dropout", float(self.dropout))
        kw["clearance"] = bool(clearance)
        o = _ct.NavigationOptions()
        o.episode = episode_options(0, **kw)
        o.seeds = list(self.episode_seeds)
        o.type1 = bool(self.type1)
        o.threads = int(self.threads or 0)
        return o

    def checkpoint_config(self, *, run_key: int, names: Sequence[str], bounds: np.ndarray,
                          controller_fis: str, map_fingerprints: Sequence[str]) -> dict[str, Any]:
        """The configuration a checkpoint is written with and checked against on resume (the
        same dict, key for key, as before this class existed: old checkpoints stay valid)."""
        cfg: dict[str, Any] = {
            "method": self.method, "pop_size": self.pop_size, "max_iter": self.max_iter,
            "seed": self.seed, "run": int(run_key), "options": dict(self.options), "names": list(names),
            "radius": self.search_radius, "bounds": hashlib.sha256(bounds.tobytes()).hexdigest(),
            "controller": hashlib.sha256(controller_fis.encode()).hexdigest(),
            "maps": list(map_fingerprints), "seeds": list(self.episode_seeds),
            "noise": self.legacy_noise, "dropout": self.dropout, "max_steps": self.max_steps,
            "type1": self.type1, "max_evals": self.max_evals, "seed_start": self.seed_start}
        if self.episode:  # (absent for the paper's robot: old checkpoints stay valid)
            cfg["episode"] = {k: self.episode[k] for k in sorted(self.episode)}
        return cfg
