"""Plots of fuzzy systems. Each function returns its matplotlib Figure (built without pyplot,
so it works under any backend, including Agg on a headless machine)."""
from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from .._optional import require_matplotlib

require_matplotlib("iaofc.fuzzy.plotting")  # a clear ImportError naming the extra

from matplotlib.figure import Figure  # noqa: E402

from .system import SHAPE_INFO, FuzzySystem  # noqa: E402

__all__ = ["plot_membership", "plot_output"]


def plot_membership(sys: FuzzySystem, variables: Sequence[str] | None = None, *,
                    points: int = 401, ncols: int | None = None, title: str | None = None,
                    panel_size: tuple[float, float] = (5.2, 2.8)) -> Figure:
    """One panel per variable (inputs, then outputs, or the named ``variables``): each MF's
    upper curve (solid), lower curve (dashed) and the footprint of uncertainty between them
    shaded, as in the paper's Figures 3, 6 and 15."""
    names = list(variables) if variables is not None else sys.input_names + sys.output_names
    if not names:
        raise ValueError("the system has no variables to plot")
    if points < 2:
        raise ValueError(f"points must be >= 2, got {points}")
    vars_ = [sys.variable(n) for n in names]
    ncols = ncols or min(3, len(vars_))
    nrows = math.ceil(len(vars_) / ncols)
    fig = Figure(figsize=(panel_size[0] * ncols, panel_size[1] * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False)
    letters = "abcdefghijklmnopqrstuvwxyz"
    for k, (ax, var) in enumerate(zip(axes.flat, vars_)):
        x = np.linspace(var.range[0], var.range[1], points)
        for j, mf in enumerate(var.mfs):
            if SHAPE_INFO[mf.shape].sugeno:  # a consequent point, not a set over the range
                continue
            up, lo = sys.membership(var.name, j, x)
            color = f"C{j % 10}"
            ax.fill_between(x, lo, up, color=color, alpha=0.25, linewidth=0)
            ax.plot(x, up, color=color, linewidth=1.4, label=mf.name)
            if sys.is_type2:
                ax.plot(x, lo, color=color, linewidth=1.0, linestyle="--")
        ax.set_xlim(*var.range)
        ax.set_ylim(0, 1.05)
        ax.set_title(f"({letters[k % 26]}) {var.name}", fontsize=10)
        role = "output" if var.name in sys.output_names else "input"
        ax.set_xlabel(f"{var.name} ({role}, range {var.range[0]:g} to {var.range[1]:g})", fontsize=8)
        ax.set_ylabel("membership", fontsize=8)
        ax.tick_params(labelsize=8)
        # Beside the panel, not over the curves (they fill the whole range).
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    for ax in list(axes.flat)[len(vars_):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    if sys.is_type2:
        fig.supxlabel("solid: upper membership function; dashed: lower; shaded: the footprint of "
                      "uncertainty between them", fontsize=8)
    return fig


def plot_output(sys: FuzzySystem, x: Any, *, output: int = 0, method: str | None = None,
                ax: Any = None) -> Figure:
    """The aggregated output set for one input vector: lower and upper aggregate curves with the
    footprint shaded, [y_l, y_r] marked and the crisp output y = (y_l + y_r) / 2."""
    if sys.type != "mamdani":
        raise ValueError("plot_output needs a Mamdani system (Sugeno outputs have no output set)")
    tr = sys.trace(x, method=method)
    if not 0 <= output < sys.num_outputs:
        raise ValueError(f"output index {output} out of range")
    if ax is None:
        fig = Figure(figsize=(6.4, 3.4), layout="constrained")
        ax = fig.subplots()
    else:
        fig = ax.figure
    g, lo, up = tr.grid[output], tr.aggregate_lower[output], tr.aggregate_upper[output]
    ax.fill_between(g, lo, up, color="C0", alpha=0.3, linewidth=0, label="footprint")
    ax.plot(g, up, color="C0", linewidth=1.4, label="upper aggregate")
    ax.plot(g, lo, color="C0", linewidth=1.0, linestyle="--", label="lower aggregate")
    yl, yr, y = tr.y_lower[output], tr.y_upper[output], tr.y[output]
    top = max(float(up.max()) if up.size else 0.0, 0.05) * 1.1
    ax.axvspan(yl, yr, color="C1", alpha=0.2, label=f"[y_l, y_r] = [{yl:.3f}, {yr:.3f}]")
    ax.axvline(y, color="C3", linewidth=1.5, label=f"y = {y:.3f}")
    ax.set_xlim(g[0], g[-1])
    ax.set_ylim(0, top)
    name = sys.output_names[output]
    note = " (no rule fired)" if tr.no_rule_fired[output] else ""
    ax.set_title(f"{sys.name}: aggregated {name}{note}", fontsize=10)
    ax.set_xlabel(name)
    ax.set_ylabel("membership")
    ax.legend(fontsize=7, loc="best", frameon=False)
    return fig
