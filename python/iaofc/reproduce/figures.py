"""The paper's path-planning figures (15-19) and the tuning convergence curves.

Maps, paths and traces are drawn by the simulator's plots (:mod:`iaofc.sim.plotting`), MFs by
the fuzzy engine's (:mod:`iaofc.fuzzy.plotting`); this module arranges them per environment.
Every function returns its matplotlib ``Figure``.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

TRACE_VARS = ("DistanceFront", "DistanceFrontLeft", "DistanceFrontRight", "AngleGoal", "Turn",
              "DistanceGoal", "Steer")


def _figure(figsize=(6, 6)):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def plot_paths(world_map: Any, episodes: Mapping[str, Any], title: str | None = None) -> Any:
    """One map with one or several episodes' paths (the paper's Figures 16(a, b), 17(a, b), 18,
    19), drawn by :func:`iaofc.sim.plotting.plot_map`."""
    from ..sim import load_map
    from ..sim.plotting import plot_map

    return plot_map(load_map(world_map), list(episodes.values()), labels=list(episodes),
                    title=title)


def plot_traces(episode: Any, title: str | None = None) -> Any:
    """The controller's inputs and output per step (the paper's Figures 16(c, d), 17(c))."""
    from ..sim.plotting import plot_trace

    return plot_trace(episode, TRACE_VARS, title=title)


def plot_convergence_runs(histories: Mapping[str, Sequence[Sequence[float]]],
                          title: str | None = None) -> Any:
    """Best cost after each iteration, mean over repeats, one line per algorithm."""
    fig = _figure((6.5, 4))
    ax = fig.add_subplot()
    styles = ("-", "--", "-.", ":", (0, (5, 1.5, 1, 1.5, 1, 1.5)), (0, (1, 2)))
    for k, (name, hs) in enumerate(histories.items()):
        L = min(len(h) for h in hs)
        H = np.array([np.asarray(h[:L], dtype=float) for h in hs])
        # Later curves thinner and dashed: two algorithms stuck at the start cost share one line.
        ax.plot(np.arange(1, L + 1), H.mean(axis=0), label=name, lw=max(1.0, 2.6 - 0.3 * k),
                linestyle=styles[k % len(styles)])
    ax.set_xlabel("iteration")
    ax.set_ylabel("best cost (mean over repeats)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig


def _caption_note(note: str) -> str:
    """A figure title's failure note (one failure per line) as one caption sentence."""
    if not note.strip():
        return ""
    head, _, rest = note.strip().partition("\n")
    return f" ({head} {'; '.join(rest.splitlines())})"


def add_environment_figures(rep: Any, env: str, spec: Mapping[str, Any], best: Mapping[str, Any],
                            results: Mapping[str, Sequence[Any]], out: Path) -> None:
    """Figures 15-19 and the convergence curves for one environment, added to ``rep``."""
    from ..fuzzy import paper_controller
    from ..fuzzy.plotting import plot_membership
    from ..sim import run_episode

    rep.heading("Figures")
    if "IAO" in best:
        iao = best["IAO"].controller
        rep.figure(plot_membership(iao, title=f"IAO-tuned membership functions ({env})"),
                   f"fig15_membership_{env}", "Figure 15: IAO-tuned membership functions "
                   "(upper solid, lower dashed, footprint of uncertainty shaded)")
        fig_no = 16 if env == "static" else 17
        for k, name in enumerate(spec["tune_maps"]):
            tr = run_episode(name, iao, trace=True)
            sub = "ab"[k] if k < 2 else str(k)
            rep.figure(plot_paths(name, {"IAOFC": tr}, title=f"IAOFC on {name}"),
                       f"fig{fig_no}{sub}_path_{name}", f"Figure {fig_no}({sub}): IAOFC's path on {name}")
            tsub = ("cd"[k] if k < 2 else str(k)) if fig_no == 16 else "c"
            rep.figure(plot_traces(tr, title=f"IAOFC on {name}: controller variables per step"),
                       f"fig{fig_no}{tsub}_traces_{name}",
                       f"Figure {fig_no}({tsub}): the controller's inputs and output per step on {name}")
    from .navigation import failure_note

    table_map = spec["table_map"]
    traces = {f"{a}FC": run_episode(table_map, r.controller, trace=True) for a, r in best.items()}
    traces["Table 1 (untuned)"] = run_episode(table_map, paper_controller(1), trace=True)
    note = failure_note(traces)
    rep.figure(plot_paths(table_map, traces, title=f"All tuned controllers on {table_map}"),
               f"fig{spec['figure_all']}_all_{env}",
               f"Figure {spec['figure_all']}: every algorithm's tuned controller on {table_map}, "
               "and the paper's untuned Table 1 controller" + _caption_note(note))
    rep.figure(plot_convergence_runs({a: [r.history for r in rs] for a, rs in results.items()},
                                     title=f"Tuning convergence ({env})"),
               f"convergence_{env}", "Tuning convergence: best cost per iteration, mean over repeats")
