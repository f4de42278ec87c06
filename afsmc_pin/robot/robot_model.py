"""Load a fixed-base arm from a URDF file or an example-robot-data name into Pinocchio."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import FrameNotFound, RobotLoadError
from afsmc_pin.robot.inertial_check import check_inertial_parameters, check_urdf_xml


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

    Parameters
    ----------
    model : Pinocchio model of the arm.
    urdf_xml : the URDF text the model was built from (used to derive estimated models).
    source : where the URDF came from.
    gravity : gravity vector in the world frame [m/s^2]; the URDF default is kept if None.
    """

    def __init__(
        self,
        model: pin.Model,
        urdf_xml: str,
        source: RobotSource,
        gravity: np.ndarray | None = None,
    ) -> None:
        if model.nq != model.nv:
            raise RobotLoadError(
                f"robot '{model.name}' has nq = {model.nq} != nv = {model.nv}: only arms with "
                "revolute or prismatic joints are supported (no free-flyer or spherical joints)"
            )
        check_inertial_parameters(urdf_xml, model)
        self.model = model
        if gravity is not None:
            self.model.gravity.linear = np.asarray(gravity, dtype=float)
        self.data = model.createData()
        self.urdf_xml = urdf_xml
        self.source = source

    # ----------------------------------------------------------------------------- loading
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        package_dirs: tuple[Path, ...] = (),
        gravity: np.ndarray | None = None,
    ) -> RobotModel:
        """Load an arm from a URDF file.

        Parameters
        ----------
        path : URDF file.
        package_dirs : directories searched for ``package://`` mesh URIs.
        gravity : world gravity [m/s^2], or None for Pinocchio's default (0, 0, -9.81).
        """
        path = Path(path)
        if not path.is_file():
            raise RobotLoadError(f"URDF file '{path}' does not exist")
        xml = path.read_text()
        try:
            return cls.from_urdf_string(
                xml, RobotSource(path.resolve(), tuple(package_dirs)), gravity=gravity
            )
        except RobotLoadError as error:
            raise RobotLoadError(f"URDF '{path}': {error}") from None

    @classmethod
    def from_urdf_string(
        cls, xml: str, source: RobotSource | None = None, gravity: np.ndarray | None = None
    ) -> RobotModel:
        """Build an arm from URDF text.

        Parameters
        ----------
        xml : URDF document.
        source : where the text came from (default: no file).
        gravity : world gravity [m/s^2], or None for Pinocchio's default.
        """
        check_urdf_xml(xml)
        try:
            model = pin.buildModelFromXML(xml)
        except (RuntimeError, ValueError) as error:
            raise RobotLoadError(f"Pinocchio cannot parse the URDF: {error}") from None
        return cls(model, xml, source or RobotSource(None), gravity=gravity)

    @classmethod
    def from_example_robot_data(cls, name: str, gravity: np.ndarray | None = None) -> RobotModel:
        """Load an arm shipped by example-robot-data, e.g. ``panda`` or ``ur5``.

        Parameters
        ----------
        name : example-robot-data robot name.
        gravity : world gravity [m/s^2], or None for Pinocchio's default.
        """
        from example_robot_data.robots_loader import ROBOTS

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
        loader = loader_class()
        urdf_path = Path(loader.df_path).resolve()
        package_dirs = (Path(loader.model_path).resolve(),)
        robot = cls.from_urdf(urdf_path, package_dirs, gravity=gravity)
        robot.source = RobotSource(urdf_path, package_dirs, example_robot_data=name)
        return robot

    # ----------------------------------------------------------------------------- queries
    @property
    def name(self) -> str:
        """Robot name from the URDF."""
        return str(self.model.name)

    @property
    def nq(self) -> int:
        """Number of joints n."""
        return int(self.model.nq)

    @property
    def frame_names(self) -> list[str]:
        """Names of all frames of the model."""
        return [frame.name for frame in self.model.frames]

    @property
    def joint_names(self) -> list[str]:
        """Names of the actuated joints, in configuration order."""
        return [str(name) for name in list(self.model.names)[1:]]

    @property
    def effort_limit(self) -> np.ndarray:
        """Joint effort limits from the URDF [N·m or N]."""
        return np.array(self.model.effortLimit, dtype=float)

    @property
    def lower_position_limit(self) -> np.ndarray:
        """Lower joint position limits [rad or m]."""
        return np.array(self.model.lowerPositionLimit, dtype=float)

    @property
    def upper_position_limit(self) -> np.ndarray:
        """Upper joint position limits [rad or m]."""
        return np.array(self.model.upperPositionLimit, dtype=float)

    def frame_id(self, name: str) -> int:
        """Index of frame ``name``; raises :class:`FrameNotFound` listing the frames."""
        if not self.model.existFrame(name):
            raise FrameNotFound(name, self.frame_names)
        return int(self.model.getFrameId(name))

    def frame_position(self, q: np.ndarray, frame_id: int) -> np.ndarray:
        """World position of a frame at configuration ``q`` [m]."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return np.array(self.data.oMf[frame_id].translation)
