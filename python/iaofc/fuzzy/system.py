"""The Python face of the native fuzzy engine: :class:`FuzzySystem`.

A thin, validating wrapper around ``iaofc._core.fuzzy.FuzzySystem``. Inputs, outputs and MFs
are addressed by name (or index); numpy arrays go in and out; batches are evaluated natively
in parallel with the GIL released. The class is built here (variables, MFs, rules, methods);
its evaluation is :mod:`iaofc.fuzzy.inference`, its files (.fis and JSON)
:mod:`iaofc.fuzzy.formats`, the values it hands out :mod:`iaofc.fuzzy.values`.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from .._core import fuzzy as _native
from .._io import atomic_write_text
from . import formats
from .inference import Inference
from .values import (DEFUZZ_METHODS, SHAPE_INFO, SHAPES, TYPE_REDUCTIONS, MembershipFunction, Rule, Trace,
                     Variable, VarRef, _lag_pair, _real, _text, _utf8)

__all__ = [
    "FuzzySystem",
    "MembershipFunction",
    "Variable",
    "Rule",
    "Trace",
    "read_fis",
    "parse_fis",
    "paper_controller",
    "SHAPES",
    "SHAPE_INFO",
    "TYPE_REDUCTIONS",
    "DEFUZZ_METHODS",
]


class FuzzySystem(Inference):
    """A Mamdani (default) or Sugeno fuzzy inference system, interval type-2 (default) or type-1.

    >>> fis = FuzzySystem("demo")
    >>> fis.add_input("DF", (0, 1)); fis.add_mf("DF", "Low", "gaussmf", [0.036, 0], scale=1, lag=0.2)
    >>> fis.add_output("Steer", (-1, 1)); fis.add_mf("Steer", "Left", "gaussmf", [0.08, -0.25])
    >>> fis.add_rule({"DF": "Low"}, {"Steer": "Left"})
    >>> fis.evaluate([0.02])  # doctest: +SKIP
    """

    def __init__(self, name: str = "fis", type: str = "mamdani", type2: bool = True, *,
                 and_method: str = "min", or_method: str = "max", imp_method: str | None = None,
                 agg_method: str | None = None, type_reduction: str = "karnikmendel",
                 num_points: int = 101, defuzz_method: str | None = None) -> None:
        _text(name, "name")
        if not isinstance(type, str):
            raise TypeError(f"type must be 'mamdani' or 'sugeno', got {type!r}")
        _text(type, "type")
        self._sys = _native.FuzzySystem(name, type, bool(type2))
        sugeno = type == "sugeno"
        self.and_method = and_method
        self.or_method = or_method
        self.imp_method = imp_method or ("prod" if sugeno else "min")
        self.agg_method = agg_method or ("sum" if sugeno else "max")
        self.type_reduction = type_reduction
        if defuzz_method is not None:
            self.defuzz_method = defuzz_method
        self.num_points = num_points
        self._changed()

    @classmethod
    def _wrap(cls, native: Any) -> "FuzzySystem":
        obj = cls.__new__(cls)
        obj._sys = native
        obj._changed()
        return obj

    @property
    def native(self) -> Any:
        """The underlying ``iaofc._core.fuzzy.FuzzySystem`` (for other layers' bindings, which
        take it by value or reference). Changing it directly bypasses this wrapper's cache:
        call :meth:`from_native` on a copy instead."""
        return self._sys

    @classmethod
    def from_native(cls, native: Any) -> "FuzzySystem":
        """Wrap an ``iaofc._core.fuzzy.FuzzySystem`` (e.g. one returned by tuning)."""
        if not isinstance(native, _native.FuzzySystem):
            raise TypeError(f"expected iaofc._core.fuzzy.FuzzySystem, got {type(native).__name__}")
        return cls._wrap(native)

    # ------------------------------------------------------------------ properties
    def _changed(self) -> None:
        self._ws: Any = None  # a native Workspace, made on the first single-row call
        self._single_output = False

    name = property(lambda self: self._sys.name,
                    lambda self, v: setattr(self._sys, "name", _text(v, "name")), doc="System name.")
    type = property(lambda self: self._sys.type, doc="'mamdani' or 'sugeno'.")
    is_type2 = property(lambda self: self._sys.is_type2, doc="Interval type-2 (True) or type-1.")
    num_inputs = property(lambda self: self._sys.num_inputs)
    num_outputs = property(lambda self: self._sys.num_outputs)
    num_rules = property(lambda self: self._sys.num_rules)

    def _method_prop(attr: str, doc: str):  # type: ignore[misc]
        def get(self: "FuzzySystem") -> str:
            return getattr(self._sys, attr)

        def set_(self: "FuzzySystem", value: str) -> None:
            if not isinstance(value, str):
                raise TypeError(f"{attr} must be a string, got {value!r}")
            setattr(self._sys, attr, _text(value, attr))

        return property(get, set_, doc=doc)

    and_method = _method_prop("and_method", "AND operator: 'min' or 'prod'.")
    or_method = _method_prop("or_method", "OR operator: 'max' or 'probor'.")
    imp_method = _method_prop("imp_method", "Implication: 'min' or 'prod'.")
    agg_method = _method_prop("agg_method", "Aggregation: 'max', 'sum' or 'probor'.")
    type_reduction = _method_prop(
        "type_reduction", "Type reduction: karnikmendel, ekm, iasc, eiasc, exact or nietan.")
    defuzz_method = _method_prop(
        "defuzz_method", "MATLAB's DefuzzificationMethod: Mamdani centroid (default), bisector, mom, "
        "som, lom (type-1 only); Sugeno wtaver (default), wtsum (type-1 only).")
    del _method_prop

    @property
    def num_points(self) -> int:
        """Number of output sample points (default 101)."""
        return self._sys.num_points

    @num_points.setter
    def num_points(self, n: int) -> None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"num_points must be an integer, got {n!r}")
        if not 2 <= n <= _native.MAX_NUM_POINTS:  # the native message, before the C int overflows
            raise ValueError(f"number of output sample points must be in [2, {_native.MAX_NUM_POINTS}], got {n}")
        self._sys.num_points = int(n)
        self._changed()

    # ------------------------------------------------------------------ variables
    def _variables(self, kind: str) -> list[Variable]:
        count = self.num_inputs if kind == "input" else self.num_outputs
        return [self._variable(kind, i) for i in range(count)]

    def _variable(self, kind: str, i: int) -> Variable:
        # one variable only: building a rule or an MF must not copy the whole system
        v = self._sys.variable(kind, i)
        mfs = tuple(MembershipFunction(t.name, t.mf.shape, tuple(t.mf.params), t.mf.scale,
                                       (t.mf.lag_left, t.mf.lag_right)) for t in v.terms)
        return Variable(v.name, (v.min, v.max), mfs)

    @property
    def inputs(self) -> list[Variable]:
        return self._variables("input")

    @property
    def outputs(self) -> list[Variable]:
        return self._variables("output")

    @property
    def input_names(self) -> list[str]:
        return [v.name for v in self.inputs]

    @property
    def output_names(self) -> list[str]:
        return [v.name for v in self.outputs]

    def _locate(self, variable: VarRef) -> tuple[str, int]:
        """(kind, index) of a variable given by name (inputs first) or input index."""
        if isinstance(variable, str):
            _text(variable, "variable name")
            i = self._sys.find("input", variable)
            if i >= 0:
                return "input", i
            o = self._sys.find("output", variable)
            if o >= 0:
                return "output", o
            raise ValueError(f"no input or output named '{variable}' "
                             f"(inputs: {self.input_names}, outputs: {self.output_names})")
        if isinstance(variable, (int, np.integer)) and not isinstance(variable, bool):
            if 0 <= variable < self.num_inputs:
                return "input", int(variable)
            raise ValueError(f"input index {variable} out of range (have {self.num_inputs} inputs)")
        raise TypeError(f"a variable is given by name or input index, got {variable!r}")

    def variable(self, variable: VarRef) -> Variable:
        kind, i = self._locate(variable)
        return self._variables(kind)[i]

    def add_input(self, name: str, range: Sequence[float]) -> int:
        """Add an input with its range (min, max); returns its index."""
        lo, hi = self._range(name, range)
        i = self._sys.add_input(name, lo, hi)
        self._changed()
        return i

    def add_output(self, name: str, range: Sequence[float]) -> int:
        """Add an output with its range (min, max); returns its index."""
        lo, hi = self._range(name, range)
        o = self._sys.add_output(name, lo, hi)
        self._changed()
        return o

    @staticmethod
    def _range(name: str, range: Sequence[float]) -> tuple[float, float]:
        _text(name, "variable name")
        try:
            lo, hi = range
        except (TypeError, ValueError):
            raise ValueError(f"variable '{name}': range must be (min, max), got {range!r}") from None
        return _real(lo, f"variable '{name}': range min"), _real(hi, f"variable '{name}': range max")

    def set_range(self, variable: VarRef, range: Sequence[float]) -> None:
        """Change a variable's range (outputs re-sample their MFs on the new grid)."""
        kind, i = self._locate(variable)
        lo, hi = self._range(self._sys.variable_name(kind, i), range)
        self._sys.set_range(kind, i, lo, hi)

    def _mf_args(self, where: str, shape: str, params: Any, scale: Any, lag: Any) -> tuple:
        _text(shape, f"{where}: shape")
        if shape not in SHAPES:
            raise ValueError(f"{where}: unknown MF shape '{shape}' (expected one of {', '.join(SHAPES)})")
        arr = np.asarray(params)
        if arr.dtype.kind not in "iuf" or arr.ndim != 1:
            raise TypeError(f"{where}: params must be a 1-D sequence of real numbers, got {params!r}")
        p = [float(v) for v in arr]
        for k, v in enumerate(p):
            if not math.isfinite(v):
                raise ValueError(f"{where}: parameter {k + 1} must be finite, got {v}")
        s = _real(scale, f"{where}: scale")
        ll, lr = _lag_pair(lag, f"{where}: lag")
        return shape, p, s, ll, lr

    def add_mf(self, variable: VarRef, name: str, shape: str, params: Sequence[float], *,
               scale: float = 1.0, lag: float | Sequence[float] | None = None,
               allow_duplicate_name: bool = False) -> int:
        """Add an MF to a variable; returns its (0-based) index.

        ``lag`` is one number or ``[left, right]``; default 0.2 for a type-2 system (MATLAB's
        default lower MF), 0 for a type-1 system and for Sugeno output terms.
        ``allow_duplicate_name``: MATLAB lets several MFs of a variable share a name (.fis
        files may have them); by name, the first such MF is meant; use indices for the others.
        """
        kind, i = self._locate(variable)
        vname = variable if isinstance(variable, str) else self._sys.variable_name(kind, i)
        where = f"{kind} '{vname}', MF {name!r:.80}"
        _text(name, f"{kind} '{vname}': MF name")
        if lag is None:  # MATLAB's default lower MF (Sugeno terms have none); 0 in a type-1 system
            info = SHAPE_INFO.get(shape) if self.is_type2 else None
            lag = info.default_lag if info is not None else 0.0
        shape, p, s, ll, lr = self._mf_args(where, shape, params, scale, lag)
        if not isinstance(name, str):
            raise TypeError(f"{where}: MF name must be a string")
        t = self._sys.add_term(kind, i, name, shape, p, s, ll, lr, bool(allow_duplicate_name))
        self._changed()
        return t

    def set_mf(self, variable: VarRef, mf: str | int, params: Sequence[float] | None = None, *,
               shape: str | None = None, scale: float | None = None,
               lag: float | Sequence[float] | None = None) -> None:
        """Change an MF's parameters (validated; nothing changes on error)."""
        kind, i = self._locate(variable)
        var = self._variable(kind, i)
        t = var.index(mf) if isinstance(mf, str) else int(mf)
        if not 0 <= t < len(var.mfs):
            raise ValueError(f"{kind} '{var.name}' has no MF #{t}")
        cur = var.mfs[t]
        where = f"{kind} '{var.name}', MF '{cur.name}'"
        args = self._mf_args(where, shape or cur.shape, cur.params if params is None else params,
                             cur.scale if scale is None else scale, cur.lag if lag is None else lag)
        self._sys.set_mf(kind, i, t, *args)

    def mfs(self) -> list[tuple[str, str, MembershipFunction]]:
        """Every MF as (kind, variable name, MF): inputs first, then outputs (the tuning order)."""
        out: list[tuple[str, str, MembershipFunction]] = []
        for kind in ("input", "output"):
            for v in self._variables(kind):
                out.extend((kind, v.name, m) for m in v.mfs)
        return out

    # ------------------------------------------------------------------ rules
    def _term_index(self, kind: str, i: int, term: Any, where: str) -> int:
        if isinstance(term, (int, np.integer)) and not isinstance(term, bool):
            if abs(int(term)) > 2**31 - 1:  # the native check names the MF count; first fit an int
                raise ValueError(f"{where}: MF index {term} is out of range")
            return int(term)
        if isinstance(term, str):
            neg = False
            t = term.strip()
            if t.lower().startswith("not "):
                neg, t = True, t[4:].strip()
            k = self._sys.find_term(kind, i, t) + 1 if isinstance(t, str) and _utf8(t) else 0
            if k == 0:  # not found: the message lists the MFs
                try:
                    self._variable(kind, i).index(t)
                except ValueError as e:
                    raise ValueError(f"{where}: {e}") from None
            return -k if neg else k
        raise TypeError(f"{where}: an MF is given by name ('Low', 'not Low') or 1-based index, got {term!r}")

    def _side(self, kind: str, spec: Any, where: str) -> list[int]:
        count = self.num_inputs if kind == "input" else self.num_outputs
        if isinstance(spec, Mapping):
            row = [0] * count
            for key, term in spec.items():
                k = self._sys.find(kind, key) if isinstance(key, str) else -1
                if k < 0:
                    raise ValueError(f"{where}: no {kind} named {key!r}")
                row[k] = self._term_index(kind, k, term, f"{where}, {kind} '{key}'")
            return row
        if isinstance(spec, (str, int, np.integer)) and count == 1:
            spec = [spec]
        if isinstance(spec, (str, bytes)) or not isinstance(spec, Iterable):
            raise TypeError(f"{where}: give the {kind}s as a dict {{name: MF}} or a list of {count} indices")
        items = list(spec)
        if len(items) != count:
            raise ValueError(f"{where}: expected {count} {kind} entries, got {len(items)}")
        return [self._term_index(kind, k, term, f"{where}, {kind} #{k + 1}") for k, term in enumerate(items)]

    def add_rule(self, antecedents: Mapping[str, Any] | Sequence[Any], consequents: Any, *,
                 weight: float = 1.0, connective: str | int = "and") -> None:
        """Add a rule. Antecedents as ``{"DF": "Low", "Turn": "not Left"}`` or MATLAB indices
        ``[1, 0, 0, 0, -1, 0]``; consequents likewise (a single name/index for one output)."""
        where = f"rule {self.num_rules + 1}"
        a = self._side("input", antecedents, where)
        c = self._side("output", consequents, where)
        key = connective.lower() if isinstance(connective, str) else connective
        ok = isinstance(key, (str, int, np.integer)) and not isinstance(key, bool)
        conn = {"and": 1, "or": 2, 1: 1, 2: 2}.get(key) if ok else None
        if conn is None:
            raise ValueError(f"{where}: connective must be 'and' or 'or' (or 1/2), got {connective!r}")
        self._sys.add_rule(a, c, _real(weight, f"{where}: weight"), conn)
        self._changed()

    def clear_rules(self) -> None:
        self._sys.clear_rules()
        self._changed()

    @property
    def rules(self) -> list[Rule]:
        return [Rule(tuple(r.antecedents), tuple(r.consequents), r.weight, "and" if r.connective == 1 else "or")
                for r in self._sys.rules()]

    # ------------------------------------------------------------------ conversions
    def copy(self) -> "FuzzySystem":
        return FuzzySystem._wrap(self._sys.copy())

    __copy__ = copy

    def __deepcopy__(self, memo: dict) -> "FuzzySystem":
        return self.copy()

    def __getstate__(self) -> dict:
        return {"json": self.to_json()}

    def __setstate__(self, state: dict) -> None:
        other = FuzzySystem.from_json(state["json"])
        self._sys = other._sys
        self._changed()

    def to_type1(self) -> "FuzzySystem":
        """Same rules and MFs with lag 0 and scale 1, as a type-1 system."""
        return FuzzySystem._wrap(self._sys.to_type1())

    def export_c(self, path_stem: str | os.PathLike, *, real: str = "double",
                 prefix: str | None = None) -> tuple[Path, Path]:
        """Write ``<path_stem>.h`` and ``<path_stem>.c``: dependency-free C99 evaluating this system
        (see :func:`iaofc.fuzzy.export_c.export_c` and docs/fuzzy.md, "Exporting to C")."""
        from .export_c import export_c

        return export_c(self, path_stem, real=real, prefix=prefix)

    def to_fis(self) -> str:
        """MATLAB .fis text."""
        return self._sys.to_fis()

    def write_fis(self, path: str | os.PathLike) -> Path:
        """Write a MATLAB .fis file (atomically)."""
        return atomic_write_text(path, self.to_fis())

    def to_dict(self) -> dict:
        """A plain JSON-ready description (floats round-trip exactly; :mod:`iaofc.fuzzy.formats`)."""
        return formats.to_dict(self)

    def to_json(self, **kwargs: Any) -> str:
        return formats.to_json(self, **kwargs)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "FuzzySystem":
        """Build from :meth:`to_dict`'s form. A missing key or a bad value raises ValueError, a
        value of the wrong JSON type TypeError; both name the item (``rules[3]: ...``)."""
        return formats.from_dict(d, cls)

    @classmethod
    def from_json(cls, text: str) -> "FuzzySystem":
        """Build from :meth:`to_json` text; ValueError for text that is not JSON (or nested too
        deeply to parse) and for a bad description."""
        return cls.from_dict(formats.loads(text))

    def __repr__(self) -> str:
        kind = ("IT2 " if self.is_type2 else "type-1 ") + self.type
        return (f"<FuzzySystem '{self.name}': {kind}, inputs {self.input_names}, "
                f"outputs {self.output_names}, {self.num_rules} rules, {self.type_reduction}>")

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FuzzySystem) and self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]


def read_fis(path: str | os.PathLike) -> FuzzySystem:
    """Read a MATLAB .fis file (type-1 or type-2). ValueError names the file and the line on
    bad input (including text that is not UTF-8, e.g. a UTF-16 file)."""
    return FuzzySystem._wrap(formats.read_fis(path))


def parse_fis(text: str) -> FuzzySystem:
    """Parse MATLAB .fis text."""
    return FuzzySystem._wrap(formats.parse_fis(text))


def paper_controller(table: int = 1) -> FuzzySystem:
    """The paper's controller: Table 1 (initial) or Table 7 (tuned) MFs, the 25 rules of Table 2.

    Inputs DistanceFront, DistanceFrontLeft, DistanceFrontRight (in [0, 1]), AngleGoal (in [-1, 1],
    negative = goal on the left), Turn ([-1, 1]), DistanceGoal ([0, 1]); output Steer ([-1, 1],
    negative = turn left).
    """
    if table not in (1, 7):
        raise ValueError(f"paper_controller: table must be 1 or 7, got {table!r}")
    return FuzzySystem._wrap(_native.paper_controller(int(table)))
