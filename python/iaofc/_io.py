"""Small file helpers shared by the package: atomic writes of text, JSON and bytes, and a report's
folder written as one set (:class:`ReportSet`)."""
from __future__ import annotations

import json
import os
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Any, Iterable


def _umask() -> int:
    """The process's umask (read without changing it where Linux allows)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)  # elsewhere: the classic set-and-restore (no other way to read it)
    os.umask(mask)
    return mask


def _final_mode(path: Path) -> int:
    """The mode a file written at ``path`` should get: an existing file's own mode (replacing it
    keeps its permissions), else what ``open(path, "w")`` would give under the umask.

    ``mkstemp`` creates its file 0600 whatever the umask; without this every result would be
    private to its owner."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except FileNotFoundError:
        return 0o666 & ~_umask()


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically: a temporary file in the same folder, fsync, rename.

    A reader never sees a half-written file, and an interrupted write leaves the old file intact.
    The file gets the permissions of a plain write under the user's umask; replacing a file
    keeps its mode.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            os.chmod(f.fileno(), _final_mode(path))
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike, obj: Any, **kwargs: Any) -> Path:
    """Serialise ``obj`` as JSON (indent 2 unless given) and write it atomically."""
    kwargs.setdefault("indent", 2)
    return atomic_write_text(path, json.dumps(obj, **kwargs) + "\n")


def atomic_savefig(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Save a matplotlib figure atomically (format from the suffix)."""
    import io

    path = Path(path)
    buf = io.BytesIO()
    kwargs.setdefault("dpi", 120)
    kwargs.setdefault("bbox_inches", "tight")
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", **kwargs)
    return atomic_write_bytes(path, buf.getvalue())


# ------------------------------------------------------------------ a report's files as one set

def check_report_dir(out: str | os.PathLike, names: Iterable[str], option: str = "out") -> Path:
    """Refuse ``out`` as a report folder before any work: it must be a folder or not exist, a
    folder's entries must all be ``names`` (the files and folders the report writes, so
    replacing an earlier report never deletes anything else), it must not hold the current
    folder, and its parent must be writable. Returns ``out`` made absolute.

    Raises ValueError (naming the path and what is wrong) or OSError (with its filename)."""
    p = Path(os.path.abspath(out))
    if p.is_symlink():  # a link to the report folder: replace the folder it points to
        p = Path(os.path.realpath(p))
    shown = os.fspath(out)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} {shown} exists and is not a folder")
    anc = p
    while not anc.exists() and anc != anc.parent:
        anc = anc.parent
    if anc != p and not anc.is_dir():
        raise ValueError(f"{option} {shown}: {anc} is a file, not a folder")
    if p.exists():
        cwd, real = Path(os.path.realpath(os.getcwd())), Path(os.path.realpath(p))
        if real == cwd or real in cwd.parents:
            raise ValueError(f"{option} {shown} holds the current folder; give a folder of its own")
        allowed = set(names)
        foreign = sorted(e.name for e in p.iterdir() if e.name not in allowed and not e.name.startswith("."))
        if foreign:
            raise ValueError(f"{option} {shown} holds files that are not this report's ({', '.join(foreign[:3])}"
                             f"{', ...' if len(foreign) > 3 else ''}); writing replaces the folder as a whole, "
                             "so give an empty or new folder")
    base = p.parent if p.exists() else anc
    try:  # the sibling temporary folder the report is written into
        os.rmdir(tempfile.mkdtemp(prefix=f".{p.name}.", suffix=".check", dir=base))
    except OSError as exc:
        raise OSError(exc.errno, f"cannot write {option} {shown} ({exc.strerror or exc})", str(base)) from None
    return p


class ReportSet:
    """A folder of report files written as one set::

        with ReportSet(out, names) as tmp:
            ...write every file into tmp...

    The files go into a temporary sibling folder; when the block ends normally that folder
    replaces ``out`` (an earlier report is renamed aside, the new one renamed in, the old one
    removed: a reader sees the old set or the new one, never a mix). If the block raises, the
    temporary folder is removed and ``out`` is left as it was.

    Ctrl-C during the block is never lost: in the main thread SIGINT is recorded as well as
    raised, so a KeyboardInterrupt that Python swallows (raised inside a weakref callback or
    ``__del__``, as in matplotlib's clean-up) is raised again when the block ends (or at
    :meth:`check_interrupt`). Every pyplot figure opened in the block is closed when it ends.
    ``keep_interrupted``: publish what the block wrote even when it was interrupted (the
    reproduction's index of its finished parts), then raise KeyboardInterrupt.
    """

    def __init__(self, out: str | os.PathLike, names: Iterable[str], *, option: str = "out",
                 keep_interrupted: bool = False):
        self.names = tuple(names)
        self.out = check_report_dir(out, self.names, option)
        self.keep_interrupted = keep_interrupted
        self.tmp: Path | None = None
        self._sigint = False
        self._prev_handler: Any = None
        self._figures: set[int] | None = None

    def check_interrupt(self) -> None:
        """Raise KeyboardInterrupt if Ctrl-C was pressed in the block (and swallowed)."""
        if self._sigint:
            raise KeyboardInterrupt

    def _on_sigint(self, signum: int, frame: Any) -> None:
        self._sigint = True
        prev = self._prev_handler
        if callable(prev):
            prev(signum, frame)
        raise KeyboardInterrupt

    def __enter__(self) -> Path:
        import signal
        import sys
        import threading

        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.", suffix=".tmp", dir=self.out.parent))
        try:
            mode = stat.S_IMODE(os.stat(self.out).st_mode)
        except FileNotFoundError:
            mode = 0o777 & ~_umask()
        os.chmod(self.tmp, mode)
        plt = sys.modules.get("matplotlib.pyplot")
        self._figures = set(plt.get_fignums()) if plt is not None else set()
        if threading.current_thread() is threading.main_thread():
            prev = signal.getsignal(signal.SIGINT)
            if prev is not signal.SIG_IGN:
                self._prev_handler = prev
                signal.signal(signal.SIGINT, self._on_sigint)
        return self.tmp

    def _restore(self) -> None:
        import signal
        import sys

        if self._prev_handler is not None:
            signal.signal(signal.SIGINT, self._prev_handler)
            self._prev_handler = None
        plt = sys.modules.get("matplotlib.pyplot")
        if plt is not None:  # figures the block opened and left open (an interrupted plot)
            for n in set(plt.get_fignums()) - (self._figures or set()):
                plt.close(n)

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        assert self.tmp is not None
        try:
            self._restore()
        finally:
            publish = exc_type is None and (not self._sigint or self.keep_interrupted)
            if publish:
                replace_dir(self.tmp, self.out)
            else:
                shutil.rmtree(self.tmp, ignore_errors=True)
        if exc_type is None and self._sigint:
            raise KeyboardInterrupt


def replace_dir(new: str | os.PathLike, out: str | os.PathLike) -> Path:
    """Put the folder ``new`` at ``out`` (same file system): an existing ``out`` is renamed aside
    first and removed after the new one is in place (POSIX has no atomic swap of two folders;
    between the two renames ``out`` is briefly absent, never mixed)."""
    new, out = Path(new), Path(out)
    old = None
    if out.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".old", dir=out.parent))
        os.rename(out, old)  # onto the empty folder just made: allowed for folders
    try:
        os.rename(new, out)
    except BaseException:
        if old is not None:
            os.rename(old, out)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return out
