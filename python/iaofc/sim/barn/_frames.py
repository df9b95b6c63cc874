"""BARN's frames: the challenge's start, goal and bounds in BARN's (Gazebo) frame, the map
frame (shifted by ORIGIN) and the two frames of the path cells."""
from __future__ import annotations

from typing import Any

import numpy as np

#: Start and goal in BARN's (Gazebo) frame, metres; the start faces +y (run.py: 1.57 rad).
START: tuple[float, float] = (-2.25, 3.0)
START_HEADING_DEG: float = 90.0
GOAL: tuple[float, float] = (-2.25, 13.0)
#: The map's extent in BARN's frame: (x_min, x_max, y_min, y_max).
BOUNDS: tuple[float, float, float, float] = (-6.25, 1.75, -1.0, 15.0)
#: Where the map's (0, 0) is in BARN's frame (map = BARN - ORIGIN).
ORIGIN: tuple[float, float] = (BOUNDS[0], BOUNDS[2])

_CELL = 0.15  # path grid cell (2 x the cylinder radius 0.075), metres
_GRID = 30  # the path grid: 30 x 30 cells (x 0...29 across, y 0...29 from start to goal)
# path cell (x, y) -> BARN frame: the generator's (where the cells are) and the challenge's
# scripts' (run.py, for the metric's path length): one cell off in x, 0.1 m in y.
_CELL_FRAMES = {"geometry": (-4.425, 5.175), "metric": (-4.575, 5.075)}


def to_barn(xy: Any) -> np.ndarray:
    """Map-frame points (..., 2) in BARN's (Gazebo) frame: xy + ORIGIN."""
    return np.asarray(xy, dtype=float) + np.asarray(ORIGIN)


def from_barn(xy: Any) -> np.ndarray:
    """BARN-frame points (..., 2) in the map frame: xy - ORIGIN."""
    return np.asarray(xy, dtype=float) - np.asarray(ORIGIN)

