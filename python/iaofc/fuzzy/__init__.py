"""iaofc.fuzzy: interval type-2 (and type-1) fuzzy inference on a native engine.

MATLAB's semantics (mamfistype2 / mamfis / sugfistype2): every MF shape, lower MFs by scale and
lag, Mamdani and Sugeno inference, KM / EKM / IASC / EIASC / exact / Nie-Tan type reduction,
.fis files and a JSON form. Plots live in :mod:`iaofc.fuzzy.plotting`.
"""
from .system import (
    SHAPES,
    TYPE_REDUCTIONS,
    FuzzySystem,
    MembershipFunction,
    Rule,
    Trace,
    Variable,
    paper_controller,
    parse_fis,
    read_fis,
)


def from_json(text: str) -> FuzzySystem:
    """Build a system from :meth:`FuzzySystem.to_json` text."""
    return FuzzySystem.from_json(text)


def plot_membership(*args, **kwargs):  # noqa: ANN002, ANN003 - re-export without importing matplotlib eagerly
    """See :func:`iaofc.fuzzy.plotting.plot_membership`."""
    from .plotting import plot_membership as f
    return f(*args, **kwargs)


def plot_output(*args, **kwargs):  # noqa: ANN002, ANN003
    """See :func:`iaofc.fuzzy.plotting.plot_output`."""
    from .plotting import plot_output as f
    return f(*args, **kwargs)


__all__ = [
    "FuzzySystem", "MembershipFunction", "Variable", "Rule", "Trace", "SHAPES", "TYPE_REDUCTIONS",
    "read_fis", "parse_fis", "from_json", "paper_controller", "plot_membership", "plot_output",
]
