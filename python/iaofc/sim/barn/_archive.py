"""BARN's data: the shipped archive (read once, on first use) or a BARN checkout (``root=``),
the world numbering, and the raw world XML and path cells of world i.

A checkout's file is named by its identity (resolved path, device, inode, mtime, size): the
caches key on it, so a file changed on disk, or ``root="."`` after a ``chdir``, is read again.
Every file is read as a regular file with a size cap (:func:`..gazebo.read_regular_file`)."""
from __future__ import annotations

import functools
import io
import os
import re
import tarfile
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import gazebo as _gazebo
from ._frames import _GRID

NUM_WORLDS: int = 300
_DATA = Path(__file__).resolve().parent.parent.parent / "data" / "barn"
_ARCHIVE = _DATA / "barn-worlds.tar.xz"
_MEMBER = re.compile(r"(?:^|/)(world|path)_(\d+)\.(world|npy)$")
_MAX_PATH_CELLS = 100_000
_MAX_NPY_BYTES = 1 << 22  # 100,000 cells of int64 and a header, with room to spare
_NPY_MAGIC = b"\x93NUMPY"
# A checkout's file: (resolved path, st_dev, st_ino, st_mtime_ns, st_size).
FileId = tuple[str, int, int, int, int]


def _index(i: Any) -> int:
    if not isinstance(i, (int, np.integer)) or isinstance(i, bool) or not 0 <= i < NUM_WORLDS:
        raise ValueError(f"BARN world index: expected an integer in [0, {NUM_WORLDS}), got {i!r}")
    return int(i)



@functools.lru_cache(maxsize=1)
def _shipped() -> tuple[dict, dict]:
    """The shipped archive read once: ({i: zlib-compressed world XML}, {i: path cells})."""
    world_bytes: dict[int, bytes] = {}
    paths: dict[int, np.ndarray] = {}
    with tarfile.open(_ARCHIVE, "r:xz") as tar:
        for member in tar:
            m = _MEMBER.search(member.name)
            if not member.isfile() or not m:
                continue
            f = tar.extractfile(member)
            if f is None:
                continue
            data = f.read()
            k = int(m.group(2))
            if m.group(1) == "world":
                world_bytes[k] = zlib.compress(data, 1)  # 162 MB of XML kept in ~10 MB
            else:
                paths[k] = _cells(data, f"{_ARCHIVE}:{member.name}")
    return world_bytes, paths


def _cells(data: bytes, where: str) -> np.ndarray:
    """Path cells as BARN's path files hold them: an (n, 2) integer array of cells of the 30 x 30
    grid, each a step to one of its 8 neighbours (or a repeat: every shipped file repeats its
    first cell), from the grid's bottom row (y = 0) to its top row (y = 29)."""
    if not data.startswith(_NPY_MAGIC):
        raise ValueError(f"{where}: not a .npy file (it does not start with numpy's header)")
    try:
        a = np.load(io.BytesIO(data), allow_pickle=False)
    except ValueError as e:
        if "pickle" in str(e):
            raise ValueError(f"{where}: holds Python objects (a pickled array), refused; a path file "
                             "is an (n, 2) integer array") from None
        raise ValueError(f"{where}: not a readable .npy array: {e}") from None
    except (OSError, EOFError) as e:
        raise ValueError(f"{where}: not a readable .npy array: {e}") from None
    if (a.ndim != 2 or a.shape[1] != 2 or not 1 <= a.shape[0] <= _MAX_PATH_CELLS
            or not np.issubdtype(a.dtype, np.integer)):
        raise ValueError(f"{where}: expected an (n, 2) integer array of path cells, got {a.dtype} {a.shape}")
    out = (a < 0) | (a >= _GRID)  # compared in a's own dtype: no cast can wrap a huge cell
    if out.any():
        k = int(np.flatnonzero(out.any(axis=1))[0])
        raise ValueError(f"{where}: cell {k} {a[k].tolist()} is outside the {_GRID} x {_GRID} grid")
    a = a.astype(np.int64)
    jump = np.abs(np.diff(a, axis=0)).max(axis=1, initial=0) > 1
    if jump.any():
        k = int(np.flatnonzero(jump)[0])
        raise ValueError(f"{where}: not connected: cell {k} {a[k].tolist()} to cell {k + 1} "
                         f"{a[k + 1].tolist()} is not a step to one of the 8 neighbours")
    if a[0, 1] != 0:
        raise ValueError(f"{where}: the path must start in the grid's bottom row (y = 0), starts at {a[0].tolist()}")
    if a[-1, 1] != _GRID - 1:
        raise ValueError(f"{where}: the path must end in the grid's top row (y = {_GRID - 1}), "
                         f"ends at {a[-1].tolist()}")
    a.flags.writeable = False
    return a


def _find(root: Path, names: Sequence[str]) -> Path:
    for n in names:
        p = root / n
        if p.exists():  # a FIFO or a device is refused by the reader, not skipped
            return p
    raise ValueError(f"{root}: no {Path(names[0]).name} (looked for {', '.join(names)})")


# A BARN checkout: the dataset's own layout or the challenge's (jackal_helper/worlds/BARN/...).
_WORLD_DIRS = ("", "worlds/", "worlds/BARN/", "jackal_helper/worlds/BARN/", "barn/")
_PATH_DIRS = ("", "path_files/", "worlds/path_files/", "worlds/BARN/path_files/",
              "jackal_helper/worlds/BARN/path_files/", "barn/")


def _file_id(root: str, names: Sequence[str]) -> FileId:
    p = _find(Path(root), names)
    try:
        r = p.resolve()
        st = os.stat(r)
    except OSError as e:
        raise ValueError(f"{p}: cannot read: {e.strerror or e}") from None
    return str(r), st.st_dev, st.st_ino, st.st_mtime_ns, st.st_size


def _world_file(i: int, root: str) -> FileId:
    return _file_id(root, [f"{d}world_{i}.world" for d in _WORLD_DIRS])


def _path_file(i: int, root: str) -> FileId:
    return _file_id(root, [f"{d}path_{i}.npy" for d in _PATH_DIRS])


def _world_bytes(i: int, file: FileId | None) -> tuple[bytes, str]:
    """World i's XML and the name errors give it: shipped (``file`` None) or a checkout's file."""
    if file is None:
        return zlib.decompress(_shipped()[0][i]), f"BARN world_{i}.world (shipped)"
    return _gazebo.read_regular_file(file[0], _gazebo.MAX_WORLD_BYTES), file[0]


def _path_cells(i: int, root: str | None) -> np.ndarray:
    if root is None:
        a = _shipped()[1].get(i)
        if a is None:
            raise ValueError(f"BARN path_{i}.npy missing from {_ARCHIVE}")
        return a
    return _checkout_cells(_path_file(i, root))


@functools.lru_cache(maxsize=2 * NUM_WORLDS)
def _checkout_cells(file: FileId) -> np.ndarray:
    return _cells(_gazebo.read_regular_file(file[0], _MAX_NPY_BYTES), file[0])


def _root(root: Any) -> str | None:
    return None if root is None else os.fspath(root)

