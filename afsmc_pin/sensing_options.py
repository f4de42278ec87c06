"""The ``sensing`` section of a config: what the controller measures and how (plain data).

Pydantic models only, no runtime: the config schema imports them without loading the
controllers. The controllers' measurement code (``afsmc_pin.controllers.sensing``,
``force_sensor``, ``feedback``) and the simulator's sensor models read them.
"""

from __future__ import annotations

from typing import Literal

import pydantic

from afsmc_pin.validation import StrictModel


class ToolLoad(StrictModel):
    """What a force/torque sensor carries beyond its measuring side (a tool, a hand).

    ``mass`` [kg] and its centre of mass ``com`` [m] in the sensor frame: its weight is in
    every reading and is taken out of it.
    """

    mass: float = pydantic.Field(0.0, ge=0, description="[kg]")
    com: tuple[float, float, float] = pydantic.Field((0.0, 0.0, 0.0), description="[m]")


class ForceSensorOptions(StrictModel):
    """A wrist force/torque sensor: what ``compute_torque``'s ``measured_wrench`` then is.

    The reading (3 forces [N], or 6: forces [N] then torques [N·m]) is in the axes of URDF
    frame ``frame`` (the sensor; between the arm and the task frame); ``convention``
    ``on_robot`` (default) is the wrench the tool side exerts on the sensor (an ATI-style
    reading; Franka's external wrench), ``on_environment`` its opposite. ``bias`` is the
    reading with nothing attached (the tare), subtracted; the weight of ``tool`` is taken
    out at every pose (:mod:`~afsmc_pin.controllers.force_sensor`).

    Plausibility: a contact only pushes, so a measured force pulling the tool out of the
    material (below −``pull_limit`` [N] along the force direction d̂) for ``pull_time`` [s]
    stops the controller with :class:`~afsmc_pin.exceptions.ImplausibleForce`: a flipped
    sign makes the force loop run away, and this is how it first shows.
    """

    frame: str
    convention: Literal["on_robot", "on_environment"] = "on_robot"
    bias: tuple[float, float, float, float, float, float] = (0.0,) * 6
    tool: ToolLoad = ToolLoad()
    pull_limit: float = pydantic.Field(2.0, gt=0, description="[N]")
    pull_time: float = pydantic.Field(0.02, gt=0, description="[s]")


class SensingOptions(StrictModel):
    """How the controller obtains x, Ḟ and F̄.

    ``position``: ``estimated_fk`` computes x = FK(q) with the controller's estimated model
    (a real arm; default), ``measured`` uses an external measurement of the frame.
    ``force_rate``: ``model`` uses Ḟ = K̂ ẋ (default), ``filtered_derivative`` differentiates
    the measured force through a first-order low-pass filter of cut-off
    ``force_rate_cutoff`` [Hz]. ``force_noise_std`` adds seeded white noise to the
    measured force [N] (the simulator applies it; the controller only sees the result).
    ``force_sensor`` (none by default: ``measured_wrench`` is then the force the tool exerts
    on the environment, world axes) describes the sensor whose reading ``compute_torque``
    takes (:class:`ForceSensorOptions`); the simulator produces its readings then.
    """

    position: Literal["estimated_fk", "measured"] = "estimated_fk"
    force_rate: Literal["model", "filtered_derivative"] = "model"
    force_rate_cutoff: float = pydantic.Field(50.0, gt=0, description="[Hz]")
    force_noise_std: float = pydantic.Field(
        0.0, ge=0, description="white noise on each measured force component [N]"
    )
    force_sensor: ForceSensorOptions | None = None
