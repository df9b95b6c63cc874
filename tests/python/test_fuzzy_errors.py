"""Every bad input raises ValueError/TypeError with a message naming the item; nothing crashes."""
import numpy as np
import pytest

from iaofc.fuzzy import FuzzySystem, paper_controller


@pytest.fixture
def fis():
    return paper_controller(1)


def test_nan_and_inf_inputs(fis):
    with pytest.raises(ValueError, match="input 'AngleGoal' must be finite, got nan"):
        fis.evaluate([1, 1, 1, np.nan, 0, 0.5])
    X = np.ones((10, 6))
    X[4, 5] = np.inf
    with pytest.raises(ValueError, match="input 'DistanceGoal' must be finite, got inf in row 4"):
        fis.evaluate(X)
    with pytest.raises(ValueError, match="finite"):
        fis.trace([np.nan] * 6)


def test_wrong_shapes_and_dtypes(fis):
    with pytest.raises(ValueError, match="x must have 6 values"):
        fis.evaluate([1, 2, 3])
    with pytest.raises(ValueError, match=r"shape \(N, 6\)"):
        fis.evaluate(np.ones((3, 5)))
    with pytest.raises(ValueError, match="1-D .* or 2-D"):
        fis.evaluate(np.ones((2, 3, 6)))
    with pytest.raises(ValueError, match="1-D"):
        fis.evaluate(1.0)
    with pytest.raises(TypeError, match="real numbers"):
        fis.evaluate(["a"] * 6)
    with pytest.raises(TypeError, match="real numbers"):
        fis.evaluate(np.ones(6, dtype=complex))
    with pytest.raises(TypeError, match="real numbers"):
        fis.evaluate([None] * 6)
    with pytest.raises(ValueError, match="threads must be in"):
        fis.evaluate(np.ones((2, 6)), threads=-1)


def test_invalid_mf_parameters_name_variable_mf_value():
    f = FuzzySystem("e")
    f.add_input("DF", (0, 1))
    with pytest.raises(ValueError, match="input 'DF', MF 'Low': sigma must be > 0, got -0.5"):
        f.add_mf("DF", "Low", "gaussmf", [-0.5, 0])
    with pytest.raises(ValueError, match="input 'DF', MF 'T': trimf parameters must satisfy a <= b <= c"):
        f.add_mf("DF", "T", "trimf", [0, 1, 0.5])
    with pytest.raises(ValueError, match="input 'DF', MF 'Low': gaussmf takes 2 parameters, got 3"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, 0, 1])
    with pytest.raises(ValueError, match="input 'DF', MF 'Low': lower scale must be in \\(0, 1\\], got 0"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, 0], scale=0)
    with pytest.raises(ValueError, match="input 'DF', MF 'Low': lower lag must be in \\[0, 1\\), got 1"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, 0], lag=[0.2, 1.0])
    with pytest.raises(ValueError, match="input 'DF', MF 'Low': parameter 2 must be finite, got nan"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, np.nan])
    with pytest.raises(ValueError, match="unknown MF shape 'gauss'"):
        f.add_mf("DF", "Low", "gauss", [0.1, 0])
    with pytest.raises(TypeError, match="params must be a 1-D sequence"):
        f.add_mf("DF", "Low", "gaussmf", ["a", "b"])
    with pytest.raises(ValueError, match="lag must be one number or"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, 0], lag=[0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="no input or output named 'DX'"):
        f.add_mf("DX", "Low", "gaussmf", [0.1, 0])
    with pytest.raises(ValueError, match="input 'DF': range must be finite with min < max"):
        f.add_input("DG", (1, 0)) if False else FuzzySystem().add_input("DF", (1, 0))
    with pytest.raises(ValueError, match="range must be \\(min, max\\)"):
        f.add_input("DG", 1)
    assert f.inputs[0].mfs == ()  # nothing half-added
    f.add_mf("DF", "Low", "gaussmf", [0.1, 0])
    assert f.inputs[0].mfs[0].lag == (0.2, 0.2)  # type-2 default lag
    with pytest.raises(ValueError, match="a term with this name already exists"):
        f.add_mf("DF", "Low", "gaussmf", [0.1, 0])


def test_set_mf_is_validated_and_atomic(fis):
    with pytest.raises(ValueError, match="output 'Steer', MF 'Left': sigma must be > 0, got -1"):
        fis.set_mf("Steer", "Left", [-1, 0])
    assert fis.variable("Steer").mfs[0].params == (0.0821, -0.24782)
    with pytest.raises(ValueError, match="input 'Turn', MF 'Left': lower scale"):
        fis.set_mf("Turn", "Left", scale=2)
    with pytest.raises(ValueError, match="variable 'Turn' has no MF 'Up'"):
        fis.set_mf("Turn", "Up", [0, 1, 2])
    fis.set_mf("Turn", "Left", [-1.5, -1, -0.5], scale=0.9, lag=[0.1, 0.3])
    assert fis.variable("Turn").mfs[0] .lag == (0.1, 0.3)


def test_rule_errors(fis):
    with pytest.raises(ValueError, match="rule 26: input 'Turn' has 2 MFs, got index 3"):
        fis.add_rule([0, 0, 0, 0, 3, 0], [1])
    with pytest.raises(ValueError, match="rule 26: expected 6 input entries, got 2"):
        fis.add_rule([1, 2], [1])
    with pytest.raises(ValueError, match="rule 26, input 'Turn': variable 'Turn' has no MF 'Up'"):
        fis.add_rule({"Turn": "Up"}, "Left")
    with pytest.raises(ValueError, match="rule 26: no input named 'Spin'"):
        fis.add_rule({"Spin": "Up"}, "Left")
    with pytest.raises(ValueError, match="weight must be in \\[0, 1\\]"):
        fis.add_rule({"Turn": "Left"}, "Left", weight=2)
    with pytest.raises(ValueError, match="connective"):
        fis.add_rule({"Turn": "Left"}, "Left", connective="xor")
    with pytest.raises(TypeError, match="weight must be a real number"):
        fis.add_rule({"Turn": "Left"}, "Left", weight="1")
    assert fis.num_rules == 25
    fis.add_rule({"Turn": "not Left", "DistanceGoal": "High"}, {"Steer": "MoreRight"}, weight=0.5)
    assert fis.rules[-1].antecedents == (0, 0, 0, 0, -1, 3) and fis.rules[-1].weight == 0.5


def test_other_bad_arguments():
    with pytest.raises(ValueError, match="table must be 1 or 7"):
        paper_controller(3)
    with pytest.raises(ValueError, match="system type"):
        FuzzySystem("x", type="tsk")
    with pytest.raises(ValueError, match="unknown AND method"):
        FuzzySystem("x", and_method="avg")
    with pytest.raises(ValueError, match=r"sample points must be in \[2, 1000000\], got 1$"):
        FuzzySystem("x", num_points=1)
    with pytest.raises(TypeError, match="num_points must be an integer"):
        FuzzySystem("x", num_points=10.5)
    f = FuzzySystem("x", type2=False)
    f.add_input("a", (0, 1))
    with pytest.raises(ValueError, match="type-1 system needs scale 1 and lag 0"):
        f.add_mf("a", "m", "gaussmf", [0.1, 0], lag=0.2)
    with pytest.raises(ValueError, match="no outputs"):
        f.evaluate([0.5])
    s = FuzzySystem("s", type="sugeno")
    s.add_input("a", (0, 1))
    s.add_output("z", (0, 1))
    with pytest.raises(ValueError, match="Sugeno outputs take 'constant' or 'linear'"):
        s.add_mf("z", "g", "gaussmf", [0.1, 0])
    with pytest.raises(ValueError, match="linear takes 2 parameters, got 3"):
        s.add_mf("z", "l", "linear", [1, 2, 3])


def test_names_and_ranges():
    with pytest.raises(ValueError, match="system 'a'b': name must not contain quotes"):
        FuzzySystem("a'b")
    f = paper_controller(1)
    with pytest.raises(ValueError, match="must not be empty"):
        f.name = ""
    f.name = "renamed"
    assert "Name='renamed'" in f.to_fis()
    with pytest.raises(ValueError, match="output 'Steer': range must be finite with min < max"):
        f.set_range("Steer", (1, -1))
    x = [1, 1, 1, -0.25, 0, 0.05]
    y0 = f.evaluate(x)
    f.set_range("Steer", (-2, 2))
    assert f.grid("Steer")[0] == -2 and f.grid("Steer")[-1] == 2
    assert f.evaluate(x) != y0
