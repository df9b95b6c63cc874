"""Turning what users pass (names, paths, objects) into the native objects tuning needs.

Kept in one place so that ``tune``, the reproduction and the CLI accept the same things:
controllers as FuzzySystem objects, ``.fis`` paths, or the presets ``table1`` / ``table7``;
maps as Map objects, built-in names (``static-complex``), or JSON paths.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any, Sequence

PRESETS = {"table1": 1, "table7": 7}


# ------------------------------------------------------------------ controllers

def native_system(obj: Any) -> Any:
    """The native ``_core.fuzzy.FuzzySystem`` behind ``obj``."""
    from .._core import fuzzy as _cf

    if isinstance(obj, _cf.FuzzySystem):
        return obj
    for attr in ("_native", "native", "_system"):
        inner = getattr(obj, attr, None)
        if isinstance(inner, _cf.FuzzySystem):
            return inner
    if isinstance(obj, (str, os.PathLike)):
        return native_system(load_controller(obj))
    raise TypeError(f"expected a FuzzySystem (or a .fis path), got {type(obj).__name__}")


def wrap_system(native: Any) -> Any:
    """The user-facing FuzzySystem for a native one."""
    return native


def as_controller(obj: Any) -> Any:
    if isinstance(obj, (str, os.PathLike)):
        return load_controller(obj)
    native_system(obj)  # type check
    return obj


def load_controller(spec: str | os.PathLike) -> Any:
    """``table1`` / ``table7`` (the paper's presets) or a MATLAB ``.fis`` file."""
    from .._core import fuzzy as _cf

    s = str(spec)
    if s.lower() in PRESETS:
        return wrap_system(_cf.paper_controller(PRESETS[s.lower()]))
    p = Path(s)
    if not p.exists():
        raise FileNotFoundError(f"controller {s!r}: no such file (or use 'table1' / 'table7')")
    if p.is_dir():
        raise IsADirectoryError(f"controller {s!r} is a folder, expected a .fis file")
    try:
        return wrap_system(_cf.parse_fis(p.read_text()))
    except ValueError as exc:
        raise ValueError(f"controller {s}: {exc}") from None


def fis_text(controller: Any) -> str:
    return native_system(controller).to_fis()


def parse_fis_text(text: str) -> Any:
    from .._core import fuzzy as _cf

    return wrap_system(_cf.parse_fis(text))
