"""The challenge's metric: the reference path of a world, its optimal time (OT) and the
navigation metric of a run."""
from __future__ import annotations

from typing import Any

import numpy as np

from ._archive import _index, _path_cells, _root
from ._frames import _CELL, _CELL_FRAMES, GOAL, START

#: The speed of the optimal time (m/s): OT = length of the optimal path / 2 m/s.
OPTIMAL_SPEED: float = 2.0


def reference_path(i: int, frame: str = "geometry", root: Any = None) -> np.ndarray:
    """World i's precomputed path (path_i.npy) as an (n, 2) array of cell centres in BARN's
    frame. ``frame="geometry"``: where the cells are (the generator's frame, 0.15 x - 4.425,
    0.15 y + 5.175; keeps >= 0.375 m from every cylinder); ``"metric"``: the challenge's scripts'
    conversion (0.15 x - 4.575, 0.15 y + 5.075), used only for the metric's optimal time."""
    if frame not in _CELL_FRAMES:
        raise ValueError(f"frame: expected 'geometry' or 'metric', got {frame!r}")
    return _cell_centres(_path_cells(_index(i), _root(root)), frame)


def optimal_path(i: int, root: Any = None) -> np.ndarray:
    """The path the metric measures, in BARN's frame: start, every cell (metric frame), goal."""
    return _optimal_path(_path_cells(_index(i), _root(root)))


def optimal_time(i: int, root: Any = None) -> float:
    """OT of world i: the length of :func:`optimal_path` at 2 m/s (seconds)."""
    return _optimal_time(_path_cells(_index(i), _root(root)))


# The same of given cells (a world built from one path file reads it once).

def _cell_centres(cells: np.ndarray, frame: str) -> np.ndarray:
    x0, y0 = _CELL_FRAMES[frame]
    return np.column_stack([_CELL * cells[:, 0] + x0, _CELL * cells[:, 1] + y0])


def _optimal_path(cells: np.ndarray) -> np.ndarray:
    return np.vstack([START, _cell_centres(cells, "metric"), GOAL])


def _optimal_time(cells: np.ndarray) -> float:
    p = _optimal_path(cells)
    return float(np.sum(np.hypot(*np.diff(p, axis=0).T)) / OPTIMAL_SPEED)


def navigation_metric(success: Any, time: Any, optimal_time: Any, lower: float = 2.0) -> np.ndarray:
    """The challenge's score of a run: success * OT / clip(T, lower OT, 8 OT). ``lower`` = 2 is
    run.py's formula since 2024-02 (at most 0.5, ``metric``); ``lower`` = 4 the earlier one under
    which the published DWA row was computed (at most 0.25, ``metric_4ot``). Broadcasts over
    arrays; a failed run scores 0 whatever its time (NaN times included)."""
    if not (isinstance(lower, (int, float)) and 0 < lower <= 8):
        raise ValueError(f"lower: expected a number in (0, 8], got {lower!r}")
    s = np.asarray(success, dtype=bool)
    ot = np.asarray(optimal_time, dtype=float)
    t = np.asarray(time, dtype=float)
    score = ot / np.clip(np.where(s, t, 8 * ot), lower * ot, 8 * ot)
    return np.where(s, score, 0.0)
