"""Base of the paths on a surface: a plane curve rolled onto the surface from the start point.

A surface path is a task *position* reference for wiping, polishing or grinding. Its curve
is given in the tangent plane at the start point, with the in-plane axes û (``direction``
projected onto the plane) and ŵ = n̂ × û (n̂ the outward normal; seen from free space ŵ is
û turned by +90°), and is then *rolled* onto the controller's estimated surface
(:mod:`afsmc_pin.references.rolled_curve`): the path on the surface has the plane curve's
arc length and geodesic curvature. A line of ``length`` L is a geodesic of length L on the
surface (a great-circle arc of L on a sphere), a circle of radius r is a curve of geodesic
curvature 1/r (on a cylinder, a circle on the unrolled cylinder), the raster's lines and
steps are geodesic segments. The path runs at the start point's distance from the surface
(on it when the tool starts on it). On a plane it is the plane curve itself.

Orientation: ``orientation: hold`` (default) holds the orientation task coordinates at their
start values; ``orientation: normal`` turns the tool with the surface, its axis along the
inward normal or at a fixed ``tool.tilt`` to it
(:mod:`afsmc_pin.references.tool_orientation`), which needs the task axes rx, ry, rz.
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, ClassVar, Literal

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.references.reference import Reference, ReferenceSample
from afsmc_pin.references.rolled_curve import RolledCurve
from afsmc_pin.references.tool_orientation import (
    ToolOrientation,
    ToolOrientationParams,
    rotation_vectors,
)
from afsmc_pin.robot.so3 import exp3_into
from afsmc_pin.robot.task_space import TaskSpace, rotation_columns
from afsmc_pin.validation import StrictModel


class SurfacePathParams(StrictModel):
    """Parameters every surface path has: direction, start time, and the tool orientation."""

    direction: tuple[float, float, float] = pydantic.Field(
        description="world direction of the path's first in-plane axis û (projected on the plane)"
    )
    start_time: float = pydantic.Field(0.0, ge=0, description="when the motion starts [s]")
    orientation: Literal["hold", "normal"] = pydantic.Field(
        "hold", description="hold the start orientation, or keep the tool axis on the normal"
    )
    tool: ToolOrientationParams | None = pydantic.Field(
        None, description="tool axis and tilt of orientation: normal"
    )

    @pydantic.model_validator(mode="after")
    def _tool_with_normal(self) -> SurfacePathParams:
        if self.tool is not None and self.orientation != "normal":
            raise ValueError(
                "'tool' sets how the tool follows the normal: give orientation: normal"
            )
        return self


class SurfacePath(Reference):
    """A plane curve c(t) = a(t) û + b(t) ŵ rolled onto the surface from the start point.

    A subclass supplies the plane coordinates (a, b) and their derivatives in
    :meth:`plane_sample`, says in :attr:`uses_second_axis` whether it moves along ŵ and in
    :attr:`plane_duration` when it comes to rest for good.

    Parameters
    ----------
    start : task coordinates at the start point [m, rad], shape (m,).
    task : the task axes the reference is expressed in.
    surface : the (estimated) surface the path is laid on.
    direction : world direction of û, shape (3,), not parallel to the normal at the start.
    start_time : when the motion starts [s].
    start_world : world position of the start point [m], shape (3,); default: from
        ``start`` (needs the task axes x, y, z).
    orientation : ``hold`` or ``normal`` (module docstring).
    tool : the tool axis and tilt for ``orientation = normal`` (default: z, no tilt).
    config_key : config key of the reference, for error messages.
    """

    Params: ClassVar[type[StrictModel]] = SurfacePathParams
    #: whether the curve moves along ŵ as well as û
    uses_second_axis = True
    #: time after start_time from which the plane curve rests at its last point [s] (None: never)
    plane_duration: float | None = None
    vectorized = True

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        surface: Surface,
        direction: np.ndarray,
        start_time: float = 0.0,
        start_world: np.ndarray | None = None,
        orientation: str = "hold",
        tool: ToolOrientationParams | None = None,
        config_key: str = "references.position",
    ) -> None:
        super().__init__(len(start))
        self.start = np.array(start, dtype=float)
        self.task = task
        self.surface = surface
        self.start_time = float(start_time)
        self.start_world = self._start_world(start_world, config_key)
        #: the start point's distance from the surface, kept along the path [m]
        self.offset = float(surface.signed_distance(self.start_world))
        normal = np.asarray(surface.normal_at(self.start_world), dtype=float)
        direction = np.asarray(direction, dtype=float)
        in_plane = direction - np.dot(direction, normal) * normal
        length = float(np.linalg.norm(direction))
        if not (np.isfinite(length) and length > 0.0):
            raise ConfigError(
                config_key + ".direction",
                f"{direction.tolist()} has zero length: give a direction along the surface",
            )
        if not float(np.linalg.norm(in_plane)) > 1e-6 * length:
            raise ConfigError(
                config_key + ".direction",
                f"{direction.tolist()} is parallel to the surface normal {normal.tolist()}: "
                "give a direction along the surface",
            )
        u = in_plane / np.linalg.norm(in_plane)
        w = np.cross(normal, u)
        #: world vectors û, ŵ at the start as columns, shape (3, 2)
        self.basis = np.stack([u, w], axis=1)
        #: outward normal at the start point
        self.normal = normal
        moves = [(self.basis[:, 0], "û")]
        if self.uses_second_axis:
            moves.append((self.basis[:, 1], "ŵ"))
        if not surface.constant_normal:
            moves.append((normal, "the normal n̂ (the path follows a curved surface)"))
        for axis, name in moves:
            lost = axis - task.to_world(task.from_world(axis))
            if np.linalg.norm(lost) > 1e-6:
                raise ConfigError(
                    config_key,
                    f"the path moves along {name} = {np.round(axis, 6).tolist()}, which the "
                    f"task axes {list(task.axes)} cannot follow",
                )
        self._rolled = None
        if not surface.constant_normal:
            self._rolled = RolledCurve(
                surface, surface.closest_point(self.start_world), self.basis,
                self.plane_sample, self.plane_duration,
            )  # fmt: skip
        self.orientation = orientation
        self.tool: ToolOrientation | None = None
        if orientation == "normal":
            self.tool = self._tool(tool or ToolOrientationParams(), u, config_key)

    def _start_world(self, start_world: np.ndarray | None, config_key: str) -> np.ndarray:
        """The start point in the world: ``start_world`` with the task's position rows of start."""
        task = self.task
        position = task.to_world(self.start)
        if start_world is None:
            if sorted(task.axes[i] for i in np.flatnonzero(task.rows < 3)) != ["x", "y", "z"]:
                raise ConfigError(
                    config_key, "give the start point in the world: the task lacks x, y or z"
                )
            return position
        world = np.array(start_world, dtype=float)
        linear = task.rows[task.rows < 3]
        world[linear] = position[linear]
        return world

    def _tool(self, params: ToolOrientationParams, u: np.ndarray, key: str) -> ToolOrientation:
        columns = rotation_columns(self.task.axes)
        if columns is None:
            raise ConfigError(
                key + ".orientation",
                f"'normal' turns the tool in 3D: the task axes {list(self.task.axes)} need "
                "rx, ry and rz",
            )
        self._rotation_columns = columns
        start_rotation = np.empty((3, 3))
        exp3_into(np.ascontiguousarray(self.start[columns]), start_rotation)
        start_rotation = start_rotation @ self.task.orientation_origin
        lean = u if params.tilt_direction is None else np.asarray(params.tilt_direction, float)
        if np.linalg.norm(np.cross(lean, self.normal)) < 1e-6 * max(
            float(np.linalg.norm(lean)), 1e-300
        ):
            raise ConfigError(
                key + ".tool.tilt_direction",
                f"{list(lean)} is along the surface normal: give a direction along the surface",
            )
        return ToolOrientation(start_rotation, self.normal, lean, params, key + ".tool")

    @classmethod
    def path_arguments(cls, params: SurfacePathParams, context: dict[str, Any]) -> dict[str, Any]:
        """The arguments every path takes, from its parameters and the build context.

        ``build_references`` passes ``start``, ``task``, ``surface`` (the controller's
        estimated surface) and ``position_world`` (the start point) to position references.
        """
        key = context["config_key"]
        surface: Surface | None = context.get("surface")
        task: TaskSpace | None = context.get("task")
        if surface is None or task is None or context.get("position_world") is None:
            raise ConfigError(
                key, "a surface path is a task position reference: use it in references.position"
            )
        return dict(
            start=np.asarray(context["start"], dtype=float), task=task, surface=surface,
            direction=np.array(params.direction), start_time=params.start_time,
            start_world=np.asarray(context["position_world"], dtype=float),
            orientation=params.orientation, tool=params.tool, config_key=key,
        )  # fmt: skip

    @abstractmethod
    def plane_sample(self, t: float) -> ReferenceSample:
        """Plane coordinates (a, b) [m] of the curve at ``t`` − ``start_time`` [s], shape (2,)."""

    def world_sample(self, t: float | np.ndarray) -> ReferenceSample:
        """The path point on the surface (at the start's distance), world [m], and its rates.

        Shape (3,) for a scalar ``t`` [s], (N, 3) for N times.
        """
        tau = np.asarray(t, dtype=float) - self.start_time
        if self._rolled is None:
            plane = self.plane_sample(np.maximum(tau, 0.0))
            resting = (tau <= 0.0)[..., None]
            return ReferenceSample(
                self.start_world + plane.value @ self.basis.T,
                np.where(resting, 0.0, plane.rate @ self.basis.T),
                np.where(resting, 0.0, plane.acceleration @ self.basis.T),
            )
        on_surface = self._rolled.sample(tau)
        if self.offset == 0.0:
            return on_surface
        normal = self.surface.normal_rates(*on_surface)
        return ReferenceSample(
            on_surface.value + self.offset * normal.normal,
            on_surface.rate + self.offset * normal.rate,
            on_surface.acceleration + self.offset * normal.acceleration,
        )

    def sample(self, t: float) -> ReferenceSample:
        """x_d: the rolled path in task coordinates, with rate and acceleration.

        Orientation rows: the start values (``hold``) or the rotation vector of the tool
        frame following the normal, its rate the world angular velocity ω_d [rad/s] and its
        acceleration ω̇_d [rad/s²] (``normal``).
        """
        point = self.world_sample(t)
        value = self.start + self.task.from_world(point.value - self.start_world)
        rate = self.task.from_world(point.rate)
        acceleration = self.task.from_world(point.acceleration)
        if self.tool is None:
            return ReferenceSample(value, rate, acceleration)
        times = np.atleast_1d(np.asarray(t, dtype=float))
        normal = self.surface.normal_rates(*(np.atleast_2d(part) for part in point))
        orientations = self.tool.sample(times, normal)
        phi = rotation_vectors(orientations.rotation, self.task.orientation_origin)
        columns = self._rotation_columns
        parts = []
        for part, rotation_part in zip(
            (value, rate, acceleration),
            (phi, orientations.angular_velocity, orientations.angular_acceleration),
            strict=True,
        ):
            part = np.array(part, dtype=float)
            part[..., columns] = rotation_part.reshape(part[..., columns].shape)
            parts.append(part)
        return ReferenceSample(*parts)

    def world_point(self, t: float) -> np.ndarray:
        """World offset of the path point at ``t`` [s] from the start point [m], shape (3,)."""
        return self.world_sample(t).value - self.start_world
