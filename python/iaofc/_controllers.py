"""The one way a controller argument becomes a native object.

Every function that takes a controller (``iaofc.tune``, ``evaluate_controller``,
``iaofc.sim.run_episode`` / ``run_batch``, the reproduction, the CLI) accepts the same things:
a preset name (``table1``, ``table7``: the paper's controllers), a MATLAB ``.fis`` path, an
:class:`iaofc.fuzzy.FuzzySystem` (or the native one), and, where a robot is driven, a simulator
controller (:class:`iaofc.sim.FuzzyController`, ``DWA``, ``APF`` or a native one). Objects are
recognised by type and by their public ``native`` property, never by private attributes.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

__all__ = ["PRESETS", "ControllerNotFoundError", "load_system", "as_system", "native_system",
           "native_controller"]

PRESETS = {"table1": 1, "table7": 7}


class ControllerNotFoundError(FileNotFoundError, TypeError):
    """A controller given as a string that names neither a preset nor a file. A FileNotFoundError
    (what loading a missing ``.fis`` file raises) and a TypeError (what a function that drives
    controllers raises for an argument that is not one)."""


def load_system(spec: str | os.PathLike) -> Any:
    """``table1`` / ``table7`` (the paper's presets) or a MATLAB ``.fis`` file, as an
    :class:`iaofc.fuzzy.FuzzySystem`."""
    from ._core import fuzzy as _cf
    from .fuzzy import FuzzySystem

    s = str(spec)
    if s.lower() in PRESETS:
        return FuzzySystem.from_native(_cf.paper_controller(PRESETS[s.lower()]))
    p = Path(s)
    if not p.exists():
        raise ControllerNotFoundError(f"controller {s!r}: no such file (or use 'table1' / 'table7')")
    if p.is_dir():
        raise IsADirectoryError(f"controller {s!r} is a folder, expected a .fis file")
    try:
        return FuzzySystem.from_native(_cf.parse_fis(p.read_text()))
    except ValueError as exc:
        raise ValueError(f"controller {s}: {exc}") from None


def _native_of(obj: Any) -> Any:
    """``obj.native`` if obj has that public property, else None."""
    try:
        return getattr(obj, "native", None)
    except Exception:  # a property that fails is not a native object
        return None


def native_system(obj: Any) -> Any:
    """The native ``iaofc._core.fuzzy.FuzzySystem`` for a FuzzySystem (native or not), a preset
    name or a ``.fis`` path. TypeError for anything else."""
    from ._core import fuzzy as _cf

    if isinstance(obj, _cf.FuzzySystem):
        return obj
    if isinstance(obj, (str, os.PathLike)):
        return load_system(obj).native
    inner = _native_of(obj)
    if isinstance(inner, _cf.FuzzySystem):
        return inner
    raise TypeError(f"expected a FuzzySystem (or a preset name or .fis path), got {type(obj).__name__}")


def as_system(obj: Any) -> Any:
    """An :class:`iaofc.fuzzy.FuzzySystem` for a preset name or ``.fis`` path; a FuzzySystem
    (native or not) is returned as it is after its type is checked."""
    if isinstance(obj, (str, os.PathLike)):
        return load_system(obj)
    native_system(obj)  # type check
    return obj


def native_controller(obj: Any) -> Any:
    """The native ``iaofc._core.sim.Controller`` that drives the robot for ``obj``: a simulator
    controller (its native object), or a fuzzy system / preset / ``.fis`` path driven by a
    FuzzyController with the default speed law."""
    from ._core import sim as _sim

    if isinstance(obj, _sim.Controller):
        return obj
    inner = _native_of(obj)
    if isinstance(inner, _sim.Controller):
        return inner
    try:
        system = native_system(obj)
    except ControllerNotFoundError:
        raise
    except TypeError:
        raise TypeError("controller: expected a FuzzySystem, iaofc.sim.FuzzyController, DWA or APF, "
                        f"got {type(obj).__name__}") from None
    from .sim.controllers import FuzzyController

    return FuzzyController(system).native
