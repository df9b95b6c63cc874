"""BARN's data: the shipped archive (read once, on first use) or a BARN checkout (``root=``),
the world numbering, and the raw world XML and path cells of world i."""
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

NUM_WORLDS: int = 300
_DATA = Path(__file__).resolve().parent.parent.parent / "data" / "barn"
_ARCHIVE = _DATA / "barn-worlds.tar.xz"
_MEMBER = re.compile(r"(?:^|/)(world|path)_(\d+)\.(world|npy)$")
_MAX_PATH_CELLS = 100_000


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
    try:
        a = np.load(io.BytesIO(data), allow_pickle=False)
    except (ValueError, OSError, EOFError) as e:
        raise ValueError(f"{where}: not a .npy array: {e}") from None
    if (a.ndim != 2 or a.shape[1] != 2 or not 1 <= a.shape[0] <= _MAX_PATH_CELLS
            or not np.issubdtype(a.dtype, np.integer)):
        raise ValueError(f"{where}: expected an (n, 2) integer array of path cells, got {a.dtype} {a.shape}")
    return a.astype(np.int64)


def _find(root: Path, names: Sequence[str]) -> Path:
    for n in names:
        p = root / n
        if p.is_file():
            return p
    raise ValueError(f"{root}: no {Path(names[0]).name} (looked for {', '.join(names)})")


# A BARN checkout: the dataset's own layout or the challenge's (jackal_helper/worlds/BARN/...).
_WORLD_DIRS = ("", "worlds/", "worlds/BARN/", "jackal_helper/worlds/BARN/", "barn/")
_PATH_DIRS = ("", "path_files/", "worlds/path_files/", "worlds/BARN/path_files/",
              "jackal_helper/worlds/BARN/path_files/", "barn/")


def _world_bytes(i: int, root: str | None) -> tuple[bytes, str]:
    if root is None:
        return zlib.decompress(_shipped()[0][i]), f"BARN world_{i}.world (shipped)"
    p = _find(Path(root), [f"{d}world_{i}.world" for d in _WORLD_DIRS])
    return p.read_bytes(), str(p)


@functools.lru_cache(maxsize=None)
def _path_cells(i: int, root: str | None) -> np.ndarray:
    if root is None:
        a = _shipped()[1].get(i)
        if a is None:
            raise ValueError(f"BARN path_{i}.npy missing from {_ARCHIVE}")
        return a
    p = _find(Path(root), [f"{d}path_{i}.npy" for d in _PATH_DIRS])
    return _cells(p.read_bytes(), str(p))


def _root(root: Any) -> str | None:
    return None if root is None else os.fspath(root)

