"""Navigation simulator"""

from collections.abc import Mapping, Sequence
from typing import Annotated, overload

import numpy
from numpy.typing import NDArray

import iaofc._core.fuzzy


class Shape:
    """An obstacle shape (polygon, circle or rect), map units."""

    @staticmethod
    def polygon(points: Sequence[Sequence[float]]) -> Shape: ...

    @staticmethod
    def circle(center: Sequence[float], radius: float) -> Shape: ...

    @staticmethod
    def rect(center: Sequence[float], size: Sequence[float], angle: float = 0.0) -> Shape: ...

    @property
    def kind(self) -> str: ...

    @property
    def points(self) -> list[list[float]]: ...

    @property
    def center(self) -> list[float]: ...

    @property
    def radius(self) -> float: ...

    @property
    def size(self) -> list[float]: ...

    @property
    def angle(self) -> float: ...

    def outline(self) -> list[list[float]]: ...

    def convex_pieces(self) -> list[list[list[float]]]: ...

class DynamicObstacle:
    """A moving obstacle."""

    @property
    def shape(self) -> Shape: ...

    @property
    def mode(self) -> str: ...

    @property
    def velocity(self) -> list[float]: ...

    @property
    def waypoints(self) -> list[list[float]]: ...

    @property
    def speed(self) -> float: ...

    @property
    def keyframes(self) -> list[list[float]]: ...

    @property
    def duration(self) -> float: ...

    def displacement(self, t: float) -> list[float]: ...

    def positions(self, t: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu', writable=False)]) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None))]:
        """
        The reference point's positions at the world times t (s), one row each.
        """

class Map:
    """
    A navigation map (native). Build with add_*; validate() names the JSON path.
    """

    def __init__(self, name: str, size: Sequence[float], start: Sequence[float], heading: float | None, goal: Sequence[float]) -> None: ...

    def add_obstacle(self, shape: Shape) -> None: ...

    def add_moving(self, shape: Shape, velocity: Sequence[float]) -> None: ...

    def add_path_follower(self, shape: Shape, waypoints: Sequence[Sequence[float]], speed: float, mode: str) -> None: ...

    def add_keyframed(self, shape: Shape, keyframes: Sequence[Sequence[float]], duration: float) -> None: ...

    def validate(self) -> None: ...

    @property
    def name(self) -> str: ...

    @property
    def size(self) -> list[float]: ...

    @property
    def start(self) -> list[float]: ...

    @property
    def heading(self) -> float | None: ...

    @property
    def start_heading(self) -> float: ...

    @property
    def goal(self) -> list[float]: ...

    @property
    def obstacles(self) -> list[Shape]: ...

    @property
    def dynamic(self) -> list[DynamicObstacle]: ...

    @property
    def start_goal_clearance(self) -> float: ...

    @start_goal_clearance.setter
    def start_goal_clearance(self, arg: float, /) -> None: ...

    @property
    def optimal_time(self) -> float: ...

    @optimal_time.setter
    def optimal_time(self, arg: float, /) -> None: ...

class RandomMapOptions:
    def __init__(self) -> None: ...

    @property
    def size(self) -> list[float]: ...

    @size.setter
    def size(self, arg: Sequence[float], /) -> None: ...

    @property
    def start(self) -> list[float]: ...

    @start.setter
    def start(self, arg: Sequence[float], /) -> None: ...

    @property
    def goal(self) -> list[float]: ...

    @goal.setter
    def goal(self, arg: Sequence[float], /) -> None: ...

    @property
    def num_obstacles(self) -> int: ...

    @num_obstacles.setter
    def num_obstacles(self, arg: int, /) -> None: ...

    @property
    def min_size(self) -> float: ...

    @min_size.setter
    def min_size(self, arg: float, /) -> None: ...

    @property
    def max_size(self) -> float: ...

    @max_size.setter
    def max_size(self, arg: float, /) -> None: ...

    @property
    def concave_fraction(self) -> float: ...

    @concave_fraction.setter
    def concave_fraction(self, arg: float, /) -> None: ...

    @property
    def num_dynamic(self) -> int: ...

    @num_dynamic.setter
    def num_dynamic(self, arg: int, /) -> None: ...

    @property
    def dynamic_speed(self) -> float: ...

    @dynamic_speed.setter
    def dynamic_speed(self, arg: float, /) -> None: ...

    @property
    def free_radius(self) -> float: ...

    @free_radius.setter
    def free_radius(self, arg: float, /) -> None: ...

    @property
    def ensure_path(self) -> bool: ...

    @ensure_path.setter
    def ensure_path(self, arg: bool, /) -> None: ...

    @property
    def path_clearance(self) -> float: ...

    @path_clearance.setter
    def path_clearance(self, arg: float, /) -> None: ...

    @property
    def path_resolution(self) -> float: ...

    @path_resolution.setter
    def path_resolution(self, arg: float, /) -> None: ...

def random_map(seed: int, options: RandomMapOptions) -> Map: ...

DEFAULT_PATH_CLEARANCE: float = 7.0

DEFAULT_START_GOAL_CLEARANCE: float = 5.0

DEFAULT_PATH_RESOLUTION: float = 2.0

DEFAULT_REPLAN_HZ: float = 5.0

def free_space_path(map: Map, clearance: float, resolution: float, path: bool = True) -> tuple[bool, list[list[float]]]:
    """
    (exists, polyline) of the static free-space check (GIL released); the polyline is empty without a path or with path=False.
    """

def polygon_problem(points: Sequence[Sequence[float]]) -> str: ...

def convex_decomposition(points: Sequence[Sequence[float]], max_vertices: int = 8) -> list[list[list[float]]]: ...

class World:
    """A map built into Box2D (reusable: reset() before each episode)."""

    def __init__(self, map: Map, scale: float = 0.0) -> None:
        """
        scale: Box2D units per map unit; 0 = default_world_scale (0.1 for the 500 x 500 maps)
        """

    @property
    def scale(self) -> float: ...

    def set_time(self, t: float) -> None: ...

    def reset(self) -> None: ...

    @property
    def time(self) -> float: ...

    def guidance_path(self, clearance: float, resolution: float, inflation: float = 0.0, inflation_weight: float = 0.0) -> list[list[float]]:
        """
        The smoothed shortest path (planned once per clearance, resolution, inflation, weight).
        """

    def cast_ray(self, origin: Sequence[float], angle: float, range: float) -> tuple[float, int]: ...

    def sense(self, pose: Sequence[float], robot: RobotConfig) -> tuple[list[float], list[int]]: ...

    def disc_collides(self, center: Sequence[float], radius: float) -> bool: ...

    def body_collides(self, pose: Sequence[float], robot: RobotConfig) -> bool:
        """
        Does robot's body (its footprint) at pose (x, y, theta) overlap an obstacle or leave the map?
        """

    def sweep_collides(self, pose: Sequence[float], v: float, omega: float, robot: RobotConfig, substep_fraction: float = 0.25) -> tuple[float, list[float]]:
        """
        The collision sweep of one control period (robot.dt) from pose with (v, omega) at the current time: (fraction of dt of the first colliding sub-step or -1, the pose there or at the end).
        """

    def clearance(self, center: Sequence[float], radius: float) -> float: ...

    def scan(self, pose: Sequence[float], robot: RobotConfig) -> tuple[NDArray[numpy.float64], NDArray[numpy.float64]]:
        """
        The noiseless laser scan of robot.laser from pose (x, y, theta): (ranges from the sensor, obstacle ids as floats; -1 = miss).
        """

    def dynamic_pose(self, index: int) -> list[float]: ...

class RobotConfig:
    def __init__(self) -> None: ...

    @property
    def radius(self) -> float: ...

    @radius.setter
    def radius(self, arg: float, /) -> None: ...

    @property
    def v_max(self) -> float: ...

    @v_max.setter
    def v_max(self, arg: float, /) -> None: ...

    @property
    def omega_max(self) -> float: ...

    @omega_max.setter
    def omega_max(self, arg: float, /) -> None: ...

    @property
    def dt(self) -> float: ...

    @dt.setter
    def dt(self, arg: float, /) -> None: ...

    @property
    def ray_range(self) -> float: ...

    @ray_range.setter
    def ray_range(self, arg: float, /) -> None: ...

    @property
    def ray_angle_deg(self) -> float: ...

    @ray_angle_deg.setter
    def ray_angle_deg(self, arg: float, /) -> None: ...

    @property
    def v_accel(self) -> float: ...

    @v_accel.setter
    def v_accel(self, arg: float, /) -> None: ...

    @property
    def omega_accel(self) -> float: ...

    @omega_accel.setter
    def omega_accel(self, arg: float, /) -> None: ...

    @property
    def slow_distance(self) -> float: ...

    @slow_distance.setter
    def slow_distance(self, arg: float, /) -> None: ...

    @property
    def shield_horizon(self) -> float:
        """
        The safety shield's look-ahead, s (0: off; needs a scan sensor; shield.hpp).
        """

    @shield_horizon.setter
    def shield_horizon(self, arg: float, /) -> None: ...

    @property
    def shield_margin(self) -> float: ...

    @shield_margin.setter
    def shield_margin(self, arg: float, /) -> None: ...

    @property
    def shield_reverse(self) -> float: ...

    @shield_reverse.setter
    def shield_reverse(self, arg: float, /) -> None: ...

    @property
    def shield_escape(self) -> float: ...

    @shield_escape.setter
    def shield_escape(self, arg: float, /) -> None: ...

    @property
    def min_fraction(self) -> float: ...

    @min_fraction.setter
    def min_fraction(self, arg: float, /) -> None: ...

    @property
    def laser(self) -> LaserConfig: ...

    @laser.setter
    def laser(self, arg: LaserConfig, /) -> None: ...

    @property
    def sensor(self) -> str:
        """
        The sensor's kind (a name of sensor_kinds()); '': 'laser' if laser.beams > 0, else 'rays'.
        """

    @sensor.setter
    def sensor(self, arg: str, /) -> None: ...

    @property
    def sensor_options(self) -> dict[str, float | str]:
        """
        The options of the sensor's kind (name -> number or string), checked against its specs.
        """

    @sensor_options.setter
    def sensor_options(self, arg: Mapping[str, float | str], /) -> None: ...

    @property
    def footprint(self) -> str:
        """
        The body that collides: 'disc' (the disc of radius) or 'jackal' (its chassis and four wheels).
        """

    @footprint.setter
    def footprint(self, arg: str, /) -> None: ...

    @property
    def footprint_boxes(self) -> list[list[float]]:
        """
        The footprint's boxes (x, y, half_x, half_y) in the robot frame (x ahead); empty for the disc.
        """

    @property
    def circumradius(self) -> float:
        """The farthest point of the body from the centre."""

    @property
    def reverse(self) -> bool: ...

    @reverse.setter
    def reverse(self, arg: bool, /) -> None: ...

    @property
    def tau_v(self) -> float: ...

    @tau_v.setter
    def tau_v(self, arg: float, /) -> None: ...

    @property
    def tau_omega(self) -> float: ...

    @tau_omega.setter
    def tau_omega(self, arg: float, /) -> None: ...

    @property
    def latency(self) -> int: ...

    @latency.setter
    def latency(self, arg: int, /) -> None: ...

    @property
    def slip(self) -> float: ...

    @slip.setter
    def slip(self, arg: float, /) -> None: ...

    @property
    def icr_offset(self) -> float:
        """
        The skid's instantaneous centre of rotation, m ahead of the centre (0: turns about the centre).
        """

    @icr_offset.setter
    def icr_offset(self, arg: float, /) -> None: ...

    @property
    def drift_sigma(self) -> float:
        """
        Seeded velocity noise on the body's x and y per period, sd drift_sigma * |omega| (0: none).
        """

    @drift_sigma.setter
    def drift_sigma(self, arg: float, /) -> None: ...

    @property
    def sensor_hz(self) -> float:
        """
        The sensor's rate (readings at k / sensor_hz, the controller seeing the latest); 0: every control step.
        """

    @sensor_hz.setter
    def sensor_hz(self, arg: float, /) -> None: ...

class LaserConfig:
    def __init__(self) -> None: ...

    @property
    def beams(self) -> int: ...

    @beams.setter
    def beams(self, arg: int, /) -> None: ...

    @property
    def fov_deg(self) -> float: ...

    @fov_deg.setter
    def fov_deg(self, arg: float, /) -> None: ...

    @property
    def range(self) -> float: ...

    @range.setter
    def range(self, arg: float, /) -> None: ...

    @property
    def offset(self) -> float: ...

    @offset.setter
    def offset(self, arg: float, /) -> None: ...

    @property
    def sector_deg(self) -> float: ...

    @sector_deg.setter
    def sector_deg(self, arg: float, /) -> None: ...

def time_scans(world: World, robot: RobotConfig, poses: Sequence[Sequence[float]], repeats: int, box2d: bool = False) -> float:
    """
    Benchmark: seconds per scan of robot.laser over the poses (box2d=True: the same beams as World.cast_ray calls), best of `repeats` passes (GIL released).
    """

def laser_kernels() -> str:
    """
    The scan's beam kernels in use: 'avx2' or 'baseline' (the same results).
    """

def force_baseline_laser_kernels(on: bool) -> None:
    """
    Tests and benchmarks: run later scans on the baseline kernels (process wide).
    """

class SensorNoise:
    def __init__(self) -> None: ...

    @property
    def sigma(self) -> float: ...

    @sigma.setter
    def sigma(self, arg: float, /) -> None: ...

    @property
    def dropout(self) -> float: ...

    @dropout.setter
    def dropout(self, arg: float, /) -> None: ...

class EpisodeOptions:
    def __init__(self) -> None: ...

    @property
    def robot(self) -> RobotConfig: ...

    @robot.setter
    def robot(self, arg: RobotConfig, /) -> None: ...

    @property
    def noise(self) -> SensorNoise: ...

    @noise.setter
    def noise(self, arg: SensorNoise, /) -> None: ...

    @property
    def goal_tolerance(self) -> float: ...

    @goal_tolerance.setter
    def goal_tolerance(self, arg: float, /) -> None: ...

    @property
    def max_steps(self) -> int: ...

    @max_steps.setter
    def max_steps(self, arg: int, /) -> None: ...

    @property
    def seed(self) -> int: ...

    @seed.setter
    def seed(self, arg: int, /) -> None: ...

    @property
    def clearance(self) -> bool: ...

    @clearance.setter
    def clearance(self, arg: bool, /) -> None: ...

    @property
    def substep_fraction(self) -> float: ...

    @substep_fraction.setter
    def substep_fraction(self, arg: float, /) -> None: ...

    @property
    def phase(self) -> float: ...

    @phase.setter
    def phase(self, arg: float, /) -> None: ...

    @property
    def trace_scan(self) -> bool: ...

    @trace_scan.setter
    def trace_scan(self, arg: bool, /) -> None: ...

    @property
    def clock_distance(self) -> float: ...

    @clock_distance.setter
    def clock_distance(self, arg: float, /) -> None: ...

    @property
    def profile(self) -> bool: ...

    @profile.setter
    def profile(self, arg: bool, /) -> None: ...

    @property
    def guidance(self) -> str: ...

    @guidance.setter
    def guidance(self, arg: str, /) -> None: ...

    @property
    def obstacle_range(self) -> float: ...

    @obstacle_range.setter
    def obstacle_range(self, arg: float, /) -> None: ...

    @property
    def raytrace_range(self) -> float: ...

    @raytrace_range.setter
    def raytrace_range(self, arg: float, /) -> None: ...

    @property
    def inscribed_radius(self) -> float: ...

    @inscribed_radius.setter
    def inscribed_radius(self, arg: float, /) -> None: ...

    @property
    def inflation_radius(self) -> float: ...

    @inflation_radius.setter
    def inflation_radius(self, arg: float, /) -> None: ...

    @property
    def cost_scaling_factor(self) -> float: ...

    @cost_scaling_factor.setter
    def cost_scaling_factor(self, arg: float, /) -> None: ...

    @property
    def replan_hz(self) -> float: ...

    @replan_hz.setter
    def replan_hz(self, arg: float, /) -> None: ...

    @property
    def lookahead(self) -> float: ...

    @lookahead.setter
    def lookahead(self, arg: float, /) -> None: ...

    @property
    def path_margin(self) -> float: ...

    @path_margin.setter
    def path_margin(self, arg: float, /) -> None: ...

    @property
    def path_resolution(self) -> float: ...

    @path_resolution.setter
    def path_resolution(self, arg: float, /) -> None: ...

    @property
    def path_inflation(self) -> float: ...

    @path_inflation.setter
    def path_inflation(self, arg: float, /) -> None: ...

    @property
    def path_inflation_weight(self) -> float: ...

    @path_inflation_weight.setter
    def path_inflation_weight(self, arg: float, /) -> None: ...

    @property
    def cost(self) -> str: ...

    @cost.setter
    def cost(self, arg: str, /) -> None: ...

    def validate(self) -> None: ...

def sensor_kinds() -> list:
    """
    The registered sensors (sensor.cpp): dicts of name, description and options (name, default, description, choices, min, max).
    """

def sensor_options(robot: RobotConfig) -> dict[str, float | str]:
    """
    robot.sensor_options checked against its kind's specs, with the defaults filled in.
    """

def sense(world: World, pose: Sequence[float], robot: RobotConfig, noise_sigma: float = 0.0, dropout: float = 0.0, seed: int = 0, step: int = 0) -> dict:
    """
    One reading of robot's sensor (any registered kind) from pose (x, y, theta), with the episode's noise of (seed, step): a dict of kind, rays (the three normalised readings), ray_obstacles, scan_beams, scan_range and, for a scan sensor, range, obstacle (ids as floats; -1 = no return), points (the returns' world-frame hit points), origin and heading.
    """

def robot_presets() -> list[tuple[str, str, EpisodeOptions]]:
    """
    The named robots (robot_presets.hpp): (name, description, EpisodeOptions with the preset's values).
    """

class EpisodeResult:
    @property
    def outcome(self) -> str: ...

    @property
    def steps(self) -> int: ...

    @property
    def time(self) -> float: ...

    @property
    def path_length(self) -> float: ...

    @property
    def shield_steps(self) -> int: ...

    @property
    def min_clearance(self) -> float: ...

    @property
    def mean_clearance(self) -> float: ...

    @property
    def heading_smoothness(self) -> float: ...

    @property
    def omega_smoothness(self) -> float: ...

    @property
    def compute_time_per_step(self) -> float: ...

    @property
    def final_distance(self) -> float: ...

    @property
    def cost(self) -> float: ...

    @property
    def phase(self) -> float: ...

    @property
    def final_pose(self) -> list[float]: ...

    @property
    def plans(self) -> int:
        """guidance='costmap': plans made (scheduled and triggered)"""

    @property
    def triggered_plans(self) -> int:
        """guidance='costmap': plans triggered by a newly marked cell on the path"""

    @property
    def failed_plans(self) -> int:
        """guidance='costmap': plans that found no path"""

    @property
    def expanded_cells(self) -> int:
        """guidance='costmap': cells expanded by all plans"""

    @property
    def profile(self) -> list[float]:
        """
        with profile=True: thread CPU seconds (scan, costmap, planning, control, collision, shield)
        """

class Costmap:
    """
    The sensed occupancy grid with inflation (docs/sim.md, Sensed costmap). Not shared between threads.
    """

    def __init__(self, width: float, height: float, resolution: float = 0.05, obstacle_range: float = 2.5, raytrace_range: float = 3.0, inscribed_radius: float = 0.267, inflation_radius: float = 0.3, cost_scaling_factor: float = 10.0) -> None: ...

    def update(self, origin: Sequence[float], hits: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)]) -> None:
        """Clears along the beams from origin to each hit, then marks the hits."""

    @property
    def shape(self) -> list[int]: ...

    def marked(self) -> NDArray[numpy.uint8]:
        """(ny, nx) uint8: 1 where marked"""

    def costs(self) -> NDArray[numpy.uint8]:
        """(ny, nx) uint8: costmap_2d's costs (254 lethal, 253 inscribed, 0 free)"""

def plan_on_costs(costs: Annotated[NDArray[numpy.uint8], dict(shape=(None, None), order='C', device='cpu', writable=False)], start: int, goal: int) -> tuple[bool, list[int], float, int]:
    """
    The global planner on a (ny, nx) uint8 cost grid from cell start to cell goal (j * nx + i): (found, cells, cost, expanded).
    """

class Command:
    """
    What a controller returns each step: v (units/s), omega (rad/s, counter-clockwise), steer (the fuzzy controllers' Steer; NaN otherwise).
    """

    @overload
    def __init__(self) -> None: ...

    @overload
    def __init__(self, v: float, omega: float, steer: float = float('nan')) -> None: ...

    @property
    def v(self) -> float: ...

    @v.setter
    def v(self, arg: float, /) -> None: ...

    @property
    def omega(self) -> float: ...

    @omega.setter
    def omega(self, arg: float, /) -> None: ...

    @property
    def steer(self) -> float: ...

    @steer.setter
    def steer(self, arg: float, /) -> None: ...

class EpisodeContext:
    """What a controller knows at an episode's start."""

    @property
    def robot(self) -> RobotConfig: ...

    @property
    def start(self) -> list[float]: ...

    @property
    def goal(self) -> list[float]: ...

    @property
    def start_heading(self) -> float: ...

class Observation:
    """What a controller sees at a step (a copy it may keep)."""

    def __init__(self, pose: Sequence[float], goal: Sequence[float], dleft: float = 1.0, dfront: float = 1.0, dright: float = 1.0, angle_goal: float = 0.0, distance_goal: float = 1.0, turn: float = 0.0, v: float = 0.0, omega: float = 0.0, step: int = 0, time: float = 0.0, scan: Sequence[float] | None = None) -> None:
        """
        A hand-built observation for probe_controller (readings normalised as the sensors' are; scan: ranges from the sensor, one per beam of the robot's laser).
        """

    @property
    def step(self) -> int: ...

    @property
    def time(self) -> float: ...

    @property
    def pose(self) -> list[float]: ...

    @property
    def goal(self) -> list[float]: ...

    @property
    def dleft(self) -> float:
        """DistanceFrontLeft."""

    @property
    def dfront(self) -> float:
        """DistanceFront."""

    @property
    def dright(self) -> float:
        """DistanceFrontRight."""

    @property
    def angle_goal(self) -> float: ...

    @property
    def distance_goal(self) -> float: ...

    @property
    def turn(self) -> float: ...

    @property
    def v(self) -> float:
        """The previous command's v."""

    @property
    def omega(self) -> float:
        """The previous command's omega."""

    @property
    def scan(self) -> object:
        """The laser's ranges from the sensor (None without the laser)."""

    def row(self) -> NDArray[numpy.float32]:
        """
        The observation as the vector env's 1 x 6 float32 row (VECTOR_OBS_NAMES).
        """

class Controller:
    """
    Controller interface: the native controllers, and Python subclasses (iaofc.sim.Controller) through a trampoline.
    """

    def __init__(self) -> None: ...

    @property
    def name(self) -> str: ...

def action_command(action: Sequence[float], robot: RobotConfig) -> Command:
    """
    The command a normalised action (a0, a1) asks for (the vector env's scaling, docs/gym.md).
    """

VECTOR_OBS_NAMES: list = ...

class SpeedLaw:
    """
    The fuzzy controller's speed: v_max * clamp(min reading / slow_distance, min_fraction, 1).
    """

    def __init__(self) -> None: ...

    @property
    def slow_distance(self) -> float: ...

    @slow_distance.setter
    def slow_distance(self, arg: float, /) -> None: ...

    @property
    def min_fraction(self) -> float: ...

    @min_fraction.setter
    def min_fraction(self, arg: float, /) -> None: ...

class FuzzyController(Controller):
    def __init__(self, system: iaofc._core.fuzzy.FuzzySystem, slow_distance: float = 0.5, min_fraction: float = 0.2) -> None: ...

    @property
    def system(self) -> iaofc._core.fuzzy.FuzzySystem: ...

class DWAParams:
    def __init__(self) -> None: ...

    @property
    def v_accel(self) -> float: ...

    @v_accel.setter
    def v_accel(self, arg: float, /) -> None: ...

    @property
    def omega_accel(self) -> float: ...

    @omega_accel.setter
    def omega_accel(self, arg: float, /) -> None: ...

    @property
    def horizon(self) -> float: ...

    @horizon.setter
    def horizon(self, arg: float, /) -> None: ...

    @property
    def v_samples(self) -> int: ...

    @v_samples.setter
    def v_samples(self, arg: int, /) -> None: ...

    @property
    def omega_samples(self) -> int: ...

    @omega_samples.setter
    def omega_samples(self, arg: int, /) -> None: ...

    @property
    def heading_weight(self) -> float: ...

    @heading_weight.setter
    def heading_weight(self, arg: float, /) -> None: ...

    @property
    def clearance_weight(self) -> float: ...

    @clearance_weight.setter
    def clearance_weight(self, arg: float, /) -> None: ...

    @property
    def velocity_weight(self) -> float: ...

    @velocity_weight.setter
    def velocity_weight(self, arg: float, /) -> None: ...

    @property
    def clearance_cap(self) -> float: ...

    @clearance_cap.setter
    def clearance_cap(self, arg: float, /) -> None: ...

    @property
    def safety_margin(self) -> float: ...

    @safety_margin.setter
    def safety_margin(self, arg: float, /) -> None: ...

    @property
    def memory_steps(self) -> int: ...

    @memory_steps.setter
    def memory_steps(self, arg: int, /) -> None: ...

class DWA(Controller):
    def __init__(self, params: DWAParams) -> None: ...

class APFParams:
    def __init__(self) -> None: ...

    @property
    def attractive_gain(self) -> float: ...

    @attractive_gain.setter
    def attractive_gain(self, arg: float, /) -> None: ...

    @property
    def repulsive_gain(self) -> float: ...

    @repulsive_gain.setter
    def repulsive_gain(self, arg: float, /) -> None: ...

    @property
    def influence(self) -> float: ...

    @influence.setter
    def influence(self, arg: float, /) -> None: ...

    @property
    def heading_gain(self) -> float: ...

    @heading_gain.setter
    def heading_gain(self, arg: float, /) -> None: ...

    @property
    def tangential(self) -> float: ...

    @tangential.setter
    def tangential(self, arg: float, /) -> None: ...

    @property
    def memory_steps(self) -> int: ...

    @memory_steps.setter
    def memory_steps(self, arg: int, /) -> None: ...

class APF(Controller):
    def __init__(self, params: APFParams) -> None: ...

class TrajectoryPlannerParams:
    """
    base_local_planner's TrajectoryPlanner (DWA mode): the challenge's values.
    """

    def __init__(self) -> None: ...

    @property
    def max_vel_x(self) -> float: ...

    @max_vel_x.setter
    def max_vel_x(self, arg: float, /) -> None: ...

    @property
    def min_vel_x(self) -> float: ...

    @min_vel_x.setter
    def min_vel_x(self, arg: float, /) -> None: ...

    @property
    def max_vel_theta(self) -> float: ...

    @max_vel_theta.setter
    def max_vel_theta(self, arg: float, /) -> None: ...

    @property
    def min_vel_theta(self) -> float: ...

    @min_vel_theta.setter
    def min_vel_theta(self, arg: float, /) -> None: ...

    @property
    def min_in_place_vel_theta(self) -> float: ...

    @min_in_place_vel_theta.setter
    def min_in_place_vel_theta(self, arg: float, /) -> None: ...

    @property
    def acc_lim_x(self) -> float: ...

    @acc_lim_x.setter
    def acc_lim_x(self, arg: float, /) -> None: ...

    @property
    def acc_lim_theta(self) -> float: ...

    @acc_lim_theta.setter
    def acc_lim_theta(self, arg: float, /) -> None: ...

    @property
    def escape_vel(self) -> float: ...

    @escape_vel.setter
    def escape_vel(self, arg: float, /) -> None: ...

    @property
    def sim_time(self) -> float: ...

    @sim_time.setter
    def sim_time(self, arg: float, /) -> None: ...

    @property
    def sim_granularity(self) -> float: ...

    @sim_granularity.setter
    def sim_granularity(self, arg: float, /) -> None: ...

    @property
    def angular_sim_granularity(self) -> float: ...

    @angular_sim_granularity.setter
    def angular_sim_granularity(self, arg: float, /) -> None: ...

    @property
    def vx_samples(self) -> int: ...

    @vx_samples.setter
    def vx_samples(self, arg: int, /) -> None: ...

    @property
    def vtheta_samples(self) -> int: ...

    @vtheta_samples.setter
    def vtheta_samples(self, arg: int, /) -> None: ...

    @property
    def sim_period(self) -> float: ...

    @sim_period.setter
    def sim_period(self, arg: float, /) -> None: ...

    @property
    def pdist_scale(self) -> float: ...

    @pdist_scale.setter
    def pdist_scale(self, arg: float, /) -> None: ...

    @property
    def gdist_scale(self) -> float: ...

    @gdist_scale.setter
    def gdist_scale(self, arg: float, /) -> None: ...

    @property
    def occdist_scale(self) -> float: ...

    @occdist_scale.setter
    def occdist_scale(self, arg: float, /) -> None: ...

    @property
    def meter_scoring(self) -> bool: ...

    @meter_scoring.setter
    def meter_scoring(self, arg: bool, /) -> None: ...

    @property
    def heading_lookahead(self) -> float: ...

    @heading_lookahead.setter
    def heading_lookahead(self, arg: float, /) -> None: ...

    @property
    def oscillation_reset_dist(self) -> float: ...

    @oscillation_reset_dist.setter
    def oscillation_reset_dist(self, arg: float, /) -> None: ...

    @property
    def escape_reset_dist(self) -> float: ...

    @escape_reset_dist.setter
    def escape_reset_dist(self, arg: float, /) -> None: ...

    @property
    def escape_reset_theta(self) -> float: ...

    @escape_reset_theta.setter
    def escape_reset_theta(self, arg: float, /) -> None: ...

    @property
    def half_length(self) -> float: ...

    @half_length.setter
    def half_length(self, arg: float, /) -> None: ...

    @property
    def half_width(self) -> float: ...

    @half_width.setter
    def half_width(self, arg: float, /) -> None: ...

class MoveBaseParams:
    """move_base's costmap, planner and recovery parameters."""

    def __init__(self) -> None: ...

    @property
    def local(self) -> TrajectoryPlannerParams: ...

    @local.setter
    def local(self, arg: TrajectoryPlannerParams, /) -> None: ...

    @property
    def resolution(self) -> float: ...

    @resolution.setter
    def resolution(self, arg: float, /) -> None: ...

    @property
    def obstacle_range(self) -> float: ...

    @obstacle_range.setter
    def obstacle_range(self, arg: float, /) -> None: ...

    @property
    def raytrace_range(self) -> float: ...

    @raytrace_range.setter
    def raytrace_range(self, arg: float, /) -> None: ...

    @property
    def inflation_radius(self) -> float: ...

    @inflation_radius.setter
    def inflation_radius(self, arg: float, /) -> None: ...

    @property
    def cost_scaling_factor(self) -> float: ...

    @cost_scaling_factor.setter
    def cost_scaling_factor(self, arg: float, /) -> None: ...

    @property
    def local_window(self) -> float: ...

    @local_window.setter
    def local_window(self, arg: float, /) -> None: ...

    @property
    def planner_frequency(self) -> float: ...

    @planner_frequency.setter
    def planner_frequency(self, arg: float, /) -> None: ...

    @property
    def controller_patience(self) -> float: ...

    @controller_patience.setter
    def controller_patience(self, arg: float, /) -> None: ...

    @property
    def planner_patience(self) -> float: ...

    @planner_patience.setter
    def planner_patience(self, arg: float, /) -> None: ...

    @property
    def recovery_behavior_enabled(self) -> bool: ...

    @recovery_behavior_enabled.setter
    def recovery_behavior_enabled(self, arg: bool, /) -> None: ...

    @property
    def clearing_rotation_allowed(self) -> bool: ...

    @clearing_rotation_allowed.setter
    def clearing_rotation_allowed(self, arg: bool, /) -> None: ...

    @property
    def conservative_reset_dist(self) -> float: ...

    @conservative_reset_dist.setter
    def conservative_reset_dist(self, arg: float, /) -> None: ...

    @property
    def aggressive_reset_dist(self) -> float: ...

    @aggressive_reset_dist.setter
    def aggressive_reset_dist(self, arg: float, /) -> None: ...

    @property
    def reset_clears(self) -> bool: ...

    @reset_clears.setter
    def reset_clears(self, arg: bool, /) -> None: ...

    @property
    def rotate_sim_granularity(self) -> float: ...

    @rotate_sim_granularity.setter
    def rotate_sim_granularity(self, arg: float, /) -> None: ...

    @property
    def rotate_tolerance(self) -> float: ...

    @rotate_tolerance.setter
    def rotate_tolerance(self, arg: float, /) -> None: ...

class MoveBase(Controller):
    def __init__(self, params: MoveBaseParams) -> None: ...

def controller_kinds() -> list:
    """
    The native controller kinds: [{name, description, options: [{name, default, description, choices, min, max}]}].
    """

def make_controller(name: str, options: Mapping[str, float | str] = {}) -> Controller:
    """
    A new native controller of a registry kind (ValueError naming an unknown kind or a bad option).
    """

def probe_controller(controller: Controller, robot: RobotConfig, start: Sequence[float], goal: Sequence[float], start_heading: float, observations: Sequence[Observation], map: Map | None = None) -> list[Command]:
    """
    Tests: a clone of the controller reset for this robot (and map, or None), then commanded once per observation in order; the commands (cpp/iaofc/sim/controller_probe.hpp).
    """

def trajectory_planner_best(cost: Annotated[NDArray[numpy.uint8], dict(shape=(None, None), order='C', device='cpu', writable=False)], res: float, plan: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu', writable=False)], pose: Sequence[float], vx: float, vth: float, params: TrajectoryPlannerParams) -> tuple[float, float, float]:
    """
    One cycle of the move_base baseline's local planner from a fresh state on a cost grid (ny, nx) of cells res wide with the origin at (0, 0): (vx, vtheta, cost) of its choice (cost < 0: none legal).
    """

def run_episode(map: Map, controller: Controller, options: EpisodeOptions, trace: bool = False) -> tuple[EpisodeResult, object]:
    """
    One episode from the map's start (GIL released). Returns (EpisodeResult, trace dict or None).
    """

def run_batch(maps: Sequence[Map], controllers: list, seeds: Sequence[int], options: EpisodeOptions, threads: int = 0, traces: bool = False) -> tuple[list[EpisodeResult], list]:
    """
    Every (controller, map, seed) episode in parallel (GIL released), controller-major order.
    """

def run_jobs(maps: Sequence[Map], controllers: list, jobs: Sequence[tuple[int, int, int]], options: EpisodeOptions, threads: int = 0, traces: bool = False) -> tuple[list[EpisodeResult], list]:
    """
    Explicit (controller index, map index, seed) jobs in parallel (GIL released).
    """

class RewardWeights:
    """Weights of the default step reward (docs/gym.md)."""

    def __init__(self) -> None: ...

    @property
    def progress(self) -> float: ...

    @progress.setter
    def progress(self, arg: float, /) -> None: ...

    @property
    def collision(self) -> float: ...

    @collision.setter
    def collision(self, arg: float, /) -> None: ...

    @property
    def time(self) -> float: ...

    @time.setter
    def time(self, arg: float, /) -> None: ...

    @property
    def goal(self) -> float: ...

    @goal.setter
    def goal(self, arg: float, /) -> None: ...

    def validate(self) -> None: ...

VECTOR_OBS_DIM: int = 6

VECTOR_NUM_METRICS: int = 10

def next_episode_seed(seed: int, episode: int) -> int: ...

def draw_map(episode_seed: int, num_maps: int) -> int: ...

class VectorEnv:
    """
    N navigation episodes stepped together (cpp/iaofc/sim/vector_env.hpp). reset/step write into caller-owned numpy arrays with the GIL released.
    """

    def __init__(self, maps: Sequence[Map], options: EpisodeOptions, reward: RewardWeights, num_envs: int, autoreset: bool, threads: int = 0, include_scan: bool = False) -> None: ...

    @property
    def obs_dim(self) -> int: ...

    @property
    def num_envs(self) -> int: ...

    @property
    def num_maps(self) -> int: ...

    @property
    def threads(self) -> int: ...

    def reset(self, indices: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)], seeds: Annotated[NDArray[numpy.uint64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, maps: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu', writable=False)] | None, obs: Annotated[NDArray[numpy.float32], dict(shape=(None, None), order='C', device='cpu')]) -> None: ...

    def bind_outputs(self, obs: Annotated[NDArray[numpy.float32], dict(shape=(None, None), order='C', device='cpu')], reward: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')], terminated: Annotated[NDArray[numpy.bool_], dict(shape=(None,), order='C', device='cpu')], truncated: Annotated[NDArray[numpy.bool_], dict(shape=(None,), order='C', device='cpu')], ended: Annotated[NDArray[numpy.bool_], dict(shape=(None,), order='C', device='cpu')], reset: Annotated[NDArray[numpy.bool_], dict(shape=(None,), order='C', device='cpu')], metrics: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C', device='cpu')], distance: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')], prev_distance: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C', device='cpu')]) -> None:
        """
        The arrays every step() writes into (checked once here, so a step converts one array).
        """

    def step(self, actions: Annotated[NDArray[numpy.float32], dict(shape=(None, None), order='C', device='cpu', writable=False)]) -> None:
        """One step of every environment into the bound arrays (GIL released)."""

    def done(self, index: int) -> bool: ...

    def map_index(self, index: int) -> int: ...

    def episode_seed(self, index: int) -> int: ...

    def pose(self, index: int) -> list[float]: ...

    def result(self, index: int) -> EpisodeResult: ...

    def episodes(self, maps: Annotated[NDArray[numpy.int64], dict(shape=(None,), order='C', device='cpu')], seeds: Annotated[NDArray[numpy.uint64], dict(shape=(None,), order='C', device='cpu')]) -> None:
        """Writes every environment's map index and episode seed."""

    def set_tracing(self, on: bool) -> None: ...

    def trace(self, index: int) -> object: ...
