"""The top report opens with a summary: per part the paper's claim, its number beside ours, and
whether it held; the quick profile says plainly that it cannot rank the algorithms."""
from __future__ import annotations

import json

from iaofc.reproduce import runner


def _write(folder, d):
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps(d))


def _fake_parts(out):
    algs = ["IAO", "AO"]
    _write(out / "benchmarks", {"part": "benchmarks", "profile": "quick", "pop_size": 30,
                                "max_iter": 100, "runs": 5, "functions": 23, "algorithms": algs,
                                "mean_rank": {"ours": {"IAO": 1.8, "AO": 1.2},
                                              "paper": {"IAO": 1.1, "AO": 1.9}},
                                "wilcoxon": {"AO": {"+": 3, "=": 15, "-": 5}}})
    for env, red, low in (("static", -0.152, "AO"), ("dynamic", 0.031, "IAO")):
        _write(out / env, {"part": env, "profile": "quick", "pop_size": 10, "max_iter": 8,
                           "repeats": 1, "table_map": "dynamic", "algorithms": algs,
                           "reduction": {"ours": red, "paper_table": 0.156, "paper_stated": 0.15},
                           "lowest_total_ours": low,
                           "iao": {"length": 700.04, "time": 29.31, "success_rate": 1.0},
                           "iao_paper": {"length": 851.67, "time": 2.81},
                           "success_rates": {"IAO": 1.0, "AO": 1.0}})


def test_quick_summary_has_numbers_beside_the_papers_and_says_it_cannot_rank(tmp_path):
    _fake_parts(tmp_path)
    text = runner.summary_section(tmp_path, runner.PART_ORDER["all"], "quick")
    lines = text.splitlines()
    assert lines[0] == "## Summary"
    bench = next(ln for ln in lines if ln.startswith("| Section V.A"))
    assert "IAO mean rank 1.10, 1 of 2" in bench and "IAO mean rank 1.80, 2 of 2" in bench
    assert "vs AO 3/15/5" in bench
    assert bench.endswith("| not tested: the quick budget cannot rank the algorithms (first here: AO, by chance) |")
    static = next(ln for ln in lines if ln.startswith("| Section V.B, static"))
    assert "+15.6%" in static and "-15.2%" in static and "851.67" in static and "700.0" in static
    # The signs say what they mean where they stand: ours is the opposite of the claim.
    assert "reduction +15.6% (from its table: IAOFC cheaper)" in static
    assert "reduction -15.2% (IAOFC costlier here" in static
    assert static.endswith("(IAOFC costlier here, by chance) |")
    dynamic = next(ln for ln in lines if ln.startswith("| Section V.B, dynamic"))
    assert "+3.1%" in dynamic and "IAOFC cheaper here" in dynamic
    # At the quick budget nothing is a "yes": a claim that came out right by chance is not tested.
    verdicts = [ln.rsplit("|", 2)[1].strip() for ln in lines if ln.startswith("| Section")]
    assert all(v.startswith("not tested") for v in verdicts) and not any("yes" in v for v in verdicts)
    assert "positive means IAOFC's total cost is lower" in text and "the opposite of the claim" in text
    assert "too small to rank the algorithms" in text and "--profile paper" in text
    assert "688 s" in text


def test_summary_names_the_shifted_optimum_caveat(tmp_path):
    _fake_parts(tmp_path)
    s = json.loads((tmp_path / "benchmarks" / "summary.json").read_text())
    s["shifted"] = {"functions": ["F1", "F2"],
                    "error": {"F1": {"IAO": [3.21e-43, 5.52e3], "AO": [6.1e-31, 1.98e4]}},
                    "mean_rank": {"original": {"IAO": 1.0, "AO": 2.0}, "shifted": {"IAO": 1.5, "AO": 1.5}}}
    (tmp_path / "benchmarks" / "summary.json").write_text(json.dumps(s))
    text = runner.summary_section(tmp_path, runner.PART_ORDER["all"], "quick")
    caveat = next(ln for ln in text.splitlines() if "main caveat of Tables 4–6" in ln)
    assert "3.2e-43" in caveat and "5.5e+03" in caveat and "shifted.md" in caveat
    assert "from 1.00 to 1.50 of 2" in caveat


def test_the_benchmarks_summary_carries_the_shifted_errors(tmp_path):
    from iaofc.reproduce import benchmarks

    benchmarks.run(tmp_path, "quick", algorithms=("IAO", "AO"), functions=("F1", "F14"), progress=False,
                   runs=2, max_iter=5, pop_size=6)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["shifted"]["functions"] == ["F1"]
    orig, shifted = s["shifted"]["error"]["F1"]["IAO"]
    assert orig >= 0 and shifted > orig
    assert set(s["shifted"]["mean_rank"]["shifted"]) == {"IAO", "AO"}


def test_paper_profile_summary_does_not_call_itself_a_smoke_test(tmp_path):
    _fake_parts(tmp_path)
    text = runner.summary_section(tmp_path, ("static", "dynamic"), "paper")
    assert "smoke test" not in text and "the paper's budgets" in text
    assert "did not hold" in text and "chance" not in text  # static did not hold


def test_missing_part_is_named(tmp_path):
    text = runner.summary_section(tmp_path, ("static",), "quick")
    assert "| static | – | – | not produced | – |" in text
