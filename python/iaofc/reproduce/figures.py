"""The paper's path-planning figures (15-19) and convergence curves, drawn with matplotlib.

Every function returns its ``matplotlib.figure.Figure`` (no pyplot state), so callers save it
with ``iaofc._io.atomic_savefig`` or show it.
"""
from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

TRACE_VARS = ("DistanceFront", "DistanceFrontLeft", "DistanceFrontRight", "AngleGoal", "Turn",
              "DistanceGoal", "Steer")


def _figure(figsize=(6, 6)):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def _patch(o: Mapping[str, Any], offset=(0.0, 0.0), **style):
    from matplotlib.patches import Circle, Polygon

    dx, dy = offset
    if o["type"] == "circle":
        return Circle((o["center"][0] + dx, o["center"][1] + dy), o["radius"], **style)
    if o["type"] == "rect":
        (cx, cy), (w, h) = o["center"], o["size"]
        a = math.radians(float(o.get("angle", 0.0)))
        c, s_ = math.cos(a), math.sin(a)
        corners = [(cx + dx + c * u - s_ * v, cy + dy + s_ * u + c * v)
                   for u, v in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]
        return Polygon(corners, closed=True, **style)
    pts = np.asarray(o["points"], dtype=float) + np.array([dx, dy])
    return Polygon(pts, closed=True, **style)


def draw_map(ax: Any, world_map: Any, trace: Mapping[str, Any] | None = None) -> None:
    """Obstacles (grey), the moving ones at their start (red outline) and, given a trace, their
    track; start (green) and goal (red star)."""
    from ..tuning._inputs import load_map

    m = load_map(world_map)
    d = m.to_dict()
    w, h = d["size"]
    ax.set_xlim(0, w)
    ax.set_ylim(0, h)
    ax.set_aspect("equal")
    for o in d["obstacles"]:
        ax.add_patch(_patch(o, facecolor="0.55", edgecolor="0.3", lw=0.8))
    for j, dyn in enumerate(d.get("dynamic", [])):
        ax.add_patch(_patch(dyn["shape"], facecolor="none", edgecolor="red", lw=1.2, ls="--"))
        if trace is not None and np.size(trace.get("dynamic_x", [])):
            dx = np.asarray(trace["dynamic_x"])[:, j]
            dy = np.asarray(trace["dynamic_y"])[:, j]
            ax.plot(dx, dy, color="red", lw=0.8, alpha=0.6)
            ref = np.array([dx[0], dy[0]])
            ax.add_patch(_patch(dyn["shape"], offset=(dx[-1] - ref[0], dy[-1] - ref[1]),
                                facecolor="red", alpha=0.35, edgecolor="red"))
    sx, sy = d["start"][:2]
    gx, gy = d["goal"]
    ax.plot([sx], [sy], "o", color="green", ms=7, label="start")
    ax.plot([gx], [gy], "*", color="red", ms=12, label="goal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def plot_paths(world_map: Any, traces: Mapping[str, Mapping[str, Any]], title: str | None = None,
               ax: Any = None) -> Any:
    """One map with one or several paths (the paper's Figures 16(a, b), 17(a, b), 18, 19)."""
    fig = None
    if ax is None:
        fig = _figure((6, 6))
        ax = fig.add_subplot()
    first = next(iter(traces.values())) if traces else None
    draw_map(ax, world_map, first)
    for name, tr in traces.items():
        ax.plot(tr["x"], tr["y"], lw=1.6, label=name)
    ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(title)
    return fig if fig is not None else ax.figure


def plot_traces(trace: Mapping[str, Any], title: str | None = None,
                variables: Sequence[str] = TRACE_VARS) -> Any:
    """The controller's inputs and output at every step (the paper's Figures 16(c, d), 17(c))."""
    fig = _figure((8, 1.4 * len(variables) + 0.6))
    axes = fig.subplots(len(variables), 1, sharex=True)
    n = len(trace["Steer"])
    steps = np.arange(n)
    for ax, v in zip(np.atleast_1d(axes), variables):
        ax.plot(steps, np.asarray(trace[v])[:n], lw=1.0)
        ax.set_ylabel(v, rotation=0, ha="right", fontsize=8)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[-1].set_xlabel("step")
    if title:
        fig.suptitle(title)
    return fig


def plot_convergence_runs(histories: Mapping[str, Sequence[Sequence[float]]],
                          title: str | None = None) -> Any:
    """Best cost after each iteration, mean over repeats, one line per algorithm."""
    fig = _figure((6.5, 4))
    ax = fig.add_subplot()
    for name, hs in histories.items():
        L = min(len(h) for h in hs)
        H = np.array([np.asarray(h[:L], dtype=float) for h in hs])
        ax.plot(np.arange(1, L + 1), H.mean(axis=0), label=name, lw=1.5)
    ax.set_xlabel("iteration")
    ax.set_ylabel("best cost (mean over repeats)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    return fig


def episode_gif(world_map: Any, trace: Mapping[str, Any], path: str | os.PathLike,
                frames: int = 40, fps: int = 10) -> Path:
    """An animation of an episode (robot disc, its path so far, moving obstacles) as a GIF,
    written atomically."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Circle
    from PIL import Image

    from .._io import atomic_write_bytes
    from ..tuning._inputs import load_map

    m = load_map(world_map)
    d = m.to_dict()
    x, y = np.asarray(trace["x"]), np.asarray(trace["y"])
    n = len(x)
    idx = np.unique(np.linspace(0, n - 1, max(2, min(frames, n))).round().astype(int))
    fig = _figure((4, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_map(ax, m)
    line, = ax.plot([], [], color="tab:blue", lw=1.2)
    robot = ax.add_patch(Circle((x[0], y[0]), 5.0, color="tab:blue"))
    movers = []
    has_dyn = np.size(trace.get("dynamic_x", [])) > 0
    for dyn in d.get("dynamic", []) if has_dyn else []:
        movers.append(ax.add_patch(_patch(dyn["shape"], facecolor="red", alpha=0.6)))
    images = []
    for k in idx:  # one figure, artists moved per frame
        line.set_data(x[:k + 1], y[:k + 1])
        robot.center = (x[k], y[k])
        for j, p in enumerate(movers):
            dx = np.asarray(trace["dynamic_x"])[:, j]
            dy = np.asarray(trace["dynamic_y"])[:, j]
            p.set_transform(_translate(dx[k] - dx[0], dy[k] - dy[0]) + ax.transData)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=50)
        buf.seek(0)
        images.append(Image.open(buf).convert("P", palette=Image.ADAPTIVE))
    out = io.BytesIO()
    images[0].save(out, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(1000 / fps), loop=0)
    return atomic_write_bytes(path, out.getvalue())


def _translate(dx: float, dy: float):
    from matplotlib.transforms import Affine2D

    return Affine2D().translate(dx, dy)


def add_environment_figures(rep: Any, env: str, spec: Mapping[str, Any], best: Mapping[str, Any],
                            results: Mapping[str, Sequence[Any]], out: Path) -> None:
    """Figures 15-19 and the convergence curves for one environment, added to ``rep``."""
    from ..fuzzy.plotting import plot_membership
    from ..tuning._inputs import run_episode

    rep.heading("Figures")
    if "IAO" in best:
        iao = best["IAO"].controller
        rep.figure(plot_membership(iao, title=f"IAO-tuned membership functions ({env})"),
                   f"fig15_membership_{env}", "Figure 15: IAO-tuned membership functions "
                   "(upper solid, lower dashed, footprint of uncertainty shaded)")
        fig_no = 16 if env == "static" else 17
        for k, name in enumerate(spec["tune_maps"]):
            _, tr = run_episode(iao, name)
            sub = "ab"[k] if k < 2 else str(k)
            rep.figure(plot_paths(name, {"IAOFC": tr}, title=f"IAOFC on {name}"),
                       f"fig{fig_no}{sub}_path_{name}", f"Figure {fig_no}({sub}): IAOFC's path on {name}")
            tsub = ("cd"[k] if k < 2 else str(k)) if fig_no == 16 else "c"
            rep.figure(plot_traces(tr, title=f"IAOFC on {name}: controller variables per step"),
                       f"fig{fig_no}{tsub}_traces_{name}",
                       f"Figure {fig_no}({tsub}): the controller's inputs and output per step on {name}")
    table_map = spec["table_map"]
    traces = {f"{a}FC": run_episode(r.controller, table_map)[1] for a, r in best.items()}
    rep.figure(plot_paths(table_map, traces, title=f"All tuned controllers on {table_map}"),
               f"fig{spec['figure_all']}_all_{env}",
               f"Figure {spec['figure_all']}: every algorithm's tuned controller on {table_map}")
    rep.figure(plot_convergence_runs({a: [r.history for r in rs] for a, rs in results.items()},
                                     title=f"Tuning convergence ({env})"),
               f"convergence_{env}", "Tuning convergence: best cost per iteration, mean over repeats")
