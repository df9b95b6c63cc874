"""Run the README's Python snippets as a user would, in order, in one namespace.

Each ```python block starts with a comment saying what it needs: "# plain install" (what
`pip install iaofc` brings) or "# needs iaofc[EXTRA]". A block whose extra is not installed is
skipped and said so; any other failure exits 1 with its traceback. scripts/check-bare-install
runs this in a bare virtual environment holding only the wheel and its declared dependencies.

    python scripts/readme_snippets.py [README.md]
"""
from __future__ import annotations

import importlib.util
import os
import re
import sys
import tempfile
import time
import traceback
from pathlib import Path

#: The modules each extra of pyproject.toml provides (a block needing it runs if they import).
EXTRA_MODULES = {"plot": ("matplotlib", "PIL"), "gym": ("gymnasium",), "dask": ("distributed",),
                 "all": ("matplotlib", "PIL")}


def blocks(text: str) -> list[tuple[int, str, str | None]]:
    """(line number, code, extra or None for a plain-install block) of each ```python block."""
    out = []
    for m in re.finditer(r"^```python\n(.*?)^```", text, re.M | re.S):
        code = m.group(1)
        first = code.splitlines()[0] if code.strip() else ""
        need = re.match(r"#\s*needs\s+iaofc\[(\w+)\]", first)
        if not need and not re.match(r"#\s*plain install", first):
            raise SystemExit(f"README line {text[:m.start()].count(chr(10)) + 1}: a python block must start "
                             "with '# plain install' or '# needs iaofc[EXTRA]'")
        out.append((text[:m.start()].count("\n") + 2, code, need.group(1) if need else None))
    return out


def have(extra: str) -> bool:
    if extra not in EXTRA_MODULES:
        raise SystemExit(f"unknown extra iaofc[{extra}] (known: {', '.join(EXTRA_MODULES)})")
    return all(importlib.util.find_spec(m) is not None for m in EXTRA_MODULES[extra])


def main(argv: list[str]) -> int:
    args = list(argv)
    readme = Path(args[0] if args else Path(__file__).resolve().parents[1] / "README.md").resolve()
    bs = blocks(readme.read_text())
    ns: dict = {"__name__": "__readme__"}
    os.chdir(tempfile.mkdtemp(prefix="iaofc-readme-"))  # snippets write files (tuned.fis)
    for line, code, extra in bs:
        where = f"{readme.name} line {line}"
        if extra is not None and not have(extra):
            print(f"{where}: skipped (needs iaofc[{extra}], not installed)", flush=True)
            continue
        t = time.perf_counter()
        try:
            exec(compile(code, where, "exec"), ns)
        except Exception:
            traceback.print_exc()
            print(f"{where}: FAILED ({'plain install' if extra is None else f'iaofc[{extra}]'})", flush=True)
            return 1
        print(f"{where}: ok ({time.perf_counter() - t:.1f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
