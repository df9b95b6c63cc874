"""matplotlib, pillow and tqdm are optional: the engine, the simulator and a tuning run without
progress bars work without them; a plot or a progress bar without them names the extra."""
from __future__ import annotations

import os
import subprocess
import sys

OPTIONAL = ("matplotlib", "tqdm", "PIL")


def _run(code: str, hide: tuple[str, ...] = OPTIONAL) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    head = f"import sys\nfor m in {hide!r}: sys.modules[m] = None\n"
    return subprocess.run([sys.executable, "-c", head + code], capture_output=True, text=True,
                          env=env)


def test_engine_sim_and_tuning_need_none_of_them():
    r = _run("import iaofc, iaofc.fuzzy, iaofc.sim\n"
             "f = iaofc.fuzzy.paper_controller(1)\n"
             "print(round(f.evaluate([0.2, 0.2, 1.0, 0.0, 0.0, 0.8]), 4))\n"
             "print(iaofc.sim.run_episode(iaofc.sim.load_map('static-simple'), f).outcome)\n"
             "print(iaofc.tune(f, ['static-simple'], pop_size=4, max_iter=1, progress=False).nit)\n"
             "print(sorted(m for m in ('matplotlib', 'tqdm', 'PIL', 'scipy.optimize')\n"
             "             if sys.modules.get(m) is not None))\n")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split("\n")
    assert lines[0] == "0.2513" and lines[2] == "1" and lines[3] == "[]"


def test_plot_without_matplotlib_names_the_extra():
    r = _run("import iaofc.fuzzy\n"
             "try:\n"
             "    iaofc.fuzzy.plot_membership(iaofc.fuzzy.paper_controller(1))\n"
             "except ImportError as e:\n"
             "    print(e)\n")
    assert r.returncode == 0, r.stderr
    assert "needs matplotlib" in r.stdout and "pip install 'iaofc[plot]'" in r.stdout


def test_progress_without_tqdm_falls_back_to_no_bar_with_one_notice():
    """tqdm is a dependency; an install that skipped it still runs the default calls."""
    r = _run("import iaofc\n"
             "for _ in range(2):\n"
             "    print(iaofc.tune('table1', ['static-simple'], pop_size=4, max_iter=1, progress=True).nit)\n")
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["1", "1"]
    notices = [ln for ln in r.stderr.splitlines() if "tqdm" in ln]
    assert notices == ["iaofc: no progress bar: tqdm is not installed (pip install tqdm)"]


def test_tqdm_is_a_declared_dependency():
    """barn.evaluate and tune show a bar by default, so a plain install has tqdm."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    deps = re.search(r"^dependencies = \[(.*?)\]", text, re.M | re.S).group(1)
    assert re.findall(r'"([a-z]+)', deps) == ["numpy", "scipy", "defusedxml", "tqdm"]


def test_cli_reproduce_without_the_extras_names_them_all_at_once():
    r = _run("from iaofc.cli import main\n"
             "sys.exit(main(['reproduce', 'static', '--out', '/nonexistent-iaofc-out']))\n")
    assert r.returncode == 2, r.stderr
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in r.stderr
    assert "matplotlib and pillow" in err[0] and "pip install 'iaofc[all]'" in err[0]


def test_cli_barn_without_matplotlib_writes_the_data_and_names_the_extra(tmp_path):
    out = tmp_path / "rep"
    r = _run("from iaofc.cli import main\n"
             "sys.exit(main(['barn', '--controller', 'apf', '--guidance', 'goal', '--worlds', '18,6', "
             f"'--runs', '1', '--out', {str(out)!r}]))\n", hide=("matplotlib", "PIL"))  # a plain install
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["per_world.csv", "report.md", "runs.csv"]
    assert "Gazebo + move_base" in (out / "report.md").read_text()
    err = [ln for ln in r.stderr.splitlines() if ln.startswith("iaofc")]
    assert len(err) == 1 and "pip install 'iaofc[plot]'" in err[0] and "Traceback" not in r.stderr
