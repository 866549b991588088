"""
zpm compiled core (use the zpm package, not this module)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BracketCurvature', 'Chain', 'CollisionShape', 'CollisionWorld', 'ConnectorSettings', 'DEFAULT_RANK_TOLERANCE', 'FrameTask', 'HandTask', 'JointLimits', 'PLANNERS', 'PerturbationMap', 'PerturbationModel', 'PlanAttempt', 'PlannerParameter', 'RANK_TOLERANCE_RANGE', 'Scenario', 'ShapeValidity', 'SpatialCollisionWorld', 'SpatialModel', 'SpatialTree', 'SteeredPath', 'SteeringSettings', 'TaskMap', 'UrdfRobot', 'ZpmConnection', 'ZpmDistance', 'callback_model', 'centre_of_mass', 'check_planner_parameters', 'connect', 'integrate_base', 'land_on_task', 'load_emplacement', 'load_stl', 'load_urdf', 'mechanical_model', 'plan_once', 'planner_parameters', 'solve_task', 'spatial_viscous_rods', 'spatial_zero_momentum', 'steer', 'task_reach', 'u_shapes', 'viscous_model', 'with_base_body']
class Chain:
    """
    A planar serial chain: n_links links of equal length, the base frame on base_link.
    """
    def __init__(self, n_links: typing.SupportsInt | typing.SupportsIndex, base_link: typing.SupportsInt | typing.SupportsIndex, link_length: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Raises ValueError unless n_links >= 2, 0 <= base_link < n_links and link_length > 0.
        """
    def hand_jacobian(self, theta: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, n]"]:
        """
        d(hands)/d(theta) with the base fixed, shape (4, n_joints): rows left x, y, right x, y.
        """
    def hand_positions(self, theta: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        """
        Free ends of link 0 (row 0) and of the last link (row 1), base frame, shape (2, 2).
        """
    def link_poses(self, theta: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Link centres and orientations (x, y, angle) in the base frame, shape (n_links, 3).
        """
    @property
    def base_link(self) -> int:
        """
        Index of the link that carries the base frame.
        """
    @property
    def link_length(self) -> float:
        """
        Length of every link.
        """
    @property
    def n_joints(self) -> int:
        """
        Number of joints, n_links - 1.
        """
    @property
    def n_links(self) -> int:
        """
        Number of links.
        """
class BracketCurvature:
    """
    The ZPM's first brackets at a shape.
    """
    @property
    def basis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Orthonormal ZPM basis N (n, k).
        """
    @property
    def missing(self) -> int:
        """
        Rank of the selected rows: directions the ZPM lacks.
        """
    @property
    def rank(self) -> int:
        """
        Rank of the brackets' vertical parts.
        """
    @property
    def singular_values(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Of F, descending.
        """
    @property
    def vertical(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        F (n, k (k - 1) / 2), pairs (0,1), (0,2), ...
        """
class ZpmDistance:
    """
    A sub-Riemannian distance estimate.
    """
    @property
    def horizontal(self) -> float:
        """
        ``|N N^T (b - a)|`` (rad).
        """
    @property
    def loop(self) -> float:
        """
        Length of a loop closing the vertical gap (rad; inf if unreached).
        """
    @property
    def total(self) -> float:
        """
        horizontal + loop (rad).
        """
    @property
    def vertical(self) -> float:
        """
        ``|S+ S (b - a)|`` (rad).
        """
class PerturbationMap:
    """
    What planning needs of a floating-base system: P(q)'s rows that count, of any base.
    """
    def base_displacement(self, path: typing.Any) -> float:
        """
        Size of the base's motion along the joint path (k, n): translation in the model's length scale plus rotation (rad).
        """
    def bracket_curvature(self, theta: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> BracketCurvature:
        """
        The ZPM's first brackets at theta (zpm/manifold/brackets.hpp).
        """
    def isolated_on_zpm(self, theta: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        """
        Whether no zero-perturbation motion reaches theta.
        """
    def project_onto_zpm(self, theta: typing.Any, delta: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Orthogonal projection of delta onto the ZPM at theta, shape (n_joints,).
        """
    def time_selected_rows(self, theta: typing.Any, calls: typing.SupportsInt | typing.SupportsIndex, batches: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        Median seconds per evaluation of P's selected rows at theta, in C++.
        """
    def zpm_basis(self, theta: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Orthonormal basis of the ZPM at theta (JacobiSVD).
        """
    def zpm_distance(self, a: typing.Any, b: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> ZpmDistance:
        """
        Sub-Riemannian distance estimate from a to b (zpm/manifold/brackets.hpp).
        """
    def zpm_rank(self, theta: typing.Any, rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> int:
        """
        Numerical rank of the selected rows of P at theta.
        """
    @property
    def components(self) -> int:
        """
        Bit mask of the rows that count: planar 1 x, 2 y, 4 psi; spatial 1 v_x .. 32 omega_z.
        """
    @property
    def n_joints(self) -> int:
        """
        Joints.
        """
    @property
    def n_rows(self) -> int:
        """
        Rows of P: the base's dimension (3 or 6).
        """
    @property
    def n_selected(self) -> int:
        """
        Rows that count as perturbation.
        """
class PerturbationModel(PerturbationMap):
    """
    A chain with its perturbation map P(theta): joint rates to base body velocity.
    """
    def perturbation_map(self, theta: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        P(theta), shape (3, n_joints), for theta of shape (n_joints,); for (k, n_joints), shape (k, 3, n_joints).
        """
    def perturbation_map_derivative(self, theta: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        dP/dtheta as 3 x n^2: block j (columns j n .. j n + n - 1) is dP/dtheta_j.
        """
    @property
    def chain(self) -> Chain:
        """
        The chain.
        """
    @property
    def parameters(self) -> dict[str, float]:
        """
        The physical constants a metric model was built from, by name (empty otherwise).
        """
class ShapeValidity:
    """
    A scene: which shapes, and which straight joint motions, are valid; immutable.
    """
    def clearance(self, theta: typing.Any) -> float:
        """
        Distance to the nearest invalid shape in the scene's measure (zero or negative inside).
        """
    def is_motion_valid(self, start: typing.Any, end: typing.Any) -> bool:
        """
        The straight joint motion start -> end is valid throughout (certified).
        """
    def is_valid(self, theta: typing.Any) -> bool:
        """
        Valid: inside the joint limits and, in a collision world, nothing touching.
        """
    @property
    def joint_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (lower, upper) per joint, (n_joints, 2).
        """
    @property
    def n_joints(self) -> int:
        """
        Joints.
        """
class CollisionWorld(ShapeValidity):
    """
    Circular obstacles, capsule links, self-collision and joint limits; immutable.
    """
    def __init__(self, chain: Chain, obstacles: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], link_radius: typing.SupportsFloat | typing.SupportsIndex, joint_limits: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], base_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        """
        obstacles (k, 3) circles (x, y, r) in the world frame; joint_limits (n_joints, 2); base_pose (x, y, psi).
        """
    @property
    def base_pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        World pose (x, y, psi) of the base.
        """
    @property
    def chain(self) -> Chain:
        """
        The chain.
        """
    @property
    def link_radius(self) -> float:
        """
        Capsule radius of the links.
        """
    @property
    def obstacles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Circles (x, y, r) in the world frame, (k, 3).
        """
    @property
    def obstacles_in_base(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Circles (x, y, r) in the base frame, (k, 3).
        """
class JointLimits(ShapeValidity):
    """
    Joint limits alone: free space, for robots whose geometry is not modelled.
    """
    def __init__(self, limits: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"]) -> None:
        """
        limits (n_joints, 2) rows (lower, upper).
        """
class CollisionShape:
    """
    A sphere, box, cylinder, capsule or triangle mesh, placed in a frame.
    """
    def __init__(self, kind: str, body: typing.SupportsInt | typing.SupportsIndex, placement: typing.Any, size: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], vertices: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"] | None = None, triangles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, 3]"] | None = None) -> None:
        """
        kind: sphere (size[0] the radius), box (lengths), cylinder or capsule (radius, length along z); mesh (vertices (k, 3), triangles (m, 3)). placement (4, 4) in the body's (or the world) frame.
        """
    @property
    def body(self) -> int:
        """
        The body carrying it.
        """
    @property
    def kind(self) -> str:
        """
        The kind of shape.
        """
    @property
    def placement(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        (4, 4) pose in its body's frame.
        """
    @property
    def size(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Sizes (see the constructor).
        """
    @property
    def triangles(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 3]"]:
        """
        A mesh's triangles (m, 3); empty for the primitives.
        """
    @property
    def vertices(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        A mesh's vertices (k, 3); empty for the primitives.
        """
class SpatialTree:
    """
    A floating-base tree of rigid bodies and revolute joints.
    """
    def __init__(self, parents: typing.Any, placements: typing.Any, axes: typing.Any, masses: typing.Any, coms: typing.Any, inertias: typing.Any) -> None:
        """
        parents (n,), placements (n, 4, 4), axes (n, 3); masses (n + 1,), coms (n + 1, 3), inertias (n + 1, 3, 3), body 0 the base.
        """
    def body_poses(self, q: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_bodies, 4, 4) poses of the bodies in the base frame.
        """
    @property
    def axes(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_joints, 3) unit axis of each joint in its frame.
        """
    @property
    def coms(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_bodies, 3) centre of mass of each body in its frame.
        """
    @property
    def inertias(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_bodies, 3, 3) rotational inertia of each body about its centre of mass, body axes.
        """
    @property
    def masses(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_bodies,) mass of each body.
        """
    @property
    def n_bodies(self) -> int:
        """
        Bodies, the base included.
        """
    @property
    def n_joints(self) -> int:
        """
        Revolute joints.
        """
    @property
    def parents(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (n_joints,) body each joint hangs from.
        """
    @property
    def placements(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n_joints, 4, 4) pose of each joint's frame in its parent body's frame at q = 0.
        """
class SpatialModel(PerturbationMap):
    """
    A tree's perturbation map (zero momentum or drag) as a PerturbationMap, for planning.
    """
    def perturbation_map(self, q: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        P(q), (6, n), for q of shape (n,); for (k, n), shape (k, 6, n).
        """
    def perturbation_map_derivative(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        dP/dq as 6 x n^2: block j (columns j n .. j n + n - 1) is dP/dq_j.
        """
    @property
    def length_scale(self) -> float:
        """
        The robot's reach: the longest sum of joint offsets to the root.
        """
    @property
    def parameters(self) -> dict[str, float]:
        """
        Physical constants, by name.
        """
class UrdfRobot:
    """
    A SpatialTree read from a URDF file, with its joint and body names.
    """
    @property
    def body_names(self) -> list[str]:
        """
        URDF link of each body (0: the root).
        """
    @property
    def collision(self) -> list[CollisionShape]:
        """
        Collision shapes of the links, on their bodies.
        """
    @property
    def effort_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) N m; inf where the URDF gives none.
        """
    @property
    def joint_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (lower, upper) per planned joint, (n_joints, 2).
        """
    @property
    def joint_names(self) -> list[str]:
        """
        Name of each planned joint, in q's order.
        """
    @property
    def tree(self) -> SpatialTree:
        """
        The tree.
        """
    @property
    def velocity_limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_joints,) rad/s; inf where the URDF gives none.
        """
class SpatialCollisionWorld(ShapeValidity):
    """
    A 3D robot's collision shapes among obstacles, with joint limits; immutable.
    """
    def __init__(self, tree: SpatialTree, robot: collections.abc.Sequence[CollisionShape], obstacles: collections.abc.Sequence[CollisionShape], joint_limits: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.c_contiguous"], base_pose: typing.Any) -> None:
        """
        robot: shapes on the tree's bodies; obstacles: shapes in the world frame; joint_limits (n_joints, 2); base_pose (4, 4).
        """
    @property
    def base_pose(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        World pose of the base, (4, 4).
        """
    @property
    def obstacles(self) -> list[CollisionShape]:
        """
        The obstacles, in the world frame.
        """
    @property
    def robot_shapes(self) -> list[CollisionShape]:
        """
        The robot's shapes.
        """
    @property
    def self_pairs(self) -> list[tuple[int, int]]:
        """
        Pairs of robot shapes checked against each other (indices into robot_shapes).
        """
class TaskMap:
    """
    A task on the robot's shape: residual rows that vanish on a goal region.
    """
    def error(self, residual: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> float:
        """
        The largest group norm over its tolerance: at most 1 on the region.
        """
    def evaluate(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]]:
        """
        (residual, jacobian): the target less the kinematics at q, and the kinematics' Jacobian.
        """
    @property
    def groups(self) -> list[tuple[int, int, float]]:
        """
        (first row, rows, tolerance) of each group: a position or an orientation.
        """
    @property
    def n_joints(self) -> int:
        """
        Joints.
        """
    @property
    def n_rows(self) -> int:
        """
        Residual rows.
        """
class HandTask(TaskMap):
    """
    Hands of a planar chain at world targets.
    """
    def __init__(self, chain: Chain, base_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], targets: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], typing.SupportsFloat | typing.SupportsIndex | None, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        """
        targets: (hand 0 or 1, position (2,), world angle or None, tolerance, angle tolerance) each.
        """
class FrameTask(TaskMap):
    """
    Frames on a spatial tree at world targets.
    """
    def __init__(self, tree: SpatialTree, targets: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 4]"], typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"] | None, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex]], start_com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"] | None) -> None:
        """
        targets: (body, frame in the body (4, 4), position (3,), rotation (3, 3) or None, tolerance, angle tolerance) each; start_com: the base-frame centre of mass at the start, for the virtual manipulator, or None for a base held in place.
        """
class PlannerParameter:
    """
    A parameter a planner declares.
    """
    @property
    def default_value(self) -> str:
        """
        Its default, as OMPL prints it.
        """
    @property
    def description(self) -> str:
        """
        What it means.
        """
    @property
    def name(self) -> str:
        """
        Its name.
        """
    @property
    def range(self) -> str:
        """
        OMPL's range suggestion (low:step:high, or a,b,...).
        """
class PlanAttempt:
    """
    One planning attempt's result (zpm.plan gathers attempts into a PlanResult).
    """
    @property
    def cost_history(self) -> list[tuple[float, float]]:
        """
        ZPM-RRT*: (seconds into planning, arc of the best path) at each improvement.
        """
    @property
    def exact(self) -> bool:
        """
        ZPM-RRT's path lies on the ZPM throughout.
        """
    @property
    def goal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The shape the path ends on (the goal, or where it landed on the task).
        """
    @property
    def landings(self) -> int:
        """
        Landings on the task's region tried (ZPM-RRT, exact mode).
        """
    @property
    def params(self) -> dict[str, str]:
        """
        Every planner parameter as used.
        """
    @property
    def path(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (k, n_joints) from starts[start_index] to the goal.
        """
    @property
    def planning_time(self) -> float:
        """
        Seconds in the planner.
        """
    @property
    def refused(self) -> bool:
        """
        Whether the planner refused the problem (no retry can help).
        """
    @property
    def smoothing_reduction(self) -> float:
        """
        Arc (rad) smoothing removed.
        """
    @property
    def solved(self) -> bool:
        """
        Whether a start shape was joined to the goal shape.
        """
    @property
    def start_index(self) -> int:
        """
        Row of starts the path begins at, -1 if unsolved.
        """
    @property
    def status(self) -> str:
        """
        OMPL's status, or why a solution was refused.
        """
    @property
    def tree_size(self) -> int:
        """
        Vertices in the planner's trees.
        """
    @property
    def zpm_entry(self) -> int:
        """
        path[zpm_entry:] lies on the ZPM.
        """
class SteeredPath:
    """
    One extension of ZPM steering.
    """
    @property
    def arc_length(self) -> float:
        """
        Arc length travelled (rad).
        """
    @property
    def states(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (k, n_joints) from the start shape, one row per step.
        """
    @property
    def stop(self) -> str:
        """
        Why steering stopped.
        """
class SteeringSettings:
    """
    Settings of ZPM steering (zpm/manifold/zpm_steering.hpp).
    """
    RANGES: typing.ClassVar[dict] = {'dt': (0.005, 0.5), 'max_arc': (0.1, 100.0), 'max_iterations': (1.0, 1000.0), 'residual_tolerance': (1e-16, 1e-06), 'rank_tolerance': (1e-16, 0.5)}
    def __init__(self) -> None:
        """
        The defaults.
        """
    def check(self) -> None:
        """
        Raises ValueError naming the first setting outside its range.
        """
    @property
    def dt(self) -> float:
        """
        Step length in joint space (rad).
        """
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_arc(self) -> float:
        """
        Cap on one extension's arc (rad).
        """
    @max_arc.setter
    def max_arc(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Fixed-point iterations allowed per step.
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rank_tolerance(self) -> float:
        """
        Relative singular-value tolerance of P's rank.
        """
    @rank_tolerance.setter
    def rank_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def residual_tolerance(self) -> float:
        """
        Relative residual ``|S_mean d| / |d|`` at which a step is accepted.
        """
    @residual_tolerance.setter
    def residual_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ZpmConnection:
    """
    An exact ZPM connection's result.
    """
    @property
    def arc_length(self) -> float:
        """
        Arc length of path (rad).
        """
    @property
    def connected(self) -> bool:
        """
        On b within tolerance and valid throughout.
        """
    @property
    def endpoint_error(self) -> float:
        """
        ``|last row - b|`` of the best curve (rad).
        """
    @property
    def guesses(self) -> int:
        """
        Initial guesses tried.
        """
    @property
    def iterations(self) -> int:
        """
        Levenberg-Marquardt iterations over all guesses.
        """
    @property
    def path(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (k, n_joints) from a; the last row within endpoint_error of b.
        """
    @property
    def status(self) -> str:
        """
        Why it stopped.
        """
class ConnectorSettings:
    """
    Settings of the exact ZPM connector (zpm/manifold/zpm_connector.hpp).
    """
    RANGES: typing.ClassVar[dict] = {'modes': (1.0, 16.0), 'steps': (4.0, 1000.0), 'max_step': (1e-06, 1.0), 'max_iterations': (0.0, 10000.0), 'guesses': (1.0, 1000.0), 'spread': (0.0, 100.0), 'tolerance': (1e-14, 0.001), 'max_arc': (0.001, 10000.0), 'step_iterations': (1.0, 1000.0), 'step_residual': (1e-16, 1e-06), 'rank_tolerance': (1e-16, 0.5), 'check_iteration': (0.0, 10000.0), 'check_error': (0.0, 1.0)}
    @staticmethod
    def planner_joins() -> ConnectorSettings:
        """
        The profile ZPM-RRT joins its trees with: one guess, 16 steps, the validity check at iteration 4, no brackets' loop.
        """
    def __init__(self) -> None:
        """
        The defaults.
        """
    def check(self) -> None:
        """
        Raises ValueError naming the first setting outside its range.
        """
    @property
    def bracket_guess(self) -> bool:
        """
        Whether the first guess adds the loop the first brackets price for the chord's vertical part (with at least 3 modes).
        """
    @bracket_guess.setter
    def bracket_guess(self, arg0: bool) -> None:
        ...
    @property
    def check_error(self) -> float:
        """
        Endpoint error (rad) below which the coarse curve is checked once (0: never).
        """
    @check_error.setter
    def check_error(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def check_iteration(self) -> int:
        """
        Iteration at which the coarse curve is checked for validity (0: never).
        """
    @check_iteration.setter
    def check_iteration(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def guesses(self) -> int:
        """
        Initial guesses: the chord first, then random cosine modes.
        """
    @guesses.setter
    def guesses(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_arc(self) -> float:
        """
        Longer curves are refused (rad).
        """
    @max_arc.setter
    def max_arc(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Levenberg-Marquardt iterations per initial guess.
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_step(self) -> float:
        """
        Longest step of a returned curve (rad); a converged curve with a longer one is solved again finer.
        """
    @max_step.setter
    def max_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def modes(self) -> int:
        """
        Cosine modes per joint.
        """
    @modes.setter
    def modes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rank_tolerance(self) -> float:
        """
        Relative singular-value tolerance of P's rank.
        """
    @rank_tolerance.setter
    def rank_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spread(self) -> float:
        """
        Standard deviation of the later guesses' random modes (rad).
        """
    @spread.setter
    def spread(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_iterations(self) -> int:
        """
        Fixed-point iterations allowed per zero-perturbation step.
        """
    @step_iterations.setter
    def step_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def step_residual(self) -> float:
        """
        Relative residual ``|S_mean d| / |d|`` at which a step of a returned curve is accepted (trial curves far from b are solved more loosely).
        """
    @step_residual.setter
    def step_residual(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def steps(self) -> int:
        """
        Zero-perturbation steps while solving.
        """
    @steps.setter
    def steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        Endpoint error at which a solve has converged (rad).
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Scenario:
    """
    A planning problem: model, world, goal shape, start shapes, hand targets.
    """
    def __init__(self, name: str, model: PerturbationModel, world: CollisionWorld, goal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], targets: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 2]"]) -> None:
        """
        ValueError names a part that does not fit the others.
        """
    @property
    def goal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The shape to reach precisely, (n_joints,).
        """
    @property
    def model(self) -> PerturbationModel:
        """
        The robot.
        """
    @property
    def name(self) -> str:
        """
        Identifier, e.g. emplacement-3.
        """
    @property
    def starts(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        Acceptable start shapes, (m, n_joints).
        """
    @property
    def targets(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        """
        World positions the hands must reach, (2, 2), left hand first.
        """
    @property
    def world(self) -> CollisionWorld:
        """
        The scene.
        """
def callback_model(chain: Chain, function: collections.abc.Callable, components: typing.SupportsInt | typing.SupportsIndex) -> PerturbationModel:
    """
    A map given as a Python callable theta -> (3, n_joints) array, called with the GIL.
    """
def centre_of_mass(tree: SpatialTree, q: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    The tree's centre of mass in the base frame.
    """
def check_planner_parameters(planner: str, params: collections.abc.Mapping[str, str]) -> None:
    """
    Check parameter values (as text) as plan_once would, without planning; ValueError names the first bad one.
    """
def connect(model: PerturbationMap, world: ShapeValidity, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], settings: ConnectorSettings, seed: typing.SupportsInt | typing.SupportsIndex) -> ZpmConnection:
    """
    Joins a to b on the ZPM by shooting; world may be None; settings are checked.
    """
@typing.overload
def integrate_base(model: PerturbationModel, path: typing.Any, base_pose: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], max_step: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    World poses (x, y, psi) of the base along the piecewise-linear joint path (k, n_joints), shape (k, 3); fourth-order Magnus steps of at most max_step rad.
    """
@typing.overload
def integrate_base(model: SpatialModel, path: typing.Any, base_pose: typing.Any, max_step: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    (k, 4, 4) world poses of the base along the joint path (k, n) from base_pose (4, 4); fourth-order Magnus steps of at most max_step rad.
    """
def land_on_task(model: PerturbationMap, task: TaskMap, world: ShapeValidity, start: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], settings: SteeringSettings) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], str, float]:
    """
    (states, stop, error): horizontal steering from start onto the task's region; world may be None.
    """
def load_emplacement(path: str, n_obstacles: typing.SupportsInt | typing.SupportsIndex) -> Scenario:
    """
    Layout n_obstacles (0, 1, 2 or 3) of the emplacement data file.
    """
def load_stl(path: str, scale: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> CollisionShape:
    """
    A mesh shape (body 0, no offset) read from a binary or ASCII STL file.
    """
def load_urdf(path: str, base_link: str, joints: collections.abc.Sequence[str], with_collision: bool = False, package_dirs: collections.abc.Sequence[str] = []) -> UrdfRobot:
    """
    Read a URDF file into a floating-base SpatialTree (see zpm/spatial/urdf_robot.hpp).
    """
def mechanical_model(chain: Chain, link_mass: typing.SupportsFloat | typing.SupportsIndex, base_mass: typing.SupportsFloat | typing.SupportsIndex, base_inertia: typing.SupportsFloat | typing.SupportsIndex, components: typing.SupportsInt | typing.SupportsIndex) -> PerturbationModel:
    """
    Zero total momentum of uniform rods, M = diag(m, m, m l^2 / 12); the base link's own mass and inertia.
    """
def plan_once(model: PerturbationMap, world: ShapeValidity, goal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], planner: str, params: collections.abc.Mapping[str, str], seed: typing.SupportsInt | typing.SupportsIndex, time_limit: typing.SupportsFloat | typing.SupportsIndex, task: TaskMap | None = None) -> PlanAttempt:
    """
    One planning attempt from any row of starts to goal (empty with a task: a shape on its region); ValueError names a bad argument or parameter.
    """
def planner_parameters(planner: str) -> list[PlannerParameter]:
    """
    The parameters the planner declares, with defaults and ranges.
    """
def solve_task(task: TaskMap, world: ShapeValidity, seed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"] | None:
    """
    A valid shape on the task's region from seed by damped least squares, or None.
    """
def spatial_viscous_rods(tree: SpatialTree, lengths: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], drag_ratio: typing.SupportsFloat | typing.SupportsIndex, radius: typing.SupportsFloat | typing.SupportsIndex, components: typing.SupportsInt | typing.SupportsIndex) -> SpatialModel:
    """
    Resistive-force theory for bodies that are rods along their x axes (see zpm/spatial/spatial_model.hpp).
    """
def spatial_zero_momentum(tree: SpatialTree, components: typing.SupportsInt | typing.SupportsIndex) -> SpatialModel:
    """
    Zero total momentum; components: bit mask over (v_x, v_y, v_z, omega_x, omega_y, omega_z), 1 .. 63.
    """
def steer(model: PerturbationMap, world: ShapeValidity, start: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], settings: SteeringSettings, tolerance: typing.SupportsFloat | typing.SupportsIndex) -> SteeredPath:
    """
    Steers start towards target along the ZPM; world may be None; settings are checked.
    """
def task_reach(model: PerturbationMap, task: TaskMap, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], rank_tolerance: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    Singular values (descending) of J N at q: the task's Jacobian on an orthonormal ZPM basis.
    """
def u_shapes(chain: Chain) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    The generalized U-shapes of the chain, one per row.
    """
def viscous_model(chain: Chain, drag_ratio: typing.SupportsFloat | typing.SupportsIndex, components: typing.SupportsInt | typing.SupportsIndex) -> PerturbationModel:
    """
    Resistive-force theory for slender links, drag ratio k: M = diag(l, k l, k l^3 / 12).
    """
def with_base_body(tree: SpatialTree, mass: typing.SupportsFloat | typing.SupportsIndex, com: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], inertia: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> SpatialTree:
    """
    The tree with a body (mass, centre of mass in the base frame, inertia about it) fixed to its base.
    """
DEFAULT_RANK_TOLERANCE: float = 1e-09
PLANNERS: list = ['zpm-rrt', 'zpm-rrt*', 'rrt']
RANK_TOLERANCE_RANGE: tuple = (1e-16, 0.5)
