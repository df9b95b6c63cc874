"""BARN, the Benchmark for Autonomous Robot Navigation (docs/barn.md): its 300 worlds as maps,
the optimal paths, and the challenge's test protocol (:func:`evaluate`).

The worlds and path files ship inside the package (``iaofc/data/barn/barn-worlds.tar.xz``,
unchanged from the challenge's repository, MIT licence in ``iaofc/data/barn/LICENSE``); the
archive is read once, on first use, and each world is parsed (with :func:`load_gazebo_world`'s
safe parser) when first asked for and cached.

Frames: BARN's worlds are in metres in the Gazebo frame. A map's frame is [0, 8] x [0, 16]: the
Gazebo frame shifted by (+6.25, +1.0), i.e. bounds x in [-6.25, 1.75], y in [-1, 15]
(``Map.origin`` = (-6.25, -1.0); :func:`to_barn` / :func:`from_barn` convert).

One concept a module, everything public re-exported here as ``iaofc.sim.barn.*``: ``_archive``
(the shipped data or a checkout, the world numbering), ``_frames``, ``_metric`` (reference paths,
OT, the navigation metric), ``_worlds`` (worlds as maps, the splits), ``_controller``
(controllers by name), ``_result`` (:class:`BarnResult`) and ``_protocol`` (:func:`evaluate`).
"""
from __future__ import annotations

from ._archive import NUM_WORLDS
from ._controller import CONTROLLERS, TUNED_CONTROLLERS, controller, tuned_options
from ._frames import BOUNDS, GOAL, ORIGIN, START, START_HEADING_DEG, from_barn, to_barn
from ._metric import OPTIMAL_SPEED, navigation_metric, optimal_path, optimal_time, reference_path
from ._protocol import (DEFAULT_GUIDANCE, DEFAULT_ROBOT, SUCCESS_RADIUS, TIME_LIMIT, evaluate, protocol_options,
                        run_protocol, run_seeds)
from ._result import PUBLISHED_DWA, SUMMARY_KEYS, BarnResult, conditions
from ._worlds import START_GOAL_CLEARANCE, BarnWorld, BarnWorlds, world, worlds

__all__ = ["world", "worlds", "reference_path", "optimal_path", "optimal_time", "navigation_metric",
           "to_barn", "from_barn", "evaluate", "BarnResult", "BarnWorld", "NUM_WORLDS", "START", "GOAL",
           "START_HEADING_DEG", "BOUNDS", "ORIGIN", "SUCCESS_RADIUS", "TIME_LIMIT", "OPTIMAL_SPEED",
           "START_GOAL_CLEARANCE", "PUBLISHED_DWA", "DEFAULT_ROBOT", "DEFAULT_GUIDANCE", "protocol_options",
           "controller", "CONTROLLERS", "TUNED_CONTROLLERS", "tuned_options", "run_seeds", "run_protocol", "SUMMARY_KEYS", "conditions", "BarnWorlds"]
