"""The simulator's example report: the paper's Table 1 and Table 7 controllers, the type-1
version of Table 1, and the DWA / APF baselines on the built-in maps, as pictures (paper
Figs 16-19 style), a GIF and a metrics table. Used by examples/navigate_*.py and the CLI.
Formerly ``iaofc.sim.report`` (a deprecated alias)."""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any, Callable

from .._io import atomic_savefig, atomic_write_json, atomic_write_text
from ..sim.controllers import APF, DWA, FuzzyController
from ..sim.episode import Episode, run_episode
from ..sim.maps import load_map

__all__ = ["default_controllers", "run_static", "run_dynamic", "run"]


def default_controllers() -> dict[str, Any]:
    """Label -> controller: IT2 Table 1, IT2 Table 7 (as printed), type-1 Table 1, DWA, APF."""
    from ..fuzzy import paper_controller

    t1 = paper_controller(1)
    return {
        "IT2 Table 1": t1,
        "IT2 Table 7": paper_controller(7),
        "T1 Table 1": FuzzyController(t1, type1=True),
        "DWA": DWA(),
        "APF": APF(),
    }


def _episodes(map_name: str, controllers: dict[str, Any]) -> dict[str, Episode]:
    return {label: run_episode(map_name, c, trace=True) for label, c in controllers.items()}


def _metrics_rows(map_name: str, eps: dict[str, Episode]) -> list[dict]:
    rows = []
    for label, e in eps.items():
        m = e.metrics()
        m["label"] = label
        rows.append(m)
    return rows


def _write_metrics(out: Path, stem: str, rows: list[dict]) -> list[Path]:
    cols = ["map", "label", "controller", "outcome", "steps", "time", "path_length", "cost", "min_clearance",
            "mean_clearance", "heading_smoothness", "omega_smoothness", "compute_time_per_step", "final_distance"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore")
    w.writeheader()
    for r in rows:
        # 12 significant digits: no arithmetic noise (42.300000000000004) in the file
        w.writerow({k: f"{v:.12g}" if isinstance(v, float) and math.isfinite(v) else v
                    for k, v in r.items()})
    return [atomic_write_text(out / f"{stem}.csv", buf.getvalue()), atomic_write_json(out / f"{stem}.json", rows)]


def failure_note(eps: dict[str, Any]) -> str:
    """A caption's note on the episodes that did not reach the goal, e.g. the paper's own
    Table 1 controller colliding on static-complex: said in words, not left to the legend."""
    failed = [f"{label}: {ep.outcome} after {ep.time:.0f} s" for label, ep in eps.items()
              if ep.outcome != "goal"]
    if not failed:
        return ""
    # One failure per line: a single line is wider than the map (the figure grew to fit it).
    return "\n" + "\n".join(["did not reach the goal:", *failed])


def _plots_for(out: Path, map_name: str, eps: dict[str, Episode], trace_label: str) -> list[Path]:
    import matplotlib.pyplot as plt

    from ..sim.plotting import plot_map, plot_trace

    m = load_map(map_name)
    files = []
    fig = plot_map(m, list(eps.values()), list(eps.keys()),
                   title=f"{map_name}: paths" + failure_note(eps))
    files.append(atomic_savefig(fig, out / f"{map_name}_paths.png"))
    plt.close(fig)
    fig = plot_trace(eps[trace_label], title=f"{trace_label} on {map_name}: controller variables per step")
    files.append(atomic_savefig(fig, out / f"{map_name}_trace.png"))
    plt.close(fig)
    return files


def run_static(out_dir: str | Path, controllers: dict[str, Any] | None = None,
               progress: Callable[[str], None] | None = None) -> list[Path]:
    """static-simple and static-complex: paths of every controller, the Table 1 controller's
    variables per step, metrics.csv/json. Returns the files written."""
    out = Path(out_dir)
    controllers = controllers or default_controllers()
    files, rows = [], []
    for name in ("static-simple", "static-complex"):
        if progress:
            progress(name)
        eps = _episodes(name, controllers)
        rows += _metrics_rows(name, eps)
        files += _plots_for(out, name, eps, next(iter(controllers)))
    files += _write_metrics(out, "static_metrics", rows)
    return files


def run_dynamic(out_dir: str | Path, controllers: dict[str, Any] | None = None,
                progress: Callable[[str], None] | None = None, gif: bool = True) -> list[Path]:
    """The dynamic map: paths with the car's track, who-was-where marks, the Table 1
    controller's variables per step, a GIF of its episode, metrics. Returns the files written."""
    import matplotlib.pyplot as plt

    from ..sim.plotting import animate_episode, plot_dynamic_track

    out = Path(out_dir)
    controllers = controllers or default_controllers()
    if progress:
        progress("dynamic")
    eps = _episodes("dynamic", controllers)
    first = next(iter(controllers))
    files = _plots_for(out, "dynamic", eps, first)
    fig = plot_dynamic_track("dynamic", eps[first], title=f"{first} on dynamic: robot and car every 2 s")
    files.append(atomic_savefig(fig, out / "dynamic_track.png"))
    plt.close(fig)
    if gif:
        files.append(animate_episode("dynamic", eps[first], out / "dynamic_episode.gif", max_frames=120))
    files += _write_metrics(out, "dynamic_metrics", _metrics_rows("dynamic", eps))
    return files


def run(out_dir: str | Path = "results/sim", controllers: dict[str, Any] | None = None,
        progress: bool | Callable[[str], None] | None = None) -> list[Path]:
    """Static and dynamic reports into ``out_dir``; returns the list of files written.

    ``progress``: a callable told the name of each map as it starts, or True to print it."""
    progress = progress_callback(progress)
    return run_static(out_dir, controllers, progress) + run_dynamic(out_dir, controllers, progress)


def progress_callback(progress: bool | Callable[[str], None] | None) -> Callable[[str], None] | None:
    """The per-map progress hook for ``progress``: itself if callable, a printer for True
    (what ``iaofc reproduce`` passes), None otherwise."""
    if callable(progress):
        return progress
    if progress:
        return lambda name: print(f"sim: {name}", flush=True)
    return None
