"""The meshcat scene of a run: robot, contact surface, force arrow, desired and actual paths.

Node paths (all under ``/afsmc_pin``):

- ``robot/visuals/<geometry>``: the robot's URDF visuals (meshes included), placed by
  Pinocchio's forward kinematics;
- ``surface``: the contact surface (semi-transparent);
- ``force``: an arrow of the force the end effector exerts on the environment, its tip at the
  contact point, pointing into the surface, its length ``force_scale`` × |F|;
- ``desired_force``: a wider, translucent green arrow of the desired force F_d along the
  inward normal at the contact point, on the same scale (the measured arrow inside it);
- ``tool_frame/x``, ``/y``, ``/z``: the task frame's axes (red, green, blue), placed by
  forward kinematics: the tool's orientation;
- ``target``: a sphere at the desired task-frame position;
- ``paths/desired`` (green) and ``paths/actual`` (red): tubes along the two paths (the desired
  path lies on the surface for a path laid on it).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import NamedTuple

import meshcat
import meshcat.geometry as mg
import meshcat.transformations as tf
import numpy as np
import pinocchio as pin
from pinocchio.visualize import MeshcatVisualizer

from afsmc_pin.exceptions import AfsmcWarning, RobotLoadError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.native_output import captured_native_stderr
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.viz.camera import SceneExtent, set_camera, view_direction
from afsmc_pin.viz.collada import drawable_mesh_path, unit_scale
from afsmc_pin.viz.mesh_files import check_mesh_size, check_package_uris
from afsmc_pin.viz.pose_sink import PoseSink
from afsmc_pin.viz.shapes import rotation_aiming_y, tube_mesh
from afsmc_pin.viz.surface_drawing import draw_surface

ROOT = "afsmc_pin"
ROBOT_NODE = f"{ROOT}/robot"
SURFACE_NODE = f"{ROOT}/surface"
FORCE_NODE = f"{ROOT}/force"
DESIRED_FORCE_NODE = f"{ROOT}/desired_force"
TOOL_FRAME_NODE = f"{ROOT}/tool_frame"
TARGET_NODE = f"{ROOT}/target"
DESIRED_PATH_NODE = f"{ROOT}/paths/desired"
ACTUAL_PATH_NODE = f"{ROOT}/paths/actual"

FORCE_COLOR = 0xE8401C
DESIRED_COLOR = 0x1FA344
ACTUAL_COLOR = 0xD62728
#: Colours of the tool frame's x, y, z axes.
AXIS_COLORS = (0xD62728, 0x2CA02C, 0x1F77B4)
#: Length of the tool frame's axes, in scene radii.
TRIAD_LENGTH = 0.12
#: Opacity and width (relative to the force arrow) of the desired-force arrow.
DESIRED_FORCE_OPACITY = 0.5
DESIRED_FORCE_WIDTH = 2.5
#: Length of the arrow's head, as a fraction of the arrow.
ARROW_HEAD = 0.3
#: Length of the longest force arrow, in scene radii.
ARROW_LENGTH = 0.35
#: Length of an arrow too short to see [m]: a zero scale would make the transform singular.
HIDDEN_LENGTH = 1e-6


class SceneState(NamedTuple):
    """What one frame shows.

    Attributes
    ----------
    q : joint positions [rad], shape (n,).
    position_world : task-frame (contact point) position [m], shape (3,).
    desired_world : desired task-frame position [m], shape (3,).
    wrench : force the end effector exerts on the environment, world frame [N], shape (3,).
    desired_force : the desired force on the environment, world frame [N], shape (3,), or
        None to hide its arrow.
    """

    q: np.ndarray
    position_world: np.ndarray
    desired_world: np.ndarray
    wrench: np.ndarray
    desired_force: np.ndarray | None = None


class VizWarning(AfsmcWarning):
    """Something of the scene cannot be drawn (a mesh meshcat cannot show)."""


def mesh_package_dirs(robot: RobotModel) -> list[str]:
    """Directories searched for ``package://`` meshes of ``robot``.

    example-robot-data URDFs name their meshes ``package://example-robot-data/robots/...``,
    so the share directory two levels above the recorded robots directory is searched too;
    then the URDF's folder and, for ROS's layout (``<share>/<package>/urdf/arm.urdf`` naming
    ``package://<package>/meshes/...``), the folder two above it. Each once, in that order.
    """
    dirs = [str(directory) for directory in robot.source.package_dirs]
    if robot.source.example_robot_data is not None:
        dirs += [str(directory.parents[1]) for directory in robot.source.package_dirs]
    urdf = robot.source.urdf_path
    if urdf is not None:
        # and ROS's layout, <share>/<package>/urdf/arm.urdf naming package://<package>/...
        dirs += [str(urdf.parent)] + ([str(urdf.parents[2])] if len(urdf.parents) > 2 else [])
    return list(dict.fromkeys(dirs))


def skeleton_model(robot: RobotModel) -> pin.GeometryModel:
    """The robot drawn without meshes: a sphere at each joint, a rod to each child joint.

    What ``viz --no-meshes`` draws (meshes missing, or not wanted); sized by the arm's reach.
    """
    import coal

    model = robot.model
    lengths = [float(np.linalg.norm(p.translation)) for p in model.jointPlacements[1:]]
    radius = max(0.01, 0.04 * max(sum(lengths), 0.1) / 2.0)
    skeleton = pin.GeometryModel()
    for joint in range(1, model.njoints):
        name = str(model.names[joint])
        sphere = pin.GeometryObject(f"{name}_joint", joint, pin.SE3.Identity(), coal.Sphere(radius))
        sphere.meshColor = np.array([0.35, 0.55, 0.85, 1.0])
        skeleton.addGeometryObject(sphere)
        offset = model.jointPlacements[joint].translation
        length = float(np.linalg.norm(offset))
        parent = int(model.parents[joint])
        if length < 1e-6:
            continue
        rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), offset / length)
        placement = pin.SE3(rotation.matrix(), offset / 2.0)
        rod = pin.GeometryObject(
            f"{name}_link", parent, placement, coal.Cylinder(0.5 * radius, length)
        )
        rod.meshColor = np.array([0.7, 0.7, 0.72, 1.0])
        skeleton.addGeometryObject(rod)
    return skeleton


def load_visual_model(robot: RobotModel, meshes: bool = True) -> pin.GeometryModel:
    """The URDF's visual geometry attached to ``robot.model`` (:func:`skeleton_model` without).

    Joints locked in the model stay locked: the geometry follows the model the simulator used.
    ``package://`` URIs must stay inside their package and meshes under a size limit
    (:mod:`afsmc_pin.viz.mesh_files`).
    COLLADA meshes that meshcat would draw in part are replaced by rewritten copies
    (:mod:`afsmc_pin.viz.collada`), and so are OBJ meshes whose objects differ in texture
    coordinates (:mod:`afsmc_pin.viz.obj_mesh`).
    """
    if not meshes:
        return skeleton_model(robot)
    check_package_uris(robot.urdf_xml, mesh_package_dirs(robot))
    failure = None
    with captured_native_stderr() as parser_output:  # the C++ parser's lines: in the error
        try:
            visual_model = pin.buildGeomFromUrdfString(
                robot.model,
                robot.urdf_xml,
                pin.GeometryType.VISUAL,
                package_dirs=mesh_package_dirs(robot),
            )
        except (RuntimeError, ValueError) as error:
            failure = str(error).strip()
    if failure is not None:
        said = f"; the parser: {'; '.join(parser_output[:2])}" if parser_output else ""
        raise RobotLoadError(
            f"cannot load the visual geometry of robot '{robot.name}': {failure} (searched "
            f"{', '.join(mesh_package_dirs(robot))}{said}; --no-meshes draws it without meshes)"
        )
    for geometry in visual_model.geometryObjects:
        if geometry.meshPath:
            check_mesh_size(geometry.meshPath)
            geometry.meshScale = geometry.meshScale * unit_scale(geometry.meshPath)
            geometry.meshPath = str(drawable_mesh_path(geometry.meshPath))
    return visual_model


def frame_points(robot: RobotModel, configurations: np.ndarray) -> np.ndarray:
    """World positions of every frame of ``robot`` at each configuration [m], shape (K·F, 3)."""
    model, data = robot.model, robot.model.createData()
    points: list[np.ndarray] = []
    for q in np.atleast_2d(configurations):
        pin.framesForwardKinematics(model, data, robot.configuration(q))
        points.extend(np.array(placement.translation) for placement in data.oMf)
    return np.array(points)


def desired_force_world(
    surface: Surface, position_world: np.ndarray, F_d: np.ndarray
) -> np.ndarray:
    """F_d along the true inward normal at each contact point, world [N], shape (N, 3).

    Parameters
    ----------
    surface : the true surface.
    position_world : contact points [m], shape (N, 3).
    F_d : desired normal force [N], shape (N,) or (N, 1).
    """
    points = np.atleast_2d(np.asarray(position_world, dtype=float))
    inward = -np.array([surface.normal_at(point) for point in points])
    return np.reshape(F_d, (-1, 1)) * inward


def force_scale_for(max_force: float, extent: SceneExtent) -> float:
    """Arrow length per newton [m/N].

    ``max_force`` [N] is drawn ``ARROW_LENGTH`` scene radii long; the scale is 0 if no force acts.
    """
    return ARROW_LENGTH * extent.radius / max_force if max_force > 0 else 0.0


def _translation(position: Sequence[float] | np.ndarray) -> np.ndarray:
    return tf.translation_matrix(np.asarray(position, dtype=float))


class Scene:
    """Draws a run's static parts and places the moving ones frame by frame.

    Parameters
    ----------
    viewer : the meshcat visualizer to draw into.
    robot : the robot (its model must match the configurations that will be shown).
    surface : the contact surface.
    extent : the part of the world to frame (also sizes the arrow, markers and tubes).
    force_scale : arrow length per newton [m/N].
    camera_points : positions the robot passes through [m], (K, 3), to choose the view.
    frame : the task frame (drawn as a triad): its name, and its type where names repeat.
    """

    def __init__(
        self,
        viewer: meshcat.Visualizer,
        robot: RobotModel,
        surface: Surface,
        extent: SceneExtent,
        force_scale: float,
        camera_points: np.ndarray,
        frame: str | None = None,
        frame_type: str | None = None,
        meshes: bool = True,
    ) -> None:
        self.viewer = viewer
        self.robot = robot
        self.surface = surface
        self.extent = extent
        self.force_scale = float(force_scale)
        self.visual_model = load_visual_model(robot, meshes)
        self._robot_view = MeshcatVisualizer(robot.model, None, self.visual_model)
        self._robot_view.initViewer(viewer=viewer)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            self._robot_view.loadViewerModel(rootNodeName=ROBOT_NODE)
        for warning in caught:  # Pinocchio's: a geometry it could not hand to meshcat
            warnings.warn(
                f"robot '{robot.name}': a visual is not drawn: {warning.message}",
                VizWarning,
                stacklevel=2,
            )
        self.robot_nodes = [
            self._robot_view.getViewerNodeName(geometry, pin.GeometryType.VISUAL)
            for geometry in self.visual_model.geometryObjects
        ]
        draw_surface(viewer[SURFACE_NODE], surface, extent)
        width = 0.012 * extent.radius
        self._draw_arrow(FORCE_NODE, width, mg.MeshPhongMaterial(color=FORCE_COLOR))
        desired = mg.MeshPhongMaterial(
            color=DESIRED_COLOR, transparent=True, opacity=DESIRED_FORCE_OPACITY
        )
        self._draw_arrow(DESIRED_FORCE_NODE, DESIRED_FORCE_WIDTH * width, desired)
        #: the task frame's id, or None (no triad)
        self.frame_id = None if frame is None else robot.frame_id(frame, frame_type)
        if self.frame_id is not None:
            self._draw_triad()
        viewer[TARGET_NODE].set_object(
            mg.Sphere(0.02 * extent.radius), mg.MeshPhongMaterial(color=DESIRED_COLOR)
        )
        normal = surface.normal_at(extent.center)
        set_camera(viewer, extent, view_direction(camera_points, normal))

    @classmethod
    def framing(
        cls,
        viewer: meshcat.Visualizer,
        robot: RobotModel,
        surface: Surface,
        configurations: np.ndarray,
        positions: np.ndarray,
        max_force: float,
        frame: str | None = None,
        frame_type: str | None = None,
        meshes: bool = True,
    ) -> Scene:
        """A scene framed around what it will show.

        Parameters
        ----------
        viewer : the meshcat visualizer to draw into.
        robot : the robot.
        surface : the contact surface.
        configurations : robot configurations to keep in view [rad], shape (K, n).
        positions : task-frame positions to keep in view [m], shape (P, 3).
        max_force : the force drawn at full arrow length [N].
        frame, frame_type : the task frame, drawn as a triad (None: no triad).
        meshes : draw the URDF's visual meshes (False: :func:`skeleton_model`).
        """
        camera_points = frame_points(robot, configurations)
        extent = SceneExtent.around(np.vstack([camera_points, np.reshape(positions, (-1, 3))]))
        return cls(
            viewer, robot, surface, extent, force_scale_for(max_force, extent), camera_points,
            frame, frame_type, meshes,
        )  # fmt: skip

    def _draw_arrow(self, node: str, width: float, material: mg.Material) -> None:
        """A unit-length arrow along local +y from its tail; the node's y scale is its length."""
        shaft, head = self.viewer[f"{node}/shaft"], self.viewer[f"{node}/head"]
        shaft.set_object(mg.Cylinder(1.0 - ARROW_HEAD, width), material)
        shaft.set_transform(_translation([0.0, 0.5 * (1.0 - ARROW_HEAD), 0.0]))
        head.set_object(mg.Cylinder(ARROW_HEAD, radiusTop=0.0, radiusBottom=2.5 * width), material)
        head.set_transform(_translation([0.0, 1.0 - 0.5 * ARROW_HEAD, 0.0]))

    def _draw_triad(self) -> None:
        """The task frame's x, y, z axes as rods from its origin (placed by :meth:`place`)."""
        length, width = TRIAD_LENGTH * self.extent.radius, 0.008 * self.extent.radius
        for axis, (name, color) in enumerate(zip("xyz", AXIS_COLORS, strict=True)):
            node = self.viewer[f"{TOOL_FRAME_NODE}/{name}"]
            node.set_object(mg.Cylinder(length, width), mg.MeshPhongMaterial(color=color))
            pose = np.eye(4)
            pose[:3, :3] = rotation_aiming_y(np.eye(3)[axis])
            pose[:3, 3] = 0.5 * length * np.eye(3)[axis]
            node.set_transform(pose)

    def _place_arrow(self, sink: PoseSink, node: str, force: np.ndarray, tip: np.ndarray) -> None:
        """Aim the arrow ``node`` along ``force`` [N], its tip at ``tip`` [m], scaled."""
        magnitude = float(np.linalg.norm(force))
        length = magnitude * self.force_scale
        if length > HIDDEN_LENGTH:
            direction = force / magnitude
        else:
            length = HIDDEN_LENGTH
            direction = -self.surface.normal_at(tip)
        pose = np.eye(4)
        pose[:3, :3] = rotation_aiming_y(direction)
        pose[:3, 3] = tip - length * direction
        sink.place(node, pose, (1.0, length, 1.0), animate_scale=True)

    def draw_paths(self, desired: np.ndarray | None, actual: np.ndarray | None) -> None:
        """(Re)draw the desired and actual task-frame paths, (K, 3) each [m] (None: keep)."""
        radius = 0.008 * self.extent.radius
        for node, points, color in (
            (DESIRED_PATH_NODE, desired, DESIRED_COLOR),
            (ACTUAL_PATH_NODE, actual, ACTUAL_COLOR),
        ):
            if points is None:
                continue
            mesh = tube_mesh(points, radius)
            if mesh is None:
                self.viewer[node].delete()
                continue
            self.viewer[node].set_object(
                mg.TriangularMeshGeometry(mesh.vertices, mesh.faces),
                mg.MeshPhongMaterial(color=color),
            )

    def place(self, sink: PoseSink, state: SceneState) -> None:
        """Place the robot, the tool frame, the force arrows and the target for one frame."""
        model, data = self.robot.model, self._robot_view.data
        visual_data = self._robot_view.visual_data
        pin.forwardKinematics(
            model, data, self.robot.configuration(np.asarray(state.q, dtype=float))
        )
        pin.updateGeometryPlacements(model, data, self.visual_model, visual_data)
        for index, geometry in enumerate(self.visual_model.geometryObjects):
            sink.place(
                self.robot_nodes[index],
                visual_data.oMg[index].homogeneous,
                np.asarray(geometry.meshScale, dtype=float),
            )
        if self.frame_id is not None:
            pin.updateFramePlacement(model, data, self.frame_id)
            sink.place(TOOL_FRAME_NODE, data.oMf[self.frame_id].homogeneous, (1.0, 1.0, 1.0))
        tip = np.asarray(state.position_world, dtype=float)
        self._place_arrow(sink, FORCE_NODE, np.asarray(state.wrench, dtype=float), tip)
        desired = np.zeros(3) if state.desired_force is None else state.desired_force
        self._place_arrow(sink, DESIRED_FORCE_NODE, np.asarray(desired, dtype=float), tip)
        sink.place(TARGET_NODE, _translation(state.desired_world), (1.0, 1.0, 1.0))
