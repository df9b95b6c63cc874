"""Small conversions shared by the validating Python layers."""
from __future__ import annotations

import math
import numbers
from typing import Any


def is_int(value: Any) -> bool:
    """True for an integer a native int parameter can take: a Python int or a numpy integer
    (``np.int64(2)`` as ``range`` or an array gives it), not a bool. The one check every
    validating layer uses, so that every int parameter takes the same values."""
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def to_float(value: Any) -> float:
    """``float(value)``, except that an int too large for a double gives +-inf instead of raising
    OverflowError, so that the callers' finiteness checks reject it with a message naming the
    item (OverflowError is neither a ValueError nor a TypeError)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def lone_surrogate(value: str) -> int | None:
    """Index of the first lone surrogate in ``value`` (which UTF-8 cannot encode), or None."""
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as e:
        return e.start
    return None


def text(value: Any, name: str) -> str:
    """``value`` if it is a str that native code can take (UTF-8 encodable); else TypeError or
    ValueError naming ``name``. A lone surrogate (``"\\ud800"``, e.g. from a badly decoded file
    name) would otherwise give nanobind's generic "incompatible function arguments"."""
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected a string, got {type(value).__name__}")
    k = lone_surrogate(value)
    if k is not None:
        raise ValueError(f"{name}: not valid text (a lone surrogate {value[k]!r} at index {k}); "
                         "use a str that is valid Unicode")
    return value


def path_text(value: Any, name: str) -> str:
    """``os.fspath(value)`` if the OS can take it as a file name, else ValueError naming ``name``
    (a str with a lone surrogate that is not a surrogate-escaped byte)."""
    import os

    p = os.fspath(value)
    if isinstance(p, str):
        try:
            os.fsencode(p)
        except UnicodeEncodeError as e:
            raise ValueError(f"{name}: not a valid file name (a lone surrogate {p[e.start]!r} at index "
                             f"{e.start})") from None
    return p
