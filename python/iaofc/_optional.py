"""Optional dependencies: matplotlib (+ pillow) for plots; tqdm for progress bars.

``import iaofc.fuzzy`` / ``iaofc.sim`` / a tuning run need only numpy, so a robot's controller
does not carry a plotting stack. Using a plot without the extra raises an ImportError that names
it. tqdm is a dependency (small, pure Python, no dependencies of its own) because the default
calls show a bar (``progress=True``); should it still be missing (an install with ``--no-deps``),
a progress bar falls back to none, with a one-time notice.
"""
from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

EXTRAS = {"matplotlib": "plot", "PIL": "plot"}


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message names the pip extra."""


def require(module: str, what: str) -> ModuleType:
    """Import ``module`` or raise ImportError naming the pip extra that provides it."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        top = module.split(".")[0]
        extra = EXTRAS.get(top, "all")
        dist = {"PIL": "pillow"}.get(top, top)
        raise MissingExtra(f"{what} needs {dist}, an optional dependency of iaofc: "
                           f"pip install 'iaofc[{extra}]'") from exc


def require_matplotlib(what: str = "plotting") -> ModuleType:
    return require("matplotlib", what)


class _NoBar:
    """Stands in for a disabled tqdm bar (so no tqdm import when progress is off)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.n = 0

    def update(self, n: int = 1) -> None:
        self.n += n

    def set_postfix_str(self, *args: Any, **kwargs: Any) -> None:
        pass

    def set_postfix(self, *args: Any, **kwargs: Any) -> None:
        pass

    def set_description(self, *args: Any, **kwargs: Any) -> None:
        pass

    def refresh(self) -> None:
        pass

    def close(self) -> None:
        pass

    def __enter__(self) -> "_NoBar":
        return self

    def __exit__(self, *exc: Any) -> None:
        pass


_NOTICED_NO_TQDM = False


def progress_bar(*args: Any, disable: bool = False, **kwargs: Any) -> Any:
    """``tqdm.auto.tqdm(*args, **kwargs)``, or a silent stand-in when ``disable``. Without tqdm
    (a dependency, but an install may have skipped it): the stand-in, and a one-time notice on
    stderr naming the package."""
    global _NOTICED_NO_TQDM
    if disable:
        return _NoBar()
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if not _NOTICED_NO_TQDM:
            import sys

            _NOTICED_NO_TQDM = True
            print("iaofc: no progress bar: tqdm is not installed (pip install tqdm)", file=sys.stderr)
        return _NoBar()
    return tqdm(*args, **kwargs)
