"""Base of the paths on a surface: a 2D curve in the tangent plane at the start point.

A surface path is a task *position* reference for wiping, polishing or grinding: the tool
moves along a curve in the tangent plane of the controller's estimated surface at the start
point, while the force reference presses along the normal. The plane has the in-plane
axes û (``direction`` projected onto the plane) and ŵ = n̂ × û (n̂ the outward normal), so
seen from free space ŵ is û turned by +90°. The curve starts at the start point at rest;
orientation task coordinates are held at their start values. On a curved surface the path
stays in the tangent plane (a 5 cm path on a 0.3 m sphere leaves the surface by ≈ 4 mm): the
force loop along the local normal takes up the difference.
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, ClassVar

import numpy as np
import pydantic

from afsmc_pin.contacts.surface import Surface
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.references.reference import Reference, ReferenceSample
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import StrictModel


class SurfacePathParams(StrictModel):
    """Parameters every surface path has: the in-plane ``direction`` and the start time."""

    direction: tuple[float, float, float] = pydantic.Field(
        description="world direction of the path's first in-plane axis û (projected on the plane)"
    )
    start_time: float = pydantic.Field(0.0, ge=0, description="when the motion starts [s]")


class SurfacePath(Reference):
    """A curve c(t) = a(t) û + b(t) ŵ in the tangent plane, added to the start coordinates.

    A subclass supplies the plane coordinates (a, b) and their derivatives in
    :meth:`plane_sample` and says in :attr:`uses_second_axis` whether it moves along ŵ.

    Parameters
    ----------
    start : task coordinates at the start point [m, rad], shape (m,).
    task : the task axes the reference is expressed in.
    normal : outward surface normal at the start point, world frame, shape (3,).
    direction : world direction of û, shape (3,), not parallel to ``normal``.
    start_time : when the motion starts [s].
    config_key : config key of the reference, for error messages.
    """

    Params: ClassVar[type[StrictModel]] = SurfacePathParams
    #: whether the curve moves along ŵ as well as û
    uses_second_axis = True

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        normal: np.ndarray,
        direction: np.ndarray,
        start_time: float = 0.0,
        config_key: str = "references.position",
    ) -> None:
        super().__init__(len(start))
        self.start = np.array(start, dtype=float)
        self.task = task
        self.start_time = float(start_time)
        normal = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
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
        #: world vectors û, ŵ as columns, shape (3, 2)
        self.basis = np.stack([u, w], axis=1)
        self.normal = normal
        for column, name in ((0, "û"), (1, "ŵ"))[: 2 if self.uses_second_axis else 1]:
            axis = self.basis[:, column]
            lost = axis - task.to_world(task.from_world(axis))
            if np.linalg.norm(lost) > 1e-6:
                raise ConfigError(
                    config_key,
                    f"the path moves along {name} = {np.round(axis, 6).tolist()}, which the "
                    f"task axes {list(task.axes)} cannot follow",
                )

    @staticmethod
    def geometry(context: dict[str, Any]) -> tuple[np.ndarray, TaskSpace, np.ndarray]:
        """Start coordinates, task space and outward normal at the start from the context.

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
        normal = surface.normal_at(np.asarray(context["position_world"], dtype=float))
        return np.asarray(context["start"], dtype=float), task, normal

    vectorized = True

    @abstractmethod
    def plane_sample(self, t: float) -> ReferenceSample:
        """Plane coordinates (a, b) [m] of the curve at ``t`` − ``start_time`` [s], shape (2,)."""

    def sample(self, t: float) -> ReferenceSample:
        """x_d = x_0 + (a û + b ŵ) in task coordinates, with rate and acceleration."""
        plane = self.plane_sample(t - self.start_time)
        to_world = self.basis.T
        return ReferenceSample(
            self.start + self.task.from_world(plane.value @ to_world),
            self.task.from_world(plane.rate @ to_world),
            self.task.from_world(plane.acceleration @ to_world),
        )

    def world_point(self, t: float) -> np.ndarray:
        """World offset of the path point at ``t`` [s] from the start point [m], shape (3,)."""
        return self.basis @ self.plane_sample(t - self.start_time).value
