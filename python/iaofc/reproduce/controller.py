"""The paper-controller report: Table 1 and Table 7 controllers on representative situations,
their MF figures (like the paper's Figures 6 and 15) and an output-aggregation figure.

``run(out_dir)`` does the work and returns the files written (the CLI and
``examples/paper_controller.py`` call it). Formerly ``iaofc.fuzzy.report`` (a deprecated alias).
"""
from __future__ import annotations

import os
from pathlib import Path

from .._io import atomic_savefig, atomic_write_text
from ..fuzzy.system import FuzzySystem, paper_controller

__all__ = ["SITUATIONS", "situation_table", "run"]

#: (description, DistanceFront, DistanceFrontLeft, DistanceFrontRight, AngleGoal, Turn, DistanceGoal)
SITUATIONS: list[tuple[str, float, float, float, float, float, float]] = [
    ("open space, goal ahead, far", 1.0, 1.0, 1.0, 0.0, 0.0, 0.8),
    ("open space, goal ahead, near", 1.0, 1.0, 1.0, 0.0, 0.0, 0.05),
    ("goal 45 deg to the left, near", 1.0, 1.0, 1.0, -0.25, 0.0, 0.05),
    ("goal 45 deg to the right, near", 1.0, 1.0, 1.0, 0.25, 0.0, 0.05),
    ("goal behind on the left, mid", 1.0, 1.0, 1.0, -0.6, 0.0, 0.2),
    ("obstacle close on the left", 1.0, 0.03, 1.0, 0.0, 0.0, 0.5),
    ("obstacle close on the right", 1.0, 1.0, 0.03, 0.0, 0.0, 0.5),
    ("obstacle ahead, turn left", 0.02, 1.0, 1.0, 0.0, -1.0, 0.5),
    ("obstacle ahead, turn right", 0.02, 1.0, 1.0, 0.0, 1.0, 0.5),
]


def situation_table(controllers: dict[str, FuzzySystem]) -> str:
    """A plain-text table of Steer ([y_l, y_r]) per situation and controller."""
    head = f"{'situation':34s} {'DF':>5s} {'DLF':>5s} {'DRF':>5s} {'AG':>6s} {'Turn':>5s} {'DG':>5s}"
    for name in controllers:
        head += f" | {name + ' steer [y_l, y_r]':>30s}"
    lines = [head, "-" * len(head)]
    for desc, *x in SITUATIONS:
        row = f"{desc:34s} " + " ".join(f"{v:{w}.2f}" for v, w in zip(x, (5, 5, 5, 6, 5, 5)))
        for sys in controllers.values():
            y, yl, yr = sys.evaluate(x, interval=True)
            cell = f"{y:+.3f} [{yl:+.3f}, {yr:+.3f}]"
            row += f" | {cell:>30s}"
        lines.append(row)
    return "\n".join(lines) + "\n"


def run(out_dir: str | os.PathLike = "results/fuzzy", *, verbose: bool = True) -> list[Path]:
    """Evaluate both presets, print the table and write the figures; returns the paths written."""
    from ..fuzzy.plotting import plot_membership, plot_output

    out = Path(out_dir)
    t1, t7 = paper_controller(1), paper_controller(7)
    controllers = {"Table 1": t1, "Table 7": t7}
    table = situation_table(controllers)
    if verbose:
        print(table, end="")
    paths = [atomic_write_text(out / "situations.txt", table)]
    for tag, sys, fig_no in (("table1", t1, 6), ("table7", t7, 15)):
        fig = plot_membership(sys, title=f"{sys.name}: membership functions (cf. paper Figure {fig_no})")
        paths.append(atomic_savefig(fig, out / f"membership_{tag}.png"))
    desc, *x = SITUATIONS[2]
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 3.6), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, sys in zip(axes, (t1, t7)):
        plot_output(sys, x, ax=ax)
    fig.suptitle(f"Aggregated Steer output set: {desc}")
    paths.append(atomic_savefig(fig, out / "output_aggregation.png"))
    if verbose:
        for p in paths:
            print(f"wrote {p}")
    return paths
