"""Run a float export on an emulated Cortex-M4F: cross-compile it with arm-none-eabi-gcc
(-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard) with the bare-metal start-up of
examples/embedded/qemu/, run it under qemu-system-arm -M mps2-an386 with semihosting, read its
outputs back. Also measures: the export's code size (arm-none-eabi-size) and instructions per
evaluation counted by qemu (-icount shift=0: one instruction = 1 ns of virtual time, read
through SysTick and calibrated with a loop of known length). Used by tests/python/test_export_c.py
and benchmarks/bench_export_c.py."""

from __future__ import annotations

import dataclasses
import struct
import subprocess
from pathlib import Path

import numpy as np

import iaofc.fuzzy as fz
from iaofc.fuzzy.export_c import export_c

from export_c_util import tool_env

ROOT = Path(__file__).resolve().parents[2]
QEMU_DIR = ROOT / "examples" / "embedded" / "qemu"
ARM_FLAGS = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-O2",
             "-std=c99", "-Wall", "-Wextra", "-Werror", "-ffunction-sections", "-fdata-sections"]


@dataclasses.dataclass
class ArmRun:
    y: np.ndarray          # (rows, outputs)
    y_l: np.ndarray
    y_r: np.ndarray
    status: np.ndarray     # (rows, 2): return codes of evaluate and evaluate_interval_ws
    text_bytes: int        # the export's object: .text (code + const tables)
    data_bytes: int        # .data + .bss (0: no global mutable state)
    elf_text_bytes: int    # the whole test program, with newlib's math functions
    instructions_per_eval: float | None
    stack_workspace_bytes: int  # sizeof(<prefix>_workspace)


def _hex_float(v: float) -> str:
    return float(v).hex() + "f"


MAIN = r"""/* Runs the exported system on ROWS fixed inputs and prints per row the two return codes and
   the bits of y, y_l, y_r of every output; then times BENCH evaluations with SysTick. */
#include <stdint.h>
#include <string.h>

#include "semihost.h"
#include "fis.h"

#define ROWS NROWS
#define BENCH NBENCH
static const float X[ROWS][FIS_NUM_INPUTS] = {
XDATA
};

static char line[32 + 30 * FIS_NUM_OUTPUTS];

static char *put_hex(char *p, uint32_t v)
{
    int i;
    for (i = 0; i < 8; ++i) *p++ = "0123456789abcdef"[(v >> (28 - 4 * i)) & 15u];
    *p++ = ' ';
    return p;
}

static uint32_t bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

/* SysTick ticks taken by f (the 24-bit counter counts down from its reload value). */
static uint32_t ticks_of(void (*f)(void))
{
    uint32_t a, b;
    SYST_CSR = 0;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5; /* enable, processor clock */
    a = SYST_CVR;
    f();
    b = SYST_CVR;
    SYST_CSR = 0;
    return (a - b) & 0xFFFFFFu;
}

#define CALIB_LOOPS 1000000u
static void calibration_loop(void)
{
    /* Exactly 2 instructions per iteration. */
    uint32_t n = CALIB_LOOPS;
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
}

static fis_workspace ws;
static volatile float sink;
static void bench_loop(void)
{
    float y[FIS_NUM_OUTPUTS];
    int k;
    for (k = 0; k < BENCH; ++k) {
        (void)fis_evaluate_ws(&ws, X[k % ROWS], y);
        sink = y[0];
    }
}

int main(void)
{
    float y[FIS_NUM_OUTPUTS], yl[FIS_NUM_OUTPUTS], yr[FIS_NUM_OUTPUTS];
    int r, o, s1, s2;
    char *p;
    for (r = 0; r < ROWS; ++r) {
        s1 = fis_evaluate(X[r], y);
        s2 = fis_evaluate_interval_ws(&ws, X[r], yl, yr);
        p = line;
        *p++ = 'R';
        *p++ = ' ';
        p = put_hex(p, (uint32_t)s1);
        p = put_hex(p, (uint32_t)s2);
        for (o = 0; o < FIS_NUM_OUTPUTS; ++o) {
            p = put_hex(p, bits(y[o]));
            p = put_hex(p, bits(yl[o]));
            p = put_hex(p, bits(yr[o]));
        }
        *p++ = '\n';
        *p = 0;
        sh_write0(line);
    }
    if (BENCH > 0) {
        p = line;
        *p++ = 'T';
        *p++ = ' ';
        p = put_hex(p, ticks_of(calibration_loop));
        p = put_hex(p, ticks_of(bench_loop));
        p = put_hex(p, (uint32_t)sizeof(fis_workspace));
        *p++ = '\n';
        *p = 0;
        sh_write0(line);
    }
    return 0;
}
"""

CALIB_INSTRUCTIONS = 2 * 1_000_000


def _size(path: Path) -> tuple[int, int]:
    out = subprocess.run(["arm-none-eabi-size", str(path)], capture_output=True, text=True, env=tool_env(), check=True).stdout
    text, data, bss = (int(v) for v in out.splitlines()[1].split()[:3])
    return text, data + bss


def run_on_cortex_m4f(fis: fz.FuzzySystem, x: np.ndarray, folder: Path, *, bench_rows: int = 0,
                      timeout: float = 120.0) -> ArmRun:
    """Export fis (float), build the program for rows x, run it under qemu, parse its output.
    bench_rows > 0 also times that many evaluations (instructions per evaluation)."""
    folder.mkdir(parents=True, exist_ok=True)
    _, c = export_c(fis, folder / "fis", real="float", prefix="fis")
    rows = ",\n".join("    {" + ", ".join(_hex_float(v) for v in row) + "}" for row in np.asarray(x, dtype=np.float32))
    main = (MAIN.replace("NROWS", str(len(x))).replace("NBENCH", str(int(bench_rows))).replace("XDATA", rows))
    (folder / "main.c").write_text(main)
    obj = folder / "fis.o"
    subprocess.run(["arm-none-eabi-gcc", *ARM_FLAGS, "-pedantic", "-c", str(c), "-o", str(obj)], check=True,
                   capture_output=True, text=True, env=tool_env())
    elf = folder / "main.elf"
    subprocess.run(["arm-none-eabi-gcc", *ARM_FLAGS, f"-I{QEMU_DIR}", f"-I{folder}", "-nostartfiles",
                    "--specs=nosys.specs", "-Wl,--gc-sections", "-T", str(QEMU_DIR / "mps2_an386.ld"),
                    str(QEMU_DIR / "startup.c"), str(folder / "main.c"), str(obj), "-lm", "-o", str(elf)],
                   check=True, capture_output=True, text=True, env=tool_env())
    proc = subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
                           "-icount", "shift=0", "-semihosting-config", "enable=on,target=native", "-kernel", str(elf)],
                          capture_output=True, text=True, env=tool_env(), timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"qemu exited with {proc.returncode}: {proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    m = fis.num_outputs
    res, ipe, ws_bytes = [], None, 0
    for ln in (proc.stdout + proc.stderr).splitlines():  # qemu writes semihosting output to stderr
        f = ln.split()
        if f and f[0] == "R":
            res.append([int(f[1], 16), int(f[2], 16)] + [struct.unpack("<f", struct.pack("<I", int(h, 16)))[0] for h in f[3:]])
        elif f and f[0] == "T":
            calib, bench, ws_bytes = int(f[1], 16), int(f[2], 16), int(f[3], 16)
            ipe = bench * (CALIB_INSTRUCTIONS / calib) / bench_rows
    if len(res) != len(x):
        raise RuntimeError(f"expected {len(x)} result lines, got {len(res)}: {proc.stdout[-2000:]}")
    a = np.array(res, dtype=np.float64)
    status = a[:, :2].astype(np.int64)
    status[status >= 2**31] -= 2**32
    text, data = _size(obj)
    elf_text, _ = _size(elf)
    return ArmRun(a[:, 2:2 + 3 * m:3], a[:, 3:2 + 3 * m:3], a[:, 4:2 + 3 * m:3], status, text, data, elf_text, ipe,
                  ws_bytes)
