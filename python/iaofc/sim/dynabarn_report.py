"""The DynaBARN report (``iaofc dynabarn``): the summary overall and per difficulty, a per-world
and a per-run CSV, a bar chart of the outcomes by difficulty, a montage of runs with the moving
obstacles' looping paths drawn, and an animated GIF of one run. The plot functions return their
matplotlib Figure (the GIF function its path); files are written atomically, as one set."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._io import atomic_savefig, atomic_write_bytes, atomic_write_text
from . import barn, dynabarn

__all__ = ["plot_by_difficulty", "obstacle_loops", "montage_choice", "gif_choice", "traced_runs",
           "plot_run", "plot_montage", "animate_run", "write_report", "check_out", "can_plot",
           "REPORT_FILES", "FIGURES_NEED", "METRIC_NOTE", "SIMULATOR_NOTE"]

#: The files :func:`write_report` writes (the folder holds these and nothing else).
REPORT_FILES = ("report.md", "per_world.csv", "runs.csv", "by_difficulty.png", "montage.png", "run.gif")
#: What the figures need, as the report and the CLI say it.
FIGURES_NEED = ("they need matplotlib and pillow, optional dependencies: pip install 'iaofc[plot]'")

METRIC_NOTE = (
    "Metric of a run: success x OT / clip(T, 2 OT, 8 OT) with **OT = 10 s**, the straight 20 m from the "
    "start (11, 0) to the goal (-9, 0) at the Jackal's 2 m/s (at most 0.5; a failure scores 0). This is "
    "the metric the challenge intends. The challenge's own run.py computes the path length as "
    "GOAL_POSITION[0] - INIT_POSITION[0] = -20 - 11 = -31 m, so its OT is -15.5 s and clip(T, 2 OT, 8 OT) is always "
    "-124: every success scores 0.125 whatever its time. That figure "
    "counts successes (0.125 x the success rate); it is not a score and is not reported here. Avg Time "
    "is over successful runs (per world, then over the worlds with a success); the others are means "
    "over runs per world, then over worlds (docs/dynabarn.md).")

SIMULATOR_NOTE = (
    "No published DynaBARN scores exist to compare with. The obstacles move exactly as Gazebo 9 plays "
    "the worlds' keyframes back (a looping Catmull-Rom Hermite spline by keyframe index, with its speed "
    "spikes and its jump at the wrap; docs/dynabarn.md); where they are when the robot starts (the "
    "phase) is drawn per run from the run's seed, uniform over an hour, because Gazebo does not record "
    "it. The robot is iaofc's kinematic 2-D Jackal (a disc that moves as commanded, any contact ends "
    "the run), not Gazebo's wheel dynamics.")


def can_plot() -> bool:
    """Whether matplotlib and pillow are installed (the figures and the GIF need them; the data
    files do not)."""
    import importlib.util

    try:
        return all(importlib.util.find_spec(m) is not None for m in ("matplotlib", "PIL"))
    except (ImportError, ValueError):  # a module set to None in sys.modules
        return False


def check_out(out: "str | Path") -> Path:
    """Refuse ``out`` before the protocol runs if the report cannot be written there
    (:func:`iaofc._io.check_report_dir`)."""
    from .._io import check_report_dir

    return check_report_dir(out, REPORT_FILES, "--out")


def _map_of(label: Any) -> Any:
    """The map of a result's world label: a DynaBARN index, or a generated world's name."""
    if isinstance(label, (int, np.integer)):
        return dynabarn.world(int(label))
    parts = str(label).split("-")
    if len(parts) == 4 and parts[:2] == ["dynabarn", "train"] and parts[3].isdigit():
        return dynabarn.generated_world(parts[2], int(parts[3]))
    raise ValueError(f"world {label!r}: neither a DynaBARN index nor a generated train world's name")


def _difficulty_of(label: Any) -> str:
    if isinstance(label, (int, np.integer)):
        return dynabarn.difficulty(int(label))
    return str(label).split("-")[2] if str(label).startswith("dynabarn-train-") else "?"


def _groups(result: Any) -> list[tuple[str, dict]]:
    """("all", summary) then each difficulty run, with its summary."""
    return [("all", result["summary"]), *result.get("by_difficulty", {}).items()]


def plot_by_difficulty(result: Any) -> Any:
    """Success, collision and timeout fractions (stacked bars) and the mean metric, overall and
    per difficulty."""
    from .plotting import _plt

    plt = _plt()
    groups = _groups(result)
    x = np.arange(len(groups))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    bottom = np.zeros(len(groups))
    for key, color in (("Avg Success", "tab:green"), ("Avg Collision", "tab:red"), ("Avg Timeout", "tab:orange")):
        h = np.array([s[key] for _, s in groups], dtype=float)
        bars = a1.bar(x, h, bottom=bottom, color=color, label=key.removeprefix("Avg ").lower(), width=0.6)
        if key == "Avg Success":
            for b, v in zip(bars, h):
                if v < 0.08:  # no room inside the bar
                    continue
                a1.annotate(f"{v:.0%}", (b.get_x() + b.get_width() / 2, v / 2), ha="center", va="center",
                            fontsize=8, color="white")
        bottom += h
    a1.set_xticks(x, [g for g, _ in groups])
    a1.set_ylabel("fraction of runs")
    a1.set_ylim(0, 1.05)
    a1.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    a1.set_title("outcomes")
    a2.bar(x, [s["Avg Metric"] for _, s in groups], color="tab:blue", width=0.6)
    a2.set_xticks(x, [g for g, _ in groups])
    a2.set_ylabel("mean metric (OT = 10 s)")
    a2.set_ylim(0, 0.52)
    a2.set_title("metric")
    n = len(result["per_world"])
    fig.suptitle(f"{result.get('controller', '?')} on DynaBARN ({n} worlds x {result.get('runs_per_world', '?')} runs)")
    fig.tight_layout()
    return fig


def obstacle_loops(m: Any, samples: int = 200) -> list[np.ndarray]:
    """Each moving obstacle's path over one loop of its animation, as Gazebo plays it back
    (``Map.dynamic_positions`` at ``samples - 1`` times in [0, duration), then the last keyframe,
    where the loop ends before it jumps back to the first): an (samples, 2) array each."""
    out = []
    for j, d in enumerate(m.dynamic):
        keys = d.get("keyframes")
        if not keys:
            continue
        dur = float(d.get("duration") or keys[-1][0])
        t = np.linspace(0.0, dur, samples - 1, endpoint=False)
        out.append(np.vstack([m.dynamic_positions(j, t), [keys[-1][1:]]]))
    return out


def montage_choice(result: Any) -> list[tuple[Any, int, str]]:
    """(world, run, caption) to draw: per difficulty run, its world with the highest mean metric
    and the one with the lowest (ties: more success, then the lower index), run 0 of each."""
    by: dict[str, list[dict]] = {}
    for p in result["per_world"]:
        by.setdefault(_difficulty_of(p["world"]), []).append(p)
    out = []
    for d, pws in by.items():
        pws = sorted(pws, key=lambda p: (-p["metric"], -p["success"], str(p["world"]) if not isinstance(
            p["world"], (int, np.integer)) else f"{int(p['world']):09d}"))
        out.append((pws[0]["world"], 0, f"{d}, best"))
        if len(pws) > 1:
            out.append((pws[-1]["world"], 0, f"{d}, worst"))
    return out


def gif_choice(result: Any) -> tuple[Any, int]:
    """(world, run) to animate: a successful run on the world with the most moving obstacles
    among those with a success (ties: the first); else run 0 of the first world."""
    ok = {(r["world"], r["run"]) for r in result["runs"] if r["outcome"] == "goal"}
    best = None
    for p in result["per_world"]:
        runs = sorted(r for w, r in ok if w == p["world"])
        if runs:
            n = len(_map_of(p["world"]).dynamic)
            if best is None or n > best[0]:
                best = (n, p["world"], runs[0])
    if best is None:
        return result["per_world"][0]["world"], 0
    return best[1], best[2]


def traced_runs(result: Any, controller: Any, chosen: Sequence[tuple[Any, int]]) -> list:
    """The runs ``(world, run)`` again with trace=True and the options the result was made with
    (deterministic: the same outcome, and the same phase, as in ``result``)."""
    from .episode import run_batch

    out = []
    for w, r in chosen:
        b = run_batch([_map_of(w)], [controller], [result["run_seeds"][r]], trace=True, **result["options"])
        out.append(b.episodes[0][0][0])
    return out


def _obstacles_at(m: Any, episode: Any, t: float) -> list[tuple[float, float]]:
    """Every moving obstacle's centre t seconds after the episode's start (world time phase + t)."""
    return [tuple(m.dynamic_positions(j, [episode.phase + t])[0]) for j in range(len(m.dynamic))]


def _field(ax: Any, m: Any) -> None:
    """Walls, start, goal, and the moving obstacles' loops (thin) with their keyframes (dots)."""
    from .plotting import _shape_patch

    for o in m.obstacles:
        ax.add_patch(_shape_patch(o, facecolor="0.35", edgecolor="black", linewidth=0.6))
    for loop, d in zip(obstacle_loops(m), m.dynamic):
        ax.plot(loop[:, 0], loop[:, 1], color="tab:red", linewidth=0.6, alpha=0.45)
        k = np.asarray(d.get("keyframes", []), dtype=float)
        if k.size:
            ax.plot(k[:, 1], k[:, 2], ".", color="tab:red", markersize=2, alpha=0.6)
    ax.plot(*m.start[:2], marker="o", color="tab:green", markersize=6, zorder=5)
    ax.plot(*m.goal, marker="*", color="tab:red", markersize=11, zorder=5)
    ox, oy = -np.asarray(dynabarn.ORIGIN)  # the field [-10, 10]^2 in the map frame
    ax.set_xlim(ox - 11.5, ox + 12.5)
    ax.set_ylim(oy - 11.5, oy + 11.5)
    ax.set_aspect("equal")


def plot_run(m: Any, episode: Any, *, ax: Any = None, title: str | None = None, robot_radius: float = 0.267) -> Any:
    """One run on its world: the walls, every moving obstacle's loop (thin red, keyframes as
    dots), the obstacles where they were when the run ended (discs), and the robot's path."""
    from matplotlib import patches

    from .plotting import _plt

    plt = _plt()
    if episode.trace is None:
        raise ValueError("plot_run: the episode needs trace=True")
    fig = ax.figure if ax is not None else plt.figure(figsize=(5, 5))
    ax = ax or fig.add_subplot(111)
    _field(ax, m)
    # The trace's last time (since the start), not episode.time: the run's clock may start later
    # (clock_distance, run.py's 0.1 m), the obstacles' does not.
    for j, (x, y) in enumerate(_obstacles_at(m, episode, float(episode.trace["time"][-1]))):
        r = float(m.dynamic[j]["shape"].get("radius", dynabarn.OBSTACLE_RADIUS))
        ax.add_patch(patches.Circle((x, y), r, facecolor="tab:red", alpha=0.45, edgecolor="tab:red"))
    t = episode.trace
    ax.plot(t["x"], t["y"], color="tab:blue", linewidth=1.4)
    ax.add_patch(patches.Circle((t["x"][-1], t["y"][-1]), robot_radius, facecolor="tab:blue", alpha=0.7))
    ax.set_title(title or f"{m.name}: {episode.outcome}", fontsize=8)
    ax.tick_params(labelsize=6)
    return fig


def plot_montage(entries: Sequence[tuple[Any, Any, str]], *, robot_radius: float = 0.267) -> Any:
    """One panel per (map, traced Episode, caption), :func:`plot_run`'s picture each."""
    from .plotting import _plt

    plt = _plt()
    n = len(entries)
    cols = min(3, max(1, n))
    rows = max(1, math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.6 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (m, ep, caption) in zip(axes.flat, entries):
        plot_run(m, ep, ax=ax, robot_radius=robot_radius,
                 title=f"{m.name} ({len(m.dynamic)} obstacles)\n{caption}: {ep.outcome}, t = {ep.time:.1f} s")
    fig.suptitle("runs (blue), moving obstacles' loops (red lines) and where they were at the run's end",
                 fontsize=9)
    fig.tight_layout()
    return fig


def animate_run(m: Any, episode: Any, path: "str | Path", *, fps: int = 8, max_frames: int = 60,
                robot_radius: float = 0.267, dpi: int = 80) -> Path:
    """Write a GIF of one run (the robot, its path, the moving obstacles as they move) atomically
    to ``path``; returns the path. At most ``max_frames`` frames (steps are subsampled)."""
    from matplotlib import patches

    from .plotting import _plt

    plt = _plt()
    if episode.trace is None:
        raise ValueError("animate_run: the episode needs trace=True")
    t = episode.trace
    n = t["x"].size
    frames = np.unique(np.linspace(0, n - 1, min(n, max_frames)).astype(int))
    times = np.asarray(t["time"], dtype=float)
    pos = [m.dynamic_positions(j, episode.phase + times[frames]) for j in range(len(m.dynamic))]
    fig = plt.figure(figsize=(4.5, 4.5))
    ax = fig.add_subplot(111)
    _field(ax, m)
    line, = ax.plot([], [], color="tab:blue", linewidth=1.2)
    robot = patches.Circle((t["x"][0], t["y"][0]), robot_radius, facecolor="tab:blue", edgecolor="black")
    ax.add_patch(robot)
    movers = []
    for j, d in enumerate(m.dynamic):
        r = float(d["shape"].get("radius", dynabarn.OBSTACLE_RADIUS))
        c = patches.Circle(tuple(pos[j][0]), r, facecolor="tab:red", alpha=0.6, edgecolor="tab:red")
        ax.add_patch(c)
        movers.append(c)
    label = ax.set_title("", fontsize=8)

    def update(k: int) -> list:
        i = int(frames[k])
        line.set_data(t["x"][: i + 1], t["y"][: i + 1])
        robot.center = (float(t["x"][i]), float(t["y"][i]))
        for j, c in enumerate(movers):
            c.center = (float(pos[j][k, 0]), float(pos[j][k, 1]))
        end = f" ({episode.outcome})" if k == len(frames) - 1 else ""
        label.set_text(f"{episode.controller} on {m.name}  t = {times[i]:.1f} s{end}")
        return [line, robot, label, *movers]

    # Each frame drawn once on the Agg canvas and handed to pillow (matplotlib's writer draws twice).
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    canvas = FigureCanvasAgg(fig)
    fig.set_dpi(dpi)
    images = []
    try:
        for k in range(len(frames)):
            update(k)
            canvas.draw()
            rgba = np.asarray(canvas.buffer_rgba())
            images.append(Image.fromarray(rgba[..., :3].copy()).quantize(colors=64))
    finally:
        plt.close(fig)
    buf = io.BytesIO()
    images[0].save(buf, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / fps),
                   loop=0)
    data = buf.getvalue()
    path = Path(path)
    return atomic_write_bytes(path, data)


def result_table(result: Any) -> str:
    """The summary overall and per difficulty (Markdown)."""
    return result.to_markdown()


def _markdown(result: Any, controller_note: str | None, montage: list | None, gif: tuple | None) -> str:
    o = result["options"]
    opts = ", ".join(f"{k}={v!r}" for k, v in sorted(o.items()))
    if montage is None:
        figures = f"no figures (`by_difficulty.png`, `montage.png`, `run.gif` were not written: {FIGURES_NEED})."
    else:
        figures = ("`by_difficulty.png` (outcome fractions and mean metric overall and per difficulty), "
                   "`montage.png` (run 0 on each difficulty's best and worst world for this controller: "
                   + ", ".join(f"{w} ({c})" for w, _, c in montage)
                   + "; the moving obstacles' loops drawn as Gazebo plays them back), `run.gif` (run "
                   f"{gif[1] if gif else 0} on world {gif[0] if gif else '?'}, animated).")
    lines = [
        f"# DynaBARN: {result.get('controller', '?')}",
        "",
        f"{len(result['per_world'])} worlds x {result['runs_per_world']} runs (protocol seed "
        f"{result['seed']}), robot {result.get('robot')!r}, guidance {result.get('guidance')!r}; "
        f"episode options: {opts}. Wall time: {result['wall_time']:.1f} s running the episodes.",
        "",
        f"Conditions: {barn.conditions(result['options'])}.",
        "",
    ]
    if controller_note:
        lines += [controller_note, ""]
    lines += [
        result_table(result),
        "",
        METRIC_NOTE,
        "",
        SIMULATOR_NOTE,
        "",
        "Files: `per_world.csv` (means per world), `runs.csv` (every run, with its phase), " + figures,
        "",
    ]
    return "\n".join(lines)


def write_report(result: Any, controller: Any, out: "str | Path", *, figures: bool | None = None,
                 controller_note: str | None = None) -> Path:
    """Write report.md, per_world.csv, runs.csv, by_difficulty.png, montage.png and run.gif into
    ``out`` as one set (:class:`iaofc._io.ReportSet`: an earlier report there is replaced whole,
    an interrupted one leaves it as it was). The data files are written first; ``figures``
    (default: whether matplotlib and pillow are installed) False writes the data files only.
    Returns the path of report.md."""
    from .._io import ReportSet

    if figures is None:
        figures = can_plot()
    radius = float(result["options"].get("radius", 0.267))
    with ReportSet(out, REPORT_FILES, option="--out") as tmp:
        atomic_write_text(tmp / "runs.csv", result.to_csv("run"))
        atomic_write_text(tmp / "per_world.csv", result.to_csv("world"))
        chosen = montage_choice(result) if figures else None
        gif = gif_choice(result) if figures else None
        atomic_write_text(tmp / "report.md", _markdown(result, controller_note, chosen, gif))
        if figures:
            import matplotlib.pyplot as plt

            fig = plot_by_difficulty(result)
            try:
                atomic_savefig(fig, tmp / "by_difficulty.png")
            finally:
                plt.close(fig)
            assert chosen is not None and gif is not None
            eps = traced_runs(result, controller, [(w, r) for w, r, _ in chosen] + [gif])
            fig = plot_montage([(_map_of(w), e, c) for (w, _, c), e in zip(chosen, eps)], robot_radius=radius)
            try:
                atomic_savefig(fig, tmp / "montage.png")
            finally:
                plt.close(fig)
            animate_run(_map_of(gif[0]), eps[-1], tmp / "run.gif", robot_radius=radius)
    return Path(out) / "report.md"
