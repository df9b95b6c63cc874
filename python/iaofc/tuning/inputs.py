"""Turning what users pass (names, paths, objects) into the native objects tuning needs
(``iaofc.tuning.inputs``: public, so that the layers above, the CLI among them, use it).

Kept in one place so that ``tune``, the reproduction and the CLI accept the same things:
controllers as FuzzySystem objects, ``.fis`` paths, or the presets ``table1`` / ``table7``;
maps as Map objects, built-in names (``static-complex``), or JSON paths.
"""
from __future__ import annotations

import hashlib
import os
import warnings
from pathlib import Path
from typing import Any, Sequence

from .._controllers import PRESETS, as_system, load_system, native_system

__all__ = ["PRESETS", "as_system", "load_controller", "native_system", "wrap_system", "fis_text",
           "parse_fis_text", "load_map", "resolve_maps", "portable_maps", "map_fingerprint", "random_map",
           "format_metrics", "save_path_plot", "save_gif"]

# Controllers: one converter for the whole package (iaofc._controllers).
load_controller = load_system


# ------------------------------------------------------------------ controllers

def wrap_system(native: Any) -> Any:
    """The user-facing :class:`iaofc.fuzzy.FuzzySystem` for a native one."""
    from ..fuzzy import FuzzySystem

    return FuzzySystem.from_native(native)


def fis_text(controller: Any) -> str:
    return native_system(controller).to_fis()


def parse_fis_text(text: str) -> Any:
    from .._core import fuzzy as _cf

    return wrap_system(_cf.parse_fis(text))


# ------------------------------------------------------------------ maps

def load_map(spec: Any) -> Any:
    """A :class:`iaofc.sim.maps.Map` from a Map, a built-in name, a JSON path or a dict."""
    from .._core import sim as _cs
    from ..sim import maps as _maps

    if isinstance(spec, _cs.Map):
        return _maps.Map._from_native(spec)
    return _maps.load_map(spec)


def _map_list(maps: Any) -> list[Any]:
    if maps is None:
        raise ValueError("maps: give at least one map")
    if isinstance(maps, (str, os.PathLike, dict)) or not isinstance(maps, Sequence):
        maps = [maps]
    maps = list(maps)
    if not maps:
        raise ValueError("maps: give at least one map")
    out = []
    for i, m in enumerate(maps):
        try:
            out.append(load_map(m))
        except (ValueError, TypeError) as exc:
            raise type(exc)(f"maps[{i}]: {exc}") from None
    return out


def resolve_maps(maps: Any) -> tuple[list[Any], list[str]]:
    """(native maps, names) for whatever ``tune`` was given."""
    ms = _map_list(maps)
    return [m.native for m in ms], [m.name for m in ms]


def portable_maps(maps: Any) -> list[Any]:
    """The maps in a picklable form for other processes: built-in names stay names, the rest
    become their JSON dicts."""
    from ..sim import maps as _maps

    if isinstance(maps, (str, os.PathLike, dict)) or not isinstance(maps, Sequence):
        maps = [maps]
    builtin = set(_maps.builtin_maps())
    out = []
    for m in maps:
        if isinstance(m, str) and m in builtin:
            out.append(m)
        else:
            out.append(_map_list([m])[0].to_dict())
    return out


def map_fingerprint(native_map: Any) -> str:
    from ..sim import maps as _maps

    d = _maps.Map._from_native(native_map).to_dict()
    import json

    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


def random_map(seed: int, **options: Any) -> Any:
    """``iaofc.sim.random_map(seed, **options)``."""
    from ..sim import maps as _maps

    return _maps.random_map(int(seed), **options)


# ------------------------------------------------------------------ single episodes

def run_episode(controller: Any, world_map: Any, *, seed: int = 0, noise: float = 0.0,
                dropout: float = 0.0, max_steps: int | None = None, trace: bool = True
                ) -> tuple[dict[str, Any], Any]:
    """Deprecated: ``iaofc.sim.run_episode(world_map, controller, noise_sigma=...)`` (map first,
    as everywhere) and its ``metrics()``. Returns (metrics dict, :class:`iaofc.sim.Episode`)."""
    from .. import sim

    warnings.warn("iaofc.tuning.inputs.run_episode(controller, map, noise=...) is deprecated; use "
                  "iaofc.sim.run_episode(map, controller, noise_sigma=...)", DeprecationWarning, stacklevel=2)
    kw: dict[str, Any] = {} if max_steps is None else {"max_steps": int(max_steps)}
    ep = sim.run_episode(load_map(world_map), controller, seed=int(seed), trace=trace,
                         noise_sigma=float(noise), dropout=float(dropout), **kw)
    return ep.metrics(), ep


def format_metrics(name: str, m: dict[str, Any]) -> str:
    mc = m.get("min_clearance")
    clear = f"{mc:.2f}" if isinstance(mc, float) else "n/a"
    return (f"{name}: {m['outcome']} after {m['steps']} steps, length {m['path_length']:.1f}, "
            f"time {m['time']:.1f} s, min clearance {clear}, cost {m['cost']:.4f}")


def save_path_plot(world_map: Any, episode: Any, path: str | os.PathLike,
                   label: str | None = None) -> Path:
    from .._io import atomic_savefig
    from ..sim.plotting import plot_map

    import matplotlib.pyplot as plt

    fig = plot_map(load_map(world_map), [episode], labels=[label or episode.controller])
    try:
        return atomic_savefig(fig, path)
    finally:
        plt.close(fig)


def save_gif(world_map: Any, episode: Any, path: str | os.PathLike) -> Path:
    from ..sim.plotting import animate_episode

    return animate_episode(load_map(world_map), episode, path, fps=10, max_frames=40)
