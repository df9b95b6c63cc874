"""Controllers the simulator drives: the fuzzy controllers (IT2 or type-1, from a FuzzySystem),
the DWA / APF / MoveBase baselines, the native controllers of the C++ registry by kind
(:class:`NativeController`, :func:`controller_kinds`), controllers written in Python
(:class:`Controller`), and :data:`CONTROLLERS`, the registry of controller names. All but the
Python ones wrap a native controller; parameters are documented in docs/sim.md."""
from __future__ import annotations

import copy
import math
import numbers
from dataclasses import dataclass
from typing import Any, Callable

from .._checks import is_int, text, to_float
from .._controllers import SYSTEM_PRESETS, ControllerNotFoundError, native_controller, native_system
from .._core import sim as _sim
from ..fuzzy import paper_controller

__all__ = ["Controller", "FuzzyController", "DWA", "APF", "MoveBase", "NativeController", "controller_kinds",
           "as_controller", "ControllerPreset", "CONTROLLERS", "controller"]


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


class MoveBase(_Wrapped):
    """The BARN challenge's baseline: move_base with TrajectoryPlannerROS in DWA mode, navfn and
    the recovery behaviours, under the challenge's parameters (docs/barn.md, "move_base baseline").
    It builds its own costmap from the laser's scan, so it needs ``sensor="laser"``; its lengths are
    metres (BARN's Jackal).

    Keyword parameters: any field of ``iaofc._core.sim.MoveBaseParams`` (``resolution``,
    ``inflation_radius``, ``controller_patience``, ``reset_clears``, ...) or of its ``local``
    ``TrajectoryPlannerParams`` (``max_vel_x``, ``sim_time``, ``pdist_scale``, ``occdist_scale``, ...).
    """

    def __init__(self, **params: Any):
        p = _sim.MoveBaseParams()
        local_names = {n for n in dir(p.local) if not n.startswith("_")}
        top = {k: v for k, v in params.items() if k not in local_names}
        local = {k: v for k, v in params.items() if k in local_names}
        base = _params(_sim.MoveBaseParams, "MoveBase", {k: v for k, v in top.items()
                                                          if not isinstance(v, bool)})
        for k, v in top.items():  # the switches
            if isinstance(v, bool):
                if not isinstance(getattr(base, k, None), bool):
                    raise TypeError(f"MoveBase: unknown parameter {k!r}")
                setattr(base, k, v)
        lp = _params(_sim.TrajectoryPlannerParams, "MoveBase", {k: v for k, v in local.items()
                                                                 if not isinstance(v, bool)})
        for k, v in local.items():
            if isinstance(v, bool):
                if not isinstance(getattr(lp, k), bool):
                    raise TypeError(f"MoveBase: parameter {k!r} expects a number, got {v!r}")
                setattr(lp, k, v)
        base.local = lp
        self.params = base
        self._native = _sim.MoveBase(base)


def controller_kinds() -> dict[str, dict[str, Any]]:
    """The native controller kinds of the C++ registry (``cpp/iaofc/sim/controller_registry.hpp``):
    ``{kind: {"description": str, "options": {option: {"default", "description", "choices" or
    "min", "max"}}}}``. Every kind is also a :data:`CONTROLLERS` name."""
    out = {}
    for k in _sim.controller_kinds():
        opts = {}
        for o in k["options"]:
            spec = {"default": o["default"], "description": o["description"]}
            if o["choices"]:
                spec["choices"] = list(o["choices"])
            else:
                spec["min"], spec["max"] = o["min"], o["max"]
            opts[o["name"]] = spec
        out[k["name"]] = {"description": k["description"], "options": opts}
    return out


class NativeController(_Wrapped):
    """A native controller of the registry by its kind (:func:`controller_kinds`), with keyword
    options (numbers or strings, validated natively: ValueError naming an unknown kind or a bad
    option). An option left out takes its default; a length whose default is NaN is derived from
    the robot at each episode's reset (docs/sim.md, "Native controllers by kind")."""

    def __init__(self, kind: str, **options: Any):
        kind = text(kind, "NativeController: kind")
        given: dict[str, float | str] = {}
        for k, v in options.items():  # names and values are checked natively (unknown, range, choices)
            if isinstance(v, str):
                given[k] = text(v, f"controller {kind!r}: option {k!r}")
            elif isinstance(v, numbers.Real) and not isinstance(v, bool):
                given[k] = to_float(v)
            else:
                raise TypeError(f"controller {kind!r}: option {k!r} must be a number or a str, got {type(v).__name__}")
        self.kind = kind
        self.options = given
        self._native = _sim.make_controller(kind, given)

    def __repr__(self) -> str:
        args = "".join(f", {k}={v!r}" for k, v in self.options.items())
        return f"NativeController({self.kind!r}{args})"


class Controller(_sim.Controller):
    """Base of a controller written in Python: subclass it and define ``command(obs)``.

    The simulator drives it through the native controller interface (a nanobind trampoline), so
    it goes wherever a native controller goes: :func:`iaofc.sim.run_episode`, ``run_batch``,
    ``barn.evaluate``. ``command(obs)`` gets an :class:`iaofc._core.sim.Observation` (the
    readings ``dleft``, ``dfront``, ``dright``, ``angle_goal``, ``distance_goal``, ``turn``, the
    ``pose``, ``goal``, the previous ``v`` / ``omega``, the laser's ``scan`` or None, and
    ``row()``: the vector env's observation row) and returns ``(v, omega)`` (or an
    ``iaofc._core.sim.Command``); the episode clamps them to the robot's limits. ``reset(context)``
    (optional) starts an episode (``context.robot``, ``start``, ``goal``, ``start_heading``).

    Each episode drives its own copy, made by :meth:`clone` (by default ``copy.deepcopy``), so
    one object may be given to many episodes and threads; see docs/threads.md. ``name``
    (default: the class name) labels the episodes.
    """

    def __init__(self, *, name: str | None = None) -> None:
        super().__init__()
        if name is not None and not isinstance(name, str):
            raise TypeError(f"{type(self).__name__}: name must be a str, got {name!r}")
        self._name = name

    @property  # type: ignore[override]
    def name(self) -> str:
        return self._name or type(self).__name__

    @name.setter
    def name(self, value: str) -> None:
        if not isinstance(value, str):
            raise TypeError(f"{type(self).__name__}: name must be a str, got {value!r}")
        self._name = value

    @property
    def native(self) -> "Controller":
        """The object the simulator drives: this one (it is a native Controller)."""
        return self

    def reset(self, context: Any) -> None:
        """Starts an episode (context: iaofc._core.sim.EpisodeContext)."""

    def command(self, obs: Any) -> Any:
        raise NotImplementedError(f"{type(self).__name__} must define command(obs) -> (v, omega)")

    def clone(self) -> "Controller":
        """The copy one episode drives (default: a deep copy)."""
        return copy.deepcopy(self)

    def __deepcopy__(self, memo: dict) -> "Controller":
        cls = type(self)
        new = cls.__new__(cls)
        _sim.Controller.__init__(new)  # the native part (copy.deepcopy's default would skip it)
        memo[id(self)] = new
        for k, v in self.__dict__.items():
            new.__dict__[k] = copy.deepcopy(v, memo)
        return new

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"


# ------------------------------------------------------------------ the registry of names

@dataclass(frozen=True)
class ControllerPreset:
    """A controller known by name: what it is, and how to build it. ``build(length_scale)``
    returns a new controller; ``length_scale`` multiplies the baselines' length defaults where the
    simulator does not derive them from the robot (BARN's metres from map units: 0.267 / 5)."""

    name: str
    description: str
    build: Callable[..., Any]


def _fuzzy(name: str) -> Callable[..., Any]:
    return lambda length_scale=1.0: FuzzyController(SYSTEM_PRESETS[name].build())


def _dwa(length_scale: float = 1.0) -> "DWA":
    d = DWA().params
    # A simulator whose DWA derives its length defaults from the robot leaves them NaN until an
    # episode fills them in: then its defaults are already right for any robot.
    if length_scale == 1.0 or math.isnan(d.clearance_cap):
        return DWA()
    k = length_scale
    return DWA(v_accel=d.v_accel * k, clearance_cap=d.clearance_cap * k, safety_margin=d.safety_margin * k)


def _apf(length_scale: float = 1.0) -> "APF":
    a = APF().params
    if length_scale == 1.0 or math.isnan(a.influence):
        return APF()
    k = length_scale
    return APF(influence=a.influence * k, repulsive_gain=a.repulsive_gain * k**3)


def _native_kind(kind: str) -> Callable[..., Any]:
    return lambda length_scale=1.0: NativeController(kind)


#: Every controller name the package knows (docs/sim.md, "Controllers by name"): the CLI,
#: :func:`iaofc.sim.barn.controller` and :func:`as_controller` read it.
CONTROLLERS: dict[str, ControllerPreset] = {p.name: p for p in (
    *(ControllerPreset(n, p.description, _fuzzy(n)) for n, p in SYSTEM_PRESETS.items()),
    ControllerPreset("type1", "the type-1 version of table1 (every MF with lag 0, scale 1)",
                     lambda length_scale=1.0: FuzzyController(paper_controller(1), type1=True)),
    ControllerPreset("dwa", "the Dynamic Window Approach baseline (defaults of docs/sim.md)", _dwa),
    ControllerPreset("apf", "the Artificial Potential Field baseline (defaults of docs/sim.md)", _apf),
    ControllerPreset("move_base", "the BARN challenge's baseline: move_base, TrajectoryPlannerROS in DWA mode, "
                     "navfn, recoveries (metres; needs a scan sensor such as sensor='laser'; docs/barn.md)",
                     lambda length_scale=1.0: MoveBase()),
    # Every kind of the native registry, in its order: their lengths are derived from the robot
    # (NaN defaults), so no length_scale applies.
    *(ControllerPreset(k, info["description"], _native_kind(k)) for k, info in controller_kinds().items()),
)}


def controller(name: str, *, length_scale: float = 1.0) -> Any:
    """A new controller by its :data:`CONTROLLERS` name (ValueError listing the names)."""
    preset = CONTROLLERS.get(name.lower()) if isinstance(name, str) else None
    if preset is None:
        raise ValueError(f"controller: expected one of {', '.join(CONTROLLERS)}, got {name!r}")
    return preset.build(length_scale=length_scale)


def as_controller(controller: Any) -> Any:
    """The native controller for a simulator controller (FuzzyController, DWA, APF, MoveBase, a
    NativeController, a Python :class:`Controller` or a native one), a FuzzySystem, a
    :data:`CONTROLLERS` name or a ``.fis`` path (see ``iaofc._controllers``)."""
    if isinstance(controller, str) and controller.lower() in CONTROLLERS:
        return CONTROLLERS[controller.lower()].build().native
    try:
        return native_controller(controller)
    except ControllerNotFoundError as e:
        raise ControllerNotFoundError(f"{e} (controllers by name: {', '.join(CONTROLLERS)})") from None
