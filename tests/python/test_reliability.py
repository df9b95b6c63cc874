"""Regressions of issue 9 (reliability) and 11.1: Ctrl-C in long native calls, start on the goal,
bounded waypoints, linear building, odd names and map files, type-1 tuning."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import iaofc
from iaofc import sim
from iaofc.fuzzy import FuzzySystem, paper_controller, parse_fis

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _child(code: str, timeout: float = 60) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, env=env)


# The imports and inputs are made before the timer starts, so that the SIGINT lands in the native
# call under test: landing in an import instead (iaofc.optim imports SciPy, slow on a loaded
# machine) tests nothing, and when the KeyboardInterrupt passes through an exec() of a string
# there (SciPy's array-API shim does that) CPython marks it as unhandled and, although the script
# catches it, exits killed by SIGINT at the end.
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


@pytest.mark.parametrize("setup, call, caller", [
    # a robot too slow to get anywhere: a 1e8-step episode (minutes) unless interrupted
    ("import iaofc.sim as s; m = s.load_map('static-simple'); c = s.DWA()",
     "s.run_episode(m, c, v_max=1e-3, max_steps=10**8, clearance=False)", "run_episode"),
    ("import iaofc.optim as o, iaofc.benchmarks as b; f = b.get('F1', dim=30)",
     "o.run_many(f, 'IAO', runs=3, pop_size=30, max_iter=10**7)", "run_many"),
], ids=["run_episode", "run_many"])
def test_long_native_calls_stop_on_ctrl_c(setup, call, caller):
    r = _child(_SIGINT_DURING.format(setup=setup, call=call), timeout=60)
    assert r.returncode == 0, r.stderr
    what, seconds, where = r.stdout.split()
    assert (what, where) == ("interrupted", caller)  # raised by the native call, not elsewhere
    assert float(seconds) < 0.5 + 1.5  # within about a second of SIGINT


def test_start_within_goal_tolerance_is_refused():
    d = sim.load_map("static-simple").to_dict()
    d["start"] = [d["goal"][0] - 3.0, d["goal"][1]]
    m = sim.load_map(d)  # the map itself is fine; the episode options decide
    with pytest.raises(ValueError, match=r"goal_tolerance: the start of map .* within goal_tolerance \(10\)"):
        sim.run_episode(m, paper_controller(1))
    with pytest.raises(ValueError, match="goal_tolerance"):
        sim.run_batch([m], [paper_controller(1)])
    with pytest.raises(ValueError, match="goal_tolerance"):
        iaofc.tune(paper_controller(1), [m], pop_size=4, max_iter=1, progress=False)
    # a smaller tolerance makes the same map drivable
    assert sim.run_episode(m, paper_controller(1), goal_tolerance=1.0, max_steps=50).steps >= 1


def test_waypoints_are_bounded():
    d = sim.load_map("static-simple").to_dict()
    wp = [[100.0 + (k % 100), 100.0 + (k // 100) % 100] for k in range(1001)]
    d["dynamic"] = [{"shape": {"type": "circle", "center": [400, 400], "radius": 5}, "waypoints": wp,
                     "speed": 5.0}]
    with pytest.raises(ValueError, match=r"dynamic\[0\]\.waypoints: at most 1000 points, got 1001"):
        sim.load_map(d)
    d["dynamic"][0]["waypoints"] = wp[:1000]
    t0 = time.perf_counter()
    e = sim.run_episode(sim.load_map(d), paper_controller(1), max_steps=20)
    assert e.steps == 20 and time.perf_counter() - t0 < 2.0


def test_building_and_parsing_are_linear():
    def build(n_rules, n_out_mfs):
        fis = FuzzySystem("big")
        fis.add_input("x", (0, 1))
        for k in range(8):
            fis.add_mf("x", f"m{k}", "gaussmf", [0.1, k / 7])
        fis.add_output("y", (0, 1))
        for k in range(n_out_mfs):
            fis.add_mf("y", f"o{k}", "gaussmf", [0.05, k / max(1, n_out_mfs - 1)])
        text = fis.to_fis().rstrip("\n").replace("NumRules=0", f"NumRules={n_rules}")
        rules = "\n".join(f"{1 + k % 8}, {1 + k % n_out_mfs} (1) : 1" for k in range(n_rules))
        return text + "\n" + rules + "\n"

    def seconds(n):
        text = build(n, n // 10)
        t0 = time.perf_counter()
        fis = parse_fis(text)
        t = time.perf_counter() - t0
        assert fis.num_rules == n
        return t

    small, large = seconds(2000), seconds(16000)
    # 8x the rules and output MFs: linear is ~8x; the old quadratic build was ~64x
    assert large < 25 * small + 0.05, (small, large)


def test_built_systems_evaluate_as_before():
    # rules added one by one (incremental compile) == the same rules set at once (full compile)
    a = paper_controller(1)
    b = parse_fis(a.to_fis())
    X = np.random.default_rng(0).random((200, 6)) * [1, 1, 1, 2, 2, 1] - [0, 0, 0, 1, 1, 0]
    np.testing.assert_array_equal(a.evaluate(X), b.evaluate(X))
    c = FuzzySystem.from_dict(a.to_dict()) if hasattr(FuzzySystem, "from_dict") else b
    np.testing.assert_array_equal(a.evaluate(X), c.evaluate(X))


def test_map_files_name_the_file(tmp_path):
    p = tmp_path / "latin1.json"
    p.write_bytes(json.dumps({"name": "caf\u00e9", "size": [100, 100], "goal": [90, 90]}).encode("latin-1")
                  .replace(b"\\u00e9", b"\xe9"))
    with pytest.raises(ValueError, match=rf"{p}: not UTF-8 text \(byte 0xe9 at offset \d+, line 1\)"):
        sim.load_map(p)
    deep = tmp_path / "deep.json"
    deep.write_text('{"name": "x", "size": ' + "[" * 100000 + "]" * 100000 + "}")
    with pytest.raises(ValueError, match=rf"{deep}: invalid JSON: nested too deeply"):
        sim.load_map(deep)


@pytest.mark.parametrize("call, item", [
    (lambda s: sim.load_map({**sim.load_map("static-simple").to_dict(), "name": s}), "name"),
    (lambda s: iaofc.tune(paper_controller(1), ["static-simple"], method=s, max_iter=1, progress=False), "method"),
    (lambda s: iaofc.tune(paper_controller(1), ["static-simple"], params=s, max_iter=1, progress=False), "params"),
    (lambda s: iaofc.tune(paper_controller(1), ["static-simple"], freeze=[s], max_iter=1, progress=False),
     r"freeze\[0\]"),
    (lambda s: iaofc.tune(paper_controller(1), ["static-simple"], checkpoint="c" + s, max_iter=1, progress=False),
     "checkpoint"),
    (lambda s: iaofc.optim.minimize(lambda x: float(x @ x), [(-1, 1)] * 2, method="AO", max_iter=1, variant=s),
     "option 'variant'"),
], ids=["map name", "tune method", "tune params", "tune freeze", "tune checkpoint", "optim option"])
def test_lone_surrogates_are_value_errors_naming_the_item(call, item):
    with pytest.raises(ValueError, match=rf"{item}: not (valid text|a valid file name) \(a lone surrogate"):
        call("a\ud800b")


@pytest.mark.parametrize("threads", [1, 2])
def test_tune_type1(threads):
    # used to raise "a type-1 system needs scale 1 and lag 0, got ... lag [0.2 0.2]"
    r = iaofc.tune(paper_controller(1), ["static-simple"], type1=True, pop_size=5, max_iter=2,
                   progress=False, threads=threads)
    assert np.isfinite(r.cost) and r.cost <= r.initial_cost
    # the cost is the type-1 controller's: driving the type-1 form of the result gives it
    t1 = r.controller.to_type1() if hasattr(r.controller, "to_type1") else r.controller
    e = sim.run_episode("static-simple", sim.FuzzyController(t1))
    assert e.cost == pytest.approx(r.cost, rel=1e-12)
    # and the same on the other thread count (bit-identical)
    other = iaofc.tune(paper_controller(1), ["static-simple"], type1=True, pop_size=5, max_iter=2,
                       progress=False, threads=3 - threads)
    assert other.cost == r.cost


def test_building_through_the_python_api_is_linear():
    def seconds(n_terms, n_rules):
        fis = FuzzySystem("big")
        fis.add_input("x", (0, 1))
        for k in range(8):
            fis.add_mf("x", f"m{k}", "gaussmf", [0.1, k / 7])
        fis.add_output("y", (0, 1))
        t0 = time.perf_counter()
        for k in range(n_terms):
            fis.add_mf("y", f"o{k}", "gaussmf", [0.05, k / (n_terms - 1)])
        for k in range(n_rules):
            fis.add_rule({"x": f"m{k % 8}"}, {"y": f"o{k % n_terms}"})
        return time.perf_counter() - t0

    small, large = seconds(250, 500), seconds(2000, 4000)
    assert large < 25 * small + 0.1, (small, large)  # 8x the work; quadratic was ~64x
