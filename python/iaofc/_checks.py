"""Small conversions shared by the validating Python layers."""
from __future__ import annotations

import math
from typing import Any


def to_float(value: Any) -> float:
    """``float(value)``, except that an int too large for a double gives +-inf instead of raising
    OverflowError, so that the callers' finiteness checks reject it with a message naming the
    item (OverflowError is neither a ValueError nor a TypeError)."""
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf
