"""One vocabulary (issue 11, items 2, 6, 7): the tuning configuration object and the native option
classes, the one controller converter, the neutral table helpers, the moved reports, and the old
spellings, which keep working for one release with a DeprecationWarning."""
from __future__ import annotations

import dataclasses
import importlib
import pickle
import warnings

import numpy as np
import pytest

import iaofc
from iaofc import _controllers, sim
from iaofc._core import fuzzy as _cf
from iaofc._core import sim as _cs
from iaofc._core import tuning as _ct
from iaofc.fuzzy import FuzzySystem, paper_controller
from iaofc.tuning import ParameterSpace, TuneConfig, evaluate_controller, make_task, run_task, tune

SMALL = dict(pop_size=4, max_iter=2, progress=False)


# ------------------------------------------------------------------ TuneConfig and native options

def test_config_defaults_are_the_simulator_s_and_tune_s():
    c = TuneConfig()
    assert c.max_steps == _cs.EpisodeOptions().max_steps == 2000
    assert (c.method, c.pop_size, c.max_iter, c.search_radius, c.seed_start, c.episode_seeds) == \
        ("IAO", 50, 100, 0.1, True, (0,))
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.pop_size = 3  # type: ignore[misc]


def test_from_keywords_splits_config_episode_and_optimizer_options():
    c = TuneConfig.from_keywords(pop_size=7.0, params=["upper", "inputs"], freeze="Steer.*", episode_seeds=3,
                                 robot="jackal", noise_sigma=0.01, beta=2, threads=2)
    assert c.pop_size == 7 and isinstance(c.pop_size, int)
    assert c.params == "upper,inputs" and c.freeze == ("Steer.*",) and c.episode_seeds == (0, 1, 2)
    assert c.episode == {"robot": "jackal", "noise_sigma": 0.01}
    assert c.options == {"beta": 2.0} and c.threads == 2
    assert pickle.loads(pickle.dumps(c)) == c  # tasks carry it to other processes


def test_navigation_options_are_the_episodes_run_episode_runs():
    o = TuneConfig.from_keywords(max_steps=300, dropout=0.1, episode_seeds=[4, 9], type1=True,
                                 threads=1, v_max=25.0).navigation_options(clearance=False)
    assert isinstance(o, _ct.NavigationOptions)
    assert o.seeds == [4, 9] and o.type1 and o.threads == 1
    e = o.episode
    assert (e.max_steps, e.noise.dropout, e.robot.v_max, e.clearance) == (300, 0.1, 25.0, False)
    assert e.goal_tolerance == _cs.EpisodeOptions().goal_tolerance == 10.0  # no bare 10.0 anywhere
    # A problem built from the options keeps them (read back as a copy).
    space = ParameterSpace(paper_controller(1))
    prob = _ct.NavigationProblem(space.native, [sim.load_map("static-simple").native], o)
    assert prob.options.seeds == [4, 9] and prob.episodes_per_candidate == 2 and prob.threads == 1


def test_navigation_options_class_has_keyword_properties():
    o = _ct.NavigationOptions()
    assert o.seeds == [0] and not o.type1 and o.threads == 0
    assert (o.speed.slow_distance, o.speed.min_fraction) == (0.5, 0.2)
    s = _cs.SpeedLaw()
    s.slow_distance = 0.7
    o.speed = s
    assert o.speed.slow_distance == 0.7


def test_the_positional_native_problem_is_deprecated_and_equal():
    space = ParameterSpace(paper_controller(1), radius=0.1)
    maps = [sim.load_map("static-simple").native]
    x = space.encode()[None, :]
    with pytest.warns(DeprecationWarning, match="NavigationOptions"):
        old = _ct.NavigationProblem(space.native, maps, [0, 1], 2000, 10.0, 0.02, 0.0, False, False, 1)
    new = _ct.NavigationProblem(space.native, maps,
                                TuneConfig.from_keywords(episode_seeds=2, noise_sigma=0.02,
                                                         threads=1).navigation_options(False))
    assert old.evaluate(x)[0] == new.evaluate(x)[0]


def test_make_task_and_run_task_are_tune():
    direct = tune("table1", "static-simple", seed=2, **SMALL)
    task = make_task(paper_controller(1), "static-simple", seed=2, pop_size=4, max_iter=2)
    assert task["controller_fis"] == paper_controller(1).to_fis() and task["maps"] == ["static-simple"]
    r = run_task(pickle.loads(pickle.dumps(task)))
    assert r.cost == direct.cost and np.array_equal(r.x, direct.x)
    # .fis text is taken as it is
    assert make_task(paper_controller(1).to_fis(), "static-simple")["controller_fis"] == task["controller_fis"]


# ------------------------------------------------------------------ the old spellings

def test_n_threads_and_noise_are_deprecated_spellings_with_equal_results():
    with pytest.warns(DeprecationWarning, match="n_threads is deprecated; use threads"):
        a = tune("table1", "static-simple", seed=1, n_threads=1, **SMALL)
    b = tune("table1", "static-simple", seed=1, threads=1, **SMALL)
    assert a.cost == b.cost and np.array_equal(a.x, b.x)
    with pytest.warns(DeprecationWarning, match="noise is deprecated; use noise_sigma"):
        old = evaluate_controller("table1", "static-simple", 2, noise=0.05)
    new = evaluate_controller("table1", "static-simple", 2, noise_sigma=0.05)
    assert old["cost"] == new["cost"]
    with pytest.warns(DeprecationWarning, match="n_threads"), pytest.raises(TypeError, match="not both"):
        tune("table1", "static-simple", threads=1, n_threads=1, **SMALL)


def test_a_checkpoint_resumes_under_either_noise_spelling(tmp_path):
    ck = tmp_path / "n.ckpt"
    with pytest.warns(DeprecationWarning):
        a = tune("table1", "static-simple", seed=1, noise=0.05, checkpoint=ck, **SMALL)
    b = tune("table1", "static-simple", seed=1, noise_sigma=0.05, checkpoint=ck, **SMALL)
    assert b.evaluated == 0 and b.cost == a.cost  # replayed, not rerun
    with pytest.raises(ValueError, match="different tuning configuration"):
        tune("table1", "static-simple", seed=1, noise_sigma=0.06, checkpoint=ck, **SMALL)


def test_fuzzy_evaluate_num_threads_is_deprecated():
    fis = paper_controller(1)
    X = np.random.default_rng(0).random((50, 6))
    with pytest.warns(DeprecationWarning, match="num_threads is deprecated; use threads"):
        old = fis.evaluate(X, num_threads=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        new = fis.evaluate(X, threads=2)
    assert np.array_equal(old, new)
    with pytest.raises(ValueError, match=r"threads must be in \[0, 1024\]"):
        fis.evaluate(X, threads=5000)


def test_reproduce_tuning_tasks_n_threads_is_deprecated():
    from iaofc.reproduce import paths

    prof = paths.PROFILES["quick"].scaled(algorithms=("IAO",))
    with pytest.warns(DeprecationWarning, match="n_threads"):
        old = paths.tuning_tasks("static", prof, "table1", ["static-simple"], n_threads=1)
    new = paths.tuning_tasks("static", prof, "table1", ["static-simple"], threads=1)
    assert old == new and new[0][2]["config"].threads == 1


def test_moved_reports_keep_their_old_names_for_a_release():
    from iaofc.reproduce import controller, navigation

    old_sim = importlib.import_module("iaofc.sim.report")
    with pytest.warns(DeprecationWarning, match="iaofc.reproduce.navigation"):
        assert old_sim.failure_note is navigation.failure_note
    old_fuzzy = importlib.import_module("iaofc.fuzzy.report")
    with pytest.warns(DeprecationWarning, match="iaofc.reproduce.controller"):
        assert old_fuzzy.run is controller.run


def test_inputs_run_episode_controller_first_is_deprecated():
    from iaofc.tuning import inputs as _inputs

    with pytest.warns(DeprecationWarning, match=r"iaofc.sim.run_episode\(map, controller"):
        metrics, ep = _inputs.run_episode("table1", "static-simple", noise=0.02, seed=3)
    new = sim.run_episode("static-simple", "table1", noise_sigma=0.02, seed=3)
    assert metrics["cost"] == new.cost and ep.steps == new.steps


# ------------------------------------------------------------------ one controller converter

def test_every_controller_form_gives_the_same_native_controller_and_episode():
    fis = paper_controller(1)
    forms = ["table1", fis, fis.native, sim.FuzzyController(fis), sim.FuzzyController(fis).native]
    natives = [_controllers.native_controller(f) for f in forms]
    assert all(isinstance(n, _cs.Controller) for n in natives)
    costs = {sim.run_episode("static-simple", f).cost for f in forms}
    assert len(costs) == 1
    assert isinstance(_controllers.native_system("table7"), _cf.FuzzySystem)
    assert _controllers.as_system(fis) is fis and isinstance(_controllers.as_system("table1"), FuzzySystem)
    dwa = sim.DWA()
    assert _controllers.native_controller(dwa) is dwa.native


def test_the_converter_refuses_by_name(tmp_path):
    with pytest.raises(TypeError, match="controller"):
        _controllers.native_controller(3.5)
    missing = str(tmp_path / "nope.fis")
    with pytest.raises(FileNotFoundError, match="nope.fis"):  # what loading a file raises ...
        _controllers.native_system(missing)
    with pytest.raises(TypeError, match="nope.fis"):  # ... and what a driving function raises
        sim.run_episode("static-simple", missing)
    with pytest.raises(TypeError, match="FuzzySystem"):
        _controllers.native_system(sim.DWA())


# ------------------------------------------------------------------ layering

def test_table7_rows_are_built_from_the_system():
    from iaofc.tuning import mf_rows, table_rows

    fis = paper_controller(7)
    rows = table_rows(fis)
    mfs = fis.mfs()
    assert len(rows) == len(mfs) == 22
    # an independent rendering of the paper's notation, from the Variable/MF dataclasses
    for (var, term, shape, params), (_, vname, mf) in zip(rows, mfs):
        assert (var, term, shape) == (vname, mf.name, mf.shape.capitalize())
        want = ("[" + " ".join(f"{p:.6g}" for p in mf.params) + f"],[{mf.scale:.6g}],"
                f"[{mf.lag[0]:.6g} {mf.lag[1]:.6g}]")
        assert params == want
    t1 = table_rows(fis.to_type1())
    assert all("],[" not in r[3] for r in t1)  # type-1: the upper parameters only
    assert [r["input"] for r in mf_rows(fis)].count(True) == 22 - len(fis.outputs[0].mfs)
    assert not hasattr(_ct, "mf_table")  # the C++ row builder is gone


def test_table_helpers_are_neutral():
    import iaofc._tables as t
    from iaofc.reproduce import report

    assert report.markdown_table is t.markdown_table and report.write_csv is t.write_csv
    src = importlib.util.find_spec("iaofc.tuning._space").origin
    assert "reproduce" not in open(src, encoding="utf-8").read()


def test_reproduce_imports_no_private_tuning_module():
    import pathlib

    folder = pathlib.Path(iaofc.__file__).parent / "reproduce"
    for f in folder.glob("*.py"):
        text = f.read_text(encoding="utf-8")
        for private in ("tuning._tune", "tuning._space", "tuning._executor", "tuning._config"):
            assert private not in text, f"{f.name} imports {private}"


def test_tune_radius_is_the_deprecated_spelling_of_search_radius():
    with pytest.warns(DeprecationWarning, match="radius is deprecated for the search radius; use search_radius"):
        old = tune("table1", "static-simple", seed=1, radius=0.2, **SMALL)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        new = tune("table1", "static-simple", seed=1, search_radius=0.2, **SMALL)
    assert old.cost == new.cost and np.array_equal(old.x, new.x)
    c = TuneConfig.from_keywords(search_radius=0.3)
    assert c.search_radius == 0.3 and "radius" not in c.episode
    with pytest.warns(DeprecationWarning, match="search_radius"):
        assert c.radius == 0.3
    with pytest.warns(DeprecationWarning), pytest.raises(TypeError, match="not both"):
        TuneConfig.from_keywords(radius=0.1, search_radius=0.2)
    # Where nothing is searched, radius is the robot's, as in run_episode.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        e = TuneConfig.from_keywords(search=False, radius=4.0)
    assert e.episode == {"radius": 4.0} and e.search_radius == 0.1
    small = evaluate_controller("table1", "static-simple", 1, radius=4.0)
    assert small["cost"] == sim.run_episode("static-simple", "table1", radius=4.0).cost
