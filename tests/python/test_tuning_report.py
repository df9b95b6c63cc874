"""Reproduction helpers: the paper's tables as typed, the total-cost reduction, Markdown output."""
from __future__ import annotations

import csv

import pytest

from iaofc.reproduce import paths
from iaofc.reproduce.report import Report, markdown_table, write_index


def test_paper_tables_typed_from_the_paper():
    t = paths.paper_tables()
    assert len(t["table7"]) == 22 and len(t["table8"]) == 6 and len(t["table9"]) == 6
    first = t["table7"][0]
    assert (first["variable"], first["mf"], first["shape"]) == ("DistanceFront", "Low", "gaussmf")
    assert first["params"] == [0.081, 0.123] and first["scale"] == 0.9175
    assert first["lag"] == [0.449, 0.4492]
    turn_right = t["table7"][13]
    assert turn_right["params"] == [0.381, 1.158, 1.846] and turn_right["lag"] == [0.454, 0.454]
    t8 = {r["algorithm"]: (r["length_cost"], r["time_cost"]) for r in t["table8"]}
    assert t8["IAO"] == (851.67, 2.81) and t8["EOSMICOA"] == (897.88, 5.12)
    t9 = {r["algorithm"]: (r["length_cost"], r["time_cost"]) for r in t["table9"]}
    assert t9["LSSA"] == (838.84, 3.6) and t9["IAO"] == (854.67, 3.35)


def test_csv_and_json_agree():
    from importlib import resources

    rows = list(csv.DictReader(resources.files("iaofc").joinpath(
        "data/paper_tables_7_9.csv").open()))
    t = paths.paper_tables()
    assert [float(r["length_cost"]) for r in rows if r["table"] == "8"] == \
        [r["length_cost"] for r in t["table8"]]
    assert [r["mf"] for r in rows if r["table"] == "7"] == [r["mf"] for r in t["table7"]]


def test_total_cost_reduction_reproduces_the_papers_claim():
    t = paths.paper_tables()
    for table, claim in (("table8", 0.15), ("table9", 0.06)):
        L = {r["algorithm"]: r["length_cost"] for r in t[table]}
        T = {r["algorithm"]: r["time_cost"] for r in t[table]}
        red = paths.total_cost_reduction(L, T)
        assert red["mean_reduction"] == pytest.approx(claim, abs=0.01)
    # Hand-computed: two algorithms, reference half as costly in both -> reduction 50 %.
    red = paths.total_cost_reduction({"IAO": 1.0, "X": 2.0}, {"IAO": 3.0, "X": 6.0})
    assert red["reduction_vs"]["X"] == pytest.approx(0.5)
    with pytest.raises(ValueError):
        paths.total_cost_reduction({"A": 1.0}, {"A": 1.0})


def test_markdown_and_index(tmp_path):
    md = markdown_table(["a", "b"], [[1, 0.5], ["x|y", None]])
    assert md.splitlines() == ["| a | b |", "|---|---|", "| 1 | 0.5 |", "| x\\|y | – |"]
    with pytest.raises(ValueError, match="cells"):
        markdown_table(["a"], [[1, 2]])
    rep = Report(tmp_path / "part" / "report.md", "Part")
    rep.table("t", ["k", "v"], [["a", 1.25]])
    rep.write()
    assert (tmp_path / "part" / "t.csv").read_text() == "k,v\na,1.25\n"
    idx = write_index(tmp_path, [("part", "desc", tmp_path / "part"),
                                 ("empty", "", tmp_path / "none")])
    text = idx.read_text()
    assert "[part: full report](part/report.md)" in text and "[part/t.csv](part/t.csv)" in text
    assert "no files" in text
    assert not list(tmp_path.rglob(".*.tmp"))  # atomic writes leave no temporaries


def test_profiles():
    q, p = paths.get_profile("quick"), paths.get_profile("paper")
    assert (p.pop_size, p.max_iter, p.repeats) == (50, 100, 10)
    assert q.pop_size <= 12 and q.max_iter <= 10 and q.repeats <= 2
    assert set(p.algorithms) == {"IAO", "AO", "PSOGWO", "LSSA", "FASSA", "EOSMICOA"}
    with pytest.raises(ValueError, match="profile"):
        paths.get_profile("huge")
