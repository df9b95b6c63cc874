"""Deprecated alias of :mod:`iaofc.reproduce.controller` (the paper's figures moved to the reproduction);
removed in the next release."""
from __future__ import annotations

import importlib
import warnings
from typing import Any


def __getattr__(name: str) -> Any:
    if name.startswith("__"):
        raise AttributeError(name)
    warnings.warn("iaofc.fuzzy.report is deprecated; use iaofc.reproduce.controller", DeprecationWarning, stacklevel=2)
    return getattr(importlib.import_module("iaofc.reproduce.controller"), name)
