"""Scale-out plumbing: send independent tuning runs to any ``concurrent.futures`` executor.

A Dask ``distributed.Client`` is accepted too (its ``get_executor()`` is a ``concurrent.futures``
executor); dask is an optional dependency and is never imported here unless a Client is passed.
Process pools must use the *spawn* start method: a child forked after the parent ran an OpenMP
region hangs in libgomp.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
from typing import Any, Callable, Sequence


def process_pool(max_workers: int | None = None) -> cf.ProcessPoolExecutor:
    """A ``ProcessPoolExecutor`` whose workers are started with *spawn* (safe with OpenMP)."""
    if max_workers is not None and int(max_workers) < 1:
        raise ValueError(f"max_workers must be >= 1, got {max_workers}")
    return cf.ProcessPoolExecutor(max_workers=max_workers,
                                  mp_context=multiprocessing.get_context("spawn"))


def _is_dask_client(obj: Any) -> bool:
    return type(obj).__module__.split(".")[0] == "distributed" and hasattr(obj, "get_executor")


def as_executor(executor: Any) -> cf.Executor | None:
    """``None``, a ``concurrent.futures.Executor`` or a Dask ``Client`` -> an Executor (or None)."""
    if executor is None or isinstance(executor, cf.Executor):
        return executor
    if _is_dask_client(executor):
        return executor.get_executor()
    if hasattr(executor, "submit") and callable(executor.submit):
        return executor  # duck-typed: anything with submit() returning a Future-like object
    raise TypeError(f"executor must be a concurrent.futures.Executor or a dask.distributed.Client, "
                    f"got {type(executor).__name__}")


def map_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], executor: Any = None,
              progress: Any = None) -> list[Any]:
    """``[fn(t) for t in tasks]``, in order, run in ``executor`` if given.

    ``progress`` is called with each finished task's index (for a progress bar). A task's exception
    is re-raised here with the task's index in the message; the remaining tasks are cancelled.
    """
    ex = as_executor(executor)
    results: list[Any] = [None] * len(tasks)
    if ex is None:
        for i, t in enumerate(tasks):
            results[i] = fn(t)
            if progress is not None:
                progress(i)
        return results
    futures = {ex.submit(fn, t): i for i, t in enumerate(tasks)}
    try:
        for fut in cf.as_completed(futures):
            i = futures[fut]
            try:
                results[i] = fut.result()
            except Exception as exc:  # name the task, keep the original as cause
                raise _renamed(exc, f"task {i} failed: {exc}") from exc
            if progress is not None:
                progress(i)
    except BaseException:
        for fut in futures:
            fut.cancel()
        raise
    return results


def _renamed(exc: Exception, message: str) -> Exception:
    try:
        return type(exc)(message)
    except Exception:
        return RuntimeError(message)
