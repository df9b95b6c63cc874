"""Population-based optimizers (AO, IAO, PSOGWO, SSA family, EOSMA/COA, ...).

The algorithms run natively (C++, ``iaofc._core.optim``). Two ways to drive them:

* :func:`minimize` - scipy-like. A *native* problem (an instance of
  :class:`Problem`, e.g. ``iaofc.benchmarks.get("F1")`` or the tuning layer's
  navigation problem) is evaluated natively in parallel (OpenMP), the GIL released,
  in chunks of iterations so that callbacks, progress bars and Ctrl-C work. Any
  other Python callable is called from a Python loop: once per candidate, or once
  per batch with the whole population as an ``(N, D)`` array if it is marked
  :func:`vectorized`.
* :class:`Optimizer` - ask/tell, for your own evaluation loop. ``minimize`` is
  built on it, so an ask/tell loop reproduces ``minimize`` exactly.

Reproducibility: a run is a pure function of ``seed`` (and, for :func:`run_many`,
the run index); results are bit-identical for any number of threads
(:func:`set_num_threads`).
"""
from __future__ import annotations

import numbers
import time
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from scipy.optimize import OptimizeResult as _ScipyOptimizeResult

from iaofc._checks import text, to_float
from iaofc._core import fuzzy as _fuzzy_core
from iaofc._core import optim as _core

Problem = _core.Problem

__all__ = [
    "OptimizeResult",
    "Optimizer",
    "Problem",
    "methods",
    "minimize",
    "num_threads",
    "plot_convergence",
    "run_many",
    "set_num_threads",
    "vectorized",
]

# status codes of OptimizeResult
STATUS_MAX_ITER = 0
STATUS_MAX_EVALS = 1
STATUS_CALLBACK = 2
STATUS_INTERRUPTED = 3


class OptimizeResult(_ScipyOptimizeResult):
    """scipy's OptimizeResult with the fields of an iaofc run.

    x, fun, nfev, nit, history (best value after each iteration, numpy),
    wall_time (s), message, success, status, method, seed.
    """


def vectorized(fun: Callable) -> Callable:
    """Mark ``fun`` as vectorized: it receives the whole population as one (N, D)
    array and returns N values. Usable as a decorator; returns ``fun`` itself."""
    try:
        fun.vectorized = True
    except AttributeError:  # e.g. a builtin; wrap it
        inner = fun

        def fun(X):  # noqa: F811
            return inner(X)

        fun.vectorized = True
    return fun


def set_num_threads(n: int) -> None:
    """Number of OpenMP threads for native evaluation and :func:`run_many`."""
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise TypeError(f"set_num_threads: n must be an int, got {type(n).__name__}")
    bound = _fuzzy_core.MAX_BATCH_THREADS  # core::kMaxThreads, before the C int could overflow
    if not 1 <= n <= bound:
        raise ValueError(f"set_num_threads: n must be in [1, {bound}], got {n}")
    _core.set_num_threads(int(n))


def num_threads() -> int:
    return _core.num_threads()


def methods() -> dict[str, dict[str, Any]]:
    """Algorithms and their options: ``{name: {"description": str, "options":
    {option: {"default", "description", "choices", "min", "max"}}}}``."""
    out = {}
    for m in _core.methods():
        opts = {}
        for o in m["options"]:
            spec = {"default": o["default"], "description": o["description"]}
            if o["choices"]:
                spec["choices"] = list(o["choices"])
            else:
                spec["min"], spec["max"] = o["min"], o["max"]
            opts[o["name"]] = spec
        out[m["name"]] = {"description": m["description"], "options": opts}
    return out


# ----------------------------------------------------------------- validation
_INT32 = 2**31 - 1


def _int(name: str, value: Any, minimum: int, maximum: int = _INT32) -> int:
    """An int in [minimum, maximum]; the maximum is the native type's (the native checks then
    give the tighter bounds, e.g. pop_size <= 1e6), so that the conversion cannot fail."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    if value > maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {value}")
    return int(value)


def _bounds(bounds: Any, problem: Problem | None) -> tuple[np.ndarray, np.ndarray]:
    if bounds is None:
        if problem is None:
            raise ValueError("bounds are required for a Python objective")
        return np.asarray(problem.lower, float), np.asarray(problem.upper, float)
    if hasattr(bounds, "lb") and hasattr(bounds, "ub"):  # scipy.optimize.Bounds
        lo, hi = np.atleast_1d(np.asarray(bounds.lb, float)), np.atleast_1d(np.asarray(bounds.ub, float))
        if lo.shape != hi.shape:
            raise ValueError(f"bounds: lb has shape {lo.shape} but ub has shape {hi.shape}")
    else:
        try:
            b = np.asarray(bounds, dtype=float)
        except OverflowError:
            raise ValueError("bounds: a value is too large for a float (not finite)") from None
        except (TypeError, ValueError) as e:
            raise TypeError(f"bounds must be a sequence of (low, high) pairs: {e}") from None
        if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] == 0:
            raise ValueError(f"bounds must be a sequence of (low, high) pairs, got shape {b.shape}")
        lo, hi = b[:, 0].copy(), b[:, 1].copy()
    for j, (a, c) in enumerate(zip(lo, hi)):
        if not (np.isfinite(a) and np.isfinite(c)):
            raise ValueError(f"bounds[{j}] = ({a}, {c}) is not finite")
        if a > c:
            raise ValueError(f"bounds[{j}]: low {a} > high {c}")
    if problem is not None and lo.size != problem.dim:
        raise ValueError(f"bounds have {lo.size} dimensions but problem {problem.name!r} has {problem.dim}")
    return lo, hi


def _x0(x0: Any, dim: int, pop_size: int) -> np.ndarray | None:
    """x0 as a C-ordered (M, D) float array (1-D = one individual), checked."""
    if x0 is None:
        return None
    try:
        a = np.array(x0, dtype=float)
    except OverflowError:
        raise ValueError("x0: a value is too large for a float (not finite)") from None
    except (TypeError, ValueError) as e:
        raise ValueError(f"x0 must be an array of numbers: {e}") from None
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != dim:
        raise ValueError(f"x0 must have shape ({dim},) or (M, {dim}) for a {dim}-dimensional "
                         f"problem, got {np.shape(x0)}")
    if not 1 <= a.shape[0] <= pop_size:
        raise ValueError(f"x0 has {a.shape[0]} rows; it needs 1..pop_size = {pop_size}")
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        i, j = (int(v) for v in bad[0])
        raise ValueError(f"x0: row {i}, column {j} is not finite ({a[i, j]})")
    return np.ascontiguousarray(a)


def _options(method: str, options: Mapping[str, Any]) -> dict[str, float | str]:
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, got {type(method).__name__}")
    known = methods()
    if method not in known:
        raise ValueError(f"unknown method {method!r}; available: {', '.join(known)}")
    out: dict[str, float | str] = {}
    for k, v in options.items():
        if k not in known[method]["options"]:
            valid = ", ".join(known[method]["options"]) or "none"
            raise ValueError(f"method {method!r}: unknown option {k!r} (valid options: {valid})")
        if isinstance(v, str):
            out[k] = text(v, f"method {method!r}: option {k!r}")
        elif isinstance(v, numbers.Real) and not isinstance(v, bool):
            out[k] = to_float(v)
        else:
            raise TypeError(f"method {method!r}: option {k!r} must be a number or a str, got {type(v).__name__}")
    return out


# ----------------------------------------------------------------- ask / tell
class Optimizer:
    """Ask/tell interface to any algorithm.

    >>> opt = Optimizer("IAO", bounds=[(-5, 5)] * 3, max_iter=50, seed=1)
    >>> while not opt.done:
    ...     X = opt.ask()                      # (n, D) candidates, inside the box
    ...     opt.tell((X ** 2).sum(axis=1))     # their values
    >>> res = opt.result()

    One iteration may ask several batches (e.g. IAO: main update, danger warning,
    one perturbed best); ``nit`` counts iterations.

    ``x0`` seeds the initial population as in :func:`minimize`: the first ``ask()``
    returns its rows (clipped to the box) first, then random individuals.
    """

    def __init__(self, method: str = "IAO", bounds: Any = None, pop_size: int = 30,
                 max_iter: int = 500, max_evals: int | None = None, seed: int = 0, *,
                 problem: Problem | None = None, run: int = 0, x0: Any = None, **options: Any):
        lo, hi = _bounds(bounds, problem)
        pop_size = _int("pop_size", pop_size, 1)
        max_iter = _int("max_iter", max_iter, 0)
        evals = -1 if max_evals is None else _int("max_evals", max_evals, 1, 2**63 - 1)
        seed = _int("seed", seed, 0, 2**64 - 1)
        run = _int("run", run, 0, 2**64 - 1)
        self.method = method
        self.seed = seed
        self._algo = _core.make_algorithm(method, lo, hi, pop_size, max_iter, evals, seed, run,
                                          _options(method, options), _x0(x0, lo.size, pop_size))
        self._t0 = time.perf_counter()

    done = property(lambda self: self._algo.done)
    nit = property(lambda self: self._algo.nit)
    nfev = property(lambda self: self._algo.nfev)
    best_x = property(lambda self: np.asarray(self._algo.best_x))
    best_f = property(lambda self: self._algo.best_f)
    population = property(lambda self: (np.asarray(self._algo.population_x), np.asarray(self._algo.population_f)))

    def ask(self) -> np.ndarray:
        return np.asarray(self._algo.ask())

    def tell(self, f: Any) -> None:
        v = np.asarray(f, dtype=float).reshape(-1)
        bad = np.flatnonzero(np.isnan(v))
        if bad.size:
            raise ValueError(f"objective returned NaN for candidate {int(bad[0])}")
        self._algo.tell(np.ascontiguousarray(v))

    def run_native(self, problem: Problem, iterations: int) -> int:
        """Advance on a native problem by up to `iterations` iterations (GIL released)."""
        return self._algo.run(problem, iterations)

    def result(self, message: str | None = None, status: int | None = None) -> OptimizeResult:
        a = self._algo
        if status is None:
            status = STATUS_MAX_EVALS if a.budget_exhausted else STATUS_MAX_ITER
        if message is None:
            message = ("maximum number of evaluations reached" if status == STATUS_MAX_EVALS
                       else "maximum number of iterations reached")
        return OptimizeResult(
            x=np.asarray(a.best_x), fun=float(a.best_f), nfev=int(a.nfev), nit=int(a.nit),
            history=np.asarray(a.history, dtype=float), wall_time=time.perf_counter() - self._t0,
            message=message, success=status in (STATUS_MAX_ITER, STATUS_MAX_EVALS), status=status,
            method=self.method, seed=self.seed)


# ----------------------------------------------------------------- minimize
def _python_evaluator(fun: Callable) -> Callable[[np.ndarray], np.ndarray]:
    if getattr(fun, "vectorized", False):
        def evaluate(X):
            v = np.asarray(fun(X), dtype=float)
            if v.shape not in ((X.shape[0],), (X.shape[0], 1)):
                raise ValueError(f"vectorized objective must return shape ({X.shape[0]},), got {v.shape}")
            v = v.reshape(-1)
            bad = np.flatnonzero(np.isnan(v))
            if bad.size:
                raise ValueError(f"objective returned NaN at x={X[bad[0]].tolist()}")
            return v
        return evaluate

    def evaluate(X):
        out = np.empty(X.shape[0])
        for i, x in enumerate(X):
            y = fun(x)
            if type(y) is not float and not isinstance(y, (np.floating, np.integer, int)) or isinstance(y, bool):
                try:  # 0-d / 1-element arrays and other real scalars
                    y = np.asarray(y, dtype=float).reshape(())
                except (TypeError, ValueError):
                    raise ValueError(f"objective must return a real scalar, got {y!r} at x={x.tolist()}") from None
            y = to_float(y)
            if y != y:
                raise ValueError(f"objective returned NaN at x={x.tolist()}")
            out[i] = y
        return out
    return evaluate


def minimize(fun: Problem | Callable, bounds: Any = None, method: str = "IAO", pop_size: int = 30,
             max_iter: int = 500, max_evals: int | None = None, seed: int = 0,
             callback: Callable[[OptimizeResult], Any] | None = None, progress: bool = False,
             x0: Any = None, **options: Any) -> OptimizeResult:
    """Minimise ``fun`` over a box with a population-based algorithm.

    fun: a native :class:`Problem` (``bounds`` may then be omitted) or a Python
        callable ``f(x) -> float`` (``x`` of shape (D,)); a callable marked
        :func:`vectorized` gets the population ``(N, D)`` and returns ``(N,)``.
    bounds: sequence of (low, high) pairs or ``scipy.optimize.Bounds``.
    method: a name from :func:`methods` (default "IAO"); ``**options`` its options.
    max_iter / max_evals: stop after whichever comes first (``max_evals`` counts
        every evaluation, including the initial population).
    callback: called after every iteration with an intermediate OptimizeResult;
        returning True stops the run.
    progress: show a tqdm progress bar.
    x0: seeds of the initial population, like scipy's ``x0``: a 1-D array of length D
        (one individual) or an (M, D) array with 1 <= M <= pop_size. Its rows, clipped
        to the box, replace the first M random individuals; the other individuals and
        every later random draw are those of the unseeded run. Since the seeds are
        evaluated, ``fun`` is never worse than the best of them. Wrong shape or
        non-finite values raise ValueError.

    Ctrl-C stops the run and returns the best so far (``status`` 3, message says so).
    Returns an :class:`OptimizeResult` (x, fun, nfev, nit, history, wall_time,
    message, success, status).
    """
    native = isinstance(fun, Problem)
    if not native and not callable(fun):
        raise TypeError(f"fun must be a native iaofc Problem or a callable, got {type(fun).__name__}")
    opt = Optimizer(method, bounds, pop_size, max_iter, max_evals, seed,
                    problem=fun if native else None, x0=x0, **options)
    if not native and opt._algo.dim < 1:
        raise ValueError("bounds must have at least one dimension")
    evaluate = None if native else _python_evaluator(fun)
    bar = None
    if progress:
        from ._optional import progress_bar
        bar = progress_bar(total=max_iter, desc=method, unit="it", leave=False)
    status = message = None
    chunk, last_nit = 1, 0
    try:
        while not opt.done:
            if native:
                t = time.perf_counter()
                opt.run_native(fun, 1 if callback is not None else chunk)
                if time.perf_counter() - t < 0.05 and chunk < 1 << 16:
                    chunk *= 2  # return to Python about every 50 ms
            else:
                X = opt.ask()
                if X.shape[0] == 0:
                    break
                opt.tell(evaluate(X))
            if opt.nit != last_nit:
                if bar is not None:
                    bar.update(opt.nit - last_nit)
                    bar.set_postfix(best=f"{opt.best_f:.4g}", refresh=False)
                last_nit = opt.nit
                if callback is not None and callback(opt.result()) is True:
                    status, message = STATUS_CALLBACK, "stopped by the callback"
                    break
    except KeyboardInterrupt:
        status = STATUS_INTERRUPTED
        message = "interrupted by the user (KeyboardInterrupt); the best point found so far is returned"
    finally:
        if bar is not None:
            bar.close()
    return opt.result(message, status)


def run_many(problem: Problem, method: str = "IAO", runs: int = 30, pop_size: int = 30,
             max_iter: int = 500, max_evals: int | None = None, seed: int = 0, first_run: int = 0,
             x0: Any = None, **options: Any) -> dict[str, np.ndarray]:
    """``runs`` independent runs on a native problem, in parallel natively (OpenMP
    over runs). Run r uses the streams of (seed, first_run + r), so the result does
    not depend on the number of threads or on how runs are batched. ``x0`` seeds
    every run's initial population (as in :func:`minimize`).

    Returns arrays: x (runs, D), fun, nfev, nit, history (runs, nit), wall_time.
    """
    if not isinstance(problem, Problem):
        raise TypeError(f"run_many needs a native Problem, got {type(problem).__name__}")
    runs = _int("runs", runs, 1)
    pop_size = _int("pop_size", pop_size, 1)
    x, fun, nfev, nit, hist, wall = _core.run_many(
        problem, method, _options(method, options), pop_size,
        _int("max_iter", max_iter, 0), -1 if max_evals is None else _int("max_evals", max_evals, 1, 2**63 - 1),
        _int("seed", seed, 0, 2**64 - 1), runs, _int("first_run", first_run, 0),
        _x0(x0, problem.dim, pop_size))
    return {"x": np.asarray(x), "fun": np.asarray(fun), "nfev": np.asarray(nfev, dtype=np.int64),
            "nit": np.asarray(nit, dtype=np.int64), "history": np.asarray(hist),
            "wall_time": np.asarray(wall)}


# ----------------------------------------------------------------- plots
def _curve(r: Any) -> np.ndarray:
    if isinstance(r, Mapping) and "history" in r:
        h = np.asarray(r["history"], dtype=float)
    else:
        h = np.asarray(r, dtype=float)
    return h.mean(axis=0) if h.ndim == 2 else h


def plot_convergence(results: Any, labels: Sequence[str] | None = None, ax: Any = None,
                     log: bool | None = None, title: str | None = None, offset: float = 0.0):
    """Convergence curves (best value per iteration) and return the Figure.

    results: an OptimizeResult, a history array (1-D, or 2-D runs x iterations:
    the mean over runs is drawn), a list of those, or a dict label -> one of those.
    log: log y axis; default: when every plotted value - offset is >= 0 (zeros are
    not drawn).
    offset: subtracted before plotting (e.g. the known optimum).
    """
    from ._optional import require_matplotlib

    require_matplotlib("plot_convergence")
    import matplotlib.pyplot as plt

    if isinstance(results, Mapping) and "history" not in results:
        labels = list(results.keys()) if labels is None else list(labels)
        items = list(results.values())
    elif isinstance(results, (list, tuple)):
        items = list(results)
    else:
        items = [results]
    if labels is None:
        labels = [getattr(r, "method", None) or f"run {k}" if isinstance(r, Mapping) else f"run {k}"
                  for k, r in enumerate(items)]
    if len(labels) != len(items):
        raise ValueError(f"{len(labels)} labels for {len(items)} results")
    curves = [_curve(r) - offset for r in items]
    if ax is None:
        fig, ax = plt.subplots(figsize=(5, 3.5))
    else:
        fig = ax.figure
    if log is None:
        log = all(np.all(c >= 0) for c in curves) and any(np.any(c > 0) for c in curves)
    for c, lab in zip(curves, labels):
        ax.plot(np.arange(1, c.size + 1), c, label=lab)
    if log:
        ax.set_yscale("log", nonpositive="mask")  # exact zeros are not drawn
    ax.set_xlabel("iteration")
    ax.set_ylabel("best value" + (f" - {offset:g}" if offset else ""))
    if title:
        ax.set_title(title)
    ax.legend(fontsize="small")
    return fig
