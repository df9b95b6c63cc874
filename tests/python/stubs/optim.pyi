"""Optimizers and benchmark functions"""

from collections.abc import Mapping
from typing import Annotated

import numpy
from numpy.typing import NDArray


class Problem:
    """A native problem: box bounds and a thread-safe batch objective."""

    @property
    def dim(self) -> int: ...

    @property
    def lower(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def upper(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def name(self) -> str: ...

    @property
    def parallelises_batch(self) -> bool: ...

    def evaluate(self, X: Annotated[NDArray[numpy.float64], dict(shape=(None, None), writable=False)]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """Objective values of the rows of X (N x D, float64, C order)."""

class BenchmarkFunction(Problem):
    def __init__(self, name: str, dim: int = 0, shift: int | None = None, noise_seed: int = 0, cost: int = 1) -> None: ...

    @property
    def optimum_value(self) -> float: ...

    @property
    def x_opt(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def shift_vector(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def shifted(self) -> bool: ...

    @staticmethod
    def names() -> list[str]: ...

    @staticmethod
    def default_dim(name: str) -> int: ...

class Algorithm:
    """An optimizer driven by ask()/tell()."""

    def ask(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    def tell(self, f: Annotated[NDArray[numpy.float64], dict(shape=(None,), writable=False)]) -> None: ...

    def run(self, problem: Problem, iterations: int) -> int:
        """
        Advance by up to `iterations` iterations on a native problem (GIL released); returns how many ran.
        """

    @property
    def done(self) -> bool: ...

    @property
    def name(self) -> str: ...

    @property
    def dim(self) -> int: ...

    @property
    def pop_size(self) -> int: ...

    @property
    def max_iter(self) -> int: ...

    @property
    def nit(self) -> int: ...

    @property
    def nfev(self) -> int: ...

    @property
    def budget_exhausted(self) -> bool: ...

    @property
    def best_x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @property
    def best_f(self) -> float: ...

    @property
    def history(self) -> list[float]: ...

    @property
    def population_x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @property
    def population_f(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

def make_algorithm(method: str, lower: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], upper: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], pop_size: int, max_iter: int, max_evals: int, seed: int, run: int, options: Mapping[str, float | str], x0: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')] | None = None) -> Algorithm: ...

def run_many(problem: Problem, method: str, options: Mapping[str, float | str], pop_size: int, max_iter: int, max_evals: int, seed: int, runs: int, first_run: int = 0, x0: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')] | None = None) -> tuple:
    """
    Independent runs in parallel (OpenMP over runs); returns (x, fun, nfev, nit, history, wall_time) arrays.
    """

def methods() -> list: ...

def set_num_threads(n: int) -> None: ...

def num_threads() -> int: ...

def levy_sigma(beta: float = 1.5) -> float: ...
