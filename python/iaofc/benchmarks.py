"""The 23 classical benchmark functions F1-F23 as native problems.

>>> f = get("F5", dim=10)
>>> f(np.ones(10))                       # one point -> float
0.0
>>> f(np.zeros((4, 10))).shape           # a batch (N, D) -> (N,)
(4,)

F1-F13 take any dimension (default 30), F14-F23 have fixed dimensions. ``shift=seed``
moves the optimum of F1-F13 to a seeded random point inside the box (name gets an
"s" suffix). F7's noise is a deterministic function of the point and ``noise_seed``.
``cost=k`` repeats the computation k times (an artificial cost, for speed tests).
"""
from __future__ import annotations

import numbers
from typing import NamedTuple

import numpy as np

from iaofc._core import optim as _core

__all__ = ["Benchmark", "Optimum", "get", "names"]


class Optimum(NamedTuple):
    value: float
    x_opt: np.ndarray | None


class Benchmark(_core.BenchmarkFunction):
    """A native benchmark problem (an :class:`iaofc.optim.Problem`)."""

    @property
    def bounds(self) -> np.ndarray:
        """(D, 2) array of (low, high)."""
        return np.column_stack([self.lower, self.upper])

    @property
    def optimum(self) -> Optimum:
        x = np.asarray(self.x_opt)
        return Optimum(float(self.optimum_value), x if x.size else None)

    def __call__(self, x) -> float | np.ndarray:
        a = np.asarray(x, dtype=float)
        if a.ndim == 1:
            if a.shape[0] != self.dim:
                raise ValueError(f"{self.name}: expected a point of dimension {self.dim}, got {a.shape[0]}")
            return float(self.evaluate(np.ascontiguousarray(a.reshape(1, -1)))[0])
        if a.ndim == 2:
            if a.shape[1] != self.dim:
                raise ValueError(f"{self.name}: expected points of dimension {self.dim}, got shape {a.shape}")
            return np.asarray(self.evaluate(np.ascontiguousarray(a)))
        raise ValueError(f"{self.name}: expected shape (D,) or (N, D), got {a.shape}")

    def __repr__(self) -> str:
        return f"<Benchmark {self.name} dim={self.dim}>"


def names() -> list[str]:
    """["F1", ..., "F23"]."""
    return list(_core.BenchmarkFunction.names())


def get(name: str, dim: int | None = None, shift: int | None = None, noise_seed: int = 0,
        cost: int = 1) -> Benchmark:
    """The benchmark function `name` ("F1".."F23", case-insensitive)."""
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, got {type(name).__name__}")
    key = name.strip().upper()
    if key not in names():
        raise ValueError(f"unknown benchmark function {name!r}; available: F1..F23")
    for label, v in (("dim", dim), ("shift", shift)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, numbers.Integral)):
            raise TypeError(f"{label} must be an int or None, got {type(v).__name__}")
    if dim is not None and dim < 1:
        raise ValueError(f"dim must be >= 1, got {dim}")
    if shift is not None and shift < 0:
        raise ValueError(f"shift must be a non-negative seed, got {shift}")
    return Benchmark(key, 0 if dim is None else int(dim), None if shift is None else int(shift),
                     int(noise_seed), int(cost))
