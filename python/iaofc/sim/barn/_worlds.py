"""BARN's worlds as maps: :func:`world` (parsed once and cached) and the splits as lazy
:class:`BarnWorlds` sequences."""
from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any, Iterable

import numpy as np

from ..gazebo import world_from_bytes
from ..maps import Map
from ._archive import (NUM_WORLDS, FileId, _checkout_cells, _index, _path_cells, _path_file, _root, _world_bytes,
                       _world_file)
from ._frames import BOUNDS, GOAL, START, START_HEADING_DEG, from_barn
from ._metric import _cell_centres, _optimal_path, _optimal_time

#: Start and goal must keep this much (m) from every obstacle and edge (the map key).
START_GOAL_CLEARANCE: float = 0.3


def _split(split: str) -> list[int]:
    if split == "test":
        return list(range(0, NUM_WORLDS, 6))
    if split == "train":
        return [i for i in range(NUM_WORLDS) if i % 6 != 0]
    if split == "all":
        return list(range(NUM_WORLDS))
    raise ValueError(f"split: expected 'test', 'train' or 'all', got {split!r}")


class BarnWorlds(Sequence):
    """A sequence of BARN worlds, each a :class:`BarnWorld` loaded (and cached) when first
    indexed. ``indices``: the world numbers; slicing gives another ``BarnWorlds``, so
    ``iaofc.tune(c, worlds("train")[:5], ...)`` reads only those five worlds."""

    __slots__ = ("_indices", "_root")

    def __init__(self, indices: Iterable[int], root: Any = None):
        self._indices = tuple(_index(i) for i in indices)
        self._root = _root(root)

    indices = property(lambda self: list(self._indices), doc="The world numbers (0...299).")
    root = property(lambda self: self._root, doc="The BARN checkout read, or None (the shipped data).")

    def __len__(self) -> int:
        return len(self._indices)

    def __getitem__(self, k: Any) -> Any:
        if isinstance(k, slice):
            return BarnWorlds(self._indices[k], self._root)
        return world(self._indices[k], self._root)

    def __repr__(self) -> str:
        ix = self._indices
        shown = ", ".join(map(str, ix)) if len(ix) <= 6 else f"{ix[0]}, {ix[1]}, ..., {ix[-1]}"
        return f"BarnWorlds({len(ix)} worlds: {shown})"


def worlds(split: str = "test", root: Any = None) -> BarnWorlds:
    """The worlds of a split as a :class:`BarnWorlds` sequence (maps loaded lazily;
    ``.indices`` the numbers): ``"test"`` the challenge's 50 (0, 6, ..., 294), ``"train"``
    the other 250, ``"all"`` 0...299. This is the one source of the test list: tune and
    choose options on ``"train"`` only."""
    return BarnWorlds(_split(split), root)



class BarnWorld(Map):
    """A BARN world as a :class:`Map` (map frame, metres) with its reference path.

    ``index``; ``path``: the reference path's cells (geometry frame) in map coordinates;
    ``metric_path``: start, cells (metric frame), goal in map coordinates; ``optimal_time``: OT
    (also in the map's JSON, so the ``cost="barn"`` episode cost uses it).
    """

    __slots__ = ("_index", "_path", "_metric_path")
    _index: int
    _path: np.ndarray
    _metric_path: np.ndarray

    index = property(lambda self: self._index)
    path = property(lambda self: self._path.copy())
    metric_path = property(lambda self: self._metric_path.copy())


def _build(i: int, data: bytes, where: str, cells: np.ndarray) -> BarnWorld:
    # The importer validates the world in BARN's frame (models, numbers, start/goal inside a model).
    m = world_from_bytes(data, where, start=(*START, START_HEADING_DEG), goal=GOAL, bounds=BOUNDS,
                         name=f"barn-{i}", extra={"start_goal_clearance": START_GOAL_CLEARANCE})
    ot = _optimal_time(cells)  # > 0: the path runs from start to goal, 10 m apart
    m._data["optimal_time"] = ot
    m.native.optimal_time = ot
    w = BarnWorld(m._data, m.native)  # the validated map, not built a second time
    w._index = i
    w._path = from_barn(_cell_centres(cells, "geometry"))
    w._metric_path = from_barn(_optimal_path(cells))
    for a in (w._path, w._metric_path):
        a.flags.writeable = False
    return w


@functools.lru_cache(maxsize=None)
def _shipped_world(i: int) -> BarnWorld:
    return _build(i, *_world_bytes(i, None), _path_cells(i, None))


@functools.lru_cache(maxsize=NUM_WORLDS)
def _checkout_world(i: int, world_file: FileId, path_file: FileId) -> BarnWorld:
    """A checkout's world, cached by its files' identities (a changed file is read again)."""
    return _build(i, *_world_bytes(i, world_file), _checkout_cells(path_file))


def world(i: int, root: Any = None) -> BarnWorld:
    """BARN world i (0...299) as a ready map: its cylinders as circles, the challenge's start
    (heading +y) and goal, the agreed bounds, and its reference path (see :class:`BarnWorld`).
    ``root``: a BARN checkout to read instead of the shipped data (world_i.world and
    path_i.npy, or its worlds/BARN/ and path_files/ folders), read again when its files change."""
    i, r = _index(i), _root(root)
    if r is None:
        return _shipped_world(i)
    return _checkout_world(i, _world_file(i, r), _path_file(i, r))

