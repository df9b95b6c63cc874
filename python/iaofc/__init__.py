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
import os
from pkgutil import extend_path
from typing import Any

# OpenMP threads that have finished their share wait for the next parallel region. libgomp's
# default is to spin for a while; when another process wants the same cores, the spinning
# thread takes their time slices, and 2 threads ran slower than 1 (IAO 50 x 100 beside one busy
# process: 2.08 s on 2 threads, 1.69 s on 1). Sleeping at once ("passive") removes that. libgomp
# reads this once, when the native module first loads it, so it is set here, before any native
# import, and only if the user chose nothing (their OMP_WAIT_POLICY / GOMP_SPINCOUNT win).
if "OMP_WAIT_POLICY" not in os.environ and "GOMP_SPINCOUNT" not in os.environ:
    os.environ["OMP_WAIT_POLICY"] = "PASSIVE"

# Lets a development build in <build>/iaofc/_core*.so be found when
# PYTHONPATH=python:<build> (how the sanitizer run and developers test a build).
__path__ = extend_path(__path__, __name__)


_SUBMODULES = ("fuzzy", "optim", "benchmarks", "sim", "tuning", "reproduce", "cli")
_FROM_TUNING = ("tune", "TuneResult")

__all__ = [*_SUBMODULES, *_FROM_TUNING, "__version__"]


def __getattr__(name: str) -> Any:
    # Lazy: `import iaofc` stays cheap (no matplotlib, no native module) until used.
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _FROM_TUNING:
        return getattr(importlib.import_module(f"{__name__}.tuning"), name)
    if name == "__version__":  # pyproject.toml's, as the build compiled it into the native module
        return importlib.import_module(f"{__name__}._core").__version__
    raise AttributeError(f"module 'iaofc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
