"""Layers that hold in Python (issue 21, item 4), read from the sources' syntax trees (ast), not
their text: imports point down the package's layer order (docs/development.md, Layout), no module
imports another package's private module or name, and the import graph has no cycle, neither at
module level nor counting the imports inside functions."""
from __future__ import annotations

import ast
import pathlib

import pytest

import iaofc

ROOT = pathlib.Path(iaofc.__file__).resolve().parent

# The layer of each part of the package, lowest first. A module imports only from lower layers
# or from its own part. The neutral private modules (layers 0, 1) import nothing above them.
LAYERS: dict[str, int] = {
    "iaofc": 0,  # the root package imports its subpackages lazily, by name (importlib)
    "iaofc._core": 0, "iaofc._checks": 0, "iaofc._io": 0, "iaofc._optional": 0, "iaofc._moved": 0,
    "iaofc._optimize_result": 0,
    "iaofc._tables": 1,
    "iaofc.fuzzy": 2, "iaofc.optim": 2,
    "iaofc.benchmarks": 3, "iaofc._controllers": 3,
    "iaofc.sim": 4,
    "iaofc.tuning": 5, "iaofc.gym": 5,
    "iaofc.reproduce": 6,
    "iaofc.cli": 7,
    "iaofc.__main__": 8,
}
# Private modules every layer may import: the neutral helpers and the native extension.
NEUTRAL_PRIVATE = {name for name, layer in LAYERS.items() if name.startswith("iaofc._")} - {"iaofc.__main__"}
# A private import across packages that remains, with its reason (removed when it goes).
KNOWN_PRIVATE: dict[tuple[str, str], str] = {}


def _modules() -> dict[str, pathlib.Path]:
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = list(f.relative_to(ROOT.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = f
    return out


MODULES = _modules()


def _package(module: str) -> str:
    f = MODULES[module]
    return module if f.name == "__init__.py" else module.rpartition(".")[0]


class Import:
    def __init__(self, source: str, target: str, name: str | None, in_function: bool, line: int):
        self.source, self.target, self.name, self.in_function, self.line = source, target, name, in_function, line

    def __repr__(self) -> str:
        what = f"{self.target}.{self.name}" if self.name else self.target
        return f"{self.source}:{self.line} imports {what}"


def _imports(module: str) -> list[Import]:
    """Every import of an iaofc module in `module`, resolved to absolute names. `from X import y`
    is an import of the module X.y when that is a module, else of the name y from X. Imports under
    `if TYPE_CHECKING:` are not made at run time and are skipped."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    pkg = _package(module).split(".")
    out: list[Import] = []

    def add(n: ast.Import | ast.ImportFrom, in_function: bool) -> None:
        if isinstance(n, ast.Import):
            for a in n.names:
                if a.name.split(".")[0] == "iaofc":
                    out.append(Import(module, a.name, None, in_function, n.lineno))
            return
        if n.level:
            target = ".".join(pkg[:len(pkg) - n.level + 1] + ([n.module] if n.module else []))
        else:
            target = n.module or ""
        if target.split(".")[0] != "iaofc":
            return
        for a in n.names:
            full = f"{target}.{a.name}"
            if full in MODULES or full.startswith("iaofc._core."):
                out.append(Import(module, full, None, in_function, n.lineno))
            else:
                out.append(Import(module, target, a.name, in_function, n.lineno))

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                for s in child.orelse:
                    visit(s, in_function)
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                add(child, in_function)
            visit(child, in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)))

    visit(tree, False)
    return out


IMPORTS = {m: _imports(m) for m in MODULES}


def _part(module: str) -> str:
    """The entry of LAYERS a module belongs to (its longest prefix)."""
    parts = module.split(".")
    for k in range(len(parts), 0, -1):
        name = ".".join(parts[:k])
        if name in LAYERS:
            return name
    raise AssertionError(f"{module}: no layer assigned in LAYERS (add it)")


def _is_private(module: str) -> bool:
    return any(p.startswith("_") and not p.startswith("__") for p in module.split(".")[1:])


def test_every_module_has_a_layer_and_the_parser_sees_imports():
    for m in MODULES:
        _part(m)
    # the parser resolves relative imports, inside functions too (a check of the checker)
    sim_imports = {(i.target, i.in_function) for i in IMPORTS["iaofc.sim.episode"]}
    assert ("iaofc.sim.controllers", False) in sim_imports and ("iaofc._core.sim", False) in sim_imports
    cli = {i.target for i in IMPORTS["iaofc.cli"] if i.in_function}
    assert "iaofc.sim.barn" in cli


def test_imports_point_down_the_layers():
    bad = []
    for m, imps in IMPORTS.items():
        here = LAYERS[_part(m)]
        for i in imps:
            there = _part(i.target)
            if there == _part(m):
                continue  # within a part (a package's own modules)
            if LAYERS[there] >= here:
                bad.append(f"{i} (layer {LAYERS[there]} from layer {here})")
    assert bad == []


def test_no_private_module_or_name_of_another_package_is_imported():
    bad, known = [], set()
    for m, imps in IMPORTS.items():
        for i in imps:
            if _part(i.target) == _part(m) or i.target in NEUTRAL_PRIVATE or i.target.startswith("iaofc._core"):
                continue
            private_name = i.name is not None and i.name.startswith("_") and not i.name.startswith("__")
            if _is_private(i.target) or private_name:
                if (m, i.target) in KNOWN_PRIVATE:
                    known.add((m, i.target))
                else:
                    bad.append(repr(i))
    assert bad == []
    assert known == set(KNOWN_PRIVATE), "a known private import is gone: remove it from KNOWN_PRIVATE"


def _graph(with_functions: bool) -> dict[str, set[str]]:
    g: dict[str, set[str]] = {m: set() for m in MODULES}
    for m, imps in IMPORTS.items():
        for i in imps:
            if i.in_function and not with_functions:
                continue
            t = i.target
            while t not in MODULES and "." in t:
                t = t.rpartition(".")[0]
            if t in MODULES and t != m:
                g[m].add(t)
            # importing a.b.c first runs the packages a.b and a (unless m is inside them)
            p = t.rpartition(".")[0]
            while p:
                if p in MODULES and not (m + ".").startswith(p + "."):
                    g[m].add(p)
                p = p.rpartition(".")[0]
    return g


def _cycle(g: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(v: str) -> list[str] | None:
        state[v] = 1
        stack.append(v)
        for w in sorted(g[v]):
            if state.get(w) == 1:
                return stack[stack.index(w):] + [w]
            if w not in state:
                c = dfs(w)
                if c:
                    return c
        stack.pop()
        state[v] = 2
        return None

    for v in sorted(g):
        if v not in state:
            c = dfs(v)
            if c:
                return c
    return None


@pytest.mark.parametrize("with_functions", [False, True], ids=["module level", "with function-level imports"])
def test_the_import_graph_has_no_cycle(with_functions):
    assert _cycle(_graph(with_functions)) is None


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_policy_reads_no_private_attribute_of_the_vector_env():
    # the old PolicyController stepped vector_env's private `_actions`; a Controller needs none
    tree = ast.parse(MODULES["iaofc.sim.policy"].read_text(encoding="utf-8"))
    private = [n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and n.attr.startswith("_")
               and not n.attr.startswith("__") and not (isinstance(n.value, ast.Name) and n.value.id in ("self", "_sim"))]
    assert private == []
