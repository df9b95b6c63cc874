"""Gazebo SDF import: counts, positions, composed poses and box yaw against hand-computed values;
every refusal names the file and the model; untrusted XML (entity bombs, external entities)."""
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

import iaofc.sim as sim
from iaofc.sim.gazebo import load_gazebo_world


def cylinder(name, x, y, r=0.5, yaw=0.0, extra=""):
    return f"""
    <model name='{name}'>
      <static>1</static>
      <pose frame=''>{x} {y} 0 0 0 {yaw}</pose>
      <link name='link'>{extra}
        <collision name='collision'>
          <geometry><cylinder><radius>{r}</radius><length>1</length></cylinder></geometry>
        </collision>
        <visual name='visual'>
          <geometry><cylinder><radius>{r}</radius><length>1</length></cylinder></geometry>
        </visual>
      </link>
    </model>"""


def box(name, pose, size, link_pose=None, col_pose=None):
    lp = f"<pose>{link_pose}</pose>" if link_pose else ""
    cp = f"<pose>{col_pose}</pose>" if col_pose else ""
    return f"""
    <model name='{name}'>
      <static>1</static>
      <pose>{pose}</pose>
      <link name='body'>{lp}
        <collision name='c'>{cp}
          <geometry><box><size>{size}</size></box></geometry>
        </collision>
      </link>
    </model>"""


GROUND = """
    <model name='ground_plane'>
      <static>1</static>
      <link name='link'>
        <collision name='collision'>
          <geometry><plane><normal>0 0 1</normal><size>100 100</size></plane></geometry>
        </collision>
      </link>
    </model>
    <light name='sun' type='directional'><pose>0 0 10 0 0 0</pose></light>"""


def sdf(models, state=""):
    return f"<?xml version='1.0'?>\n<sdf version='1.6'>\n  <world name='default'>{GROUND}{models}{state}\n  </world>\n</sdf>\n"


def write(tmp_path, text, name="w.world"):
    p = tmp_path / name
    p.write_text(text)
    return p


# A field far enough from start (0, 0) and goal (30, 0) for a start/goal clearance of 5.
MODELS = (cylinder("c1", 10, 6) + cylinder("c2", 15, -7, r=0.25) + cylinder("c3", 20, 8, r=1.0)
          + box("b1", "12 -10 0.5 0 0 0.5", "4 1 1"))
# The <state> section repeats every model (at other poses here, so reading it would show).
STATE = ("<state world_name='default'><model name='c1'><pose>99 99 0 0 0 0</pose></model>"
         + cylinder("c1", 25, 25) + "</state>")


def test_counts_positions_and_frame(tmp_path):
    p = write(tmp_path, sdf(MODELS, STATE))
    m = load_gazebo_world(p, start=(0, 0, 0), goal=(30, 0), bounds=(-10, 40, -20, 20))
    obs = m.obstacles
    assert [o["type"] for o in obs] == ["circle", "circle", "circle", "rect"]  # each model once
    assert m.size == (50, 40) and m.origin == (-10, -20)
    # map frame = world frame - (x_min, y_min)
    assert m.start == (10, 20) and m.goal == (40, 20)
    assert obs[0]["center"] == [20, 26] and obs[0]["radius"] == 0.5
    assert obs[1]["center"] == [25, 13] and obs[1]["radius"] == 0.25
    assert obs[2]["center"] == [30, 28] and obs[2]["radius"] == 1.0
    assert obs[3]["center"] == [22, 10] and obs[3]["size"] == [4, 1]
    assert obs[3]["angle"] == pytest.approx(math.degrees(0.5))
    np.testing.assert_allclose(m.to_world(m.start), (0, 0))
    np.testing.assert_allclose(m.from_world([(30, 0), (10, 6)]), [(40, 20), (20, 26)])
    assert m.name == "w"


def test_default_bounds_enclose_everything(tmp_path):
    m = load_gazebo_world(write(tmp_path, sdf(MODELS)), start=(0, 0), goal=(30, 0), margin=6)
    # obstacles' bounding boxes (a box by its half diagonal) plus the margin
    x0 = min(0, 10 - 0.5, 15 - 0.25, 20 - 1, 12 - math.hypot(4, 1) / 2) - 6
    y0 = min(0, -7 - 0.25, -10 - math.hypot(4, 1) / 2) - 6
    assert m.origin == pytest.approx((x0, y0))
    assert m.size[0] == pytest.approx(max(30, 21) + 6 - x0)


def test_box_pose_composed_with_link_and_collision(tmp_path):
    # model at (10, 0) yaw 90 deg; link offset (2, 0) yaw 30 deg in the model; collision offset
    # (1, 0) in the link.  By hand: the link is at (10, 2) facing 120 deg; the collision at
    # (10 + cos 120, 2 + sin 120) facing 120 deg.
    b = box("b", f"10 0 0 0 0 {math.pi / 2}", "2 1 1", link_pose=f"2 0 0 0 0 {math.pi / 6}",
            col_pose="1 0 0 0 0 0")
    m = load_gazebo_world(write(tmp_path, sdf(b)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    o = m.obstacles[0]
    np.testing.assert_allclose(m.to_world(o["center"]),
                               (10 + math.cos(2 * math.pi / 3), 2 + math.sin(2 * math.pi / 3)), atol=1e-12)
    assert o["angle"] == pytest.approx(120.0)


def test_box_yaw_changes_what_the_robot_hits(tmp_path):
    # A 20 x 1 wall across the straight line start -> goal, rotated 90 deg it lies along it.
    for yaw, blocked in ((math.pi / 2, True), (0.0, False)):
        b = box("wall", f"30 8 0 0 0 {yaw}", "20 1 1")
        m = load_gazebo_world(write(tmp_path, sdf(b)), start=(0, 0, 0), goal=(60, 0),
                              bounds=(-10, 70, -30, 30))
        assert sim.path_exists(m, clearance=1.0, resolution=0.5)
        # the straight segment y = 0 crosses the wall only when the wall stands across it
        c = np.array(m.to_world(m.obstacles[0]["center"]))
        half = np.array(m.obstacles[0]["size"]) / 2
        a = math.radians(m.obstacles[0]["angle"])
        extent_y = abs(math.sin(a)) * half[0] + abs(math.cos(a)) * half[1]
        assert (c[1] - extent_y < 0 < c[1] + extent_y) == blocked


@pytest.mark.parametrize("geometry", ["<sphere><radius>1</radius></sphere>",
                                      "<mesh><uri>model://x/mesh.dae</uri></mesh>"])
def test_other_geometry_is_refused_by_name(tmp_path, geometry):
    bad = (f"<model name='odd_one'><pose>5 5 0 0 0 0</pose><link name='l'><collision name='c'>"
           f"<geometry>{geometry}</geometry></collision></link></model>")
    p = write(tmp_path, sdf(MODELS + bad))
    with pytest.raises(ValueError, match=r"w\.world.*'odd_one'.*not supported"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "1e999"])
def test_non_finite_numbers_are_refused_by_name(tmp_path, value):
    p = write(tmp_path, sdf(MODELS + cylinder("bad_cyl", value, 3)))
    with pytest.raises(ValueError, match=r"w\.world.*'bad_cyl'.*finite"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    p = write(tmp_path, sdf(MODELS + cylinder("bad_r", 3, 3, r=value)))
    with pytest.raises(ValueError, match=r"w\.world.*'bad_r'"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_missing_and_bad_numbers_are_refused_by_name(tmp_path):
    for text, model in ((cylinder("short_pose", "1 2", 3), "short_pose"),
                        (cylinder("word", "abc", 3), "word"),
                        (cylinder("zero_r", 3, 9, r=0), "zero_r"),
                        (box("flat", "3 9 0 0 0 0", "0 1 1"), "flat"),
                        (cylinder("tilted", 3, 9).replace("3 9 0 0 0", "3 9 0 0.3 0", 1), "tilted")):
        p = write(tmp_path, sdf(MODELS + text))
        with pytest.raises(ValueError, match=rf"w\.world.*'{model}'"):
            load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_start_or_goal_inside_an_obstacle(tmp_path):
    p = write(tmp_path, sdf(MODELS))
    with pytest.raises(ValueError, match=r"w\.world: start \(10, 6\) is inside model 'c1'"):
        load_gazebo_world(p, start=(10, 6), goal=(30, 0))
    with pytest.raises(ValueError, match=r"w\.world: goal .* inside model 'b1'"):
        load_gazebo_world(p, start=(0, 0), goal=(12.5, -10))
    # close but outside: the map validation's clearance refuses it, naming the model
    with pytest.raises(ValueError, match=r"w\.world: start: within 5 of model 'c1'"):
        load_gazebo_world(p, start=(10, 4), goal=(30, 0), margin=6, extra={"start_goal_clearance": 5})
    assert load_gazebo_world(p, start=(10, 4), goal=(30, 0), margin=6).start_goal_clearance == 0.3
    with pytest.raises(ValueError, match="goal"):
        load_gazebo_world(p, start=(0, 0))


def test_malformed_xml(tmp_path):
    p = write(tmp_path, sdf(MODELS)[:-40])
    with pytest.raises(ValueError, match=r"w\.world: malformed XML"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    p = write(tmp_path, "<sdf><model name='x'/></sdf>")
    with pytest.raises(ValueError, match=r"w\.world: no <world>"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    with pytest.raises(ValueError, match="cannot read"):
        load_gazebo_world(tmp_path / "missing.world", start=(0, 0), goal=(30, 0), margin=6)


def test_entity_bomb_and_external_entities_are_refused(tmp_path):
    bomb = ("<?xml version='1.0'?>\n<!DOCTYPE lolz [<!ENTITY lol 'lol'>"
            + "".join(f"<!ENTITY lol{k} '{('&lol%s;' % (k - 1 if k > 1 else '')) * 10}'>" for k in range(1, 10))
            + "]>\n<sdf><world name='w'><model name='m'><pose>&lol9; 0 0 0 0 0</pose></model></world></sdf>")
    p = write(tmp_path, bomb, "bomb.world")
    with pytest.raises(ValueError, match=r"bomb\.world: unsafe XML"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    secret = tmp_path / "secret.txt"
    secret.write_text("1 2 0 0 0 0")
    ext = (f"<?xml version='1.0'?>\n<!DOCTYPE x [<!ENTITY e SYSTEM 'file://{secret}'>]>\n"
           "<sdf><world name='w'><model name='m'><pose>&e;</pose></model></world></sdf>")
    p = write(tmp_path, ext, "ext.world")
    with pytest.raises(ValueError, match=r"ext\.world: unsafe XML"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_include_and_nested_models_are_refused(tmp_path):
    p = write(tmp_path, sdf(MODELS + "<include><uri>model://table</uri></include>"))
    with pytest.raises(ValueError, match=r"w\.world: <include> of 'model://table'"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    nested = "<model name='outer'><model name='inner'/></model>"
    p = write(tmp_path, sdf(MODELS + nested))
    with pytest.raises(ValueError, match=r"w\.world: model 'outer': nested"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_imported_map_runs_an_episode(tmp_path):
    import iaofc.fuzzy as fuzzy

    m = load_gazebo_world(write(tmp_path, sdf(MODELS)), start=(0, 0), goal=(30, 0),
                          bounds=(-10, 40, -20, 20))
    ep = sim.run_episode(m, fuzzy.paper_controller(1), radius=0.3, v_max=2.0, goal_tolerance=1.0,
                         ray_range=10, max_steps=500)
    assert ep.outcome in ("goal", "collision", "timeout") and ep.steps > 0


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_mutated_worlds_load_or_are_refused_by_name(tmp_path, data):
    # Delete, duplicate or truncate lines, and replace numbers by garbage: the importer either
    # returns a valid map or raises ValueError naming the file; nothing else escapes.
    lines = sdf(MODELS, STATE).splitlines()
    for _ in range(data.draw(st.integers(1, 4))):
        k = data.draw(st.integers(0, len(lines) - 1))
        op = data.draw(st.sampled_from(["delete", "duplicate", "truncate", "number"]))
        if op == "delete":
            del lines[k]
        elif op == "duplicate":
            lines.insert(k, lines[k])
        elif op == "truncate":
            lines[k] = lines[k][: data.draw(st.integers(0, len(lines[k])))]
        else:
            lines[k] = re.sub(r"-?\d+(\.\d+)?", data.draw(st.sampled_from(
                ["nan", "inf", "1e308", "-1e300", "", "x", "0", "1e-300", "5 5"])), lines[k], count=1)
    p = write(tmp_path, "\n".join(lines), "fuzz.world")
    try:
        m = load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    except ValueError as e:
        assert "fuzz.world" in str(e) or str(e).startswith(("bounds", "margin"))
    else:
        assert isinstance(m, sim.Map) and len(m.obstacles) <= 6


# ------------------------------------------------------------------ content read as written, or refused

def test_include_inside_a_model_and_population_are_refused(tmp_path):
    # Nothing is dropped: an <include> inside a model, and a <population> (models repeated by a
    # distribution) would add obstacles the importer cannot place; both are refused by name.
    inc = ("<model name='shelf'><pose>5 5 0 0 0 0</pose>"
           "<include><uri>model://bookshelf</uri></include></model>")
    p = write(tmp_path, sdf(MODELS + inc))
    with pytest.raises(ValueError, match=r"w\.world: model 'shelf': <include> of 'model://bookshelf'"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    pop = ("<population name='trees'><model name='tree'>"
           "<link name='l'><collision name='c'><geometry><cylinder><radius>0.2</radius><length>1</length>"
           "</cylinder></geometry></collision></link></model>"
           "<pose>5 5 0 0 0 0</pose><box><size>4 4 0.01</size></box><model_count>5</model_count>"
           "<distribution><type>random</type></distribution></population>")
    p = write(tmp_path, sdf(MODELS + pop))
    with pytest.raises(ValueError, match=r"w\.world: <population> 'trees' is not supported"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_pose_in_degrees_is_honoured(tmp_path):
    # SDF 1.9: <pose degrees='true'> gives roll, pitch, yaw in degrees. A box at (10, 0) turned
    # by 90 degrees, its collision 1 m along the link's x: by hand at (10, 1), angle 90.
    b = ("<model name='b'><pose degrees='true'>10 0 0 0 0 90</pose><link name='l'>"
         "<collision name='c'><pose>1 0 0 0 0 0</pose>"
         "<geometry><box><size>2 1 1</size></box></geometry></collision></link></model>")
    m = load_gazebo_world(write(tmp_path, sdf(b)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    o = m.obstacles[0]
    np.testing.assert_allclose(m.to_world(o["center"]), (10, 1), atol=1e-12)
    assert o["angle"] == pytest.approx(90.0)
    # degrees='false' (the default) is radians; a tilt given in degrees is still a tilt
    flat = b.replace("degrees='true'>10 0 0 0 0 90", f"degrees='false'>10 0 0 0 0 {math.pi / 2}")
    m2 = load_gazebo_world(write(tmp_path, sdf(flat)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    assert m2.obstacles[0]["angle"] == pytest.approx(90.0)
    tilted = b.replace("10 0 0 0 0 90", "10 0 0 0 1 90")
    with pytest.raises(ValueError, match=r"w\.world: model 'b': tilted pose"):
        load_gazebo_world(write(tmp_path, sdf(tilted)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    for attr in ("degrees='yes'", "rotation_format='quat_xyzw'"):
        odd = b.replace("degrees='true'", attr)
        with pytest.raises(ValueError, match=r"w\.world: model 'b'.*(degrees|rotation_format)"):
            load_gazebo_world(write(tmp_path, sdf(odd)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))


@pytest.mark.parametrize("length", ["nan", "-3", "abc", "0", "inf"])
def test_cylinder_length_is_checked(tmp_path, length):
    text = cylinder("post", 5, 5).replace("<length>1</length></cylinder></geometry>\n        </collision>",
                                          f"<length>{length}</length></cylinder></geometry>\n        </collision>")
    assert f"<length>{length}</length>" in text
    p = write(tmp_path, sdf(MODELS + text))
    with pytest.raises(ValueError, match=r"w\.world: model 'post'.*cylinder length"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


@pytest.mark.parametrize("size", ["1 1 0", "1 1 -2", "1 1 nan"])
def test_box_height_is_checked(tmp_path, size):
    p = write(tmp_path, sdf(MODELS + box("slab", "3 9 0 0 0 0", size)))
    with pytest.raises(ValueError, match=r"w\.world: model 'slab'.*box size"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


@pytest.mark.parametrize("number", ["1_000", "\uff11\uff10", "\u0663", "0x10", "1e", ".", "+-1", "1.5\u00a0"])
def test_numbers_are_plain_decimal(tmp_path, number):
    # Python's float() reads '1_000', full-width and Arabic-Indic digits; SDF numbers are plain
    # ASCII decimals, so these are refused as "not a number" naming the model.
    p = write(tmp_path, sdf(MODELS + cylinder("odd_x", number, 3)))
    with pytest.raises(ValueError, match=r"w\.world: model 'odd_x' pose: not a number"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)


def test_plain_number_forms_are_read(tmp_path):
    b = box("b", "+10. -0.0 0 0 0 .5", "4E0 1e+0 1")
    m = load_gazebo_world(write(tmp_path, sdf(b)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    o = m.obstacles[0]
    np.testing.assert_allclose(m.to_world(o["center"]), (10, 0))
    assert o["size"] == [4, 1] and o["angle"] == pytest.approx(math.degrees(0.5))


@pytest.mark.parametrize("yaw", ["1e308", "-1e308", "1.7976931348623157e308"])
def test_huge_yaw_is_an_angle_modulo_a_turn(tmp_path, yaw):
    # Model and link both turned by 1e308 rad: their sum overflows unless each yaw is taken
    # modulo 2 pi (the documented reading); the box's angle is finite and its corners agree
    # with the yaw reduced by hand.
    b = box("spin", f"10 0 0 0 0 {yaw}", "2 1 1", link_pose=f"0 0 0 0 0 {yaw}")
    m = load_gazebo_world(write(tmp_path, sdf(b)), start=(0, 0), goal=(20, 0), bounds=(-10, 30, -10, 10))
    a = m.obstacles[0]["angle"]
    want = math.degrees(2 * math.remainder(float(yaw), 2 * math.pi))
    assert math.isfinite(a)
    assert math.cos(math.radians(a)) == pytest.approx(math.cos(math.radians(want)), abs=1e-9)
    assert math.sin(math.radians(a)) == pytest.approx(math.sin(math.radians(want)), abs=1e-9)


# ------------------------------------------------------------------ the defaults, and their message

def test_default_options_load_a_simple_world(tmp_path):
    # A 10 m world in metres with the defaults: the start/goal clearance and the margin are
    # metres too (0.3 and 1.0), so start and goal keep the clearance from the edges.
    text = sdf(cylinder("post", 5, 1.0, r=0.2))
    m = load_gazebo_world(write(tmp_path, text), goal=(10, 0))
    assert m.start_goal_clearance == pytest.approx(0.3)
    assert len(m.obstacles) == 1 and m.start == (1.0, 1.0) and m.origin == (-1.0, -1.0)


def test_start_goal_clearance_message_names_the_option(tmp_path):
    text = sdf(cylinder("post", 5, 1.0, r=0.2))
    with pytest.raises(ValueError, match=r"start_goal_clearance.*margin"):
        load_gazebo_world(write(tmp_path, text), goal=(10, 0), extra={"start_goal_clearance": 5.0})


# ------------------------------------------------------------------ files that are not regular files

def _returns(fn, seconds=60.0):
    """(done, exception) of fn() run on a daemon thread: a call that blocks forever fails the
    test instead of hanging it."""
    import threading

    box_ = {}

    def run():
        try:
            fn()
        except BaseException as e:  # noqa: BLE001 - handed back to the test
            box_["e"] = e

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    return not t.is_alive(), box_.get("e")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_is_refused_not_waited_on(tmp_path):
    fifo = tmp_path / "pipe.world"
    os.mkfifo(fifo)
    done, e = _returns(lambda: load_gazebo_world(fifo, goal=(10, 0)))
    assert done, "load_gazebo_world blocked on a FIFO"
    assert isinstance(e, ValueError) and "pipe.world" in str(e) and "not a regular file" in str(e)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_a_device_is_refused():
    with pytest.raises(ValueError, match=r"/dev/zero: not a regular file"):
        load_gazebo_world("/dev/zero", goal=(10, 0))


def test_the_size_cap_is_on_the_bytes_read(tmp_path, monkeypatch):
    import iaofc.sim.gazebo as gz

    p = write(tmp_path, sdf(MODELS))
    size = p.stat().st_size
    monkeypatch.setattr(gz, "MAX_WORLD_BYTES", size - 1)
    with pytest.raises(ValueError, match=rf"w\.world: larger than {size - 1} bytes"):
        load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6)
    # a regular file that reports size 0 but has content (as /proc's do) is capped by what is read
    proc = Path("/proc/self/status")
    if proc.is_file() and proc.stat().st_size == 0:
        monkeypatch.setattr(gz, "MAX_WORLD_BYTES", 10)
        with pytest.raises(ValueError, match=r"/proc/self/status: larger than 10 bytes"):
            load_gazebo_world(proc, goal=(10, 0))
    monkeypatch.setattr(gz, "MAX_WORLD_BYTES", size)
    assert len(load_gazebo_world(p, start=(0, 0), goal=(30, 0), margin=6).obstacles) == 4
