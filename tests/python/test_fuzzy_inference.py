"""Inference against an independent numpy implementation; reducers agree; invariants; batches."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from iaofc.fuzzy import FuzzySystem, paper_controller

EXACT = ("karnikmendel", "ekm", "iasc", "eiasc", "exact")


def reference_it2(fis: FuzzySystem, x: np.ndarray, method: str = "exact"):
    """Straightforward IT2 Mamdani (min/max, min implication, max aggregation) for gaussmf,
    sigmf and trimf systems, reduced by scoring every switch point."""
    def umf(mf, v):
        p = mf.params
        if mf.shape == "gaussmf":
            return np.exp(-((v - p[1]) ** 2) / (2 * p[0] ** 2)), (p[1], p[1])
        if mf.shape == "sigmf":
            core = (np.inf, np.inf) if p[0] >= 0 else (-np.inf, -np.inf)
            return 1 / (1 + np.exp(-p[0] * (v - p[1]))), core
        if mf.shape == "trimf":
            a, b, c = p
            return np.maximum(0, np.minimum((v - a) / (b - a), (c - v) / (c - b))), (b, b)
        raise AssertionError(mf.shape)

    def lmf(mf, v):
        u, (cl, cr) = umf(mf, v)
        lam = np.where(v < cl, mf.lag[0], np.where(v > cr, mf.lag[1], mf.lag[0]))
        return mf.scale * np.maximum(0, (u - lam) / (1 - lam)), u

    fl, fu = [], []
    for r in fis.rules:
        lo, up = 1.0, 1.0
        for i, a in enumerate(r.antecedents):
            if a == 0:
                continue
            l, u = lmf(fis.inputs[i].mfs[abs(a) - 1], x[i])
            if a < 0:
                l, u = 1 - u, 1 - l
            lo, up = min(lo, l), min(up, u)
        fl.append(lo * r.weight)
        fu.append(up * r.weight)
    out = fis.outputs[0]
    y = np.linspace(out.range[0], out.range[1], fis.num_points)
    AL, AU = np.zeros_like(y), np.zeros_like(y)
    for r, lo, up in zip(fis.rules, fl, fu):
        c = r.consequents[0]
        if c == 0:
            continue
        l, u = lmf(out.mfs[c - 1], y)
        AL, AU = np.maximum(AL, np.minimum(lo, l)), np.maximum(AU, np.minimum(up, u))
    if not AU.any():
        m = 0.5 * sum(out.range)
        return m, m, np.array(fl), np.array(fu)
    keep = np.nonzero(AU > 0)[0]
    s = slice(keep[0], keep[-1] + 1)
    yy, L, U = y[s], AL[s], AU[s]
    if method == "nietan":
        v = np.sum(yy * (L + U)) / np.sum(L + U)
        return v, v, np.array(fl), np.array(fu)
    if not L.any():
        return yy[0], yy[-1], np.array(fl), np.array(fu)
    best_l, best_r = np.inf, -np.inf
    for k in range(len(yy) + 1):
        tl = np.concatenate([U[:k], L[k:]])
        tr = np.concatenate([L[:k], U[k:]])
        if tl.sum() > 0:
            best_l = min(best_l, np.dot(yy, tl) / tl.sum())
        if tr.sum() > 0:
            best_r = max(best_r, np.dot(yy, tr) / tr.sum())
    return best_l, best_r, np.array(fl), np.array(fu)


def random_inputs(n, seed):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 1, (n, 6))
    X[:, 3:5] = rng.uniform(-1, 1, (n, 2))
    return X


@pytest.mark.parametrize("table", [1, 7])
def test_paper_controller_matches_numpy_reference(table):
    fis = paper_controller(table)
    for x in random_inputs(40, table):
        y, yl, yr = fis.evaluate(x, interval=True)
        rl, rr, fl, fu = reference_it2(fis, x)
        tr = fis.trace(x)
        np.testing.assert_allclose(tr.firing_lower, fl, rtol=1e-12, atol=1e-300)
        np.testing.assert_allclose(tr.firing_upper, fu, rtol=1e-12, atol=1e-300)
        assert yl == pytest.approx(rl, abs=1e-12)
        assert yr == pytest.approx(rr, abs=1e-12)
        assert y == pytest.approx((rl + rr) / 2, abs=1e-12)


@pytest.mark.parametrize("table", [1, 7])
def test_all_exact_reducers_agree(table):
    fis = paper_controller(table)
    X = random_inputs(500, 10 + table)
    _, yl0, yr0 = fis.evaluate(X, interval=True, method="exact")
    for m in EXACT:
        _, yl, yr = fis.evaluate(X, interval=True, method=m)
        np.testing.assert_allclose(yl, yl0, rtol=0, atol=1e-12, err_msg=m)
        np.testing.assert_allclose(yr, yr0, rtol=0, atol=1e-12, err_msg=m)
        assert np.all(yl <= yr + 1e-15)
    # Nie-Tan: the closed form of the reference.
    y = fis.evaluate(X[:20], method="nietan")
    for xi, yi in zip(X[:20], y):
        assert yi == pytest.approx(reference_it2(fis, xi, "nietan")[0], abs=1e-12)


def test_method_is_a_property_and_an_argument():
    fis = paper_controller(1)
    x = [0.3, 0.2, 0.9, 0.1, 0.5, 0.4]
    a = fis.evaluate(x, method="nietan")
    fis.type_reduction = "nietan"
    assert fis.evaluate(x) == a
    fis.type_reduction = "ekm"
    assert fis.evaluate(x) != a
    with pytest.raises(ValueError, match="type-reduction"):
        fis.type_reduction = "median"
    with pytest.raises(ValueError, match="unknown type-reduction method"):
        fis.evaluate(x, method="median")


def tipper(type2=False):
    fis = FuzzySystem("tipper", type2=type2)
    fis.add_input("service", (0, 10))
    fis.add_input("food", (0, 10))
    fis.add_output("tip", (0, 30))
    for n, c in (("poor", 0), ("good", 5), ("excellent", 10)):
        fis.add_mf("service", n, "gaussmf", [1.5, c], lag=0)
    fis.add_mf("food", "rancid", "trapmf", [0, 0, 1, 3], lag=0)
    fis.add_mf("food", "delicious", "trapmf", [7, 9, 10, 10], lag=0)
    for n, p in (("cheap", [0, 5, 10]), ("average", [10, 15, 20]), ("generous", [20, 25, 30])):
        fis.add_mf("tip", n, "trimf", p, lag=0)
    fis.add_rule({"service": "poor", "food": "rancid"}, "cheap", connective="or")
    fis.add_rule({"service": "good"}, "average")
    fis.add_rule({"service": "excellent", "food": "delicious"}, "generous", connective="or")
    return fis


def test_tipper_type1_and_type2_special_case():
    t1 = tipper(False)
    assert not t1.is_type2
    assert t1.evaluate([1, 2]) == pytest.approx(5.5586, abs=5e-5)
    # Discrete centroid over the same 101 points, computed here.
    tr = t1.trace([1, 2])
    g, mu = tr.grid[0], tr.aggregate_upper[0]
    assert t1.evaluate([1, 2]) == pytest.approx(np.dot(g, mu) / mu.sum(), abs=1e-12)
    t2 = tipper(True)
    X = np.random.default_rng(0).uniform(0, 10, (200, 2))
    np.testing.assert_allclose(t2.evaluate(X), t1.evaluate(X), atol=1e-12)
    # The paper's controller made type-1: the discrete centroid of its aggregate.
    p1 = paper_controller(7).to_type1()
    for x in random_inputs(20, 4):
        tr = p1.trace(x)
        g, mu = tr.grid[0], tr.aggregate_upper[0]
        np.testing.assert_array_equal(tr.aggregate_lower[0], mu)
        assert p1.evaluate(x) == pytest.approx(np.dot(g, mu) / mu.sum(), abs=1e-12)


def test_no_rule_fired_and_lower_zero():
    fis = FuzzySystem("nf")
    fis.add_input("x", (0, 10))
    fis.add_output("y", (2, 6))
    fis.add_mf("x", "a", "trimf", [0, 1, 2], lag=0.5)
    fis.add_mf("y", "b", "trimf", [2, 4, 6], lag=0.2)
    fis.add_rule([1], [1])
    assert fis.evaluate([8.0]) == 4.0
    assert fis.no_rule_fired([8.0])
    assert not fis.no_rule_fired([1.0])
    # Membership 0.2 < lag 0.5: lower firing 0, so [y_l, y_r] = ends of the upper support.
    tr = fis.trace([0.2])
    assert tr.firing_lower[0] == 0 and tr.firing_upper[0] == pytest.approx(0.2)
    g, AU = tr.grid[0], tr.aggregate_upper[0]
    assert tr.y_lower[0] == g[AU > 0][0] and tr.y_upper[0] == g[AU > 0][-1]


def two_rule_system(lag, scale):
    fis = FuzzySystem("s")
    fis.add_input("x", (-1, 1))
    fis.add_output("y", (-1, 1))
    fis.add_mf("x", "neg", "gaussmf", [0.4, -0.5], scale=scale, lag=lag)
    fis.add_mf("x", "pos", "gaussmf", [0.4, 0.5], scale=scale, lag=lag)
    fis.add_mf("y", "l", "gaussmf", [0.3, -0.5], scale=scale, lag=lag)
    fis.add_mf("y", "r", "gaussmf", [0.3, 0.5], scale=scale, lag=lag)
    fis.add_rule({"x": "neg"}, {"y": "l"})
    fis.add_rule({"x": "pos"}, {"y": "r"})
    return fis


@settings(max_examples=40, deadline=None, derandomize=True)
@given(lag=st.floats(0, 0.8), extra=st.floats(0, 0.15), scale=st.floats(0.3, 1), shrink=st.floats(0, 0.25),
       x=st.floats(-1, 1))
def test_more_lag_or_less_scale_never_narrows(lag, extra, scale, shrink, x):
    a = two_rule_system(lag, scale)
    b = two_rule_system(lag + extra, max(scale - shrink, 0.05))
    _, al, ar = a.evaluate([x], interval=True)
    _, bl, br = b.evaluate([x], interval=True)
    assert al <= ar
    assert bl <= al + 1e-12 and br >= ar - 1e-12
    # Mirror symmetry of this symmetric system.
    _, ml, mr = a.evaluate([-x], interval=True)
    assert ml == pytest.approx(-ar, abs=1e-12) and mr == pytest.approx(-al, abs=1e-12)


def test_batch_equals_single_and_threads_agree():
    fis = paper_controller(1)
    X = random_inputs(300, 3)
    y, yl, yr = fis.evaluate(X, interval=True)
    y1 = fis.evaluate(X, threads=1)
    np.testing.assert_array_equal(y, y1)
    for i in range(0, 300, 7):
        a, b, c = fis.evaluate(X[i], interval=True)
        assert (a, b, c) == (y[i], yl[i], yr[i])
    assert fis.evaluate(np.empty((0, 6))).shape == (0,)
    # Non-contiguous and integer inputs are accepted (copied once).
    np.testing.assert_array_equal(fis.evaluate(np.asfortranarray(X)), y)
    assert fis.evaluate(np.array([1, 1, 1, 0, 0, 1])) == fis.evaluate([1.0, 1.0, 1.0, 0.0, 0.0, 1.0])


def test_operators_weights_and_not():
    fis = FuzzySystem("ops", and_method="prod", or_method="probor", imp_method="prod", agg_method="sum")
    fis.add_input("a", (0, 1))
    fis.add_input("b", (0, 1))
    fis.add_output("y", (0, 1))
    fis.add_mf("a", "hi", "linsmf", [0, 1], scale=0.8, lag=0.25)
    fis.add_mf("b", "hi", "linsmf", [0, 1], lag=0)
    fis.add_mf("y", "o", "trimf", [0, 0.5, 1], lag=0)
    fis.add_rule({"a": "hi", "b": "hi"}, "o", weight=0.5)
    fis.add_rule({"a": "not hi", "b": "hi"}, "o", connective="or")
    tr = fis.trace([0.6, 0.3])
    u, l = 0.6, 0.8 * (0.6 - 0.25) / 0.75
    np.testing.assert_allclose(tr.firing_upper, [0.5 * u * 0.3, (1 - l) + 0.3 - (1 - l) * 0.3])
    np.testing.assert_allclose(tr.firing_lower, [0.5 * l * 0.3, (1 - u) + 0.3 - (1 - u) * 0.3])
    g = tr.grid[0]
    mf = np.maximum(0, np.minimum(g / 0.5, (1 - g) / 0.5))
    np.testing.assert_allclose(tr.aggregate_upper[0], tr.firing_upper.sum() * mf, atol=1e-14)
    assert fis.rules[1].antecedents == (-1, 1)


def test_sugeno_type2():
    fis = FuzzySystem("sg", type="sugeno")
    fis.add_input("x", (0, 1))
    fis.add_output("z", (-10, 10))
    fis.add_mf("x", "lo", "linzmf", [0, 1], scale=0.8, lag=0.2)
    fis.add_mf("x", "hi", "linsmf", [0, 1], scale=0.8, lag=0.2)
    fis.add_mf("z", "c", "constant", [2])
    fis.add_mf("z", "l", "linear", [3, 1])
    fis.add_rule({"x": "lo"}, "l")
    fis.add_rule({"x": "hi"}, "c")
    _, yl, yr = fis.evaluate([0.7], interval=True)
    ul, ll, uh, lh = 0.3, 0.8 * 0.1 / 0.8, 0.7, 0.8 * 0.5 / 0.8
    assert yl == pytest.approx((2 * uh + 3.1 * ll) / (uh + ll))
    assert yr == pytest.approx((2 * lh + 3.1 * ul) / (lh + ul))
    assert FuzzySystem.from_json(fis.to_json()).evaluate([0.7]) == fis.evaluate([0.7])


def test_large_batches_are_chunked_without_changing_results(monkeypatch):
    import iaofc.fuzzy.inference as inference  # where evaluate() lives

    fis = paper_controller(7)
    X = random_inputs(100, 8)
    ref = fis.evaluate(X, interval=True)
    monkeypatch.setattr(inference, "_CHUNK", 7)
    got = fis.evaluate(X, interval=True)
    for a, b in zip(ref, got):
        np.testing.assert_array_equal(a, b)
