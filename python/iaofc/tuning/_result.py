"""TuneResult: what ``iaofc.tune`` returns (an ``OptimizeResult``-like dict with the tuned controller)."""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_write_json, atomic_write_text
from .._optimize_result import OptimizeResult
from . import inputs as _inputs
from ._space import mf_rows, table_markdown, table_rows


def _jsonable(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, dict):
        return {str(k): _jsonable(w) for k, w in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(w) for w in v]
    return v


class TuneResult(OptimizeResult):
    """The result of tuning a controller.

    A dict with attribute access, like ``scipy.optimize.OptimizeResult`` (without importing scipy's
    optimizer package, which would cost a third of a short run). Attributes (also dict keys):

    controller   the tuned FuzzySystem
    cost / fun   its mean episode cost over the tuning maps and seeds (lower is better)
    x, names     the tuned parameter vector and its names
    metrics      per map: episode metrics of the tuned controller (outcome, path_length, time, ...)
    history      best cost after each iteration (convergence curve)
    nit, nfev    iterations and cost evaluations (nfev counts candidate controllers)
    method, seed, pop_size, max_iter, wall_time
    interrupted  True if stopped by Ctrl-C / a callback (the result is the best so far)
    runs         for ``repeats > 1``: the summary (cost, seed, run, history) of every repeat
    initial_cost the start controller's cost on the same episodes
    lanes        where the episode threads spent the run's batches: threads, batches,
                 batch_seconds (their wall time), lane_seconds (per thread, the wall time inside
                 episodes) and busy_fraction = sum(lane_seconds) / (threads x batch_seconds); what
                 the batches' schedule and the thread pool leave of the threads (a speed-up below
                 it is the machine's: its cores slower when both run)
    """

    def table(self) -> list[list[str]]:
        """The tuned MFs in the paper's Table 7 layout: rows [variable, term, MF, parameters]."""
        return table_rows(self.controller)

    def table_markdown(self, title: str | None = "Tuned membership functions (Table 7 layout)") -> str:
        return table_markdown(self.controller, title)

    def summary(self) -> str:
        replayed = self.nfev - self.get("evaluated", self.nfev)
        done = (f"{self.nfev} evaluations, {replayed} of them replayed from the checkpoint"
                if replayed > 0 else f"{self.nfev} evaluations")
        lines = [f"{self.method}: cost {self.cost:.6g} after {self.nit} iterations "
                 f"({done}, {self.wall_time:.1f} s)"
                 + (" [interrupted]" if self.get("interrupted") else "")]
        if self.get("initial_cost") is not None:
            lines.append(f"start controller's cost {self.initial_cost:.6g}")
        for name, m in self.metrics.items():
            lines.append(f"  {name}: {m['outcome']}, length {m['path_length']:.1f}, "
                         f"time {m['time']:.1f} s, cost {m['cost']:.4g}")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        d = {k: v for k, v in self.items() if k != "controller"}
        d["controller_fis"] = _inputs.fis_text(self.controller)
        d["table7"] = mf_rows(self.controller)
        return _jsonable(d)

    def to_json(self, **kwargs: Any) -> str:
        kwargs.setdefault("indent", 2)
        return json.dumps(self.to_dict(), **kwargs)

    def save(self, path: str | os.PathLike) -> Path:
        """Write the result as JSON (atomically); ``.fis`` paths get the controller only."""
        path = Path(path)
        if path.suffix.lower() == ".fis":
            return self.save_controller(path)
        return atomic_write_json(path, self.to_dict())

    def save_controller(self, path: str | os.PathLike) -> Path:
        """Write the tuned controller as a MATLAB ``.fis`` file (atomically)."""
        return atomic_write_text(path, _inputs.fis_text(self.controller))

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "TuneResult":
        d = dict(d)
        d.pop("table7", None)
        d["controller"] = _inputs.parse_fis_text(d.pop("controller_fis"))
        for k in ("x", "history"):
            if k in d:
                d[k] = np.asarray(d[k], dtype=float)
        return cls(d)

    @classmethod
    def load(cls, path: str | os.PathLike) -> "TuneResult":
        """A result written by :meth:`save`; ValueError naming the file for anything else."""
        where = os.fspath(path)
        try:
            d = json.loads(Path(path).read_bytes().decode("utf-8"))
        except UnicodeDecodeError:
            raise ValueError(f"{where}: not a tuning result (not UTF-8 JSON text)") from None
        except RecursionError:  # json's decoder recurses once per level
            raise ValueError(f"{where}: not a tuning result (JSON nested too deeply)") from None
        except json.JSONDecodeError as e:
            raise ValueError(f"{where}: not a tuning result (invalid JSON: {e})") from None
        if not isinstance(d, dict) or not isinstance(d.get("controller_fis"), str):
            raise ValueError(f"{where}: not a tuning result (no 'controller_fis' text)")
        try:
            return cls.from_dict(d)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{where}: not a tuning result ({e})") from None

    # Picklable whatever the native FuzzySystem supports (for process pools and Dask).
    def __reduce__(self):
        return (TuneResult.from_dict, (self.to_dict(),))

    def __repr__(self) -> str:
        return f"TuneResult({self.summary()})"
