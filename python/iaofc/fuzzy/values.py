"""The fuzzy engine's vocabulary (MF shapes, type-reduction and defuzzification methods) and the
plain values a :class:`iaofc.fuzzy.FuzzySystem` hands out (:class:`MembershipFunction`,
:class:`Variable`, :class:`Rule`, :class:`Trace`), with the argument checks the system's modules
share."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Union

import numpy as np

from .._checks import lone_surrogate, to_float
from .._core import fuzzy as _native

__all__ = ["SHAPE_INFO", "SHAPES", "TYPE_REDUCTIONS", "DEFUZZ_METHODS", "VarRef", "MembershipFunction", "Variable",
           "Rule", "Trace"]

#: Every MF shape (MATLAB's name) as the native engine describes it: parameter names and roles,
#: ordered feet, whether it is a Sugeno consequent, MATLAB's default lag (``_core.fuzzy.ShapeInfo``).
SHAPE_INFO: dict[str, _native.ShapeInfo] = {s.name: s for s in _native.shapes()}
#: Every MF shape name (MATLAB's), with its parameter count (``linear``: num_inputs + 1).
SHAPES: dict[str, int | None] = {name: s.num_params for name, s in SHAPE_INFO.items()}
#: Type-reduction methods: MATLAB's four, plus ``exact`` and the closed-form ``nietan``.
TYPE_REDUCTIONS = ("karnikmendel", "ekm", "iasc", "eiasc", "exact", "nietan")
#: MATLAB's defuzzification methods: Mamdani (type-2: centroid only), then Sugeno (type-2: wtaver).
DEFUZZ_METHODS = ("centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum")

VarRef = Union[str, int]


def _utf8(s: str) -> bool:
    try:
        s.encode("utf-8")
        return True
    except UnicodeEncodeError:
        return False


@dataclass(frozen=True)
class MembershipFunction:
    """One MF: shape, upper parameters (MATLAB order), lower scale and lag."""

    name: str
    shape: str
    params: tuple[float, ...]
    scale: float = 1.0
    lag: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Variable:
    """An input or output: name, range and its MFs (in index order, 1-based in rules)."""

    name: str
    range: tuple[float, float]
    mfs: tuple[MembershipFunction, ...]

    def index(self, term: str) -> int:
        for i, mf in enumerate(self.mfs):
            if mf.name == term:
                return i
        raise ValueError(f"variable '{self.name}' has no MF '{term}' "
                         f"(has {', '.join(m.name for m in self.mfs) or 'none'})")


@dataclass(frozen=True)
class Rule:
    """MATLAB's rule row: 1-based MF index per input/output, 0 = don't care, < 0 = NOT."""

    antecedents: tuple[int, ...]
    consequents: tuple[int, ...]
    weight: float = 1.0
    connective: str = "and"


@dataclass
class Trace:
    """Everything one evaluation computed (see :meth:`FuzzySystem.trace`)."""

    x: np.ndarray
    firing_lower: np.ndarray       #: per rule, after the rule weight
    firing_upper: np.ndarray
    grid: list[np.ndarray]         #: per output: the sample points (Mamdani)
    aggregate_lower: list[np.ndarray]  #: per output: aggregated lower curve on the grid
    aggregate_upper: list[np.ndarray]
    y_lower: np.ndarray            #: per output: y_l
    y_upper: np.ndarray            #: per output: y_r
    no_rule_fired: np.ndarray      #: per output: True if the output fell back to mid-range
    y: np.ndarray = field(init=False)  #: per output: (y_l + y_r) / 2

    def __post_init__(self) -> None:
        self.y = 0.5 * (self.y_lower + self.y_upper)


def _text(value: Any, what: str) -> str:
    """A str that converts to UTF-8 (no lone surrogates), else TypeError/ValueError naming it."""
    if not isinstance(value, str):
        raise TypeError(f"{what} must be a string, got {type(value).__name__} {value!r:.80}")
    k = lone_surrogate(value)
    if k is not None:
        raise ValueError(f"{what} {value!r:.80} is not valid Unicode text (a lone surrogate "
                         f"{value[k]!r} at position {k})")
    return value


def _real(value: Any, what: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a real number, got {type(value).__name__} {value!r:.80}")
    v = to_float(value)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v


def _lag_pair(lag: Any, what: str) -> tuple[float, float]:
    if np.ndim(lag) == 0:
        v = _real(lag, what)
        return v, v
    seq = list(np.asarray(lag, dtype=object).ravel())
    if len(seq) != 2:
        raise ValueError(f"{what} must be one number or [left, right], got {lag!r}")
    return _real(seq[0], what), _real(seq[1], what)
