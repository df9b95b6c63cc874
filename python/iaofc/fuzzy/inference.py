"""Evaluating a fuzzy system: one input vector or a batch (natively, in parallel with the GIL
released), the trace of one evaluation, membership degrees and the output grid. The methods of
:class:`iaofc.fuzzy.FuzzySystem` that compute rather than build (a base class of it)."""
from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from .._core import fuzzy as _native
from .values import TYPE_REDUCTIONS, Trace, VarRef

__all__ = ["Inference"]

_CHUNK = 1 << 18    # rows per native batch call (about 0.3 s of work on one core)


class Inference:
    """Evaluation on a native system ``self._sys`` (the variables and names come from
    :class:`iaofc.fuzzy.FuzzySystem`, which derives from it)."""

    _sys: Any
    _ws: Any
    _single_output: bool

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
