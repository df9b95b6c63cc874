"""MATLAB .fis compatibility: every format feature MathWorks' and Octave's example files use,
written in the test, read by iaofc and checked against an independent numpy evaluator of
MATLAB's type-1 inference (fis.c's definitions) to 1e-9 of the output range; write_fis round
trips, read back by iaofc and by a minimal MATLAB-format reader written here."""
import re

import numpy as np
import pytest

from iaofc.fuzzy import FuzzySystem, parse_fis, read_fis

# ----------------------------------------------------------------------------- reference


def smf(x, a, b):
    if a >= b:
        return (x >= (a + b) / 2).astype(float)
    m = (a + b) / 2
    return np.select([x <= a, x <= m, x <= b], [0.0, 2 * ((x - a) / (b - a)) ** 2,
                                                1 - 2 * ((x - b) / (b - a)) ** 2], 1.0)


def zmf(x, a, b):
    if a >= b:
        return (x <= (a + b) / 2).astype(float)
    m = (a + b) / 2
    return np.select([x <= a, x <= m, x <= b], [1.0, 1 - 2 * ((x - a) / (b - a)) ** 2,
                                                2 * ((b - x) / (b - a)) ** 2], 0.0)


def mf(shape, p, x):
    x = np.asarray(x, dtype=float)
    if shape == "gaussmf":
        return np.exp(-((x - p[1]) ** 2) / (2 * p[0] ** 2))
    if shape == "trimf":
        a, b, c = p
        left = np.where(b > a, (x - a) / (b - a + (b == a)), 1.0)
        right = np.where(c > b, (c - x) / (c - b + (c == b)), 1.0)
        return np.clip(np.minimum(np.where(x < b, left, 1.0), np.where(x > b, right, 1.0)), 0, 1)
    if shape == "trapmf":
        a, b, c, d = p
        with np.errstate(all="ignore"):
            y1 = np.where(x < b, np.where(x <= a, 0.0, (x - a) / (b - a)), 1.0)
            y2 = np.where(x > c, np.where(x >= d, 0.0, (d - x) / (d - c)), 1.0)
        return np.minimum(y1, y2)
    if shape == "smf":
        return smf(x, *p)
    if shape == "zmf":
        return zmf(x, *p)
    if shape == "pimf":
        return smf(x, p[0], p[1]) * zmf(x, p[2], p[3])
    if shape == "sigmf":
        return 1 / (1 + np.exp(-p[0] * (x - p[1])))
    raise AssertionError(shape)


OPS = {"min": np.minimum, "prod": np.multiply, "max": np.maximum, "probor": lambda a, b: a + b - a * b,
       "sum": np.add, "algebraic_product": np.multiply, "algebraic_sum": lambda a, b: a + b - a * b}


def evaluate(spec, x):
    """MATLAB's type-1 evaluation of one input vector (fis.c): a don't-care antecedent is 1
    under AND and 0 under OR, so an all-don't-care AND rule fires at its weight."""
    fire = []
    for ants, _, w, conn in spec["rules"]:
        op = OPS[spec["and"] if conn == 1 else spec["or"]]
        vals = []
        for i, a in enumerate(ants):
            if a == 0:
                vals.append(1.0 if conn == 1 else 0.0)
            else:
                _, shape, p = spec["inputs"][i][2][abs(a) - 1]
                u = float(mf(shape, p, x[i]))
                vals.append(u if a > 0 else 1 - u)
        f = vals[0]
        for v in vals[1:]:
            f = op(f, v)
        fire.append(w * f)
    fire = np.array(fire)
    name, (lo, hi), terms = spec["outputs"][0]
    if spec["type"] == "sugeno":
        z = np.array([terms[c[0] - 1][2][0] if terms[c[0] - 1][1] == "constant"
                      else np.dot(terms[c[0] - 1][2][:-1], x) + terms[c[0] - 1][2][-1]
                      for _, c, _, _ in spec["rules"]])
        if fire.sum() == 0:
            return (lo + hi) / 2
        return float(fire @ z) if spec["defuzz"] == "wtsum" else float(fire @ z / fire.sum())
    n = 101
    y = np.linspace(lo, hi, n)
    agg = None
    for (_, c, _, _), f in zip(spec["rules"], fire):
        _, shape, p = terms[abs(c[0]) - 1]
        m = mf(shape, p, y)
        m = m if c[0] > 0 else 1 - m
        out = OPS[spec["imp"]](np.full(n, f), m)
        agg = out if agg is None else OPS[spec["agg"]](agg, out)
    if agg.sum() == 0:
        return (lo + hi) / 2
    d = spec["defuzz"]
    if d == "centroid":
        return float(agg @ y / agg.sum())
    if d == "bisector":
        return float(y[np.argmax(np.cumsum(agg) >= agg.sum() / 2)])
    top = np.flatnonzero(agg == agg.max())
    if d == "mom":
        return float(lo + (hi - lo) * top.mean() / (n - 1))
    mags = np.abs(y[top])
    return float(y[top[np.argmin(mags) if d == "som" else np.argmax(mags)]])


# ----------------------------------------------------------------------------- .fis text


def fmt_params(p, pad=0, sep=" "):
    vals = [repr(float(v)) if not isinstance(v, str) else v for v in p] + ["0"] * pad
    return "[" + sep.join(vals) + "]"


def fis_text(spec, *, pad_to=None, sep=" ", extra_system="", name_of=None, newline="\n"):
    """MATLAB's .fis text for spec; pad_to pads parameter lists with zeros as older MATLAB
    versions did; params given as strings (expressions) are written as they are."""
    lines = ["[System]", f"Name='{spec['name']}'", f"Type='{spec['type']}'", "Version=2.0",
             f"NumInputs={len(spec['inputs'])}", "NumOutputs=1", f"NumRules={len(spec['rules'])}",
             f"AndMethod='{spec['and']}'", f"OrMethod='{spec['or']}'", f"ImpMethod='{spec['imp']}'",
             f"AggMethod='{spec['agg']}'", f"DefuzzMethod='{spec['defuzz']}'"] + extra_system.splitlines()
    for kind, vs in (("Input", spec["inputs"]), ("Output", spec["outputs"])):
        for k, (name, rng, terms) in enumerate(vs, 1):
            lines += ["", f"[{kind}{k}]", f"Name='{name}'",
                      "Range=" + (spec.get("range_text", {}).get(name) or fmt_params(rng, sep=sep)),
                      f"NumMFs={len(terms)}"]
            for j, (t, shape, p) in enumerate(terms, 1):
                pad = max(0, pad_to - len(p)) if pad_to else 0
                lines.append(f"MF{j}='{t}':'{shape}',{fmt_params(p, pad, sep)}")
    lines += ["", "[Rules]"]
    for ants, cons, w, conn in spec["rules"]:
        lines.append(" ".join(map(str, ants)) + ", " + " ".join(map(str, cons)) + f" ({w}) : {conn}")
    return newline.join(lines) + newline


def tipper(**kw):
    s = {"name": "tipper", "type": "mamdani", "and": "min", "or": "max", "imp": "min", "agg": "max",
         "defuzz": "centroid",
         "inputs": [("service", (0, 10), [("poor", "gaussmf", [1.5, 0]), ("good", "gaussmf", [1.5, 5]),
                                          ("excellent", "gaussmf", [1.5, 10])]),
                    ("food", (0, 10), [("rancid", "trapmf", [0, 0, 1, 3]),
                                       ("delicious", "trapmf", [7, 9, 10, 10])])],
         "outputs": [("tip", (0, 30), [("cheap", "trimf", [0, 5, 10]), ("average", "trimf", [10, 15, 20]),
                                       ("generous", "trimf", [20, 25, 30])])],
         "rules": [([1, 1], [1], 1, 2), ([2, 0], [2], 1, 1), ([3, 2], [3], 1, 2)]}
    s.update(kw)
    return s


def grid_inputs(spec, n=9):
    axes = [np.linspace(lo, hi, n) for _, (lo, hi), _ in spec["inputs"]]
    return np.array(np.meshgrid(*axes)).reshape(len(axes), -1).T


def check(spec, fis, X=None):
    """iaofc matches the numpy evaluator to 1e-9 of the output range, and so does the
    system written by write_fis and read back (by iaofc and by the minimal reader)."""
    X = grid_inputs(spec) if X is None else X
    lo, hi = spec["outputs"][0][1]
    tol = 1e-9 * max(hi - lo, 1.0)
    want = np.array([evaluate(spec, x) for x in X])
    got = fis.evaluate(X)
    np.testing.assert_allclose(got, want, rtol=0, atol=tol)
    text = fis.to_fis()
    back = parse_fis(text)
    np.testing.assert_array_equal(back.evaluate(X), got)  # iaofc reads its own file exactly
    mini = matlab_format_reader(text)
    np.testing.assert_allclose([evaluate(mini, x) for x in X], want, rtol=0, atol=tol)
    return got


def matlab_format_reader(text):
    """A minimal reader of MATLAB's .fis format (plain numbers only, as MATLAB writes them):
    checks that what iaofc writes is in that format and means the same system."""
    sec, spec, var = None, {"inputs": [], "outputs": [], "rules": []}, None
    keys = {"Name": "name", "Type": "type", "AndMethod": "and", "OrMethod": "or", "ImpMethod": "imp",
            "AggMethod": "agg", "DefuzzMethod": "defuzz"}
    for line in text.splitlines():
        line = line.strip()
        if not line:
            continue
        if line.startswith("["):
            sec = line[1:-1]
            if sec.startswith(("Input", "Output")):
                var = [None, None, []]
                spec["inputs" if sec.startswith("Input") else "outputs"].append(var)
            continue
        if sec == "Rules":
            m = re.fullmatch(r"([-\d ]+),([-\d ]+)\(([\d.e+-]+)\) : (\d)", line)
            assert m, line
            spec["rules"].append(([int(v) for v in m[1].split()], [int(v) for v in m[2].split()],
                                  float(m[3]), int(m[4])))
            continue
        key, value = line.split("=", 1)
        if sec == "System":
            if key in keys:
                spec[keys[key]] = value.strip("'")
            else:
                assert key in ("Version", "NumInputs", "NumOutputs", "NumRules"), key  # MATLAB's keys only
        elif key == "Name":
            var[0] = value.strip("'")
        elif key == "Range":
            var[1] = tuple(float(v) for v in value.strip("[]").split())
        elif key.startswith("MF"):
            m = re.fullmatch(r"'([^']*)':'(\w+)',\[([^\]]*)\]", value)
            assert m, value
            var[2].append((m[1], m[2], [float(v) for v in m[3].split()]))
        else:
            assert key == "NumMFs", key
    spec["type"] = spec["type"].replace("type2", "")
    return spec


# ----------------------------------------------------------------------------- tests


def test_tipper_matches_matlab_documented_value():
    spec = tipper()
    fis = parse_fis(fis_text(spec))
    assert abs(fis.evaluate([1, 2]) - 5.5586) < 5e-5  # MATLAB's documented tipper output
    check(spec, fis)


def test_zero_padded_parameter_lists(tmp_path):
    # Older MATLAB versions pad every MF's parameters with zeros to the longest list.
    spec = tipper()
    text = fis_text(spec, pad_to=4)
    assert "MF1='poor':'gaussmf',[1.5 0.0 0 0]" in text and "'trimf',[0.0 5.0 10.0 0]" in text
    p = tmp_path / "tipper_old.fis"
    p.write_text(text)
    fis = read_fis(p)
    assert fis.variable("service").mfs[0].params == (1.5, 0.0)
    check(spec, fis)
    # Anything but zeros after the shape's count is refused, naming the line.
    bad = text.replace("'trimf',[0.0 5.0 10.0 0]", "'trimf',[0.0 5.0 10.0 1]")
    line = bad.splitlines().index("MF1='cheap':'trimf',[0.0 5.0 10.0 1]") + 1
    with pytest.raises(ValueError, match=rf"tipper_bad.fis, line {line}: output 'tip', MF 'cheap': "
                                         r"trimf takes 3 parameters, got 4 .*zero padding"):
        (tmp_path / "tipper_bad.fis").write_text(bad)
        read_fis(tmp_path / "tipper_bad.fis")


def test_bracket_expressions_and_commas():
    spec = tipper(inputs=[("angle", (-np.pi / 4, np.pi / 4),
                           [("neg", "trimf", [-np.pi / 4, -np.pi / 8, 0]), ("pos", "trimf", [0, np.pi / 8, np.pi / 4])]),
                          ("food", (0, 10), [("rancid", "trapmf", [0, 0, 1, 3]),
                                             ("delicious", "trapmf", [7, 9, 10, 10])])],
                  rules=[([1, 1], [1], 1, 2), ([2, 0], [2], 1, 1), ([-1, 2], [3], 0.5, 1)])
    text = fis_text(spec, sep=",")  # commas as separators
    text = text.replace(f"Range=[{-np.pi / 4!r},{np.pi / 4!r}]", "Range=[-pi/4 pi/4]")
    text = text.replace(f"[{-np.pi / 4!r},{-np.pi / 8!r},0.0]", "[-pi/4, -pi / 8 ,0]")
    text = text.replace(f"[0.0,{np.pi / 8!r},{np.pi / 4!r}]", "[0 (pi/4)/2 2*pi/8]")
    assert "Range=[-pi/4 pi/4]" in text and "(pi/4)/2" in text and "[0.0,0.0,1.0,3.0]" in text
    fis = parse_fis(text)
    assert fis.variable("angle").range == (-np.pi / 4, np.pi / 4)
    assert fis.variable("angle").mfs[0].params == (-np.pi / 4, -np.pi / 8, 0.0)
    check(spec, fis)
    # MATLAB's reading of signs: "[1 -2]" two numbers, "[1 - 2]" and "[1-2]" one.
    base = fis_text(tipper())
    for written, want in (("[1.5 -2]", (1.5, -2.0)), ("[1.5 - 2]", None), ("[1.5-2]", None),
                          ("[2 - 1e-1, 5]", (1.9, 5.0)), ("[1.5e0,5]", (1.5, 5.0)),
                          ("[3-1.5 +5]", (1.5, 5.0)), ("[-(-1.5) 5.]", (1.5, 5.0))):
        t = base.replace("MF2='good':'gaussmf',[1.5 5.0]", f"MF2='good':'gaussmf',{written}")
        if want is None:
            with pytest.raises(ValueError, match="gaussmf takes 2 parameters, got 1"):
                parse_fis(t)
        else:
            assert parse_fis(t).variable("service").mfs[1].params == pytest.approx(want, abs=1e-15)
    # Deep nesting is refused and long sign runs are read without recursion (fuzzed files).
    deep = base.replace("[1.5 5.0]", "[1.5 " + "(" * 100 + "5" + ")" * 100 + "]")
    with pytest.raises(ValueError, match="parentheses nested deeper than 32"):
        parse_fis(deep)
    signs = parse_fis(base.replace("[1.5 5.0]", "[1.5 " + "-" * 100000 + "5]"))
    assert signs.variable("service").mfs[1].params == (1.5, 5.0)
    line = base.splitlines().index("MF2='good':'gaussmf',[1.5 5.0]") + 1
    for written, what in (("[1.5 x]", "got 'x'"), ("[1.5 1/0]", "got '1/0'"), ("[1.5 2pi]", "got '2pi'"),
                          ("[1.5 exp(1)]", "got 'exp'"), ("[1.5 (2]", "expected '\\)'"),
                          ("[1.5 5;]", "got ';'"), ("[1.5,,5]", "got ','")):
        with pytest.raises(ValueError, match=rf"^line {line}: .*{what}"):
            parse_fis(base.replace("MF2='good':'gaussmf',[1.5 5.0]", f"MF2='good':'gaussmf',{written}"))


@pytest.mark.parametrize("newline", ["\r\n", "\r"])
def test_bom_and_line_endings(tmp_path, newline):
    spec = tipper()
    p = tmp_path / "t.fis"
    p.write_bytes(b"\xef\xbb\xbf" + fis_text(spec, newline=newline).encode())
    check(spec, read_fis(p))
    # Line numbers still count CR-only lines.
    bad = fis_text(spec, newline=newline).replace("[1.5 5.0]", "[-1.5 5.0]")
    p.write_bytes(b"\xef\xbb\xbf" + bad.encode())
    with pytest.raises(ValueError, match=r"t.fis, line 19: input 'service', MF 'good': sigma"):
        read_fis(p)


def test_duplicate_mf_names_and_repeated_keys():
    spec = tipper(outputs=[("tip", (0, 30), [("cheap", "trimf", [0, 5, 10]), ("ok", "trimf", [10, 15, 20]),
                                             ("ok", "trimf", [20, 25, 30])])])
    text = fis_text(spec)
    # A key repeated in a section: the last one wins (MATLAB's reading). MF lines are not keys:
    # they are read in order (test_mf_lines_are_read_in_order).
    text = text.replace("AndMethod='min'", "AndMethod='prod'\nAndMethod='min'")
    text = text.replace("Name='food'", "Name='drink'\nName='food'")
    fis = parse_fis(text)
    assert fis.and_method == "min" and fis.input_names == ["service", "food"]
    assert [m.name for m in fis.variable("tip").mfs] == ["cheap", "ok", "ok"]
    got = check(spec, fis)
    # JSON / pickling keep the duplicates.
    again = FuzzySystem.from_json(fis.to_json())
    np.testing.assert_array_equal(again.evaluate(grid_inputs(spec)), got)
    # By name the first 'ok' is meant (documented); adding a duplicate needs the flag.
    with pytest.raises(ValueError, match="already exists"):
        fis.add_mf("tip", "ok", "trimf", [0, 1, 2])
    fis.add_mf("tip", "ok", "trimf", [0, 1, 2], allow_duplicate_name=True)
    assert fis.variable("tip").index("ok") == 1


def slcp1_like_text():
    """A cart-pole-like file in the pattern of MathWorks' slcp1.fis: its third MF line of an
    input is labelled MF2= again (written here, not copied)."""
    spec = tipper(name="cartpole", inputs=[
        ("angle", (-0.3, 0.3), [("neg", "trimf", [-0.6, -0.3, 0.0]), ("zero", "trimf", [-0.3, 0.0, 0.3]),
                                ("pos", "trimf", [0.0, 0.3, 0.6])]),
        ("rate", (-1, 1), [("left", "trapmf", [-2, -1, -0.5, 0.5]), ("right", "trapmf", [-0.5, 0.5, 1, 2])])],
        outputs=[("force", (-10, 10), [("push_l", "trimf", [-20, -10, 0]), ("none", "trimf", [-10, 0, 10]),
                                       ("push_r", "trimf", [0, 10, 20])])])
    text = fis_text(spec)
    good = "MF3='pos':'trimf',[0.0 0.3 0.6]"
    assert good in text
    return spec, text, text.replace(good, "MF2='pos':'trimf',[0.0 0.3 0.6]")


def test_mf_lines_are_read_in_order(tmp_path):
    import warnings

    spec, plain, relabelled = slcp1_like_text()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a file whose labels agree: no warning
        parse_fis(plain)
    line = relabelled.splitlines().index("MF2='pos':'trimf',[0.0 0.3 0.6]") + 1
    with pytest.warns(UserWarning, match=rf"line {line}: input 'angle': MF line 3 is labelled MF2"):
        fis = parse_fis(relabelled)
    assert [m.name for m in fis.variable("angle").mfs] == ["neg", "zero", "pos"]
    check(spec, fis)  # the third line is MF 3, as MATLAB reads it
    p = tmp_path / "cartpole.fis"
    p.write_bytes(b"\xef\xbb\xbf" + relabelled.replace("\n", "\r\n").encode())
    with pytest.warns(UserWarning, match=rf"cartpole\.fis, line {line}: input 'angle'"):
        np.testing.assert_array_equal(read_fis(p).evaluate(grid_inputs(spec)), fis.evaluate(grid_inputs(spec)))
    # labels out of order are read in file order too, each disagreeing line named
    swapped = plain.replace("MF1='neg'", "MF9='neg'").replace("MF1='push_l'", "MF5='push_l'")
    with pytest.warns(UserWarning) as got:
        fis2 = parse_fis(swapped)
    msg = str(got[0].message)
    assert "input 'angle': MF line 1 is labelled MF9" in msg and "output 'force': MF line 1 is labelled MF5" in msg
    check(spec, fis2)
    # the count is still NumMFs'
    with pytest.raises(ValueError, match="NumMFs=3 but 4 MF lines follow"):
        parse_fis(relabelled.replace("MF2='pos'", "MF4='extra':'trimf',[0 0.1 0.2]\nMF2='pos'"))


def test_all_dont_care_rules_fire_at_their_weight():
    # fis.c: a don't-care antecedent is 1 under AND (so the rule fires at its weight) and 0
    # under OR (it never fires). MATLAB's tipper plus "0 0, 2 (1) : 1".
    spec = tipper()
    spec["rules"] = spec["rules"] + [([0, 0], [2], 1, 1)]
    fis = parse_fis(fis_text(spec))
    got = check(spec, fis)
    plain = parse_fis(fis_text(tipper())).evaluate(grid_inputs(spec))
    assert np.max(np.abs(got - plain)) > 1.0  # the rule changes the result
    tr = fis.trace([1, 2])
    assert tr.firing_upper[3] == 1.0 and tr.firing_lower[3] == 1.0
    for weight in (0.5,):
        s2 = tipper()
        s2["rules"] = s2["rules"] + [([0, 0], [2], weight, 1), ([0, 0], [3], 1, 2)]
        f2 = parse_fis(fis_text(s2))
        check(s2, f2)
        t2 = f2.trace([1, 2])
        assert t2.firing_upper[3] == weight and t2.firing_upper[4] == 0.0  # OR: empty max
    # The same in the prod/probor (generic) path and in a type-2 system.
    s3 = tipper(**{"and": "prod", "or": "probor"})
    s3["rules"] = s3["rules"] + [([0, 0], [2], 0.7, 1)]
    check(s3, parse_fis(fis_text(s3)))
    t2 = parse_fis(fis_text(spec).replace("Type='mamdani'", "Type='mamdanitype2'"))
    assert t2.trace([1, 2]).firing_lower[3] == 1.0


def test_sugeno_point_range_and_both_methods():
    for defuzz in ("wtaver", "wtsum"):
        spec = {"name": "sug", "type": "sugeno", "and": "prod", "or": "probor", "imp": "prod", "agg": "sum",
                "defuzz": defuzz,
                "inputs": [("x", (0, 1), [("lo", "zmf", [0.2, 0.7]), ("hi", "smf", [0.3, 0.8])]),
                           ("w", (-1, 1), [("mid", "pimf", [-1, -0.2, 0.2, 1]), ("pos", "sigmf", [6, 0.3])])],
                "outputs": [("z", (0, 0), [("a", "constant", [2.0]), ("b", "constant", [-1.0]),
                                           ("c", "linear", [1.5, -0.5, 0.25])])],
                "rules": [([1, 1], [1], 1, 1), ([2, 0], [2], 0.8, 1), ([2, 2], [3], 1, 2), ([-1, 2], [1], 0.3, 1)]}
        fis = parse_fis(fis_text(spec))
        assert fis.variable("z").range == (0.0, 0.0) and fis.defuzz_method == defuzz
        check(spec, fis, X=grid_inputs(spec, 13))
    # A Mamdani output (or any input) still needs min < max.
    t = fis_text(tipper())
    line = t.splitlines().index("Range=[0.0 30.0]") + 1
    with pytest.raises(ValueError, match=rf"line {line}: output 'tip': range must be finite with min < max"):
        parse_fis(t.replace("Range=[0.0 30.0]", "Range=[0 0]"))
    with pytest.raises(ValueError, match="type-1 systems only"):
        parse_fis(fis_text(spec).replace("Type='sugeno'", "Type='sugenotype2'"))


@pytest.mark.parametrize("defuzz", ["centroid", "bisector", "mom", "som", "lom"])
def test_every_mamdani_defuzz_method(defuzz):
    spec = tipper(defuzz=defuzz, outputs=[("tip", (-15, 30), [("cheap", "trapmf", [-15, -10, 0, 10]),
                                                             ("average", "trimf", [10, 15, 20]),
                                                             ("generous", "trapmf", [20, 25, 30, 30])])])
    fis = parse_fis(fis_text(spec))
    assert fis.defuzz_method == defuzz
    check(spec, fis, X=grid_inputs(spec, 15))
    # MATLAB's documented example (x = -10:0.1:10 there): som and lom go by magnitude.
    if defuzz in ("som", "lom"):
        s = tipper(defuzz=defuzz, imp="prod", outputs=[("tip", (-10, 10), [("a", "trapmf", [-10, -8, -2, 2])])],
                   rules=[([0, 0], [1], 0.9, 1)])  # a plateau at 0.9 on [-8, -2]
        f = parse_fis(fis_text(s))
        f.num_points = 201
        assert f.evaluate([5, 5]) == pytest.approx(-2 if defuzz == "som" else -8, abs=1e-12)


def test_defuzz_method_rules():
    fis = parse_fis(fis_text(tipper()))
    for m in ("bisector", "mom", "som", "lom", "centroid"):
        fis.defuzz_method = m
        assert FuzzySystem.from_json(fis.to_json()).defuzz_method == m
    with pytest.raises(ValueError, match="'wtaver' is for Sugeno"):
        fis.defuzz_method = "wtaver"
    t2 = FuzzySystem("t2")
    with pytest.raises(ValueError, match="type-1 systems only"):
        t2.defuzz_method = "mom"
    assert FuzzySystem("s", type="sugeno").defuzz_method == "wtaver"
    # Descriptions written before defuzz_method existed still load.
    d = fis.to_dict()
    del d["defuzz_method"]
    assert FuzzySystem.from_dict(d).defuzz_method == "centroid"


def test_octave_operator_names():
    spec = tipper(**{"and": "algebraic_product", "or": "algebraic_sum", "imp": "algebraic_product",
                     "agg": "algebraic_sum"})
    fis = parse_fis(fis_text(spec))
    assert (fis.and_method, fis.or_method, fis.imp_method, fis.agg_method) == ("prod", "probor", "prod", "probor")
    check(spec, fis)
    with pytest.raises(ValueError, match="line 8: unknown AND method 'einstein_product'"):
        parse_fis(fis_text(spec).replace("algebraic_product'", "einstein_product'", 1))


# ----------------------------------------------------------------------------- encodings, names, paths


def test_non_utf8_text_is_refused_with_file_and_line(tmp_path):
    text = fis_text(tipper())
    p = tmp_path / "u16.fis"
    p.write_text(text, encoding="utf-16")
    with pytest.raises(ValueError, match=r"u16.fis, line 1: the text is UTF-16"):
        read_fis(p)
    p.write_bytes(text.encode("utf-16-le"))  # no byte-order mark: NUL bytes
    with pytest.raises(ValueError, match=r"u16.fis, line 1: NUL byte"):
        read_fis(p)
    latin = text.replace("Name='food'", "Name='caf\xe9'").encode("latin-1")
    p.write_bytes(latin)
    line = text.splitlines().index("Name='food'") + 1
    with pytest.raises(ValueError, match=rf"u16.fis, line {line}: the text is not valid UTF-8 \(byte 0xE9 at column 10\)"):
        read_fis(p)
    # Valid UTF-8 names load and survive repr, to_fis, JSON and pickling.
    p.write_bytes(text.replace("Name='food'", "Name='café'").encode("utf-8"))
    fis = read_fis(p)
    assert "café" in repr(fis) and "café" in fis.to_fis() and fis.input_names == ["service", "café"]
    # An encoded surrogate (CESU/WTF-8) is not UTF-8 either.
    p.write_bytes(text.replace("Name='food'", "Name='f\udc80'").encode("utf-8", "surrogatepass"))
    with pytest.raises(ValueError, match=r"not valid UTF-8 \(byte 0xED"):
        read_fis(p)


def test_nul_in_path_and_lone_surrogates(tmp_path):
    ok = tmp_path / "ok.fis"
    ok.write_text(fis_text(tipper()))
    assert read_fis(ok).num_rules == 3
    with pytest.raises(ValueError, match=r"ok.fis\\x00junk.*NUL"):
        read_fis(str(ok) + "\0junk")
    with pytest.raises(ValueError, match="cannot open .fis file .*missing.fis"):
        read_fis(tmp_path / "missing.fis")
    # A file name that is not UTF-8 (surrogate escapes on POSIX) is read, and named escaped.
    odd = tmp_path / "odd\udcff.fis"
    try:
        odd.write_text(fis_text(tipper()).replace("[1.5 5.0]", "[-1.5 5.0]"))
    except (UnicodeEncodeError, OSError):
        pytest.skip("the file system refuses non-UTF-8 names")
    with pytest.raises(ValueError, match=r"odd\\udcff.fis, line 19"):
        read_fis(odd)
    with pytest.raises(ValueError, match=r"^name 'a\\ud800' is not valid Unicode"):
        FuzzySystem("a\ud800")
    fis = FuzzySystem("x")
    with pytest.raises(ValueError, match="variable name 'in\\\\udc80' is not valid Unicode"):
        fis.add_input("in\udc80", (0, 1))
    fis.add_input("in", (0, 1))
    with pytest.raises(ValueError, match="input 'in': MF name 'lo\\\\ud834' is not valid"):
        fis.add_mf("in", "lo\ud834", "gaussmf", [0.1, 0])
    with pytest.raises(ValueError, match="variable name .* is not valid Unicode"):
        fis.add_mf("in\ud834", "lo", "gaussmf", [0.1, 0])
    with pytest.raises(ValueError, match="and_method .* is not valid Unicode"):
        fis.and_method = "min\ud800"
    with pytest.raises(ValueError, match="line 2: the text is not valid Unicode"):
        parse_fis("[System]\nName='\ud800'\n")


def test_tiny_output_range_stays_inside_and_ordered():
    # An output range a few ulps wide: rounding used to put results outside it and y_l > y_r.
    rng = np.random.default_rng(4)
    lo = 1.0
    for ulps in (1, 2, 4, 16):
        hi = lo + ulps * np.spacing(lo)
        fis = FuzzySystem("tiny")
        fis.add_input("x", (0, 1))
        for k in range(4):
            fis.add_mf("x", f"m{k}", "gaussmf", [0.2, k / 3], scale=0.8, lag=0.3)
        fis.add_output("y", (lo, hi))
        mid = (lo + hi) / 2
        for k in range(4):
            fis.add_mf("y", f"o{k}", "gaussmf", [(hi - lo) / 4, lo + (hi - lo) * k / 3], lag=0.2)
        for k in range(4):
            fis.add_rule([k + 1], [4 - k])
        X = rng.uniform(0, 1, (2000, 1))
        for method in ("karnikmendel", "ekm", "iasc", "eiasc", "exact", "nietan"):
            y, yl, yr = fis.evaluate(X, interval=True, method=method)
            assert np.all(yl <= yr), method
            assert np.all((yl >= lo) & (yr <= hi) & (y >= lo) & (y <= hi)), method
        assert abs(fis.evaluate([0.5]) - mid) <= (hi - lo)
