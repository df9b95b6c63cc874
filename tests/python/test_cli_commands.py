"""The iaofc command: every subcommand, its files, and clean errors (exit 2, no traceback)."""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

import iaofc
from iaofc.cli import main


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"iaofc {iaofc.__version__}"


def test_tune_writes_fis_and_result(tmp_path, capsys):
    out, res, ck = tmp_path / "t.fis", tmp_path / "t.json", tmp_path / "t.ckpt"
    rc = main(["tune", "--map", "static-complex", "--controller", "table1", "--method", "IAO",
               "--pop-size", "8", "--max-iter", "3", "--seed", "1", "--checkpoint", str(ck),
               "--out", str(out), "--result", str(res), "--no-progress"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "IAO: cost" in text and f"wrote {out}" in text
    d = json.loads(res.read_text())
    assert d["nit"] == 3 and d["method"] == "IAO" and d["maps"] == ["static-complex"]
    assert ck.exists()
    # The written controller drives the map at the reported cost.
    rc = main(["run", "--map", "static-complex", "--controller", str(out), "--json",
               str(tmp_path / "m.json")])
    assert rc == 0
    m = json.loads((tmp_path / "m.json").read_text())
    assert m["cost"] == pytest.approx(d["cost"], rel=1e-12)


def test_run_plot_and_gif(tmp_path, capsys):
    rc = main(["run", "--map", "static-simple", "--controller", "table1",
               "--plot", str(tmp_path / "p.png"), "--gif", str(tmp_path / "a.gif")])
    assert rc == 0
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "a.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert re.search(r"static-simple: (goal|collision|timeout) after \d+ steps", capsys.readouterr().out)


@pytest.mark.parametrize("argv, message", [
    (["run", "--map", "no-such-map"], "no such map"),
    (["run", "--map", "static-simple", "--controller", "missing.fis"], "missing.fis"),
    (["tune", "--map", "static-simple", "--method", "Nope", "--max-iter", "1", "--no-progress"], "Nope"),
    (["tune", "--map", "static-simple", "--pop-size", "1"], "--pop-size"),
    (["bench", "--dir", "/nonexistent/benchmarks"], "no benchmarks folder"),
    (["reproduce", "all", "--workers", "0"], "--workers"),
])
def test_user_errors_are_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("iaofc: error:") and message in err and "Traceback" not in err


def test_bad_fis_names_the_line(tmp_path, capsys):
    bad = tmp_path / "bad.fis"
    bad.write_text("[System]\nName='x'\nNumInputs=oops\n")
    assert main(["run", "--map", "static-simple", "--controller", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.fis" in err and "line" in err


def test_bench_runs_scripts(tmp_path, capsys):
    (tmp_path / "bench_ok.py").write_text("print('ratio 1.0')\n")
    (tmp_path / "bench_fail.py").write_text("raise SystemExit(3)\n")
    assert main(["bench", "ok", "--dir", str(tmp_path)]) == 0
    assert main(["bench", "--dir", str(tmp_path)]) == 1
    assert main(["bench", "nope", "--dir", str(tmp_path)]) == 2


def test_console_entry_point_no_traceback(tmp_path):
    r = subprocess.run([sys.executable, "-m", "iaofc.cli", "run", "--map", str(tmp_path / "x.json")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "x.json" in r.stderr


def _linked_files(report: Path) -> set[Path]:
    text = report.read_text()
    return {(report.parent / m).resolve() for m in re.findall(r"\]\(([^)]+)\)", text)}


EXPECTED_STATIC = {"report.md", "table8.csv", "table7_static.csv", "total_cost_reduction_static.csv",
                   "generalisation_static.csv", "robustness_static.csv", "iaofc_static.fis",
                   "fig15_membership_static.png", "fig16a_path_static-simple.png",
                   "fig16b_path_static-complex.png", "fig16c_traces_static-simple.png",
                   "fig16d_traces_static-complex.png", "fig18_all_static.png",
                   "convergence_static.png", "tune_IAO_static.json"}
EXPECTED_DYNAMIC = {"report.md", "table9.csv", "table7_dynamic.csv", "total_cost_reduction_dynamic.csv",
                    "generalisation_dynamic.csv", "robustness_dynamic.csv", "iaofc_dynamic.fis",
                    "fig15_membership_dynamic.png", "fig17a_path_dynamic.png", "fig17c_traces_dynamic.png",
                    "fig19_all_dynamic.png", "convergence_dynamic.png"}


def _check_part(out: Path, part: str, expected: set[str]) -> None:
    have = {p.name for p in (out / part).iterdir()}
    assert expected <= have, expected - have
    sub = (out / part / "report.md").read_text()
    assert "paper" in sub and "| IAOFC |" in sub
    for f in _linked_files(out / part / "report.md"):
        assert f.exists(), f


def test_reproduce_static_and_dynamic_reduced(tmp_path, monkeypatch, capsys):
    """The reproduction on a reduced configuration (two algorithms, tiny budget): every file it
    promises exists and every link in the reports resolves."""
    from iaofc.reproduce import paths

    small = paths.PROFILES["quick"].scaled(pop_size=6, max_iter=3, algorithms=("IAO", "AO"),
                                           unseen_maps=2, noise_levels=(0.0, 0.1), noise_seeds=1)
    monkeypatch.setitem(paths.PROFILES, "quick", small)
    out = tmp_path / "rep"
    for part in ("static", "dynamic"):
        assert main(["reproduce", part, "--profile", "quick", "--out", str(out), "--no-progress"]) == 0
    _check_part(out, "dynamic", EXPECTED_DYNAMIC)
    top = (out / "report.md").read_text()
    assert "dynamic" in top
    for f in _linked_files(out / "report.md"):
        assert f.exists(), f
    # static was written into the same folder by the first call
    _check_part(out, "static", EXPECTED_STATIC)
    t8 = (out / "static" / "table8.csv").read_text().splitlines()
    assert t8[0].startswith("Path planning algorithm,Start,Goal,Length cost (ours)")
    assert t8[1].startswith("IAOFC,") and t8[1].endswith("851.67,2.81")


@pytest.mark.slow
def test_reproduce_all_quick_profile(tmp_path):
    """The real quick profile of `iaofc reproduce all` (about two minutes on 2 cores), exactly as
    the README runs it: progress bars on."""
    out = tmp_path / "all"
    assert main(["reproduce", "all", "--profile", "quick", "--out", str(out)]) == 0
    for part in ("benchmarks", "fuzzy", "sim", "static", "dynamic", "dynabarn"):
        assert (out / part).is_dir() and any((out / part).iterdir()), part
    assert "DynaBARN" in (out / "report.md").read_text()
    _check_part(out, "static", EXPECTED_STATIC)
    _check_part(out, "dynamic", EXPECTED_DYNAMIC)
    for f in _linked_files(out / "report.md"):
        assert f.exists(), f


def test_sigint_stops_tune_and_keeps_best(tmp_path):
    """A real Ctrl-C (SIGINT) during `iaofc tune`: exit 130, the best controller so far and the
    checkpoint are written."""
    import os
    import signal
    import time

    out, ck = tmp_path / "best.fis", tmp_path / "run.ckpt"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    p = subprocess.Popen([sys.executable, "-m", "iaofc.cli", "tune", "--map", "static-complex",
                          "--pop-size", "20", "--max-iter", "100000", "--checkpoint", str(ck),
                          "--out", str(out), "--no-progress"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.time() + 60
    while not ck.exists() and time.time() < deadline:  # first checkpoint: the run is under way
        time.sleep(0.2)
    assert ck.exists()
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, stderr
    assert "[interrupted]" in stdout and "Traceback" not in stderr
    assert out.read_text().startswith("[System]")


def test_top_level_tune_is_tuning_tune():
    import iaofc.tuning

    assert iaofc.tune is iaofc.tuning.tune and iaofc.TuneResult is iaofc.tuning.TuneResult


def test_reproduce_through_a_dask_scheduler(tmp_path, monkeypatch):
    """`--dask ADDRESS` sends the tuning runs to a scheduler; the tables equal a serial run's."""
    distributed = pytest.importorskip("distributed")
    from iaofc.reproduce import paths

    small = paths.PROFILES["quick"].scaled(pop_size=6, max_iter=2, algorithms=("IAO", "AO"),
                                           unseen_maps=1, noise_levels=(0.0,), noise_seeds=1)
    monkeypatch.setitem(paths.PROFILES, "quick", small)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        assert main(["reproduce", "dynamic", "--out", str(tmp_path / "d"), "--dask",
                     cluster.scheduler_address, "--no-progress"]) == 0
    assert main(["reproduce", "dynamic", "--out", str(tmp_path / "s"), "--no-progress"]) == 0
    a = (tmp_path / "d" / "dynamic" / "table9.csv").read_text().splitlines()
    b = (tmp_path / "s" / "dynamic" / "table9.csv").read_text().splitlines()
    # Same tuned controllers: identical lengths, times, success and tuning costs (the compute-time
    # column is wall-clock and may differ).
    strip = lambda rows: [r.split(",")[:8] for r in rows]  # noqa: E731
    assert strip(a) == strip(b)


def test_ctrl_c_during_reproduce_indexes_the_finished_parts(tmp_path, monkeypatch, capsys):
    """Ctrl-C in the second part: exit 130, and report.md links the first part's files and
    marks the interrupted one."""
    from iaofc.reproduce import runner

    def fake_part(name, sub, profile, executor, progress):
        if name == "fuzzy":
            sub.mkdir(parents=True, exist_ok=True)
            (sub / "done.txt").write_text("ok")
            return
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "run_part", fake_part)
    out = tmp_path / "rep"
    assert main(["reproduce", "all", "--out", str(out), "--no-progress"]) == 130
    assert "report.md" in capsys.readouterr().err
    top = (out / "report.md").read_text()
    assert "fuzzy/done.txt" in top
    assert "Interrupted: incomplete" in top and "Interrupted by the user" in top
    for f in _linked_files(out / "report.md"):
        assert f.exists(), f
