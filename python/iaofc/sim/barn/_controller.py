"""Controllers for BARN by name (:func:`controller`), the shipped tuned one included."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..controllers import CONTROLLERS as _REGISTRY
from ._archive import _DATA

#: Names :func:`controller` knows (the CLI's --controller choices besides a .fis file).
CONTROLLERS = tuple(_REGISTRY)  # the registry of iaofc.sim.controllers
#: The shipped tuned controllers and their files (data/barn/<file>.fis and .json): ``tuned``
#: under the challenge's conditions, ``tuned_known_map`` the earlier one with the true map's path.
TUNED_CONTROLLERS: dict[str, str] = {"tuned": "iaofc_barn", "tuned_known_map": "iaofc_barn_known_map",
                                     "tuned_shield": "iaofc_barn_shield"}


def tuned_options(name: str = "tuned") -> dict:
    """The episode options a shipped tuned controller (:data:`TUNED_CONTROLLERS`) is reported
    with (docs/barn.md, "Measured results"): pass them to :func:`evaluate` with
    ``controller(name)`` to get its row again. ``tuned_known_map``'s include ``robot="jackal"``
    and ``guidance="path"`` (a known-map result)."""
    import json

    if name not in TUNED_CONTROLLERS:
        raise ValueError(f"tuned_options: expected one of {', '.join(TUNED_CONTROLLERS)}, got {name!r}")
    return dict(json.loads((_DATA / f"{TUNED_CONTROLLERS[name]}.json").read_text())["options"])
# DWA's and APF's defaults are in the paper's map units (robot radius 5); on BARN (metres) their
# lengths are scaled by the ratio of robot radii, 0.267 / 5.
_LENGTH_SCALE = 0.267 / 5.0


def controller(name: "str | os.PathLike") -> Any:
    """A controller for BARN by name (:data:`iaofc.sim.controllers.CONTROLLERS`: ``table1`` (the
    paper's IT2 Table 1), ``table7``, ``type1`` (Table 1's type-1 version), ``dwa`` / ``apf`` (the
    baselines with their length parameters scaled from map units to metres by 0.267 / 5, unless
    the simulator derives them from the robot itself), ``tuned`` (the shipped IAO-tuned Table 1 of
    docs/barn.md; run it with :func:`tuned_options`)), or a path to a ``.fis`` file."""
    from ..._controllers import load_system  # the package's one .fis/preset loader (below sim)
    from ..controllers import FuzzyController
    from ..controllers import controller as by_name

    s = os.fspath(name)
    if isinstance(s, str) and s in _REGISTRY:
        return by_name(s, length_scale=_LENGTH_SCALE)
    if s.endswith(".fis") or Path(s).is_file():
        return FuzzyController(load_system(s))
    raise ValueError(f"controller: expected one of {', '.join(CONTROLLERS)} or a .fis file, got {s!r}")
