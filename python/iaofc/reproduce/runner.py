"""``iaofc reproduce``: run the parts of the reproduction and index them in ``report.md``.

Each part writes into its own sub-folder of the output folder (benchmarks/, fuzzy/, sim/,
static/, dynamic/); ``report.md`` at the top links every file produced. The parts are the
optimizer benchmarks (Section V.A, ``iaofc.reproduce.benchmarks``), the fuzzy controller's
figures (``iaofc.reproduce.controller``), the simulator's maps and baselines (``iaofc.reproduce.navigation``), and
the path-planning experiments (Section V.B, :mod:`iaofc.reproduce.paths`), and the dynamic
comparison on DynaBARN (:mod:`iaofc.reproduce.dynabarn`).
"""
from __future__ import annotations

import importlib
import inspect
import json
import os
import shutil
import time
from pathlib import Path
from typing import Any, Callable

from .report import markdown_table, write_index

#: The paper profile's measured duration, quoted by the summary and the command's help.
PAPER_PROFILE_TIME = ("688 s for `iaofc reproduce all --profile paper` on 2 cores (measured "
                      "2026-12-15 at low priority beside other builds; docs/tuning.md), before the "
                      "dynabarn part joined it; that part's paper profile (population 6 x 6 on 30 train "
                      "worlds, costmap guidance) adds 2286 CPU-s: 79 min at load 4-11 on 2 shared "
                      "cores (2026-12-24), about 20 min on quiet ones (docs/dynabarn.md)")

DESCRIPTIONS = {
    "benchmarks": "Section V.A: IAO and the comparison algorithms on F1–F23 (Tables 4–6, Figures 10–12).",
    "fuzzy": "The paper's IT2 controller: membership functions with their footprints of uncertainty "
             "(Figures 3, 6), rule base (Table 2), control surfaces.",
    "sim": "The simulation environments (Figures 13, 14) and the baselines.",
    "static": "Section V.B, static environment: tuning, Tables 7 and 8, Figures 15, 16, 18.",
    "dynamic": "Section V.B, dynamic environment: tuning, Tables 7 and 9, Figures 17, 19.",
    "barn": "Beyond the paper: the Table 1 controller tuned (IAO, AO) on BARN's train worlds and every "
            "controller on the 50 test worlds beside the published DWA (docs/barn.md).",
    "barn_table": "Beyond the paper: the shipped controllers (tuned, baselines, the known-map one labelled) on "
                  "BARN's 50 test worlds under the challenge's conditions, no tuning (docs/barn.md).",
    "dynabarn": "The paper's dynamic comparison on DynaBARN: Table 1 tuned by IAO and by AO on generated "
                "train worlds, every controller on the 60 dynamic worlds, IAO vs AO by the Wilcoxon test "
                "(docs/dynabarn.md).",
}
PART_ORDER = {"benchmarks": ("benchmarks",), "static": ("static",), "dynamic": ("dynamic",),
              "barn": ("barn",), "dynabarn": ("dynabarn",),
              "all": ("fuzzy", "sim", "benchmarks", "static", "dynamic", "barn_table", "dynabarn")}


def _call(fn: Callable[..., Any], out: Path, **kw: Any) -> Any:
    """Call a part's ``run`` with the keyword arguments it accepts."""
    params = inspect.signature(fn).parameters
    accepts_all = any(p.kind is p.VAR_KEYWORD for p in params.values())
    return fn(out, **{k: v for k, v in kw.items() if accepts_all or k in params})


class PartUnavailable(RuntimeError):
    """A part's module is not installed in this build (the report says so)."""


def run_part(name: str, out: Path, profile: str, executor: Any, progress: bool) -> Any:
    if name in ("static", "dynamic"):
        from . import paths

        return paths.run(name, out, profile=profile, executor=executor, progress=progress)
    module = {"benchmarks": "iaofc.reproduce.benchmarks", "fuzzy": "iaofc.reproduce.controller",
              "sim": "iaofc.reproduce.navigation", "barn": "iaofc.reproduce.barn",
              "barn_table": "iaofc.reproduce.barn_table", "dynabarn": "iaofc.reproduce.dynabarn"}[name]
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name and module.startswith(exc.name):
            raise PartUnavailable(f"{module} is not available in this installation") from None
        raise
    return _call(mod.run, out, profile=profile, progress=progress, verbose=False)


def _read_summary(folder: Path) -> dict[str, Any] | None:
    try:
        return json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None


def _pct(v: float | None) -> str:
    return "–" if v is None else f"{v:+.1%}"


def _ordinal_rank(ranks: dict[str, float], name: str) -> str:
    order = sorted(ranks, key=lambda a: ranks[a])
    return f"{ranks[name]:.2f}, {order.index(name) + 1} of {len(order)}"


def _verdict(held: bool, profile: str, what_here: str) -> str:
    """The "Held here?" cell: at the quick budget an order between algorithms is chance, so the
    claim is not tested there, whatever came first."""
    if profile == "quick":
        return f"not tested: the quick budget cannot rank the algorithms ({what_here}, by chance)"
    return "yes" if held else f"no ({what_here})"


def _shifted_caveat(s: dict[str, Any]) -> str | None:
    """The benchmarks' main caveat, from its summary: IAO's errors once the optimum is moved off
    the origin (benchmarks/shifted.md)."""
    sh = s.get("shifted") or {}
    err = (sh.get("error") or {}).get("F1", {}).get("IAO")
    if not err:
        return None
    ranks = sh.get("mean_rank") or {}
    n = len(s.get("algorithms") or [])
    rank_text = ""
    if "IAO" in ranks.get("original", {}) and "IAO" in ranks.get("shifted", {}):
        rank_text = (f"; over F1–F{len(sh['functions'])} IAO's mean rank moves from "
                     f"{ranks['original']['IAO']:.2f} to {ranks['shifted']['IAO']:.2f} of {n}")
    return ("**The main caveat of Tables 4–6:** F1–F13 have their optimum at the origin, and the "
            "tiny errors there do not survive moving it. IAO's mean error on F1 is "
            f"{err[0]:.1e} with the optimum at the origin and {err[1]:.1e} once it is moved off it"
            f"{rank_text} (benchmarks/shifted.md, same budget). Read the tables' small errors as "
            "partly a pull toward the origin, not as precision a shifted problem would get.\n")


def summary_section(out: Path, names: Any, profile: str) -> str:
    """The report's opening: per part, what the paper claims, its number, ours, and whether it
    held here; then, plainly, what the profile's budget can and cannot tell."""
    rows = []
    held = {}
    caveats = []
    for name in names:
        s = _read_summary(out / name)
        if name in ("fuzzy", "sim"):
            what = ("The IT2 controller (Figures 3, 6; Table 2)" if name == "fuzzy" else
                    "The environments (Figures 13, 14)")
            rows.append([what, "–", "–", "drawn from our implementation",
                         "reproduced (no number to compare)"])
            continue
        if s is None:
            rows.append([name, "–", "–", "not produced", "–"])
            continue
        if name == "barn_table":
            from .barn_table import summary_row

            rows.append(summary_row(s))
            continue
        if name == "dynabarn":
            w = s["wilcoxon"]
            ok = bool(s.get("iao_beats_ao"))
            held[name] = ok
            p = "n/a" if w["statistic"] is None or w["statistic"] != w["statistic"] else f"{w['pvalue']:.3g}"
            rows.append([f"DynaBARN, 60 dynamic worlds ({s['profile']['pop_size']} x {s['profile']['max_iter']}, "
                         f"{s['profile']['test_runs']} run(s) per world)",
                         "IAO's tuned controller beats AO's among moving obstacles",
                         "– (the paper used its own dynamic map, not DynaBARN)",
                         f"mean metric IAO {w['mean_a']:.4f}, AO {w['mean_b']:.4f}; Wilcoxon p = {p} "
                         f"({w['verdict'].replace('a better', 'IAO better').replace('b better', 'AO better')})",
                         _verdict(ok, profile, "IAO better here" if ok else "IAO not better here")])
            continue
        if name == "benchmarks":
            ours, paper = s["mean_rank"]["ours"], s["mean_rank"]["paper"]
            if "IAO" not in ours:
                continue
            best = min(ours, key=ours.get)
            first = best == "IAO"
            held[name] = first
            wil = s.get("wilcoxon") or {}
            w = "; Wilcoxon IAO better/equal/worse: " + ", ".join(
                f"vs {a} {c['+']}/{c['=']}/{c['-']}" for a, c in wil.items()) if wil else ""
            rows.append([f"Section V.A, F1–F{s['functions']} ({s['pop_size']} × {s['max_iter']}, "
                         f"{s['runs']} runs)", "IAO has the best mean rank",
                         f"IAO mean rank {_ordinal_rank(paper, 'IAO')}" if "IAO" in paper else "–",
                         f"IAO mean rank {_ordinal_rank(ours, 'IAO')}{w}",
                         _verdict(first, profile, "IAO first here" if first else f"first here: {best}")])
            caveat = _shifted_caveat(s)
            if caveat:
                caveats.append(caveat)
        else:
            red = s["reduction"]
            ok = red["ours"] is not None and red["ours"] > 0 and s["lowest_total_ours"] == "IAO"
            held[name] = ok
            iao, ip = s.get("iao") or {}, s.get("iao_paper") or {}
            if red["ours"] is None:
                here = "no reduction computed"
            elif red["ours"] > 0:
                here = "IAOFC cheaper here"
            else:
                here = "IAOFC costlier here"
            rows.append([f"Section V.B, {name} (Table {8 if name == 'static' else 9}; "
                         f"{s['pop_size']} × {s['max_iter']}, {s['repeats']} run(s) per algorithm)",
                         f"IAOFC's normalised total cost is about {red['paper_stated']:.0%} below the "
                         "others' (a reduction of +" f"{red['paper_stated']:.0%})",
                         f"reduction {_pct(red['paper_table'])} (from its table: IAOFC cheaper); IAOFC "
                         f"length {ip.get('length')}, time {ip.get('time')} (no unit)",
                         f"reduction {_pct(red['ours'])} ({here}; lowest total: {s['lowest_total_ours']}FC); "
                         f"IAOFC length {iao.get('length', float('nan')):.1f}, time "
                         f"{iao.get('time', float('nan')):.1f} s on {s['table_map']}, success "
                         f"{iao.get('success_rate', float('nan')):.0%}",
                         _verdict(ok, profile, here)])
    lines = ["## Summary\n",
             markdown_table(["Part", "The paper's claim", "Paper", "Ours", "Held here?"], rows)]
    if any(n in ("static", "dynamic") for n in names):
        lines.append("Reduction = 1 − total(IAOFC) / total(other), averaged over the other algorithms "
                     "(each total: length and time cost, each divided by its maximum): **positive means "
                     "IAOFC's total cost is lower**, as the paper claims; negative means it is higher, "
                     "the opposite of the claim.\n")
    lines += caveats
    if profile == "quick":
        lines.append(
            "**The quick profile is a smoke test of every part, not a test of the paper's claims.** "
            "Its budgets (path planning: population 10 × 8 iterations and one run per algorithm, "
            "against the paper's 50 × 100 and 10 runs; benchmarks: 30 × 100 and 5 runs, against "
            "30 × 500 and 30 runs) are too small to rank the algorithms: which one comes first here "
            "is chance, and a negative reduction says nothing about the paper's method. The profile "
            f"that can rank them is `--profile paper`: {PAPER_PROFILE_TIME}.\n")
    else:
        lines.append(f"Profile `{profile}`: the paper's budgets. "
                     + ("Every claim above held." if held and all(held.values()) else
                        "Where a claim did not hold at the paper's budget, the part's report has "
                        "the full tables.") + "\n")
    return "\n".join(lines)


#: What a reproduction folder holds: its index and one folder per part (an earlier report with
#: these entries only is replaced as a whole).
REPORT_ENTRIES = ("report.md", *DESCRIPTIONS)


def _link_or_copy(src: str, dst: str) -> None:
    """A hard link (the folders are siblings on one file system), else a copy."""
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def check_out(part: str, out_dir: str | Path) -> Path:
    """Refuse ``out_dir`` before any work if the report cannot be written there
    (:func:`iaofc._io.check_report_dir`)."""
    from .._io import check_report_dir

    return check_report_dir(out_dir, REPORT_ENTRIES, "--out")


def _check_extras() -> None:
    """Every optional dependency the reproduction lacks, in one message naming ``iaofc[all]``
    (its figures need matplotlib, its animation pillow; progress bars fall back to none)."""
    import importlib.util

    from .._optional import MissingExtra

    missing = []
    for module, dist in (("matplotlib", "matplotlib"), ("PIL", "pillow")):
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):  # a module set to None in sys.modules
            found = False
        if not found:
            missing.append(dist)
    if missing:
        raise MissingExtra(f"iaofc reproduce needs {' and '.join(missing)}, optional dependencies of "
                           "iaofc (its figures and animation): pip install 'iaofc[all]'")


def reproduce(part: str, out_dir: str | Path, profile: str = "quick", executor: Any = None,
              progress: bool = True) -> Path:
    """Run ``part`` ("benchmarks", "static", "dynamic", "barn" or "all") into ``out_dir``; returns
    ``out_dir/report.md``.

    The report is written as one set (:class:`iaofc._io.ReportSet`): into a temporary sibling
    folder that then replaces ``out_dir`` whole, so an earlier report's files are never mixed
    with the new one's (the parts an earlier run wrote there and this one does not re-run are
    carried over whole and indexed). Ctrl-C keeps the parts finished so far, indexed, and
    raises KeyboardInterrupt."""
    if part not in PART_ORDER:
        raise ValueError(f"unknown part {part!r}; choose from {', '.join(PART_ORDER)}")
    if profile not in ("quick", "paper"):
        raise ValueError(f"unknown profile {profile!r}; choose 'quick' or 'paper'")
    from .._io import ReportSet

    _check_extras()
    final = Path(out_dir)
    parts, notes = [], [f"Profile `{profile}`. Generated by `iaofc reproduce {part}`."]
    missing = []
    interrupted = False
    t0 = time.perf_counter()
    report_set = ReportSet(final, REPORT_ENTRIES, option="--out", keep_interrupted=True)
    with report_set as out:
        # Parts an earlier run wrote into this folder and this one does not re-run stay (and are
        # indexed): `reproduce static` then `reproduce dynamic` into one folder keeps both.
        carried = [n for n in DESCRIPTIONS if n not in PART_ORDER[part] and (final / n).is_dir()]
        for name in carried:
            shutil.copytree(final / name, out / name, copy_function=_link_or_copy)
        for name in PART_ORDER[part]:
            sub = out / name
            t = time.perf_counter()
            try:
                run_part(name, sub, profile, executor, progress)
                report_set.check_interrupt()  # a Ctrl-C swallowed inside the part's plotting
                desc = DESCRIPTIONS[name] + f" ({time.perf_counter() - t:.0f} s)"
            except PartUnavailable as exc:
                missing.append(str(exc))
                desc = DESCRIPTIONS[name] + f" **Not produced: {exc}.**"
            except KeyboardInterrupt:
                # Ctrl-C: index what the finished parts wrote before stopping, so a long
                # paper-profile run does not lose them (the set is still published whole).
                parts.append((name, DESCRIPTIONS[name] + " **Interrupted: incomplete.**", sub))
                notes.append(f"Interrupted by the user during `{name}` after "
                             f"{time.perf_counter() - t0:.0f} s; the parts before it are complete.")
                write_index(out, parts, notes=notes)
                interrupted = True
                break
            parts.append((name, desc, sub))
        parts += [(name, DESCRIPTIONS[name] + " **From an earlier run into this folder (not re-run "
                   f"by `iaofc reproduce {part}`; its own report says its profile).**", out / name)
                  for name in carried]
        if not interrupted:
            notes.append(f"Total wall time {time.perf_counter() - t0:.0f} s.")
            notes.insert(0, summary_section(out, PART_ORDER[part], profile))
            write_index(out, parts, notes=notes)
    if interrupted:
        raise KeyboardInterrupt
    path = final / "report.md"
    if missing:
        raise PartUnavailable("; ".join(missing) + f" (the rest is in {path})")
    return path
