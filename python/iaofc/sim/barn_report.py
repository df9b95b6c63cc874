"""The BARN report (``iaofc barn``): the summary beside the published DWA row, a per-world CSV, a
figure of success and metric against world index, and a montage of paths on the easiest and
hardest worlds. The plot functions return their matplotlib Figure; files are written atomically."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._io import atomic_savefig, atomic_write_text
from . import barn

__all__ = ["plot_per_world", "easiest_and_hardest", "traced_runs", "plot_montage", "write_report",
           "check_out", "can_plot", "REPORT_FILES", "SIMULATOR_NOTE"]

SIMULATOR_NOTE = (
    "The published row comes from Gazebo with ROS move_base: a Jackal with wheel dynamics, slip, "
    "motor limits and contact physics, a real costmap and global planner. iaofc is a kinematic 2-D "
    "simulator: the robot is a disc that moves exactly as commanded (within its speed and, where set, "
    "acceleration limits), any contact ends the run, and the sensor is ideal geometry plus the noise "
    "stated; so the two rows are comparable in task and metric, not in physics.")


def plot_per_world(result: Any) -> Any:
    """Success rate and mean metric of each world against its index (two panels)."""
    from .plotting import _plt

    plt = _plt()
    pw = result["per_world"]
    idx = np.array([p["world"] for p in pw])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(11, 5), sharex=True)
    # The three outcomes stacked, so every world's bar reaches 1 (a world of timeouts is not a gap).
    width = 0.7 * (float(np.min(np.diff(np.sort(idx)))) if len(idx) > 1 else 1.0)
    bottom = np.zeros(len(pw))
    for key, color in (("success", "tab:green"), ("collision", "tab:red"), ("timeout", "tab:orange")):
        h = np.array([p[key] for p in pw], dtype=float)
        a1.bar(idx, h, width=width, bottom=bottom, color=color, label=key)
        bottom += h
    a1.set_ylabel("fraction of runs")
    a1.set_ylim(0, 1.05)
    a1.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    a2.plot(idx, [p["metric"] for p in pw], "o-", markersize=3, color="tab:blue")
    a2.axhline(barn.PUBLISHED_DWA["Avg Metric"], color="0.4", linestyle="--", linewidth=1,
               label=f"published DWA average ({barn.PUBLISHED_DWA['Avg Metric']}, Gazebo)")
    a2.set_ylabel("mean metric")
    a2.set_ylim(0, 0.52)
    a2.set_xlabel("BARN world index")
    a2.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    fig.suptitle(f"{result.get('controller', '?')} on BARN ({len(pw)} worlds x "
                 f"{result.get('runs_per_world', '?')} runs)")
    fig.tight_layout()
    return fig


def easiest_and_hardest(result: Any, k: int = 3) -> tuple[list[int], list[int]]:
    """The k worlds with the highest mean metric (then success; ties: lower index) and the k with
    the lowest, as the controller found them."""
    pw = sorted(result["per_world"], key=lambda p: (-p["metric"], -p["success"], p["world"]))
    k = min(k, len(pw) // 2) if len(pw) > 1 else len(pw)
    easy = [p["world"] for p in pw[:k]]
    hard = [p["world"] for p in reversed(pw[len(pw) - k:])] if len(pw) > 1 else []
    return easy, hard


def traced_runs(result: Any, controller: Any, worlds: Sequence[int], run: int = 0, root: Any = None) -> list:
    """Run ``run`` of each world again with trace=True and the options the result was made with
    (deterministic: the same outcome as in ``result``)."""
    from .episode import run_batch

    seed = result["run_seeds"][run]
    maps = [barn.world(i, root) for i in worlds]
    if not maps:
        return []
    b = run_batch(maps, [controller], [seed], trace=True, **result["options"])
    return [b.episodes[0][k][0] for k in range(len(maps))]


def reference_line(w: Any) -> np.ndarray:
    """The world's reference path as drawn: BARN's path through the obstacle field, joined to
    the start at its nearer end and to the goal at the other (the path file covers only the
    field)."""
    path = np.asarray(w.path, dtype=float)
    start, goal = np.asarray(w.start[:2], dtype=float), np.asarray(w.goal[:2], dtype=float)
    if len(path) and np.hypot(*(path[-1] - start)) < np.hypot(*(path[0] - start)):
        path = path[::-1]
    return np.vstack([start, path, goal])


def plot_montage(worlds_and_episodes: Sequence[tuple[int, Any, str]], *, robot_radius: float = 0.267,
                 root: Any = None) -> Any:
    """One panel per (world index, traced Episode, caption): the world, its reference path
    (dotted) and the robot's path."""
    from .plotting import _plt, plot_map

    plt = _plt()
    n = len(worlds_and_episodes)
    cols = min(3, max(1, n))
    rows = max(1, math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 5.6 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (i, ep, caption) in zip(axes.flat, worlds_and_episodes):
        w = barn.world(i, root)
        plot_map(w, [ep], ax=ax, robot_radius=robot_radius, title=f"world {i}: {caption}")
        ax.plot(*reference_line(w).T, ":", color="0.2", linewidth=1, label="reference path")
        ax.set_xlim(0, w.size[0])
        ax.set_ylim(0, w.size[1])
        ax.legend(loc="upper left", fontsize=6)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.tight_layout()
    return fig


def _markdown(result: Any, montage: list[tuple[int, str]] | None) -> str:
    o = result["options"]
    opts = ", ".join(f"{k}={v!r}" for k, v in sorted(o.items()))
    if montage is None:
        figures = f"no figures (`per_world.png`, `montage.png` were not written: {FIGURES_NEED})."
    else:
        figures = ("`per_world.png` (success, collision and timeout fractions and the metric against "
                   "world index), `montage.png` (paths on the easiest and hardest worlds: "
                   + ", ".join(f"{i} ({c})" for i, c in montage) + ").")
    lines = [
        f"# BARN: {result.get('controller', '?')}",
        "",
        f"{len(result['per_world'])} worlds x {result['runs_per_world']} runs (protocol seed "
        f"{result['seed']}), robot {result.get('robot')!r}, guidance {result.get('guidance')!r}; "
        f"episode options: {opts}. Wall time: {result['wall_time']:.1f} s running the episodes, "
        f"{result.get('load_time', 0.0):.1f} s reading the worlds.",
        "",
        result_table(result),
        "",
        SIMULATOR_NOTE,
        "",
        "Metric of a run: success x OT / clip(T, 2 OT, 8 OT), OT = the reference path's length / 2 m/s "
        "(at most 0.5). Avg Time is over successful runs (per world, then over the worlds with a "
        "success); the others are means over runs per world, then over worlds (docs/barn.md).",
        "",
        "Files: `per_world.csv` (means per world), `runs.csv` (every run), " + figures,
        "",
    ]
    return "\n".join(lines)


def result_table(result: Any) -> str:
    """The summary beside the published DWA row (labelled Gazebo + move_base)."""
    return result.to_markdown(baseline=True)


#: The files :func:`write_report` writes (the folder holds these and nothing else).
REPORT_FILES = ("report.md", "per_world.csv", "runs.csv", "per_world.png", "montage.png")
#: What the figures need, as the report and the CLI say it.
FIGURES_NEED = "they need matplotlib, an optional dependency: pip install 'iaofc[plot]'"


def can_plot() -> bool:
    """Whether matplotlib is installed (the report's figures need it; its data files do not)."""
    import importlib.util

    try:
        return importlib.util.find_spec("matplotlib") is not None
    except (ImportError, ValueError):  # a module set to None in sys.modules
        return False


def check_out(out: "str | Path") -> Path:
    """Refuse ``out`` before the protocol runs if the report cannot be written there
    (:func:`iaofc._io.check_report_dir`)."""
    from .._io import check_report_dir

    return check_report_dir(out, REPORT_FILES, "--out")


def write_report(result: Any, controller: Any, out: "str | Path", *, root: Any = None,
                 figures: bool | None = None) -> Path:
    """Write report.md, per_world.csv, runs.csv, per_world.png and montage.png into ``out``, as
    one set (:class:`iaofc._io.ReportSet`: an earlier report there is replaced whole, an
    interrupted one leaves it as it was). The data files are written first; ``figures``
    (default: whether matplotlib is installed) False writes the data files only. Returns the
    path of report.md."""
    from .._io import ReportSet

    if figures is None:
        figures = can_plot()
    with ReportSet(out, REPORT_FILES, option="--out") as tmp:
        atomic_write_text(tmp / "runs.csv", result.to_csv("run"))
        atomic_write_text(tmp / "per_world.csv", result.to_csv("world"))
        easy, hard = easiest_and_hardest(result)
        chosen = [(i, "easiest") for i in easy] + [(i, "hardest") for i in hard]
        atomic_write_text(tmp / "report.md", _markdown(result, chosen if figures else None))
        if figures:
            import matplotlib.pyplot as plt

            fig = plot_per_world(result)
            try:
                atomic_savefig(fig, tmp / "per_world.png")
            finally:
                plt.close(fig)
            eps = traced_runs(result, controller, [i for i, _ in chosen], root=root)
            fig = plot_montage([(i, e, f"{c}, {e.outcome}") for (i, c), e in zip(chosen, eps)],
                               robot_radius=float(result["options"].get("radius", 0.267)), root=root)
            try:
                atomic_savefig(fig, tmp / "montage.png")
            finally:
                plt.close(fig)
    return Path(out) / "report.md"
