"""iaofc.sim: the Box2D navigation simulator (docs/sim.md).

Maps (:func:`load_map`, :func:`builtin_maps`, :func:`random_map`; :func:`path_exists` and
:func:`free_space_path`, the static free-space check), controllers (a FuzzySystem,
:class:`FuzzyController`, the :class:`DWA` and :class:`APF` baselines, the native registry's kinds as
:class:`NativeController`, a controller written in
Python as a :class:`Controller` subclass, a numpy policy as :class:`PolicyController`; every name
in :data:`CONTROLLERS`), episodes
(:func:`run_episode`, :func:`run_batch`), Gazebo worlds (:func:`load_gazebo_world`) and the
BARN benchmark (:mod:`iaofc.sim.barn`, docs/barn.md). Plots are in :mod:`iaofc.sim.plotting`; the example
report is :mod:`iaofc.reproduce.navigation` (``iaofc.sim.report``: its deprecated alias).
"""
from .controllers import APF, CONTROLLERS, DWA, Controller, FuzzyController, MoveBase, NativeController, as_controller
from .episode import OPTION_NAMES, SENSOR_KINDS, BatchResult, Episode, run_batch, run_episode
from .gazebo import load_gazebo_world
from .maps import Map, builtin_maps, free_space_path, load_map, path_exists, random_map
from .policy import PolicyController

__all__ = ["Map", "load_map", "load_gazebo_world", "builtin_maps", "random_map", "path_exists", "free_space_path",
           "Controller", "FuzzyController", "DWA", "APF", "MoveBase", "NativeController", "PolicyController", "CONTROLLERS",
           "as_controller", "Episode", "BatchResult", "run_episode", "run_batch", "OPTION_NAMES", "SENSOR_KINDS"]


def __getattr__(name: str):
    # iaofc.sim.plotting / .report / .barn / .dynabarn on first use (keeps matplotlib out of `import iaofc.sim`).
    if name in ("plotting", "report", "barn", "dynabarn"):
        import importlib

        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
