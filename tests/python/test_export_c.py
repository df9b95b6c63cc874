"""FuzzySystem.export_c: the generated C99 compiled with the host's gcc (-std=c99 -Wall -Wextra
-Werror -pedantic) equals FuzzySystem.evaluate on 10,000 random inputs per system (paper Tables
1 and 7, the shipped BARN-tuned controller, its type-1 version, random systems covering every MF
shape, type reducer and defuzzifier): <= 1e-12 relative in double, <= 1e-5 in float. Then the
float export cross-compiled for a Cortex-M4F and run under qemu-system-arm (skipped without the
toolchain)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from export_c_util import (
    INPUT_SHAPES,
    MAMDANI_T1,
    REDUCERS,
    SUGENO_T1,
    HostExport,
    host_cc,
    tool_env,
    output_scale,
    random_inputs,
    random_system,
    relative_error,
)

import iaofc.fuzzy as fz
from iaofc.cli import main as cli_main
from iaofc.fuzzy.export_c import export_c

pytestmark = pytest.mark.skipif(host_cc() is None, reason="no host C compiler (gcc/cc) on PATH")

N_INPUTS = 10_000
TOL = {"double": 1e-12, "float": 1e-5}
# The interval ends in float: a lower MF just above its lag, (UMF - lag) / (1 - lag), keeps the
# absolute float rounding of UMF (~1e-7) on a tiny weight, and KM's y_l / y_r weigh tiny lower
# sets with a large gain (measured up to 3.3e-5 on the BARN-tuned controller; y stays < 1e-5).
TOL_INTERVAL = {"double": 1e-12, "float": 1e-4}
# Type-1 defuzzifiers that are decisions on the grid: where the library's decision is within
# float rounding of a tie, a float export may take the neighbouring grid point.
DISCRETE = ("bisector", "mom", "som", "lom")


def _tuned() -> fz.FuzzySystem:
    from iaofc.sim import barn

    return barn.controller("tuned").system  # what `iaofc barn --controller tuned` runs


def _systems() -> dict[str, fz.FuzzySystem]:
    out = {"table1": fz.paper_controller(1), "table7": fz.paper_controller(7), "barn_tuned": _tuned()}
    out["table1_type1"] = out["table1"].to_type1()
    out["barn_tuned_type1"] = out["barn_tuned"].to_type1()
    seed = 100
    for m in REDUCERS:
        out[f"mamdani_it2_{m}"] = random_system(seed, method=m)
        seed += 1
    for d in MAMDANI_T1:
        out[f"mamdani_t1_{d}"] = random_system(seed, type2=False, defuzz=d)
        seed += 1
    for m in REDUCERS:
        out[f"sugeno_it2_{m}"] = random_system(seed, kind="sugeno", method=m)
        seed += 1
    for d in SUGENO_T1:
        out[f"sugeno_t1_{d}"] = random_system(seed, kind="sugeno", type2=False, defuzz=d)
        seed += 1
    return out


SYSTEMS = _systems()


def test_random_systems_cover_every_shape_reducer_and_defuzzifier():
    shapes = {mf.shape for f in SYSTEMS.values() for v in f.inputs + f.outputs for mf in v.mfs}
    assert set(INPUT_SHAPES) | {"constant", "linear"} <= shapes
    it2 = {(f.type, f.type_reduction) for f in SYSTEMS.values() if f.is_type2}
    assert {(k, m) for k in ("mamdani", "sugeno") for m in REDUCERS} <= it2
    t1 = {f.defuzz_method for f in SYSTEMS.values() if not f.is_type2}
    assert set(MAMDANI_T1) | set(SUGENO_T1) <= t1
    mamdani = [f for f in SYSTEMS.values() if f.type == "mamdani"]
    assert {f.and_method for f in SYSTEMS.values()} == {"min", "prod"}
    assert {f.or_method for f in SYSTEMS.values()} == {"max", "probor"}
    assert {f.imp_method for f in mamdani} == {"min", "prod"}
    assert {f.agg_method for f in mamdani} == {"max", "sum", "probor"}
    rules = [r for f in SYSTEMS.values() for r in f.rules]
    assert any(a < 0 for r in rules for a in r.antecedents) and any(c < 0 for r in rules for c in r.consequents)
    assert {r.connective for r in rules} == {"and", "or"} and any(not any(r.antecedents) for r in rules)


@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("name", list(SYSTEMS))
def test_export_equals_library(name, real, tmp_path):
    fis = SYSTEMS[name]
    ex = HostExport(fis, tmp_path, real=real)
    x = random_inputs(fis, N_INPUTS, seed=7, real=real)
    y, yl, yr, status = ex.run(x)
    assert (status == 0).all()
    n = len(x)
    ly, lyl, lyr = (a.reshape(n, -1) for a in fis.evaluate(x, interval=True))
    tol = TOL[real]
    if real == "float" and not fis.is_type2 and fis.defuzz_method in DISCRETE:
        scale = output_scale(fis, ly)
        off = (np.abs(y - ly) / scale > tol).any(axis=1)
        assert off.mean() <= 2e-3, f"{off.sum()} of {n} rows differ"
        step = np.array([(v.range[1] - v.range[0]) / (fis.num_points - 1) for v in fis.outputs])
        assert (np.abs(y - ly) <= step * (1 + 1e-5)).all()  # the neighbouring grid point at most
        assert relative_error(fis, y[~off], ly[~off]) <= tol
        return
    assert relative_error(fis, y, ly) <= tol
    assert relative_error(fis, yl, lyl) <= TOL_INTERVAL[real]
    assert relative_error(fis, yr, lyr) <= TOL_INTERVAL[real]
    assert (yl <= yr).all()


def test_non_finite_input_returns_its_index_and_the_range_middle(tmp_path):
    fis = SYSTEMS["table1"]
    ex = HostExport(fis, tmp_path)
    x = np.array([[0.5, 0.5, 0.5, 0.1, 0.0, 0.3]] * 4)
    x[1, 0] = np.nan
    x[2, 3] = np.inf
    x[3, 5] = -np.inf
    y, yl, yr, status = ex.run(x)
    assert status[:, 0].tolist() == [0, 1, 4, 6] and status[:, 1].tolist() == [0, 1, 4, 6]
    assert y[0, 0] == pytest.approx(fis.evaluate(x[0]), abs=1e-15)
    assert (y[1:, 0] == 0.0).all() and (yl[1:, 0] == 0.0).all() and (yr[1:, 0] == 0.0).all()  # middle of [-1, 1]
    with pytest.raises(ValueError, match="DistanceFront"):
        fis.evaluate(x[1])


def test_inputs_outside_the_range_and_no_rule_fired(tmp_path):
    f = fz.FuzzySystem("edge")
    f.add_input("a", (0, 1))
    f.add_mf("a", "low", "trimf", [0, 0.2, 0.4])
    f.add_output("y", (2, 6))
    f.add_mf("y", "mid", "gaussmf", [0.5, 3.0])
    f.add_rule([1], [1])
    ex = HostExport(f, tmp_path)
    x = np.array([[-0.3], [0.1], [0.9], [1.7], [0.05]])
    y, _, _, status = ex.run(x)
    assert (status == 0).all()
    lib = f.evaluate(x)
    np.testing.assert_allclose(y[:, 0], lib, rtol=1e-12, atol=0)
    assert y[2, 0] == 4.0 and y[3, 0] == 4.0  # no rule fired: the middle of [2, 6]


@pytest.mark.parametrize("kind", ["mamdani", "sugeno"])
@pytest.mark.parametrize("type2", [True, False])
def test_degenerate_systems(kind, type2, tmp_path):
    """No rules, an input without terms, an output without terms, duplicate MF names, names that
    are no C identifiers (or clash with the source's own: an input SHAPE with a term GAUSS)."""
    f = fz.FuzzySystem('odd "name" */', kind, type2)
    f.add_input("a b", (0, 1))
    f.add_mf("a b", "x", "trimf", [0, 0.5, 1])
    f.add_mf("a b", "x", "gaussmf", [0.2, 0.3], allow_duplicate_name=True)
    f.add_input("empty", (0, 1))
    f.add_input("9lives?", (-1, 1))
    f.add_mf("9lives?", "low", "zmf", [-0.5, 0.5])
    f.add_input("SHAPE", (0, 1))
    f.add_mf("SHAPE", "GAUSS", "gaussmf", [0.3, 0.5])
    f.add_output("y", (0, 2) if kind == "mamdani" else (0, 0))
    if kind == "mamdani":
        f.add_mf("y", "m", "gaussmf", [0.3, 1])
    else:
        f.add_mf("y", "m", "linear", [1, 2, 3, 0.5, 0.25])
    f.add_output("none", (0, 1))
    x = random_inputs(f, 500, seed=1)
    for with_rules in (False, True):
        if with_rules:
            f.add_rule([2, 0, -1, 1], [1, 0])
            f.add_rule([1, 0, 1, 0], [1, 0], connective="or")
        y, _, _, status = HostExport(f, tmp_path / str(with_rules)).run(x)
        assert (status == 0).all()
        lib = f.evaluate(x).reshape(len(x), -1)
        assert relative_error(f, y, lib) <= 1e-12
        assert (y[:, 1] == 0.5).all()  # the output without terms: never fired, its range's middle
        if not with_rules:
            assert (y[:, 0] == (1.0 if kind == "mamdani" else 0.0)).all()


def test_generated_code_is_self_contained(tmp_path):
    """Only <math.h> (and its own header) included; no writable globals; no heap; no recursion."""
    fis = SYSTEMS["mamdani_it2_karnikmendel"]
    h, c = export_c(fis, tmp_path / "ctl", real="float", prefix="ctl")
    src, hdr = c.read_text(), h.read_text()
    assert re.findall(r"#include\s*(\S+)", src) == ['"ctl.h"', "<math.h>"]
    assert re.findall(r"#include", hdr) == []
    assert "malloc" not in src and "static real ws" not in src
    # one rule comment per rule, readable names
    assert len(re.findall(r"/\* \d+\. IF ", src)) == fis.num_rules
    assert "#define CTL_IN_IN0 0" in hdr and "typedef float ctl_real;" in hdr
    obj = tmp_path / "ctl.o"
    subprocess.run([host_cc(), "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-fno-pic", "-c", str(c),
                    "-o", str(obj)],
                   check=True, env=tool_env())
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("no nm")
    syms = subprocess.run([nm, str(obj)], capture_output=True, text=True, check=True, env=tool_env()).stdout.split("\n")
    kinds = {line.split()[-2]: line.split()[-1] for line in syms if len(line.split()) >= 2}
    assert not {k for k in kinds if k in "DdBbCc"}, syms  # no writable data (the name tables are const)
    undefined = {line.split()[-1] for line in syms if len(line.split()) == 2 and line.split()[0] == "U"}
    assert undefined <= {"expf", "powf", "fabsf", "lround"}, undefined


def test_export_checks_its_arguments(tmp_path):
    fis = SYSTEMS["table1"]
    with pytest.raises(ValueError, match="real must be"):
        export_c(fis, tmp_path / "a", real="long double")
    with pytest.raises(ValueError, match="prefix must be a C identifier"):
        export_c(fis, tmp_path / "a", prefix="9lives")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        export_c(fis, tmp_path / "missing" / "a")
    big = fz.FuzzySystem("big", type2=False)
    big.add_input("a", (0, 1e35))
    big.add_mf("a", "t", "trimf", [0, 1, 2])
    big.add_output("y", (0, 1))
    big.add_mf("y", "t", "trimf", [0, 0.5, 1])
    with pytest.raises(ValueError, match="too large for a float export"):
        export_c(big, tmp_path / "big", real="float")
    assert fis.export_c(tmp_path / "m", prefix="m")[1].name == "m.c"  # the method delegates


def test_cli_export_c(tmp_path, capsys):
    fis = SYSTEMS["table7"]
    fis_path = fis.write_fis(tmp_path / "t7.fis")
    out = tmp_path / "gen"
    assert cli_main(["export-c", str(fis_path), "--out", str(out), "--real", "float", "--prefix", "steer"]) == 0
    assert (out / "t7.h").is_file() and "typedef float steer_real;" in (out / "t7.h").read_text()
    assert "t7.c" in capsys.readouterr().out
    assert cli_main(["export-c", str(tmp_path / "nope.fis"), "--out", str(out)]) == 2
    assert cli_main(["export-c", str(fis_path), "--out", str(out), "--prefix", "a-b"]) == 2


# ---------------------------------------------------------------- the emulated Cortex-M4F

ARM_TOOLS = ("arm-none-eabi-gcc", "arm-none-eabi-size", "qemu-system-arm")
ARM_MISSING = [t for t in ARM_TOOLS if shutil.which(t) is None]


def _newlib_present() -> bool:
    """arm-none-eabi-gcc prints the bare name when it has no libm.a for the target (no newlib)."""
    out = subprocess.run(["arm-none-eabi-gcc", "-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard",
                          "-print-file-name=libm.a"], capture_output=True, text=True, env=tool_env()).stdout.strip()
    return os.path.isabs(out) and os.path.exists(out)


if "arm-none-eabi-gcc" not in ARM_MISSING and not _newlib_present():
    ARM_MISSING.append("newlib (libnewlib-arm-none-eabi)")


@pytest.mark.skipif(bool(ARM_MISSING), reason=f"missing {', '.join(ARM_MISSING)} (Debian: apt-get install "
                    "gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm)")
@pytest.mark.parametrize("name", ["table1", "barn_tuned", "mamdani_it2_eiasc", "sugeno_it2_karnikmendel"])
def test_cortex_m4f_under_qemu_equals_library(name, tmp_path):
    from export_c_arm import run_on_cortex_m4f

    fis = SYSTEMS[name]
    x = random_inputs(fis, 200, seed=11, real="float")
    res = run_on_cortex_m4f(fis, x, tmp_path, bench_rows=0)
    n = len(x)
    ly, lyl, lyr = (a.reshape(n, -1) for a in fis.evaluate(x, interval=True))
    assert (res.status == 0).all()
    assert relative_error(fis, res.y, ly) <= TOL["float"]
    assert relative_error(fis, res.y_l, lyl) <= TOL_INTERVAL["float"]
    assert relative_error(fis, res.y_r, lyr) <= TOL_INTERVAL["float"]
    assert res.text_bytes > 0


# ---------------------------------------------------------------- the worked example

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "embedded" / "c_export"


def _without_version(text: str) -> str:
    return re.sub(r"exported by iaofc \S+", "exported by iaofc", text)


def test_example_export_is_the_shipped_controller(tmp_path):
    """examples/embedded/c_export/iaofc_barn.[ch] are `iaofc export-c iaofc_barn.fis --real float`."""
    h, c = _tuned().export_c(tmp_path / "iaofc_barn", real="float")
    for fresh, shipped in ((h, EXAMPLE / "iaofc_barn.h"), (c, EXAMPLE / "iaofc_barn.c")):
        assert _without_version(fresh.read_text()) == _without_version(shipped.read_text()), (
            f"{shipped} is stale: run `make regen` in {EXAMPLE}")


def _reference_commands(fis: fz.FuzzySystem, rows: np.ndarray) -> np.ndarray:
    """navigator.c's step in numpy (docs/sim.md's inputs, the speed law) with the library."""
    ray, v_max, w_max, slow, min_frac = 5.0, 2.0, 2.0, 0.4, 0.0
    turn, turn_obstacle, out = 0.0, -1, []
    for front, left, right, obstacle, x, y, th, gx, gy, frac in rows:
        df, dlf, drf = (min(max(r / ray, 0.0), 1.0) for r in (front, left, right))
        a = np.arctan2(gy - y, gx - x) - th
        angle_goal = -((a + np.pi) % (2 * np.pi) - np.pi) / np.pi
        if df >= 0.6:
            turn = 0.0
        elif not (turn != 0.0 and obstacle >= 0 and obstacle == turn_obstacle):
            turn = -1.0 if angle_goal < 0 else (1.0 if angle_goal > 0 else (-1.0 if dlf > drf else 1.0))
        turn_obstacle = int(obstacle)
        steer = fis.evaluate([df, dlf, drf, angle_goal, turn, min(max(frac, 0.0), 1.0)])
        out.append((v_max * min(max(min(df, dlf, drf) / slow, min_frac), 1.0), -steer * w_max))
    return np.array(out)


def test_example_control_loop_on_the_host(tmp_path):
    """The 20 Hz loop skeleton with host_board.c: its commands are the library's."""
    srcs = [EXAMPLE / f for f in ("main_loop.c", "navigator.c", "iaofc_barn.c", "host_board.c")]
    exe = tmp_path / "host_demo"
    subprocess.run([host_cc(), "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", f"-I{EXAMPLE}", "-o",
                    str(exe), *map(str, srcs), "-lm"], check=True, env=tool_env())
    rng = np.random.default_rng(5)
    n = 400
    rows = np.column_stack([rng.uniform(0, 6, (n, 3)), rng.integers(-1, 3, n), rng.uniform(-5, 5, (n, 2)),
                            rng.uniform(-np.pi, np.pi, n), rng.uniform(-5, 5, (n, 2)), rng.uniform(0, 1, n)])
    rows = rows.astype(np.float32).astype(np.float64)  # what the board hands over
    text = "\n".join(" ".join(f"{int(v)}" if j == 3 else repr(float(v)) for j, v in enumerate(r)) for r in rows)
    out = subprocess.run([str(exe)], input=text + "\n", capture_output=True, text=True, check=True,
                         env=tool_env()).stdout
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    assert got.shape == (n, 2)
    ref = _reference_commands(_tuned(), rows)
    dv, dw = np.abs(got[:, 0] - ref[:, 0]).max(), np.abs(got[:, 1] - ref[:, 1]).max()
    print(f"example loop: max |dv| {dv:.3g} m/s, max |domega| {dw:.3g} rad/s")
    assert dv <= 1e-5 * 2.0
    assert dw <= 1e-5 * 2.0


def test_example_constants_are_the_tuned_controllers_options():
    from iaofc.sim import barn

    text = (EXAMPLE / "navigator.h").read_text()
    const = {k: float(v) for k, v in re.findall(r"#define NAV_(\w+) ([0-9.]+)f", text)}
    o = barn.tuned_options()
    assert (const["V_MAX"], const["RAY_RANGE"], const["SECTOR_DEG"]) == (o["v_max"], o["ray_range"], o["ray_angle_deg"])
    assert (const["SLOW_DISTANCE"], const["MIN_FRACTION"]) == (o["slow_distance"], o["min_fraction"])


def test_a_failed_export_leaves_the_old_pair_and_no_temporaries(tmp_path, monkeypatch):
    # issue 20 item 5 ("every --out"): both files are written in full before either replaces its target
    from pathlib import Path

    from iaofc.fuzzy import paper_controller

    stem = tmp_path / "ctl"
    (tmp_path / "ctl.h").write_text("old h\n")
    (tmp_path / "ctl.c").write_text("old c\n")
    real_write = Path.write_text

    def failing(self, text, *a, **k):
        if self.name == "ctl.c.tmp":
            raise OSError(28, "No space left on device")
        return real_write(self, text, *a, **k)

    monkeypatch.setattr(Path, "write_text", failing)
    with pytest.raises(OSError, match="No space"):
        paper_controller(1).export_c(stem)
    monkeypatch.undo()
    assert (tmp_path / "ctl.h").read_text() == "old h\n" and (tmp_path / "ctl.c").read_text() == "old c\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ctl.c", "ctl.h"]
