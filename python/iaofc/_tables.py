"""Table cells, Markdown tables and CSV files: shared by the tuning layer (``TuneResult``'s
Table 7 layout) and the reproduction's reports, so neither imports the other."""
from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path
from typing import Any, Iterable, Sequence

from ._io import atomic_write_text

__all__ = ["fmt", "markdown_table", "csv_cell", "write_csv"]


def fmt(v: Any, digits: int = 4) -> str:
    """A table cell: numbers with ``digits`` significant digits, None as an en dash."""
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
            return f"{v:.{digits - 1}e}"
        return f"{v:.{digits}g}" if abs(v) < 10 ** digits else f"{v:.0f}"
    return str(v).replace("|", "\\|")


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[Any]], digits: int = 4) -> str:
    """A GitHub-flavoured Markdown table."""
    headers = list(headers)
    lines = ["| " + " | ".join(fmt(h) for h in headers) + " |",
             "|" + "|".join("---" for _ in headers) + "|"]
    for r in rows:
        r = list(r)
        if len(r) != len(headers):
            raise ValueError(f"table row has {len(r)} cells, expected {len(headers)}: {r!r}")
        lines.append("| " + " | ".join(fmt(c, digits) for c in r) + " |")
    return "\n".join(lines) + "\n"


def csv_cell(v: Any) -> Any:
    """A CSV cell: floats with 12 significant digits, so that arithmetic noise
    (42.300000000000004) does not reach the file; None as an empty cell."""
    if v is None:
        return ""
    if isinstance(v, float) and math.isfinite(v):
        return f"{v:.12g}"
    return v


def write_csv(path: str | os.PathLike, headers: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(headers)
    for r in rows:
        w.writerow([csv_cell(c) for c in r])
    return atomic_write_text(path, buf.getvalue())
