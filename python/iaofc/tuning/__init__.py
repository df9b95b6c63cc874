"""Tuning a fuzzy controller's membership functions with a metaheuristic (the paper's IAOFC).

- :class:`ParameterSpace`  the controller's MF parameters as a named, bounded vector
- :func:`tune`             tune on one or several maps (native, parallel inner loop);
                           returns a :class:`TuneResult`; its settings are a :class:`TuneConfig`
- :func:`make_task`, :func:`run_task`  one tuning run as a picklable task, and running it
                           (what ``tune(..., executor=)`` and the reproduction send to workers)
- :func:`evaluate_controller`  a controller's cost and metrics on maps, as ``tune`` measures them
- :func:`process_pool`     a spawn-based process pool for many runs (``executor=`` of ``tune``
                           and of the reproduction); a dask ``distributed.Client`` works too
"""
from __future__ import annotations

from ._executor import as_executor, map_tasks, process_pool
from ._config import DEFAULT_MAX_STEPS, TuneConfig
from ._result import TuneResult
from ._space import ParameterSpace, format_mf, mf_rows, table_markdown, table_rows
from ._tune import (CHECKPOINT_FORMAT, combine_repeats, evaluate_controller, load_checkpoint, make_task,
                    run_task, save_checkpoint, tune)

__all__ = ["ParameterSpace", "TuneConfig", "DEFAULT_MAX_STEPS", "TuneResult", "tune", "make_task", "run_task",
           "evaluate_controller", "process_pool",
           "as_executor", "map_tasks", "load_checkpoint", "save_checkpoint", "combine_repeats",
           "CHECKPOINT_FORMAT", "format_mf", "mf_rows", "table_markdown", "table_rows"]
