"""Ctrl-C latency of long native calls: the time from SIGINT to the call giving up.

Each case runs in its own process: the call starts, a timer thread sends SIGINT after
``--delay`` seconds (the call is then deep in its native work), and the process prints how long
the call took to raise KeyboardInterrupt (for ``tune``: to return its interrupted result, which
includes the metrics of the best and the start controller, evaluated after the stop).

    python benchmarks/bench_interrupt.py [--delay 3] [--case evaluate_dt|evaluate_beams|tune]
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import threading
import time

CASES = {
    # One BARN world, one run, dt = 1e-5 s: a 100 s limit is ten million steps in one episode.
    "evaluate_dt": "from iaofc.sim import barn\nbarn.world(0)\n"
                   "call = lambda: barn.evaluate('table1', worlds=[0], runs=1, dt=1e-5, progress=False)\n",
    # A laser of 100000 beams: every step scans them all.
    "evaluate_beams": "from iaofc.sim import barn\nws = barn.worlds('train').indices[:8]\n"
                      "[barn.world(i) for i in ws]\n"
                      "call = lambda: barn.evaluate('table1', worlds=ws, runs=2, beams=100000, "
                      "progress=False)\n",
    # pop 30 on 16 train worlds: one iteration is 480 BARN episodes.
    "tune": "import iaofc\nfrom iaofc.fuzzy import paper_controller\nfrom iaofc.sim import barn\n"
            "maps = barn.worlds('train')[:16]\n[barn.world(i) for i in maps.indices]\n"
            "call = lambda: iaofc.tune(paper_controller(1), maps, cost='barn', pop_size=30, max_iter=50, "
            "progress=False, **barn.protocol_options())\n",
}


def child(case: str, delay: float) -> None:
    ns: dict = {}
    exec(CASES[case], ns)  # imports and world files read before the clock starts (docs/threads.md, "Interrupting")
    sent: list[float] = []
    stopped: list[float] = []
    if case == "tune":  # also time the native step's KeyboardInterrupt, before the metrics run
        from iaofc._core import tuning as ct

        native_run = ct.TuningRun

        class TimedRun:
            def __init__(self, *args):
                self._run = native_run(*args)

            def step(self, n):
                try:
                    return self._run.step(n)
                except KeyboardInterrupt:
                    stopped.append(time.perf_counter())
                    raise

            def __getattr__(self, name):
                return getattr(self._run, name)

        ct.TuningRun = TimedRun

    def fire() -> None:
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, fire)
    timer.start()
    t0 = time.perf_counter()
    try:
        r = ns["call"]()
        outcome = f"returned (interrupted={getattr(r, 'interrupted', None)})"
    except KeyboardInterrupt:
        outcome = "KeyboardInterrupt"
    t1 = time.perf_counter()
    timer.cancel()
    if not sent:
        print(f"{case}: finished in {t1 - t0:.2f} s before the signal; raise --delay")
    else:
        native = f"; the native step stopped {stopped[0] - sent[0]:.2f} s after it" if stopped else ""
        print(f"{case}: {outcome} {t1 - sent[0]:.2f} s after SIGINT (sent at {sent[0] - t0:.2f} s){native}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--delay", type=float, default=3.0)
    ap.add_argument("--case", choices=sorted(CASES), action="append")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        child(a.child, a.delay)
        return
    print(f"load average: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    for case in a.case or sorted(CASES):
        subprocess.run([sys.executable, __file__, "--child", case, "--delay", str(a.delay)], check=False)


if __name__ == "__main__":
    main()
