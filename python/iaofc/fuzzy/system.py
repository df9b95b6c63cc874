"""The Python face of the native fuzzy engine: :class:`FuzzySystem`.

A thin, validating wrapper around ``iaofc._core.fuzzy.FuzzySystem``. Inputs, outputs and MFs
are addressed by name (or index); numpy arrays go in and out; batches are evaluated natively
in parallel with the GIL released.
"""
from __future__ import annotations

import json
import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence, Union

import numpy as np

from .._checks import lone_surrogate, to_float
from .._core import fuzzy as _native
from .._io import atomic_write_text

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

#: Every MF shape (MATLAB's name) as the native engine describes it: parameter names and roles,
#: ordered feet, whether it is a Sugeno consequent, MATLAB's default lag (``_core.fuzzy.ShapeInfo``).
SHAPE_INFO: dict[str, _native.ShapeInfo] = {s.name: s for s in _native.shapes()}
#: Every MF shape name (MATLAB's), with its parameter count (``linear``: num_inputs + 1).
SHAPES: dict[str, int | None] = {name: s.num_params for name, s in SHAPE_INFO.items()}
#: Type-reduction methods: MATLAB's four, plus ``exact`` and the closed-form ``nietan``.
TYPE_REDUCTIONS = ("karnikmendel", "ekm", "iasc", "eiasc", "exact", "nietan")
#: MATLAB's defuzzification methods: Mamdani (type-2: centroid only), then Sugeno (type-2: wtaver).
DEFUZZ_METHODS = ("centroid", "bisector", "mom", "som", "lom", "wtaver", "wtsum")

_CHUNK = 1 << 18    # rows per native batch call (about 0.3 s of work on one core)

VarRef = Union[str, int]


def _utf8(s: str) -> bool:
    try:
        s.encode("utf-8")
        return True
    except UnicodeEncodeError:
        return False


@dataclass(frozen=True)
class MembershipFunction:
    """One MF: shape, upper parameters (MATLAB order), lower scale and lag."""

    name: str
    shape: str
    params: tuple[float, ...]
    scale: float = 1.0
    lag: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Variable:
    """An input or output: name, range and its MFs (in index order, 1-based in rules)."""

    name: str
    range: tuple[float, float]
    mfs: tuple[MembershipFunction, ...]

    def index(self, term: str) -> int:
        for i, mf in enumerate(self.mfs):
            if mf.name == term:
                return i
        raise ValueError(f"variable '{self.name}' has no MF '{term}' "
                         f"(has {', '.join(m.name for m in self.mfs) or 'none'})")


@dataclass(frozen=True)
class Rule:
    """MATLAB's rule row: 1-based MF index per input/output, 0 = don't care, < 0 = NOT."""

    antecedents: tuple[int, ...]
    consequents: tuple[int, ...]
    weight: float = 1.0
    connective: str = "and"


@dataclass
class Trace:
    """Everything one evaluation computed (see :meth:`FuzzySystem.trace`)."""

    x: np.ndarray
    firing_lower: np.ndarray       #: per rule, after the rule weight
    firing_upper: np.ndarray
    grid: list[np.ndarray]         #: per output: the sample points (Mamdani)
    aggregate_lower: list[np.ndarray]  #: per output: aggregated lower curve on the grid
    aggregate_upper: list[np.ndarray]
    y_lower: np.ndarray            #: per output: y_l
    y_upper: np.ndarray            #: per output: y_r
    no_rule_fired: np.ndarray      #: per output: True if the output fell back to mid-range
    y: np.ndarray = field(init=False)  #: per output: (y_l + y_r) / 2

    def __post_init__(self) -> None:
        self.y = 0.5 * (self.y_lower + self.y_upper)


def _text(value: Any, what: str) -> str:
    """A str that converts to UTF-8 (no lone surrogates), else TypeError/ValueError naming it."""
    if not isinstance(value, str):
        raise TypeError(f"{what} must be a string, got {type(value).__name__} {value!r:.80}")
    k = lone_surrogate(value)
    if k is not None:
        raise ValueError(f"{what} {value!r:.80} is not valid Unicode text (a lone surrogate "
                         f"{value[k]!r} at position {k})")
    return value


def _real(value: Any, what: str) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a real number, got {type(value).__name__} {value!r:.80}")
    v = to_float(value)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {v}")
    return v


def _lag_pair(lag: Any, what: str) -> tuple[float, float]:
    if np.ndim(lag) == 0:
        v = _real(lag, what)
        return v, v
    seq = list(np.asarray(lag, dtype=object).ravel())
    if len(seq) != 2:
        raise ValueError(f"{what} must be one number or [left, right], got {lag!r}")
    return _real(seq[0], what), _real(seq[1], what)


class FuzzySystem:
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

    # ------------------------------------------------------------------ evaluation
    def _method(self, method: str | None) -> str:
        if method is None:
            return self.type_reduction
        if not isinstance(method, str) or method not in TYPE_REDUCTIONS:
            raise ValueError(f"unknown type-reduction method {method!r} (expected one of {TYPE_REDUCTIONS})")
        return method

    def _as_inputs(self, x: Any) -> np.ndarray:
        if isinstance(x, np.ndarray):
            arr = x
        else:
            try:
                arr = np.asarray(x)
            except (ValueError, TypeError) as e:
                raise TypeError(f"x must be an array of real numbers: {e}") from None
        if arr.dtype.kind not in "iuf":
            raise TypeError(f"x must hold real numbers (int or float), got dtype {arr.dtype}")
        n = self.num_inputs
        if arr.ndim == 1:
            if arr.shape[0] != n:
                raise ValueError(f"x must have {n} values (inputs {self.input_names}), got {arr.shape[0]}")
        elif arr.ndim == 2:
            if arr.shape[1] != n:
                raise ValueError(f"x must have shape (N, {n}) (inputs {self.input_names}), got {arr.shape}")
        else:
            raise ValueError(f"x must be 1-D (one input vector) or 2-D (N x {n}), got shape {arr.shape}")
        arr = np.ascontiguousarray(arr, dtype=np.float64)
        bad = ~np.isfinite(arr)
        if bad.any():
            idx = np.argwhere(bad)[0]
            col = idx[-1]
            row = f" in row {idx[0]}" if arr.ndim == 2 else ""
            raise ValueError(f"input '{self.input_names[col]}' must be finite, got {arr[tuple(idx)]}{row}")
        return arr

    def evaluate(self, x: Any, *, interval: bool = False, method: str | None = None,
                 threads: int | None = None, num_threads: int | None = None) -> Any:
        """Evaluate for one input vector (1-D -> float) or a batch (N x num_inputs -> N values).

        With several outputs the values carry a last axis of length num_outputs. With
        ``interval=True`` returns ``(y, y_l, y_r)``. ``method`` overrides :attr:`type_reduction`
        for this call. Batches run natively, in parallel (``threads``: default all;
        ``num_threads`` is its deprecated spelling).
        """
        threads_name = "threads"
        if num_threads is not None:
            warnings.warn("the keyword num_threads is deprecated; use threads", DeprecationWarning, stacklevel=2)
            if threads is not None:
                raise TypeError("give threads or num_threads (deprecated), not both")
            threads, threads_name = num_threads, "num_threads"
        # Fast path for the common single call: one vector, one output. Finiteness is
        # checked natively (ValueError naming the input).
        if type(x) is not np.ndarray or x.dtype != np.float64 or x.ndim != 1:
            x = np.asarray(x) if not isinstance(x, np.ndarray) else x
            if x.ndim == 1 and x.dtype.kind in "iuf":
                x = np.ascontiguousarray(x, dtype=np.float64)
        ws = self._ws  # once: another thread may reset it (the native call refits a stale one)
        if (x.ndim == 1 and x.dtype == np.float64 and x.flags.c_contiguous and ws is not None
                and method is None and self._single_output):
            yl, yr = self._sys.evaluate_first(x, ws, "")
            y = 0.5 * (yl + yr)
            if y - y != 0.0:  # inf or NaN: a Sugeno consequent overflowed
                self._not_finite(x, np.array([y]))
            return (y, yl, yr) if interval else y
        arr = self._as_inputs(x)
        m = self._method(method)
        no = self.num_outputs
        if no == 0:
            raise ValueError("the system has no outputs")
        if arr.ndim == 1:
            if ws is None:
                ws = self._ws = self._sys.make_workspace()
                self._single_output = no == 1
            yl = np.empty(no)
            yr = np.empty(no)
            self._sys.evaluate_row(arr, ws, m, yl, yr)
            y = 0.5 * (yl + yr)
            if not np.isfinite(y).all():
                self._not_finite(arr, y)
            if no == 1:
                return (float(y[0]), float(yl[0]), float(yr[0])) if interval else float(y[0])
            return (y, yl, yr) if interval else y
        n_given = threads
        threads = 0 if n_given is None else int(n_given)
        if not 0 <= threads <= _native.MAX_BATCH_THREADS:
            raise ValueError(f"{threads_name} must be in [0, {_native.MAX_BATCH_THREADS}], got {n_given}")
        yl = np.empty((arr.shape[0], no))
        yr = np.empty((arr.shape[0], no))
        # Chunks, so that Ctrl-C is seen between them on very large batches.
        for a in range(0, arr.shape[0], _CHUNK):
            b = min(a + _CHUNK, arr.shape[0])
            self._sys.evaluate_batch(arr[a:b], yl[a:b], yr[a:b], m, threads)
        y = 0.5 * (yl + yr)
        if not np.isfinite(y).all():
            self._not_finite(arr, y)
        if no == 1:
            y, yl, yr = y[:, 0], yl[:, 0], yr[:, 0]
        return (y, yl, yr) if interval else y

    __call__ = evaluate

    def _not_finite(self, x: np.ndarray, y: np.ndarray) -> None:
        """Raise ValueError for the first non-finite output. Mamdani outputs always lie in their
        range; a Sugeno ``linear`` consequent a.x + c can overflow for huge finite inputs."""
        y = y.reshape(-1, self.num_outputs)
        row, o = (int(v) for v in np.argwhere(~np.isfinite(y))[0])
        xs = np.asarray(x, dtype=float).reshape(-1, self.num_inputs)[row]
        where = f" in row {row}" if np.ndim(x) == 2 else ""
        raise ValueError(f"output '{self.output_names[o]}' is not finite ({y[row, o]}){where} for inputs "
                         f"{xs.tolist()}: a consequent overflowed (inputs too large)")

    def trace(self, x: Any, *, method: str | None = None) -> Trace:
        """Evaluate one input vector and return every intermediate result: each rule's firing
        interval, the aggregated lower/upper output curves on the grid, [y_l, y_r] and whether
        no rule fired."""
        arr = self._as_inputs(x)
        if arr.ndim != 1:
            raise ValueError("trace takes one input vector (1-D)")
        fl, fu, outs = self._sys.trace(arr, self._method(method))
        ys = np.array([0.5 * (o[0] + o[1]) for o in outs])
        if not np.isfinite(ys).all():
            self._not_finite(arr, ys)
        mamdani = self.type == "mamdani"
        return Trace(
            x=arr.copy(), firing_lower=np.array(fl), firing_upper=np.array(fu),
            grid=[np.array(self._sys.grid(o)) if mamdani else np.empty(0) for o in range(self.num_outputs)],
            aggregate_lower=[np.array(o[3]) for o in outs],
            aggregate_upper=[np.array(o[4]) for o in outs],
            y_lower=np.array([o[0] for o in outs]), y_upper=np.array([o[1] for o in outs]),
            no_rule_fired=np.array([o[2] for o in outs], dtype=bool))

    def no_rule_fired(self, x: Any) -> bool:
        """True if no rule fires for this input vector (first output)."""
        return bool(self.trace(x).no_rule_fired[0])

    def membership(self, variable: VarRef, mf: str | int, x: Any) -> tuple[np.ndarray, np.ndarray]:
        """(upper, lower) membership of ``x`` (array) in one MF, computed natively."""
        kind, i = self._locate(variable)
        var = self._variable(kind, i)
        t = var.index(mf) if isinstance(mf, str) else int(mf)
        arr = np.asarray(x)
        if arr.dtype.kind not in "iuf":
            raise TypeError(f"x must hold real numbers (int or float), got dtype {arr.dtype}")
        xs = np.ascontiguousarray(arr, dtype=np.float64).ravel()
        if not np.isfinite(xs).all():
            raise ValueError(f"x must be finite, got {xs[~np.isfinite(xs)][0]}")
        up, lo = np.empty_like(xs), np.empty_like(xs)
        self._sys.membership(kind, i, t, xs, up, lo)
        shape = np.shape(x)
        return up.reshape(shape), lo.reshape(shape)

    def grid(self, output: VarRef = 0) -> np.ndarray:
        """The output's sample points linspace(min, max, num_points)."""
        if isinstance(output, str):
            o = self._sys.find("output", output)
            if o < 0:
                raise ValueError(f"no output named '{output}'")
        else:
            o = int(output)
        if not 0 <= o < self.num_outputs:
            raise ValueError(f"output index {o} out of range")
        return np.array(self._sys.grid(o))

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
        """A plain JSON-ready description (floats round-trip exactly)."""
        def var(v: Variable) -> dict:
            return {"name": v.name, "range": list(v.range),
                    "mfs": [{"name": m.name, "shape": m.shape, "params": list(m.params),
                             "scale": m.scale, "lag": list(m.lag)} for m in v.mfs]}
        return {
            "format": "iaofc.fuzzy", "version": 1, "name": self.name, "type": self.type,
            "type2": self.is_type2, "and_method": self.and_method, "or_method": self.or_method,
            "imp_method": self.imp_method, "agg_method": self.agg_method,
            "type_reduction": self.type_reduction, "defuzz_method": self.defuzz_method,
            "num_points": self.num_points,
            "inputs": [var(v) for v in self.inputs], "outputs": [var(v) for v in self.outputs],
            "rules": [{"antecedents": list(r.antecedents), "consequents": list(r.consequents),
                       "weight": r.weight, "connective": r.connective} for r in self.rules],
        }

    def to_json(self, **kwargs: Any) -> str:
        kwargs.setdefault("indent", 2)
        return json.dumps(self.to_dict(), **kwargs)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "FuzzySystem":
        """Build from :meth:`to_dict`'s form. A missing key or a bad value raises ValueError, a
        value of the wrong JSON type TypeError; both name the item (``rules[3]: ...``)."""
        if not isinstance(d, Mapping):
            raise TypeError(f"expected a dict describing a fuzzy system, got {type(d).__name__}")
        if d.get("format") != "iaofc.fuzzy":
            raise ValueError("not an iaofc.fuzzy description (missing \"format\": \"iaofc.fuzzy\")")

        def need(m: Mapping, key: str, where: str, types: tuple = (), what: str = "") -> Any:
            if key not in m:
                raise ValueError(f"{where}: missing key '{key}'")
            v = m[key]
            if types and (not isinstance(v, types) or (isinstance(v, bool) and bool not in types)):
                raise TypeError(f"{where}: '{key}' must be {what}, got {type(v).__name__} {v!r:.80}")
            return v

        def obj(m: Any, where: str) -> Mapping:
            if not isinstance(m, Mapping):
                raise TypeError(f"{where}: expected an object, got {type(m).__name__} {m!r:.80}")
            return m

        seq, text = (list, tuple), "a string"
        sysw = "system"
        fis = cls(need(d, "name", sysw), need(d, "type", sysw, (str,), text),
                  need(d, "type2", sysw, (bool,), "a bool"),
                  and_method=need(d, "and_method", sysw, (str,), text),
                  or_method=need(d, "or_method", sysw, (str,), text),
                  imp_method=need(d, "imp_method", sysw, (str,), text),
                  agg_method=need(d, "agg_method", sysw, (str,), text),
                  type_reduction=need(d, "type_reduction", sysw, (str,), text),
                  num_points=need(d, "num_points", sysw),
                  # optional: descriptions written before it existed use the type's default
                  defuzz_method=need(d, "defuzz_method", sysw, (str,), text)
                  if "defuzz_method" in d else None)
        for kind in ("inputs", "outputs"):
            for k, v in enumerate(need(d, kind, sysw, seq, "a list")):
                where = f"{kind}[{k}]"
                v = obj(v, where)
                name = need(v, "name", where, (str,), text)
                (fis.add_input if kind == "inputs" else fis.add_output)(name, need(v, "range", where))
                for j, m in enumerate(need(v, "mfs", f"{where} '{name}'", seq, "a list")):
                    w = f"{where} '{name}', mfs[{j}]"
                    m = obj(m, w)
                    fis.add_mf(name, need(m, "name", w, (str,), text), need(m, "shape", w, (str,), text),
                               need(m, "params", w, seq, "a list"),
                               scale=need(m, "scale", w), lag=need(m, "lag", w),
                               allow_duplicate_name=True)
        for k, r in enumerate(need(d, "rules", sysw, seq, "a list")):
            w = f"rules[{k}]"
            r = obj(r, w)
            fis.add_rule(list(need(r, "antecedents", w, seq, "a list")),
                         list(need(r, "consequents", w, seq, "a list")),
                         weight=need(r, "weight", w), connective=need(r, "connective", w))
        return fis

    @classmethod
    def from_json(cls, text: str) -> "FuzzySystem":
        try:
            d = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"invalid JSON: {e}") from None
        return cls.from_dict(d)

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
    p = os.fspath(path)
    if isinstance(p, bytes):
        p = os.fsdecode(p)
    if not isinstance(p, str):
        raise TypeError(f"read_fis: path must be str or os.PathLike, got {type(path).__name__}")
    # The name used in messages; a non-UTF-8 file name (surrogate escapes) is shown escaped.
    shown = p.encode("utf-8", "backslashreplace").decode("utf-8")
    if "\0" in p:
        raise ValueError(f"cannot open .fis file {shown!r}: the path contains a NUL character")
    try:
        with open(p, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ValueError(f"cannot open .fis file '{shown}': {e.strerror or e}") from None
    fis = FuzzySystem._wrap(_native.parse_fis_bytes(data, shown))
    _warn_mf_labels(data.decode("utf-8", "replace"), fis, f"{shown}, ")
    return fis


def parse_fis(text: str) -> FuzzySystem:
    """Parse MATLAB .fis text."""
    if not isinstance(text, str):
        raise TypeError(f"parse_fis takes the file's text (str), got {type(text).__name__}")
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        line = text.count("\n", 0, e.start) + 1
        raise ValueError(f"line {line}: the text is not valid Unicode (a lone surrogate "
                         f"{text[e.start]!r})") from None
    fis = FuzzySystem._wrap(_native.parse_fis(text))
    _warn_mf_labels(text, fis, "")
    return fis


_FIS_SPACE = " \t\r"  # what the native reader trims
_FIS_SECTION = re.compile(r"\[(Input|Output)([0-9]+)\]")
_FIS_MF_KEY = re.compile(r"MF([0-9]+)")


def _warn_mf_labels(text: str, fis: FuzzySystem, where: str) -> None:
    """Warn about MF lines whose key disagrees with their place (``MF2=`` on the third line).

    The native reader takes a variable's MF lines in file order, as MATLAB's readfis does (the
    j-th line is MF j, whatever its key says: MathWorks' slcp1.fis labels its third line MF2=
    again); this scan only finds the lines to name, with the reader's own line rules."""
    found = []
    var = None
    count = 0
    for n, raw in enumerate(re.split(r"\r\n|\r|\n", text.lstrip("\ufeff")), 1):
        t = raw.strip(_FIS_SPACE)
        if not t or t[0] in "%#":
            continue
        if t[0] == "[":
            m = _FIS_SECTION.fullmatch(t)
            var, count = (m.group(1), int(m.group(2))) if m else None, 0
            continue
        if var is None or "=" not in t:
            continue
        m = _FIS_MF_KEY.fullmatch(t.split("=", 1)[0].strip(_FIS_SPACE))
        if m:
            count += 1
            if int(m.group(1)) != count:
                kind, k = var
                names = fis.input_names if kind == "Input" else fis.output_names
                name = names[k - 1] if 0 < k <= len(names) else f"{kind}{k}"
                found.append(f"line {n}: {kind.lower()} {name!r}: MF line {count} is labelled MF{m.group(1)}")
    if found:
        warnings.warn(f"{where}{'; '.join(found)} (MF lines are read in order, as MATLAB reads them: "
                      "the j-th line is MF j)", UserWarning, stacklevel=3)


def paper_controller(table: int = 1) -> FuzzySystem:
    """The paper's controller: Table 1 (initial) or Table 7 (tuned) MFs, the 25 rules of Table 2.

    Inputs DistanceFront, DistanceFrontLeft, DistanceFrontRight (in [0, 1]), AngleGoal (in [-1, 1],
    negative = goal on the left), Turn ([-1, 1]), DistanceGoal ([0, 1]); output Steer ([-1, 1],
    negative = turn left).
    """
    if table not in (1, 7):
        raise ValueError(f"paper_controller: table must be 1 or 7, got {table!r}")
    return FuzzySystem._wrap(_native.paper_controller(int(table)))
