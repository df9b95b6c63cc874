"""``iaofc reproduce all``'s BARN part: the shipped controllers on the challenge's test protocol
(no tuning: ``iaofc reproduce barn`` tunes), so that the report carries the BARN table.

Every controller runs under the challenge's conditions (``barn.evaluate``'s defaults: the
Jackal's body, drive and laser, the costmap sensed from the laser, the clock from 0.1 m) with
the options ``iaofc reproduce barn`` reports it with (``reproduce.barn.report_options``): a
tuned one with its own (``tuned``'s turn the safety shield on), the untuned ones with
``BASELINE_OPTIONS``, move_base with the challenge's parameters alone, so that a row here is
that command's row on the same worlds. ``tuned_known_map`` is run with the true map's path, as
it was tuned, and its row is labelled *known map*. Writes ``table.csv``, ``per_world.csv``,
``summary.json`` and ``report.md``.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from .._io import atomic_write_json
from .report import Report, write_csv

#: The controllers of the table, in order (move_base when the registry has it).
CONTROLLERS = ("tuned", "move_base", "table1", "type1", "dwa", "apf", "tuned_known_map")
#: (test worlds, runs per world): the challenge's 50 x 10 with the paper profile; with quick (a
#: smoke test of the part, about a minute) the first 10 test worlds once.
BUDGET = {"quick": (10, 1), "paper": (50, 10)}


def _controllers() -> list[str]:
    from ..sim.controllers import CONTROLLERS as registry

    return [n for n in CONTROLLERS if n in registry]


def run(out: str | Path, profile: str = "quick", progress: bool = True) -> Path:
    """Run the part into ``out``; returns its report.md."""
    from ..sim import barn
    from ..sim.barn import PUBLISHED_DWA, SUMMARY_KEYS
    from .barn import report_options

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_worlds, runs = BUDGET[profile]
    t0 = time.perf_counter()
    results = []
    for name in _controllers():
        res = barn.evaluate(barn.controller(name), barn.worlds("test")[:n_worlds], runs=runs, seed=0,
                            progress=progress, **report_options(name))
        results.append((name, res))
    headers = ["controller", "conditions", *SUMMARY_KEYS, "wall_time_s"]
    rows = [[name, "KNOWN MAP" if res.options.get("guidance") == "path" else "challenge",
             *[res.summary[k] for k in SUMMARY_KEYS], round(res.wall_time, 1)] for name, res in results]
    rows.append(["move_base DWA (published)", "Gazebo", *[PUBLISHED_DWA[k] for k in SUMMARY_KEYS], None])
    write_csv(out / "table.csv", headers, rows)
    write_csv(out / "per_world.csv", ["controller", "world", "success", "collision", "timeout", "time", "metric",
                                      "metric_4ot"],
              [[name, w["world"], w["success"], w["collision"], w["timeout"], w["time"], w["metric"],
                w["metric_4ot"]] for name, res in results for w in res.per_world])
    atomic_write_json(out / "summary.json", {
        "runs": runs, "worlds": n_worlds,
        "conditions": {name: res.conditions for name, res in results},
        "summary": {name: res.summary for name, res in results}})
    rep = Report(out / "report.md", "BARN: the shipped controllers on the test worlds")
    challenge = next((res.conditions for _, res in results if res.options.get("guidance") != "path"), "")
    rep.text(f"{n_worlds} test worlds x {runs} run(s) (profile `{profile}`; the challenge's protocol is 50 x 10), "
             f"{time.perf_counter() - t0:.0f} s. Conditions: {challenge}. A tuned controller runs with its own "
             "options (`barn.tuned_options`), the untuned ones with `reproduce.barn.BASELINE_OPTIONS`, "
             "move_base with the challenge's parameters alone (the options of `iaofc reproduce barn`'s "
             "rows). `tuned_known_map` is the earlier controller tuned with the true "
             "map's path, and runs with it: **known map**, not comparable with the published row.")
    rep.table("barn_table", headers, rows,
              caption="Avg Metric: run.py's metric (clip at 2 OT); Avg Metric 4OT: the published row's formula "
                      "(clip at 4 OT). The published row ran in Gazebo with wheel dynamics, which this "
                      "kinematic 2-D simulator does not have (docs/barn.md).")
    rep.link(out / "per_world.csv", "per-world means of every controller")
    return rep.write()


def summary_row(s: dict[str, Any]) -> list[str]:
    """The row of ``iaofc reproduce all``'s summary: the tuned controller's and the others' scores."""
    summ = s["summary"]
    ours = "; ".join(f"{n}: success {v['Avg Success']:.2f}, metric {v['Avg Metric']:.3f} (4OT "
                     f"{v['Avg Metric 4OT']:.3f})" + (" KNOWN MAP" if n == "tuned_known_map" else "")
                     for n, v in summ.items())
    return [f"BARN test worlds, the challenge's conditions ({s['worlds']} x {s['runs']})", "– (beyond the paper)",
            "move_base DWA published (Gazebo): success 0.88, metric 4OT 0.1693", ours, "–"]
