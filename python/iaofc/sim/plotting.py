"""Pictures of the simulator (paper Figs 13, 16-19): the map with one or several labelled paths,
the moving obstacle's track, per-step traces of the controller variables, and a GIF of an
episode. Each function returns its matplotlib Figure (the GIF function returns the path)."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._io import atomic_write_bytes
from .episode import Episode
from .._optional import require_matplotlib
from .maps import Map, load_map

require_matplotlib("iaofc.sim.plotting")  # a clear ImportError naming the extra

__all__ = ["plot_map", "plot_dynamic_track", "plot_trace", "animate_episode", "TRACE_VARIABLES"]

TRACE_VARIABLES = ("DistanceFront", "DistanceFrontLeft", "DistanceFrontRight", "AngleGoal", "Turn",
                   "DistanceGoal", "Steer", "v", "omega")


def _plt():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        try:
            matplotlib.use("Agg", force=False)
        except Exception:  # noqa: BLE001 - an interactive backend is fine too
            pass
    import matplotlib.pyplot as plt

    return plt


def _shape_patch(shape: dict, offset=(0.0, 0.0), **style: Any):
    from matplotlib import patches

    ox, oy = offset
    if shape["type"] == "circle":
        (cx, cy), r = shape["center"], shape["radius"]
        return patches.Circle((cx + ox, cy + oy), r, **style)
    if shape["type"] == "rect":
        (cx, cy), (w, h), a = shape["center"], shape["size"], np.deg2rad(shape.get("angle", 0.0))
        c, s = np.cos(a), np.sin(a)
        pts = [(cx + ox + c * x - s * y, cy + oy + s * x + c * y)
               for x, y in ((-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2))]
        return patches.Polygon(pts, closed=True, **style)
    return patches.Polygon([(x + ox, y + oy) for x, y in shape["points"]], closed=True, **style)


def _path_of(p: Any) -> np.ndarray:
    if isinstance(p, Episode):
        if p.trace is None:
            raise ValueError("plot_map: an Episode needs trace=True to be drawn")
        return np.column_stack([p.trace["x"], p.trace["y"]])
    a = np.asarray(p, dtype=float)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"plot_map: a path must be an N x 2 array, got shape {a.shape}")
    return a


def _draw_map(ax: Any, m: Map, dynamic_time: float | None = 0.0) -> None:
    w, h = m.size
    ax.add_patch(_shape_patch({"type": "rect", "center": [w / 2, h / 2], "size": [w, h]},
                              fill=False, edgecolor="black", linewidth=1.5))
    for o in m.obstacles:
        ax.add_patch(_shape_patch(o, facecolor="0.35", edgecolor="black", linewidth=0.8))
    for j, d in enumerate(m.dynamic):
        if dynamic_time is None:
            continue
        off = m.dynamic_displacement(j, dynamic_time)
        ax.add_patch(_shape_patch(d["shape"], off, facecolor="none", edgecolor="red", linewidth=1.5,
                                  linestyle="--"))
    ax.plot(*m.start, marker="o", color="tab:green", markersize=8, zorder=5)
    ax.plot(*m.goal, marker="*", color="tab:red", markersize=14, zorder=5)
    ax.annotate("start", m.start, textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.annotate("goal", m.goal, textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set_xlim(-5, w + 5)
    ax.set_ylim(-5, h + 5)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def _legend_below(ax: Any) -> None:
    """The legend under the axes, where it can cover no obstacle, start or goal."""
    handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)


def _label_track(ax: Any, xs: np.ndarray, ys: np.ndarray, color: str = "red") -> None:
    """Mark a moving obstacle's track: where it starts, where it ends, which way it goes."""
    ok = np.isfinite(xs) & np.isfinite(ys)
    xs, ys = xs[ok], ys[ok]
    if xs.size < 2:
        return
    ax.plot(xs[0], ys[0], marker="s", color=color, markersize=5, zorder=6)
    ax.plot(xs[-1], ys[-1], marker="X", color=color, markersize=7, zorder=6)
    ax.annotate("obstacle start", (xs[0], ys[0]), textcoords="offset points", xytext=(5, -10),
                fontsize=7, color=color)
    ax.annotate("obstacle end", (xs[-1], ys[-1]), textcoords="offset points", xytext=(5, 4),
                fontsize=7, color=color)
    # an arrow along the track at its middle, pointing the way the obstacle moves
    d = np.hypot(np.diff(xs), np.diff(ys))
    if d.sum() > 0:
        s = np.concatenate([[0.0], np.cumsum(d)])
        i = int(np.searchsorted(s, 0.5 * s[-1]))
        i = min(max(i, 1), xs.size - 1)
        j = max(i - 1, 0)
        while j > 0 and np.hypot(xs[i] - xs[j], ys[i] - ys[j]) < 1e-9:
            j -= 1
        ax.annotate("", xy=(xs[i], ys[i]), xytext=(xs[j], ys[j]),
                    arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.2, "mutation_scale": 14})


_PATH_STYLES = ("-", "--", "-.", (0, (1, 1.2)), (0, (5, 1.5, 1, 1.5, 1, 1.5)))


def plot_map(map: Any, paths: Sequence[Any] | Any = (), labels: Sequence[str] | None = None, *,
             title: str | None = None, ax: Any = None, dynamic_track: bool = True,
             robot_radius: float = 5.0) -> Any:
    """The map (obstacles, start, goal, dynamic obstacles at t = 0 dashed) with paths.

    ``paths``: Episodes run with trace=True or N x 2 arrays; ``labels`` one per path. For an
    Episode on a map with moving obstacles their tracks are drawn too (thin red lines).
    """
    plt = _plt()
    m = map if isinstance(map, Map) else load_map(map)
    if not isinstance(paths, (list, tuple)):
        paths = [paths]
    if labels is not None and len(labels) != len(paths):
        raise ValueError(f"plot_map: {len(labels)} labels for {len(paths)} paths")
    fig = ax.figure if ax is not None else plt.figure(figsize=(6, 6))
    ax = ax or fig.add_subplot(111)
    _draw_map(ax, m)
    for k, p in enumerate(paths):
        xy = _path_of(p)
        is_episode = isinstance(p, Episode)
        label = labels[k] if labels else (p.controller if is_episode else f"path {k + 1}")
        if is_episode:
            label = f"{label} ({p.outcome})"
        # Later paths thinner and dashed, so a path drawn over an earlier one leaves it visible
        # (two controllers that agree for a while share their first stretch).
        style = _PATH_STYLES[k % len(_PATH_STYLES)]
        line, = ax.plot(xy[:, 0], xy[:, 1], linewidth=max(1.0, 2.6 - 0.4 * k), linestyle=style,
                        label=label)
        ax.add_patch(_shape_patch({"type": "circle", "center": xy[-1], "radius": robot_radius},
                                  facecolor=line.get_color(), alpha=0.5))
        if dynamic_track and is_episode and p.trace["dynamic_x"].size and m.dynamic:
            dx, dy = p.trace["dynamic_x"], p.trace["dynamic_y"]
            for j in range(min(dx.shape[1], len(m.dynamic))):
                ax.plot(dx[:, j], dy[:, j], color="red", linewidth=0.8, alpha=0.7)
                ax.add_patch(_shape_patch(m.dynamic[j]["shape"], m.dynamic_displacement(j, p.time),
                                          facecolor="red", alpha=0.35, edgecolor="red"))
                if k == 0:
                    _label_track(ax, dx[:, j], dy[:, j])
    if paths:
        _legend_below(ax)
    ax.set_title(title or m.name)
    return fig


def plot_dynamic_track(map: Any, episode: Any, *, every: float = 2.0, title: str | None = None) -> Any:
    """The robot's path and each moving obstacle's track, with their poses every ``every``
    seconds drawn in matching colours (when was who where)."""
    plt = _plt()
    m = map if isinstance(map, Map) else load_map(map)
    if episode.trace is None:
        raise ValueError("plot_dynamic_track: the episode needs trace=True")
    t = episode.trace
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(111)
    _draw_map(ax, m, dynamic_time=None)
    ax.plot(t["x"], t["y"], color="tab:blue", linewidth=1.6, label=f"robot ({episode.outcome})")
    times = t["time"]
    marks = np.arange(0.0, times[-1] + 1e-9, every) if times.size else np.empty(0)
    cmap = plt.get_cmap("viridis")
    t_end = float(marks[-1]) if len(marks) > 1 else 1.0
    for k, tm in enumerate(marks):
        i = int(np.searchsorted(times, tm - 1e-9))
        i = min(i, times.size - 1)
        col = cmap(k / max(1, len(marks) - 1))
        ax.add_patch(_shape_patch({"type": "circle", "center": [t["x"][i], t["y"][i]], "radius": 5.0},
                                  facecolor=col, edgecolor="black", linewidth=0.5))
        for j, d in enumerate(m.dynamic):
            ax.add_patch(_shape_patch(d["shape"], m.dynamic_displacement(j, times[i]), facecolor=col,
                                      alpha=0.35, edgecolor=col))
    for j in range(len(m.dynamic)):
        ax.plot(t["dynamic_x"][:, j], t["dynamic_y"][:, j], color="red", linewidth=1.0,
                label="moving obstacle" if j == 0 else None)
        _label_track(ax, t["dynamic_x"][:, j], t["dynamic_y"][:, j])
    if len(marks):
        # colour encodes time: say which colour is when
        from matplotlib.cm import ScalarMappable
        from matplotlib.colors import Normalize

        sm = ScalarMappable(norm=Normalize(0.0, t_end), cmap=cmap)
        fig.colorbar(sm, ax=ax, shrink=0.7, label="time of the marks (s)")
    _legend_below(ax)
    ax.set_title(title or f"{m.name}: robot and moving obstacle (marks every {every:g} s)")
    return fig


def plot_trace(episode: Any, variables: Sequence[str] = TRACE_VARIABLES, *, title: str | None = None) -> Any:
    """Per-step values of the controller's variables (paper Fig. 16c/d, 17c), one panel each."""
    plt = _plt()
    if episode.trace is None:
        raise ValueError("plot_trace: the episode needs trace=True")
    unknown = [v for v in variables if v not in episode.trace]
    if unknown:
        raise ValueError(f"plot_trace: unknown variables {unknown} (have {sorted(episode.trace)})")
    n = len(variables)
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.3 * n + 0.6), sharex=True, squeeze=False)
    for ax, var in zip(axes[:, 0], variables):
        y = episode.trace[var]
        ax.plot(np.arange(y.size), y, linewidth=1.0)
        ax.set_ylabel(var, fontsize=7, rotation=0, ha="right", va="center")
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("step")
    fig.suptitle(title or f"{episode.controller} on {episode.map}: {episode.outcome}", fontsize=9)
    fig.tight_layout()
    return fig


def animate_episode(map: Any, episode: Any, path: str | os.PathLike, *, fps: int = 20,
                    max_frames: int = 200, robot_radius: float = 5.0) -> Path:
    """Write a GIF of the episode (robot, its rays' hit points, moving obstacles) atomically to
    ``path`` and return the path. At most ``max_frames`` frames (steps are subsampled)."""
    plt = _plt()
    from matplotlib import animation

    m = map if isinstance(map, Map) else load_map(map)
    if episode.trace is None:
        raise ValueError("animate_episode: the episode needs trace=True")
    t = episode.trace
    n = t["x"].size
    frames = np.unique(np.linspace(0, n - 1, min(n, max_frames)).astype(int))
    fig = plt.figure(figsize=(5, 5))
    ax = fig.add_subplot(111)
    _draw_map(ax, m, dynamic_time=None)
    line, = ax.plot([], [], color="tab:blue", linewidth=1.4)
    robot = _shape_patch({"type": "circle", "center": [t["x"][0], t["y"][0]], "radius": robot_radius},
                         facecolor="tab:blue", edgecolor="black")
    ax.add_patch(robot)
    heading, = ax.plot([], [], color="black", linewidth=1.0)
    movers = []
    for d in m.dynamic:
        p = _shape_patch(d["shape"], (0.0, 0.0), facecolor="red", alpha=0.5, edgecolor="red")
        ax.add_patch(p)
        movers.append((p, d["shape"]))
    label = ax.set_title("")

    def update(k: int):
        i = int(frames[k])
        line.set_data(t["x"][: i + 1], t["y"][: i + 1])
        robot.center = (t["x"][i], t["y"][i])
        th = t["theta"][i]
        heading.set_data([t["x"][i], t["x"][i] + 2 * robot_radius * np.cos(th)],
                         [t["y"][i], t["y"][i] + 2 * robot_radius * np.sin(th)])
        for j, (patch, shape) in enumerate(movers):
            off = m.dynamic_displacement(j, t["time"][i])
            patch.set_xy(_shape_patch(shape, off).get_xy()) if shape["type"] != "circle" else None
            if shape["type"] == "circle":
                patch.center = (shape["center"][0] + off[0], shape["center"][1] + off[1])
        label.set_text(f"{episode.controller} on {m.name}  t = {t['time'][i]:.1f} s")
        return [line, robot, heading, label, *(p for p, _ in movers)]

    anim = animation.FuncAnimation(fig, update, frames=len(frames), blit=False)
    path = Path(path)
    with tempfile.TemporaryDirectory() as tmp:
        tmp_gif = Path(tmp) / "episode.gif"
        anim.save(tmp_gif, writer=animation.PillowWriter(fps=fps))
        data = tmp_gif.read_bytes()
    plt.close(fig)
    return atomic_write_bytes(path, data)
