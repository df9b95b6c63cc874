"""Markdown reports for the reproduction runs: tables, figures, and the index ``report.md``.

Everything is written atomically (``iaofc._io``), so an interrupted run never leaves a half-written
table or report behind.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Sequence

from .._io import atomic_savefig, atomic_write_json, atomic_write_text
# The table and CSV helpers live in the neutral iaofc._tables (the tuning layer uses them too);
# re-exported here, where the reports use them.
from .._tables import csv_cell, fmt, markdown_table, write_csv

__all__ = ["Report", "write_index", "files_under", "fmt", "markdown_table", "csv_cell", "write_csv"]


class Report:
    """A Markdown document built section by section and written atomically.

    Paths of figures and tables are stored relative to the report's folder so the output folder can
    be moved as a whole.
    """

    def __init__(self, path: str | os.PathLike, title: str):
        self.path = Path(path)
        self.dir = self.path.parent
        self.parts: list[str] = [f"# {title}\n"]
        self.files: list[Path] = []

    def _rel(self, p: str | os.PathLike) -> str:
        return Path(os.path.relpath(Path(p), self.dir)).as_posix()

    def heading(self, text: str, level: int = 2) -> None:
        self.parts.append(f"{'#' * level} {text}\n")

    def text(self, text: str) -> None:
        self.parts.append(text.rstrip() + "\n")

    def table(self, name: str, headers: Sequence[str], rows: Sequence[Sequence[Any]],
              caption: str | None = None, digits: int = 4) -> Path:
        """Add a table to the report and write it beside the report as ``<name>.csv``."""
        rows = [list(r) for r in rows]
        if caption:
            self.parts.append(f"**{caption}**\n")
        self.parts.append(markdown_table(headers, rows, digits))
        p = write_csv(self.dir / f"{name}.csv", headers, rows)
        self.files.append(p)
        self.parts.append(f"([{p.name}]({self._rel(p)}))\n")
        return p

    def figure(self, fig: Any, name: str, caption: str) -> Path:
        """Save a matplotlib figure as ``<name>.png`` (atomically), close it, and link it."""
        import matplotlib.pyplot as plt

        p = atomic_savefig(fig, self.dir / f"{name}.png")
        plt.close(fig)
        self.files.append(p)
        self.parts.append(f"![{caption}]({self._rel(p)})\n\n*{caption}*\n")
        return p

    def link(self, path: str | os.PathLike, caption: str) -> None:
        self.parts.append(f"- [{caption}]({self._rel(path)})\n")

    def json(self, name: str, obj: Any) -> Path:
        p = atomic_write_json(self.dir / f"{name}.json", obj)
        self.files.append(p)
        return p

    def render(self) -> str:
        return "\n".join(self.parts)

    def write(self) -> Path:
        p = atomic_write_text(self.path, self.render())
        self.files.append(p)
        return p


def files_under(folder: str | os.PathLike) -> list[Path]:
    """Every regular file under ``folder`` (sorted), hidden temporaries excluded."""
    folder = Path(folder)
    return sorted(p for p in folder.rglob("*") if p.is_file() and not p.name.startswith("."))


def write_index(out_dir: str | os.PathLike, parts: Sequence[tuple[str, str, Path]],
                title: str = "iaofc reproduction report", notes: Sequence[str] = ()) -> Path:
    """``out_dir/report.md``: one section per part (title, description, its folder) linking every file.

    A part that wrote its own ``report.md`` is linked first; images are shown inline.
    """
    out_dir = Path(out_dir)
    rep = Report(out_dir / "report.md", title)
    for n in notes:
        rep.text(n)
    for name, desc, folder in parts:
        rep.heading(name)
        if desc:
            rep.text(desc)
        folder = Path(folder)
        files = files_under(folder) if folder.exists() else []
        sub = folder / "report.md"
        items = []
        if sub.exists():
            items.append(f"- **[{name}: full report]({rep._rel(sub)})**")
        items += [f"- [{f.relative_to(out_dir).as_posix()}]({rep._rel(f)})" for f in files if f != sub]
        rep.text("\n".join(items) if items else "_(this part produced no files)_")
    return rep.write()
