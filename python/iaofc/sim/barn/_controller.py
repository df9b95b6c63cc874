"""Controllers for BARN by name (:func:`controller`), the shipped tuned one included."""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from ._archive import _DATA

#: Names :func:`controller` knows (the CLI's --controller choices besides a .fis file).
CONTROLLERS = ("table1", "type1", "dwa", "apf", "tuned")
_TUNED = "iaofc_barn"  # data/barn/iaofc_barn.fis and .json: the shipped IAO-tuned controller


def tuned_options() -> dict:
    """The episode options the shipped ``tuned`` controller is reported with (docs/barn.md,
    "Measured results"; ``iaofc.reproduce.barn.OPTIONS`` when it was tuned): pass them to
    :func:`evaluate` with ``controller("tuned")`` to get its row again."""
    import json

    return dict(json.loads((_DATA / f"{_TUNED}.json").read_text())["options"])
# DWA's and APF's defaults are in the paper's map units (robot radius 5); on BARN (metres) their
# lengths are scaled by the ratio of robot radii, 0.267 / 5.
_LENGTH_SCALE = 0.267 / 5.0


def controller(name: "str | os.PathLike") -> Any:
    """A controller for BARN by name: ``table1`` (the paper's IT2 Table 1), ``type1`` (its type-1
    version), ``dwa`` / ``apf`` (the baselines with their length parameters scaled from map
    units to metres by 0.267 / 5, unless the simulator derives them from the robot itself),
    ``tuned`` (the shipped IAO-tuned Table 1 of docs/barn.md; run it with
    :func:`tuned_options`), or a path to a ``.fis`` file."""
    from ...fuzzy import paper_controller
    from ..controllers import APF, DWA, FuzzyController

    s = os.fspath(name)
    k = _LENGTH_SCALE
    if s == "table1":
        return FuzzyController(paper_controller(1))
    if s == "type1":
        return FuzzyController(paper_controller(1), type1=True)
    if s == "tuned":
        from ...fuzzy import read_fis

        return FuzzyController(read_fis(_DATA / f"{_TUNED}.fis"))
    # A simulator whose DWA/APF derive their length defaults from the robot leaves them NaN
    # until an episode fills them in: then its defaults are already right for the Jackal.
    if s == "dwa":
        d = DWA().params
        if math.isnan(d.clearance_cap):
            return DWA()
        return DWA(v_accel=d.v_accel * k, clearance_cap=d.clearance_cap * k, safety_margin=d.safety_margin * k)
    if s == "apf":
        a = APF().params
        if math.isnan(a.influence):
            return APF()
        return APF(influence=a.influence * k, repulsive_gain=a.repulsive_gain * k**3)
    if s.endswith(".fis") or Path(s).is_file():
        from ..._controllers import load_system  # the package's one .fis/preset loader (below sim)

        return FuzzyController(load_system(s))
    raise ValueError(f"controller: expected one of {', '.join(CONTROLLERS)} or a .fis file, got {s!r}")

