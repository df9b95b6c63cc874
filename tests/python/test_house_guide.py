"""The guide to extending (docs/development.md, "Extending iaofc"; issue 21 item 7), enforced where a
test can: every registered optimizer and controller is documented and tested, and the docs' claims
about the build (one include for the simulator, ruff's line length) hold."""
from __future__ import annotations

import pathlib
import re
from pathlib import Path

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"


def _test_sources() -> str:
    files = [*(REPO / "tests" / "python").glob("test_*.py"), *(REPO / "tests" / "cpp").glob("test_*.cpp")]
    return "\n".join(f.read_text(encoding="utf-8") for f in files)


TESTS = _test_sources()


def test_the_guide_has_a_checklist_per_kind():
    text = (DOCS / "development.md").read_text(encoding="utf-8")
    guide = text[text.index("## Extending iaofc"):]
    for kind in ("**An optimizer**", "**A controller**", "**A sensor**", "**A robot preset**"):
        assert kind in guide
        body = guide[guide.index(kind):]
        assert re.search(r"^1\. ", body, re.M)


def test_every_registered_optimizer_is_documented_and_tested():
    optim = pytest.importorskip("iaofc.optim")
    table = (DOCS / "optim.md").read_text(encoding="utf-8")
    table = table[table.index("## Algorithms"):table.index("### AO")]
    names = list(optim.methods())
    assert len(names) >= 10
    for name in names:
        assert f"`{name}`" in table, f"{name}: no row in docs/optim.md's table of algorithms"
        assert f'"{name}"' in TESTS, f"{name}: no test names it"


def test_every_registered_controller_is_documented_and_tested():
    from iaofc.sim.controllers import CONTROLLERS

    text = (DOCS / "sim.md").read_text(encoding="utf-8")
    table = text[text.index("**Controllers by name**"):text.index("## World")]
    rows = re.findall(r"^\| `([a-z0-9_]+)` \|", table, re.M)
    assert rows == list(CONTROLLERS)  # every name, in the registry's order, and no other
    for name in CONTROLLERS:
        assert f'"{name}"' in TESTS, f"{name}: no test names it"


def test_every_registered_sensor_is_documented_and_tested():
    from iaofc.sim import SENSOR_KINDS

    text = (DOCS / "sim.md").read_text(encoding="utf-8")
    table = text[text.index("**Sensors by name**\n"):]
    table = table[:table.index("\n\n", table.index("| ---"))]
    rows = re.findall(r"^\| `([a-z0-9_]+)` \|", table, re.M)
    assert rows == list(SENSOR_KINDS)  # every kind, in the registry's order, and no other
    for name in SENSOR_KINDS:
        assert f'"{name}"' in TESTS, f"{name}: no test names it"
        for opt in SENSOR_KINDS[name]["options"]:  # each option is documented in its row
            row = next(line for line in table.splitlines() if line.startswith(f"| `{name}` |"))
            assert f"`{opt['name']}`" in row, f"{name}.{opt['name']}: not in its row of docs/sim.md"


def test_every_native_kind_documents_its_options():
    from iaofc.sim.controllers import controller_kinds

    text = (DOCS / "sim.md").read_text(encoding="utf-8")
    controllers = text[text.index("## Controllers"):text.index("**Controllers by name**")]
    for kind, info in controller_kinds().items():
        assert f"`{kind}`" in controllers, f"{kind}: no section in docs/sim.md's Controllers"
        for option in info["options"]:
            assert f"`{option}`" in controllers, f"{kind}: option {option} is not documented"


def _includes(path: pathlib.Path) -> list[pathlib.Path]:
    out = []
    for inc in re.findall(r'^#include "(iaofc/[^"]+)"', path.read_text(encoding="utf-8"), re.M):
        out.append(REPO / "cpp" / inc)
    return out


def test_sim_hpp_reaches_every_header_of_the_simulator():
    top = REPO / "cpp" / "iaofc" / "sim" / "sim.hpp"
    seen, todo = set(), [top]
    while todo:
        h = todo.pop()
        if h in seen or not h.exists():
            continue
        seen.add(h)
        todo.extend(_includes(h))
    # The internal headers (not installed: CMakeLists.txt's IAOFC_INTERNAL_HEADERS) stay out of it.
    cmake = (REPO / "CMakeLists.txt").read_text(encoding="utf-8")
    internal = {Path(h).name for h in re.search(r"set\(IAOFC_INTERNAL_HEADERS ([^)]*)\)", cmake).group(1).split()
                if h.startswith("sim/")}
    assert internal == {"flat_tree.hpp", "box2d_access.hpp"}
    missing = sorted(p.name for p in top.parent.glob("*.hpp") if p not in seen and p.name not in internal)
    assert missing == []
    assert not internal & {h.name for h in seen}  # sim.hpp does not reach an internal header


def test_the_documented_ruff_line_length_is_the_configured_one():
    cfg = re.search(r"^line-length = (\d+)", (REPO / "pyproject.toml").read_text(encoding="utf-8"), re.M)
    doc = re.search(r"line length (\d+)\)", (DOCS / "development.md").read_text(encoding="utf-8"))
    assert cfg and doc and cfg.group(1) == doc.group(1)


def test_the_documented_internal_headers_are_the_cmake_list():
    cmake = (REPO / "CMakeLists.txt").read_text(encoding="utf-8")
    listed = re.search(r"set\(IAOFC_INTERNAL_HEADERS ([^)]*)\)", cmake).group(1).split()
    doc = (DOCS / "development.md").read_text(encoding="utf-8")
    for h in listed:
        assert f"`{h}`" in doc, h
    assert "iaofc::core," not in doc  # there is no such target
