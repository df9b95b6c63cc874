"""``iaofc.tune``: tune a controller's membership functions with a metaheuristic.

The inner loop is native (``_core.tuning.TuningRun``): the whole population's episodes run in
parallel in C++ with the GIL released; control comes back to Python after every iteration for
the progress bar, Ctrl-C, the callback and checkpoints.

Checkpoints: the optimizers have no state export, so a checkpoint holds the run's evaluation
log (every batch's costs, with a hash of the batch). Resuming builds the same algorithm with the
same seed and replays the log without running an episode: the result is bit-identical to an
uninterrupted run.
"""
from __future__ import annotations

import hashlib
import io
import json
import math
import os
import time
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .._checks import path_text
from .._io import atomic_write_bytes
from . import inputs as _inputs
from ._config import DEPRECATED_NAMES, TuneConfig
from ._executor import map_tasks
from ._result import TuneResult
from ._space import ParameterSpace

CHECKPOINT_FORMAT = "iaofc-tune-checkpoint/2"  # /2: the log carries a SHA-256
_CHECKPOINT_FORMAT_1 = "iaofc-tune-checkpoint/1"
OUTCOMES = ("goal", "collision", "timeout")


def _fingerprint(cfg: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(cfg, sort_keys=True).encode()).hexdigest()


def _log_checksum(fingerprint: str, sizes: np.ndarray, hashes: np.ndarray, values: np.ndarray) -> str:
    """SHA-256 of the configuration fingerprint and the log's bytes (little-endian)."""
    h = hashlib.sha256(fingerprint.encode())
    for a, dt in ((sizes, "<i8"), (hashes, "<u8"), (values, "<f8")):
        h.update(np.ascontiguousarray(a, dtype=dt).tobytes())
    return h.hexdigest()


def save_checkpoint(path: str | os.PathLike, cfg: dict[str, Any], run: Any) -> Path:
    sizes, hashes, values, iters = run.get_log()
    if len(hashes) != len(sizes):
        raise RuntimeError("save_checkpoint: this run keeps no batch hashes (log_hashes=False)")
    sizes = np.asarray(sizes, dtype=np.int64)
    hashes = np.asarray(hashes, dtype=np.uint64)
    values = np.asarray(values, dtype=np.float64)
    fp = _fingerprint(cfg)
    meta = {"format": CHECKPOINT_FORMAT, "config": cfg, "fingerprint": fp,
            "log_sha256": _log_checksum(fp, sizes, hashes, values),
            "iterations": int(iters), "nfev": int(run.nfev), "best_cost": float(run.best_f),
            "saved": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    buf = io.BytesIO()
    np.savez(buf, meta=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8),
             sizes=sizes, hashes=hashes, values=values)
    return atomic_write_bytes(path, buf.getvalue())


_LOG_DTYPES = {"sizes": np.int64, "hashes": np.uint64, "values": np.float64}


def load_checkpoint(path: str | os.PathLike) -> dict[str, Any]:
    """A checkpoint's metadata and log (``meta``, ``sizes``, ``hashes``, ``values``).

    Raises ValueError naming the file for anything that is not an intact checkpoint: an empty,
    truncated or bit-flipped file, a crafted one with missing or mistyped entries, or a log
    whose checksum does not match (edited costs would resume into a different result)."""
    def bad(why: str) -> ValueError:
        return ValueError(" ".join(f"checkpoint {path}: {why}".split()))  # one line

    try:
        with open(path, "rb") as f:
            magic = f.read(4)
    except (IsADirectoryError, PermissionError, FileNotFoundError) as exc:
        raise bad(f"cannot be read ({exc.strerror or exc})") from None
    except OSError as exc:
        raise bad(f"cannot be read ({exc.strerror or exc})") from None
    if magic != b"PK\x03\x04":  # an .npz is a zip archive; anything else is not a checkpoint
        raise bad("not an iaofc checkpoint (not a .npz archive: " +
                  ("the file is empty)" if not magic else "its first bytes are not a zip archive's)"))
    try:
        with np.load(Path(path), allow_pickle=False) as z:
            raw = {k: z[k] for k in ("meta", *_LOG_DTYPES)}
        meta = json.loads(bytes(np.asarray(raw["meta"], dtype=np.uint8)).decode("utf-8"))
    except (IsADirectoryError, PermissionError, FileNotFoundError) as exc:
        raise bad(f"cannot be read ({exc.strerror or exc})") from None
    except Exception as exc:  # a damaged zip/npy raises many kinds (BadZipFile, EOFError, ...)
        raise bad(f"not an intact iaofc checkpoint ({type(exc).__name__}: {exc})") from None
    if not isinstance(meta, dict):
        raise bad("not an intact iaofc checkpoint (metadata is not an object)")
    if meta.get("format") not in (CHECKPOINT_FORMAT, _CHECKPOINT_FORMAT_1):
        raise bad(f"format {meta.get('format')!r}, expected {CHECKPOINT_FORMAT!r}")
    for key, typ in (("config", dict), ("fingerprint", str)):
        if not isinstance(meta.get(key), typ):
            raise bad(f"not an intact iaofc checkpoint (metadata '{key}' missing or not a {typ.__name__})")
    out: dict[str, Any] = {"meta": meta}
    for k, dt in _LOG_DTYPES.items():
        a = raw[k]
        if a.ndim != 1 or a.dtype != dt:
            raise bad(f"not an intact iaofc checkpoint ('{k}' must be a 1-D {np.dtype(dt).name} array, "
                      f"got {a.ndim}-D {a.dtype})")
        out[k] = a
    if meta["format"] == CHECKPOINT_FORMAT:  # format 1 (no checksum) is still read
        want = _log_checksum(meta["fingerprint"], out["sizes"], out["hashes"], out["values"])
        if meta.get("log_sha256") != want:
            raise bad("the evaluation log does not match its checksum (the file was changed or damaged); "
                      "delete it to start again")
    sizes = out["sizes"]
    if len(out["hashes"]) != len(sizes) or (sizes < 0).any() or int(sizes.sum()) != len(out["values"]):
        raise bad("the evaluation log is inconsistent (batch sizes, hashes and values do not match)")
    if np.isnan(out["values"]).any():
        raise bad("the evaluation log holds NaN costs")
    return out


def _noise_spellings(cfg: dict[str, Any]) -> list[dict[str, Any]]:
    """``cfg`` and, for the paper's robot with sensor noise, the same configuration under the
    other spelling: ``noise=x`` (deprecated; the top-level ``noise``) and ``noise_sigma=x`` (an
    episode keyword) run the same episodes, so a checkpoint of either resumes with either."""
    out = [cfg]
    episode = cfg.get("episode")
    if cfg.get("noise") == 0.0 and episode is not None and list(episode) == ["noise_sigma"]:
        alt = {k: v for k, v in cfg.items() if k != "episode"}
        alt["noise"] = float(episode["noise_sigma"])
        out.append(alt)
    elif cfg.get("noise") and episode is None:
        out.append({**cfg, "noise": 0.0, "episode": {"noise_sigma": cfg["noise"]}})
    return out


def _check_resume(path: Path, ck: dict[str, Any], cfg: dict[str, Any]) -> None:
    old = ck["meta"]["config"]
    if ck["meta"]["fingerprint"] in {_fingerprint(c) for c in _noise_spellings(cfg)}:
        return
    diff = sorted(k for k in set(old) | set(cfg) if old.get(k) != cfg.get(k))
    why = ""
    if "max_iter" in diff:
        # The algorithms' schedules (IAO's and AO's phases, GWO's a, ...) depend on max_iter from
        # the first iteration, so a longer run is a different run, not a continuation.
        why = (f"; a checkpoint cannot be extended to more iterations (it has max_iter "
               f"{old.get('max_iter')}): every algorithm's schedule depends on max_iter from the "
               "first iteration")
    raise ValueError(f"checkpoint {path} was written by a different tuning configuration "
                     f"(differs in: {', '.join(diff)}){why}; delete it or pass another checkpoint "
                     "file")


def _metrics(arrays: dict[str, np.ndarray], map_names: Sequence[str]) -> dict[str, dict[str, Any]]:
    """Per map: the mean over seeds of every metric, the outcomes, the success rate."""
    out: dict[str, dict[str, Any]] = {}
    for m, name in enumerate(map_names):
        oc = arrays["outcome"][0, m, :]
        d: dict[str, Any] = {"outcome": OUTCOMES[int(oc[0])] if len(oc) == 1 else
                             f"{int(np.sum(oc == 0))}/{len(oc)} goal",
                             "success_rate": float(np.mean(oc == 0)),
                             "outcomes": [OUTCOMES[int(v)] for v in oc]}
        for k, v in arrays.items():
            if k == "outcome":
                continue
            d[k] = float(np.mean(v[0, m, :]))
        key = name
        i = 2
        while key in out:
            key = f"{name}#{i}"
            i += 1
        out[key] = d
    return out


def _problem(space: Any, maps_n: list, config: TuneConfig, clearance: bool) -> Any:
    """The native NavigationProblem of ``config``'s episodes (clearance on for the metrics)."""
    from .._core import tuning as _ct

    return _ct.NavigationProblem(space.native, maps_n, config.navigation_options(clearance))


def evaluate_controller(controller: Any, maps: Any, episode_seeds: int | Sequence[int] = 1,
                        **options: Any) -> dict[str, Any]:
    """A controller's mean cost and per-map metrics on ``maps``: the same episodes ``tune`` runs.

    ``options``: ``dropout``, ``max_steps``, ``type1``, ``threads`` and the simulator's episode
    keywords (``noise_sigma``, ``robot``, ...; ``iaofc.sim.episode.OPTION_NAMES``), as for
    ``tune``. ``noise`` and ``n_threads`` are deprecated spellings of ``noise_sigma`` and
    ``threads``."""
    from ..sim.episode import OPTION_NAMES

    allowed = {*TuneConfig.EPISODE_FIELDS, *DEPRECATED_NAMES, *OPTION_NAMES}
    unknown = set(options) - allowed
    if unknown:
        raise TypeError(f"unknown option(s) {sorted(unknown)} (episode options: iaofc.sim.episode.OPTION_NAMES)")
    config = TuneConfig.from_keywords(episode_seeds=episode_seeds, search=False, **options)
    maps_n, names = _inputs.resolve_maps(maps)
    space = ParameterSpace(controller)
    prob = _problem(space, maps_n, config, True)
    x = space.encode()[None, :]
    arr = prob.episodes(x)
    return {"cost": float(np.mean(arr["cost"])), "metrics": _metrics(arr, names)}


def check_checkpoint_path(path: str | os.PathLike) -> None:
    """Refuse a checkpoint path that cannot be written (a folder, a folder that is a file, a
    read-only folder) with a ValueError naming it, before the tuning runs: the first save comes
    only after the first iterations' episodes."""
    import tempfile

    p = Path(path)
    if p.is_dir():
        raise ValueError(f"checkpoint {path}: is a folder; give a file name")
    anc = p.parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise ValueError(f"checkpoint {path}: {anc} is a file, not a folder")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)  # as the save would
        with tempfile.TemporaryFile(dir=p.parent):
            pass
        if p.exists() and not os.access(p, os.W_OK):
            raise PermissionError(f"{p} is read-only")
    except OSError as exc:
        raise ValueError(f"checkpoint {path}: cannot be written ({exc.strerror or exc})") from None


def _tune_once(controller: Any, maps: Any, config: TuneConfig, *, run_key: int, progress: bool,
               checkpoint: str | os.PathLike | None,
               callback: Callable[[dict[str, Any]], Any] | None, desc: str | None = None) -> TuneResult:
    from .._core import tuning as _ct
    from .._optional import progress_bar

    t0 = time.perf_counter()
    c = config
    if checkpoint is not None:  # before any episode: a checkpoint that cannot be written
        check_checkpoint_path(checkpoint)
    space = ParameterSpace(controller, tune=c.params, freeze=c.freeze, split_lag=c.split_lag,
                           radius=c.search_radius)
    maps_n, names = _inputs.resolve_maps(maps)
    prob = _problem(space, maps_n, c, False)
    # The start controller is individual 0 of the initial population, so the result can
    # never be worse than it on these episodes.
    x0 = np.ascontiguousarray(space.encode()[None, :], dtype=float) if c.seed_start else None
    run = _ct.TuningRun(prob, c.method, c.pop_size, c.max_iter, c.seed, int(run_key),
                        -1 if c.max_evals is None else int(c.max_evals), c.options, x0)
    run.log_hashes = checkpoint is not None  # only a checkpoint reads them
    cfg = c.checkpoint_config(run_key=run_key, names=space.names, bounds=space.bounds,
                              controller_fis=_inputs.fis_text(controller),
                              map_fingerprints=[_inputs.map_fingerprint(m) for m in maps_n])
    ck_path = Path(checkpoint) if checkpoint is not None else None
    if ck_path is not None and ck_path.exists():
        ck = load_checkpoint(ck_path)
        _check_resume(ck_path, ck, cfg)
        run.set_replay(ck["sizes"].tolist(), ck["hashes"].tolist(), ck["values"].tolist())

    interrupted = False
    bar = progress_bar(total=c.max_iter, disable=not progress, desc=desc or f"tune {c.method}",
                       unit="it", leave=False)
    last_ck = 0
    try:
        while not run.done:
            before = run.iterations
            run.step(1)
            if run.iterations > before:
                bar.update(run.iterations - before)
                if math.isfinite(run.best_f):
                    bar.set_postfix(cost=f"{run.best_f:.4g}", refresh=False)
            if callback is not None:
                callback({"iteration": run.iterations, "nfev": run.nfev, "cost": run.best_f,
                          "x": np.asarray(run.best_x), "replaying": run.replaying})
            if (ck_path is not None and not run.replaying
                    and run.iterations - last_ck >= c.checkpoint_every):
                save_checkpoint(ck_path, cfg, run)
                last_ck = run.iterations
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
    if ck_path is not None and run.nfev > 0 and not run.replaying:
        save_checkpoint(ck_path, cfg, run)  # (mid-replay, the old file holds more)
    if run.nfev == 0:
        raise KeyboardInterrupt("interrupted before the first evaluation")

    use = prob.lane_use()
    lanes = {"threads": len(use.lane_seconds), "batches": int(use.batches),
             "batch_seconds": float(use.batch_seconds), "lane_seconds": [float(v) for v in use.lane_seconds],
             "busy_fraction": float(use.busy_fraction)}
    x = np.asarray(run.best_x, dtype=float)
    tuned = space.decode(x)
    # Metrics of the tuned and of the start controller on the tuning episodes (clearance on).
    mprob = _problem(space, maps_n, c, True)
    arr = mprob.episodes(np.vstack([x, space.encode()]))
    first = {k: v[:1] for k, v in arr.items()}
    initial_cost = float(np.mean(arr["cost"][1]))
    history = np.asarray(run.history, dtype=float)
    return TuneResult(
        x=x, names=space.names, fun=float(run.best_f), cost=float(run.best_f), controller=tuned,
        metrics=_metrics(first, names), history=history, nit=int(run.iterations),
        nfev=int(run.nfev), evaluated=int(run.evaluated), method=c.method, seed=c.seed,
        run=int(run_key), pop_size=c.pop_size, max_iter=c.max_iter, maps=list(names),
        episode_seeds=list(c.episode_seeds), initial_cost=initial_cost,
        wall_time=time.perf_counter() - t0, lanes=lanes, interrupted=interrupted,
        success=not interrupted, status=1 if interrupted else 0,
        message="interrupted: best result so far" if interrupted else
        f"finished {run.iterations} iterations")


def _task(controller_fis: str, maps: Any, config: TuneConfig, run_key: int,
          checkpoint: str | None) -> dict[str, Any]:
    return dict(controller_fis=controller_fis, maps=maps, config=config, run_key=int(run_key),
                checkpoint=checkpoint)


def make_task(controller: Any, maps: Any, *, run_key: int = 0, checkpoint: str | None = None,
              **options: Any) -> dict[str, Any]:
    """One tuning run as a picklable task for :func:`run_task` (executors, Dask).

    ``controller``: ``.fis`` text, or anything ``tune`` takes (a FuzzySystem, a preset name, a
    ``.fis`` path); ``maps``: anything ``tune`` takes (sent as built-in names or JSON dicts);
    ``options``: ``tune``'s keywords (:class:`TuneConfig`). The run is run ``run_key`` of the seed."""
    fis = controller if isinstance(controller, str) and "[System]" in controller else _inputs.fis_text(controller)
    return _task(fis, _inputs.portable_maps(maps), TuneConfig.from_keywords(**options), run_key, checkpoint)


def run_task(task: dict[str, Any]) -> TuneResult:
    """Run a task made by :func:`make_task` (what executor workers call; module-level, so spawned
    workers can unpickle it)."""
    controller = _inputs.parse_fis_text(task["controller_fis"])
    return _tune_once(controller, task["maps"], task["config"], run_key=task["run_key"], progress=False,
                      checkpoint=task["checkpoint"], callback=None)


def tune(controller: Any, maps: Any, method: str = "IAO", pop_size: int = 50,
         max_iter: int = 100, seed: int = 0, progress: bool = True,
         checkpoint: str | os.PathLike | None = None, executor: Any = None, *,
         repeats: int = 1, callback: Callable[[dict[str, Any]], Any] | None = None,
         **options: Any) -> TuneResult:
    """Tune ``controller``'s membership functions so it drives well on ``maps``.

    controller   a FuzzySystem (e.g. ``iaofc.fuzzy.paper_controller(1)``), a ``.fis`` path or a
                 preset name (``table1``, ``table7``)
    maps         a map, a built-in map name (``"static-complex"``), a JSON path, or a list of them
    method       optimizer name (IAO, AO, PSOGWO, LSSA, FASSA, EOSMICOA, ...); ``**options`` are
                 that optimizer's options
    checkpoint   a file written every ``checkpoint_every`` iterations and at the end; if it exists,
                 the run resumes from it (bit-identical to an uninterrupted run)
    repeats      independent runs (run keys 0..repeats-1 of ``seed``); the best is returned and all
                 are summarised in ``result.runs``. With ``executor`` (any concurrent.futures
                 executor, e.g. :func:`process_pool`, or a dask ``distributed.Client``) they run there.
    callback     called after every iteration with a dict (iteration, nfev, cost, x); raising
                 KeyboardInterrupt (or Ctrl-C) stops the run and returns the best so far

    The other keywords are the settings of :class:`TuneConfig` (defaults there):

    params, freeze, split_lag   which parameters are tuned (see :class:`ParameterSpace`)
    search_radius the search box: the start controller's values +/- search_radius x each parameter's full
                 range (default 0.1: tuning refines the designed controller, as the paper does;
                 random controllers from the full box rarely reach the goal); 0 = the full box
    seed_start   put the start controller into the initial population (default True): the
                 result's cost is then never above ``initial_cost`` (same episodes); False =
                 a purely random initial population
    episode_seeds an int n (seeds 0..n-1) or a list of sensor-noise seeds run on every map;
                 the cost is the mean over maps x seeds of the paper's episode cost
    dropout, max_steps, type1   sensor dropout, the episode timeout, drive type-1
    threads      OpenMP threads for the episodes (default: all; results do not depend on it)
    max_evals, checkpoint_every the evaluation budget, iterations between checkpoint writes
    **options    the simulator's episode keywords (the names of ``iaofc.sim.episode.OPTION_NAMES``:
                 noise_sigma, robot, sensor, guidance, cost, laser, guidance and robot options, ...),
                 which make the tuning episodes exactly those of ``run_episode(**keywords)``; e.g.
                 BARN: ``iaofc.tune(c, barn.worlds("train")[:10], cost="barn",
                 **barn.protocol_options())``; without them: the paper's robot. Every other
                 keyword is the optimizer's option.

    ``n_threads`` and ``noise`` are the deprecated spellings of ``threads`` and ``noise_sigma``
    (DeprecationWarning; ``noise`` keeps its old checkpoint configuration).
    """
    config = TuneConfig.from_keywords(method=method, pop_size=pop_size, max_iter=max_iter, seed=seed,
                                      **options).validate()
    if int(repeats) < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    controller = _inputs.as_system(controller)
    if checkpoint is not None:
        checkpoint = path_text(checkpoint, "checkpoint")

    def ck(r: int) -> str | None:
        if checkpoint is None:
            return None
        if repeats == 1:
            return str(checkpoint)
        p = Path(checkpoint)
        return str(p.with_name(f"{p.stem}.run{r}{p.suffix}"))

    if checkpoint is not None:  # here too, before any run is sent to an executor
        for r in range(int(repeats)):
            check_checkpoint_path(ck(r))  # type: ignore[arg-type]

    if repeats == 1 and executor is None:
        return _tune_once(controller, maps, config, run_key=0, progress=progress, checkpoint=ck(0),
                          callback=callback)

    if executor is None:
        results = []
        for r in range(repeats):
            results.append(_tune_once(controller, maps, config, run_key=r, progress=progress,
                                      checkpoint=ck(r), callback=callback,
                                      desc=f"{config.method} run {r + 1}/{repeats}"))
            if results[-1].interrupted:
                break
    else:
        if callback is not None:
            raise ValueError("callback cannot be used with an executor (it would run in the workers)")
        maps_portable = _inputs.portable_maps(maps)
        fis = _inputs.fis_text(controller)
        tasks = [_task(fis, maps_portable, config, r, ck(r)) for r in range(repeats)]
        from .._optional import progress_bar

        with progress_bar(total=repeats, disable=not progress, desc=f"tune {config.method} x{repeats}",
                          unit="run") as bar:
            results = map_tasks(run_task, tasks, executor, progress=lambda i: bar.update(1))
    return combine_repeats(results)


def combine_repeats(results: Sequence[TuneResult]) -> TuneResult:
    """The best of several repeats, with every repeat summarised in ``runs``."""
    if len(results) == 1 and "runs" in results[0]:
        return results[0]
    best = min(results, key=lambda r: (r.cost, r.run))
    out = TuneResult(dict(best))
    out["runs"] = [{"run": r.run, "seed": r.seed, "cost": r.cost, "nit": r.nit, "nfev": r.nfev,
                    "wall_time": r.wall_time, "history": np.asarray(r.history).tolist(),
                    "metrics": r.metrics, "x": np.asarray(r.x).tolist()} for r in results]
    out["cost_mean"] = float(np.mean([r.cost for r in results]))
    out["cost_std"] = float(np.std([r.cost for r in results], ddof=1)) if len(results) > 1 else 0.0
    out["interrupted"] = any(r.interrupted for r in results)
    return out
