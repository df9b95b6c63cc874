"""The README's first evaluate example shows a telling output, and the numbers it prints are true."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from iaofc.fuzzy import paper_controller

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_evaluate_example_is_true_and_not_degenerate():
    text = README.read_text()
    block = re.search(r"## Using it.*?```python\n(.*?)```", text, re.S).group(1)
    x = ast.literal_eval(re.search(r"^x = (\[[^\]]*\])", block, re.M).group(1))
    y_doc = float(re.search(r"^fis\.evaluate\(x\)\s+# ([-0-9.]+)", block, re.M).group(1))
    tup = re.search(r"^fis\.evaluate\(x, interval=True\)\s+# \(([^)]*)\)", block, re.M).group(1)
    interval_doc = [float(v) for v in tup.split(",")]
    fis = paper_controller(table=1)
    y, yl, yr = fis.evaluate(x, interval=True)
    assert abs(y) > 0.1  # the degenerate all-clear input gave exactly 0.0
    assert y == pytest.approx(y_doc, abs=5e-5)
    assert [y, yl, yr] == pytest.approx(interval_doc, abs=5e-5)
    assert yl < y < yr
    assert "fis.trace(x)" in block and fis.trace(x).firing_upper.max() > 0


def _snippets():
    import importlib.util

    spec = importlib.util.spec_from_file_location("readme_snippets", README.parent / "scripts" / "readme_snippets.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_readme_snippet_says_which_extra_it_needs():
    """The README says which snippets need which extra, and the extras it names exist."""
    import tomllib

    snip = _snippets()
    blocks = snip.blocks(README.read_text())
    assert len(blocks) >= 3
    extras = tomllib.loads((README.parent / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    for line, _code, extra in blocks:
        if extra is not None:
            assert extra in extras and extra in snip.EXTRA_MODULES, (line, extra)
    needs = {extra for _, _, extra in blocks}
    assert None in needs and "gym" in needs  # plain-install blocks, and the Gymnasium one
    gym_block = next(code for _, code, extra in blocks if extra == "gym")
    assert "import gymnasium" in gym_block
    for _, code, extra in blocks:  # a plain-install block imports no extra
        if extra is None:
            assert not re.search(r"^\s*(import|from)\s+(matplotlib|gymnasium|PIL)", code, re.M)


@pytest.mark.slow
def test_readme_snippets_run_without_the_extras(tmp_path):
    """The README's plain-install snippets run with matplotlib, pillow and gymnasium hidden (what a
    plain install lacks); scripts/check-bare-install does the same in a real bare environment."""
    import os
    import subprocess
    import sys

    code = ("import sys, runpy\n"
            "for m in ('matplotlib', 'PIL', 'gymnasium'): sys.modules[m] = None\n"
            f"sys.argv = ['readme_snippets.py', {str(README)!r}]\n"
            f"runpy.run_path({str(README.parent / 'scripts' / 'readme_snippets.py')!r}, run_name='__main__')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                       timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("README.md line")]
    assert [ln.split(": ")[1].split(" ")[0] for ln in lines] == ["ok", "ok", "skipped"], lines
