"""Fixed-step integrators of the plant with the torque held constant over the step."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.simulation.plant import ContactState

if TYPE_CHECKING:
    from afsmc_pin.simulation.pinocchio_plant import PinocchioPlant

Integrator = Callable[..., tuple[np.ndarray, np.ndarray]]
"""``step(plant, q, v, tau, h, contact=None) -> (q_next, v_next)``; ``contact`` is the plant's
contact state at (q, v) when the caller already has it."""


def rk4_step(
    plant: PinocchioPlant,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    h: float,
    contact: ContactState | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Classical 4th-order Runge-Kutta step of (q, q̇) over ``h`` [s].

    The contact force is re-evaluated at every stage.
    """
    a1 = plant.acceleration(q, v, tau, contact)
    q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
    a2 = plant.acceleration(q2, v2, tau)
    q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
    a3 = plant.acceleration(q3, v3, tau)
    q4, v4 = q + h * v3, v + h * a3
    a4 = plant.acceleration(q4, v4, tau)
    q_next = q + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
    v_next = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_next, v_next


def semi_implicit_euler_step(
    plant: PinocchioPlant,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    h: float,
    contact: ContactState | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Symplectic Euler: q̇ ← q̇ + h q̈(q, q̇), then q ← q + h q̇."""
    a = plant.acceleration(q, v, tau, contact)
    v_next = v + h * a
    return q + h * v_next, v_next


INTEGRATORS: dict[str, Integrator] = {
    "rk4": rk4_step,
    "semi_implicit_euler": semi_implicit_euler_step,
}


def get_integrator(name: str) -> Integrator:
    """The integrator registered under ``name``."""
    if name not in INTEGRATORS:
        raise ConfigError(
            "simulation.integrator",
            f"unknown integrator '{name}' (known: {', '.join(INTEGRATORS)})",
        )
    return INTEGRATORS[name]
