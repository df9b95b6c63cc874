""".fis and JSON round trips, the shipped preset files, malformed files."""
import json
import os
import pickle
from pathlib import Path

import numpy as np
import pytest

import iaofc
from iaofc.fuzzy import FuzzySystem, paper_controller, parse_fis, read_fis

DATA = Path(iaofc.__file__).parent / "data"


def inputs(n=200, seed=1):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 1, (n, 6))
    X[:, 3:5] = rng.uniform(-1, 1, (n, 2))
    return X


def custom_system():
    fis = FuzzySystem("custom", and_method="prod", or_method="probor", agg_method="probor",
                      type_reduction="eiasc", num_points=77)
    fis.add_input("a", (-2, 3))
    fis.add_input("b", (0, 1))
    fis.add_output("y", (-1, 1))
    shapes = [("gauss2mf", [0.3, -1, 0.5, 0.2]), ("gbellmf", [0.7, 2, 1]), ("dsigmf", [4, -1, 4, 1.5]),
              ("psigmf", [5, -1, -5, 2]), ("smf", [-1, 1]), ("zmf", [-1, 2]), ("pimf", [-2, -1, 0, 2])]
    for k, (s, p) in enumerate(shapes):
        fis.add_mf("a", f"m{k}", s, p, scale=0.9 - 0.1 * k, lag=[0.1 * k, 0.05 * k])
    fis.add_mf("b", "lo", "linzmf", [0.1, 0.6], lag=0.3)
    fis.add_mf("b", "hi", "linsmf", [0.4, 0.9], scale=0.7)
    fis.add_mf("y", "l", "trapmf", [-1, -0.8, -0.4, 0.1], lag=[0.2, 0.4])
    fis.add_mf("y", "r", "trimf", [-0.2, 0.4, 1], scale=0.6, lag=0.1)
    for k in range(7):
        fis.add_rule([k + 1, 1 + k % 2], [1 + k % 2], weight=0.3 + 0.1 * k, connective="and" if k % 3 else "or")
    fis.add_rule([-3, -1], [-1])
    return fis


def test_shipped_files_equal_the_presets():
    for t in (1, 7):
        path = DATA / f"paper_table{t}.fis"
        assert path.read_text() == paper_controller(t).to_fis()
        assert read_fis(path) == paper_controller(t)


@pytest.mark.parametrize("make", [lambda: paper_controller(1), lambda: paper_controller(7), custom_system,
                                  lambda: custom_system().to_type1()])
def test_round_trips_give_identical_outputs(make, tmp_path):
    fis = make()
    X = inputs() if fis.num_inputs == 6 else np.random.default_rng(2).uniform([-2, 0], [3, 1], (300, 2))
    y0, l0, r0 = fis.evaluate(X, interval=True)
    p = fis.write_fis(tmp_path / "sys.fis")
    assert p.exists() and not list(tmp_path.glob(".*.tmp"))
    for other in (read_fis(p), parse_fis(fis.to_fis()), FuzzySystem.from_json(fis.to_json()),
                  pickle.loads(pickle.dumps(fis)), fis.copy()):
        y, l, r = other.evaluate(X, interval=True)
        np.testing.assert_array_equal(y, y0)
        np.testing.assert_array_equal(l, l0)
        np.testing.assert_array_equal(r, r0)
        assert other == fis
    d = json.loads(fis.to_json())
    assert d["format"] == "iaofc.fuzzy" and len(d["rules"]) == fis.num_rules


def test_copy_is_independent():
    a = paper_controller(1)
    b = a.copy()
    b.set_mf("Steer", "No", [0.2, 0.1])
    assert a.variable("Steer").mfs[1].params == (0.0692, 0.0)
    assert b.variable("Steer").mfs[1].params == (0.2, 0.1)
    assert a.evaluate([1, 1, 1, 0, 0, 0.5]) != b.evaluate([1, 1, 1, 0, 0, 0.5])


def test_malformed_fis_names_the_line(tmp_path):
    text = paper_controller(1).to_fis().splitlines()
    bad = list(text)
    bad[19] = "MF2='Medium':'gaussmf',[0.0641 0.194],[1.5],[0.2 0.2]"
    with pytest.raises(ValueError, match=r"line 20: input 'DistanceFront', MF 'Medium': lower scale"):
        parse_fis("\n".join(bad))
    bad = list(text)
    bad[-1] = "0 0 0 5 0 2, 4 (1)"
    with pytest.raises(ValueError, match=rf"line {len(text)}: expected a rule"):
        parse_fis("\n".join(bad))
    p = tmp_path / "bad.fis"
    p.write_text("\n".join(text[:6] + ["NumRules=x"] + text[7:]))
    with pytest.raises(ValueError, match=r"bad.fis, line 7: expected a non-negative integer for NumRules"):
        read_fis(p)
    with pytest.raises(ValueError, match="cannot open"):
        read_fis(tmp_path / "missing.fis")
    with pytest.raises(TypeError):
        parse_fis(b"[System]")


def test_bad_json():
    with pytest.raises(ValueError, match="invalid JSON"):
        FuzzySystem.from_json("{")
    with pytest.raises(ValueError, match="not an iaofc.fuzzy"):
        FuzzySystem.from_json("{}")
    d = paper_controller(1).to_dict()
    d["inputs"][0]["mfs"][0]["params"] = [-1, 0]
    with pytest.raises(ValueError, match="input 'DistanceFront', MF 'Low': sigma must be > 0, got -1"):
        FuzzySystem.from_dict(d)
    d = paper_controller(1).to_dict()
    del d["inputs"][1]["range"]
    with pytest.raises(ValueError, match=r"inputs\[1\]: missing key 'range'"):
        FuzzySystem.from_dict(d)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_or_a_device_as_a_fis_file_is_refused_not_waited_on(tmp_path):
    # Opening a FIFO without a writer blocks for ever, /dev/zero reads until memory runs out.
    import threading

    from iaofc._controllers import load_system

    fifo = tmp_path / "c.fis"
    os.mkfifo(fifo)
    out = {}

    def load():
        for name, fn in (("read_fis", iaofc.fuzzy.read_fis), ("load_system", load_system)):
            try:
                fn(fifo)
            except ValueError as e:
                out[name] = str(e)

    t = threading.Thread(target=load, daemon=True)
    t.start()
    t.join(30)
    assert not t.is_alive(), "reading a .fis FIFO blocked"
    assert out == {"read_fis": f"cannot open .fis file '{fifo}': not a regular file",
                   "load_system": f"controller {fifo}: not a regular file, expected a .fis file"}
    if os.path.exists("/dev/zero"):
        with pytest.raises(ValueError, match="not a regular file"):
            iaofc.fuzzy.read_fis("/dev/zero")
        with pytest.raises(ValueError, match="not a regular file"):
            load_system("/dev/zero")


def test_native_handle_round_trip():
    a = paper_controller(1)
    b = FuzzySystem.from_native(a.native.copy())
    assert b == a and b.native is not a.native
    with pytest.raises(TypeError, match="expected iaofc._core.fuzzy.FuzzySystem"):
        FuzzySystem.from_native(object())


# ------------------------------------------------------------------ the JSON module (issue 21 item 5, issue 20 item 13)

@pytest.mark.parametrize("opener", ["[", '{"a": '])
def test_deeply_nested_json_is_a_value_error(opener):
    text = opener * 200_000  # json.loads raises RecursionError on this
    with pytest.raises(RecursionError):
        json.loads(text)
    with pytest.raises(ValueError, match="nested too deeply"):
        FuzzySystem.from_json(text)
    with pytest.raises(ValueError, match="nested too deeply"):
        iaofc.fuzzy.from_json(text)
    # nested, but inside a valid JSON value where a system is expected: a named error, not a crash
    with pytest.raises(ValueError, match="nested too deeply"):
        FuzzySystem.from_json('{"format": "iaofc.fuzzy", "name": ' + "[" * 200_000)


def test_the_formats_module_is_the_system_s_json_and_fis():
    from iaofc.fuzzy import formats

    fis = custom_system()
    d = formats.to_dict(fis)
    assert d == fis.to_dict() and d["format"] == formats.FORMAT == "iaofc.fuzzy"
    assert formats.to_json(fis) == fis.to_json() and json.loads(formats.to_json(fis, indent=None)) == d
    back = formats.from_dict(json.loads(fis.to_json()), FuzzySystem)
    assert isinstance(back, FuzzySystem) and back == fis
    X = inputs(50)[:, :fis.num_inputs]
    np.testing.assert_array_equal(back.evaluate(X), fis.evaluate(X))
    native = formats.parse_fis(paper_controller(1).to_fis())
    assert FuzzySystem.from_native(native) == paper_controller(1)
    assert FuzzySystem.from_native(formats.read_fis(DATA / "paper_table7.fis")) == paper_controller(7)


def test_the_public_api_is_unchanged_by_the_split():
    import iaofc.fuzzy.system as system
    from iaofc.fuzzy import inference, values

    for name in system.__all__:  # every name is still importable from iaofc.fuzzy.system
        assert hasattr(system, name), name
    assert system.Variable is values.Variable and system.SHAPES is values.SHAPES
    assert issubclass(FuzzySystem, inference.Inference) and FuzzySystem.__call__ is FuzzySystem.evaluate
    assert set(system.__all__) <= set(iaofc.fuzzy.__all__) | {"SHAPE_INFO"}
