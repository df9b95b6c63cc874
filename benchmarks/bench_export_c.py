"""Benchmark: the C export of the paper's Table 1 controller against the library, side by side.

1. Host: ns per evaluation of the exported C (double and float, gcc -O2, one thread, one input
   vector at a time through <prefix>_evaluate_ws) beside the library's (FuzzySystem.evaluate on a
   batch with threads=1, i.e. the native per-row cost without Python's per-call overhead, and
   one Python call per input vector), on the same 10,000 random inputs, best of --repeat passes,
   CPU time; and the ratios.
2. Cortex-M4F under qemu-system-arm -M mps2-an386 (if arm-none-eabi-gcc and qemu-system-arm are
   installed): the float export's code size (arm-none-eabi-size of its object: code + const
   tables) and instructions per evaluation counted by qemu (-icount). Emulator figures are
   indicative: qemu counts instructions, not cycles (a Cortex-M4 runs most in one cycle; VFP
   divides and square roots take 14, loads 2, flash wait states add more).

    python benchmarks/bench_export_c.py [--controller table1|table7|tuned] [--repeat 5]
"""
from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from export_c_util import host_cc, random_inputs  # noqa: E402

import iaofc.fuzzy as fz  # noqa: E402

TIMER = r"""#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "fis.h"

/* argv: rows file (doubles), rows, repeats. Prints the best CPU ns per evaluation. */
int main(int argc, char **argv)
{
    FILE *f = fopen(argv[1], "rb");
    const int rows = atoi(argv[2]), reps = atoi(argv[3]);
    static double buf[FIS_NUM_INPUTS * 100000];
    static fis_real in[100000][FIS_NUM_INPUTS];
    fis_workspace ws;
    fis_real y[FIS_NUM_OUTPUTS];
    volatile double sink = 0;
    double best = 1e300;
    int r, i, k;
    if (!f || rows > 100000 || fread(buf, sizeof(double), (size_t)rows * FIS_NUM_INPUTS, f) != (size_t)rows * FIS_NUM_INPUTS)
        return 1;
    for (r = 0; r < rows; ++r)
        for (i = 0; i < FIS_NUM_INPUTS; ++i) in[r][i] = (fis_real)buf[r * FIS_NUM_INPUTS + i];
    for (k = 0; k < reps; ++k) {
        struct timespec a, b;
        double ns;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &a);
        for (r = 0; r < rows; ++r) {
            fis_evaluate_ws(&ws, in[r], y);
            sink += y[0];
        }
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &b);
        ns = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / rows;
        if (ns < best) best = ns;
    }
    printf("%.3f\n", best);
    return 0;
}
"""


def _controller(name: str) -> fz.FuzzySystem:
    if name == "tuned":
        from iaofc.sim import barn

        return barn.controller("tuned").system
    return fz.paper_controller(1 if name == "table1" else 7)


def host_ns(fis: fz.FuzzySystem, x: np.ndarray, real: str, folder: Path, repeat: int) -> float:
    folder.mkdir(parents=True, exist_ok=True)
    _, c = fis.export_c(folder / "fis", real=real, prefix="fis")
    (folder / "timer.c").write_text(TIMER)
    exe = folder / "timer"
    subprocess.run([host_cc(), "-std=c99", "-O2", "-o", str(exe), str(c), str(folder / "timer.c"), "-lm"], check=True)
    data = folder / "rows.bin"
    data.write_bytes(np.ascontiguousarray(x, dtype=np.float64).tobytes())
    out = subprocess.run([str(exe), str(data), str(len(x)), str(repeat)], capture_output=True, text=True, check=True)
    return float(out.stdout)


def library_ns(fis: fz.FuzzySystem, x: np.ndarray, repeat: int) -> tuple[float, float]:
    """(batch with threads=1, one Python call per row), best CPU ns per evaluation."""
    fis.evaluate(x[:100], threads=1)
    batch = []
    for _ in range(repeat):
        t = time.process_time_ns()
        fis.evaluate(x, threads=1)
        batch.append((time.process_time_ns() - t) / len(x))
    rows = x[:2000]
    single = []
    for _ in range(repeat):
        t = time.process_time_ns()
        for row in rows:
            fis.evaluate(row)
        single.append((time.process_time_ns() - t) / len(rows))
    return min(batch), min(single)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controller", default="table1", choices=("table1", "table7", "tuned"))
    ap.add_argument("--rows", type=int, default=10000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    if host_cc() is None:
        sys.exit("bench_export_c: no host C compiler (gcc/cc)")
    fis = _controller(a.controller)
    x = random_inputs(fis, a.rows, seed=3)
    with tempfile.TemporaryDirectory() as tmp:
        d = host_ns(fis, x, "double", Path(tmp) / "double", a.repeat)
        f = host_ns(fis, random_inputs(fis, a.rows, seed=3, real="float"), "float", Path(tmp) / "float", a.repeat)
        lib_batch, lib_single = library_ns(fis, x, a.repeat)
        print(f"controller {a.controller}: {fis.num_inputs} inputs, {fis.num_rules} rules, {fis.num_points}-point grid, "
              f"{fis.type_reduction}")
        print("host, CPU ns per evaluation (best of %d passes over %d inputs):" % (a.repeat, a.rows))
        print(f"  export double (gcc -O2)         {d:9.1f}")
        print(f"  export float  (gcc -O2)         {f:9.1f}")
        print(f"  library, batch, 1 thread        {lib_batch:9.1f}   export double / library = {d / lib_batch:.2f}")
        print(f"  library, one Python call a row  {lib_single:9.1f}   export double / library = {d / lib_single:.3f}")
        missing = [t for t in ("arm-none-eabi-gcc", "arm-none-eabi-size", "qemu-system-arm") if shutil.which(t) is None]
        if missing:
            print(f"Cortex-M4F: skipped (missing {', '.join(missing)})")
            return
        from export_c_arm import run_on_cortex_m4f

        xf = random_inputs(fis, 100, seed=5, real="float")
        r = run_on_cortex_m4f(fis, xf, Path(tmp) / "arm", bench_rows=1000)
        print("Cortex-M4F (float, arm-none-eabi-gcc -O2 -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard):")
        print(f"  export object: {r.text_bytes} bytes of code + const tables, {r.data_bytes} bytes of data/bss; "
              f"workspace {r.stack_workspace_bytes} bytes (stack or caller's)")
        print(f"  test program with newlib's libm: {r.elf_text_bytes} bytes of flash")
        print(f"  qemu -icount: {r.instructions_per_eval:.0f} instructions per evaluation "
              "(indicative: instructions, not cycles)")


if __name__ == "__main__":
    main()
