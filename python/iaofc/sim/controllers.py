"""Controllers the simulator drives: the fuzzy controllers (IT2 or type-1, from a FuzzySystem)
and the DWA / APF baselines. Each wraps a native controller; parameters are documented in
docs/sim.md."""
from __future__ import annotations

import numbers
from typing import Any

from .._checks import is_int, to_float
from .._controllers import native_controller, native_system
from .._core import sim as _sim

__all__ = ["FuzzyController", "DWA", "APF", "as_controller"]


def _params(native_cls: Any, owner: str, kwargs: dict) -> Any:
    p = native_cls()
    for k, v in kwargs.items():
        if k.startswith("_") or not hasattr(p, k):
            names = ", ".join(n for n in dir(p) if not n.startswith("_"))
            raise TypeError(f"{owner}: unknown parameter {k!r} (parameters: {names})")
        cur = getattr(p, k)
        if isinstance(cur, int):
            ok = is_int(v)
        else:
            ok = is_int(v) or isinstance(v, float)  # (np.float64 is a float)
        if not ok:
            raise TypeError(f"{owner}: parameter {k!r} expects {type(cur).__name__}, got {v!r}")
        if isinstance(cur, int) and not -2**31 <= v < 2**31:  # the native range check names it
            raise ValueError(f"{owner}: parameter {k!r} is out of range, got {v}")
        setattr(p, k, int(v) if isinstance(cur, int) else to_float(v))
    return p


class _Wrapped:
    _native: Any

    @property
    def native(self) -> Any:
        """The native iaofc._core.sim controller."""
        return self._native

    @property
    def name(self) -> str:
        return self._native.name

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


class FuzzyController(_Wrapped):
    """A fuzzy system driving the robot as in the paper (docs/sim.md, Fuzzy controller).

    ``type1=True`` drives with the same rules and every MF made type-1 (lag 0, scale 1).
    Speed law: v = v_max * clamp(min(DF, DLF, DRF) / slow_distance, min_fraction, 1).
    """

    def __init__(self, system: Any, *, type1: bool = False, slow_distance: float = 0.5,
                 min_fraction: float = 0.2):
        native = native_system(system)
        for name, value in (("slow_distance", slow_distance), ("min_fraction", min_fraction)):
            if not isinstance(value, numbers.Real) or isinstance(value, bool):
                raise TypeError(f"FuzzyController: {name} must be a number, got {value!r}")
        if type1:
            native = native.to_type1()
        self.system = system
        self.type1 = bool(type1)
        self._native = _sim.FuzzyController(native, to_float(slow_distance), to_float(min_fraction))


class DWA(_Wrapped):
    """Dynamic Window Approach baseline on the three rays or the laser scan (keyword
    parameters: see docs/sim.md).

    Defaults: v_accel = the robot's v_accel if finite, else 2 v_max (60 for the paper's robot),
    omega_accel = the robot's omega_accel if finite, else 5 omega_max (10), horizon=1.5,
    v_samples=5, omega_samples=15, heading_weight=1, clearance_weight=1.2, velocity_weight=0.3,
    clearance_cap = 8 radius (40), safety_margin = 0.6 radius (3), memory_steps=25. Derived
    values are NaN in ``params`` until an episode fills them in.
    """

    def __init__(self, **params: Any):
        self.params = _params(_sim.DWAParams, "DWA", params)
        self._native = _sim.DWA(self.params)


class APF(_Wrapped):
    """Artificial Potential Field baseline on the three rays or the laser scan (keyword
    parameters: see docs/sim.md).

    Defaults: attractive_gain=1, repulsive_gain = 4.8 radius^3 (600 for the paper's robot),
    influence = 10 radius (50), heading_gain=3, tangential=0.5, memory_steps=10.
    """

    def __init__(self, **params: Any):
        self.params = _params(_sim.APFParams, "APF", params)
        self._native = _sim.APF(self.params)


def as_controller(controller: Any) -> Any:
    """The native controller for a simulator controller (FuzzyController, DWA, APF or a native
    one), a FuzzySystem, a preset name (``table1``, ``table7``) or a ``.fis`` path (see
    ``iaofc._controllers``); a PolicyController is returned as it is (run_batch drives it through
    the vector stepper)."""
    from .policy import PolicyController

    if isinstance(controller, PolicyController):  # a Python policy: run_batch steps it in lockstep
        return controller
    return native_controller(controller)
