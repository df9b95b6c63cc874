"""ParameterSpace: decoding is always valid, Table 1 round-trips, selections, Table 7 layout."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from iaofc.fuzzy import paper_controller
from iaofc.tuning import ParameterSpace

T1 = paper_controller(1)
SPACE = ParameterSpace(T1)
D = SPACE.dim


def _mfs(sys):
    from iaofc.tuning import mf_rows
    return mf_rows(sys)


def _check_valid(sys):
    """Independent validity check of every MF (not the engine's own validate())."""
    for r in _mfs(sys):
        p = r["params"]
        assert all(math.isfinite(v) for v in p), r
        assert 0.0 < r["scale"] <= 1.0, r
        assert 0.0 <= r["lag"][0] < 1.0 and 0.0 <= r["lag"][1] < 1.0, r
        if r["shape"] == "gaussmf":
            assert p[0] > 0, r
        if r["shape"] == "trimf":
            assert p[0] <= p[1] <= p[2] and p[0] < p[2], r
        if r["shape"] == "trapmf":
            assert p[0] <= p[1] <= p[2] <= p[3], r
    # And it evaluates to a finite steer on a few inputs.
    X = np.array([[0.2, 0.5, 0.9, -0.3, 0.0, 0.7], [1, 1, 1, 1, 1, 1], [0, 0, 0, -1, -1, 0]], float)
    y, yl, yr = sys.evaluate(X, interval=True)
    assert np.all(np.isfinite(y)) and np.all(yl <= yr + 1e-12)


def test_names_and_bounds():
    names = SPACE.names
    assert len(names) == D == len(set(names))
    assert names[:4] == ["DistanceFront.Low.sigma", "DistanceFront.Low.c",
                         "DistanceFront.Low.scale", "DistanceFront.Low.lag"]
    b = SPACE.bounds
    assert b.shape == (D, 2) and np.all(b[:, 0] < b[:, 1])
    i = names.index("Steer.No.scale")
    assert b[i, 0] > 0 and b[i, 1] == 1.0
    i = names.index("Steer.No.lag")
    assert b[i, 0] == 0 and b[i, 1] < 1.0
    # Counted independently: gauss/sig 2 upper params, trimf 3, plus scale and lag, per MF.
    expected = sum(len(r["params"]) + 2 for r in _mfs(T1))
    assert D == expected


def test_table1_round_trip():
    x = SPACE.encode(T1)
    assert np.all(x >= SPACE.lower) and np.all(x <= SPACE.upper)
    back = SPACE.decode(x)
    assert _mfs(back) == _mfs(T1)
    np.testing.assert_array_equal(SPACE.encode(back), x)
    # Values by name, typed from the paper's Table 1.
    d = SPACE.as_dict(x)
    assert d["DistanceFront.Low.sigma"] == 0.03635
    assert d["Turn.Left.a"] == -1.8 and d["Turn.Left.c"] == -0.795
    assert d["Steer.MoreRight.c"] == 0.646
    assert d["AngleGoal.MoreNegative.a"] == -26
    assert d["Steer.No.scale"] == 1.0 and d["Steer.No.lag"] == 0.2


@settings(max_examples=60, deadline=None)
@given(u=arrays(np.float64, D, elements=st.floats(0, 1)))
def test_decode_in_bounds_is_valid_and_repair_is_identity(u):
    x = SPACE.lower + u * (SPACE.upper - SPACE.lower)
    sys = SPACE.decode(x)
    _check_valid(sys)
    r = SPACE.repair(x)
    assert np.all(r >= SPACE.lower) and np.all(r <= SPACE.upper)
    # Only sorted feet can move: every other value is kept exactly.
    moved = [n for n, a, b in zip(SPACE.names, x, r) if a != b]
    assert all(n.startswith("Turn.") for n in moved), moved


@settings(max_examples=60, deadline=None)
@given(x=arrays(np.float64, D, elements=st.floats(allow_nan=True, allow_infinity=True, width=64)))
def test_decode_anything_is_valid(x):
    sys = SPACE.decode(x)
    _check_valid(sys)
    r = SPACE.repair(x)
    assert np.all(r >= SPACE.lower) and np.all(r <= SPACE.upper)
    # Idempotent: a repaired vector is its own repair.
    np.testing.assert_array_equal(SPACE.repair(r), r)


def test_selection_and_freeze():
    lower = ParameterSpace(T1, tune="lower")
    upper = ParameterSpace(T1, tune="upper")
    assert lower.dim + upper.dim == D
    assert all(n.endswith((".scale", ".lag")) for n in lower.names)
    out = ParameterSpace(T1, tune="outputs")
    assert out.names and all(n.startswith("Steer.") for n in out.names)
    fr = ParameterSpace(T1, freeze=["Steer.*", "*.lag"])
    assert not any(n.startswith("Steer.") or n.endswith(".lag") for n in fr.names)
    # Frozen values stay at the controller's whatever the vector says.
    sys = fr.decode(fr.lower)
    steer0 = [r for r in _mfs(T1) if r["variable"] == "Steer"]
    steer1 = [r for r in _mfs(sys) if r["variable"] == "Steer"]
    assert steer0 == steer1
    with pytest.raises(ValueError, match="Nope"):
        ParameterSpace(T1, freeze=["Nope.*"])
    with pytest.raises(ValueError, match="nothing to tune"):
        ParameterSpace(T1, freeze="*")
    with pytest.raises(ValueError, match="length"):
        SPACE.decode(np.zeros(3))


def test_table7_layout():
    rows = SPACE.table()
    assert len(rows) == 22
    assert rows[0] == ["DistanceFront", "Low", "Gaussmf", "[0.03635 6.94e-18],[1],[0.2 0.2]"]
    assert rows[13][:3] == ["Turn", "Right", "Trimf"]
    assert rows[13][3] == "[0.595 1 1.8],[1],[0.2 0.2]"
    md = SPACE.table_markdown()
    assert md.count("\n") == 24 and "| DistanceFront | Low | Gaussmf |" in md
