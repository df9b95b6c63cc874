"""iaofc: interval type-2 fuzzy controllers for robot local path planning,
tuned by metaheuristics (IAO, AO, ...), on a native C++ core.

Subpackages (imported on first use):

- :mod:`iaofc.fuzzy`      the IT2 / type-1 fuzzy engine, MATLAB ``.fis`` files, the paper's controller
- :mod:`iaofc.optim`      IAO, AO and the comparison algorithms; ``minimize``
- :mod:`iaofc.benchmarks` the 23 classical benchmark functions F1-F23
- :mod:`iaofc.sim`        the Box2D navigation simulator, maps, baselines, episodes
- :mod:`iaofc.tuning`     tuning a controller's membership functions (``iaofc.tune``)
- :mod:`iaofc.reproduce`  the paper's tables and figures
"""
from __future__ import annotations

import importlib
from pkgutil import extend_path
from typing import Any

# Lets a development build in <build>/iaofc/_core*.so be found when
# PYTHONPATH=python:<build> (how the sanitizer run and developers test a build).
__path__ = extend_path(__path__, __name__)

__version__ = "0.1.0"

_SUBMODULES = ("fuzzy", "optim", "benchmarks", "sim", "tuning", "reproduce", "cli")
_FROM_TUNING = ("tune", "TuneResult")

__all__ = [*_SUBMODULES, *_FROM_TUNING, "__version__"]


def __getattr__(name: str) -> Any:
    # Lazy: `import iaofc` stays cheap (no matplotlib, no native module) until used.
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _FROM_TUNING:
        return getattr(importlib.import_module(f"{__name__}.tuning"), name)
    raise AttributeError(f"module 'iaofc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
