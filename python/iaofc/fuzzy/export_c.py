"""Export a :class:`~iaofc.fuzzy.FuzzySystem` as dependency-free C99 source (``<stem>.h``, ``<stem>.c``).

The generated code evaluates the system the way the engine does (cpp/iaofc/fuzzy/): the same
membership shapes (lower MFs by scale and lag), AND/OR/implication/aggregation operators, output
grid, type reducer (the system's ``type_reduction``), type-1 defuzzifier and Sugeno consequents,
with the same operations in the same order wherever the order changes a result (only the grid
sums are added in another order). It needs nothing beyond ``<math.h>``: the system's parameters are
``static const`` tables (the output MFs sampled on the output grid, as the engine caches them),
scratch memory is a caller-owned workspace struct of compile-time size (the plain entry points
keep it on the stack), nothing allocates, nothing is global and mutable, nothing recurses.

Non-finite inputs: the library raises; C has no exceptions, so the export returns the (1-based)
index of the first non-finite input and writes the middle of each output's range (the value the
engine gives when no rule fires). Inputs outside their range are not clipped (neither does the
library). See docs/fuzzy.md, "Exporting to C".
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .system import FuzzySystem

__all__ = ["export_c", "REALS"]

#: The floating-point types the export can compute in.
REALS = ("double", "float")

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INF = math.inf
# Largest magnitude a float export takes for parameters and ranges: sums over up to 1e6 grid
# points of range * membership then stay far below FLT_MAX (3.4e38).
_FLOAT_MAX_MAGNITUDE = 1e30

# Shape name -> C enumerator (only the shapes a system uses are emitted).
_SHAPE_ENUM = {
    "gaussmf": "SHAPE_GAUSS", "gauss2mf": "SHAPE_GAUSS2", "gbellmf": "SHAPE_GBELL", "trimf": "SHAPE_TRI",
    "trapmf": "SHAPE_TRAP", "sigmf": "SHAPE_SIG", "dsigmf": "SHAPE_DSIG", "psigmf": "SHAPE_PSIG",
    "smf": "SHAPE_S", "zmf": "SHAPE_Z", "pimf": "SHAPE_PI", "linsmf": "SHAPE_LINS", "linzmf": "SHAPE_LINZ",
}


def _core(shape: str, p: tuple[float, ...]) -> tuple[float, float]:
    """The core [left, right] that splits an MF's two lag sides (membership.cpp's core_left_of /
    core_right_of)."""
    if shape == "gaussmf":
        return p[1], p[1]
    if shape == "gauss2mf":
        return (p[1], p[3]) if p[1] <= p[3] else (0.5 * (p[1] + p[3]),) * 2
    if shape == "gbellmf":
        return p[2], p[2]
    if shape == "trimf":
        return p[1], p[1]
    if shape in ("trapmf", "pimf"):
        return p[1], p[2]
    if shape == "sigmf":
        return (_INF, _INF) if p[0] >= 0.0 else (-_INF, -_INF)
    if shape in ("dsigmf", "psigmf"):
        return (0.5 * (p[1] + p[3]),) * 2
    if shape in ("smf", "linsmf"):
        return p[1], _INF
    if shape in ("zmf", "linzmf"):
        return -_INF, p[0]
    raise ValueError(f"export_c: shape {shape!r} has no core")  # pragma: no cover (validated shapes)


class _Writer:
    """Number formatting for one real type."""

    def __init__(self, real: str) -> None:
        self.real = real
        self.is_float = real == "float"

    def num(self, v: float, what: str = "") -> str:
        v = float(v)
        if math.isinf(v):
            return "INFINITY" if v > 0 else "-INFINITY"
        if self.is_float:
            if abs(v) > _FLOAT_MAX_MAGNITUDE and what:
                raise ValueError(f"export_c: {what} = {v!r} is too large for a float export "
                                 f"(|value| <= {_FLOAT_MAX_MAGNITUDE:g}); export with real='double'")
            f = float(np.float32(v))
            s = f"{f:.9g}"
        else:
            s = repr(v)
        if not any(ch in s for ch in ".en"):
            s += ".0"
        return s + ("f" if self.is_float else "")

    def row(self, values: Any, what: str = "", per_line: int = 6) -> str:
        items = [self.num(v, what) for v in values]
        lines = [", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line)]
        return ",\n    ".join(lines)


def _c_comment(text: str) -> str:
    """Text made safe inside a C block comment (and printable ASCII)."""
    s = text.replace("*/", "* /").replace("/*", "/ *")
    return "".join(ch if 32 <= ord(ch) < 127 else "?" for ch in s)


def _c_string(text: str) -> str:
    out = []
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif 32 <= ord(ch) < 127 and ch != "?":  # no trigraphs
            out.append(ch)
        else:
            out.extend(f"\\{b:03o}" for b in ch.encode("utf-8"))
    return '"' + "".join(out) + '"'


def _ident(name: str) -> str:
    s = re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_").upper()
    if not s:
        s = "X"
    if s[0].isdigit():
        s = "V" + s  # not "_": _X names are reserved in C
    return s


def _unique(names: list[str]) -> list[str]:
    seen: dict[str, int] = {}
    out = []
    for n in names:
        if n in seen:
            seen[n] += 1
            n2 = f"{n}_{seen[n]}"
            while n2 in seen:
                seen[n] += 1
                n2 = f"{n}_{seen[n]}"
            seen[n2] = 1
            out.append(n2)
        else:
            seen[n] = 1
            out.append(n)
    return out


# ---------------------------------------------------------------- C building blocks

_SHAPE_CODE = {
    "SHAPE_GAUSS": "    case SHAPE_GAUSS: return gauss(x, p[0], p[1]);",
    "SHAPE_GAUSS2": """    case SHAPE_GAUSS2: {
        const real f1 = x < p[1] ? gauss(x, p[0], p[1]) : ONE;
        const real f2 = x > p[3] ? gauss(x, p[2], p[3]) : ONE;
        return f1 * f2;
    }""",
    "SHAPE_GBELL": """    case SHAPE_GBELL: {
        const real t = R_FABS((x - p[2]) / p[0]);
        return ONE / (ONE + R_POW(t, TWO * p[1]));
    }""",
    "SHAPE_TRI": """    case SHAPE_TRI:
        if (x < p[1]) return x <= p[0] ? ZERO : (x - p[0]) / (p[1] - p[0]);
        if (x > p[1]) return x >= p[2] ? ZERO : (p[2] - x) / (p[2] - p[1]);
        return ONE;""",
    "SHAPE_TRAP": """    case SHAPE_TRAP:
        if (x < p[1]) return x <= p[0] ? ZERO : (x - p[0]) / (p[1] - p[0]);
        if (x > p[2]) return x >= p[3] ? ZERO : (p[3] - x) / (p[3] - p[2]);
        return ONE;""",
    "SHAPE_SIG": "    case SHAPE_SIG: return sig(x, p[0], p[1]);",
    "SHAPE_DSIG": "    case SHAPE_DSIG: return R_FABS(sig(x, p[0], p[1]) - sig(x, p[2], p[3]));",
    "SHAPE_PSIG": "    case SHAPE_PSIG: return sig(x, p[0], p[1]) * sig(x, p[2], p[3]);",
    "SHAPE_S": "    case SHAPE_S: return smf(x, p[0], p[1]);",
    "SHAPE_Z": "    case SHAPE_Z: return zmf(x, p[0], p[1]);",
    "SHAPE_PI": "    case SHAPE_PI: return smf(x, p[0], p[1]) * zmf(x, p[2], p[3]);",
    "SHAPE_LINS": """    case SHAPE_LINS:
        if (x <= p[0]) return x < p[0] || p[0] < p[1] ? ZERO : ONE;
        return x >= p[1] ? ONE : (x - p[0]) / (p[1] - p[0]);""",
    "SHAPE_LINZ": """    case SHAPE_LINZ:
        if (x >= p[1]) return x > p[1] || p[0] < p[1] ? ZERO : ONE;
        return x <= p[0] ? ONE : (p[1] - x) / (p[1] - p[0]);""",
}

_GAUSS = """/* gaussmf: exp(-((x - c) / sigma)^2 / 2). */
static real gauss(real x, real sigma, real c)
{
    const real d = (x - c) / sigma;
    return R_EXP(-HALF * d * d);
}
"""
_SIG = """/* sigmf: 1 / (1 + exp(-a (x - c))). */
static real sig(real x, real a, real c)
{
    return ONE / (ONE + R_EXP(-a * (x - c)));
}
"""
_SMF = """/* smf (MATLAB's): a step at (a + b) / 2 when a == b. */
static real smf(real x, real a, real b)
{
    real m, t;
    if (!(a < b)) return x >= HALF * (a + b) ? ONE : ZERO;
    if (x <= a) return ZERO;
    if (x >= b) return ONE;
    m = HALF * (a + b);
    if (x <= m) {
        t = (x - a) / (b - a);
        return TWO * t * t;
    }
    t = (x - b) / (b - a);
    return ONE - TWO * t * t;
}
"""
_ZMF = """/* zmf (MATLAB's): a step at (a + b) / 2 when a == b. */
static real zmf(real x, real a, real b)
{
    real m, t;
    if (!(a < b)) return x <= HALF * (a + b) ? ONE : ZERO;
    if (x <= a) return ONE;
    if (x >= b) return ZERO;
    m = HALF * (a + b);
    if (x <= m) {
        t = (x - a) / (b - a);
        return ONE - TWO * t * t;
    }
    t = (b - x) / (b - a);
    return TWO * t * t;
}
"""

# Type reduction (type_reducer.cpp), on a trimmed set: U[0] > 0, U[n-1] > 0, sum L > 0, n >= 1.
_TR_PART = """/* Sums of x U, U, x L, L over a range of points. */
typedef struct { real xu, u, xl, l; } part;
"""
_TR_PART_ADD = """/* Adds points [b, e) to s. */
static void part_add(part *s, const real *x, const real *L, const real *U, int b, int e)
{
    int i;
    for (i = b; i < e; ++i) {
        s->xu += x[i] * U[i];
        s->u += U[i];
        s->xl += x[i] * L[i];
        s->l += L[i];
    }
}
"""
_TR_PART_OF = """/* The sums over points [b, e). */
static part part_of(const real *x, const real *L, const real *U, int b, int e)
{
    part s = {0, 0, 0, 0};
    part_add(&s, x, L, U, b, e);
    return s;
}
"""
_TR_VALUES = """/* y_l when the prefix (sums pre) takes U and the rest L; t: totals. Only L is subtracted
   from totals, so no denominator is formed by cancellation. */
static real left_value(const part *pre, const sums *t)
{
    return (pre->xu + (t->xl - pre->xl)) / (pre->u + (t->l - pre->l));
}

/* y_r when the suffix (sums suf) takes U and the head L. */
static real right_value(const part *suf, const sums *t)
{
    return ((t->xl - suf->xl) + suf->xu) / ((t->l - suf->l) + suf->u);
}
"""
# What each type reducer needs, in order of definition.
_TR_NEEDS = {
    "karnikmendel": ("add", "of", "values", "switch"),
    "ekm": ("add", "of", "values", "switch"),
    "iasc": ("add", "of", "values", "iasc_left"),
    "eiasc": ("add", "values", "iasc_left"),
    "exact": ("values",),
    "nietan": (),
}

_TR_SWITCH = """/* Switch index: the largest k in [1, n-1] with x[k-1] <= c, from an interpolated guess. */
static int switch_index(const real *x, int n, real c)
{
    int k;
    if (!(c >= x[0])) {
        k = 0;
    } else if (c >= x[n - 1]) {
        k = n;
    } else {
        const real g = (c - x[0]) / (x[n - 1] - x[0]) * (real)(n - 1);
        k = (int)g + 1;
        if (k > n - 1) k = n - 1;
        while (k < n && x[k] <= c) ++k;
        while (k > 0 && x[k - 1] > c) --k;
    }
    return k < 1 ? 1 : (k > n - 1 ? n - 1 : k);
}

/* The Karnik-Mendel iteration for y_l from switch point k (at most n + 1 steps). */
static real km_left(const real *x, const real *L, const real *U, int n, int k, const sums *t)
{
    part pre = part_of(x, L, U, 0, k);
    real y = left_value(&pre, t);
    int it, k2;
    for (it = 0; it <= n; ++it) {
        k2 = switch_index(x, n, y);
        if (k2 == k) break;
        if (k2 > k) part_add(&pre, x, L, U, k, k2);
        else pre = part_of(x, L, U, 0, k2);
        k = k2;
        y = left_value(&pre, t);
    }
    return y;
}

/* The same for y_r. */
static real km_right(const real *x, const real *L, const real *U, int n, int k, const sums *t)
{
    part suf = part_of(x, L, U, k, n);
    real y = right_value(&suf, t);
    int it, k2;
    for (it = 0; it <= n; ++it) {
        k2 = switch_index(x, n, y);
        if (k2 == k) break;
        if (k2 < k) part_add(&suf, x, L, U, k2, k);
        else suf = part_of(x, L, U, k2, n);
        k = k2;
        y = right_value(&suf, t);
    }
    return y;
}
"""

_TR_IASC_LEFT = """/* IASC's y_l: give points their upper weight from the left while x_i lies below the average. */
static real iasc_left(const real *x, const real *L, const real *U, int n, const sums *t)
{
    part pre = {0, 0, 0, 0};
    real y = t->l > ZERO ? t->xl / t->l : INFINITY;
    int i;
    for (i = 0; i < n; ++i) {
        if (x[i] >= y) break;
        part_add(&pre, x, L, U, i, i + 1);
        y = left_value(&pre, t);
    }
    return y;
}
"""

_TR_METHODS = {
    "karnikmendel": """/* Karnik-Mendel (2001), started at the centroid of the mean weights (L + U) / 2. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    int k0;
    if (n == 1) {
        *y_l = *y_r = x[0];
        return;
    }
    k0 = switch_index(x, n, (t->xl + t->xu) / (t->l + t->u));
    *y_l = km_left(x, L, U, n, k0, t);
    *y_r = km_right(x, L, U, n, k0, t);
}
""",
    "ekm": """/* Enhanced KM (Wu & Mendel 2009): started at round(n / 2.4) for y_l, round(n / 1.7) for y_r. */
static int ekm_start(int n, double div)
{
    long k = lround((double)n / div);
    return (int)(k < 1 ? 1 : (k > n - 1 ? n - 1 : k));
}

static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    if (n == 1) {
        *y_l = *y_r = x[0];
        return;
    }
    *y_l = km_left(x, L, U, n, ekm_start(n, 2.4), t);
    *y_r = km_right(x, L, U, n, ekm_start(n, 1.7), t);
}
""",
    "iasc": """/* IASC (Duran, Bernal & Melgarejo 2008): both ends searched from the left. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    real a = t->xu, b = t->u, d;
    int k = 0;
    part suf;
    for (; k + 1 < n; ++k) {
        d = U[k] - L[k];
        if (x[k] >= a / b || !(b - d > ZERO)) break;
        a -= x[k] * d;
        b -= d;
    }
    *y_l = iasc_left(x, L, U, n, t);
    suf = part_of(x, L, U, k, n);
    *y_r = right_value(&suf, t);
}
""",
    "eiasc": """/* EIASC (Wu & Nie 2011): y_l from the left end, y_r from the right end. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    part suf = {0, 0, 0, 0};
    real y = t->l > ZERO ? t->xl / t->l : -INFINITY;
    int i;
    for (i = n - 1; i >= 0; --i) {
        if (x[i] <= y) break;
        part_add(&suf, x, L, U, i, i + 1);
        y = right_value(&suf, t);
    }
    *y_l = iasc_left(x, L, U, n, t);
    *y_r = y;
}
""",
    "exact": """/* Exact: score every switch point, y_l with a growing prefix, y_r with a growing suffix. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    real lo = t->l > ZERO ? t->xl / t->l : INFINITY;
    real hi = t->l > ZERO ? t->xl / t->l : -INFINITY;
    real v;
    part pre = {0, 0, 0, 0}, suf = {0, 0, 0, 0};
    int k, j;
    for (k = 0, j = n - 1; k < n; ++k, --j) {
        pre.xu += x[k] * U[k]; pre.u += U[k]; pre.xl += x[k] * L[k]; pre.l += L[k];
        suf.xu += x[j] * U[j]; suf.u += U[j]; suf.xl += x[j] * L[j]; suf.l += L[j];
        v = left_value(&pre, t);
        if (v < lo) lo = v;
        v = right_value(&suf, t);
        if (hi < v) hi = v;
    }
    *y_l = lo;
    *y_r = hi;
}
""",
    "nietan": """/* Nie-Tan: the closed form sum x (L + U) / sum (L + U), y_l = y_r. */
static void type_reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                        real *y_l, real *y_r)
{
    (void)x; (void)L; (void)U; (void)n;
    *y_l = *y_r = (t->xl + t->xu) / (t->l + t->u);
}
""",
}

_TR_TRIM = """/* Type reduction of n points x (non-decreasing) with weights [L, U] and their totals t
   (type_reduce in type_reducer.cpp): leading and trailing points with U = 0 are dropped; no
   point left: returns 0 (nothing fired); no lower weight: [first, last] point with U > 0. */
static int reduce(const real *x, const real *L, const real *U, int n, const sums *t,
                  real *y_l, real *y_r)
{
    int first = 0, last = n;
    while (first < n && !(U[first] > ZERO)) ++first;
    while (last > first && !(U[last - 1] > ZERO)) --last;
    if (first == last) return 0;
    if (!(t->l > ZERO) && !NIE_TAN) {
        *y_l = x[first];
        *y_r = x[last - 1];
        return 1;
    }
    type_reduce(x + first, L + first, U + first, last - first, t, y_l, y_r);
    return 1;
}
"""

_DEFUZZ_T1 = {
    "bisector": """/* bisector: the first grid point where the running sum of mu reaches half of the total. */
static real defuzzify(const real *y, const real *mu, int n)
{
    real total = ZERO, part = ZERO;
    int j;
    for (j = 0; j < n; ++j) total += mu[j];
    for (j = 0; j < n; ++j) {
        part += mu[j];
        if (part >= total / TWO) return y[j];
    }
    return y[n - 1];
}
""",
    "mom": """/* mom: the mean of the grid indices where mu is largest, as a point of the range [lo, hi]. */
static real defuzzify_mom(const real *mu, int n, real lo, real hi)
{
    real top = ZERO, sum = ZERO, count = ZERO;
    int j;
    for (j = 0; j < n; ++j) if (top < mu[j]) top = mu[j];
    for (j = 0; j < n; ++j)
        if (mu[j] == top) {
            sum += (real)j;
            count += ONE;
        }
    return lo + (hi - lo) * (sum / count) / (real)(n - 1);
}
""",
    "som": """/* som / lom: the maximising grid point smallest / largest in magnitude (the first on ties). */
static real defuzzify(const real *y, const real *mu, int n)
{
    real top = ZERO, d, b;
    int j, best = 0, found = 0;
    for (j = 0; j < n; ++j) if (top < mu[j]) top = mu[j];
    for (j = 0; j < n; ++j) {
        if (mu[j] != top) continue;
        d = R_FABS(y[j]);
        b = R_FABS(y[best]);
        if (!found || (SMALLEST ? d < b : d > b)) best = j;
        found = 1;
    }
    return y[best];
}
""",
}


def _rule_text(inputs: list, outputs: list, r: Any) -> str:
    """'IF DistanceFront is Low AND ... THEN Steer is Left (weight 1)'."""
    conn = " AND " if r.connective == "and" else " OR "
    parts = []
    for i, a in enumerate(r.antecedents):
        if a == 0:
            continue
        v = inputs[i]
        parts.append(f"{v.name} is {'not ' if a < 0 else ''}{v.mfs[abs(a) - 1].name}")
    cons = []
    for o, c in enumerate(r.consequents):
        if c == 0:
            continue
        v = outputs[o]
        cons.append(f"{v.name} is {'not ' if c < 0 else ''}{v.mfs[abs(c) - 1].name}")
    lhs = conn.join(parts) if parts else ("(always)" if r.connective == "and" else "(never)")
    return f"IF {lhs} THEN {', '.join(cons) if cons else '(nothing)'} (weight {r.weight:g})"


def export_c(fis: "FuzzySystem", path_stem: str | os.PathLike, *, real: str = "double",
             prefix: str | None = None) -> tuple[Path, Path]:
    """Write ``<path_stem>.h`` and ``<path_stem>.c``: C99 code evaluating ``fis`` (see the module
    docstring). ``real``: ``"double"`` or ``"float"`` (single precision, for FPUs without double;
    parameters and ranges must then be within ±1e30). ``prefix``: a C identifier that starts every
    public name (default: the file name of ``path_stem``, made an identifier). Returns the two paths."""
    if real not in REALS:
        raise ValueError(f"export_c: real must be 'double' or 'float', got {real!r}")
    stem = Path(os.fspath(path_stem))
    if not stem.name:
        raise ValueError(f"export_c: path_stem must name a file, got {os.fspath(path_stem)!r}")
    if prefix is None:
        prefix = _ident(stem.name).lower()
    if not isinstance(prefix, str) or not _IDENT.match(prefix):
        raise ValueError(f"export_c: prefix must be a C identifier ([A-Za-z_][A-Za-z0-9_]*), got {prefix!r}")
    if fis.num_outputs == 0:
        raise ValueError("export_c: the system has no outputs")
    if not stem.parent.is_dir():
        raise FileNotFoundError(f"export_c: folder {str(stem.parent)!r} does not exist")
    header, source = _generate(fis, stem.name, real, prefix)
    h_path, c_path = stem.with_name(stem.name + ".h"), stem.with_name(stem.name + ".c")
    # Both files written in full beside their targets first, then renamed one after the other:
    # an interrupted or failed export leaves the old pair (or, killed between the two renames, a
    # new header beside the old source), never a truncated file.
    tmps = [(path.with_name(path.name + ".tmp"), path, text) for path, text in ((h_path, header), (c_path, source))]
    try:
        for tmp, _, text in tmps:
            tmp.write_text(text, encoding="ascii")
    except BaseException:
        for tmp, _, _ in tmps:
            tmp.unlink(missing_ok=True)
        raise
    for tmp, path, _ in tmps:
        os.replace(tmp, path)
    return h_path, c_path


def _generate(fis: "FuzzySystem", stem: str, real: str, prefix: str) -> tuple[str, str]:
    from .. import __version__

    w = _Writer(real)
    P, PU = prefix, prefix.upper()
    mamdani = fis.type == "mamdani"
    type2 = fis.is_type2
    inputs, outputs, rules = fis.inputs, fis.outputs, fis.rules
    N, M, R = len(inputs), len(outputs), len(rules)
    term_counts = [len(v.mfs) for v in inputs]
    T = sum(term_counts)
    n_pts = fis.num_points
    out_terms = max(len(v.mfs) for v in outputs)
    curves = max(2 * out_terms, 1)
    W = max([sum(1 for a in r.antecedents if a != 0) for r in rules] + [1])
    method = fis.type_reduction
    defuzz = fis.defuzz_method
    if w.is_float:
        for v in inputs + outputs:
            for b in v.range:
                w.num(b, f"the range of '{v.name}'")
            for mf in v.mfs:
                w.row(mf.params, f"a parameter of '{v.name}', MF '{mf.name}'")

    in_names = _unique([_ident(v.name) for v in inputs])
    out_names = _unique([_ident(v.name) for v in outputs])
    # T_<INPUT>_<TERM> and OUT_<OUTPUT>_...: no clash with the source's own names (SHAPE_..., MIN, ...).
    term_names = _unique([f"T_{in_names[i]}_{_ident(mf.name)}" for i, v in enumerate(inputs) for mf in v.mfs])
    shapes_used = sorted({mf.shape for v in inputs for mf in v.mfs}, key=list(_SHAPE_ENUM).index)
    linear_used = not mamdani and any(mf.shape == "linear" for v in outputs for mf in v.mfs)
    desc = (f"{'interval type-2' if type2 else 'type-1'} {'Mamdani' if mamdani else 'Sugeno'} system "
            f"'{fis.name}'")

    # ------------------------------------------------------------------ header
    h: list[str] = []
    guard = f"{PU}_H_"
    h.append(f"""/* {stem}.h: {_c_comment(desc)}, exported by iaofc {__version__}
   (FuzzySystem.export_c / `iaofc export-c`). Generated code: regenerate rather than edit.

   Plain C99, no dependency beyond <math.h> (link with -lm), no heap, no global mutable state,
   no recursion: every call is reentrant and thread-safe.

   Return value of every evaluate function:
     0       success;
     i (> 0) input i - 1 (0-based index {PU}_IN_...) is NaN or infinite: nothing is evaluated
             and every output is set to the middle of its range (the value for "no rule fired");
             the library raises ValueError for such inputs instead.""")
    if linear_used:
        h.append("""     -(o+1)  output o is not finite: a linear consequent overflowed for huge inputs (the
             value is returned as computed; the library raises ValueError).""")
    h.append(f"""   Inputs outside their range are used as given (not clipped), as in the library.
   Computation is in {real}. */
#ifndef {guard}
#define {guard}

#ifdef __cplusplus
extern "C" {{
#endif

typedef {real} {P}_real;

#define {PU}_NUM_INPUTS {N}
#define {PU}_NUM_OUTPUTS {M}
#define {PU}_NUM_RULES {R}
""")
    h.append("/* Input indices (in[]), with each input's range. */")
    for i, v in enumerate(inputs):
        h.append(f"#define {PU}_IN_{in_names[i]} {i} /* '{_c_comment(v.name)}' in [{v.range[0]:g}, {v.range[1]:g}] */")
    h.append("/* Output indices (out[], y_l[], y_r[]). */")
    for o, v in enumerate(outputs):
        h.append(f"#define {PU}_OUT_{out_names[o]} {o} /* '{_c_comment(v.name)}' in [{v.range[0]:g}, {v.range[1]:g}] */")
    # Workspace: every array at least 1 long (C has no zero-length arrays).
    ws_fields = [
        f"{P}_real mu_lo[{max(T, 1)}], mu_up[{max(T, 1)}]; /* lower/upper membership of each input term */",
        f"{P}_real fire_lo[{max(R, 1)}], fire_up[{max(R, 1)}]; /* firing interval of each rule */",
    ]
    items = max(R, curves, 1)
    if mamdani:
        ws_fields += [
            f"{P}_real group_lo[{curves}], group_up[{curves}]; /* firing per output curve (term, NOT term) */",
            f"int item_curve[{items}]; /* the clipped curves of one output ... */",
            f"{P}_real item_lo[{items}], item_up[{items}]; /* ... and their firing */",
            f"{P}_real agg_lo[{n_pts}], agg_up[{n_pts}]; /* aggregated lower/upper set on the grid */",
        ]
    else:
        ws_fields += [f"{P}_real pt_x[{max(R, 1)}], pt_lo[{max(R, 1)}], pt_up[{max(R, 1)}]; "
                      "/* fired rules' outputs and weights */"]
    h.append(f"""
/* Scratch memory of one evaluation (its size is a compile-time constant). The plain entry
   points keep one on the stack; the _ws variants take one the caller owns (static storage
   on a small stack, or one per thread). After an evaluation it holds the intermediate results. */
typedef struct {{
    {(chr(10) + '    ').join(ws_fields)}
}} {P}_workspace;

/* out[o] = the crisp output o for the inputs in[]{" ((y_l + y_r) / 2 after type reduction)" if type2 else ""}. */
int {P}_evaluate(const {P}_real in[{PU}_NUM_INPUTS], {P}_real out[{PU}_NUM_OUTPUTS]);
/* [y_l[o], y_r[o]]: the type-reduced interval of output o{" (type-1: y_l = y_r = out)" if not type2 else ""}. */
int {P}_evaluate_interval(const {P}_real in[{PU}_NUM_INPUTS], {P}_real y_l[{PU}_NUM_OUTPUTS],
{' ' * (len(P) + 23)}{P}_real y_r[{PU}_NUM_OUTPUTS]);
/* The same with a caller-owned workspace. */
int {P}_evaluate_ws({P}_workspace *ws, const {P}_real in[{PU}_NUM_INPUTS], {P}_real out[{PU}_NUM_OUTPUTS]);
int {P}_evaluate_interval_ws({P}_workspace *ws, const {P}_real in[{PU}_NUM_INPUTS],
{' ' * (len(P) + 26)}{P}_real y_l[{PU}_NUM_OUTPUTS], {P}_real y_r[{PU}_NUM_OUTPUTS]);

/* Names, for logs: {P}_input_names[i], {P}_output_names[o]. */
extern const char *const {P}_input_names[{max(N, 1)}];
extern const char *const {P}_output_names[{M}];

#ifdef __cplusplus
}}
#endif

#endif /* {guard} */
""")

    # ------------------------------------------------------------------ source
    c: list[str] = []
    fn = "f" if w.is_float else ""
    c.append(f"""/* {stem}.c: {_c_comment(desc)}, exported by iaofc {__version__}.
   Methods: AND {fis.and_method}, OR {fis.or_method}""" + (
        f""", implication {fis.imp_method}, aggregation {fis.agg_method},
   {n_pts}-point output grid, """ + (f"type reduction {method}" if type2 else f"defuzzification {defuzz}")
        if mamdani else (f", type reduction {method}" if type2 else f", {defuzz}")) + """.
   The steps follow cpp/iaofc/fuzzy/fuzzy_system.cpp (see docs/fuzzy.md). */
#include "{stem}.h"

#include <math.h>

typedef {P}_real real;

#define R_EXP(v) exp{fn}(v)
#define R_POW(a, b) pow{fn}(a, b)
#define R_FABS(v) fabs{fn}(v)
#define ZERO ((real)0)
#define ONE ((real)1)
#define TWO ((real)2)
#define HALF ((real)0.5)
#define MIN(a, b) ((b) < (a) ? (b) : (a))
#define MAX(a, b) ((a) < (b) ? (b) : (a))
""".replace("{stem}", stem).replace("{P}", P).replace("{fn}", fn))

    # names
    c.append(f"const char *const {P}_input_names[{max(N, 1)}] = {{" +
             (", ".join(_c_string(v.name) for v in inputs) if N else "0") + "};")
    c.append(f"const char *const {P}_output_names[{M}] = {{" + ", ".join(_c_string(v.name) for v in outputs) + "};\n")

    # ---- input terms
    c.append("/* ---- Inputs: membership functions ---- */\n")
    c.append("enum shape { " + ", ".join(_SHAPE_ENUM[s] for s in shapes_used) + " };" if shapes_used else "")
    c.append("""
/* An input term: its upper MF (shape, MATLAB-order parameters), and the lower MF
   LMF = scale * max(0, (UMF - lag) * inv_lag) with lag_left left of the core [core_left,
   core_right] and lag_right right of it; inv = 1 / (1 - lag). */
typedef struct {
    enum shape shape;
    real p[4];
    real scale, lag_left, lag_right, core_left, core_right, inv_left, inv_right;
} input_term;
""" if T else "")
    if T:
        c.append("/* Input term indices (mu_lo[], mu_up[]), input by input. */")
        c.append("enum input_term_index {")
        k = 0
        for v in inputs:
            for mf in v.mfs:
                item = f"{term_names[k]} = {k},"
                c.append(f"    {item:<34s} /* {_c_comment(v.name)} is {_c_comment(mf.name)} */")
                k += 1
        c.append(f"    NUM_INPUT_TERMS = {T}\n}};\n")
        c.append("static const input_term INPUT_TERMS[NUM_INPUT_TERMS] = {")
        k = 0
        for v in inputs:
            for mf in v.mfs:
                p = list(mf.params) + [0.0] * (4 - len(mf.params))
                lag_l, lag_r = (mf.lag if type2 else (0.0, 0.0))
                cl, cr = _core(mf.shape, tuple(mf.params))
                c.append(f"    /* {term_names[k]}: {mf.shape} {list(mf.params)!r}, lower scale {mf.scale:g}, "
                         f"lag [{lag_l:g}, {lag_r:g}] */")
                c.append(f"    {{{_SHAPE_ENUM[mf.shape]}, {{{w.row(p)}}}, {w.num(mf.scale)}, {w.num(lag_l)}, "
                         f"{w.num(lag_r)},\n     {w.num(cl)}, {w.num(cr)}, {w.num(1.0 / (1.0 - lag_l))}, "
                         f"{w.num(1.0 / (1.0 - lag_r))}}},")
                k += 1
        c.append("};\n")
        first = [sum(term_counts[:i]) for i in range(N + 1)]
        c.append("/* Input i's terms are [INPUT_FIRST_TERM[i], INPUT_FIRST_TERM[i + 1]). */")
        c.append(f"static const int INPUT_FIRST_TERM[{N + 1}] = {{{', '.join(map(str, first))}}};\n")

    if shapes_used:
        if {"gaussmf", "gauss2mf"} & set(shapes_used):
            c.append(_GAUSS)
        if {"sigmf", "dsigmf", "psigmf"} & set(shapes_used):
            c.append(_SIG)
        if {"smf", "pimf"} & set(shapes_used):
            c.append(_SMF)
        if {"zmf", "pimf"} & set(shapes_used):
            c.append(_ZMF)
        c.append("/* Upper membership of x in shape s with parameters p. */")
        c.append("static real upper_membership(enum shape s, const real *p, real x)\n{\n    switch (s) {")
        for s in shapes_used:
            c.append(_SHAPE_CODE[_SHAPE_ENUM[s]])
        c.append("    }\n    return ZERO;\n}\n")

    # ---- rules
    c.append("/* ---- Rules ---- */\n")
    c.append(f"""/* A rule: its antecedents as input term indices (NOT(k): the complement [1 - UMF, 1 - LMF]),
   AND or OR, its weight, and per output the consequent in MATLAB's notation (t > 0: term t - 1,
   -t: NOT term t - 1, 0: none). */
#define NOT(k) (-(k) - 1)
#define MAX_ANTECEDENTS {W}
typedef struct {{
    int num_antecedents;
    int antecedent[MAX_ANTECEDENTS];
    int is_and;
    real weight;
    int consequent[{M}];
}} rule;
""")
    c.append(f"static const rule RULES[{max(R, 1)}] = {{")
    if not R:
        c.append(f"    {{0, {{0}}, 1, {w.num(0.0)}, {{{', '.join('0' * M)}}}}} /* a placeholder: the system has no rules */")
    if R:
        for ri, r in enumerate(rules):
            ants = []
            for i, a in enumerate(r.antecedents):
                if a == 0:
                    continue
                name = term_names[sum(term_counts[:i]) + abs(a) - 1]
                ants.append(name if a > 0 else f"NOT({name})")
            ant_c = ", ".join(ants) if ants else "0"
            c.append(f"    /* {ri + 1}. {_c_comment(_rule_text(inputs, outputs, r))} */")
            c.append(f"    {{{len(ants)}, {{{ant_c}}}, {1 if r.connective == 'and' else 0}, {w.num(r.weight)}, "
                     f"{{{', '.join(map(str, r.consequents))}}}}},")
    c.append("};\n")

    # ---- outputs
    c.append("/* ---- Outputs ---- */\n")
    if mamdani:
        for o, v in enumerate(outputs):
            grid = fis.grid(o)
            on = "OUT_" + out_names[o]
            c.append(f"/* Output '{_c_comment(v.name)}': its grid linspace({v.range[0]:g}, {v.range[1]:g}, {n_pts}) "
                     f"and its terms' upper{' and lower' if type2 else ''} MFs sampled on it. */")
            c.append(f"static const real {on}_GRID[{n_pts}] = {{\n    {w.row(grid)}\n}};")
            ups, los = [], []
            for t in range(len(v.mfs)):
                up, lo = np.empty_like(grid), np.empty_like(grid)
                fis.native.membership("output", o, t, grid, up, lo)  # the engine's own samples
                ups.append(up)
                los.append(lo)
            for label, tab in (("UPPER", ups),) + ((("LOWER", los),) if type2 else ()):
                c.append(f"static const real {on}_{label}[{max(len(v.mfs), 1)}][{n_pts}] = {{")
                if not v.mfs:
                    c.append(f"    {{{w.num(0.0)}}} /* a placeholder: the output has no terms */")
                for t, mf in enumerate(v.mfs):
                    c.append(f"    /* {_c_comment(mf.name)}: {mf.shape} {list(mf.params)!r}"
                             + (f", lower scale {mf.scale:g}, lag [{mf.lag[0]:g}, {mf.lag[1]:g}]" if type2 else "")
                             + " */")
                    c.append(f"    {{{w.row(tab[t])}}},")
                c.append("};")
            c.append("")
    else:
        c.append("/* Sugeno consequents: z = c (constant) or z = a . x + c (linear: a per input, then c). */")
        for o, v in enumerate(outputs):
            on = "OUT_" + out_names[o]
            width = N + 1
            c.append(f"static const real {on}_CONSEQUENT[{max(len(v.mfs), 1)}][{width}] = {{")
            if not v.mfs:
                c.append(f"    {{{w.num(0.0)}}} /* a placeholder: the output has no terms */")
            for mf in v.mfs:
                vals = ([0.0] * N + [mf.params[0]]) if mf.shape == "constant" else list(mf.params)
                c.append(f"    /* {_c_comment(mf.name)}: {mf.shape} {list(mf.params)!r} */")
                c.append(f"    {{{w.row(vals)}}},")
            c.append("};")
        c.append("")

    # ---- the engine
    c.append("/* ---- Evaluation ---- */\n")
    c.append(f"""/* 1. Fuzzify: [LMF, UMF] of every input term. */
static void fuzzify(const real *in, {P}_workspace *ws)
{{""".replace("{P}", P))
    if T:
        c.append("""    int i, k;
    for (i = 0; i < NUM_INPUTS; ++i) {
        const real x = in[i];
        for (k = INPUT_FIRST_TERM[i]; k < INPUT_FIRST_TERM[i + 1]; ++k) {
            const input_term *t = &INPUT_TERMS[k];
            const real u = upper_membership(t->shape, t->p, x);
            const int right = x > t->core_right && !(x < t->core_left);
            const real v = right ? (u - t->lag_right) * t->inv_right : (u - t->lag_left) * t->inv_left;
            ws->mu_up[k] = u;
            ws->mu_lo[k] = v > ZERO ? t->scale * v : ZERO;
        }
    }""".replace("NUM_INPUTS", f"{PU}_NUM_INPUTS"))
    else:
        c.append("    (void)in;\n    (void)ws;")
    c.append("}\n")

    and_l = "fl = MIN(fl, l); fu = MIN(fu, u);" if fis.and_method == "min" else "fl *= l; fu *= u;"
    or_l = ("fl = MAX(fl, l); fu = MAX(fu, u);" if fis.or_method == "max"
            else "fl = fl + l - fl * l; fu = fu + u - fu * u;")
    c.append(f"""/* 2-3. Firing interval of every rule: AND ({fis.and_method}) or OR ({fis.or_method}) on the lower and
   upper ends separately (a rule with no antecedent: 1 under AND, 0 under OR), times the weight. */
static void fire(P_workspace *ws)
{{""".replace("P_workspace", f"{P}_workspace"))
    if R:
        c.append(f"""    int r, q, k;
    real l, u, fl, fu;
    for (r = 0; r < {PU}_NUM_RULES; ++r) {{
        const rule *ru = &RULES[r];
        fl = fu = ru->is_and ? ONE : ZERO;
        for (q = 0; q < ru->num_antecedents; ++q) {{
            k = ru->antecedent[q];
            if (k >= 0) {{
                l = ws->mu_lo[k];
                u = ws->mu_up[k];
            }} else {{
                l = ONE - ws->mu_up[NOT(k)];
                u = ONE - ws->mu_lo[NOT(k)];
            }}
            if (ru->is_and) {{
                {and_l}
            }} else {{
                {or_l}
            }}
        }}
        ws->fire_lo[r] = fl * ru->weight;
        ws->fire_up[r] = fu * ru->weight;
    }}""")
    else:
        c.append("    (void)ws;")
    c.append("}\n")

    c.append("""/* Totals over the points of a set: sum x L, sum L, sum x U, sum U. */
typedef struct { real xl, l, xu, u; } sums;
""")
    if mamdani or type2:
        c.append("""/* Rounding can put y_l a step above y_r, or a Mamdani result a few ulps outside a tiny
   range: y_l > y_r become their mean; clamp: into [lo, hi]. */
static void settle(real *y_l, real *y_r, real lo, real hi, int clamp)
{
    if (*y_l > *y_r) *y_l = *y_r = HALF * (*y_l + *y_r);
    if (clamp) {
        *y_l = MIN(MAX(*y_l, lo), hi);
        *y_r = MIN(MAX(*y_r, lo), hi);
    }
}
""")
    if type2:
        c.append(_TR_PART)
        pieces = {"add": _TR_PART_ADD, "of": _TR_PART_OF, "values": _TR_VALUES, "switch": _TR_SWITCH,
                  "iasc_left": _TR_IASC_LEFT}
        for need in _TR_NEEDS[method]:
            c.append(pieces[need])
        c.append(_TR_METHODS[method])
        c.append(_TR_TRIM.replace("NIE_TAN", "1" if method == "nietan" else "0"))
    if mamdani:
        imp = "MIN((f), (s))" if fis.imp_method == "min" else "((s) * (f))"
        agg = {"max": "MAX(a, b)", "sum": "((a) + (b))", "probor": "((a) + (b) - (a) * (b))"}[fis.agg_method]
        grouped = fis.agg_method == "max" or (fis.agg_method == "sum" and fis.imp_method != "min")
        c.append(f"""/* Implication ({fis.imp_method}) of a sample s at firing f; aggregation ({fis.agg_method}) of a and b. */
#define IMP(f, s) {imp}
#define AGG(a, b) {agg}

/* The curve of consequent c (t: term t - 1, -t: NOT term t - 1): 2 (t - 1), NOT: 2 (t - 1) + 1. */
static int curve_index(int c)
{{
    return c > 0 ? 2 * (c - 1) : 2 * (-c - 1) + 1;
}}
""")
        c.append(f"""/* 4-8. Mamdani output o ({'grouped' if grouped else 'per rule'}): the fired curves clipped at their
   firing, aggregated on the grid, then {'type-reduced' if type2 else 'defuzzified (' + defuzz + ')'}.
   up/lo: the terms' samples (NOT t: upper 1 - LMF, lower 1 - UMF). */
static void mamdani_output(P_workspace *ws, int o, const real *grid, const real *up, const real *lo,
                           int num_terms, real omin, real omax, real *y_l, real *y_r)
{{
    const int curves = 2 * num_terms;
    const real middle = HALF * (omin + omax);
    int r, j, q, {"k, " if grouped else ""}items = 0;
    sums t = {{0, 0, 0, 0}};""".replace("P_workspace", f"{P}_workspace"))
        if grouped:
            comb = ("ws->group_lo[k] = MAX(ws->group_lo[k], ws->fire_lo[r]);\n"
                    "        ws->group_up[k] = MAX(ws->group_up[k], ws->fire_up[r]);") if fis.agg_method == "max" else (
                "ws->group_lo[k] += ws->fire_lo[r];\n        ws->group_up[k] += ws->fire_up[r];")
            combine = "max" if fis.agg_method == "max" else "sum"
            c.append(f"""    /* Rules sharing a consequent: {combine} their firing first (imp(f, m) commutes with it),
       then clip each curve once. */
    for (k = 0; k < curves; ++k) ws->group_lo[k] = ws->group_up[k] = ZERO;
    for (r = 0; r < P_NUM_RULES; ++r) {{
        const int c = RULES[r].consequent[o];
        if (c == 0) continue;
        k = curve_index(c);
        {comb}
    }}
    for (k = 0; k < curves; ++k)
        if (ws->group_up[k] > ZERO) {{
            ws->item_curve[items] = k;
            ws->item_lo[items] = ws->group_lo[k];
            ws->item_up[items] = ws->group_up[k];
            ++items;
        }}""".replace("P_NUM_RULES", f"{PU}_NUM_RULES"))
        else:
            c.append("""    (void)curves;
    for (r = 0; r < P_NUM_RULES; ++r) {
        const int c = RULES[r].consequent[o];
        if (c == 0 || !(ws->fire_up[r] > ZERO)) continue;
        ws->item_curve[items] = curve_index(c);
        ws->item_lo[items] = ws->fire_lo[r];
        ws->item_up[items] = ws->fire_up[r];
        ++items;
    }""".replace("P_NUM_RULES", f"{PU}_NUM_RULES"))
        if type2:
            agg_loop = """    for (j = 0; j < NP; ++j) ws->agg_lo[j] = ws->agg_up[j] = ZERO;
    /* Curve by curve (the same order of operations at every point as the engine's). */
    for (q = 0; q < items; ++q) {
        const int curve = ws->item_curve[q];
        const real *restrict su = up + (curve >> 1) * NP, *restrict sl = lo + (curve >> 1) * NP;
        const real fu = ws->item_up[q], fl = ws->item_lo[q];
        real *restrict AU = ws->agg_up, *restrict AL = ws->agg_lo;
        if (curve & 1) { /* NOT term: upper 1 - LMF, lower 1 - UMF */
            for (j = 0; j < NP; ++j) {
                AU[j] = AGG(AU[j], IMP(fu, ONE - sl[j]));
                AL[j] = AGG(AL[j], IMP(fl, ONE - su[j]));
            }
        } else {
            for (j = 0; j < NP; ++j) {
                AU[j] = AGG(AU[j], IMP(fu, su[j]));
                AL[j] = AGG(AL[j], IMP(fl, sl[j]));
            }
        }
    }
    for (j = 0; j < NP; ++j) {
        t.xl += grid[j] * ws->agg_lo[j];
        t.l += ws->agg_lo[j];
        t.xu += grid[j] * ws->agg_up[j];
        t.u += ws->agg_up[j];
    }"""
        else:
            agg_loop = """    for (j = 0; j < NP; ++j) ws->agg_up[j] = ZERO;
    /* Curve by curve (the same order of operations at every point as the engine's); a type-1
       system needs the upper set only. */
    for (q = 0; q < items; ++q) {
        const int curve = ws->item_curve[q];
        const real *restrict su = up + (curve >> 1) * NP;
        const real fu = ws->item_up[q];
        real *restrict AU = ws->agg_up;
        if (curve & 1) { /* NOT term: 1 - UMF */
            for (j = 0; j < NP; ++j) AU[j] = AGG(AU[j], IMP(fu, ONE - su[j]));
        } else {
            for (j = 0; j < NP; ++j) AU[j] = AGG(AU[j], IMP(fu, su[j]));
        }
    }
    for (j = 0; j < NP; ++j) {
        t.xu += grid[j] * ws->agg_up[j];
        t.u += ws->agg_up[j];
    }"""
        c.append(agg_loop.replace("NP", str(n_pts)))
        if type2:
            c.append(f"""    (void)lo;
    if (!reduce(grid, ws->agg_lo, ws->agg_up, {n_pts}, &t, y_l, y_r)) {{
        *y_l = *y_r = middle;  /* no rule fired */
        return;
    }}
    settle(y_l, y_r, omin, omax, 1);
}}
""")
        else:
            if defuzz == "centroid":
                val = "t.xu / t.u"
            elif defuzz == "mom":
                val = f"defuzzify_mom(ws->agg_up, {n_pts}, omin, omax)"
            else:
                val = f"defuzzify(grid, ws->agg_up, {n_pts})"
            c.append(f"""    (void)lo;
    if (!(t.u > ZERO)) {{
        *y_l = *y_r = middle;  /* no rule fired */
    }} else {{
        *y_l = *y_r = {val};
    }}
    settle(y_l, y_r, omin, omax, 1);
}}
""")
            if defuzz != "centroid":  # defined before mamdani_output, which calls it
                key = "som" if defuzz in ("som", "lom") else defuzz
                c.insert(_find_mamdani(c), _DEFUZZ_T1[key].replace("SMALLEST", "1" if defuzz == "som" else "0"))
    else:
        # Sugeno
        how = "sorted and type-reduced" if type2 else (
            "weight-averaged (wtaver)" if defuzz == "wtaver" else "summed (wtsum)")
        c.append(f"""/* 4-8. Sugeno output o: each fired rule's consequent z as a point weighted by its firing,
   {how}. cons: the output's consequent table. */
static void sugeno_output(P_workspace *ws, int o, const real *in, const real *cons, real omin,
                          real omax, real *y_l, real *y_r)
{{
    const real middle = HALF * (omin + omax);
    int r, i, m = 0;
    for (r = 0; r < P_NUM_RULES; ++r) {{
        const int c = RULES[r].consequent[o];
        const real *z;
        real v;
        if (c <= 0 || !(ws->fire_up[r] > ZERO)) continue;
        z = cons + (c - 1) * (P_NUM_INPUTS + 1);
        v = z[P_NUM_INPUTS];
        for (i = 0; i < P_NUM_INPUTS; ++i) v += z[i] * in[i];
        ws->pt_x[m] = v;
        ws->pt_lo[m] = ws->fire_lo[r];
        ws->pt_up[m] = ws->fire_up[r];
        ++m;
    }}
    if (m == 0) {{
        *y_l = *y_r = middle;  /* no rule fired */
        return;
    }}""".replace("P_workspace", f"{P}_workspace").replace("P_NUM_RULES", f"{PU}_NUM_RULES")
                 .replace("P_NUM_INPUTS", f"{PU}_NUM_INPUTS"))
        if type2:
            c.append("""    {
        /* Insertion sort of the points with their weights. */
        real *px = ws->pt_x, *pl = ws->pt_lo, *pu = ws->pt_up;
        sums t = {0, 0, 0, 0};
        int k, j;
        for (k = 1; k < m; ++k) {
            const real vx = px[k], vl = pl[k], vu = pu[k];
            for (j = k; j > 0 && px[j - 1] > vx; --j) {
                px[j] = px[j - 1];
                pl[j] = pl[j - 1];
                pu[j] = pu[j - 1];
            }
            px[j] = vx;
            pl[j] = vl;
            pu[j] = vu;
        }
        for (k = 0; k < m; ++k) {
            t.xl += px[k] * pl[k];
            t.l += pl[k];
            t.xu += px[k] * pu[k];
            t.u += pu[k];
        }
        if (!reduce(px, pl, pu, m, &t, y_l, y_r)) {
            *y_l = *y_r = middle;
            return;
        }
        settle(y_l, y_r, ZERO, ZERO, 0); /* a Sugeno output may leave its range: no clamp */
    }
}
""")
        else:
            c.append(f"""    {{
        real a = ZERO, b = ZERO;
        int k;
        for (k = 0; k < m; ++k) {{
            a += ws->pt_x[k] * ws->pt_up[k];
            b += ws->pt_up[k];
        }}
        *y_l = *y_r = {'a' if defuzz == 'wtsum' else 'a / b'};
    }}
}}
""")

    # ---- public entry points
    ranges = ", ".join(f"{{{w.num(v.range[0])}, {w.num(v.range[1])}}}" for v in outputs)
    calls = []
    for o, v in enumerate(outputs):
        on = "OUT_" + out_names[o]
        if mamdani:
            lo_tab = f"&{on}_LOWER[0][0]" if type2 else f"&{on}_UPPER[0][0]"
            calls.append(f"    mamdani_output(ws, {o}, {on}_GRID, &{on}_UPPER[0][0], {lo_tab}, {len(v.mfs)}, "
                         f"OUTPUT_RANGE[{o}][0], OUTPUT_RANGE[{o}][1], &y_l[{o}], &y_r[{o}]);")
        else:
            calls.append(f"    sugeno_output(ws, {o}, in, &{on}_CONSEQUENT[0][0], OUTPUT_RANGE[{o}][0], "
                         f"OUTPUT_RANGE[{o}][1], &y_l[{o}], &y_r[{o}]);")
    finite_check = ""
    if linear_used:
        finite_check = f"""    for (o = 0; o < {PU}_NUM_OUTPUTS; ++o)
        if (!isfinite(HALF * (y_l[o] + y_r[o]))) return -(o + 1);
"""
    c.append(f"""/* Output ranges [min, max]. */
static const real OUTPUT_RANGE[{M}][2] = {{{ranges}}};

int {P}_evaluate_interval_ws({P}_workspace *ws, const real in[{PU}_NUM_INPUTS], real y_l[{PU}_NUM_OUTPUTS],
{' ' * (len(P) + 26)}real y_r[{PU}_NUM_OUTPUTS])
{{
    int i, o;
    for (i = 0; i < {PU}_NUM_INPUTS; ++i)
        if (!isfinite(in[i])) {{
            for (o = 0; o < {PU}_NUM_OUTPUTS; ++o)
                y_l[o] = y_r[o] = HALF * (OUTPUT_RANGE[o][0] + OUTPUT_RANGE[o][1]);
            return i + 1;
        }}
    fuzzify(in, ws);
    fire(ws);
{chr(10).join(calls)}
{finite_check}    return 0;
}}

int {P}_evaluate_ws({P}_workspace *ws, const real in[{PU}_NUM_INPUTS], real out[{PU}_NUM_OUTPUTS])
{{
    real y_l[{PU}_NUM_OUTPUTS], y_r[{PU}_NUM_OUTPUTS];
    const int status = {P}_evaluate_interval_ws(ws, in, y_l, y_r);
    int o;
    for (o = 0; o < {PU}_NUM_OUTPUTS; ++o) out[o] = HALF * (y_l[o] + y_r[o]);
    return status;
}}

int {P}_evaluate(const real in[{PU}_NUM_INPUTS], real out[{PU}_NUM_OUTPUTS])
{{
    {P}_workspace ws;
    return {P}_evaluate_ws(&ws, in, out);
}}

int {P}_evaluate_interval(const real in[{PU}_NUM_INPUTS], real y_l[{PU}_NUM_OUTPUTS], real y_r[{PU}_NUM_OUTPUTS])
{{
    {P}_workspace ws;
    return {P}_evaluate_interval_ws(&ws, in, y_l, y_r);
}}
""")
    return "\n".join(h), "\n".join(c)


def _find_mamdani(c: list[str]) -> int:
    """Index of the mamdani_output block in the source parts (type-1 defuzzifiers go before it)."""
    for i, part in enumerate(c):
        if part.startswith("/* 4-8. Mamdani output"):
            return i
    raise AssertionError("mamdani_output not generated")  # pragma: no cover
