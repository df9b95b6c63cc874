"""Controller tuning"""

from collections.abc import Mapping, Sequence
from typing import Annotated, overload

import numpy
from numpy.typing import NDArray

import iaofc._core.fuzzy
import iaofc._core.sim


class ParameterSpace:
    def __init__(self, system: iaofc._core.fuzzy.FuzzySystem, tune: str = 'all', freeze: Sequence[str] = [], split_lag: bool = False, radius: float = 0.0) -> None: ...

    @property
    def dim(self) -> int: ...

    @property
    def names(self) -> list[str]: ...

    @property
    def lower(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def upper(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def hard_lower(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def hard_upper(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def base(self) -> iaofc._core.fuzzy.FuzzySystem: ...

    def encode(self, system: iaofc._core.fuzzy.FuzzySystem) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    def decode(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), writable=False)]) -> iaofc._core.fuzzy.FuzzySystem: ...

    def repair(self, x: Annotated[NDArray[numpy.float64], dict(shape=(None,), writable=False)]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

class NavigationOptions:
    """Everything a NavigationProblem runs besides its space and maps."""

    def __init__(self) -> None: ...

    @property
    def episode(self) -> iaofc._core.sim.EpisodeOptions:
        """
        The episodes' options (robot, noise, tolerance, timeout; the seed is replaced per episode).
        """

    @episode.setter
    def episode(self, arg: iaofc._core.sim.EpisodeOptions, /) -> None: ...

    @property
    def seeds(self) -> list[int]:
        """Episode (sensor-noise) seeds run on every map."""

    @seeds.setter
    def seeds(self, arg: Sequence[int], /) -> None: ...

    @property
    def speed(self) -> iaofc._core.sim.SpeedLaw:
        """The fuzzy controller's speed law."""

    @speed.setter
    def speed(self, arg: iaofc._core.sim.SpeedLaw, /) -> None: ...

    @property
    def type1(self) -> bool:
        """Drive with the decoded system made type-1 (lag 0, scale 1)."""

    @type1.setter
    def type1(self, arg: bool, /) -> None: ...

    @property
    def threads(self) -> int:
        """OpenMP threads; <= 0: OpenMP's default."""

    @threads.setter
    def threads(self, arg: int, /) -> None: ...

class LaneUse:
    """
    Where a NavigationProblem's threads spent its batches (summed since it was made).
    """

    @property
    def batches(self) -> int: ...

    @property
    def batch_seconds(self) -> float:
        """Wall time of the batches."""

    @property
    def lane_seconds(self) -> list[float]:
        """Per thread, the wall time inside episodes."""

    @property
    def busy_fraction(self) -> float:
        """sum(lane_seconds) / (threads * batch_seconds)."""

class NavigationProblem:
    @overload
    def __init__(self, space: ParameterSpace, maps: Sequence[iaofc._core.sim.Map], options: NavigationOptions = ...) -> None:
        """
        The mean episode cost of a candidate over every (map, seed) episode of `options`.
        """

    @overload
    def __init__(self, space: ParameterSpace, maps: Sequence[iaofc._core.sim.Map], seeds: Sequence[int], max_steps: int, goal_tolerance: float, noise_sigma: float, noise_dropout: float, clearance: bool, type1: bool, threads: int) -> None:
        """
        Deprecated (DeprecationWarning): the positional form; use options=NavigationOptions().
        """

    @property
    def options(self) -> NavigationOptions:
        """A copy of the problem's options."""

    @property
    def dim(self) -> int: ...

    @property
    def threads(self) -> int: ...

    @property
    def episodes_per_candidate(self) -> int: ...

    def lane_use(self) -> LaneUse:
        """Where the threads spent the batches so far (a copy)."""

    def reset_lane_use(self) -> None: ...

    def evaluate(self, X: Annotated[NDArray[numpy.float64], dict(shape=(None, None), writable=False)]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """Mean episode cost of every row of X (N x dim)."""

    def episodes(self, X: Annotated[NDArray[numpy.float64], dict(shape=(None, None), writable=False)]) -> dict:
        """Every episode's metrics, arrays of shape (rows, maps, seeds)."""

class TuningRun:
    def __init__(self, problem: NavigationProblem, method: str, pop_size: int, max_iter: int, seed: int, run: int = 0, max_evals: int = -1, options: Mapping[str, float | str] = {}, x0: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')] | None = None) -> None: ...

    def step(self, iterations: int) -> int: ...

    @property
    def done(self) -> bool: ...

    @property
    def iterations(self) -> int: ...

    @property
    def max_iter(self) -> int: ...

    @property
    def nfev(self) -> int: ...

    @property
    def evaluated(self) -> int: ...

    @property
    def replaying(self) -> bool: ...

    @property
    def best_x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def best_f(self) -> float: ...

    @property
    def history(self) -> list[float]: ...

    @property
    def log_hashes(self) -> bool:
        """
        Whether the log keeps each batch's hash (a checkpoint needs them); set before the first step.
        """

    @log_hashes.setter
    def log_hashes(self, arg: bool, /) -> None: ...

    def get_log(self) -> tuple:
        """
        (batch sizes, batch hashes, values, iterations) of every batch evaluated so far.
        """

    def set_replay(self, sizes: Sequence[int], hashes: Sequence[int], values: Sequence[float]) -> None: ...
