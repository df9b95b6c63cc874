"""Deprecated alias of :mod:`iaofc.reproduce.navigation` (the paper's figures moved to the reproduction);
removed in the next release."""
from __future__ import annotations

import importlib
import warnings
from typing import Any


def __getattr__(name: str) -> Any:
    if name.startswith("__"):
        raise AttributeError(name)
    warnings.warn("iaofc.sim.report is deprecated; use iaofc.reproduce.navigation", DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module("iaofc.reproduce.navigation"), name)
