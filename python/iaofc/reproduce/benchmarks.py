"""Reproduce the paper's Tables 4-6 and Figures 10-12 (Section V.A): AO, IAO,
EOSMICOA, PSOGWO, LSSA and FASSA on F1-F23, plus the shifted variants of F1-F13.

>>> from iaofc.reproduce import benchmarks
>>> paths = benchmarks.run("out/bench", profile="quick")

Profiles: "paper" (population 30, 500 iterations, 30 runs each) and "quick"
(population 30, 100 iterations, 5 runs). The runs of one (function, algorithm)
are batched natively (OpenMP over runs); run r uses the streams of (seed, r), so the
numbers do not depend on the number of threads.

Written (atomically): ``tables_4_6.csv`` (ours beside the paper's), ``table4.md``,
``table5.md``, ``table6.md``, ``wilcoxon.csv`` / ``.md`` (IAO vs each algorithm,
scipy.stats.ranksums), ``ranks.md`` (mean ranks by Mean, ours and the paper's),
``fig10.png``, ``fig11.png``, ``fig12.png`` (convergence, one panel per function),
``shifted.csv`` / ``.md`` and ``benchmarks.md`` (everything in one report).
"""
from __future__ import annotations

import csv
import io
import math
import time
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .. import benchmarks as _bench
from .. import optim as _optim
from .._io import atomic_savefig, atomic_write_json, atomic_write_text

__all__ = ["PAPER_ALGORITHMS", "PROFILES", "paper_tables", "run"]

PAPER_ALGORITHMS = ("AO", "IAO", "EOSMICOA", "PSOGWO", "LSSA", "FASSA")
PROFILES = {
    "paper": {"runs": 30, "max_iter": 500, "pop_size": 30},
    "quick": {"runs": 5, "max_iter": 100, "pop_size": 30},
}
STATS = ("Best", "Worst", "Mean", "Std")
TABLE_OF = {**{f"F{i}": 4 for i in range(1, 8)}, **{f"F{i}": 5 for i in range(8, 17)},
            **{f"F{i}": 6 for i in range(17, 24)}}
FIGURE_OF = {4: "fig10", 5: "fig11", 6: "fig12"}


def paper_tables() -> dict[tuple[str, str], dict[str, float]]:
    """The paper's Tables 4-6: {(function, stat): {algorithm: value}}."""
    text = resources.files("iaofc.data").joinpath("paper_tables_4_6.csv").read_text()
    out: dict[tuple[str, str], dict[str, float]] = {}
    for row in csv.DictReader(io.StringIO(text)):
        out[(row["function"], row["stat"])] = {a: float(row[a]) for a in PAPER_ALGORITHMS}
    return out


def _stats(v: np.ndarray) -> dict[str, float]:
    return {"Best": float(v.min()), "Worst": float(v.max()), "Mean": float(v.mean()),
            "Std": float(v.std(ddof=1)) if v.size > 1 else 0.0}


def _e(v: float | None) -> str:
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.2E}"


def _md(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _csv(rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def _mean_ranks(means: dict[str, dict[str, float]], algorithms: Sequence[str]) -> dict[str, float]:
    from scipy.stats import rankdata

    ranks: dict[str, list[float]] = {a: [] for a in algorithms}
    for by_alg in means.values():
        r = rankdata([by_alg[a] for a in algorithms], method="average")
        for a, v in zip(algorithms, r):
            ranks[a].append(v)
    return {a: float(np.mean(v)) if v else float("nan") for a, v in ranks.items()}


def _convergence_figure(curves: dict[str, dict[str, np.ndarray]], functions: Sequence[str],
                        algorithms: Sequence[str], title: str):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    n = len(functions)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.8 * rows), squeeze=False)
    for k, f in enumerate(functions):
        ax = axes[k // cols][k % cols]
        ys = [curves[f][a] for a in algorithms]
        # log scale where the values are non-negative (zeros, i.e. exact optima, are not drawn)
        log = all(np.all(y >= 0) for y in ys) and any(np.any(y > 0) for y in ys)
        for a, y in zip(algorithms, ys):
            ax.plot(np.arange(1, y.size + 1), y, label=a, lw=1.2)
        if log:
            from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter

            ax.set_yscale("log", nonpositive="mask")
            pos = np.concatenate([y[y > 0] for y in ys])
            decades = math.log10(float(pos.max()) / float(pos.min())) if pos.size else 0.0
            if decades < 2:
                # Within two decades (F17, F18: 0.398..5, 3..30) a tick per decade labels at most
                # one value: label 1, 2 and 5 of each decade instead.
                ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0), numticks=12))
                ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
            else:
                # At most 5 labelled decades (the curves can span 300 of them).
                ax.yaxis.set_major_locator(LogLocator(base=10, numticks=5))
            ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_title(f"({chr(97 + k)}) {f}", fontsize=9)
        ax.set_xlabel("iteration", fontsize=8)
        ax.set_ylabel("best f (mean over runs)", fontsize=7)
        ax.tick_params(labelsize=7)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    # The legend off the curves: in an empty panel if there is one, else below the panels.
    handles, labels = axes[0][0].get_legend_handles_labels()
    if n < rows * cols:
        spare = axes[(rows * cols - 1) // cols][(rows * cols - 1) % cols]
        spare.legend(handles, labels, loc="center", fontsize=8, title="algorithm", title_fontsize=8)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
    else:
        fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig


def run(out_dir: str | Path, profile: str = "quick", algorithms: Sequence[str] = PAPER_ALGORITHMS,
        functions: Sequence[str] | None = None, progress: bool = True, seed: int = 0,
        shifted: bool = True, runs: int | None = None, max_iter: int | None = None,
        pop_size: int | None = None) -> list[Path]:
    """Run the comparison and write the tables, tests and figures into ``out_dir``.

    ``runs``, ``max_iter`` and ``pop_size`` override the profile. Returns the paths
    written. IAO must be among ``algorithms`` for the Wilcoxon table.
    """
    if profile not in PROFILES:
        raise ValueError(f"unknown profile {profile!r}; choose one of {', '.join(PROFILES)}")
    from .._optional import require_matplotlib

    require_matplotlib("iaofc.reproduce.benchmarks (Figures 10-12)")
    cfg = dict(PROFILES[profile])
    for k, v in (("runs", runs), ("max_iter", max_iter), ("pop_size", pop_size)):
        if v is not None:
            cfg[k] = v
    algorithms = list(algorithms)
    known = _optim.methods()
    for a in algorithms:
        if a not in known:
            raise ValueError(f"unknown algorithm {a!r}; available: {', '.join(known)}")
    functions = list(functions) if functions is not None else _bench.names()
    for f in functions:
        if f not in TABLE_OF:
            raise ValueError(f"unknown function {f!r}; available: F1..F23")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paper = paper_tables()

    shifted_fns = [f for f in functions if int(f[1:]) <= 13] if shifted else []
    jobs = [(f, a, False) for f in functions for a in algorithms]
    jobs += [(f, a, True) for f in shifted_fns for a in algorithms]
    bar = None
    if progress:
        from .._optional import progress_bar
        bar = progress_bar(total=len(jobs), desc=f"benchmarks ({profile})", unit="job")
    finals: dict[tuple[str, str, bool], np.ndarray] = {}
    curves: dict[str, dict[str, np.ndarray]] = {}
    t0 = time.perf_counter()
    try:
        for f, a, sh in jobs:
            problem = _bench.get(f, shift=seed if sh else None)
            res = _optim.run_many(problem, a, runs=cfg["runs"], pop_size=cfg["pop_size"],
                                  max_iter=cfg["max_iter"], seed=seed)
            finals[(f, a, sh)] = res["fun"]
            if not sh:
                curves.setdefault(f, {})[a] = res["history"].mean(axis=0)
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{f}{'s' if sh else ''} {a}", refresh=False)
    finally:
        if bar is not None:
            bar.close()
    elapsed = time.perf_counter() - t0

    written: list[Path] = []
    stats = {(f, a): _stats(finals[(f, a, False)]) for f in functions for a in algorithms}

    # Tables 4-6: ours beside the paper's.
    rows = [["table", "function", "stat"] + [f"{a} ({src})" for a in algorithms for src in ("ours", "paper")]]
    for f in functions:
        for s in STATS:
            row = [TABLE_OF[f], f, s]
            for a in algorithms:
                row += [f"{stats[(f, a)][s]:.6E}", _e(paper.get((f, s), {}).get(a))]
            rows.append(row)
    written.append(atomic_write_text(out / "tables_4_6.csv", _csv(rows)))
    md_tables = {}
    for tab in (4, 5, 6):
        fs = [f for f in functions if TABLE_OF[f] == tab]
        if not fs:
            continue
        body = [[f, s] + [f"{_e(stats[(f, a)][s])} ({_e(paper.get((f, s), {}).get(a))})" for a in algorithms]
                for f in fs for s in STATS]
        md = (f"Table {tab}: ours (paper) - population {cfg['pop_size']}, {cfg['max_iter']} iterations, "
              f"{cfg['runs']} runs, seed {seed}\n\n" + _md(["F", "stat", *algorithms], body))
        md_tables[tab] = md
        written.append(atomic_write_text(out / f"table{tab}.md", md))

    # Wilcoxon rank-sum, IAO vs each algorithm.
    wil_md = ""
    counts: dict[str, dict[str, int]] = {}
    if "IAO" in algorithms and len(algorithms) > 1:
        from scipy.stats import ranksums

        others = [a for a in algorithms if a != "IAO"]
        rows = [["function", *[f"p vs {a}" for a in others], *[f"sign vs {a}" for a in others]]]
        md_rows, counts = [], {a: {"+": 0, "=": 0, "-": 0} for a in others}
        for f in functions:
            x = finals[(f, "IAO", False)]
            ps, signs = [], []
            for a in others:
                y = finals[(f, a, False)]
                if np.array_equal(np.sort(x), np.sort(y)):
                    p = 1.0
                else:
                    p = float(ranksums(x, y).pvalue)
                sign = "=" if not p < 0.05 else ("+" if np.median(x) < np.median(y) or
                                                  (np.median(x) == np.median(y) and x.mean() < y.mean()) else "-")
                counts[a][sign] += 1
                ps.append(p)
                signs.append(sign)
            rows.append([f, *[f"{p:.3E}" for p in ps], *signs])
            md_rows.append([f, *[f"{p:.2E} {s}" for p, s in zip(ps, signs)]])
        md_rows.append(["+/=/-", *[f"{c['+']}/{c['=']}/{c['-']}" for c in counts.values()]])
        written.append(atomic_write_text(out / "wilcoxon.csv", _csv(rows)))
        wil_md = ("Wilcoxon rank-sum test of IAO against each algorithm (scipy.stats.ranksums, "
                  "final values of the runs; + IAO significantly better at 5 %, - worse, = no "
                  "significant difference)\n\n" + _md(["F", *others], md_rows))
        written.append(atomic_write_text(out / "wilcoxon.md", wil_md))

    # Mean ranks (by Mean), ours and the paper's.
    ours = _mean_ranks({f: {a: stats[(f, a)]["Mean"] for a in algorithms} for f in functions}, algorithms)
    paper_algs = [a for a in algorithms if a in PAPER_ALGORITHMS]
    theirs = _mean_ranks({f: {a: paper[(f, "Mean")][a] for a in paper_algs} for f in functions
                          if (f, "Mean") in paper}, paper_algs) if paper_algs else {}
    rank_md = ("Mean rank of each algorithm by Mean over the functions (1 = best)\n\n" +
               _md(["algorithm", "ours", "paper"],
                   [[a, f"{ours[a]:.2f}", f"{theirs[a]:.2f}" if a in theirs else "–"] for a in algorithms]))
    written.append(atomic_write_text(out / "ranks.md", rank_md))

    # The key figures for the top report's summary (iaofc.reproduce.runner).
    summary = {"part": "benchmarks", "profile": profile, "pop_size": cfg["pop_size"],
               "max_iter": cfg["max_iter"], "runs": cfg["runs"], "functions": len(functions),
               "algorithms": list(algorithms), "mean_rank": {"ours": ours, "paper": theirs},
               "wilcoxon": counts if "IAO" in algorithms and len(algorithms) > 1 else None}
    if shifted_fns:
        # Mean errors f - f* with the optimum at its place and moved off the origin, and the mean
        # ranks on the shifted functions: the summary's caveat of Tables 4-6.
        errs = {f: {a: [float(finals[(f, a, False)].mean()) - _bench.get(f).optimum.value,
                        float(finals[(f, a, True)].mean()) - _bench.get(f).optimum.value]
                    for a in algorithms} for f in shifted_fns}
        summary["shifted"] = {
            "functions": list(shifted_fns), "error": errs,
            "mean_rank": {"original": _mean_ranks({f: {a: errs[f][a][0] for a in algorithms} for f in shifted_fns},
                                                  algorithms),
                          "shifted": _mean_ranks({f: {a: errs[f][a][1] for a in algorithms} for f in shifted_fns},
                                                 algorithms)}}
    written.append(atomic_write_json(out / "summary.json", summary))

    # Figures 10-12.
    import matplotlib.pyplot as plt

    for tab, name in FIGURE_OF.items():
        fs = [f for f in functions if TABLE_OF[f] == tab]
        if not fs:
            continue
        fig = _convergence_figure(curves, fs, algorithms,
                                  f"{name}: mean best value per iteration over {cfg['runs']} runs")
        written.append(atomic_savefig(fig, out / f"{name}.png"))
        plt.close(fig)

    # Shifted variants of F1-F13.
    sh_md = ""
    if shifted_fns:
        rows = [["function", *[f"{a} mean" for a in algorithms], *[f"{a} mean shifted" for a in algorithms],
                 *[f"{a} error shifted" for a in algorithms]]]
        md_rows = []
        for f in shifted_fns:
            fopt = _bench.get(f).optimum.value
            m = [float(finals[(f, a, False)].mean()) for a in algorithms]
            ms = [float(finals[(f, a, True)].mean()) for a in algorithms]
            rows.append([f, *[f"{v:.6E}" for v in m], *[f"{v:.6E}" for v in ms],
                         *[f"{v - fopt:.6E}" for v in ms]])
            md_rows.append([f, *[f"{_e(u - fopt)} / {_e(v - fopt)}" for u, v in zip(m, ms)]])
        written.append(atomic_write_text(out / "shifted.csv", _csv(rows)))
        sh_md = ("Mean error f - f* on F1-F13: original / shifted optimum (shift seed "
                 f"{seed}); the shifted variants remove any pull toward the origin\n\n" +
                 _md(["F", *algorithms], md_rows))
        written.append(atomic_write_text(out / "shifted.md", sh_md))

    report = [f"# Benchmarks: Tables 4-6 and Figures 10-12 ({profile} profile)\n",
              f"Population {cfg['pop_size']}, {cfg['max_iter']} iterations, {cfg['runs']} runs per "
              f"(function, algorithm), seed {seed}; {elapsed:.1f} s on {_optim.num_threads()} thread(s). "
              "Each cell: ours (paper's published value).\n"]
    report += [md_tables[t] + "\n" for t in sorted(md_tables)]
    report += [wil_md + "\n", rank_md + "\n", sh_md + "\n"]
    report += [f"![{n}]({n}.png)\n" for t, n in FIGURE_OF.items() if any(TABLE_OF[f] == t for f in functions)]
    written.append(atomic_write_text(out / "benchmarks.md", "\n".join(report)))
    return written
