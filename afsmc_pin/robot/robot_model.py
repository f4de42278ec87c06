"""Load a fixed-base arm from a URDF file or an example-robot-data name into Pinocchio."""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from os.path import join
from pathlib import Path

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import AmbiguousFrame, FrameNotFound, RobotLoadError
from afsmc_pin.native_output import captured_native_stderr
from afsmc_pin.robot.inertial_check import (
    InertialCheck,
    check_inertial_parameters,
    check_urdf_xml,
)
from afsmc_pin.robot.joint_coordinates import JointCoordinates
from afsmc_pin.robot.joint_friction import JointFriction
from afsmc_pin.robot.locked_joints import lock_joints


@dataclass(frozen=True)
class RobotSource:
    """Where a robot model came from, kept so that viewers and estimators can reload it.

    Attributes
    ----------
    urdf_path : path of the URDF file, or None for a model built from an XML string.
    package_dirs : directories searched for ``package://`` mesh URIs.
    example_robot_data : the example-robot-data name, if the model came from there.
    """

    urdf_path: Path | None
    package_dirs: tuple[Path, ...] = ()
    example_robot_data: str | None = None


class RobotModel:
    """A fixed-base arm: Pinocchio model and data, its frames and limits.

    Joint positions ``q`` are joint angles [rad] (or positions [m]), one per joint, everywhere
    above this module (configs, controllers, logs); :meth:`configuration` turns them into
    Pinocchio's configuration vector, where a continuous joint is (cos θ, sin θ).

    Attributes
    ----------
    joint_friction : Coulomb, static and viscous friction of every joint, from the URDF's
        ``<dynamics>`` unless a config changed them
        (:func:`~afsmc_pin.robot.joint_friction.apply_joint_dynamics`).

    Parameters
    ----------
    model : Pinocchio model of the arm.
    urdf_xml : the URDF text the model was built from (used to derive estimated models).
    source : where the URDF came from.
    gravity : gravity vector in the world frame [m/s^2]; the URDF default is kept if None.
    inertial_check : ``strict``, ``warn`` (default) or ``repair``: what is done with
        inertial parameters no rigid body has (:mod:`~afsmc_pin.robot.inertial_check`);
        with ``repair`` the model and :attr:`urdf_xml` are the repaired ones.
    """

    def __init__(
        self,
        model: pin.Model,
        urdf_xml: str,
        source: RobotSource,
        gravity: np.ndarray | None = None,
        inertial_check: InertialCheck = "warn",
    ) -> None:
        repaired = check_inertial_parameters(urdf_xml, model, inertial_check)
        if repaired is not urdf_xml:
            model, urdf_xml = pin.buildModelFromXML(repaired), repaired
        self.inertial_check = inertial_check
        self.model = model
        self.joint_coordinates = JointCoordinates.of_model(model)
        if gravity is not None:
            self.model.gravity.linear = np.asarray(gravity, dtype=float)
        self.data = model.createData()
        friction = np.array(model.friction, dtype=float)
        self.joint_friction = JointFriction(friction, friction, np.array(model.damping))
        self.urdf_xml = urdf_xml
        self.source = source

    # ----------------------------------------------------------------------------- loading
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        package_dirs: tuple[Path, ...] = (),
        gravity: np.ndarray | None = None,
        locked_joints: Mapping[str, float] | None = None,
        inertial_check: InertialCheck = "warn",
    ) -> RobotModel:
        """Load an arm from a URDF file.

        Parameters
        ----------
        path : URDF file.
        package_dirs : directories searched for ``package://`` mesh URIs.
        gravity : world gravity [m/s^2], or None for Pinocchio's default (0, 0, -9.81).
        locked_joints : joints made fixed before the model is built, name → position
            [rad or m] (see :func:`~afsmc_pin.robot.locked_joints.lock_joints`).
        inertial_check : ``strict``, ``warn`` or ``repair`` (class docstring).
        """
        path = Path(path)
        if not path.is_file():
            raise RobotLoadError(f"URDF file '{path}' does not exist")
        xml = path.read_text()
        if locked_joints:
            xml = lock_joints(xml, locked_joints)
        try:
            return cls.from_urdf_string(
                xml, RobotSource(path.resolve(), tuple(package_dirs)), gravity, inertial_check
            )
        except RobotLoadError as error:
            raise RobotLoadError(f"URDF '{path}': {error}") from None

    @classmethod
    def from_urdf_string(
        cls,
        xml: str,
        source: RobotSource | None = None,
        gravity: np.ndarray | None = None,
        inertial_check: InertialCheck = "warn",
    ) -> RobotModel:
        """Build an arm from URDF text.

        Parameters
        ----------
        xml : URDF document.
        source : where the text came from (default: no file).
        gravity : world gravity [m/s^2], or None for Pinocchio's default.
        inertial_check : ``strict``, ``warn`` or ``repair`` (class docstring).
        """
        check_urdf_xml(xml)
        # urdfdom prints its complaints on fd 2: they are folded into the one-line error,
        # or dropped when the inertial checks of the constructor explain the problem.
        failure = None
        with captured_native_stderr() as parser_output:
            try:
                model = pin.buildModelFromXML(xml)
            except (RuntimeError, ValueError) as error:
                failure = str(error).strip()
        if failure is not None:
            said = f" (the parser: {'; '.join(parser_output[:2])})" if parser_output else ""
            raise RobotLoadError(f"Pinocchio cannot parse the URDF: {failure}{said}")
        robot = cls(model, xml, source or RobotSource(None), gravity, inertial_check)
        if parser_output:
            warnings.warn(f"URDF parser: {'; '.join(parser_output[:2])}", stacklevel=2)
        return robot

    @classmethod
    def from_example_robot_data(
        cls,
        name: str,
        gravity: np.ndarray | None = None,
        locked_joints: Mapping[str, float] | None = None,
        inertial_check: InertialCheck = "warn",
    ) -> RobotModel:
        """Load an arm shipped by example-robot-data, e.g. ``panda`` or ``ur5``.

        Parameters
        ----------
        name : example-robot-data robot name.
        gravity : world gravity [m/s^2], or None for Pinocchio's default.
        locked_joints : joints made fixed (a gripper's fingers), name → position [rad or m].
        inertial_check : ``strict``, ``warn`` or ``repair`` (class docstring).
        """
        from example_robot_data.robots_loader import ROBOTS, getModelPath

        if name not in ROBOTS:
            raise RobotLoadError(
                f"example-robot-data has no robot '{name}' (known: {', '.join(sorted(ROBOTS))})"
            )
        loader_class = ROBOTS[name]
        if getattr(loader_class, "free_flyer", False):
            raise RobotLoadError(
                f"example-robot-data robot '{name}' has a floating base; only fixed-base arms "
                "are supported"
            )
        if not loader_class.urdf_filename:
            raise RobotLoadError(f"example-robot-data robot '{name}' has no URDF (an SDF model)")
        # The loader's own constructor also builds the visual and collision models (seconds
        # per arm); the URDF's path is all that is needed here.
        relative = join(loader_class.path, loader_class.urdf_subpath, loader_class.urdf_filename)
        model_path = loader_class.model_path or getModelPath(relative)
        urdf_path = Path(join(model_path, relative)).resolve()
        package_dirs = (Path(model_path).resolve(),)
        robot = cls.from_urdf(urdf_path, package_dirs, gravity, locked_joints, inertial_check)
        robot.source = RobotSource(urdf_path, package_dirs, example_robot_data=name)
        return robot

    # ----------------------------------------------------------------------------- queries
    @property
    def name(self) -> str:
        """Robot name from the URDF."""
        return str(self.model.name)

    @property
    def nq(self) -> int:
        """Number of joints n: joint angles and velocities (Pinocchio's nv)."""
        return int(self.model.nv)

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's configuration vector of joint angles ``q`` [rad], shape (model.nq,).

        ``q`` itself (no copy) when every joint has one coordinate.
        """
        return self.joint_coordinates.configuration(q)

    def angles(self, configuration: np.ndarray) -> np.ndarray:
        """Joint angles [rad], shape (n,), of a Pinocchio configuration vector."""
        return self.joint_coordinates.angles(configuration)

    @property
    def frame_names(self) -> list[str]:
        """Names of all frames of the model."""
        return [frame.name for frame in self.model.frames]

    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints, in configuration order."""
        return [str(name) for name in list(self.model.names)[1:]]

    @property
    def armature(self) -> np.ndarray:
        """Rotor inertia of every joint [kg·m²], (n,): part of M's diagonal (a copy)."""
        return np.array(self.model.armature, dtype=float)

    @property
    def effort_limit(self) -> np.ndarray:
        """Joint effort limits from the URDF [N·m or N]."""
        return np.array(self.model.effortLimit, dtype=float)

    @property
    def lower_position_limit(self) -> np.ndarray:
        """Lower joint position limits [rad or m], shape (n,).

        −∞ for a continuous joint and for a joint whose URDF gives no range (lower ≥ upper).
        """
        return self._position_limits()[0]

    @property
    def upper_position_limit(self) -> np.ndarray:
        """Upper joint position limits [rad or m], shape (n,); +∞ where there is no range."""
        return self._position_limits()[1]

    def _position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        lower = self.joint_coordinates.limits(self.model.lowerPositionLimit, -np.inf)
        upper = self.joint_coordinates.limits(self.model.upperPositionLimit, np.inf)
        unbounded = ~(lower < upper)
        lower[unbounded], upper[unbounded] = -np.inf, np.inf
        return lower, upper

    def frame_id(self, name: str, frame_type: str | None = None) -> int:
        """Index of frame ``name`` (of ``frame_type``, e.g. ``body`` or ``joint``, if given).

        A name that several frames share (a link and a fixed joint, say) means the body
        frame if one of them is a body frame, else ``frame_type`` must choose.

        Raises
        ------
        FrameNotFound
            If no frame has the name (the message lists the frames).
        AmbiguousFrame
            If several frames have it and the choice is not clear (lists the candidates).
        """
        candidates = [
            (index, frame_kind(frame))
            for index, frame in enumerate(self.model.frames)
            if frame.name == name
        ]
        if not candidates:
            raise FrameNotFound(name, self.frame_names)
        if frame_type is not None:
            chosen = [index for index, kind in candidates if kind == frame_type]
            if len(chosen) != 1:
                raise AmbiguousFrame(name, [kind for _, kind in candidates], frame_type)
            return chosen[0]
        if len(candidates) == 1:
            return candidates[0][0]
        bodies = [index for index, kind in candidates if kind == "body"]
        if len(bodies) == 1:
            return bodies[0]
        raise AmbiguousFrame(name, [kind for _, kind in candidates])

    def frame_position(self, q: np.ndarray, frame_id: int) -> np.ndarray:
        """World position of a frame at joint angles ``q`` [m]."""
        pin.framesForwardKinematics(self.model, self.data, self.configuration(q))
        return np.array(self.data.oMf[frame_id].translation)


def frame_kind(frame: pin.Frame) -> str:
    """A frame's type as a lower-case word: ``body``, ``joint``, ``fixed_joint``, ``op_frame``..."""
    return str(frame.type).rpartition(".")[2].lower()
