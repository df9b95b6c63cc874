"""``iaofc reproduce dynabarn``: the paper's dynamic comparison on DynaBARN (docs/dynabarn.md,
"Tuning and the paper's comparison").

IAO and AO tune the Table 1 controller on generated DynaBARN-like train worlds
(:func:`iaofc.sim.dynabarn.train_worlds`; DynaBARN has no train split and its 60 worlds are never
tuned on) with the protocol's episodes (the challenge's Jackal and laser, the sensed costmap, 1 m success radius,
100 s; no sensor noise while tuning, each episode's obstacle phase drawn from its seed) and the
``"barn"`` episode cost. Then every controller (Table 1, type-1, IAO-tuned, AO-tuned, APF, DWA,
and ``move_base`` when the controller registry has it) runs DynaBARN's protocol on the 60 worlds,
and the Wilcoxon signed-rank test over worlds says whether IAO's controller beats AO's there (the
paper's dynamic claim), on the per-world mean metric.

Writes into its folder: ``report.md``, ``summary.csv`` (every controller overall and per
difficulty), ``per_world.csv``, ``tuning.csv``, ``wilcoxon.json``, ``summary.json`` and the two
tuned controllers (``iao_dynabarn.fis``, ``ao_dynabarn.fis``).
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._io import atomic_write_json, atomic_write_text
from .barn import BASELINE_OPTIONS as OPTIONS
from .report import Report, write_csv

# OPTIONS (episode options on top of the protocol's, for every controller) are `iaofc reproduce
# barn`'s for its untuned controllers (v_max 1.5, no shield), chosen on BARN's train worlds
# (docs/barn.md); none was chosen on DynaBARN's 60 worlds.

#: Tuning episodes have no sensor noise (as on BARN); the test protocol keeps the protocol's.
TUNE_OPTIONS: dict[str, Any] = {"noise_sigma": 0.0}
METHODS = ("IAO", "AO")
#: The controllers reported, in order ("IAO-tuned" / "AO-tuned" are the tuned ones; the rest are
#: registry names; ``move_base`` joins when :data:`iaofc.sim.controllers.CONTROLLERS` has it).
ORDER = ("table1", "type1", "IAO-tuned", "AO-tuned", "apf", "dwa")
OPTIONAL = ("move_base",)
#: The claim is tested on this per-world figure.
CLAIM_FIELD = "metric"
ALPHA = 0.05


@dataclass(frozen=True)
class DynaBarnProfile:
    name: str
    pop_size: int
    max_iter: int
    tune_worlds: int   # generated train worlds tuned on (difficulties in turn)
    tune_runs: int     # episode seeds per train world (each its own phase)
    test_runs: int     # runs per DynaBARN world (the protocol: 10)
    radius: float = 0.25  # tune's search box around its start (fraction of each parameter's range)
    test_worlds: Any = "all"  # the 60 worlds; fewer only for smoke tests


PROFILES = {
    "quick": DynaBarnProfile("quick", pop_size=4, max_iter=2, tune_worlds=6, tune_runs=1, test_runs=1),
    "paper": DynaBarnProfile("paper", pop_size=6, max_iter=6, tune_worlds=30, tune_runs=1, test_runs=10),
}
#: The paper profile's measured duration (docs/dynabarn.md).
PAPER_TIME = ("population 6 x 6 iterations on 30 train worlds, costmap guidance: 4729 s wall, 2286 "
              "CPU-s on 2 shared cores at load 4-11 (2026-12-24; tuning 4027 s at load ~10); about 20 min "
              "on 2 quiet cores, docs/dynabarn.md")


def controller_names() -> list[str]:
    """The controllers this part reports, in order: :data:`ORDER`, then those of
    :data:`OPTIONAL` that the controller registry has (the others are skipped with a note)."""
    from ..sim.controllers import CONTROLLERS

    return [*ORDER, *(n for n in OPTIONAL if n in CONTROLLERS)]


def conditions() -> tuple[Any, Any]:
    """(robot, guidance) of every episode of this part, tuning and test alike:
    :func:`iaofc.sim.dynabarn.evaluate`'s defaults, which are BARN's (the challenge's conditions)."""
    import inspect

    from ..sim import barn

    defaults = inspect.signature(barn.evaluate).parameters  # dynabarn.evaluate takes BARN's
    return defaults["robot"].default, defaults["guidance"].default


def tune_on_dynabarn(method: str, profile: DynaBarnProfile, progress: bool = True) -> Any:
    """Tune the Table 1 controller with ``method`` on ``profile.tune_worlds`` generated train
    worlds with the protocol's episodes (no noise) and the ``"barn"`` cost; returns the TuneResult."""
    import iaofc
    from ..fuzzy import paper_controller
    from ..sim import barn, dynabarn

    robot, guidance = conditions()
    kw = barn.protocol_options(robot, guidance, **{**OPTIONS, **TUNE_OPTIONS})
    return iaofc.tune(paper_controller(1), dynabarn.train_worlds(profile.tune_worlds, seed=0), method=method,
                      pop_size=profile.pop_size, max_iter=profile.max_iter, seed=0, progress=progress,
                      episode_seeds=profile.tune_runs, search_radius=profile.radius, cost="barn", **kw)


def wilcoxon_over_worlds(a: Sequence[float], b: Sequence[float], alpha: float = ALPHA) -> dict:
    """The Wilcoxon signed-rank test of paired per-world figures a (IAO's) and b (AO's):
    two-sided and one-sided (a greater) p-values, the statistic, the worlds where a is higher /
    equal / lower, and the verdict: ``"a better"`` when the one-sided p < alpha, ``"b better"``
    when the opposite one-sided p < alpha, else ``"no significant difference"``. Zero
    differences are dropped (scipy's ``zero_method="wilcox"``); with none left the test is not
    defined and the verdict is "no difference"."""
    from scipy.stats import wilcoxon

    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or x.size == 0:
        raise ValueError(f"wilcoxon_over_worlds: two equal-length 1-D sequences, got {x.shape} and {y.shape}")
    d = x - y
    out = {"n": int(x.size), "higher": int(np.sum(d > 0)), "equal": int(np.sum(d == 0)),
           "lower": int(np.sum(d < 0)), "mean_a": float(x.mean()), "mean_b": float(y.mean()),
           "mean_difference": float(d.mean()), "alpha": alpha}
    if not np.any(d != 0):
        return {**out, "statistic": math.nan, "pvalue": 1.0, "pvalue_greater": 1.0, "pvalue_less": 1.0,
                "verdict": "no difference"}
    two = wilcoxon(x, y, zero_method="wilcox", alternative="two-sided")
    greater = wilcoxon(x, y, zero_method="wilcox", alternative="greater")
    less = wilcoxon(x, y, zero_method="wilcox", alternative="less")
    verdict = ("a better" if greater.pvalue < alpha else
               "b better" if less.pvalue < alpha else "no significant difference")
    return {**out, "statistic": float(two.statistic), "pvalue": float(two.pvalue),
            "pvalue_greater": float(greater.pvalue), "pvalue_less": float(less.pvalue), "verdict": verdict}


def _claim_text(w: dict) -> str:
    v = {"a better": "**yes**: IAO's controller beats AO's", "b better": "**no**: AO's controller beats IAO's",
         "no significant difference": "**no**: no significant difference between them",
         "no difference": "**no**: they score the same on every world"}[w["verdict"]]
    p = "n/a" if math.isnan(w["statistic"]) else f"{w['pvalue']:.3g}"
    pg = "n/a" if math.isnan(w["statistic"]) else f"{w['pvalue_greater']:.3g}"
    return (f"Does IAO's tuned controller beat AO's on DynaBARN (the paper's dynamic claim)? {v} "
            f"(Wilcoxon signed-rank test over the {w['n']} worlds on the per-world mean metric, "
            f"alpha {w['alpha']}: two-sided p = {p}, one-sided p (IAO greater) = {pg}; IAO higher on "
            f"{w['higher']} worlds, equal on {w['equal']}, lower on {w['lower']}; mean metric IAO "
            f"{w['mean_a']:.4f}, AO {w['mean_b']:.4f}).")


def run(out: str | Path, profile: str | DynaBarnProfile = "quick", progress: bool = True) -> Path:
    """Run the part into ``out`` (the ``dynabarn`` folder); returns its report.md."""
    from ..sim import barn, dynabarn
    from ..sim.barn import SUMMARY_KEYS

    p = PROFILES[profile] if isinstance(profile, str) else profile
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    tuned: dict[str, Any] = {}
    tune_rows = []
    train = dynabarn.train_worlds(p.tune_worlds, seed=0)
    for method in METHODS:
        r = tune_on_dynabarn(method, p, progress)
        c = r.controller.copy()
        c.name = f"{method}-tuned Table 1, DynaBARN train"
        tuned[f"{method}-tuned"] = c
        atomic_write_text(out / f"{method.lower()}_dynabarn.fis", c.to_fis())
        tune_rows.append([method, len(train), r.initial_cost, r.cost, r.nfev, round(r.wall_time, 1)])
    t_tune = time.perf_counter() - t0

    from ..sim.controllers import CONTROLLERS

    names = controller_names()
    robot, guidance = conditions()
    skipped = [n for n in OPTIONAL if n not in CONTROLLERS]
    results = []
    for name in names:
        c = tuned[name] if name in tuned else barn.controller(name)
        res = dynabarn.evaluate(c, worlds=p.test_worlds, runs=p.test_runs, seed=0, progress=progress,
                                robot=robot, guidance=guidance, **OPTIONS)
        results.append((name, res))
    t_total = time.perf_counter() - t0

    headers = ["controller", "worlds", *SUMMARY_KEYS, "wall_time_s"]
    rows = []
    for name, res in results:
        groups = [("all", res.summary), *res.by_difficulty.items()]
        rows += [[name, g, *[s[k] for k in SUMMARY_KEYS], round(res.wall_time, 1) if g == "all" else None]
                 for g, s in groups]
    pw_headers = ["controller", "world", "difficulty", "success", "collision", "timeout", "time", "metric"]
    write_csv(out / "per_world.csv", pw_headers,
              [[name, w["world"], dynabarn.difficulty(w["world"]), w["success"], w["collision"], w["timeout"],
                w["time"], w["metric"]] for name, res in results for w in res.per_world])
    by = dict(results)
    wil = wilcoxon_over_worlds([w[CLAIM_FIELD] for w in by["IAO-tuned"].per_world],
                               [w[CLAIM_FIELD] for w in by["AO-tuned"].per_world])
    atomic_write_json(out / "wilcoxon.json", {"a": "IAO-tuned", "b": "AO-tuned", "field": CLAIM_FIELD, **wil})
    atomic_write_json(out / "summary.json", {
        "profile": asdict(p), "controllers": names, "skipped": skipped,
        "summary": {n: {"all": r.summary, **r.by_difficulty} for n, r in results},
        "wilcoxon": wil, "iao_beats_ao": wil["verdict"] == "a better",
        "tuning_time_s": round(t_tune, 1), "total_time_s": round(t_total, 1)})

    rep = Report(out / "report.md", "DynaBARN: the paper's dynamic comparison (IAO vs AO)")
    rep.text(f"Profile `{p.name}` ({', '.join(f'{k} {v}' for k, v in asdict(p).items() if k != 'name')}). "
             f"IAO and AO tuned the Table 1 controller on {len(train)} generated DynaBARN-like train "
             f"worlds ({', '.join(w.name for w in train)}; never on the 60 DynaBARN worlds) with the "
             f"`barn` cost, {p.tune_runs} episode seed(s) per world (each its own obstacle phase), no "
             f"sensor noise. Every controller then ran DynaBARN's protocol on the 60 worlds x {p.test_runs} "
             f"run(s) (protocol seed 0; `dynabarn.evaluate`'s defaults: robot {robot!r}, guidance "
             f"{guidance!r}, the protocol's noise) with the options {OPTIONS} (chosen on BARN's train "
             f"worlds). Conditions: {barn.conditions(results[0][1].options)}. Tuning {t_tune:.0f} s, "
             f"total {t_total:.0f} s.")
    if p.name == "quick":
        rep.text("**The quick profile is a smoke test**: its tuning budget (population "
                 f"{p.pop_size} x {p.max_iter} iterations on {p.tune_worlds} worlds) and one run per world "
                 "cannot rank IAO against AO; the verdict below is what this budget gave, not a test of the "
                 f"claim. `--profile paper` tests it ({PAPER_TIME}).")
    rep.heading("IAO vs AO")
    rep.text(_claim_text(wil))
    rep.heading("Every controller on the 60 DynaBARN worlds")
    rep.table("summary", headers, rows,
              caption="Overall (all) and per difficulty (easy 0-19, medium 20-39, hard 40-59); the intended "
                      "metric (OT = 10 s; run.py's figure, 0.125 per success, is not a score: docs/dynabarn.md).")
    if skipped:
        rep.text(f"Not reported: {', '.join(skipped)} (not in this build's controller registry, "
                 "iaofc.sim.controllers.CONTROLLERS).")
    rep.heading("Tuning (generated train worlds only)")
    rep.table("tuning", ["method", "train worlds", "initial cost", "tuned cost", "evaluations", "wall time s"],
              tune_rows)
    rep.link(out / "iao_dynabarn.fis", "the IAO-tuned controller (iao_dynabarn.fis)")
    rep.link(out / "ao_dynabarn.fis", "the AO-tuned controller (ao_dynabarn.fis)")
    rep.text("A tuned controller's row again, from the files (in this folder): `iaofc dynabarn --controller "
             "iao_dynabarn.fis" + "".join(f" --set {k}={v}" for k, v in OPTIONS.items())
             + f" --runs {p.test_runs}`.")
    rep.link(out / "per_world.csv", "per-world means of every controller")
    rep.link(out / "wilcoxon.json", "the test's figures")
    return rep.write()
