"""One source per fact (issue 21, item 6, the Python side): the version, the observation row's
layout and the action scaling are each defined once and read everywhere else."""
from __future__ import annotations

import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import iaofc
from iaofc._core import sim as _cs

REPO = pathlib.Path(__file__).resolve().parents[2]


def _pyproject_version() -> str:
    text = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    m = re.search(r'^version = "([0-9.]+)"', text, re.M)
    assert m, "pyproject.toml has no [project] version"
    return m.group(1)


def test_the_version_is_pyproject_s_everywhere():
    v = _pyproject_version()
    assert iaofc.__version__ == v == iaofc._core.__version__
    cmake = (REPO / "CMakeLists.txt").read_text(encoding="utf-8")
    # CMake reads it (cmake/iaofc_version.cmake) instead of restating it
    assert re.search(r"project\(iaofc VERSION \$\{IAOFC_VERSION\}", cmake)
    assert not re.search(r"project\(iaofc VERSION [0-9]", cmake)
    assert not re.search(r"__version__\s*=\s*['\"]", (REPO / "python" / "iaofc" / "__init__.py").read_text())


def test_import_iaofc_stays_cheap_until_the_version_is_asked_for():
    code = ("import sys, iaofc; assert 'iaofc._core' not in sys.modules; v = iaofc.__version__; "
            "assert 'iaofc._core' in sys.modules; print(v)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == _pyproject_version()


def test_the_observation_row_has_one_layout():
    from iaofc.sim import vector_env

    assert vector_env.OBS_NAMES == tuple(_cs.VECTOR_OBS_NAMES) == (
        "DistanceFrontLeft", "DistanceFront", "DistanceFrontRight", "AngleGoal", "DistanceGoal", "Turn")
    assert len(vector_env.OBS_NAMES) == _cs.VECTOR_OBS_DIM
    src = (REPO / "python" / "iaofc" / "sim" / "vector_env.py").read_text()
    assert '"DistanceFrontLeft"' not in src  # read from the native definition, not restated


def test_a_controller_sees_the_row_the_vector_env_writes():
    import iaofc.sim as sim

    rows = []

    class Record(sim.Controller):
        def command(self, obs):
            rows.append(obs.row()[0].copy())
            return (10.0, 0.5)

        def clone(self):
            return self

    class Fresh(Record):
        def clone(self):
            return Record()

    ep = sim.run_episode("static-simple", Fresh(), max_steps=4, trace=True)
    tr = ep.trace
    want = np.column_stack([tr[n] for n in ("DistanceFrontLeft", "DistanceFront", "DistanceFrontRight",
                                            "AngleGoal", "DistanceGoal", "Turn")]).astype(np.float32)
    np.testing.assert_array_equal(np.array(rows), want)


@pytest.mark.parametrize("a, want", [((0.0, 0.0), (15.0, 0.0)), ((1.0, -1.0), (30.0, -2.0)),
                                     ((5.0, -7.0), (30.0, -2.0)), ((float("nan"), 0.5), (15.0, 1.0))])
def test_the_action_scaling_is_the_vector_env_s(a, want):
    r = _cs.RobotConfig()  # the paper's robot: v_max 30, omega_max 2
    c = _cs.action_command(a, r)
    assert (c.v, c.omega) == pytest.approx(want)
