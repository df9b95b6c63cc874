"""The generated type stubs of the native module (nanobind's stubgen, written by the build)
against the golden copies in tests/python/stubs/: a change to the bindings' signatures or
docstrings shows up here as a diff to review. After an intended change, refresh the golden
copies with

    IAOFC_UPDATE_STUBS=1 .venv/bin/python -m pytest tests/python/test_stubs.py

(stubgen's output depends on the nanobind version, which scripts/setup and pyproject.toml pin)."""
from __future__ import annotations

import ast
import difflib
import importlib
import os
import shutil
from pathlib import Path

import pytest

import iaofc._core

# The sanitizer build cannot import its module at build time, so it writes no stubs;
# scripts/test --sanitize says so with IAOFC_NO_STUBS=1.
pytestmark = pytest.mark.skipif(bool(os.environ.get("IAOFC_NO_STUBS")),
                                reason="this build generates no stubs (sanitizer build)")

GOLDEN = Path(__file__).parent / "stubs"
GENERATED = Path(iaofc._core.__file__).parent / "_core"
MODULES = ["__init__", "fuzzy", "optim", "sim", "tuning"]


def _generated(name: str) -> Path:
    p = GENERATED / f"{name}.pyi"
    if not p.exists():
        pytest.fail(f"the build wrote no stub {p} (nanobind_add_stub in CMakeLists.txt)")
    return p


@pytest.mark.parametrize("name", MODULES)
def test_stub_matches_golden(name):
    gen = _generated(name).read_text()
    gold_path = GOLDEN / f"{name}.pyi"
    if os.environ.get("IAOFC_UPDATE_STUBS"):
        GOLDEN.mkdir(exist_ok=True)
        shutil.copyfile(_generated(name), gold_path)
    gold = gold_path.read_text()
    if gen != gold:
        diff = "".join(difflib.unified_diff(gold.splitlines(True), gen.splitlines(True),
                                            f"golden/{name}.pyi", f"generated/{name}.pyi"))
        pytest.fail(f"the stub of iaofc._core.{name} changed (refresh with IAOFC_UPDATE_STUBS=1 "
                    f"if intended):\n{diff}")


@pytest.mark.parametrize("name", MODULES[1:])
def test_stub_declares_every_public_native_name(name):
    """Every public attribute of the runtime submodule is declared in its stub, and the stub is
    valid Python."""
    tree = ast.parse(_generated(name).read_text())
    declared = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            declared.add(node.name)
        elif isinstance(node, ast.Assign):
            declared.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            declared.add(node.target.id)
    mod = importlib.import_module(f"iaofc._core.{name}")
    public = {n for n in dir(mod) if not n.startswith("_")}
    assert public - declared == set()
