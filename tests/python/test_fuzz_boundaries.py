"""Fuzzing the input boundaries: mutated .fis text, mutated fuzzy-system JSON, mutated maps,
odd arrays and option values. The only acceptable outcomes are a correct result or a
ValueError / TypeError whose message names the offending item; nothing may crash the
interpreter, hang, or silently return NaN.

Every case that reaches native code with arbitrary data runs in a child Python process (one
per test module, restarted after a failure), so that a crash (Box2D aborts the process on a
failed assertion; a segfault; the OOM killer) or a hang is reported as a failing example,
which hypothesis then shrinks, instead of killing pytest. (Odd arrays for ``evaluate`` run in this
process: they are checked in Python before native code sees them.)

Longer runs: ``IAOFC_FUZZ=20 pytest tests/python/test_fuzz_boundaries.py`` multiplies every
example count by 20 and draws fresh random examples (the default run is derandomized, so it is
deterministic). ``IAOFC_FUZZ_TIMEOUT`` is the per-case time limit in seconds (default 20).
"""
from __future__ import annotations

import json
import math
import os
import pickle
import re
import select
import struct
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st
from hypothesis.errors import InvalidArgument

import iaofc
from iaofc import sim
from iaofc.fuzzy import FuzzySystem, paper_controller

_SCALE = float(os.environ.get("IAOFC_FUZZ", "1"))
_TIMEOUT = float(os.environ.get("IAOFC_FUZZ_TIMEOUT", "20"))


def fuzz_settings(examples: int):
    return settings(max_examples=max(1, int(examples * _SCALE)), deadline=None,
                    derandomize=_SCALE == 1,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


# ---------------------------------------------------------------------------------------------
# The child process. It receives pickled (kind, payload) requests and answers with a pickled
# dict {"status": "ok" | "rejected" | "unexpected", ...}. It checks the results itself and
# lists what is wrong in "problems".
# ---------------------------------------------------------------------------------------------
_CHILD = textwrap.dedent(r'''
    import math, os, pickle, struct, sys, tempfile, traceback
    import numpy as np
    import iaofc
    from iaofc import sim
    from iaofc.fuzzy import FuzzySystem, parse_fis, read_fis

    # Python's own messages that do not say which item of the input was wrong.
    GENERIC = ("object is not iterable", "object is not subscriptable", "argument of type",
               "unhashable type", "has no attribute", "positional argument", "incompatible function",
               "object cannot be interpreted", "not supported between instances")

    def rejected(e):
        return {"status": "rejected", "type": type(e).__name__, "message": str(e)}

    def finite(v):
        return bool(np.all(np.isfinite(np.asarray(v, dtype=float))))

    def check_system(fis, problems):
        """Evaluate on finite probes; results must be finite (or a clean error), consistent
        between single and batch calls, inside the output range (Mamdani), and survive the
        .fis and JSON round trips."""
        ni, no = fis.num_inputs, fis.num_outputs
        if ni == 0 or no == 0:
            return
        ins = fis.inputs
        lo = np.array([v.range[0] for v in ins]); hi = np.array([v.range[1] for v in ins])
        probes = [lo, hi, 0.5 * lo + 0.5 * hi, np.zeros(ni), lo + 0.3 * (hi - lo),
                  np.full(ni, 1e6), np.full(ni, -1e6), np.full(ni, 1e300), np.full(ni, -1e300)]
        X = np.array(probes)
        singles = []
        for x in probes:
            try:
                y, yl, yr = fis.evaluate(x, interval=True)
            except (ValueError, TypeError) as e:  # e.g. a Sugeno consequent overflowing
                if not str(e).strip():
                    problems.append(f"evaluate({x.tolist()}) raised {type(e).__name__} with an empty message")
                singles.append(None)
                continue
            if not (finite(y) and finite(yl) and finite(yr)):
                problems.append(f"evaluate({x.tolist()}) returned a non-finite value {y}, [{yl}, {yr}]")
            singles.append(np.atleast_1d(y))
            if fis.type == "mamdani" and finite(y):
                for o, out in enumerate(fis.outputs):
                    a, b = out.range
                    v = np.atleast_1d(y)[o]
                    tol = 1e-9 * (b - a)
                    if not (a - tol <= v <= b + tol):
                        problems.append(f"evaluate({x.tolist()}): output {out.name!r} = {v} "
                                        f"outside its range {out.range}")
            if finite(yl) and finite(yr) and np.any(np.atleast_1d(yl) > np.atleast_1d(yr) + 1e-9 * (1 + np.abs(yr))):
                problems.append(f"evaluate({x.tolist()}): y_l {yl} > y_r {yr}")
        try:
            Y = np.asarray(fis.evaluate(X)).reshape(len(probes), no)
        except (ValueError, TypeError) as e:
            if not str(e):
                problems.append("batch evaluate raised an empty message")
        else:
            for k, s in enumerate(singles):
                if s is None:
                    continue
                if not finite(Y[k]):
                    problems.append(f"batch row {k} is not finite: {Y[k]}")
                elif not np.allclose(Y[k], s, rtol=1e-9, atol=1e-12 * (1 + np.abs(s).max())):
                    problems.append(f"batch row {k} = {Y[k]} but the single call gave {s}")
        try:
            fis.trace(probes[2])
        except (ValueError, TypeError) as e:
            if not str(e):
                problems.append("trace raised an empty message")
        # Round trips: what was accepted is written back and read to the same system.
        try:
            again = parse_fis(fis.to_fis())
        except (ValueError, TypeError) as e:
            problems.append(f"to_fis() text is not readable: {e}")
        else:
            if again.to_dict() != fis.to_dict():
                problems.append("parse_fis(to_fis()) differs from the system")
        try:
            again = FuzzySystem.from_json(fis.to_json())
        except (ValueError, TypeError) as e:
            problems.append(f"to_json() text is not readable: {e}")
        else:
            if again.to_dict() != fis.to_dict():
                problems.append("from_json(to_json()) differs from the system")

    def fis_text(text, via_file):
        try:
            if via_file:
                fd, path = tempfile.mkstemp(suffix=".fis")
                with os.fdopen(fd, "w", encoding="utf-8", errors="surrogatepass") as f:
                    f.write(text)
                try:
                    fis = read_fis(path)
                finally:
                    os.unlink(path)
            else:
                fis = parse_fis(text)
        except (ValueError, TypeError) as e:
            return rejected(e)
        problems = []
        check_system(fis, problems)
        return {"status": "ok", "problems": problems}

    def fis_json(text):
        try:
            fis = FuzzySystem.from_json(text)
        except (ValueError, TypeError) as e:
            return rejected(e)
        problems = []
        check_system(fis, problems)
        return {"status": "ok", "problems": problems}

    def controller(kind):
        if isinstance(kind, tuple):  # (name, keyword parameters)
            name, kw = kind
            if name == "fuzzy":
                return sim.FuzzyController(iaofc.fuzzy.paper_controller(1), **kw)
            return sim.DWA(**kw) if name == "dwa" else sim.APF(**kw)
        if kind == "fuzzy":
            return iaofc.fuzzy.paper_controller(1)
        if kind == "type1":
            return sim.FuzzyController(iaofc.fuzzy.paper_controller(1), type1=True)
        return sim.DWA() if kind == "dwa" else sim.APF()

    def episode(m, options, kind):
        problems = []
        try:
            m = sim.load_map(m)
        except (ValueError, TypeError) as e:
            return dict(rejected(e), stage="map")
        try:
            again = sim.Map.from_dict(m.to_dict())
            if again != m:
                problems.append("Map.from_dict(to_dict()) differs from the map")
        except (ValueError, TypeError) as e:
            problems.append(f"to_dict() of an accepted map is rejected: {e}")
        try:
            ep = sim.run_episode(m, controller(kind), **options)
        except (ValueError, TypeError) as e:
            return dict(rejected(e), stage="episode")
        steps = options.get("max_steps", 2000)
        if ep.outcome not in ("goal", "collision", "timeout"):
            problems.append(f"outcome {ep.outcome!r}")
        if not 0 <= ep.steps <= steps:
            problems.append(f"steps {ep.steps} outside [0, {steps}]")
        for k in ("cost", "path_length", "time", "final_distance"):
            if not math.isfinite(getattr(ep, k)):
                problems.append(f"{k} is not finite: {getattr(ep, k)}")
        if not finite(ep.final_pose):
            problems.append(f"final_pose is not finite: {ep.final_pose}")
        return {"status": "ok", "problems": problems, "outcome": ep.outcome, "steps": ep.steps}

    def minimize(kwargs):
        from iaofc import optim, benchmarks
        kw = dict(kwargs)
        fun = kw.pop("fun")
        if fun == "F1":
            fun = benchmarks.get("F1", dim=kw.pop("dim", 3))
        else:
            fun = lambda x: float(np.sum(np.square(x)))
        try:
            res = optim.minimize(fun, **kw)
        except (ValueError, TypeError) as e:
            return rejected(e)
        problems = []
        lo, hi = ((np.asarray(fun.lower), np.asarray(fun.upper)) if kw.get("bounds") is None
                  else np.asarray(kw["bounds"], dtype=float).T)
        # fun may be inf (x**2 overflows for bounds near 1e300), never NaN; x is a finite
        # point of the box.
        if not finite(res.x) or math.isnan(res.fun) or res.fun == -math.inf:
            problems.append(f"non-finite result x={res.x}, fun={res.fun}")
        elif not (np.all(res.x >= lo) and np.all(res.x <= hi)):
            problems.append(f"x={res.x} is outside the bounds")
        return {"status": "ok", "problems": problems}

    def selftest(what):  # proves the isolation works (test_worker_reports_crashes_and_hangs)
        if what == "abort":
            os.abort()
        if what == "hang":
            import time
            time.sleep(3600)
        return {"status": "ok"}

    def batch(seeds, threads):
        try:
            b = sim.run_batch(["static-simple"], [iaofc.fuzzy.paper_controller(1), sim.APF()], seeds=seeds,
                              threads=threads, max_steps=5)
        except (ValueError, TypeError) as e:
            return rejected(e)
        problems = [] if np.isfinite(b.cost).all() and b.cost.shape == (2, 1, len(seeds)) else [f"cost {b.cost}"]
        return {"status": "ok", "problems": problems}

    HANDLERS = {"fis_text": fis_text, "fis_json": fis_json, "episode": episode, "minimize": minimize,
                "batch": batch,
                "selftest": selftest}

    def main():
        inp, out = sys.stdin.buffer, sys.stdout.buffer
        while True:
            head = inp.read(4)
            if len(head) < 4:
                return
            kind, args = pickle.loads(inp.read(struct.unpack("<I", head)[0]))
            try:
                r = HANDLERS[kind](*args)
            except BaseException:
                r = {"status": "unexpected", "traceback": traceback.format_exc()}
            if r.get("status") == "rejected":
                msg = r["message"]
                if not msg.strip():
                    r = {"status": "unexpected", "traceback": f"{r['type']} with an empty message"}
                elif any(g in msg for g in GENERIC):
                    r = {"status": "unexpected", "traceback": f"{r['type']} that does not name the item: {msg}"}
            data = pickle.dumps(r)
            out.write(struct.pack("<I", len(data)) + data)
            out.flush()

    main()
''')


class _Worker:
    """One child process running _CHILD; restarted after a crash or a time-out."""

    def __init__(self):
        self.proc = None

    def _start(self):
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        env.setdefault("OMP_NUM_THREADS", "1")
        self.proc = subprocess.Popen([sys.executable, "-c", _CHILD], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)

    def _read(self, n, deadline):
        fd = self.proc.stdout.fileno()
        buf = b""
        while len(buf) < n:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                raise TimeoutError
            chunk = os.read(fd, n - len(buf))
            if not chunk:
                raise EOFError
            buf += chunk
        return buf

    def _fail(self, what, case):
        p, self.proc = self.proc, None
        p.kill()
        _, err = p.communicate()
        tail = err.decode(errors="replace")[-3000:]
        pytest.fail(f"{what} (exit code {p.returncode}) on {case!r:.3000}\nchild stderr:\n{tail}", pytrace=False)

    def run(self, kind, *args, timeout=None):
        if self.proc is None or self.proc.poll() is not None:
            self._start()
        data = pickle.dumps((kind, args))
        try:
            self.proc.stdin.write(struct.pack("<I", len(data)) + data)
            self.proc.stdin.flush()
            deadline = time.monotonic() + (timeout or _TIMEOUT)
            n = struct.unpack("<I", self._read(4, deadline))[0]
            r = pickle.loads(self._read(n, deadline))
        except TimeoutError:
            self._fail(f"no answer within {timeout or _TIMEOUT:g} s (hang)", (kind, args))
        except (EOFError, BrokenPipeError):
            self.proc.wait()
            self._fail("the child process died (crash)", (kind, args))
        if r["status"] == "unexpected":
            pytest.fail(f"unexpected outcome on {(kind, args)!r:.3000}:\n{r['traceback']}", pytrace=False)
        try:  # outcome statistics (pytest --hypothesis-show-statistics)
            event(f"{kind}: {r['status']}" + (f" at {r['stage']}" if "stage" in r else "")
                  + (f" ({r['outcome']})" if "outcome" in r else ""))
        except InvalidArgument:  # not inside a hypothesis test
            pass
        if r["status"] == "rejected":
            assert r["type"] in ("ValueError", "TypeError") and r["message"].strip()
        else:
            assert not r.get("problems"), f"{(kind, args)!r:.2000}: {r['problems']}"
        return r

    def close(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.stdin.close()
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


@pytest.fixture(scope="module")
def worker():
    w = _Worker()
    yield w
    w.close()


# ---------------------------------------------------------------------------------------------
# Mutation strategies
# ---------------------------------------------------------------------------------------------
BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "Inf", "1e308", "-1e308", "1e999", "1e300", "-1e300",
               "1e150", "1e151", "-1e151", "1e-320", "0", "-0", "-1", "-2.5", "2147483648",
               "4294967297", "1000000000", "99999999999999999999", "0x10", "1e", "--1", "", " ",
               "1.5", "3", "101", "1000001"]
BAD_NAMES = ["", "'", "''", "a'b", "[", "]", "=", ":", ",", "(", ")", "%", "x" * 300, "é", "\t",
             "gaussmf", "trimf", "constant", "linear", "Low", "mamdani", "sugeno", "min", "prod"]


def _shapes_system() -> FuzzySystem:
    """A type-2 Mamdani system with every input MF shape (so every shape's parameters get
    mutated), one output and a few rules."""
    f = FuzzySystem("shapes")
    specs = [("gaussmf", [0.2, 0.5]), ("gauss2mf", [0.1, 0.3, 0.2, 0.6]), ("gbellmf", [0.2, 2, 0.5]),
             ("trimf", [0, 0.5, 1]), ("trapmf", [0, 0.2, 0.6, 1]), ("sigmf", [10, 0.5]),
             ("dsigmf", [10, 0.2, 10, 0.7]), ("psigmf", [10, 0.2, -10, 0.7]), ("smf", [0.1, 0.8]),
             ("zmf", [0.2, 0.9]), ("pimf", [0, 0.3, 0.6, 1]), ("linsmf", [0.1, 0.7]),
             ("linzmf", [0.3, 0.9])]
    f.add_input("a", (0, 1))
    f.add_input("b", (-1, 2))
    for k, (shape, p) in enumerate(specs):
        f.add_mf("a" if k % 2 == 0 else "b", f"m{k}", shape, p)
    f.add_output("y", (-1, 1))
    f.add_mf("y", "L", "trimf", [-1, -0.5, 0])
    f.add_mf("y", "R", "gauss2mf", [0.2, 0.2, 0.1, 0.5])
    f.add_rule([1, 1], [1])
    f.add_rule([2, -1], [2], weight=0.5)
    f.add_rule([3, 2], [1], connective="or")
    f.add_rule([0, 3], [2])
    return f


def _sugeno_system() -> FuzzySystem:
    f = FuzzySystem("sug", type="sugeno")
    f.add_input("a", (0, 1))
    f.add_input("b", (0, 10))
    f.add_mf("a", "lo", "gaussmf", [0.3, 0])
    f.add_mf("a", "hi", "gaussmf", [0.3, 1])
    f.add_mf("b", "mid", "trimf", [0, 5, 10])
    f.add_output("z", (0, 1))
    f.add_mf("z", "c", "constant", [0.5])
    f.add_mf("z", "l", "linear", [0.2, 0.01, 0.1])
    f.add_rule([1, 1], [1])
    f.add_rule([2, 0], [2])
    return f


def _base_systems() -> list[FuzzySystem]:
    t1 = FuzzySystem("t1", type2=False)
    t1.add_input("service", (0, 10))
    t1.add_mf("service", "poor", "gaussmf", [1.5, 0])
    t1.add_mf("service", "good", "gaussmf", [1.5, 5])
    t1.add_output("tip", (0, 30))
    t1.add_mf("tip", "cheap", "trimf", [0, 5, 10])
    t1.add_mf("tip", "avg", "trimf", [10, 15, 20])
    t1.add_rule([1], [1])
    t1.add_rule([2], [2])
    return [paper_controller(1), paper_controller(7), paper_controller(1).to_type1(),
            _shapes_system(), _sugeno_system(), t1]


_BASES = _base_systems()
_DATA = os.path.join(os.path.dirname(iaofc.__file__), "data")
_FIS_TEXTS = [f.to_fis() for f in _BASES] + [
    open(os.path.join(_DATA, n), encoding="utf-8").read() for n in ("paper_table1.fis", "paper_table7.fis")]
_JSON_DICTS = [f.to_dict() for f in _BASES]

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_NAME = re.compile(r"'([^']*)'")

_INSERT_LINES = ["[System]", "[Input1]", "[Input9]", "[Output1]", "[Output2]", "[Rules]", "[Foo]",
                 "NumPoints=1000000000", "NumPoints=1", "NumPoints=2", "NumPoints=-5",
                 "NumInputs=2147483647", "NumRules=1000000", "NumMFs=0", "Range=[1 0]",
                 "Range=[0 1e308]", "Range=[-1e308 1e308]", "MF1='x':'gaussmf',[0.1 0.5]",
                 "MF2='x':'gaussmf',[0.1 0.5],[2],[0.2 0.2]", "MF3='y':'sigmf',[0 1e308]",
                 "1 1 1 1 1 1, 1 (1) : 1", "0 0 0 0 0 0, 0 (0) : 2", "1, 1 (nan) : 1",
                 "-7 9 0 0 0 0, -1 (1) : 1", "Name='dup'", "Type='sugenotype2'", "AndMethod='prod'",
                 "AggMethod='probor'", "TypeRedMethod='nietan'", "DefuzzMethod='bisector'",
                 "% a comment", "Key", "=", "[", "]"]


@st.composite
def mutated_fis(draw):
    text = draw(st.sampled_from(_FIS_TEXTS))
    lines = text.split("\n")
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "number", "name", "insert",
                                   "truncate", "char"]))
        if not lines:
            lines = [""]
        i = draw(st.integers(0, len(lines) - 1))
        if op == "delete":
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "insert":
            lines.insert(i, draw(st.sampled_from(_INSERT_LINES) | st.text(max_size=30)))
        elif op == "truncate":
            flat = "\n".join(lines)
            flat = flat[: draw(st.integers(0, len(flat)))]
            lines = flat.split("\n")
        elif op == "char":
            s = lines[i]
            k = draw(st.integers(0, len(s)))
            lines[i] = s[:k] + draw(st.sampled_from(list("[]()',:=% \t\r;0-.e")) | st.characters()) + s[k + 1:]
        else:
            rx, pool = (_NUMBER, BAD_NUMBERS) if op == "number" else (_NAME, BAD_NAMES)
            matches = list(rx.finditer(lines[i]))
            if not matches:
                continue
            m = matches[draw(st.integers(0, len(matches) - 1))]
            new = draw(st.sampled_from(pool) | (st.text(max_size=12) if op == "name" else st.floats().map(repr)))
            if op == "name":
                lines[i] = lines[i][: m.start(1)] + new + lines[i][m.end(1):]
            else:
                lines[i] = lines[i][: m.start()] + new + lines[i][m.end():]
    return "\n".join(lines)


def test_worker_reports_crashes_and_hangs(worker):
    # A crashing or hanging case fails the test (and the next case gets a fresh child).
    with pytest.raises(pytest.fail.Exception, match=r"the child process died \(crash\) \(exit code -6\)"):
        worker.run("selftest", "abort")
    with pytest.raises(pytest.fail.Exception, match=r"no answer within 0.5 s \(hang\)"):
        worker.run("selftest", "hang", timeout=0.5)
    assert worker.run("selftest", "ok")["status"] == "ok"


def test_shipped_fis_files_pass_the_checks(worker):
    # The unmutated bases themselves: evaluation, ranges and round trips hold.
    for text in _FIS_TEXTS:
        assert worker.run("fis_text", text, False)["status"] == "ok"


@fuzz_settings(150)
@given(mutated_fis(), st.booleans())
def test_mutated_fis_text_parses_or_raises_naming_the_line(worker, text, via_file):
    r = worker.run("fis_text", text, via_file)
    if r["status"] == "rejected":
        assert r["type"] == "ValueError"
        assert re.search(r"line \d+", r["message"]), r["message"]


BAD_VALUES = [float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 1e300, 1e151, -1e151, 0, -1,
              0.5, 2, 10**6, 10**9, 2**31, 2**63, 10**30, -(2**31) - 1, 10**400, -(10**400), True, False,
              None, "", "x",
              "min", "1", [], [1], [0.1, 0.2], [[1, 2]], {}, {"a": 1}]


def _paths(obj, prefix=()):
    """Every path into a JSON-like object (dict keys and list indices), the root excluded."""
    out = []
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.append(prefix + (k,))
            out.extend(_paths(v, prefix + (k,)))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            out.append(prefix + (i,))
            out.extend(_paths(v, prefix + (i,)))
    return out


def _get(obj, path):
    for p in path:
        obj = obj[p]
    return obj


@st.composite
def mutated_json(draw, bases, extra_values=()):
    d = json.loads(json.dumps(draw(st.sampled_from(bases))))
    values = BAD_VALUES + list(extra_values)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(d)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _get(d, path[:-1]), path[-1]
        op = draw(st.sampled_from(["replace", "replace", "replace", "delete", "duplicate", "scale",
                                   "add_key"]))
        if op == "replace":
            parent[key] = json.loads(json.dumps(draw(st.sampled_from(values) | st.floats() | st.integers())))
        elif op == "delete":
            del parent[key]
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(key, json.loads(json.dumps(parent[key])))
        elif op == "scale" and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            factor = draw(st.sampled_from([-1, 0, 1e-9, 1e9, 1e300, 1.0000001]))
            try:
                parent[key] = parent[key] * factor
            except OverflowError:  # a huge int from an earlier mutation
                pass
        elif op == "add_key" and isinstance(parent[key], dict):
            parent[key][draw(st.text(max_size=8))] = draw(st.sampled_from(values))
    return d


@fuzz_settings(120)
@given(mutated_json(_JSON_DICTS), st.booleans())
def test_mutated_fuzzy_json_loads_or_raises(worker, d, as_list_root):
    text = json.dumps([d] if as_list_root and not d else d)
    worker.run("fis_json", text)


def test_json_form_wrong_types_name_the_item(worker):
    d = paper_controller(1).to_dict()
    for path, value, pattern in [
        (("inputs",), 5, r"^system: 'inputs' must be a list"),
        (("inputs", 0), None, r"^inputs\[0\]: expected an object"),
        (("inputs", 0, "mfs"), "abc", r"^inputs\[0\] 'DistanceFront': 'mfs' must be a list"),
        (("rules", 0, "antecedents"), 3, r"^rules\[0\]: 'antecedents' must be a list"),
        (("rules", 0), [], r"^rules\[0\]: expected an object"),
        (("type2",), "no", r"^system: 'type2' must be a bool"),
        (("num_points",), 10**12, r"sample points must be in \[2, 1000000\]"),
        (("rules", 1, "antecedents", 0), 2**40, r"^rule 2, input #1: MF index 1099511627776 is out of range"),
    ]:
        e = json.loads(json.dumps(d))
        _get(e, path[:-1])[path[-1]] = value
        r = worker.run("fis_json", json.dumps(e))
        assert r["status"] == "rejected" and re.search(pattern, r["message"]), (path, r)


# ---------------------------------------------------------------------------------------------
# Maps and episodes (Box2D): all in the child process.
# ---------------------------------------------------------------------------------------------
_MAP_DICTS = [sim.load_map(n).to_dict() for n in sim.builtin_maps()]
_MAP_PATH = re.compile(r"^(map|name|size|start|goal|obstacles|dynamic)(\[\d+\])?[.:\[]")


def _circle_points(n, cx=250.0, cy=250.0, r=100.0, star=False):
    return [[cx + (r * (0.6 if star and k % 2 else 1.0)) * math.cos(2 * math.pi * k / n),
             cy + (r * (0.6 if star and k % 2 else 1.0)) * math.sin(2 * math.pi * k / n)] for k in range(n)]


_SPECIAL_OBSTACLES = [
    {"type": "rect", "center": [250, 250], "size": [0, 0]},
    {"type": "rect", "center": [250, 250], "size": [0.049, 50]},
    {"type": "rect", "center": [250, 250], "size": [1e-9, 1e-9], "angle": 45},
    {"type": "circle", "center": [250, 250], "radius": 0},
    {"type": "circle", "center": [250, 250], "radius": 0.05},
    {"type": "circle", "center": [10, 10], "radius": 30},        # covers the start
    {"type": "circle", "center": [450, 450], "radius": 3},       # covers the goal
    {"type": "rect", "center": [10, 10], "size": [4, 4]},
    {"type": "circle", "center": [-50, 250], "radius": 10},      # outside the map
    {"type": "circle", "center": [250, 250], "radius": 1e300},
    {"type": "rect", "center": [600, 250], "size": [10, 10]},
    {"type": "polygon", "points": [[100, 100], [200, 100], [300, 100]]},              # collinear
    {"type": "polygon", "points": [[100, 100], [200, 100], [200, 100], [150, 200]]},  # duplicate
    {"type": "polygon", "points": [[100, 100], [200, 100], [200.01, 100], [150, 200]]},
    {"type": "polygon", "points": [[100, 100], [200, 100], [150, 200], [100.02, 100.02], [60, 150]]},
    {"type": "polygon", "points": [[100, 100], [400, 100], [250, 100.0001]]},         # sliver
    {"type": "polygon", "points": [[100, 100], [400, 100], [250, 100.05]]},
    {"type": "polygon", "points": [[100, 100], [400, 100], [250, 100.2]]},
    {"type": "polygon", "points": [[100, 100], [200, 200], [200, 100], [100, 200]]},  # bow tie
    {"type": "polygon", "points": [[100, 100], [200, 100], [150, 150], [200, 200], [150, 150], [100, 200]]},
    {"type": "polygon", "points": _circle_points(9)},
    {"type": "polygon", "points": _circle_points(40, star=True)},
    {"type": "polygon", "points": _circle_points(5000)},                              # huge vertex count
    {"type": "polygon", "points": _circle_points(3000, star=True)},
    {"type": "polygon", "points": _circle_points(200000, r=200)},
    {"type": "polygon", "points": [[250, 250]] * 50},
    {"type": "polygon", "points": []},
    {"type": "polygon"},
    {"type": "triangle", "points": [[1, 1], [2, 2], [3, 1]]},
    {"type": "circle", "center": [250, 250]},
    {"type": "rect", "center": [250, 250], "size": [10]},
]


@st.composite
def mutated_map(draw):
    base = draw(st.sampled_from(_MAP_DICTS))
    d = json.loads(json.dumps(base))
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["leaf", "leaf", "jitter", "jitter", "points", "points", "add", "add",
                                   "key", "size"]))
        paths = _paths(d)
        if op == "jitter":  # stays a number: moves a coordinate, a size or a speed a little or a lot
            nums = [p for p in paths if isinstance(_get(d, p), (int, float)) and not isinstance(_get(d, p), bool)]
            if nums:
                path = draw(st.sampled_from(nums))
                parent, key = _get(d, path[:-1]), path[-1]
                step = draw(st.sampled_from([-1e-7, 1e-7, 0.01, -0.04, 0.5, -3, 20, -60, 200]))
                try:
                    parent[key] = parent[key] + step
                except OverflowError:  # a huge int from an earlier mutation
                    pass
        elif op == "leaf" and paths:
            path = draw(st.sampled_from(paths))
            parent, key = _get(d, path[:-1]), path[-1]
            parent[key] = draw(st.sampled_from(BAD_VALUES) | st.floats() | st.floats(-100, 600)
                               | st.integers(-10, 10**6))
        elif op == "points":
            def is_point(q):
                return (isinstance(q, list) and len(q) == 2
                        and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in q))
            polys = [p for p in paths if p[-1] in ("points", "waypoints") and isinstance(_get(d, p), list)
                     and all(is_point(q) for q in _get(d, p))]
            if not polys:
                continue
            pts = _get(d, draw(st.sampled_from(polys)))
            how = draw(st.sampled_from(["dup", "mid", "near", "reverse", "swap", "cut", "move", "drop"]))
            if not pts:
                continue
            i = draw(st.integers(0, len(pts) - 1))
            j = (i + 1) % len(pts)
            if how == "dup":
                pts.insert(i, list(pts[i]))
            elif how == "mid":  # collinear midpoint
                pts.insert(j, [0.5 * (pts[i][0] + pts[j][0]), 0.5 * (pts[i][1] + pts[j][1])])
            elif how == "near":
                e = draw(st.sampled_from([1e-9, 0.01, 0.03, 0.049, 0.05, 0.06, 1]))
                pts.insert(j, [pts[i][0] + e, pts[i][1] + e])
            elif how == "reverse":
                pts.reverse()
            elif how == "swap":
                k = draw(st.integers(0, len(pts) - 1))
                pts[i], pts[k] = pts[k], pts[i]
            elif how == "cut":
                del pts[draw(st.integers(0, len(pts))):]
            elif how == "move":
                pts[i] = [draw(st.floats(-10, 510)), draw(st.floats(-10, 510))]
            else:
                del pts[i]
        elif op == "add":
            o = json.loads(json.dumps(draw(st.sampled_from(_SPECIAL_OBSTACLES))))
            for key in ("obstacles", "dynamic"):
                if not isinstance(d.get(key, []), list):
                    d[key] = []
            if draw(st.booleans()):
                d.setdefault("obstacles", []).append(o)
            else:
                dyn = {"shape": o}
                if draw(st.booleans()):
                    dyn["velocity"] = draw(st.sampled_from([[0, 0], [-20, 0], [1e4, 0], [1e5, 0],
                                                            [float("nan"), 0], [1e300, 1e300]]))
                else:
                    dyn["waypoints"] = draw(st.sampled_from([[[100, 400]], [], [[250, 250], [260, 250]],
                                                             [[-5, 5]], [[250, 250]] * 3]))
                    dyn["speed"] = draw(st.sampled_from([0, 20, 1e4, 1e5, -1, float("inf")]))
                    dyn["mode"] = draw(st.sampled_from(["once", "bounce", "loop", "x", 3]))
                d.setdefault("dynamic", []).append(dyn)
        elif op == "key" and paths:
            path = draw(st.sampled_from(paths))
            del _get(d, path[:-1])[path[-1]]
        elif op == "size":
            d["size"] = draw(st.sampled_from([[10, 10], [20, 20], [1e5, 1e5], [1e5 + 1, 500], [1e6, 1e6],
                                              [0.01, 0.01], [500, 1e-300], [460, 460]]))
    return d


def _assert_map_message(r):
    if r["status"] == "rejected" and r.get("stage") == "map":
        assert r["type"] in ("ValueError", "TypeError")
        assert _MAP_PATH.search(r["message"]), r["message"]


def test_special_obstacles_are_rejected_or_run(worker):
    base = _MAP_DICTS[0]
    for o in _SPECIAL_OBSTACLES:
        for kind in ("obstacles", "dynamic"):
            d = json.loads(json.dumps(base))
            if kind == "obstacles":
                d["obstacles"] = d.get("obstacles", []) + [o]
            else:
                d["dynamic"] = [{"shape": o, "velocity": [5, 0]}]
            _assert_map_message(worker.run("episode", d, {"max_steps": 20}, "fuzzy"))


@fuzz_settings(120)
@given(mutated_map(), st.sampled_from(["fuzzy", "type1", "dwa", "apf"]))
def test_mutated_maps_load_and_run_or_raise_naming_the_json_path(worker, d, kind):
    _assert_map_message(worker.run("episode", d, {"max_steps": 50}, kind))


_OPTION_VALUES = [float("nan"), float("inf"), -float("inf"), -1.0, 0.0, 1e-300, 1e-9, 1e-3, 0.5, 1.0,
                  2.0, 179.9, 180.0, 1e3, 1e9, 1e39, 1e300, True, None, "1", -5, 0, 1, 3, 10**8, 10**9,
                  10**400]


@fuzz_settings(100)
@given(st.dictionaries(st.sampled_from(list(sim.OPTION_NAMES) + ["speed"]), st.sampled_from(_OPTION_VALUES),
                       min_size=1, max_size=4),
       st.sampled_from(["static-simple", "dynamic"]), st.sampled_from(["fuzzy", "dwa", "apf"]))
def test_episode_options_run_or_raise_naming_the_option(worker, options, map_name, kind):
    opts = {"max_steps": 30, **options}
    if type(opts["max_steps"]) is int and opts["max_steps"] > 30:
        opts["max_steps"] = 30  # a valid long run: cap the work (invalid values stay, to be refused)
    r = worker.run("episode", map_name, opts, kind)
    if r["status"] == "rejected":
        assert r["stage"] == "episode"
        assert any(k in r["message"] for k in opts), (opts, r["message"])


_CONTROLLER_PARAMS = {
    "fuzzy": ["type1", "slow_distance", "min_fraction"],
    "dwa": ["v_accel", "omega_accel", "horizon", "v_samples", "omega_samples", "heading_weight",
            "clearance_weight", "velocity_weight", "clearance_cap", "safety_margin", "memory_steps"],
    "apf": ["attractive_gain", "repulsive_gain", "influence", "heading_gain", "tangential", "memory_steps"],
}


@st.composite
def controller_spec(draw):
    name = draw(st.sampled_from(sorted(_CONTROLLER_PARAMS)))
    keys = st.sampled_from(_CONTROLLER_PARAMS[name] + ["bogus"])
    return name, draw(st.dictionaries(keys, st.sampled_from(_OPTION_VALUES + [2**40, 10**4, 200, 2]),
                                      min_size=1, max_size=3))


@fuzz_settings(80)
@given(controller_spec())
def test_controller_parameters_run_or_raise_naming_the_parameter(worker, spec):
    r = worker.run("episode", "static-simple", {"max_steps": 20}, spec)
    if r["status"] == "rejected":
        assert any(k in r["message"] for k in spec[1]), (spec, r["message"])


# ---------------------------------------------------------------------------------------------
# Numeric API arguments.
# ---------------------------------------------------------------------------------------------
_ODD_ARRAYS = st.sampled_from([
    [], [[]], np.empty((0, 6)), np.empty(0), np.ones(5), np.ones(7), np.ones((2, 5)), np.ones((1, 1, 6)),
    np.ones(6, dtype=np.float32), np.ones(6, dtype=np.int8), np.ones(6, dtype=np.uint64) * 2**63,
    np.ones(6, dtype=bool), np.ones(6, dtype=complex), np.array(["1"] * 6), np.array([1.0] * 6, dtype=object),
    np.array([None] * 6), np.ones(12)[::2], np.ones((6, 4)).T, np.asfortranarray(np.ones((3, 6))),
    np.full(6, 1e308), np.full(6, -1e308), np.full(6, 5e-324), np.full((3, 6), 1e300), [1, 2, 3, 4, 5, "6"],
    [[1] * 6, [1] * 5], 7.0, "abcdef", None, {"a": 1}, np.ones((2, 6))[:, ::-1],
    np.ones((4, 12))[::2, ::2], np.datetime64("2020") , np.ones(6, dtype=np.float16),
    np.ones(6, dtype=np.longdouble) * 1e4000 if np.finfo(np.longdouble).max > 1e4000 else np.ones(6),
])


@fuzz_settings(80)
@given(_ODD_ARRAYS, st.sampled_from([None, "karnikmendel", "nietan", "exact", "bad", 3]),
       st.sampled_from([None, 0, 1, 2, -1, 2000, 10**6, 10**20, 1.5, "2"]), st.booleans(), st.integers(0, 3))
def test_evaluate_odd_arrays(x, method, threads, interval, which):
    fis = [paper_controller(1), paper_controller(1).to_type1(), _sugeno_system(), _shapes_system()][which]
    try:
        y = fis.evaluate(x, method=method, threads=threads, interval=interval)
    except (ValueError, TypeError) as e:
        assert str(e).strip()
        return
    vals = y if interval else (y,)
    for v in vals:
        assert np.all(np.isfinite(np.asarray(v, dtype=float))), (x, y)
    arr = np.asarray(x)
    n = fis.num_inputs
    assert arr.shape[-1] == n and arr.ndim in (1, 2)
    ref = np.array([fis.evaluate(np.ascontiguousarray(r, dtype=float), method=method)
                    for r in np.atleast_2d(arr)])
    assert np.allclose(np.asarray(vals[0]).reshape(-1), ref.reshape(-1))


_ODD_SCALARS = [float("nan"), float("inf"), -1, 0, 1.5, 2**64, 10**400, True, None, "a", "1", [], [1]]


@fuzz_settings(40)
@given(st.lists(st.sampled_from(_ODD_SCALARS + [0, 1, 7, 2**64 - 1]), max_size=3),
       st.sampled_from([None, 1, 2, 0, -1, 1.5, "2", 2000, 10**6, 10**20]))
def test_run_batch_seeds_and_threads(worker, seeds, threads):
    r = worker.run("batch", seeds, threads)
    if r["status"] == "rejected":
        assert re.match(r"(seeds|threads|run_batch)", r["message"]), r["message"]


@fuzz_settings(40)
@given(st.sampled_from(_ODD_SCALARS + [np.array([0.1, np.nan]), np.array(["x"]), np.ones((2, 3)), 0.2]),
       st.sampled_from(["Low", "Large", 0, 2, 7, -1, "nope", None]))
def test_membership_and_motion_arguments(x, mf):
    fis = paper_controller(1)
    try:
        up, lo = fis.membership("DistanceFront", mf, x)
    except (ValueError, TypeError) as e:
        assert str(e).strip()
    else:
        assert np.all(np.isfinite(up)) and np.all(np.isfinite(lo)) and np.all(lo <= up)
    m = sim.load_map("dynamic")
    try:
        d = m.dynamic_displacement(0, x)
    except (ValueError, TypeError) as e:
        assert str(e).startswith("t: ")
    else:
        assert np.all(np.isfinite(d))


@fuzz_settings(60)
@given(st.sampled_from(["F1", "py"]),
       st.sampled_from([None, [], [(0, 1)], [(-1, 1)] * 3, [(1, -1)], [(0, 0)] * 3, [(np.nan, 1)],
                        [(-np.inf, np.inf)], [(-1e308, 1e308)] * 3, [(-1e300, 1e300)] * 3, [(0, 1e-300)] * 2,
                        [(1, 2, 3)], "ab", [[0, 1], [2]], [(5e-324, 1e-323)], [(-1, 1)] * 1000,
                        [(0, 10**400)]]),
       st.sampled_from([1, 2, 5, 30, 0, -1, 1.5, True, None, 10**12, "3"]),
       st.sampled_from([0, 1, 3, -1, 2.5, None, 10**12]),
       st.sampled_from(["IAO", "AO", "PSO", "GWO", "DE", "nope", 3]),
       st.sampled_from([None, 1, 100, 0, -3, 10**15]))
def test_minimize_bad_arguments(worker, fun, bounds, pop_size, max_iter, method, max_evals):
    kw = {"fun": fun, "bounds": bounds, "pop_size": pop_size, "max_iter": max_iter, "method": method,
          "max_evals": max_evals}
    if isinstance(max_iter, int) and max_iter > 20 and (max_evals is None or max_evals > 2000):
        kw["max_evals"] = 2000  # a valid long run: cap the work
    worker.run("minimize", kw)


# ---------------------------------------------------------------------------------------------
# Regressions: each bug the properties above found, pinned (see the matching C++ doctests).
# ---------------------------------------------------------------------------------------------
def _tipper_text(**replace):
    f = _BASES[-1]
    lines = f.to_fis().split("\n")
    for key, value in replace.items():
        lines = [value if ln.startswith(key + "=") else ln for ln in lines]
    return "\n".join(lines)


def test_regression_fis_grid_size_and_huge_ranges(worker):
    # NumPoints=1000000000 allocated gigabytes per output: the OOM killer ended the interpreter.
    text = _tipper_text(DefuzzMethod="DefuzzMethod='centroid'\nNumPoints=1000000000")
    r = worker.run("fis_text", text, False)
    assert r["status"] == "rejected"
    assert re.search(r"line \d+: number of output sample points must be in \[2, 1000000\]", r["message"])
    # An output range of +-1e308 gave inf (and nietan NaN); finite-but-huge MF parameters gave
    # NaN memberships for huge inputs.
    f = FuzzySystem("h")
    f.add_input("a", (0, 1))
    with pytest.raises(ValueError, match=r"output 'y': range must be within \[-1e150, 1e150\]"):
        f.add_output("y", (-1e308, 1e308))
    with pytest.raises(ValueError, match=r"input 'a', MF 'S': parameter 2 must be within"):
        f.add_mf("a", "S", "sigmf", [0.0, 1e308])
    with pytest.raises(ValueError, match="sample points"):
        f.num_points = 2**40  # used to be nanobind's "incompatible function arguments"
    r = worker.run("fis_text", _tipper_text(Name="Name=''"), True)
    assert r["status"] == "rejected" and re.search(r"line 2: system: name must not be empty", r["message"])


def test_regression_sugeno_overflow_is_an_error_not_inf():
    f = FuzzySystem("s", type="sugeno")
    f.add_input("a", (0, 1))
    f.add_mf("a", "big", "sigmf", [1.0, 0.0])
    f.add_output("z", (0, 1))
    f.add_mf("z", "l", "linear", [1e150, 1.0])
    f.add_rule([1], [1])
    assert np.isfinite(f.evaluate([0.5]))
    for x in ([1e300], np.array([[0.5], [1e300]])):
        with pytest.raises(ValueError, match=r"output 'z' is not finite \(inf\).*for inputs \[1e\+300\]"):
            f.evaluate(x)
    f.evaluate([0.5])  # the fast path (workspace made) checks too
    with pytest.raises(ValueError, match="output 'z' is not finite"):
        f.evaluate(np.array([1e300]))
    with pytest.raises(ValueError, match="output 'z' is not finite"):
        f.trace([1e300])


def test_regression_episode_options_that_aborted_or_hung(worker):
    # ray_range=1e300: Box2D's polygon ray cast aborted the process (NaN from a float overflow).
    for kind in ("fuzzy", "dwa", "apf"):
        r = worker.run("episode", "dynamic", {"max_steps": 20, "ray_range": 1e300}, kind)
        assert r["status"] == "ok"
    # DWA with dt=1e-9: 1.5e9 rollout steps per candidate (hang).
    assert worker.run("episode", "static-simple", {"max_steps": 20, "dt": 1e-9}, "dwa")["status"] == "ok"
    # radius=1e-300: 3e6 sub-steps a step (hang); v_max=1e300: an int overflow (UB).
    for opts in ({"radius": 1e-300}, {"v_max": 1e300}, {"substep_fraction": 1e-12}):
        r = worker.run("episode", "static-simple", {"max_steps": 20, **opts}, "fuzzy")
        assert r["status"] == "rejected" and "radius, substep_fraction, v_max, dt" in r["message"], r
        with pytest.raises(ValueError, match="sub-steps per control step"):
            sim.run_batch(["static-simple"], [paper_controller(1)], max_steps=2, **opts)


def test_regression_controller_parameters(worker):
    # memory_steps=1e9 sized the obstacle memory before validation (std::bad_alloc / OOM kill);
    # ints beyond a C int were nanobind's "incompatible function arguments".
    for name in ("dwa", "apf"):
        r = worker.run("episode", "static-simple", {"max_steps": 5}, (name, {"memory_steps": 10**9}))
        assert r["status"] == "rejected" and r["message"] == "memory_steps: must be in [1, 10000]"
        r = worker.run("episode", "static-simple", {"max_steps": 5}, (name, {"memory_steps": 2**40}))
        assert r["status"] == "rejected" and "parameter 'memory_steps' is out of range" in r["message"]
    with pytest.raises(TypeError, match="FuzzyController: slow_distance must be a number"):
        sim.FuzzyController(paper_controller(1), slow_distance="x")


def test_regression_huge_python_ints_are_not_overflow_errors(worker):
    # float(10**400) raises OverflowError (neither ValueError nor TypeError): JSON integer
    # literals that long reached it in the map loader, the fuzzy JSON loader, the options.
    d = json.loads(json.dumps(_MAP_DICTS[0]))
    d["obstacles"][0]["radius"] = 10**400
    r = worker.run("episode", d, {"max_steps": 5}, "fuzzy")
    assert r["status"] == "rejected" and r["message"].startswith("obstacles[0].radius: must be a finite number")
    r = worker.run("episode", "static-simple", {"max_steps": 5, "radius": 10**400}, "fuzzy")
    assert r["status"] == "rejected" and r["message"] == "radius: must be > 0, got inf"
    r = worker.run("episode", "static-simple", {"max_steps": 10**400}, "fuzzy")
    assert r["status"] == "rejected" and r["message"].startswith("max_steps: must be in [1, 1e8]")
    j = paper_controller(1).to_dict()
    j["rules"][0]["weight"] = 10**400
    r = worker.run("fis_json", json.dumps(j))
    assert r["status"] == "rejected" and r["message"] == "rule 1: weight must be finite, got inf"
    r = worker.run("minimize", {"fun": "py", "bounds": [(0, 10**400)], "max_iter": 1})
    assert r["status"] == "rejected" and r["message"].startswith("bounds: a value is too large")
    r = worker.run("episode", "static-simple", {"max_steps": 5}, ("apf", {"influence": 10**400}))
    assert r["status"] == "rejected" and r["message"].startswith("influence: must be > 0")


def test_regression_thread_counts_libgomp_cannot_create(worker):
    # libgomp ends the process ("Thread creation failed") when it cannot create a team: thread
    # counts are bounded (1024) before they reach OpenMP; 10**20 was nanobind's TypeError.
    from iaofc import optim
    X = np.full((100, 6), 0.5)
    for n in (10**6, 10**20):
        with pytest.raises(ValueError, match=r"threads must be in \[0, 1024\]"):
            paper_controller(1).evaluate(X, threads=n)
        with pytest.raises(ValueError, match=r"set_num_threads: n must be in \[1, 1024\]"):
            optim.set_num_threads(n)
        r = worker.run("batch", [0, 1], n)
        assert r["status"] == "rejected" and r["message"].startswith("threads: expected an int in [1, 1024]")


def test_regression_polygon_vertex_count_is_bounded(worker):
    d = json.loads(json.dumps(_MAP_DICTS[0]))
    d["obstacles"].append({"type": "polygon", "points": _circle_points(200000, r=200)})
    r = worker.run("episode", d, {"max_steps": 5}, "fuzzy")
    idx = len(d["obstacles"]) - 1
    assert r["status"] == "rejected"
    assert r["message"] == f"obstacles[{idx}].points: has 200000 points, at most 1000 are allowed"


def test_regression_optimizer_settings(worker):
    from iaofc import optim
    # Bounds of +-1e308 have an infinite width: the candidates were NaN and the objective blamed.
    with pytest.raises(ValueError, match=r"bounds: dimension 0: upper - lower overflows"):
        optim.minimize(lambda x: float(x @ x), bounds=[(-1e308, 1e308)] * 2, max_iter=2)
    # Values beyond a C int were nanobind's "incompatible function arguments" TypeError.
    with pytest.raises(ValueError, match=r"max_iter must be <= 2147483647"):
        optim.minimize(lambda x: float(x @ x), bounds=[(-1, 1)], max_iter=10**12)
    with pytest.raises(ValueError, match=r"max_iter must be in \[0, 1000000000\]"):
        optim.minimize(lambda x: float(x @ x), bounds=[(-1, 1)], max_iter=2**31 - 1)
    with pytest.raises(ValueError, match=r"pop_size must be in \[1, 1000000\]"):
        optim.minimize(lambda x: float(x @ x), bounds=[(-1, 1)], pop_size=10**7)
    with pytest.raises(ValueError, match=r"seed must be <= "):
        optim.minimize(lambda x: float(x @ x), bounds=[(-1, 1)], seed=2**64)
    r = worker.run("minimize", {"fun": "F1", "pop_size": 10**6, "dim": 200, "max_iter": 1})
    assert r["status"] == "rejected" and "pop_size x dimension" in r["message"]
