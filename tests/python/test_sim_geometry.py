"""Convex decomposition against numpy geometry, on hand-made and random simple polygons."""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from iaofc._core import sim as _native


def area(p):
    p = np.asarray(p, dtype=float)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def is_convex_ccw(p):
    p = np.asarray(p, dtype=float)
    e = np.roll(p, -1, axis=0) - p
    cr = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    return bool(np.all(cr > -1e-9 * np.max(np.abs(e)) ** 2)) and area(p) > 0


def check(poly):
    pieces = _native.convex_decomposition(poly)
    verts = {tuple(v) for v in poly}
    total = 0.0
    for q in pieces:
        assert 3 <= len(q) <= 8
        assert is_convex_ccw(q)
        assert all(tuple(v) in verts for v in q)  # no new vertices (ear clipping + merging)
        total += area(q)
    assert total == pytest.approx(abs(area(poly)), rel=1e-9)
    return pieces


def test_l_u_and_comb():
    assert len(check([[0, 0], [30, 0], [30, 10], [10, 10], [10, 30], [0, 30]])) == 2
    assert len(check([[0, 0], [30, 0], [30, 30], [20, 30], [20, 10], [10, 10], [10, 30], [0, 30]])) == 3
    ring = [[50 + 40 * math.cos(a), 50 + 40 * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 30, endpoint=False)]
    assert len(check(ring)) >= 5  # convex but 30 vertices: several pieces of <= 8
    assert len(check(ring[::-1])) >= 5  # clockwise too


@st.composite
def star_polygons(draw):
    # Random simple polygons: vertices at increasing angles around a centre, random radii.
    n = draw(st.integers(3, 24))
    cuts = sorted(draw(st.lists(st.floats(0, 1, exclude_max=True), min_size=n, max_size=n, unique=True)))
    if any(b - a < 0.01 for a, b in zip(cuts, cuts[1:] + [cuts[0] + 1])):
        cuts = [k / n for k in range(n)]
    radii = draw(st.lists(st.floats(5, 100), min_size=n, max_size=n))
    pts = [[250 + r * math.cos(2 * math.pi * c), 250 + r * math.sin(2 * math.pi * c)] for r, c in zip(radii, cuts)]
    if draw(st.booleans()):
        pts = pts[::-1]
    return pts


@settings(max_examples=150, deadline=None)
@given(star_polygons())
def test_random_simple_polygons(poly):
    problem = _native.polygon_problem(poly)
    if problem:  # e.g. two vertices closer than the weld distance, or (nearly) collinear
        with pytest.raises(ValueError):
            _native.convex_decomposition(poly)
        return
    try:
        check(poly)
    except ValueError as e:  # only slivers too thin for Box2D may be refused, and say so
        assert "too thin" in str(e) or "degenerate" in str(e)


def test_bad_polygons_raise_value_error():
    for bad, msg in [([[0, 0], [10, 10], [10, 0], [0, 10]], "self-intersecting"),
                     ([[0, 0], [1, 1]], "at least 3"),
                     ([[0, 0], [10, 0], [float("inf"), 3]], "not finite"),
                     ([[0, 0], [10, 0], [20, 0]], "self-intersecting|zero area")]:
        with pytest.raises(ValueError, match=msg):
            _native.convex_decomposition(bad)


def test_a_finely_sampled_circle_is_refused_with_advice():
    """The pieces come from the polygon's own vertices, so a dense circle would need slivers;
    the message says what to do instead."""
    import json

    from iaofc import sim

    pts = [[250 + 50 * math.cos(2 * math.pi * k / 900), 250 + 50 * math.sin(2 * math.pi * k / 900)]
           for k in range(900)]
    m = sim.load_map("static-simple").to_json()
    d = json.loads(m) if isinstance(m, str) else m
    d["obstacles"] = [{"type": "polygon", "points": pts}]
    with pytest.raises(ValueError, match=r"obstacles\[0\]\.points: too thin .*fewer vertices, or use a circle"):
        sim.load_map(d)
    coarse = {"type": "polygon", "points": pts[::30]}  # 30 vertices: fine
    d["obstacles"] = [coarse]
    assert len(sim.load_map(d).obstacles) == 1
