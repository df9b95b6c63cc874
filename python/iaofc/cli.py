"""The ``iaofc`` command: reproduce the paper, tune a controller, run an episode, run the benchmarks.

User errors (a missing file, an unknown map, a bad option) print one line ``iaofc: error: ...`` and
exit with status 2; Ctrl-C exits with 130 after the command has saved what it had.
"""
from __future__ import annotations

import argparse
import difflib
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Sequence

from . import __version__
from ._optional import MissingExtra

PARTS = ("benchmarks", "static", "dynamic", "barn", "dynabarn", "all")
def _max_threads() -> int:
    """The native thread-count bound (core::kMaxThreads), read when a command needs it."""
    from ._core.fuzzy import MAX_BATCH_THREADS

    return int(MAX_BATCH_THREADS)
DASK_TIMEOUT = 30.0  # seconds to reach a Dask scheduler (Dask's own default)


def _builtin_map_names() -> list[str]:
    # From the package data, without loading the native module (keeps --help fast).
    from importlib import resources

    return sorted(f.name[:-5] for f in resources.files("iaofc").joinpath("data/maps").iterdir()
                  if f.name.endswith(".json"))


class UserError(Exception):
    """An error in what the user asked for; printed without a traceback."""


def controller_names(command: str) -> tuple[str, ...]:
    """The names ``iaofc COMMAND --controller`` accepts besides a ``.fis`` file: the one list
    its messages and checks use (barn: :data:`iaofc.sim.barn.CONTROLLERS`; run and tune: the
    fuzzy presets of :data:`iaofc._controllers.PRESETS`)."""
    if command in ("barn", "dynabarn"):
        from .sim.barn import CONTROLLERS

        return tuple(CONTROLLERS)
    from ._controllers import PRESETS

    return tuple(PRESETS)


def _check_controller(spec: str, command: str) -> None:
    """Refuse a --controller that is neither one of ``command``'s names nor an existing file,
    with the names it accepts (before any work)."""
    names = controller_names(command)
    # run and tune read presets in any case (iaofc._controllers); barn's names are exact.
    if (spec if command in ("barn", "dynabarn") else spec.lower()) in names or Path(spec).exists():
        return
    msg = (f"--controller {spec!r}: no such file; `iaofc {command}` accepts "
           f"{', '.join(names)} or a .fis file")
    others = [c for c in ("barn", "run") if c != command and spec.lower() in controller_names(c)]
    if others:
        msg += f" ({spec!r} is a controller of `iaofc {others[0]}`)"
    raise UserError(msg)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose unknown options are reported by the subcommand they were given
    to (its usage, and the closest option it has)."""

    subcommands: dict[str, argparse.ArgumentParser]

    def parse_args(self, args=None, namespace=None):  # type: ignore[override]
        ns, extras = self.parse_known_args(args, namespace)
        if extras:
            sub = getattr(self, "subcommands", {}).get(getattr(ns, "command", None) or "")
            owner = sub if sub is not None else self
            owner.error(_unrecognized(extras, owner))
        return ns


def _unrecognized(extras: list[str], parser: argparse.ArgumentParser) -> str:
    msg = f"unrecognized arguments: {' '.join(extras)}"
    known = [o for a in parser._actions for o in a.option_strings]
    for e in extras:
        if e.startswith("-"):
            close = difflib.get_close_matches(e.split("=")[0], known, n=1, cutoff=0.6)
            if close:
                return f"{msg} (did you mean {close[0]}?)"
    return msg


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="iaofc", description=(
        "Interval type-2 fuzzy controllers for robot path planning, tuned by metaheuristics."))
    p.add_argument("--version", action="version", version=f"iaofc {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    map_names = ", ".join(_builtin_map_names())

    r = sub.add_parser("reproduce", help="reproduce the paper's experiments into a folder")
    r.add_argument("part", choices=PARTS, help="benchmarks (Sec. V.A), static / dynamic (Sec. V.B), barn (BARN), "
                                               "dynabarn (DynaBARN, the dynamic comparison), or all")
    r.add_argument("--profile", choices=("quick", "paper"), default="quick",
                   help="quick (default): about two minutes on 2 cores, a smoke test whose tiny "
                        "tuning budget cannot rank the algorithms; paper: the paper's budgets, "
                        "about 12 minutes for 'all' on 2 cores (688 s measured before the dynabarn part "
                        "and the BARN table joined it; those parts add much more, docs/cli.md)")
    r.add_argument("--out", default="iaofc-report", help="output folder (default: iaofc-report)")
    r.add_argument("--workers", type=int, default=None, metavar="N",
                   help="run independent tuning runs in N spawned processes (default: in this "
                        "process, each run on all cores)")
    r.add_argument("--dask", metavar="ADDRESS", default=None,
                   help="send tuning runs to a Dask scheduler at ADDRESS (needs iaofc[dask])")
    r.add_argument("--dask-timeout", type=float, default=DASK_TIMEOUT, metavar="SECONDS",
                   help="give up reaching the Dask scheduler after SECONDS (default: %(default)g)")
    r.add_argument("--no-progress", action="store_true", help="no progress bars")

    t = sub.add_parser("tune", help="tune a controller's membership functions on maps")
    t.add_argument("--map", action="append", required=True, metavar="NAME|FILE",
                   help=f"built-in map ({map_names}) or map JSON file; repeat for several maps")
    t.add_argument("--controller", default="table1", metavar="FILE.fis|table1|table7",
                   help="the controller to start from (default: table1, the paper's Table 1)")
    t.add_argument("--method", default="IAO",
                   help="optimizer (IAO, AO, PSOGWO, LSSA, FASSA, EOSMICOA, ...; default: %(default)s)")
    t.add_argument("--pop-size", type=int, default=50, metavar="N",
                   help="population size, >= 2 (default: %(default)s)")
    t.add_argument("--max-iter", type=int, default=100, metavar="N",
                   help="iterations, >= 1 (default: %(default)s)")
    t.add_argument("--seed", type=int, default=0,
                   help="random seed; the same seed gives the same result for any thread count "
                        "(default: %(default)s)")
    t.add_argument("--tune", default="all",
                   help="which parameters: all, upper, lower, inputs, outputs, or name patterns "
                        "(default: %(default)s)")
    t.add_argument("--freeze", action="append", default=[], metavar="PATTERN",
                   help="parameter-name pattern to keep fixed (e.g. 'Steer.*'); repeatable")
    t.add_argument("--radius", type=float, default=0.1,
                   help="search box: start value +/- RADIUS x full range (0 = full bounds; default 0.1)")
    t.add_argument("--episode-seeds", type=int, default=1, metavar="N",
                   help="noise seeds per map (default: %(default)s)")
    t.add_argument("--noise-sigma", "--noise", dest="noise", type=float, default=0.0, metavar="SIGMA",
                   help="sensor noise sigma during tuning (default: %(default)g)")
    t.add_argument("--checkpoint", default=None, metavar="FILE",
                   help="checkpoint file: written every few iterations, resumed from if it exists")
    t.add_argument("--out", default="tuned.fis", metavar="FILE.fis",
                   help="where to write the tuned controller (default: %(default)s); checked "
                        "before tuning starts")
    t.add_argument("--result", default=None, metavar="FILE.json",
                   help="also write the full result as JSON")
    t.add_argument("--threads", type=int, default=None, metavar="N",
                   help="OpenMP threads (default: all cores)")
    t.add_argument("--no-progress", action="store_true", help="no progress bar")

    u = sub.add_parser("run", help="run one episode and report its metrics")
    u.add_argument("--map", action="append", required=True, metavar="NAME|FILE",
                   help=f"built-in map ({map_names}) or map JSON file; repeat for several maps")
    u.add_argument("--controller", default="table1", metavar="FILE.fis|table1|table7",
                   help="the controller to drive with (default: table1, the paper's Table 1)")
    u.add_argument("--seed", type=int, default=0,
                   help="seed of the sensor noise (default: %(default)s)")
    u.add_argument("--noise-sigma", "--noise", dest="noise", type=float, default=0.0, metavar="SIGMA",
                   help="sensor noise sigma (default: %(default)g)")
    u.add_argument("--gif", default=None, metavar="FILE.gif", help="write an animation of the episode")
    u.add_argument("--plot", default=None, metavar="FILE.png", help="write the map with the path")
    u.add_argument("--json", default=None, metavar="FILE.json", help="write the metrics as JSON")

    n = sub.add_parser("barn", help="run the BARN challenge's test protocol and write a report")
    n.add_argument("--controller", default="table1", metavar="{table1,type1,dwa,apf,tuned,PATH.fis}",
                   help="the controller (default: the paper's Table 1; tuned: the shipped IAO-tuned one, "
                        "run with the options it was reported with)")
    n.add_argument("--worlds", default="test", metavar="test|train|all|I,J,...",
                   help="which worlds (default: the 50 test worlds)")
    n.add_argument("--runs", type=int, default=10, help="runs per world (default: 10)")
    n.add_argument("--seed", type=int, default=0, help="protocol seed (sensor noise of the runs)")
    n.add_argument("--robot", default=None,
                   help="robot preset (default: jackal_challenge_skid, the Jackal as the challenge runs it)")
    n.add_argument("--guidance", default=None, choices=("costmap", "path", "goal"),
                   help="global guidance (default: costmap, sensed from the laser; path: the true map's "
                        "path, a known-map result)")
    n.add_argument("--set", action="append", default=[], metavar="OPTION=VALUE", dest="set_options",
                   help="an episode option on top of the preset (repeatable), e.g. --set v_max=1.5 "
                        "--set path_inflation=0.8; `iaofc reproduce barn` writes the ones it used")
    n.add_argument("--root", default=None, metavar="DIR", help="read a BARN checkout instead of the shipped worlds")
    n.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: all cores)")
    n.add_argument("--out", default="iaofc-barn", metavar="DIR", help="output folder (default: iaofc-barn)")
    n.add_argument("--no-progress", action="store_true", help="no progress bar")

    d = sub.add_parser("dynabarn", help="run the DynaBARN protocol (60 dynamic worlds) and write a report")
    d.add_argument("--controller", default="table1", metavar="{table1,type1,dwa,apf,tuned,PATH.fis}",
                   help="the controller (default: the paper's Table 1; tuned: the shipped controller tuned on "
                        "BARN's static train worlds, run with the options it was reported with)")
    d.add_argument("--worlds", default="all", metavar="all|easy|medium|hard|I,J,...",
                   help="which worlds (default: all 60; easy 0-19, medium 20-39, hard 40-59)")
    d.add_argument("--runs", type=int, default=10, help="runs per world (default: 10)")
    d.add_argument("--seed", type=int, default=0,
                   help="protocol seed (the runs' sensor noise and obstacle phase)")
    d.add_argument("--robot", default=None, help="robot preset (default: dynabarn.evaluate's, jackal_challenge_skid)")
    d.add_argument("--guidance", default=None, choices=("costmap", "path", "goal"),
                   help="global guidance (default: the BARN protocol's, costmap; path: the true map's "
                        "path, a known-map result)")
    d.add_argument("--set", action="append", default=[], metavar="OPTION=VALUE", dest="set_options",
                   help="an episode option on top of the preset (repeatable), e.g. --set v_max=1.5 "
                        "--set phase=0 (one fixed obstacle phase for every run)")
    d.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: all cores)")
    d.add_argument("--out", default="iaofc-dynabarn", metavar="DIR", help="output folder (default: iaofc-dynabarn)")
    d.add_argument("--no-progress", action="store_true", help="no progress bar")

    e = sub.add_parser("export-c", help="write a .fis controller as dependency-free C99 (<name>.h, <name>.c)")
    e.add_argument("fis", metavar="FILE.fis", help="the controller")
    e.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    e.add_argument("--real", choices=("double", "float"), default="double",
                   help="floating-point type of the generated code (default: %(default)s; float for FPUs without double)")
    e.add_argument("--prefix", default=None,
                   help="C identifier starting every public name (default: the file's name)")

    b = sub.add_parser("bench", help="run the benchmark scripts in benchmarks/")
    b.add_argument("names", nargs="*", help="benchmark names (e.g. tuning); default: all that exist")
    b.add_argument("--dir", default=None,
                   help="benchmarks folder (default: benchmarks/ of the iaofc source checkout "
                        "containing the current directory)")
    p.subcommands = {"reproduce": r, "tune": t, "run": u, "barn": n, "dynabarn": d, "bench": b}
    return p


# ------------------------------------------------------------------ commands

def _cmd_reproduce(a: argparse.Namespace) -> int:
    from .reproduce import runner

    out = Path(a.out)
    runner.check_out(a.part, out)  # before the work: a bad --out must not cost the run
    executor, closer = _make_executor(a.workers, a.dask, a.dask_timeout)
    try:
        path = runner.reproduce(a.part, out, profile=a.profile, executor=executor,
                                progress=not a.no_progress)
    except KeyboardInterrupt:
        print(f"iaofc: interrupted; the finished parts are indexed in {out / 'report.md'}",
              file=sys.stderr)
        return 130
    except runner.PartUnavailable as exc:
        print(f"iaofc: some parts were not produced: {exc}", file=sys.stderr)
        return 1
    finally:
        if closer is not None:
            closer()
    print(f"wrote {path}")
    return 0


def _make_executor(workers: int | None, dask_address: str | None,
                   dask_timeout: float = DASK_TIMEOUT):
    if workers is not None and dask_address is not None:
        raise UserError("give --workers or --dask, not both")
    if dask_address is not None:
        if not dask_timeout > 0:
            raise UserError(f"--dask-timeout must be > 0 seconds, got {dask_timeout:g}")
        try:
            from distributed import Client
        except ImportError:
            raise UserError("--dask needs the optional dependency: pip install 'iaofc[dask]'") from None
        try:
            client = Client(dask_address, timeout=dask_timeout)
        except (OSError, ValueError, TypeError) as exc:
            # Dask raises OSError after the timeout, ValueError/TypeError for a malformed address.
            raise UserError(f"cannot reach the Dask scheduler at {dask_address} within "
                            f"{dask_timeout:g} s ({exc})") from None
        return client, client.close
    if workers is not None:
        if workers < 1:
            raise UserError(f"--workers must be >= 1, got {workers}")
        from .tuning import process_pool

        pool = process_pool(workers)
        return pool, pool.shutdown
    return None, None


def _cmd_tune(a: argparse.Namespace) -> int:
    from . import tuning
    from .tuning import inputs as _inputs

    _check_controller(a.controller, "tune")
    controller = _inputs.load_controller(a.controller)
    maps = [_inputs.load_map(m) for m in a.map]
    if a.pop_size < 2:
        raise UserError(f"--pop-size must be >= 2, got {a.pop_size}")
    if a.max_iter < 1:
        raise UserError(f"--max-iter must be >= 1, got {a.max_iter}")
    if a.threads is not None and not 1 <= a.threads <= _max_threads():
        raise UserError(f"--threads must be between 1 and {_max_threads()}, got {a.threads}")
    # The destinations are checked before the work, so a typo does not cost a tuning run.
    _check_writable(a.out, "--out")
    if a.result:
        _check_writable(a.result, "--result")
    if a.checkpoint:
        _check_writable(a.checkpoint, "--checkpoint")
    # --noise is the paper robot's sensor noise; passed as noise_sigma only when set, so a run
    # without it keeps the checkpoint configuration it always had.
    noise = {"noise_sigma": a.noise} if a.noise else {}
    res = tuning.tune(controller, maps, method=a.method, pop_size=a.pop_size, max_iter=a.max_iter,
                      seed=a.seed, progress=not a.no_progress, checkpoint=a.checkpoint,
                      params=a.tune, freeze=a.freeze, search_radius=a.radius, episode_seeds=a.episode_seeds,
                      threads=a.threads, **noise)
    print(res.summary())
    written = [_save_or_keep(res.save_controller, a.out, "--out")]
    if a.result:
        written.append(_save_or_keep(res.save, a.result, "--result"))
    print("wrote " + " and ".join(written))
    return 130 if res.interrupted else 0


def _check_writable(path: str, option: str) -> None:
    """Refuse ``path`` now if a file cannot be written there (a folder, a missing or read-only
    folder, ...): creates the folder as the write would, and a file in it, then removes that."""
    p = Path(path)
    if p.is_dir():
        raise UserError(f"{option} {path} is a folder; give a file name")
    anc = p.parent
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if not anc.is_dir():
        raise UserError(f"cannot write {option} {path}: {anc} is a file, not a folder")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=p.parent):
            pass
        if p.exists() and not os.access(p, os.W_OK):
            raise PermissionError(f"{p} is read-only")
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise UserError(f"cannot write {option} {path}: {reason}") from None


def _save_or_keep(save, path: str, option: str) -> str:
    """``save(path)``; if that fails after the work, save into the temporary folder instead and
    say where, so a finished run is never lost."""
    try:
        save(path)
        return str(path)
    except OSError as exc:
        fd, keep = tempfile.mkstemp(prefix="iaofc-", suffix=Path(path).suffix or ".out")
        os.close(fd)
        save(keep)
        print(f"iaofc: could not write {option} {path} ({exc.strerror or exc}); "
              f"kept the result in {keep}", file=sys.stderr)
        return keep


def _cmd_run(a: argparse.Namespace) -> int:
    from . import sim
    from .tuning import inputs as _inputs

    _check_controller(a.controller, "run")
    controller = _inputs.load_controller(a.controller)
    if a.gif and len(a.map) > 1:
        raise UserError("--gif animates one map; give a single --map")
    for option, path in (("--plot", a.plot), ("--gif", a.gif), ("--json", a.json)):
        if path:
            _check_writable(path, option)
    results = []
    for m in a.map:
        world_map = _inputs.load_map(m)
        ep = sim.run_episode(world_map, controller, seed=a.seed, noise_sigma=float(a.noise),
                             trace=bool(a.gif or a.plot))
        metrics = ep.metrics()
        results.append(metrics)
        print(_inputs.format_metrics(m, metrics))
        if a.plot:
            plot = a.plot if len(a.map) == 1 else _suffixed(a.plot, Path(m).stem)
            _inputs.save_path_plot(world_map, ep, plot)
            print(f"wrote {plot}")
        if a.gif:
            _inputs.save_gif(world_map, ep, a.gif)
            print(f"wrote {a.gif}")
    if a.json:
        from ._io import atomic_write_json

        atomic_write_json(a.json, results if len(results) > 1 else results[0])
        print(f"wrote {a.json}")
    return 0


def _parse_set_options(items: list[str]) -> dict:
    """--set OPTION=VALUE pairs: VALUE as an int, a float, true/false, or else a string."""
    out: dict = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise UserError(f"--set: expected OPTION=VALUE, got {item!r}")
        value: object
        low = text.strip().lower()
        if low in ("true", "false"):
            value = low == "true"
        else:
            try:
                value = int(text)
            except ValueError:
                try:
                    value = float(text)
                except ValueError:
                    value = text.strip()
        out[key.strip()] = value
    return out


def _cmd_barn(a: argparse.Namespace) -> int:
    from .sim import barn, barn_report

    if a.worlds in ("test", "train", "all"):
        worlds: object = a.worlds
    else:
        try:
            worlds = [int(w) for w in a.worlds.split(",") if w.strip()]
        except ValueError:
            raise UserError(f"--worlds: expected test, train, all or indices like 0,6,12, got {a.worlds!r}") from None
    if a.runs < 1:
        raise UserError(f"--runs must be >= 1, got {a.runs}")
    _check_controller(a.controller, "barn")
    controller = barn.controller(a.controller)
    extra = _parse_set_options(a.set_options)
    if a.controller in barn.TUNED_CONTROLLERS:  # the options it is reported with, under any --set
        extra = {**barn.tuned_options(a.controller), **extra}
    robot, guidance = _conditions(a, extra)
    barn_report.check_out(a.out)  # before the protocol: a bad --out must not cost the run
    try:
        res = barn.evaluate(controller, worlds=worlds, runs=a.runs, seed=a.seed, robot=robot,
                            guidance=guidance, threads=a.threads, progress=not a.no_progress,
                            root=a.root, **extra)
    except (TypeError, ValueError) as e:
        raise _protocol_error(e, extra, barn.TIME_LIMIT) from None
    figures = barn_report.can_plot()
    path = barn_report.write_report(res, controller, a.out, root=a.root, figures=figures)
    print(res.to_markdown(), end="")
    print(f"wrote {path} ({res['wall_time']:.1f} s running episodes, {res['load_time']:.1f} s reading worlds)")
    if not figures:
        print(f"iaofc: the data files are written; the figures are not: {barn_report.FIGURES_NEED}",
              file=sys.stderr)
    return 0


def _conditions(a: argparse.Namespace, extra: dict) -> tuple[Any, Any]:
    """(robot, guidance) of a protocol command: --robot / --guidance, else a tuned controller's
    (its options, taken out of ``extra``), else the challenge's (barn's defaults); ``--robot
    none`` is no preset."""
    from .sim import barn

    robot = a.robot if a.robot is not None else extra.get("robot", barn.DEFAULT_ROBOT)
    guidance = a.guidance if a.guidance is not None else extra.get("guidance", barn.DEFAULT_GUIDANCE)
    extra.pop("robot", None)
    extra.pop("guidance", None)
    return (None if isinstance(robot, str) and robot.lower() == "none" else robot), guidance


def _protocol_error(e: Exception, extra: dict, time_limit: float) -> Exception:
    """The user's error of a protocol's bad option: an unknown name (TypeError) names it; a dt
    whose time limit needs too many steps names dt, not the max_steps derived from it."""
    if isinstance(e, TypeError):
        return UserError(f"--set: {e}")
    if str(e).startswith("max_steps") and "dt" in extra and "max_steps" not in extra:
        return UserError(f"--set dt={extra['dt']}: the protocol's time limit of {time_limit:g} s "
                         f"would take more steps than the simulator allows ({e}); give a larger dt")
    return e


def _cmd_dynabarn(a: argparse.Namespace) -> int:
    from .sim import barn, dynabarn, dynabarn_report

    if a.worlds in ("all", *dynabarn.DIFFICULTIES):
        worlds: object = a.worlds
    else:
        try:
            worlds = [int(w) for w in a.worlds.split(",") if w.strip()]
        except ValueError:
            raise UserError(f"--worlds: expected all, easy, medium, hard or indices like 0,20,40, "
                            f"got {a.worlds!r}") from None
    if a.runs < 1:
        raise UserError(f"--runs must be >= 1, got {a.runs}")
    if a.threads is not None and not 1 <= a.threads <= _max_threads():
        raise UserError(f"--threads must be between 1 and {_max_threads()}, got {a.threads}")
    _check_controller(a.controller, "dynabarn")  # the same names as `iaofc barn`
    controller = barn.controller(a.controller)
    extra = _parse_set_options(a.set_options)
    note = None
    if a.controller in barn.TUNED_CONTROLLERS:  # the options it is reported with, under any --set
        extra = {**barn.tuned_options(a.controller), **extra}
        note = (f"Controller `{a.controller}`: a shipped controller tuned on BARN's static train worlds "
                "(docs/barn.md), run with the options it was reported with; it was not tuned on DynaBARN "
                "(`iaofc reproduce dynabarn` tunes on generated DynaBARN train worlds).")
    robot, guidance = _conditions(a, extra)  # dynabarn.evaluate takes BARN's conditions
    dynabarn_report.check_out(a.out)  # before the protocol: a bad --out must not cost the run
    try:
        res = dynabarn.evaluate(controller, worlds=worlds, runs=a.runs, seed=a.seed, robot=robot,
                                guidance=guidance, threads=a.threads, progress=not a.no_progress, **extra)
    except (TypeError, ValueError) as e:
        raise _protocol_error(e, extra, dynabarn.TIME_LIMIT) from None
    figures = dynabarn_report.can_plot()
    path = dynabarn_report.write_report(res, controller, a.out, figures=figures, controller_note=note)
    print(res.to_markdown(), end="")
    print(f"wrote {path} ({res['wall_time']:.1f} s running episodes)")
    if not figures:
        print(f"iaofc: the data files are written; the figures are not: {dynabarn_report.FIGURES_NEED}",
              file=sys.stderr)
    return 0


def _suffixed(path: str, tag: str) -> str:
    p = Path(path)
    return str(p.with_name(f"{p.stem}-{tag}{p.suffix}"))


def _is_checkout(d: Path) -> bool:
    return (d / "pyproject.toml").is_file() and any((d / "benchmarks").glob("bench_*.py"))


def _bench_dir(given: str | None, cwd: Path | None = None) -> Path:
    """``--dir``, else ``benchmarks/`` of the iaofc source checkout holding the current directory
    (the installed package lives in a virtual environment, far from the checkout), else that of
    the source tree this module runs from (a development build with PYTHONPATH=python)."""
    if given:
        d = Path(given)
        if not d.is_dir():
            raise UserError(f"no benchmarks folder at {d}")
        return d
    cwd = Path.cwd() if cwd is None else cwd
    for d in (cwd, *cwd.parents, Path(__file__).resolve().parents[2]):
        if _is_checkout(d):
            return d / "benchmarks"
    raise UserError(f"no iaofc source checkout at or above {cwd} (one with benchmarks/bench_*.py); "
                    "run from the checkout or give --dir")


def _cmd_bench(a: argparse.Namespace) -> int:
    d = _bench_dir(a.dir)
    scripts = sorted(d.glob("bench_*.py"))
    if a.names:
        wanted = {n.removeprefix("bench_").removesuffix(".py") for n in a.names}
        have = {s.stem.removeprefix("bench_"): s for s in scripts}
        missing = sorted(wanted - set(have))
        if missing:
            raise UserError(f"unknown benchmark(s) {', '.join(missing)}; available: {', '.join(sorted(have))}")
        scripts = [have[n] for n in sorted(wanted)]
    if not scripts:
        raise UserError(f"no bench_*.py scripts in {d}")
    status = 0
    for s in scripts:
        print(f"== {s.name}", flush=True)
        rc = subprocess.call([sys.executable, str(s)], env=os.environ.copy())
        if rc != 0:
            print(f"iaofc: {s.name} exited with status {rc}", file=sys.stderr)
            status = 1
    return status


def _cmd_export_c(a: argparse.Namespace) -> int:
    from .fuzzy import read_fis

    fis = read_fis(a.fis)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    for path in fis.export_c(out / Path(a.fis).stem, real=a.real, prefix=a.prefix):
        print(path)
    return 0


_COMMANDS = {"reproduce": _cmd_reproduce, "tune": _cmd_tune, "run": _cmd_run, "barn": _cmd_barn,
             "dynabarn": _cmd_dynabarn, "bench": _cmd_bench, "export-c": _cmd_export_c}


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    a = parser.parse_args(argv)
    if a.command is None:
        parser.print_help()
        return 2
    try:
        return _COMMANDS[a.command](a)
    except KeyboardInterrupt:
        print("iaofc: interrupted", file=sys.stderr)
        return 130
    except (UserError, ValueError, KeyError, MissingExtra) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"iaofc: error: {msg}", file=sys.stderr)
        return 2
    except OSError as exc:  # every I/O error names its file
        print(f"iaofc: error: {_os_error_text(exc)}", file=sys.stderr)
        return 2


def _os_error_text(exc: OSError) -> str:
    """``FILE: reason`` for an OSError (its message alone when it carries no file name or
    names it already)."""
    reason = exc.strerror or str(exc)
    if exc.filename is None:
        return str(exc)
    name = os.fsdecode(exc.filename)
    return reason if name in reason else f"{name}: {reason}"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
