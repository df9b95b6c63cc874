"""The one way a controller argument becomes a native object, and the fuzzy systems known by name.

Every function that takes a controller (``iaofc.tune``, ``evaluate_controller``,
``iaofc.sim.run_episode`` / ``run_batch``, the reproduction, the CLI) accepts the same things:
a preset name, a MATLAB ``.fis`` path, an :class:`iaofc.fuzzy.FuzzySystem` (or the native one),
and, where a robot is driven, a simulator controller (:class:`iaofc.sim.FuzzyController`,
``DWA``, ``APF``, a Python :class:`iaofc.sim.Controller` or a native one). Objects are
recognised by type and by their public ``native`` property, never by private attributes.

:data:`SYSTEM_PRESETS` names the fuzzy systems; :data:`iaofc.sim.controllers.CONTROLLERS`, the
registry of every controller name (the CLI, ``barn.controller`` and ``as_controller`` read it),
drives each of them and adds the ones that are not a fuzzy system (``type1``, ``dwa``, ``apf``,
``move_base`` and the native registry's kinds).
This module sits just above :mod:`iaofc.fuzzy` and imports nothing of the simulator's Python
layer, so both the simulator and the tuning layer build on it.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ._core import fuzzy as _cf
from ._core import sim as _sim
from .fuzzy import FuzzySystem, formats, paper_controller, read_fis

__all__ = ["SYSTEM_PRESETS", "PRESETS", "SystemPreset", "ControllerNotFoundError", "load_system", "as_system",
           "native_system", "native_controller", "TUNED_FIS", "TUNED_KNOWN_MAP_FIS", "TUNED_SHIELD_FIS"]

#: The shipped IAO-tuned controller for BARN under the challenge's conditions (docs/barn.md),
#: with its options beside it (.json); and the earlier one tuned with the true map's path (known map).
TUNED_FIS = Path(__file__).resolve().parent / "data" / "barn" / "iaofc_barn.fis"
TUNED_KNOWN_MAP_FIS = TUNED_FIS.with_name("iaofc_barn_known_map.fis")
#: The same tuned once more with the safety shield on (run it with the shield: its options).
TUNED_SHIELD_FIS = TUNED_FIS.with_name("iaofc_barn_shield.fis")


@dataclass(frozen=True)
class SystemPreset:
    """A fuzzy system known by name: what it is, and how to build it."""

    name: str
    description: str
    build: Callable[[], FuzzySystem]


SYSTEM_PRESETS: dict[str, SystemPreset] = {p.name: p for p in (
    SystemPreset("table1", "the paper's IT2 controller with Table 1's MFs (untuned)", lambda: paper_controller(1)),
    SystemPreset("table7", "the paper's IT2 controller with Table 7's MFs (tuned in the paper)",
                 lambda: paper_controller(7)),
    SystemPreset("tuned", "the shipped IAO-tuned Table 1 for BARN under the challenge's conditions, with "
                          "the safety shield (docs/barn.md; run it with iaofc.sim.barn.tuned_options(), "
                          "which turn the shield on)", lambda: read_fis(TUNED_FIS)),
    SystemPreset("tuned_known_map", "KNOWN MAP: the earlier IAO-tuned Table 1 for BARN, tuned and reported with "
                                    "the true map's path (iaofc.sim.barn.tuned_options('tuned_known_map'))",
                 lambda: read_fis(TUNED_KNOWN_MAP_FIS)),
    SystemPreset("tuned_shield", "the earlier tuned controller with the safety shield, tuned under jackal_challenge "
                                 "(exact turns); the start of tuned's tuning (docs/barn.md; run it with "
                                 "iaofc.sim.barn.tuned_options('tuned_shield'))",
                 lambda: read_fis(TUNED_SHIELD_FIS)),
)}
#: The paper's two tables by preset name (tuning reads the table number).
PRESETS = {"table1": 1, "table7": 7}


class ControllerNotFoundError(FileNotFoundError, TypeError):
    """A controller given as a string that names neither a preset nor a file. A FileNotFoundError
    (what loading a missing ``.fis`` file raises) and a TypeError (what a function that drives
    controllers raises for an argument that is not one)."""


def _preset_names() -> str:
    return ", ".join(repr(n) for n in SYSTEM_PRESETS)


def load_system(spec: str | os.PathLike) -> FuzzySystem:
    """A preset name (:data:`SYSTEM_PRESETS`) or a MATLAB ``.fis`` file, as an
    :class:`iaofc.fuzzy.FuzzySystem`."""
    s = str(spec)
    preset = SYSTEM_PRESETS.get(s.lower()) if isinstance(spec, str) else None
    if preset is not None:
        return preset.build()
    p = Path(s)
    if not p.exists():
        raise ControllerNotFoundError(f"controller {s!r}: no such file (or use a preset: {_preset_names()})")
    if p.is_dir():
        raise IsADirectoryError(f"controller {s!r} is a folder, expected a .fis file")
    if not p.is_file():  # a FIFO would block the read, /dev/zero never end
        raise ValueError(f"controller {s}: not a regular file, expected a .fis file")
    try:
        return FuzzySystem.from_native(formats.parse_fis(p.read_text()))  # warns on mislabelled MF lines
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
    controller (native, a Python subclass, or a wrapper's ``native``), or a fuzzy system /
    system preset / ``.fis`` path driven by a FuzzyController with the default speed law.
    Names of controllers that are not fuzzy systems (``dwa``, ...) are
    :func:`iaofc.sim.as_controller`'s."""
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
        raise TypeError("controller: expected a FuzzySystem, iaofc.sim.FuzzyController, DWA, APF or "
                        f"iaofc.sim.Controller, got {type(obj).__name__}") from None
    return _sim.FuzzyController(system)
