"""iaofc.fuzzy: interval type-2 (and type-1) fuzzy inference on a native engine.

MATLAB's semantics (mamfistype2 / mamfis / sugfistype2): every MF shape, lower MFs by scale and
lag, Mamdani and Sugeno inference, KM / EKM / IASC / EIASC / exact / Nie-Tan type reduction,
.fis files and a JSON form. Plots live in :mod:`iaofc.fuzzy.plotting`.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

from .system import (
    SHAPE_INFO,
    SHAPES,
    TYPE_REDUCTIONS,
    DEFUZZ_METHODS,
    FuzzySystem,
    MembershipFunction,
    Rule,
    Trace,
    Variable,
    paper_controller,
    parse_fis,
    read_fis,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def from_json(text: str) -> FuzzySystem:
    """Build a system from :meth:`FuzzySystem.to_json` text."""
    return FuzzySystem.from_json(text)


def plot_membership(sys: FuzzySystem, variables: Sequence[str] | None = None, **kwargs: Any) -> "Figure":
    """One panel per variable with the footprint of uncertainty shaded; see
    :func:`iaofc.fuzzy.plotting.plot_membership` (imported lazily: matplotlib is not loaded
    by ``import iaofc.fuzzy``)."""
    from .plotting import plot_membership as f

    return f(sys, variables, **kwargs)


def plot_output(sys: FuzzySystem, x: Any, **kwargs: Any) -> "Figure":
    """The aggregated output set for one input with [y_l, y_r] marked; see
    :func:`iaofc.fuzzy.plotting.plot_output`."""
    from .plotting import plot_output as f

    return f(sys, x, **kwargs)


__all__ = [
    "FuzzySystem", "MembershipFunction", "Variable", "Rule", "Trace", "SHAPES", "SHAPE_INFO", "TYPE_REDUCTIONS",
    "DEFUZZ_METHODS", "read_fis", "parse_fis", "from_json", "paper_controller", "plot_membership", "plot_output",
]
