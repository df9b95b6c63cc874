"""A fuzzy system's two file forms: MATLAB's ``.fis`` (parsed and written natively,
``fuzzy/fis_format.hpp``) and iaofc's JSON description (here). The functions work on the
public API of :class:`iaofc.fuzzy.FuzzySystem` (the .fis readers return the native system it
wraps), so this module does not import it; ``FuzzySystem.to_json`` / ``from_json``,
:func:`iaofc.fuzzy.read_fis` and ``parse_fis`` call them."""
from __future__ import annotations

import json
import os
import re
import stat
import warnings
from typing import Any, Callable, Mapping

from .._core import fuzzy as _native

__all__ = ["FORMAT", "to_dict", "from_dict", "to_json", "loads", "read_fis", "parse_fis"]

#: The "format" key of a JSON description (its "version" is 1).
FORMAT = "iaofc.fuzzy"


def to_dict(fis: Any) -> dict:
    """``fis`` as a plain JSON-ready description (floats round-trip exactly)."""
    def var(v: Any) -> dict:
        return {"name": v.name, "range": list(v.range),
                "mfs": [{"name": m.name, "shape": m.shape, "params": list(m.params),
                         "scale": m.scale, "lag": list(m.lag)} for m in v.mfs]}
    return {
        "format": FORMAT, "version": 1, "name": fis.name, "type": fis.type,
        "type2": fis.is_type2, "and_method": fis.and_method, "or_method": fis.or_method,
        "imp_method": fis.imp_method, "agg_method": fis.agg_method,
        "type_reduction": fis.type_reduction, "defuzz_method": fis.defuzz_method,
        "num_points": fis.num_points,
        "inputs": [var(v) for v in fis.inputs], "outputs": [var(v) for v in fis.outputs],
        "rules": [{"antecedents": list(r.antecedents), "consequents": list(r.consequents),
                   "weight": r.weight, "connective": r.connective} for r in fis.rules],
    }


def to_json(fis: Any, **kwargs: Any) -> str:
    """:func:`to_dict` as JSON text (``indent=2`` unless given; kwargs go to ``json.dumps``)."""
    kwargs.setdefault("indent", 2)
    return json.dumps(to_dict(fis), **kwargs)


def loads(text: str) -> Any:
    """JSON text as Python values; ValueError for text that is not JSON, including text nested
    too deeply for the parser (json raises RecursionError there)."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"invalid JSON: {e}") from None
    except RecursionError:
        raise ValueError("invalid JSON: nested too deeply (a fuzzy system's description is a few levels "
                         "deep)") from None


def from_dict(d: Mapping[str, Any], cls: Callable[..., Any]) -> Any:
    """A system built by ``cls`` (FuzzySystem) from :func:`to_dict`'s form. A missing key or a bad
    value raises ValueError, a value of the wrong JSON type TypeError; both name the item
    (``rules[3]: ...``)."""
    if not isinstance(d, Mapping):
        raise TypeError(f"expected a dict describing a fuzzy system, got {type(d).__name__}")
    if d.get("format") != FORMAT:
        raise ValueError("not an iaofc.fuzzy description (missing \"format\": \"iaofc.fuzzy\")")

    def need(m: Mapping, key: str, where: str, types: tuple = (), what: str = "") -> Any:
        if key not in m:
            raise ValueError(f"{where}: missing key '{key}'")
        v = m[key]
        if types and (not isinstance(v, types) or (isinstance(v, bool) and bool not in types)):
            raise TypeError(f"{where}: '{key}' must be {what}, got {type(v).__name__} {v!r:.80}")
        return v

    def obj(m: Any, where: str) -> Mapping:
        if not isinstance(m, Mapping):
            raise TypeError(f"{where}: expected an object, got {type(m).__name__} {m!r:.80}")
        return m

    seq, text = (list, tuple), "a string"
    sysw = "system"
    fis = cls(need(d, "name", sysw), need(d, "type", sysw, (str,), text),
              need(d, "type2", sysw, (bool,), "a bool"),
              and_method=need(d, "and_method", sysw, (str,), text),
              or_method=need(d, "or_method", sysw, (str,), text),
              imp_method=need(d, "imp_method", sysw, (str,), text),
              agg_method=need(d, "agg_method", sysw, (str,), text),
              type_reduction=need(d, "type_reduction", sysw, (str,), text),
              num_points=need(d, "num_points", sysw),
              # optional: descriptions written before it existed use the type's default
              defuzz_method=need(d, "defuzz_method", sysw, (str,), text)
              if "defuzz_method" in d else None)
    for kind in ("inputs", "outputs"):
        for k, v in enumerate(need(d, kind, sysw, seq, "a list")):
            where = f"{kind}[{k}]"
            v = obj(v, where)
            name = need(v, "name", where, (str,), text)
            (fis.add_input if kind == "inputs" else fis.add_output)(name, need(v, "range", where))
            for j, m in enumerate(need(v, "mfs", f"{where} '{name}'", seq, "a list")):
                w = f"{where} '{name}', mfs[{j}]"
                m = obj(m, w)
                fis.add_mf(name, need(m, "name", w, (str,), text), need(m, "shape", w, (str,), text),
                           need(m, "params", w, seq, "a list"),
                           scale=need(m, "scale", w), lag=need(m, "lag", w),
                           allow_duplicate_name=True)
    for k, r in enumerate(need(d, "rules", sysw, seq, "a list")):
        w = f"rules[{k}]"
        r = obj(r, w)
        fis.add_rule(list(need(r, "antecedents", w, seq, "a list")),
                     list(need(r, "consequents", w, seq, "a list")),
                     weight=need(r, "weight", w), connective=need(r, "connective", w))
    return fis


def read_fis(path: str | os.PathLike) -> Any:
    """The native system of a MATLAB .fis file (type-1 or type-2). ValueError names the file and the line on
    bad input (including text that is not UTF-8, e.g. a UTF-16 file)."""
    p = os.fspath(path)
    if isinstance(p, bytes):
        p = os.fsdecode(p)
    if not isinstance(p, str):
        raise TypeError(f"read_fis: path must be str or os.PathLike, got {type(path).__name__}")
    # The name used in messages; a non-UTF-8 file name (surrogate escapes) is shown escaped.
    shown = p.encode("utf-8", "backslashreplace").decode("utf-8")
    if "\0" in p:
        raise ValueError(f"cannot open .fis file {shown!r}: the path contains a NUL character")
    try:
        if not stat.S_ISREG(os.stat(p).st_mode):  # a FIFO would block the open, /dev/zero never end
            raise ValueError(f"cannot open .fis file '{shown}': not a regular file")
        with open(p, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ValueError(f"cannot open .fis file '{shown}': {e.strerror or e}") from None
    fis = _native.parse_fis_bytes(data, shown)
    _warn_mf_labels(data.decode("utf-8", "replace"), fis, f"{shown}, ")
    return fis


def parse_fis(text: str) -> Any:
    """The native system of MATLAB .fis text."""
    if not isinstance(text, str):
        raise TypeError(f"parse_fis takes the file's text (str), got {type(text).__name__}")
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        line = text.count("\n", 0, e.start) + 1
        raise ValueError(f"line {line}: the text is not valid Unicode (a lone surrogate "
                         f"{text[e.start]!r})") from None
    fis = _native.parse_fis(text)
    _warn_mf_labels(text, fis, "")
    return fis


_FIS_SPACE = " \t\r"  # what the native reader trims
_FIS_SECTION = re.compile(r"\[(Input|Output)([0-9]+)\]")
_FIS_MF_KEY = re.compile(r"MF([0-9]+)")


def _warn_mf_labels(text: str, fis: Any, where: str) -> None:
    """Warn about MF lines whose key disagrees with their place (``MF2=`` on the third line).

    The native reader takes a variable's MF lines in file order, as MATLAB's readfis does (the
    j-th line is MF j, whatever its key says: MathWorks' slcp1.fis labels its third line MF2=
    again); this scan only finds the lines to name, with the reader's own line rules."""
    found = []
    var = None
    count = 0
    for n, raw in enumerate(re.split(r"\r\n|\r|\n", text.lstrip("\ufeff")), 1):
        t = raw.strip(_FIS_SPACE)
        if not t or t[0] in "%#":
            continue
        if t[0] == "[":
            m = _FIS_SECTION.fullmatch(t)
            var, count = (m.group(1), int(m.group(2))) if m else None, 0
            continue
        if var is None or "=" not in t:
            continue
        m = _FIS_MF_KEY.fullmatch(t.split("=", 1)[0].strip(_FIS_SPACE))
        if m:
            count += 1
            if int(m.group(1)) != count:
                kind, k = var
                count_of = fis.num_inputs if kind == "Input" else fis.num_outputs
                name = fis.variable(kind.lower(), k - 1).name if 0 < k <= count_of else f"{kind}{k}"
                found.append(f"line {n}: {kind.lower()} {name!r}: MF line {count} is labelled MF{m.group(1)}")
    if found:
        warnings.warn(f"{where}{'; '.join(found)} (MF lines are read in order, as MATLAB reads them: "
                      "the j-th line is MF j)", UserWarning, stacklevel=4)
