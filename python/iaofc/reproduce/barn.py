"""``iaofc reproduce barn``: the paper's Table 1 controller tuned on BARN (docs/barn.md, "Tuning
on BARN").

IAO (and AO for comparison) tune the Table 1 controller on BARN's train worlds only, with the
protocol's episodes (:func:`iaofc.sim.barn.protocol_options`: the challenge's conditions, i.e. the
Jackal's body, drive and UST-10 laser, the costmap sensed from the laser, the clock from 0.1 m,
1 m success radius, 100 s) and the ``"barn"`` episode cost. Then
every controller (Table 1 untuned, type-1, DWA, APF, move_base, AO-tuned, IAO-tuned) runs the challenge's
test protocol on the 50 test worlds. The test worlds are never used for tuning or for choosing
options: :data:`OPTIONS` were chosen on train worlds (docs/barn.md says how).

Writes ``barn/iaofc_barn.fis`` (the IAO-tuned controller), ``barn/summary.csv`` (one row per
controller), ``barn/per_world.csv`` and ``barn/report.md`` (the summary beside the published DWA
row, labelled Gazebo + move_base).
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from .._io import atomic_write_json, atomic_write_text
from .report import Report, write_csv

#: Episode options on top of the protocol's conditions (barn.DEFAULT_ROBOT / DEFAULT_GUIDANCE:
#: the challenge's Jackal with its calibrated skid drift, the sensed costmap), chosen on train
#: worlds only (docs/barn.md, "Tuning on BARN"): the fuzzy inputs' sectors and range, the look-ahead
#: and the speed law (16 train worlds x 2 runs, v_max 1.0 / 1.5 / 2.0 x lookahead 0.8 / 1.5), the
#: safety shield (horizon 0.3 s, escape 0.2 s) and then v_max 2.0 (40 other train worlds x 2 runs
#: and the tuned controllers of both speeds compared on them).
OPTIONS: dict[str, Any] = {"v_max": 2.0, "ray_range": 5.0, "lookahead": 0.8, "slow_distance": 0.4,
                           "min_fraction": 0.0, "ray_angle_deg": 55.0,
                           "shield_horizon": 0.3, "shield_escape": 0.2}
#: The untuned baselines' options (Table 1, type-1, DWA, APF): the same without the tuned
#: controllers' choices (the shield and v_max 2.0, chosen for them), i.e. the options their rows
#: had before those choices.
BASELINE_OPTIONS: dict[str, Any] = {**{k: v for k, v in OPTIONS.items() if not k.startswith("shield_")},
                                    "v_max": 1.5}
#: The options the controllers are tuned with: the same as the tuned ones are reported with.
TUNING_OPTIONS: dict[str, Any] = dict(OPTIONS)


def report_options(name: str, tuned: Any = ()) -> dict[str, Any]:
    """The options controller ``name``'s row is reported with, here and in ``iaofc reproduce
    all``'s BARN table (so that the two give the same row): move_base with the challenge's
    parameters alone; a controller tuned by this run (``tuned``: its names) with
    :data:`OPTIONS`; a shipped tuned one with its own (``barn.tuned_options``; ``tuned_known_map``'s
    is the known map); the untuned ones (Table 1, type-1, DWA, APF) with :data:`BASELINE_OPTIONS`."""
    from ..sim import barn

    if name == "move_base":
        return {}
    if name in tuned:
        return dict(OPTIONS)
    if name in barn.TUNED_CONTROLLERS:
        return barn.tuned_options(name)
    return dict(BASELINE_OPTIONS)


#: Tuning episodes differ from the protocol's only by having no sensor noise (a third of the
#: cost of a step: tuning runs three times as many episodes in the same time); the test
#: protocol keeps its noise.
TUNE_OPTIONS: dict[str, Any] = {"noise_sigma": 0.0}
#: The controllers reported, in order (the tuned ones are added by the run).
BASELINES = ("table1", "type1", "dwa", "apf", "move_base")
METHODS = ("IAO", "AO")
#: The name the IAO-tuned controller is saved with (iaofc_barn.fis; the shipped one has it too).
TUNED_NAME = "IAO-tuned Table 1, BARN"


@dataclass(frozen=True)
class BarnProfile:
    name: str
    pop_size: int
    max_iter: int
    tune_worlds: int   # train worlds tuned on (every k-th of the 250)
    tune_runs: int     # sensor-noise seeds per tuning world
    test_runs: int     # runs per test world (the challenge: 10)
    radius: float = 0.25  # tune's search box around its start (fraction of each parameter's range)
    test_worlds: int = 50  # the first k test worlds (50: the protocol; fewer only for smoke tests)
    stages: int = 1       # stage s > 0 restarts from stage s - 1's controller on other train worlds
    # The controller stage 0 starts from (a registry name): Table 1, or the earlier Table 1 tuned
    # with the known map (itself tuned on train worlds only), whose MFs a small budget refines.
    start: str = "table1"


PROFILES = {
    "quick": BarnProfile("quick", pop_size=4, max_iter=2, tune_worlds=4, tune_runs=1, test_runs=1),
    "paper": BarnProfile("paper", pop_size=10, max_iter=8, tune_worlds=20, tune_runs=1, test_runs=10,
                         start="tuned_shield"),
}


def tuning_worlds(k: int, stage: int = 0) -> Any:
    """k train worlds spread over the difficulty range: every (250 // k)-th train world, from
    the first for stage 0 and from half a step further for stage 1 (so the stages' worlds differ)."""
    from ..sim import barn

    train = barn.worlds("train")
    step = max(1, len(train) // k)
    return train[(stage * max(1, step // 2)) % step::step][:k]


def tune_on_barn(method: str, profile: BarnProfile, progress: bool = True) -> list:
    """Tune the Table 1 controller on :func:`tuning_worlds` with the protocol's episodes (no
    noise, :data:`TUNE_OPTIONS`) and the ``"barn"`` cost, in ``profile.stages`` stages (stage 0
    starts from ``profile.start``, stage s from stage s - 1's controller, on
    ``tuning_worlds(k, s)``, seed s); returns the stages' TuneResults (the last one's controller
    is the tuned one)."""
    import iaofc
    from .._controllers import SYSTEM_PRESETS
    from ..sim import barn

    kw = barn.protocol_options(**{**TUNING_OPTIONS, **TUNE_OPTIONS})
    start, out = SYSTEM_PRESETS[profile.start].build(), []
    for stage in range(profile.stages):
        r = iaofc.tune(start, tuning_worlds(profile.tune_worlds, stage), method=method,
                       pop_size=profile.pop_size, max_iter=profile.max_iter, seed=stage,
                       progress=progress, episode_seeds=profile.tune_runs, search_radius=profile.radius,
                       cost="barn", **kw)
        out.append(r)
        start = r.controller
    return out


def run(out: str | Path, profile: str | BarnProfile = "quick", progress: bool = True) -> Path:
    """Run the part into ``out`` (the ``barn`` folder); returns its report.md."""
    from ..sim import barn
    from ..sim.barn import SUMMARY_KEYS, PUBLISHED_DWA

    p = PROFILES[profile] if isinstance(profile, str) else profile
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    tuned: dict[str, Any] = {}
    tune_rows = []
    for method in METHODS:
        stages = tune_on_barn(method, p, progress)
        r = stages[-1]
        tuned[f"{method}-tuned"] = r.controller
        for k, rs in enumerate(stages):
            tune_rows.append([method, k, ", ".join(map(str, tuning_worlds(p.tune_worlds, k).indices)),
                              rs.initial_cost, rs.cost, rs.nfev, round(rs.wall_time, 1)])
        if method == "IAO":
            # Named by what it is (a result shows the controller's name), not after its start.
            named = r.controller.copy()
            named.name = TUNED_NAME
            atomic_write_text(out / "iaofc_barn.fis", named.to_fis())
            atomic_write_json(out / "options.json", OPTIONS)
    t_tune = time.perf_counter() - t0

    controllers: list[tuple[str, Any]] = [(n, barn.controller(n)) for n in BASELINES]
    controllers += list(tuned.items())
    results = []
    for name, c in controllers:
        # move_base runs with the challenge's parameters only (its own speed limits and costmap)
        res = barn.evaluate(c, barn.worlds("test")[:p.test_worlds], runs=p.test_runs, seed=0,
                            progress=progress, **report_options(name, tuned))
        results.append((name, res))
    t_total = time.perf_counter() - t0

    headers = ["controller", "simulator", *SUMMARY_KEYS, "wall_time_s"]
    rows = [[name, "iaofc (kinematic 2-D)", *[res.summary[k] for k in SUMMARY_KEYS], round(res.wall_time, 1)]
            for name, res in results]
    rows.append(["DWA (published)", "Gazebo + move_base", *[PUBLISHED_DWA[k] for k in SUMMARY_KEYS], None])
    write_csv(out / "summary.csv", headers, rows)
    pw_headers = ["controller", "world", "success", "collision", "timeout", "time", "metric"]
    write_csv(out / "per_world.csv", pw_headers,
              [[name, w["world"], w["success"], w["collision"], w["timeout"], w["time"], w["metric"]]
               for name, res in results for w in res.per_world])

    rep = Report(out / "report.md", "BARN: the Table 1 controller tuned on the train worlds")
    rep.text(f"Profile `{p.name}` ({', '.join(f'{k} {v}' for k, v in asdict(p).items() if k != 'name')}). "
             f"Tuned on {p.tune_worlds} train worlds per stage ({p.stages} stage(s), worlds below) "
             f"with the `barn` cost; reported on {p.test_worlds} test worlds x {p.test_runs} run(s) with "
             f"`barn.evaluate`'s defaults, the challenge's conditions ({barn.conditions(barn.protocol_options(**OPTIONS))}), "
             f"the tuned controllers with {OPTIONS}, the untuned fuzzy ones, DWA and APF with {BASELINE_OPTIONS}, "
             "move_base with the challenge's parameters alone. "
             f"Tuning {t_tune:.0f} s, total {t_total:.0f} s.")
    rep.heading("Test worlds")
    rep.table("summary_table", headers, rows,
              caption="Every controller on the 50 test worlds; the published row ran in Gazebo with "
                      "wheel dynamics, which this kinematic 2-D simulator does not have (docs/barn.md).")
    rep.heading("Tuning (train worlds only)")
    rep.table("tuning", ["method", "stage", "train worlds", "initial cost", "tuned cost", "evaluations", "wall time s"],
              tune_rows)
    rep.link(out / "iaofc_barn.fis", "the IAO-tuned controller (iaofc_barn.fis)")
    # A path relative to this folder: the report is written in a temporary folder, then moved.
    rep.text("Its test row again, from the files (in this folder): `iaofc barn --controller iaofc_barn.fis" +
             "".join(f" --set {k}={v}" for k, v in OPTIONS.items()) + "` (the options are also in options.json).")
    rep.link(out / "per_world.csv", "per-world means of every controller")
    return rep.write()
