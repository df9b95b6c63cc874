"""Section V.B of the paper: tuning the IT2 controller with six algorithms, static and dynamic.

For each environment every algorithm tunes the Table 1 controller ``repeats`` times (the paper:
population 50, 100 iterations, 10 repeats); the runs are independent and go to any executor.
Outputs: Table 7 (IAO's tuned MFs beside the paper's), Table 8 / 9 (length and time per
algorithm beside the paper's), the paper's normalised total-cost reduction recomputed for ours,
Figures 15-19, convergence curves, and beyond the paper a generalisation table (each tuned
controller on unseen random maps) and a robustness table (IT2 against type-1 under sensor noise).
"""
from __future__ import annotations

import json
import time
import warnings
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ..tuning import DEFAULT_MAX_STEPS
from .report import Report

ALGORITHMS = ("IAO", "AO", "PSOGWO", "LSSA", "FASSA", "EOSMICOA")
ENVIRONMENTS: dict[str, dict[str, Any]] = {
    # The paper tunes "on different maps" and shows the static results on a simple and a
    # complex map (Fig. 16); Table 8 / Fig. 18 use the complex one.
    "static": {"tune_maps": ("static-simple", "static-complex"), "table_map": "static-complex",
               "table": 8, "figure_all": 18},
    "dynamic": {"tune_maps": ("dynamic",), "table_map": "dynamic", "table": 9, "figure_all": 19},
}


@dataclass(frozen=True)
class Profile:
    name: str
    pop_size: int
    max_iter: int
    repeats: int
    unseen_maps: int          # random maps for the generalisation table
    noise_levels: tuple[float, ...]
    noise_seeds: int          # seeds per noise level in the robustness table
    algorithms: tuple[str, ...] = ALGORITHMS
    max_steps: int = DEFAULT_MAX_STEPS

    def scaled(self, **kw: Any) -> "Profile":
        d = asdict(self)
        d.update(kw)
        return Profile(**d)


PROFILES = {
    "quick": Profile("quick", pop_size=10, max_iter=8, repeats=1, unseen_maps=4,
                     noise_levels=(0.0, 0.05, 0.1), noise_seeds=2),
    "paper": Profile("paper", pop_size=50, max_iter=100, repeats=10, unseen_maps=20,
                     noise_levels=(0.0, 0.02, 0.05, 0.1), noise_seeds=10),
}


def get_profile(profile: str | Profile) -> Profile:
    if isinstance(profile, Profile):
        return profile
    try:
        return PROFILES[profile]
    except KeyError:
        raise ValueError(f"unknown profile {profile!r}; choose from {', '.join(PROFILES)}") from None


def paper_tables() -> dict[str, Any]:
    """The paper's Tables 7, 8 and 9 as printed (python/iaofc/data/paper_tables_7_9.json)."""
    text = resources.files("iaofc").joinpath("data/paper_tables_7_9.json").read_text()
    return json.loads(text)


def total_cost_reduction(lengths: dict[str, float], times: dict[str, float],
                         reference: str = "IAO") -> dict[str, Any]:
    """The paper's Section VI figure: normalise length and time cost by their maximum over the
    algorithms, add them, and average the reference's relative reduction against each other
    algorithm. On the paper's own Tables 8 and 9 this gives 15.6 % and 5.6 % ("about 15 %" and
    "about 6 %"), which is how we read the paper's unstated normalisation.
    """
    names = list(lengths)
    if reference not in names:
        raise ValueError(f"no {reference!r} among {names}")
    lmax = max(lengths.values())
    tmax = max(times.values())
    total = {a: lengths[a] / lmax + times[a] / tmax for a in names}
    others = [a for a in names if a != reference]
    per = {a: 1.0 - total[reference] / total[a] for a in others}
    return {"total": total, "reduction_vs": per,
            "mean_reduction": float(np.mean(list(per.values()))) if per else float("nan")}


def _paper_rows(table: int) -> dict[str, dict[str, Any]]:
    return {r["algorithm"]: r for r in paper_tables()[f"table{table}"]}


# ------------------------------------------------------------------ running


def tuning_tasks(env: str, profile: Profile, controller: Any, maps: Any,
                 seed: int = 0, threads: int | None = None, **deprecated: Any) -> list[tuple[str, int, dict[str, Any]]]:
    """(algorithm, repeat, task) for every tuning run of ``env``: algorithms x repeats
    (``iaofc.tuning.make_task``; ``controller``: ``.fis`` text or anything ``tune`` takes).
    ``n_threads`` is the deprecated spelling of ``threads``."""
    from ..tuning import make_task

    if deprecated:
        if set(deprecated) != {"n_threads"}:
            raise TypeError(f"tuning_tasks: unknown keyword(s) {sorted(deprecated)}")
        warnings.warn("the keyword n_threads is deprecated; use threads", DeprecationWarning, stacklevel=2)
        threads = deprecated["n_threads"]
    out = []
    for algo in profile.algorithms:
        for r in range(profile.repeats):
            out.append((algo, r, make_task(controller, maps, method=algo,
                                           pop_size=profile.pop_size, max_iter=profile.max_iter,
                                           seed=seed, run_key=r, max_steps=profile.max_steps,
                                           threads=threads)))
    return out


def run_tuning(env: str, profile: Profile, executor: Any = None, progress: bool = True,
               seed: int = 0) -> dict[str, list[Any]]:
    """Every algorithm's repeats on ``env``'s maps: {algorithm: [TuneResult, ...]}."""
    from .._optional import progress_bar
    from ..tuning import map_tasks, run_task

    # Spread over an executor, each run takes one thread (the runs are the parallelism);
    # serially, each run's episodes use every core.
    tasks = tuning_tasks(env, profile, "table1", list(ENVIRONMENTS[env]["tune_maps"]), seed,
                         threads=1 if executor is not None else None)
    with progress_bar(total=len(tasks), disable=not progress, desc=f"{env}: tuning runs",
                      unit="run") as bar:
        results = map_tasks(run_task, [t for _, _, t in tasks], executor,
                            progress=lambda i: bar.update(1))
    out: dict[str, list[Any]] = {a: [] for a in profile.algorithms}
    for (algo, _, _), res in zip(tasks, results):
        out[algo].append(res)
    return out


ROBUST_TUNING_NOISE = 0.05  # sensor-noise sigma of the "noisy tuning" rows


def _iao_tuning(env: str, profile: Profile, seed: int = 0, type1: bool = False,
                noise_sigma: float = 0.0) -> Any:
    """IAO tuning the Table 1 controller (or its type-1 version: same rules, no FOU) with the
    profile's budget, optionally under sensor noise (then over ``noise_seeds`` noise seeds)."""
    from ..fuzzy import paper_controller
    from ..tuning import tune

    c = paper_controller(1)
    if type1:
        c = c.to_type1()
    noisy: dict[str, Any] = {"noise_sigma": noise_sigma, "episode_seeds": profile.noise_seeds} if noise_sigma > 0 else {}
    return tune(c, list(ENVIRONMENTS[env]["tune_maps"]), method="IAO",
                pop_size=profile.pop_size, max_iter=profile.max_iter, seed=seed, progress=False,
                max_steps=profile.max_steps, **noisy)


def _best(results: Sequence[Any]) -> Any:
    return min(results, key=lambda r: (r.cost, r.run))


def _evaluate(controller: Any, maps: Any, seeds: Any = 1, **kw: Any) -> dict[str, Any]:
    from ..tuning import evaluate_controller

    return evaluate_controller(controller, maps, seeds, **kw)


def generalisation(controllers: dict[str, Any], n_maps: int, seed0: int = 1000,
                   max_steps: int = DEFAULT_MAX_STEPS, tick: Any = None) -> list[list[Any]]:
    """Each controller on ``n_maps`` unseen random maps: success rate, mean cost, mean length
    of the successful episodes. Every map has a path for the robot around its static
    obstacles (``ensure_path``), so a failure is the controller's."""
    from ..sim import random_map

    maps = [random_map(seed0 + k, ensure_path=True) for k in range(n_maps)]
    rows = []
    for name, c in controllers.items():
        ev = _evaluate(c, maps, 1, max_steps=max_steps)
        ms = list(ev["metrics"].values())
        ok = [m for m in ms if m["success_rate"] == 1.0]
        rows.append([name, n_maps, float(np.mean([m["success_rate"] for m in ms])), ev["cost"],
                     float(np.mean([m["path_length"] for m in ok])) if ok else None,
                     float(np.mean([m["time"] for m in ok])) if ok else None])
        if tick is not None:
            tick()
    return rows


def robustness(controllers: dict[str, Any], maps: Any, levels: Sequence[float], n_seeds: int,
               max_steps: int = DEFAULT_MAX_STEPS, tick: Any = None) -> list[list[Any]]:
    """Each controller under Gaussian sensor noise of every level: success rate and mean cost
    over maps x noise seeds."""
    rows = []
    for name, c in controllers.items():
        row: list[Any] = [name]
        for s in levels:
            ev = _evaluate(c, maps, list(range(n_seeds)), noise_sigma=float(s), max_steps=max_steps)
            rate = float(np.mean([m["success_rate"] for m in ev["metrics"].values()]))
            row += [rate, ev["cost"]]
        rows.append(row)
        if tick is not None:
            tick()
    return rows


def run(env: str, out_dir: str | Path, profile: str | Profile = "quick", executor: Any = None,
        progress: bool = True, seed: int = 0) -> Path:
    """Reproduce Section V.B for ``env`` ("static" or "dynamic") into ``out_dir``; returns the
    path of ``out_dir/report.md``."""
    from ..fuzzy import paper_controller
    from . import figures

    if env not in ENVIRONMENTS:
        raise ValueError(f"unknown environment {env!r}; choose 'static' or 'dynamic'")
    prof = get_profile(profile)
    spec = ENVIRONMENTS[env]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = run_tuning(env, prof, executor, progress, seed)
    best = {a: _best(rs) for a, rs in results.items()}
    table_map = spec["table_map"]
    paper_tab = _paper_rows(spec["table"])

    rep = Report(out / "report.md", f"Path planning, {env} environment (paper Section V.B)")
    rep.text(f"Profile `{prof.name}`: population {prof.pop_size}, {prof.max_iter} iterations, "
             f"{prof.repeats} repeat(s) per algorithm; tuned from the paper's Table 1 controller on "
             f"{', '.join(f'`{m}`' for m in spec['tune_maps'])}. Cost per episode: the paper's Eq. 31 "
             "made precise (t/t_ref + s/s_ref on success, 10 + 10·remaining/s_ref on failure), the mean "
             "over the maps. The paper's numbers are shown beside ours, never in place of them; its "
             "'time cost' has no stated unit (ours is the robot's travel time in seconds, and the "
             "controller's compute time per episode is listed too).")

    # ---- Table 8 / 9: per algorithm, mean over repeats on the table map
    rows, lengths, times = [], {}, {}
    for a in prof.algorithms:
        ms = [r.metrics[table_map] for r in results[a] if table_map in r.metrics]
        costs = [r.cost for r in results[a]]
        succ = float(np.mean([m["success_rate"] for m in ms]))
        L = float(np.mean([m["path_length"] for m in ms]))
        T = float(np.mean([m["time"] for m in ms]))
        comp = float(np.mean([m["compute_time_per_step"] * m["steps"] for m in ms])) * 1e3
        lengths[a], times[a] = L, T
        p = paper_tab.get(a, {})
        rows.append([f"{a}FC", "[10,10]", "[450,450]", L, T, succ, float(np.mean(costs)),
                     # one run has no standard deviation: "–" (an empty CSV cell), not 0
                     float(np.std(costs, ddof=1)) if len(costs) > 1 else None, comp,
                     p.get("length_cost"), p.get("time_cost")])
    rep.heading(f"Table {spec['table']}: length and time cost per algorithm ({table_map})")
    rep.table(f"table{spec['table']}",
              ["Path planning algorithm", "Start", "Goal", "Length cost (ours)", "Time cost (ours, s)",
               "Success rate", "Tuning cost mean", "Tuning cost std", "Compute (ms/episode)",
               "Length cost (paper)", "Time cost (paper)"], rows)

    red_ours = total_cost_reduction(lengths, times) if "IAO" in lengths else None
    pl = {a: r["length_cost"] for a, r in paper_tab.items()}
    pt = {a: r["time_cost"] for a, r in paper_tab.items()}
    red_paper = total_cost_reduction(pl, pt)
    rep.heading("Normalised total-cost reduction of IAOFC against the others")
    rows = []
    for a in prof.algorithms:
        if a == "IAO":
            continue
        rows.append([f"{a}FC", red_ours["reduction_vs"].get(a) if red_ours else None,
                     red_paper["reduction_vs"].get(a)])
    rows.append(["mean", red_ours["mean_reduction"] if red_ours else None,
                 red_paper["mean_reduction"]])
    rep.text("Length and time cost each divided by their maximum over the algorithms and added; "
             "the reduction is 1 − total(IAOFC)/total(other), averaged over the others. The paper "
             f"states about {paper_tables()['total_cost_reduction'][env]:.0%} for this environment; "
             "its own table gives the value in the last column.")
    rep.table(f"total_cost_reduction_{env}", ["Against", "Reduction (ours)", "Reduction (paper's table)"],
              rows)
    iao_paper = paper_tab.get("IAO", {})
    summary: dict[str, Any] = {
        "part": env, "profile": prof.name, "pop_size": prof.pop_size, "max_iter": prof.max_iter,
        "repeats": prof.repeats, "table_map": table_map, "algorithms": list(prof.algorithms),
        "reduction": {"ours": red_ours["mean_reduction"] if red_ours else None,
                      "paper_table": red_paper["mean_reduction"],
                      "paper_stated": paper_tables()["total_cost_reduction"][env]},
        "lowest_total_ours": min(red_ours["total"], key=red_ours["total"].get) if red_ours else None,
        "iao": ({"length": lengths["IAO"], "time": times["IAO"],
                 "success_rate": float(np.mean([r.metrics[table_map]["success_rate"]
                                                for r in results["IAO"]]))}
                if "IAO" in lengths else None),
        "iao_paper": {"length": iao_paper.get("length_cost"), "time": iao_paper.get("time_cost")},
        "success_rates": {a: float(np.mean([r.metrics[table_map]["success_rate"] for r in results[a]]))
                          for a in prof.algorithms},
    }

    # ---- Table 7: IAO's tuned MFs beside the paper's
    if "IAO" in best:
        from ..tuning import table_rows

        ours = table_rows(best["IAO"].controller)
        paper7 = paper_tables()["table7"]
        rows = []
        for (var, term, shape, params), p in zip(ours, paper7):
            ptxt = ("[" + " ".join(f"{v:g}" for v in p["params"]) + f"],[{p['scale']:g}],"
                    f"[{p['lag'][0]:g} {p['lag'][1]:g}]")
            rows.append([var, term, shape, params, ptxt])
        rep.heading("Table 7: IAO's tuned membership functions")
        rep.text(f"Best of {len(results['IAO'])} IAO run(s) (cost {best['IAO'].cost:.4g}; the Table 1 "
                 f"controller's cost on the same episodes: {best['IAO'].initial_cost:.4g}).")
        rep.table(f"table7_{env}", ["Fuzzy variable", "Fuzzy subset", "Membership function",
                                    "Function parameters (ours)", "Function parameters (paper)"], rows)
        best["IAO"].save_controller(out / f"iaofc_{env}.fis")
        rep.link(out / f"iaofc_{env}.fis", "IAO-tuned controller (.fis)")
    for a, r in best.items():
        r.save(out / f"tune_{a}_{env}.json")

    # ---- figures
    figures.add_environment_figures(rep, env, spec, best, results, out)

    # ---- beyond the paper
    from .._optional import progress_bar

    start = paper_controller(1)
    ctrls = {"Table 1 (untuned)": start, **{f"{a}FC": best[a].controller for a in prof.algorithms}}
    # one step per generalisation row, per extra IAO tuning (3) and per robustness row (7 at most)
    bar = progress_bar(total=len(ctrls) + 3 + 7, disable=not progress,
                       desc=f"{env}: generalisation, robustness", unit="step")
    tick = lambda: bar.update(1)  # noqa: E731
    rep.heading("Beyond the paper: generalisation to unseen random maps")
    rep.text(f"Each tuned controller (best run per algorithm) on {prof.unseen_maps} random maps it "
             "never saw (seeds 1000, 1001, ...; `iaofc.sim` random map generator with "
             "`ensure_path=True`: each map has a path from start to goal for the robot around its "
             "static obstacles, so a failure is the controller's).")
    rep.table(f"generalisation_{env}", ["Controller", "Maps", "Success rate", "Mean cost",
                                        "Mean length (successes)", "Mean time (successes, s)"],
              generalisation(ctrls, prof.unseen_maps, max_steps=prof.max_steps, tick=tick))

    t1 = _iao_tuning(env, prof, seed, type1=True)
    tick()
    rob = {"Table 1 IT2": start,
           "Table 1 type-1": start.to_type1()}
    if "IAO" in best:
        rob["IAO-tuned IT2"] = best["IAO"].controller
        rob["IAO-tuned IT2 as type-1"] = best["IAO"].controller.to_type1()
    rob["IAO-tuned type-1"] = t1.controller
    sn = ROBUST_TUNING_NOISE
    rob[f"IAO-tuned IT2, noisy tuning (σ={sn:g})"] = _iao_tuning(env, prof, seed, noise_sigma=sn).controller
    tick()
    rob[f"IAO-tuned type-1, noisy tuning (σ={sn:g})"] = _iao_tuning(env, prof, seed, type1=True,
                                                                   noise_sigma=sn).controller
    tick()
    bar.total = len(ctrls) + 3 + len(rob)
    heads = ["Controller"]
    for s in prof.noise_levels:
        heads += [f"success σ={s:g}", f"cost σ={s:g}"]
    rep.heading("Beyond the paper: IT2 against type-1 under sensor noise")
    rep.text(f"Gaussian noise σ on the normalised readings, {prof.noise_seeds} noise seed(s) per level, "
             f"on {', '.join(spec['tune_maps'])}. 'IAO-tuned type-1' is a type-1 controller (same rules) "
             "tuned by IAO with the same budget, the fair type-1 opponent; 'as type-1' drops the "
             "tuned IT2 controller's footprint of uncertainty; 'noisy tuning' rows were tuned under "
             f"σ={ROBUST_TUNING_NOISE:g} sensor noise (the mean cost over {prof.noise_seeds} noise seeds).")
    rep.table(f"robustness_{env}", heads,
              robustness(rob, list(spec["tune_maps"]), prof.noise_levels, prof.noise_seeds,
                         prof.max_steps, tick=tick))
    bar.close()
    rep.text(f"_Wall time: {time.perf_counter() - t0:.1f} s._")
    summary["wall_time"] = time.perf_counter() - t0
    rep.json("summary", summary)  # the key figures for the top report (iaofc.reproduce.runner)
    return rep.write()
