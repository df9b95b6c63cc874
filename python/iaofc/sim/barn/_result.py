"""The protocol's result: :class:`BarnResult` (runs, per-world means, summary, Markdown, CSV)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

#: The challenge's published baseline: ROS move_base + DWA in Gazebo, 50 test worlds x 10 runs.
#: Its metric was computed with the earlier clip at 4 OT ("Avg Metric 4OT"); under today's
#: run.py (2 OT, "Avg Metric") it was never published, so that cell is NaN ("n/a").
PUBLISHED_DWA: dict = {"Avg Time": 33.47, "Avg Metric": math.nan, "Avg Metric 4OT": 0.1693,
                       "Avg Success": 0.88, "Avg Collision": 0.048, "Avg Timeout": 0.072}

_RUN_FIELDS = ("world", "run", "seed", "outcome", "time", "metric", "metric_4ot", "path_length",
               "min_clearance", "optimal_time", "steps")
_WORLD_FIELDS = ("world", "runs", "success", "collision", "timeout", "time", "metric", "metric_4ot",
                 "path_length", "min_clearance", "optimal_time")
#: "Avg Metric": run.py's metric (clip at 2 OT, best 0.5); "Avg Metric 4OT": the published row's
#: formula (clip at 4 OT, best 0.25). Both are reported beside any comparison with a published row.
SUMMARY_KEYS = ("Avg Time", "Avg Metric", "Avg Metric 4OT", "Avg Success", "Avg Collision", "Avg Timeout")


def summarise(per_world: list[dict]) -> dict:
    """The summary of per-world rows: the means over worlds (Avg Time over the worlds with a
    success)."""
    times = [p["time"] for p in per_world if not math.isnan(p["time"])]
    return {
        "Avg Time": float(np.mean(times)) if times else math.nan,
        "Avg Metric": float(np.mean([p["metric"] for p in per_world])),
        "Avg Metric 4OT": float(np.mean([p.get("metric_4ot", math.nan) for p in per_world])),
        "Avg Success": float(np.mean([p["success"] for p in per_world])),
        "Avg Collision": float(np.mean([p["collision"] for p in per_world])),
        "Avg Timeout": float(np.mean([p["timeout"] for p in per_world])),
    }


class BarnResult(dict):
    """The protocol's result (a dict with attribute access, like scipy's OptimizeResult).

    ``runs``: one dict per run (world, run, seed, outcome, time, metric (clip at 2 OT),
    metric_4ot (clip at 4 OT, the published row's formula), path_length, min_clearance,
    optimal_time, steps); ``per_world``: per world the means over its runs (time over
    successful runs, NaN if none); ``summary``: the means over worlds (Avg Time over the worlds
    with a success); ``controller``, ``worlds``, ``options`` (the keywords run_batch got, so a
    run can be replayed: ``run_batch(world, controller, [run_seeds[r]], **options)``),
    ``run_seeds``, ``seed``, ``runs_per_world``, ``robot``, ``guidance``, ``wall_time`` (seconds
    running the episodes) and ``load_time`` (seconds reading worlds not yet cached).
    """

    #: The columns of ``to_csv(per="run")``.
    run_fields: tuple[str, ...] = _RUN_FIELDS

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    @classmethod
    def from_runs(cls, runs: list[dict], **meta: Any) -> "BarnResult":
        """Per-world means and the summary of run rows (world, outcome, time, metric, ...)."""
        order: list[int] = []
        by_world: dict[int, list[dict]] = {}
        for r in runs:
            if r["world"] not in by_world:
                order.append(r["world"])
                by_world[r["world"]] = []
            by_world[r["world"]].append(r)
        per_world = []
        for w in order:
            rs = by_world[w]
            ok = [r for r in rs if r["outcome"] == "goal"]
            per_world.append({
                "world": w, "runs": len(rs),
                "success": len(ok) / len(rs),
                "collision": sum(r["outcome"] == "collision" for r in rs) / len(rs),
                "timeout": sum(r["outcome"] == "timeout" for r in rs) / len(rs),
                "time": float(np.mean([r["time"] for r in ok])) if ok else math.nan,
                "metric": float(np.mean([r["metric"] for r in rs])),
                "metric_4ot": float(np.mean([r.get("metric_4ot", math.nan) for r in rs])),
                "path_length": float(np.mean([r["path_length"] for r in rs])),
                "min_clearance": float(np.nanmean([r["min_clearance"] for r in rs]))
                if any(not math.isnan(r["min_clearance"]) for r in rs) else math.nan,
                "optimal_time": rs[0]["optimal_time"],
            })
        return cls(runs=runs, per_world=per_world, summary=summarise(per_world), worlds=order, **meta)

    def to_markdown(self, baseline: bool = True) -> str:
        """The summary as a Markdown table (with the published DWA row when ``baseline``), after
        the one line of the conditions it ran under (:func:`conditions`)."""
        head = "| controller | simulator | " + " | ".join(SUMMARY_KEYS) + " |"
        lines = [head, "|" + "---|" * (len(SUMMARY_KEYS) + 2)]
        s = self["summary"]
        lines.append(f"| {self.get('controller', '?')} | iaofc (kinematic 2-D) | "
                     + " | ".join(_fmt(s[k], k) for k in SUMMARY_KEYS) + " |")
        if baseline:
            lines.append("| DWA (published) | Gazebo + move_base | "
                         + " | ".join(_fmt(PUBLISHED_DWA[k], k) for k in SUMMARY_KEYS) + " |")
        return f"Conditions: {self.conditions}\n\n" + "\n".join(lines) + "\n"

    @property
    def conditions(self) -> str:
        """One line: the robot, body, drive, sensor, guidance and clock the runs had."""
        o = self.get("options")
        return conditions(o) if o else "not recorded (a result built from rows alone)"

    def to_csv(self, per: str = "world") -> str:
        """CSV text: ``per="world"`` one row per world (means), ``"run"`` one row per run."""
        if per not in ("world", "run"):
            raise ValueError(f"per: expected 'world' or 'run', got {per!r}")
        fields, rows = (_WORLD_FIELDS, self["per_world"]) if per == "world" else (self.run_fields, self["runs"])
        out = [",".join(fields)]
        for r in rows:
            out.append(",".join(_csv(r.get(f, math.nan)) for f in fields))  # rows from before metric_4ot
        return "\n".join(out) + "\n"

    def __repr__(self) -> str:
        s = self["summary"]
        return (f"{type(self).__name__}({self.get('controller', '?')!r}, {len(self['per_world'])} worlds x "
                f"{len(self['runs']) // max(1, len(self['per_world']))} runs: "
                + ", ".join(f"{k} {_fmt(s[k], k)}" for k in SUMMARY_KEYS) + ")")


def _fmt(v: float, key: str) -> str:
    if isinstance(v, float) and math.isnan(v):
        return "n/a"
    return f"{v:.2f}" if key == "Avg Time" else f"{v:.4f}"


def _csv(v: Any) -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def conditions(options: dict) -> str:
    """One line naming the conditions of a protocol's episode options: the robot preset, its
    body, drive, sensor and noise, the guidance ("known map" for guidance="path": the true
    map's planner, which the challenge's robot does not have) and the clock."""
    from ..episode import episode_options

    o = episode_options(0, **options)
    r = o.robot
    body = "chassis + wheels" if r.footprint == "jackal" else f"disc r={r.radius:g} m"
    drive = (f"|v|<={r.v_max:g} m/s, |w|<={r.omega_max:g} rad/s"
             + (", reverse" if r.reverse else "")
             + (f", lag {r.tau_v:g}/{r.tau_omega:g} s, latency {r.latency}, slip {r.slip:g}"
                if (r.tau_v, r.tau_omega, r.latency, r.slip) != (0, 0, 0, 1) else ", ideal drive")
             + (f", ICR {r.icr_offset:g} m ahead" if r.icr_offset else "")
             + (f", drift sd {r.drift_sigma:g}|w|" if r.drift_sigma else ""))
    hz = 1.0 / r.dt
    sensor = (f"laser {r.laser.beams} beams {r.laser.fov_deg:g} deg"
              + (f" at {r.sensor_hz:g} Hz" if r.sensor_hz > 0 else f" at {hz:g} Hz")
              if r.laser.beams > 0 else "three rays")
    sensor += f", noise {o.noise.sigma * r.ray_range * 1000:g} mm"
    g = options.get("guidance", "goal")
    guidance = {"path": "KNOWN MAP (true map's path, planned once)",
                "costmap": f"costmap sensed from the laser, replanned at {_replan_hz(o):g} Hz",
                "goal": "goal direction only"}.get(g, str(g))
    clock = f"clock from {o.clock_distance:g} m" if o.clock_distance > 0 else "clock from t=0"
    return (f"robot {options.get('robot', 'paper')} ({body}; {drive}); {sensor}; control {hz:g} Hz; "
            f"guidance: {guidance}; {clock}")


def _replan_hz(o: Any) -> float:
    from ..._core import sim as _sim

    return float(o.replan_hz) if not math.isnan(o.replan_hz) else float(_sim.DEFAULT_REPLAN_HZ)
