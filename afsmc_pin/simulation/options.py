"""The ``simulation`` section of a config: run length, plant, integrator, policies, guards.

Plain data (pydantic models, no runtime): the config schema imports it without loading the
plants, numba or Pinocchio. The simulator (:mod:`~afsmc_pin.simulation.simulator`) and the
plants (:mod:`~afsmc_pin.simulation.pinocchio_plant`, :mod:`~afsmc_pin.simulation.mujoco_plant`)
read it.
"""

from __future__ import annotations

from typing import Literal

import pydantic

from afsmc_pin.validation import StrictModel


class MujocoOptions(StrictModel):
    """The ``simulation.mujoco`` section (used when ``simulation.plant: mujoco``).

    ``contact: model`` turns MuJoCo's contacts off and applies the project's contact law
    (``environment.contact``) at the tool; ``native`` lets MuJoCo's soft contact act between
    a sphere of ``tool_radius`` at the task frame and the surface, with ``solref``/``solimp``
    derived from the configured stiffness and damping
    (:func:`~afsmc_pin.simulation.mujoco_model.native_solref`).
    """

    contact: Literal["model", "native"] = "model"
    tool_radius: float = pydantic.Field(
        0.01, gt=0, description="radius of the tool sphere at the task frame [m] (native)"
    )
    integrator: Literal["RK4", "implicitfast", "implicit", "Euler"] = "RK4"
    impedance: float = pydantic.Field(
        1e-3,
        ge=1e-4,
        lt=1,
        description="constant solimp impedance d [-] (native); the contact adds a mass "
        "d/(1-d) times the effective mass along the normal",
    )


class Guards(StrictModel):
    """Divergence guards: the run stops with a clear error when one fires."""

    max_joint_velocity: float = pydantic.Field(100.0, gt=0, description="[rad/s]")
    max_torque: float = pydantic.Field(1e6, gt=0, description="[N·m]")
    max_penetration: float = pydantic.Field(0.5, gt=0, description="[m]")
    max_distance: float = pydantic.Field(
        5.0, gt=0, description="task frame distance from its start [m]"
    )


class SimulationOptions(StrictModel):
    """Simulation settings.

    ``joint_limits``: ``stop`` (default) ends the run as diverged when a joint leaves its
    URDF range (log kept); ``warn`` lets it go on and reports it (metrics
    ``joint_limit_violations``, a warning). ``max_saturated_fraction``: a run whose torque
    is clipped at the effort limits in more than this fraction of the control steps is
    reported (a warning in its metrics and from ``afsmc-pin run``).
    ``on_contact_loss``: after contact was established, if the environment exerts no force
    for ``contact_loss_debounce`` seconds, ``stop`` ends the run (log kept, status
    ``contact_lost``; the safe default: with the force loop open the arm would run away) and
    ``continue`` only reports it. ``torque_limits``: ``urdf`` clips the commanded torque at
    the URDF effort limits before it reaches the plant (logged in ``saturated``); ``none``
    applies it as commanded. ``plant`` names the physics engine (``pinocchio``: ABA with
    ``integrator``; ``mujoco``: MuJoCo with the ``mujoco`` section).
    """

    plant: str = pydantic.Field("pinocchio", description="pinocchio | mujoco")

    duration: float = pydantic.Field(10.0, gt=0, description="simulated time [s]")
    step: float = pydantic.Field(2e-4, gt=0, description="plant integration step [s]")
    integrator: Literal["rk4", "semi_implicit_euler"] = "rk4"
    torque_limits: Literal["none", "urdf"] = "none"
    on_contact_loss: Literal["stop", "continue"] = "stop"
    joint_limits: Literal["stop", "warn"] = "stop"
    max_saturated_fraction: float = pydantic.Field(0.05, ge=0, le=1, description="[-]")
    contact_loss_debounce: float = pydantic.Field(0.05, ge=0, description="[s]")
    guards: Guards = Guards()
    mujoco: MujocoOptions = MujocoOptions()
