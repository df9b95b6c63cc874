"""The move_base baseline beside the BARN challenge's own Gazebo log of the same planner.

Runs ``barn.controller("move_base")`` under the challenge's conditions (barn.DEFAULT_ROBOT,
"jackal_challenge_skid": the Jackal's body, control.yaml's drive with lag and latency and the skid's
calibrated centre of rotation, the UST-10 at 50 Hz; guidance="costmap";
the clock from 0.1 m) and prints per world its success rate and mean time of successes beside the
log's (benchmarks/data/barn_dwa_out.txt: the challenge repository's res/dwa_out.txt, MIT licence,
benchmarks/data/LICENSE-the-barn-challenge), then both summaries and the wall time.

    python benchmarks/bench_move_base.py                      # the 50 test worlds x 10 runs
    python benchmarks/bench_move_base.py --worlds train --limit 25 --runs 2   # for calibration
    python benchmarks/bench_move_base.py --worlds train --runs 1 --only 4,8,14 --option icr_offset=0.131
    python benchmarks/bench_move_base.py --option robot=jackal_challenge    # exact turns in place

Calibrate on train worlds only: the log covers only the test worlds, so on train worlds only our
figures are printed.
"""
from __future__ import annotations

import argparse
import math
import os
import time
from collections import defaultdict
from pathlib import Path

from iaofc.sim import barn

LOG = Path(__file__).resolve().parent / "data" / "barn_dwa_out.txt"

#: The challenge's conditions (docs/barn.md, "The challenge's conditions").
CONDITIONS = dict(robot=barn.DEFAULT_ROBOT, guidance="costmap", footprint="jackal", sensor="laser",
                  clock_distance=0.1)


def log_per_world(path: Path = LOG) -> dict[int, dict]:
    """Per world of the Gazebo log: runs, success rate, mean time of the successful runs (NaN if none)."""
    rows: dict[int, list] = defaultdict(list)
    for line in path.read_text().splitlines():
        parts = line.split()
        if len(parts) == 6:
            rows[int(parts[0])].append((int(parts[1]), float(parts[4])))
    out = {}
    for w, rs in rows.items():
        times = [t for s, t in rs if s]
        out[w] = {"runs": len(rs), "success": sum(s for s, _ in rs) / len(rs),
                  "time": sum(times) / len(times) if times else math.nan}
    return out


def summary(per: dict[int, dict]) -> tuple[float, float]:
    times = [p["time"] for p in per.values() if not math.isnan(p["time"])]
    return (sum(p["success"] for p in per.values()) / len(per), sum(times) / len(times) if times else math.nan)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", default="test", choices=("test", "train"))
    ap.add_argument("--limit", type=int, default=0, help="the first N worlds only (0: all)")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--threads", type=int, default=0, help="0: OpenMP's default")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="a MoveBase parameter (calibration on train worlds)")
    ap.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                    help="an episode option over the challenge's conditions, e.g. icr_offset=0.131")
    ap.add_argument("--only", default="", help="comma-separated world indices of the split (e.g. a calibration set)")
    a = ap.parse_args(argv)
    ws = barn.worlds(a.worlds)
    if a.only:
        want = {int(x) for x in a.only.split(",")}
        ws = [w for w in ws if w.index in want]
        if len(ws) != len(want):
            raise SystemExit(f"--only: not all of {sorted(want)} are {a.worlds} worlds")
    if a.limit:
        ws = ws[: a.limit]
    options = {}
    for kv in a.option:
        k, v = kv.split("=", 1)
        try:
            options[k] = float(v)
        except ValueError:  # a name (robot=jackal_challenge)
            options[k] = v
    params = {}
    for kv in a.param:
        k, v = kv.split("=", 1)
        if v.lower() in ("true", "false"):
            params[k] = v.lower() == "true"
        else:
            params[k] = int(v) if v.lstrip("-").isdigit() else float(v)
    from iaofc.sim import MoveBase

    ctrl = MoveBase(**params) if params else barn.controller("move_base")
    t0 = time.perf_counter()
    r = barn.evaluate(ctrl, worlds=ws, runs=a.runs, threads=a.threads or None, progress=False,
                      **{**CONDITIONS, **options})
    wall = time.perf_counter() - t0
    ours = {int(p["world"]): {"success": p["success"], "time": p["time"]} for p in r["per_world"]}
    log = log_per_world() if a.worlds == "test" else {}
    print(f"conditions: {CONDITIONS}, options {options or 'none'}, {a.runs} runs per world; "
          f"params {params or 'the challenge s'}")
    print(f"{'world':>5}  {'success':>7} {'time':>6}  {'log succ':>8} {'log time':>8}")
    for w in sorted(ours):
        o = ours[w]
        line = f"{w:>5}  {o['success']:7.2f} {o['time']:6.1f}"
        if w in log:
            line += f"  {log[w]['success']:8.2f} {log[w]['time']:8.1f}"
        print(line)
    s = r["summary"]
    print(f"iaofc move_base: Avg Success {s['Avg Success']:.3f}, Avg Time {s['Avg Time']:.2f} s, "
          f"Avg Collision {s['Avg Collision']:.3f}, Avg Timeout {s['Avg Timeout']:.3f}, "
          f"Avg Metric {s['Avg Metric']:.4f}")
    if log:
        ls, lt = summary({w: log[w] for w in ours if w in log})
        print(f"Gazebo log (res/dwa_out.txt, the same worlds): Avg Success {ls:.3f}, Avg Time {lt:.2f} s")
    print(f"wall {wall:.1f} s on {os.cpu_count()} cpus, load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
