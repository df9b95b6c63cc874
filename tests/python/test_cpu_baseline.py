"""The baseline (non-AVX2) kernels give the same results bit for bit as the AVX2 ones.

An AVX2 machine never runs the baseline code on its own, so the pinned-result tests are run
again in a fresh process with ``IAOFC_NO_AVX2=1`` (core/cpu.hpp: every kernel compiled twice
then takes its baseline version). The C++ layers' tests run the same way under ctest
("<layer>: baseline kernels").
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent


def _env(**extra: str) -> dict:
    env = dict(os.environ, **extra)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


def _kernels(env: dict) -> str:
    return subprocess.run([sys.executable, "-c", "from iaofc._core import sim; print(sim.laser_kernels())"],
                          env=env, capture_output=True, text=True, check=True).stdout.strip()


def test_switch_takes_the_baseline_kernels():
    assert _kernels(_env(IAOFC_NO_AVX2="1")) == "baseline"
    # "0" or empty leave the choice to the CPU
    assert _kernels(_env(IAOFC_NO_AVX2="0")) == _kernels(_env(IAOFC_NO_AVX2=""))


@pytest.mark.parametrize("tests", ["test_optim_pinned.py", "test_sim_bit_identity.py"])
def test_pinned_results_on_the_baseline_kernels(tests):
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(HERE / tests)],
                       env=_env(IAOFC_NO_AVX2="1"), capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert " passed" in r.stdout and "failed" not in r.stdout
