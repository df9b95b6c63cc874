"""Benchmark: the C export of the paper's Table 1 controller against the library, side by side.

1. Host: ns per evaluation of the exported C (double and float, gcc -O2, one thread, one input
   vector at a time through <prefix>_evaluate_ws; double also with -O3) beside the library's (FuzzySystem.evaluate on a
   batch with threads=1, i.e. the native per-row cost without Python's per-call overhead, and
   one Python call per input vector), on the same 10,000 random inputs, best of --repeat interleaved passes,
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


class HostTimer:
    """The export compiled with a timing driver; each call times one pass over the rows."""

    def __init__(self, fis: fz.FuzzySystem, x: np.ndarray, real: str, folder: Path, opt: str = "-O2") -> None:
        folder.mkdir(parents=True, exist_ok=True)
        _, c = fis.export_c(folder / "fis", real=real, prefix="fis")
        (folder / "timer.c").write_text(TIMER)
        self.exe = folder / "timer"
        subprocess.run([host_cc(), "-std=c99", opt, "-o", str(self.exe), str(c), str(folder / "timer.c"), "-lm"],
                       check=True)
        self.data = folder / "rows.bin"
        self.data.write_bytes(np.ascontiguousarray(x, dtype=np.float64).tobytes())
        self.rows = len(x)

    def __call__(self) -> float:
        out = subprocess.run([str(self.exe), str(self.data), str(self.rows), "1"], capture_output=True, text=True,
                             check=True)
        return float(out.stdout)


def library_batch(fis: fz.FuzzySystem, x: np.ndarray) -> float:
    t = time.process_time_ns()
    fis.evaluate(x, threads=1)
    return (time.process_time_ns() - t) / len(x)


def library_single(fis: fz.FuzzySystem, rows: np.ndarray) -> float:
    t = time.process_time_ns()
    for row in rows:
        fis.evaluate(row)
    return (time.process_time_ns() - t) / len(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--controller", default="table1", choices=("table1", "table7", "tuned"))
    ap.add_argument("--rows", type=int, default=10000)
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    if host_cc() is None:
        sys.exit("bench_export_c: no host C compiler (gcc/cc)")
    fis = _controller(a.controller)
    x = random_inputs(fis, a.rows, seed=3)
    with tempfile.TemporaryDirectory() as tmp:
        timers = {"export double (gcc -O2)": HostTimer(fis, x, "double", Path(tmp) / "d2"),
                  "export double (gcc -O3)": HostTimer(fis, x, "double", Path(tmp) / "d3", "-O3"),
                  "export float  (gcc -O2)": HostTimer(fis, random_inputs(fis, a.rows, seed=3, real="float"), "float",
                                                       Path(tmp) / "f2")}
        fis.evaluate(x[:100], threads=1)
        lib = "library, batch, 1 thread"
        single = "library, one Python call a row"
        best: dict[str, float] = {}
        for _ in range(a.repeat):  # interleaved, so that changing load hits all alike
            for name, timer in timers.items():
                best[name] = min(best.get(name, np.inf), timer())
            best[lib] = min(best.get(lib, np.inf), library_batch(fis, x))
            best[single] = min(best.get(single, np.inf), library_single(fis, x[:1000]))
        print(f"controller {a.controller}: {fis.num_inputs} inputs, {fis.num_rules} rules, {fis.num_points}-point grid, "
              f"{fis.type_reduction}")
        print(f"host, CPU ns per evaluation (best of {a.repeat} interleaved passes over {a.rows} inputs):")
        for name, ns in best.items():
            ratio = "" if name.startswith("export") else (
                f"   export double -O2 / this = {best['export double (gcc -O2)'] / ns:.2f}")
            print(f"  {name:32s} {ns:8.1f}{ratio}")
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
