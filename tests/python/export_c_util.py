"""Helpers shared by tests/python/test_export_c.py and benchmarks/bench_export_c.py: random
systems covering every MF shape, type reducer and defuzzifier; a host driver program that
evaluates an exported system on binary rows read from stdin; the error measure."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

import iaofc.fuzzy as fz
from iaofc.fuzzy.export_c import export_c

CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2"]
INPUT_SHAPES = ("gaussmf", "gauss2mf", "gbellmf", "trimf", "trapmf", "sigmf", "dsigmf", "psigmf",
                "smf", "zmf", "pimf", "linsmf", "linzmf")
REDUCERS = ("karnikmendel", "ekm", "iasc", "eiasc", "exact", "nietan")
MAMDANI_T1 = ("centroid", "bisector", "mom", "som", "lom")
SUGENO_T1 = ("wtaver", "wtsum")


def tool_env() -> dict:
    """The environment for the compilers, the drivers and qemu: without the sanitizer run's
    LD_PRELOAD (it instruments the library under test, not these tools)."""
    return {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def host_cc() -> str | None:
    return shutil.which("gcc") or shutil.which("cc")


def _params(rng: np.random.Generator, shape: str, lo: float, hi: float) -> list[float]:
    w = hi - lo
    u = lambda: float(rng.uniform(lo, hi))  # noqa: E731
    srt = lambda k: sorted(u() for _ in range(k))  # noqa: E731
    if shape == "gaussmf":
        return [float(rng.uniform(0.05, 0.4) * w), u()]
    if shape == "gauss2mf":
        return [float(rng.uniform(0.05, 0.3) * w), u(), float(rng.uniform(0.05, 0.3) * w), u()]
    if shape == "gbellmf":
        return [float(rng.choice([-1, 1]) * rng.uniform(0.1, 0.4) * w), float(rng.uniform(0.5, 3)), u()]
    if shape == "trimf":
        a, b, c = srt(3)
        return [a, b, c] if a < c else [a, b, c + 0.1 * w]
    if shape in ("trapmf", "pimf"):
        p = srt(4)
        if shape == "pimf" and rng.random() < 0.2:
            p = [p[0], p[0], p[3], p[3]]  # MATLAB's step case
        return p
    if shape == "sigmf":
        return [float(rng.choice([-1, 1]) * rng.uniform(2, 20) / w), u()]
    if shape in ("dsigmf", "psigmf"):
        return [float(rng.uniform(2, 20) / w), u(), float(rng.uniform(2, 20) / w), u()]
    if shape in ("smf", "zmf", "linsmf", "linzmf"):
        a, b = srt(2)
        return [a, a] if rng.random() < 0.15 else [a, b]
    raise AssertionError(shape)


def random_system(seed: int, *, kind: str = "mamdani", type2: bool = True, method: str = "karnikmendel",
                  defuzz: str | None = None, shapes: tuple[str, ...] = INPUT_SHAPES) -> fz.FuzzySystem:
    """A random system using every shape in ``shapes`` (inputs and, for Mamdani, outputs), random
    operators, NOT antecedents/consequents, OR rules, weights, don't-cares and an all-don't-care rule."""
    rng = np.random.default_rng(seed)
    mamdani = kind == "mamdani"
    ops = dict(and_method=str(rng.choice(["min", "prod"])), or_method=str(rng.choice(["max", "probor"])))
    if mamdani:
        ops.update(imp_method=str(rng.choice(["min", "prod"])), agg_method=str(rng.choice(["max", "sum", "probor"])),
                   num_points=int(rng.choice([37, 64, 101])))
    f = fz.FuzzySystem(f"random{seed}", kind, type2, type_reduction=method, defuzz_method=defuzz, **ops)
    n_in = int(rng.integers(2, 4))
    order = list(shapes) * 2
    rng.shuffle(order)
    per = int(np.ceil(len(shapes) / n_in))
    for i in range(n_in):
        lo = float(rng.uniform(-5, 0))
        hi = lo + float(rng.uniform(0.5, 10))
        f.add_input(f"in{i}", (lo, hi))
        for t, shape in enumerate(order[i * per:(i + 1) * per] or ["gaussmf"]):
            lag = [float(rng.uniform(0, 0.5)), float(rng.uniform(0, 0.5))] if type2 else 0.0
            scale = float(rng.uniform(0.3, 1)) if type2 else 1.0
            f.add_mf(f"in{i}", f"t{t}", shape, _params(rng, shape, lo, hi), scale=scale, lag=lag)
    n_out = int(rng.integers(1, 3))
    for o in range(n_out):
        lo = float(rng.uniform(-3, 0))
        hi = lo + float(rng.uniform(0.5, 6))
        f.add_output(f"out{o}", (lo, hi))
        for t in range(int(rng.integers(3, 6))):
            if mamdani:
                shape = order[(o * 5 + t) % len(order)]
                lag = [float(rng.uniform(0, 0.5)), float(rng.uniform(0, 0.5))] if type2 else 0.0
                scale = float(rng.uniform(0.3, 1)) if type2 else 1.0
                f.add_mf(f"out{o}", f"o{t}", shape, _params(rng, shape, lo, hi), scale=scale, lag=lag)
            elif rng.random() < 0.5:
                f.add_mf(f"out{o}", f"o{t}", "constant", [float(rng.uniform(lo, hi))])
            else:
                f.add_mf(f"out{o}", f"o{t}", "linear", [float(v) for v in rng.uniform(-1, 1, n_in + 1)])
    for _ in range(int(rng.integers(8, 16))):
        ants = []
        for i in range(n_in):
            k = len(f.inputs[i].mfs)
            a = 0 if rng.random() < 0.3 else int(rng.integers(1, k + 1))
            ants.append(-a if a and rng.random() < 0.15 else a)
        cons = []
        for o in range(n_out):
            k = len(f.outputs[o].mfs)
            c = 0 if rng.random() < 0.1 else int(rng.integers(1, k + 1))
            cons.append(-c if mamdani and c and rng.random() < 0.1 else c)
        weight = 1.0 if rng.random() < 0.5 else float(rng.uniform(0.2, 1))
        f.add_rule(ants, cons, weight=weight, connective="or" if rng.random() < 0.3 else "and")
    f.add_rule([0] * n_in, [1] * n_out, weight=0.05, connective="and")  # fires always, at its weight
    return f


def random_inputs(fis: fz.FuzzySystem, n: int, seed: int, real: str = "double") -> np.ndarray:
    """n input rows uniform over each range widened by 10% each side (outside the range too);
    float32-representable for a float export (the target's inputs are floats)."""
    rng = np.random.default_rng(seed)
    cols = []
    for v in fis.inputs:
        lo, hi = v.range
        pad = 0.1 * (hi - lo)
        cols.append(rng.uniform(lo - pad, hi + pad, n))
    x = np.column_stack(cols)
    return x.astype(np.float32).astype(np.float64) if real == "float" else x


DRIVER = r"""/* Test driver: rows of NUM_INPUTS doubles on stdin -> per row, per output y, y_l, y_r and
   the two return codes, as doubles on stdout. */
#include <stdio.h>
#include "STEM.h"

int main(void)
{
    double row[PU_NUM_INPUTS > 0 ? PU_NUM_INPUTS : 1], res[3 * PU_NUM_OUTPUTS + 2];
    P_real in[PU_NUM_INPUTS > 0 ? PU_NUM_INPUTS : 1], y[PU_NUM_OUTPUTS], yl[PU_NUM_OUTPUTS], yr[PU_NUM_OUTPUTS];
    P_workspace ws;
    int i, o, s1, s2;
    while (fread(row, sizeof(double), PU_NUM_INPUTS, stdin) == PU_NUM_INPUTS) {
        for (i = 0; i < PU_NUM_INPUTS; ++i) in[i] = (P_real)row[i];
        s1 = P_evaluate(in, y);
        s2 = P_evaluate_interval_ws(&ws, in, yl, yr);
        for (o = 0; o < PU_NUM_OUTPUTS; ++o) {
            res[3 * o] = y[o];
            res[3 * o + 1] = yl[o];
            res[3 * o + 2] = yr[o];
        }
        res[3 * PU_NUM_OUTPUTS] = s1;
        res[3 * PU_NUM_OUTPUTS + 1] = s2;
        if (fwrite(res, sizeof(double), 3 * PU_NUM_OUTPUTS + 2, stdout) != 3 * PU_NUM_OUTPUTS + 2) return 1;
    }
    return 0;
}
"""


class HostExport:
    """An exported system compiled with the host's C compiler into a batch driver."""

    def __init__(self, fis: fz.FuzzySystem, folder: Path, real: str = "double", prefix: str = "fis",
                 extra_flags: tuple[str, ...] = ()) -> None:
        cc = host_cc()
        assert cc is not None, "no host C compiler"
        self.fis, self.real = fis, real
        folder.mkdir(parents=True, exist_ok=True)
        stem = folder / prefix
        h, c = export_c(fis, stem, real=real, prefix=prefix)
        self.header, self.source = h, c
        drv = folder / f"{prefix}_driver.c"
        drv.write_text(DRIVER.replace("STEM", prefix).replace("PU_", prefix.upper() + "_").replace("P_", prefix + "_"))
        self.exe = folder / f"{prefix}_driver"
        proc = subprocess.run([cc, *CFLAGS, *extra_flags, "-o", str(self.exe), str(c), str(drv), "-lm"],
                              capture_output=True, text=True, env=tool_env())
        assert proc.returncode == 0, f"the export of {fis.name!r} does not compile:\n{proc.stderr}"
        self.num_outputs = fis.num_outputs

    def run(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(y, y_l, y_r) each (rows, outputs), and the return codes (rows, 2)."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        out = subprocess.run([str(self.exe)], input=x.tobytes(), capture_output=True, check=True, env=tool_env()).stdout
        m = self.num_outputs
        res = np.frombuffer(out, dtype=np.float64).reshape(x.shape[0], 3 * m + 2)
        return res[:, 0:3 * m:3], res[:, 1:3 * m:3], res[:, 2:3 * m:3], res[:, 3 * m:].astype(int)


def output_scale(fis: fz.FuzzySystem, lib: np.ndarray) -> np.ndarray:
    """Per output the scale errors are relative to: the range width (Mamdani), or the largest
    |output| seen when that is larger (Sugeno outputs may leave their range)."""
    widths = np.array([v.range[1] - v.range[0] for v in fis.outputs])
    return np.maximum(widths, np.abs(lib).max(axis=0))


def relative_error(fis: fz.FuzzySystem, got: np.ndarray, lib: np.ndarray) -> float:
    """max |got - lib| / max(|lib|, scale of the output) over rows and outputs."""
    scale = np.maximum(output_scale(fis, lib), np.finfo(float).tiny)  # a Sugeno [0, 0] giving only 0
    return float((np.abs(got - lib) / np.maximum(np.abs(lib), scale)).max())
