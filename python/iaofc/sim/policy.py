"""A policy as a controller: :class:`PolicyController` wraps a Python/numpy callable
``fn(obs_batch) -> actions`` so that a learned policy is scored by the same code as the fuzzy
controllers (:func:`iaofc.sim.run_batch`, ``barn.evaluate``, tuning-style comparisons). It is a
:class:`iaofc.sim.Controller`, driven through the native controller interface like any other.
docs/gym.md."""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from .._core import sim as _sim
from .controllers import Controller

__all__ = ["PolicyController"]


class PolicyController(Controller):
    """A controller driven by ``fn(obs) -> actions``: obs is an (n, 6) float32 array of
    observations (the columns :data:`iaofc.sim.vector_env.OBS_NAMES`: DLF, DF, DRF, AngleGoal, DistanceGoal, Turn, as in
    :class:`iaofc.gym.NavigationEnv`), actions an (n, 2) array of normalised (v, omega) in
    [-1, 1] (v = (a0 + 1) / 2 * v_max, omega = a1 * omega_max, as the Gymnasium environments
    scale them). Each episode step calls fn with that episode's row (n = 1), so an episode gives
    what :class:`iaofc.gym.NavigationEnv` gives for the same policy and seed.

    Episodes (and the threads of run_batch) share ``fn``: its clones copy nothing else. Calls
    into fn hold the GIL, one at a time; fn must not keep per-episode state of its own."""

    def __init__(self, fn: Callable[[np.ndarray], Any], *, name: str | None = None):
        if not callable(fn):
            raise TypeError(f"PolicyController: fn must be callable, got {type(fn).__name__}")
        if name is not None and not isinstance(name, str):
            raise TypeError(f"PolicyController: name must be a str, got {name!r}")
        super().__init__(name=name or getattr(fn, "__name__", type(fn).__name__))
        self.fn = fn
        self._robot: Any = None

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        a = np.asarray(self.fn(obs), dtype=np.float32)
        if a.shape != (obs.shape[0], 2):
            raise ValueError(f"PolicyController {self.name!r}: fn returned shape {a.shape}, "
                             f"expected ({obs.shape[0]}, 2) for {obs.shape[0]} observations")
        return a

    def reset(self, context: Any) -> None:
        self._robot = context.robot

    def command(self, obs: Any) -> Any:
        return _sim.action_command(self(obs.row())[0].tolist(), self._robot)

    def clone(self) -> "PolicyController":
        return PolicyController(self.fn, name=self.name)

    def __repr__(self) -> str:
        return f"PolicyController({self.name!r})"
