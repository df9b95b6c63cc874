"""The CLI's controller names, option typos, help texts and messages (issue 20, items 8, 18, 19)."""
from __future__ import annotations

import ast
import csv
import io
import re
from pathlib import Path

import pytest

from iaofc import cli
from iaofc.cli import main
from iaofc.sim import barn

REPO = Path(__file__).resolve().parents[2]


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("iaofc: error:"), err
    return err[0]


@pytest.mark.parametrize("command, extra", [
    ("barn", ["--worlds", "1", "--runs", "1", "--no-progress"]),
    ("run", ["--map", "static-simple"]),
    ("tune", ["--map", "static-simple", "--no-progress"]),
])
def test_a_missing_controller_lists_exactly_the_names_its_command_accepts(tmp_path, capsys, command, extra):
    assert main([command, "--controller", str(tmp_path / "missing.fis"), *extra]) == 2
    line = _one_error_line(capsys)
    names = cli.controller_names(command)
    listed = re.search(r"accepts (.*) or a \.fis file", line).group(1).split(", ")
    assert listed == list(names)
    assert "missing.fis" in line


def test_the_name_lists_are_the_commands_own():
    from iaofc._controllers import PRESETS

    assert cli.controller_names("barn") == tuple(barn.CONTROLLERS)
    assert cli.controller_names("run") == cli.controller_names("tune") == tuple(PRESETS)
    for name in barn.CONTROLLERS:  # every listed name is accepted
        barn.controller(name)


def test_run_with_a_barn_controller_name_says_where_it_belongs(capsys):
    assert main(["run", "--map", "static-simple", "--controller", "tuned"]) == 2
    line = _one_error_line(capsys)
    assert "table1, table7" in line and "iaofc barn" in line and "no such file" in line


@pytest.mark.parametrize("argv, usage, suggestion", [
    (["barn", "--ruhs", "2"], "usage: iaofc barn", "--runs"),
    (["run", "--map", "static-simple", "--noise-sigam", "0.1"], "usage: iaofc run", "--noise-sigma"),
    (["tune", "--map", "static-simple", "--pop-sise", "4"], "usage: iaofc tune", "--pop-size"),
])
def test_an_option_typo_shows_the_subcommands_usage_and_a_suggestion(capsys, argv, usage, suggestion):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(usage) and f"did you mean {suggestion}?" in err


def test_every_no_progress_option_has_help(capsys):
    for command in ("barn", "tune", "reproduce"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        text = capsys.readouterr().out
        line = next(ln for ln in text.splitlines() if ln.strip().startswith("--no-progress"))
        assert len(line.split()) > 1, f"{command} --no-progress has no help"


def test_benchmarks_and_examples_use_no_deprecated_keyword():
    """`iaofc bench fis` printed iaofc's own DeprecationWarning (num_threads=)."""
    for path in [*REPO.glob("benchmarks/*.py"), *REPO.glob("examples/*.py")]:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call):
                assert "num_threads" not in [k.arg for k in node.keywords], f"{path.name}: num_threads="


def test_set_dt_too_small_names_dt_not_max_steps(tmp_path, capsys):
    assert main(["barn", "--controller", "apf", "--guidance", "goal", "--worlds", "1", "--runs", "1",
                 "--set", "dt=1e-9", "--no-progress", "--out", str(tmp_path / "o")]) == 2
    line = _one_error_line(capsys)
    assert line.startswith("iaofc: error: --set dt=1e-09:") and "larger dt" in line


def test_the_shipped_tuned_controller_is_named_by_what_it_is(tmp_path, capsys):
    tuned, untuned = barn.controller("tuned").name, barn.controller("table1").name
    assert "IAO-tuned" in tuned and "BARN" in tuned and tuned != untuned
    assert "tuned" not in untuned.lower()
    out = tmp_path / "rep"
    assert main(["barn", "--controller", "tuned", "--worlds", "1", "--runs", "1", "--out", str(out),
                 "--no-progress"]) == 0
    md = (out / "report.md").read_text()
    assert md.splitlines()[0] == f"# BARN: {tuned}"
    assert f"| {tuned} |" in md and untuned not in md
    rows = list(csv.DictReader(io.StringIO((out / "runs.csv").read_text())))
    assert rows  # the figures carry the same label: the result's controller name
    assert barn.evaluate(barn.controller("tuned"), [1], runs=1, progress=False)["controller"] == tuned


def test_reproduce_barn_saves_its_tuned_controller_under_the_shipped_name():
    from iaofc.reproduce import barn as rb

    assert barn.controller("tuned").system.name == rb.TUNED_NAME
