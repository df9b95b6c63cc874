"""Gazebo SDF worlds as maps: :func:`load_gazebo_world` (docs/barn.md, "Gazebo worlds").

The file is untrusted XML: it is parsed with defusedxml (no DTD entities, no external
references), and every number is checked before it reaches the native map.
"""
from __future__ import annotations

import math
import os
import re
import stat
from pathlib import Path
from typing import Any, Sequence

from .maps import Map

__all__ = ["load_gazebo_world", "MAX_WORLD_BYTES", "MAX_MODELS", "DEFAULT_START_GOAL_CLEARANCE"]

#: Largest world file read (bytes); BARN's are about 0.5 MB.
MAX_WORLD_BYTES: int = 64 * 1024 * 1024
#: Most obstacle models a world may have; BARN's have at most 365.
MAX_MODELS: int = 100_000
#: How far (metres) start and goal must keep from obstacles and edges unless ``extra`` says
#: otherwise: a Gazebo world is in metres, where the map default (5, in the paper's map units)
#: would refuse most worlds; 0.3 m is what BARN's worlds use (about the Jackal's radius).
DEFAULT_START_GOAL_CLEARANCE: float = 0.3

_IGNORED_GEOMETRY = ("plane",)  # ground planes: the floor, not an obstacle
_TILT_TOL = 1e-9  # radians of roll/pitch still taken as upright
# SDF numbers as sdformat reads them: ASCII decimals separated by XML whitespace. Python's
# float() also takes '1_000', full-width or other Unicode digits and surrounding Unicode spaces.
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_NON_FINITE = re.compile(r"[+-]?(?:inf|infinity|nan)", re.IGNORECASE)
_XML_SPACE = " \t\r\n"
_BOOL = {"true": True, "1": True, "false": False, "0": False}  # sdformat's bool values


class _Refused(ValueError):
    """A problem in one model (the caller adds the file name)."""


def _numbers(text: str | None, n: int, what: str) -> list[float]:
    body = (text or "").strip(_XML_SPACE)
    parts = re.split(f"[{_XML_SPACE}]+", body) if body else []
    if len(parts) != n:
        raise _Refused(f"{what}: expected {n} numbers, got {text!r}")
    out = []
    for p in parts:
        if _NON_FINITE.fullmatch(p):
            raise _Refused(f"{what}: must be finite, got {p!r}")
        if not _NUMBER.fullmatch(p):
            raise _Refused(f"{what}: not a number: {p!r}")
        v = float(p)
        if not math.isfinite(v):  # e.g. 1e999
            raise _Refused(f"{what}: must be finite, got {p!r}")
        out.append(v)
    return out


def _pose(elem: Any, what: str) -> tuple[float, float, float]:
    """(x, y, yaw) of an element's <pose> (identity when absent); tilted poses are refused."""
    p = elem.find("pose")
    if p is None:
        return 0.0, 0.0, 0.0
    frame = p.get("relative_to", p.get("frame", ""))
    if frame:
        raise _Refused(f"{what}: pose relative to frame {frame!r} is not supported")
    rotation = p.get("rotation_format", "euler_rpy")
    if rotation.strip(_XML_SPACE) != "euler_rpy":
        raise _Refused(f"{what}: pose rotation_format {rotation!r} is not supported (only euler_rpy)")
    degrees = _BOOL.get(p.get("degrees", "false").strip(_XML_SPACE).lower())
    if degrees is None:
        raise _Refused(f"{what}: pose degrees={p.get('degrees')!r}: expected true or false")
    x, y, _z, roll, pitch, yaw = _numbers(p.text, 6, f"{what} pose")
    if degrees:  # SDF 1.9: the three angles in degrees
        roll, pitch, yaw = math.radians(roll), math.radians(pitch), math.radians(yaw)
    if abs(roll) > _TILT_TOL or abs(pitch) > _TILT_TOL:
        raise _Refused(f"{what}: tilted pose (roll {roll}, pitch {pitch}); only upright shapes map to 2-D")
    # A yaw is an angle modulo a turn (exact for |yaw| <= pi); huge yaws would overflow when
    # composed (1e308 + 1e308) and leave sin/cos undefined.
    return x, y, math.remainder(yaw, math.tau)


def _compose(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, float, float]:
    """Pose b given in frame a, as a pose in a's parent frame (planar)."""
    ax, ay, at = a
    bx, by, bt = b
    c, s = math.cos(at), math.sin(at)
    return ax + c * bx - s * by, ay + s * bx + c * by, at + bt


def _positive(v: float, what: str) -> float:
    if not v > 0:
        raise _Refused(f"{what}: must be > 0, got {v!r}")
    return v


def _model_shapes(model: Any, name: str) -> list[dict]:
    """The obstacle shapes (world frame) of one <model>; [] for a ground plane."""
    if model.find("model") is not None:
        raise _Refused(f"model {name!r}: nested models are not supported")
    inc = model.find("include")
    if inc is not None:  # the included model's obstacles would be dropped
        raise _Refused(f"model {name!r}: <include> of {inc.findtext('uri', '?')!r} is not supported "
                       "(inline the model)")
    mpose = _pose(model, f"model {name!r}")
    shapes = []
    for link in model.findall("link"):
        lname = link.get("name", "")
        lpose = _compose(mpose, _pose(link, f"model {name!r} link {lname!r}"))
        for col in link.findall("collision"):
            where = f"model {name!r} collision {col.get('name', '')!r}"
            x, y, yaw = _compose(lpose, _pose(col, where))
            geom = col.find("geometry")
            kinds = [] if geom is None else list(geom)
            if len(kinds) != 1:
                raise _Refused(f"{where}: expected one geometry, got {len(kinds)}")
            g = kinds[0]
            if g.tag in _IGNORED_GEOMETRY:
                continue
            if g.tag == "cylinder":
                r = _numbers(g.findtext("radius"), 1, f"{where} cylinder radius")[0]
                if g.find("length") is not None:  # SDF's default is 1; a given one must be a length
                    length = _numbers(g.findtext("length"), 1, f"{where} cylinder length")[0]
                    _positive(length, f"{where} cylinder length")
                shapes.append({"type": "circle", "center": [x, y],
                               "radius": _positive(r, f"{where} cylinder radius")})
            elif g.tag == "box":
                sx, sy, sz = _numbers(g.findtext("size"), 3, f"{where} box size")
                _positive(sx, f"{where} box size x")
                _positive(sy, f"{where} box size y")
                _positive(sz, f"{where} box size z")
                shapes.append({"type": "rect", "center": [x, y], "size": [sx, sy],
                               "angle": math.degrees(yaw)})
            else:
                raise _Refused(f"{where}: {g.tag} geometry is not supported (only cylinder and box)")
    return shapes


def _parse(data: bytes) -> Any:
    import defusedxml.ElementTree as DET
    from defusedxml import DefusedXmlException
    from xml.etree.ElementTree import ParseError

    try:
        return DET.fromstring(data)
    except DefusedXmlException as e:
        raise _Refused(f"unsafe XML refused ({type(e).__name__}: entities and external references are not allowed)") from None
    except ParseError as e:
        raise _Refused(f"malformed XML: {e}") from None


def _point(v: Any, name: str, lengths: Sequence[int]) -> list[float]:
    try:
        vals = [float(x) for x in v]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {' or '.join(map(str, lengths))} numbers, got {v!r}") from None
    if len(vals) not in lengths or not all(math.isfinite(x) for x in vals):
        raise ValueError(f"{name}: expected {' or '.join(map(str, lengths))} finite numbers, got {v!r}")
    return vals


def _inside(shape: dict, x: float, y: float) -> bool:
    cx, cy = shape["center"]
    if shape["type"] == "circle":
        return math.hypot(x - cx, y - cy) < shape["radius"]
    a = math.radians(shape["angle"])
    dx, dy = x - cx, y - cy
    u = math.cos(a) * dx + math.sin(a) * dy
    v = -math.sin(a) * dx + math.cos(a) * dy
    return abs(u) < shape["size"][0] / 2 and abs(v) < shape["size"][1] / 2


def load_gazebo_world(path: "str | os.PathLike", *, start: Sequence[float] | None = None,
                      goal: Sequence[float] | None = None,
                      bounds: Sequence[float] | None = None, margin: float = 1.0,
                      name: str | None = None, extra: dict | None = None) -> Map:
    """Read a Gazebo SDF ``.world`` file into a :class:`Map`.

    Each ``<model>`` directly under ``<world>`` is read once (the ``<state>`` section, which
    repeats the poses, is not read): every collision geometry of its links becomes a static
    obstacle, a cylinder a circle and a box a rectangle with its yaw, at the model pose composed
    with the link's and the collision's poses. Ground planes (plane geometry) and lights are
    ignored; any other geometry (sphere, mesh, ...), nested models, ``<include>`` (in the world
    or in a model), ``<population>``, tilted poses, poses relative to named frames or given as
    quaternions are refused, naming the file and the model. ``<pose degrees="true">`` is read in
    degrees; a yaw is taken modulo a turn. Numbers are ASCII decimals (``1_000`` or full-width
    digits are refused); sizes, radii and cylinder lengths must be > 0.

    ``start`` = (x, y) or (x, y, heading in degrees) and ``goal`` = (x, y) are in the world
    file's frame (a Gazebo world has neither: ``goal`` is required, ``start`` defaults to the
    origin, where Gazebo spawns a robot). ``bounds`` = (x_min, x_max, y_min, y_max) in that
    frame (default: the obstacles', start's and goal's bounding box grown by ``margin``). The map frame
    is the world frame shifted so that (x_min, y_min) becomes (0, 0); the map's ``origin`` is
    (x_min, y_min) (:meth:`Map.to_world` / :meth:`Map.from_world` convert). ``name`` defaults to
    the file's stem; ``extra`` adds keys of the map JSON. Start and goal must keep
    ``start_goal_clearance`` from every obstacle and edge: :data:`DEFAULT_START_GOAL_CLEARANCE`
    (0.3 m) unless ``extra`` gives another (e.g. ``{"start_goal_clearance": 0.5}``).

    Only a regular file of at most :data:`MAX_WORLD_BYTES` is read (a FIFO or a device is refused
    without waiting on it).

    ValueError, naming the file (and the model), for malformed XML, DTD entities (entity bombs)
    or external references, non-finite or missing numbers, unsupported geometry, a start or
    goal inside an obstacle, and whatever else the map validation refuses.
    """
    p = Path(os.fspath(path))
    data = read_regular_file(p, MAX_WORLD_BYTES)
    return world_from_bytes(data, str(p), start=start, goal=goal, bounds=bounds, margin=margin,
                            name=p.stem if name is None else name, extra=extra)


_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def read_regular_file(path: "str | os.PathLike", limit: int) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, or ValueError naming the file.

    Anything but a regular file (a FIFO, a device, a folder) is refused before a byte is read:
    the file is opened non-blocking, so a FIFO without a writer does not block, and /dev/zero is
    never read. At most ``limit`` + 1 bytes are read whatever size the file reports (files in
    /proc report 0; a file may grow while it is read)."""
    where = str(os.fspath(path))
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as e:
        raise ValueError(f"{where}: cannot read: {e.strerror or e}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = next((k for test, k in _KINDS if test(st.st_mode)), "not a file")
            raise ValueError(f"{where}: not a regular file ({kind})")
        if st.st_size > limit:
            raise ValueError(f"{where}: larger than {limit} bytes")
        chunks, n = [], 0
        while n <= limit:
            b = os.read(fd, min(1 << 20, limit + 1 - n))
            if not b:
                break
            chunks.append(b)
            n += len(b)
    except OSError as e:
        raise ValueError(f"{where}: cannot read: {e.strerror or e}") from None
    finally:
        os.close(fd)
    if n > limit:
        raise ValueError(f"{where}: larger than {limit} bytes")
    return b"".join(chunks)


def world_from_bytes(data: bytes, where: str, *, start: Sequence[float] | None = None,
                     goal: Sequence[float] | None = None, bounds: Sequence[float] | None = None,
                     margin: float = 1.0, name: str = "gazebo-world", extra: dict | None = None) -> Map:
    """:func:`load_gazebo_world` of a file's content; ``where`` names it in errors."""
    try:
        root = _parse(data)
        world = root if root.tag == "world" else root.find("world")
        if world is None:
            raise _Refused(f"no <world> element (root is <{root.tag}>)")
        inc = world.find("include")
        if inc is not None:
            raise _Refused(f"<include> of {inc.findtext('uri', '?')!r} is not supported (inline the model)")
        pop = world.find("population")
        if pop is not None:  # models repeated by a distribution: none of them would be read
            raise _Refused(f"<population> {pop.get('name', '?')!r} is not supported (write its models out)")
        models = world.findall("model")
        if len(models) > MAX_MODELS:
            raise _Refused(f"{len(models)} models; at most {MAX_MODELS}")
        obstacles: list[dict] = []
        owners: list[str] = []
        for k, m in enumerate(models):
            mname = m.get("name", f"#{k}")
            for s in _model_shapes(m, mname):
                obstacles.append(s)
                owners.append(mname)
    except _Refused as e:
        raise ValueError(f"{where}: {e}") from None

    if goal is None:
        raise ValueError(f"{where}: a Gazebo world has no goal; give goal=(x, y)")
    sp = _point((0.0, 0.0) if start is None else start, "start", (2, 3))
    g = _point(goal, "goal", (2,))
    for label, (x, y) in (("start", sp[:2]), ("goal", g)):
        for shape, owner in zip(obstacles, owners):
            if _inside(shape, x, y):
                raise ValueError(f"{where}: {label} ({x:g}, {y:g}) is inside model {owner!r}")
    if bounds is None:
        xs = [sp[0], g[0]]
        ys = [sp[1], g[1]]
        for o in obstacles:
            r = o["radius"] if o["type"] == "circle" else math.hypot(*o["size"]) / 2
            xs += [o["center"][0] - r, o["center"][0] + r]
            ys += [o["center"][1] - r, o["center"][1] + r]
        mg = _point([margin], "margin", (1,))[0]
        bounds = (min(xs) - mg, max(xs) + mg, min(ys) - mg, max(ys) + mg)
    x0, x1, y0, y1 = _point(bounds, "bounds", (4,))
    if not (x1 > x0 and y1 > y0):
        raise ValueError(f"bounds: expected x_min < x_max and y_min < y_max, got {bounds!r}")
    shift = lambda c: [c[0] - x0, c[1] - y0]  # noqa: E731
    d: dict[str, Any] = {
        "name": name, "size": [x1 - x0, y1 - y0],
        "start": shift(sp) + sp[2:], "goal": shift(g), "origin": [x0, y0],
        "obstacles": [dict(o, center=shift(o["center"])) for o in obstacles],
    }
    d["start_goal_clearance"] = DEFAULT_START_GOAL_CLEARANCE
    if extra:
        d.update(extra)
    try:
        return Map.from_dict(d)
    except ValueError as e:
        def model(m: re.Match) -> str:  # obstacles[k] -> the model it came from
            k = int(m.group(1))
            return f"model {owners[k]!r}" if k < len(owners) else m.group(0)

        msg = re.sub(r"obstacles\[(\d+)\]", model, str(e))
        if msg.startswith(("start:", "goal:")):  # point to the options that decide it
            if "from the map edge" in msg:
                msg += (" (the start/goal clearance: set it with extra={'start_goal_clearance': ...}, "
                        "or grow the map with margin= or bounds=)")
            elif " within " in msg:
                msg += " (the start/goal clearance: set it with extra={'start_goal_clearance': ...})"
        raise ValueError(f"{where}: {msg}") from None
