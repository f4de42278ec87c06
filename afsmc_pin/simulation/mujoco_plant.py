"""The MuJoCo plant: MuJoCo's rigid-body dynamics, the project's or MuJoCo's own contact.

The state (q, q̇) is MuJoCo's hinge/slide ``qpos``/``qvel`` reordered to the robot's joint
order: joint angles, as configs and logs speak (a continuous joint is one angle, too).

``simulation.mujoco.contact``:

- ``model``: MuJoCo's contacts are off; the project's contact law computes F̄ from MuJoCo's
  kinematics of the task frame (a site), and −F̄ is applied at that point as the generalised
  force −J_siteᵀ F̄ (what ``mj_applyFT`` computes), held over the step like the torque.
- ``native``: MuJoCo's soft contact between a sphere at the task frame and the surface
  (see :func:`~afsmc_pin.simulation.mujoco_model.native_solref`); the measured F̄ is the
  contact force of ``mj_contactForce``, as the force on the environment in world axes.
  Scheduled environment events act on it too: a new true environment (a stiffness,
  damping or friction step, a moved or tilted surface, a gap) rebuilds MuJoCo's model
  from it, the state carried over (:attr:`MujocoPlant.contact_model`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.geometry.cylinder import Cylinder
from afsmc_pin.geometry.plane import Plane
from afsmc_pin.geometry.sphere import Sphere
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.environment_events import WithdrawnSurface
from afsmc_pin.simulation.mujoco_model import (
    MujocoModel,
    MujocoOptions,
    build_mujoco_model,
    import_mujoco,
)
from afsmc_pin.simulation.options import SimulationOptions
from afsmc_pin.simulation.plant import PLANTS, ContactState, Plant


@PLANTS.register("mujoco")
class MujocoPlant(Plant):
    """Eq. (1) integrated by MuJoCo (``mj_step``, integrator ``simulation.mujoco.integrator``).

    Parameters
    ----------
    robot : the true robot (the URDF MuJoCo imports).
    contact_frame_id : Pinocchio index of the task frame.
    contact_model : the true environment.
    options : the ``simulation.mujoco`` section.
    step : MuJoCo timestep [s].
    """

    def __init__(
        self,
        robot: RobotModel,
        contact_frame_id: int,
        contact_model: ContactModel,
        options: MujocoOptions | None = None,
        step: float = 2e-4,
    ) -> None:
        self.options = options if options is not None else MujocoOptions()
        self._mujoco = import_mujoco()
        self._step = float(step)
        self.mujoco_model: MujocoModel | None = None
        super().__init__(robot, contact_frame_id, contact_model)  # builds (contact_model)
        self._jacobian = np.zeros((3, self.model.nv))
        self._wrench = np.zeros(6)

    @property
    def contact_model(self) -> ContactModel:
        """The true environment; setting it (a scheduled event) rebuilds a native contact."""
        return self._contact_model

    @contact_model.setter
    def contact_model(self, contact_model: ContactModel) -> None:
        self._contact_model = contact_model
        if self.mujoco_model is None or self.native:
            self._build(contact_model)

    def _build(self, contact_model: ContactModel) -> None:
        """Compile MuJoCo's model of the robot in ``contact_model`` (its native surface)."""
        native = _native_environment(contact_model) if self.options.contact == "native" else None
        built = build_mujoco_model(
            self.robot, self.frame_id, native or contact_model, self.options, self._step
        )
        self.mujoco_model = built
        self.model = built.model
        self.data = self._mujoco.MjData(self.model)
        self._qpos_index = built.qpos_index
        self._dof_index = built.dof_index

    @classmethod
    def from_options(
        cls,
        robot: RobotModel,
        contact_frame_id: int,
        contact_model: ContactModel,
        options: SimulationOptions,
    ) -> MujocoPlant:
        """The plant of ``simulation.mujoco`` with the timestep ``simulation.step``."""
        return cls(robot, contact_frame_id, contact_model, options.mujoco, options.step)

    @property
    def native(self) -> bool:
        """Whether MuJoCo's own contact acts (``contact: native``)."""
        return self.options.contact == "native"

    @property
    def _built(self) -> MujocoModel:
        """The MuJoCo model of the current true environment (built by :meth:`reset`)."""
        if self.mujoco_model is None:
            raise RuntimeError("the MuJoCo plant is used before reset() built its model")
        return self.mujoco_model

    def _set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        self.data.qpos[self._qpos_index] = q
        self.data.qvel[self._dof_index] = v

    def _site_kinematics(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, orientation and world linear Jacobian (robot joint order) of the site."""
        mujoco, site = self._mujoco, self._built.site_id
        mujoco.mj_jacSite(self.model, self.data, self._jacobian, None, site)
        position = self.data.site_xpos[site].copy()
        rotation = self.data.site_xmat[site].reshape(3, 3).copy()
        return position, rotation, self._jacobian[:, self._dof_index].copy()

    def _native_force(self, position: np.ndarray) -> ContactForce:
        """F̄ from MuJoCo's contacts between the tool sphere and the surface."""
        mujoco, data = self._mujoco, self.data
        built = self._built
        geoms = {built.tool_geom_id, built.surface_geom_id}
        force = np.zeros(3)
        for index in range(data.ncon):
            contact = data.contact[index]
            if {int(contact.geom1), int(contact.geom2)} != geoms or contact.efc_address < 0:
                continue
            mujoco.mj_contactForce(self.model, data, index, self._wrench)
            # The wrench is in the contact frame (rows of contact.frame, first row the normal
            # from geom1 to geom2) and acts on geom2; the environment feels the force on the
            # surface geom.
            on_geom2 = contact.frame.reshape(3, 3).T @ self._wrench[:3]
            on_surface = on_geom2 if int(contact.geom2) == built.surface_geom_id else -on_geom2
            force += on_surface
        penetration = self.contact_model.surface.penetration(position)
        return ContactForce(force, penetration, bool(np.any(force != 0.0)))

    def contact_state(self, q: np.ndarray, v: np.ndarray) -> ContactState:
        """Task-frame kinematics from MuJoCo and F̄ at (q [rad], q̇ [rad/s]).

        With ``native`` contact the force is the one MuJoCo's solver gives at this state with
        the torque of the last step still applied (what a sensor reads before the next
        command).
        """
        mujoco = self._mujoco
        self._set_state(q, v)
        if self.native:
            mujoco.mj_forward(self.model, self.data)
        else:
            mujoco.mj_kinematics(self.model, self.data)
            mujoco.mj_comPos(self.model, self.data)
        position, rotation, jacobian = self._site_kinematics()
        velocity = jacobian @ v
        if self.native:
            force = self._native_force(position)
        else:
            force = self.contact_model.contact_force(position, velocity)
        return ContactState(position, velocity, jacobian, force, rotation)

    def step(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        h: float,
        contact: ContactState | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """One ``mj_step`` of ``h`` [s] from (q, q̇) with τ (and, with ``model``, −Jᵀ F̄) held."""
        if contact is None and not self.native:
            contact = self.contact_state(q, v)
        applied = np.asarray(tau, dtype=float)
        if contact is not None and not self.native:
            applied = applied - contact.jacobian_linear.T @ contact.contact.force_on_environment
        self._set_state(q, v)
        self.data.qfrc_applied[:] = 0.0
        self.data.qfrc_applied[self._dof_index] = applied
        self.model.opt.timestep = h
        self._mujoco.mj_step(self.model, self.data)
        return self.data.qpos[self._qpos_index].copy(), self.data.qvel[self._dof_index].copy()


def _native_surface(surface: Surface) -> Surface:
    """The surface MuJoCo draws a geom of: a gap's withdrawn surface as the moved primitive.

    A :class:`WithdrawnSurface` (the ``gap`` event) of depth d is the plane moved by d along
    its inward normal, or the ball or rod with its radius less d.
    """
    if not isinstance(surface, WithdrawnSurface):
        return surface
    inner, depth = _native_surface(surface.surface), surface.depth
    if isinstance(inner, Plane):
        return Plane(inner.point - depth * inner.normal, inner.normal)
    if isinstance(inner, (Sphere, Cylinder)) and not inner.inside and inner.radius > depth:
        if isinstance(inner, Sphere):
            return Sphere(inner.center, inner.radius - depth)
        return Cylinder(inner.point, inner.axis, inner.radius - depth)
    return surface  # build_mujoco_model names what native contact supports


class _OnSurface:
    """A contact model read on another surface (what :func:`build_mujoco_model` reads)."""

    def __init__(self, contact_model: ContactModel, surface: Surface) -> None:
        self._contact_model = contact_model
        self.surface = surface

    def __getattr__(self, name: str) -> Any:
        return getattr(self._contact_model, name)


def _native_environment(contact_model: ContactModel) -> Any:
    """``contact_model`` on its native surface, or None if the surface is one already."""
    surface = _native_surface(contact_model.surface)
    if surface is contact_model.surface:
        return None
    return _OnSurface(contact_model, surface)
