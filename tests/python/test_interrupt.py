"""Issue 20.12: Ctrl-C stops every long native call within a bounded amount of work (a few steps
of each running episode), not only between chunks of episodes: one episode of millions of steps,
a laser of 100000 beams, a tuning iteration of long episodes, on one thread or several.

Each case runs in a child process that sends itself SIGINT 0.5 s into the call (after its imports
and inputs are ready, see test_reliability.py). Uninterrupted, every call below runs for minutes;
the bound asserted is loose (5 s) so that a loaded machine does not make it flaky, and
benchmarks/bench_interrupt.py measures the real latency (about 0.1 s)."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

_SIGINT_DURING = """
    import os, signal, threading, time, traceback
    {setup}
    def interrupt():
        time.sleep(0.5)
        os.kill(os.getpid(), signal.SIGINT)
    t0 = time.perf_counter()
    threading.Thread(target=interrupt, daemon=True).start()
    try:
        {call}
        print("finished", time.perf_counter() - t0, "-")
    except KeyboardInterrupt as e:
        # the innermost Python frame is the one that made the native call
        print("interrupted", time.perf_counter() - t0, traceback.extract_tb(e.__traceback__)[-1].name)
"""


def _child(code: str, timeout: float = 120) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, env=env)


_MAP = "import iaofc.sim as s; m = s.load_map('static-simple')"
# A robot too slow to get anywhere: every episode runs its max_steps.
_SLOW = "v_max=1e-3, clearance=False"


@pytest.mark.parametrize("setup, call, caller", [
    # one episode of 10^8 steps (dt = 1e-5 s): a single native job, polled inside the episode
    (_MAP, f"s.run_batch(m, 'table1', [0], dt=1e-5, max_steps=10**8, {_SLOW}, threads=1)", "run_batch"),
    # a 100000-beam laser: a few ms per step
    (_MAP, f"s.run_batch(m, 'table1', [0, 1], sensor='laser', beams=100000, max_steps=10**7, {_SLOW})",
     "run_batch"),
    # two threads, the long episode on either: the calling thread, done with its short one, keeps
    # checking while the other runs
    (_MAP + "; short = s.load_map(dict(name='short', size=[500, 500], start=[100, 100], heading=0, "
     "goal=[110.001, 100], obstacles=[], dynamic=[]))",  # reached in a few steps
     f"s.run_batch([short, m], 'table1', [0], max_steps=10**8, {_SLOW}, threads=2)", "run_batch"),
    # the native tuning problem, straight
    ("import numpy as np, iaofc.sim as s; from iaofc._core import tuning as t; "
     "from iaofc.fuzzy import paper_controller; from iaofc.sim.episode import episode_options; "
     "from iaofc.tuning import ParameterSpace; sp = ParameterSpace(paper_controller(1)); o = t.NavigationOptions(); "
     f"o.episode = episode_options(0, max_steps=10**8, {_SLOW}); o.seeds = [0, 1]; "
     "p = t.NavigationProblem(sp.native, [s.load_map('static-simple').native], o); X = np.tile(sp.encode(), (3, 1))",
     "p.evaluate(X)", "<module>"),
], ids=["long_episode", "many_beams", "two_threads", "navigation_problem"])
def test_long_native_calls_stop_on_ctrl_c(setup, call, caller):
    r = _child(_SIGINT_DURING.format(setup=setup, call=call))
    assert r.returncode == 0, r.stderr
    what, seconds, where = r.stdout.split()
    assert (what, where) == ("interrupted", caller)  # raised by the native call, not elsewhere
    assert float(seconds) < 0.5 + 5.0


@pytest.mark.slow
def test_tune_interrupted_inside_an_iteration_keeps_the_best_so_far(tmp_path):
    # SIGINT 0.2 s into the second iteration, whose episodes run for seconds: the native step stops
    # and tune returns the best of the evaluations told so far: the completed iterations and, when
    # IAO's guessed next main step was evaluated beside the last perturbation (optim/speculation.hpp),
    # that main step of the interrupted iteration too. Its nfev and cost are the checkpoint's log.
    ck = tmp_path / "ck.npz"
    code = f"""
        import os, signal, threading, time
        import iaofc, iaofc.sim as s
        from iaofc.tuning._tune import load_checkpoint
        m = s.load_map('static-simple')
        seen = []
        def callback(info):
            seen.append((info["iteration"], info["nfev"], info["cost"]))
            if len(seen) == 1:
                threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        r = iaofc.tune('table1', m, pop_size=2, max_iter=50, progress=False, callback=callback,
                       max_steps=400000, {_SLOW}, threads=2, checkpoint={str(ck)!r})
        log = load_checkpoint({str(ck)!r})
        print(r.interrupted, r.nit, r.nfev, repr(r.fun), seen[-1][0], seen[-1][1], repr(seen[-1][2]),
              len(seen), int(log["sizes"].sum()), repr(float(log["values"].min())))
    """
    r = _child(code)
    assert r.returncode == 0, r.stderr
    interrupted, nit, nfev, fun, it, it_nfev, it_cost, calls, logged, logged_min = r.stdout.split()
    assert interrupted == "True"
    assert calls == "1"  # stopped inside the second iteration
    assert nit == it  # the interrupted iteration does not count
    assert int(nfev) == int(logged) >= int(it_nfev)  # every evaluation told is logged, no other
    assert float(fun) == float(logged_min) <= float(it_cost)  # the best of those told


@pytest.mark.slow
def test_a_tuning_run_continued_after_an_interrupt_is_bit_identical():
    # The interrupted batch is not logged nor told; ask() gives it again, so stepping on after the
    # KeyboardInterrupt ends exactly where an uninterrupted run does.
    code = f"""
        import os, signal, threading
        import numpy as np, iaofc.sim as s
        from iaofc._core import tuning as t
        from iaofc.fuzzy import paper_controller
        from iaofc.sim.episode import episode_options
        from iaofc.tuning import ParameterSpace
        sp = ParameterSpace(paper_controller(1))
        o = t.NavigationOptions()
        o.episode = episode_options(0, max_steps=60000, {_SLOW})
        o.seeds = [0]
        p = t.NavigationProblem(sp.native, [s.load_map('static-simple').native], o)
        def run(interrupt):
            r = t.TuningRun(p, "IAO", 3, 2, 7)
            stops = 0
            if interrupt:
                threading.Timer(0.15, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
            while True:
                try:
                    if r.done:
                        break
                    r.step(1)
                except KeyboardInterrupt:
                    stops += 1
            return r.get_log(), r.best_f, list(r.history), stops
        a, b = run(False), run(True)
        same = all(np.array_equal(x, y) for x, y in zip(a[0][:3], b[0][:3])) and a[1:3] == b[1:3]
        print(same, b[3], a[0][3], b[0][3])
    """
    r = _child(code, timeout=300)
    assert r.returncode == 0, r.stderr
    same, stops, it_a, it_b = r.stdout.split()
    assert stops == "1"  # the interrupt landed in a step
    assert same == "True" and it_a == it_b
