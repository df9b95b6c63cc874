"""The native shape table (iaofc.fuzzy.SHAPE_INFO) against MATLAB's documented shapes written out
here, and the read-only native views of variables, terms and rules."""
from __future__ import annotations

import pytest

import iaofc.fuzzy as fz
from iaofc._core import fuzzy as native
from iaofc.tuning import ParameterSpace

# MATLAB's help pages: parameter names in order, and whether they must be sorted.
MATLAB = {
    "gaussmf": (["sigma", "c"], False), "gauss2mf": (["sigma1", "c1", "sigma2", "c2"], False),
    "gbellmf": (["a", "b", "c"], False), "trimf": (["a", "b", "c"], True),
    "trapmf": (["a", "b", "c", "d"], True), "sigmf": (["a", "c"], False),
    "dsigmf": (["a1", "c1", "a2", "c2"], False), "psigmf": (["a1", "c1", "a2", "c2"], False),
    "smf": (["a", "b"], True), "zmf": (["a", "b"], True), "pimf": (["a", "b", "c", "d"], True),
    "linsmf": (["a", "b"], True), "linzmf": (["a", "b"], True), "constant": (["c"], False),
}


def test_shape_info_matches_matlab():
    assert list(fz.SHAPE_INFO) == [*MATLAB, "linear"]
    for name, (params, ordered) in MATLAB.items():
        s = fz.SHAPE_INFO[name]
        assert s.name == name and s.param_names == params and s.num_params == len(params)
        assert s.ordered_feet == (len(params) if ordered else 0)
        assert len(s.roles) == len(params)
        assert set(s.roles) <= {"position", "width", "exponent", "slope"}
        assert s.sugeno == (name == "constant")
        assert s.default_lag == (0.0 if name == "constant" else 0.2)
    lin = fz.SHAPE_INFO["linear"]
    assert lin.num_params is None and lin.param_names == [] and lin.sugeno and lin.default_lag == 0.0
    assert fz.SHAPES == {n: (None if n == "linear" else len(MATLAB[n][0])) for n in fz.SHAPE_INFO}
    assert fz.SHAPE_INFO["gbellmf"].roles == ["width", "exponent", "position"]
    assert fz.SHAPE_INFO["sigmf"].roles == ["slope", "position"]


@pytest.mark.parametrize("shape, params", [("gaussmf", [0.1, 0.5]), ("trimf", [0, 0.5, 1]),
                                           ("gbellmf", [0.2, 2, 0.5]), ("sigmf", [10, 0.5])])
def test_default_lag_and_tuned_names_come_from_the_table(shape, params):
    fis = fz.FuzzySystem("t")
    fis.add_input("x", (0, 1))
    fis.add_mf("x", "A", shape, params)
    fis.add_output("y", (0, 1))
    fis.add_mf("y", "B", "trimf", [0, 0.5, 1])
    fis.add_rule([1], [1])
    assert fis.variable("x").mfs[0].lag == (0.2, 0.2)          # MATLAB's default lower MF
    assert fis.to_type1().variable("x").mfs[0].lag == (0.0, 0.0)
    names = ParameterSpace(fis, tune="x.*", split_lag=True).names
    assert names == [f"x.A.{p}" for p in MATLAB[shape][0]] + ["x.A.scale", "x.A.lag_left", "x.A.lag_right"]
    # the .fis reader gives a type-2 MF line without lower groups the same default
    text = fis.to_fis().replace(",[1],[0.2 0.2]", "")
    assert "[1],[0.2" not in text
    assert fz.parse_fis(text).variable("x").mfs[0].lag == (0.2, 0.2)


def test_sugeno_terms_get_no_default_lag():
    fis = fz.FuzzySystem("s", type="sugeno")
    fis.add_input("x", (0, 1))
    fis.add_mf("x", "A", "gaussmf", [0.1, 0.5])
    fis.add_output("z", (0, 1))
    fis.add_mf("z", "C", "constant", [0.3])
    fis.add_mf("z", "L", "linear", [1.0, 0.0])
    assert fis.variable("x").mfs[0].lag == (0.2, 0.2)
    assert [m.lag for m in fis.variable("z").mfs] == [(0.0, 0.0), (0.0, 0.0)]


def test_native_variables_terms_and_rules_are_read_only_copies():
    fis = fz.paper_controller(1)
    v = fis.native.variable("input", 0)
    assert isinstance(v, native.Variable)
    assert (v.name, v.min, v.max) == ("DistanceFront", 0.0, 1.0)
    t = v.terms[0]
    assert isinstance(t, native.Term) and t.name == "Low"
    assert (t.mf.shape, tuple(t.mf.params), t.mf.scale, (t.mf.lag_left, t.mf.lag_right)) == \
        (lambda m: (m.shape, m.params, m.scale, m.lag))(fis.variable("DistanceFront").mfs[0])
    assert fis.native.variable_name("output", 0) == "Steer"
    rules = fis.native.rules()
    assert len(rules) == 25 and isinstance(rules[0], native.Rule)
    assert (rules[0].antecedents, rules[0].consequents, rules[0].weight, rules[0].connective) == \
        ([0, 1, 0, 0, 0, 0], [5], 1.0, 1)
    for obj, attr, value in [(v, "name", "X"), (v, "min", 3.0), (t, "name", "X"), (t.mf, "scale", 0.5),
                             (rules[0], "weight", 0.5), (rules[0], "connective", 2)]:
        with pytest.raises(AttributeError):
            setattr(obj, attr, value)
    # a copy: changing the system afterwards does not change the views
    fis.set_mf("DistanceFront", "Low", [0.05, 0.0])
    assert t.mf.params[0] != 0.05 and fis.variable("DistanceFront").mfs[0].params[0] == 0.05
