"""Fixed-step integrators of the plant with the torque held constant over the step."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.simulation.plant import ContactState

if TYPE_CHECKING:
    from afsmc_pin.simulation.pinocchio_plant import PinocchioPlant

Integrator = Callable[..., tuple[np.ndarray, np.ndarray]]
"""``step(plant, q, v, tau, h, contact=None) -> (q_next, v_next)``; ``contact`` is the plant's
contact state at (q, v) when the caller already has it."""


@kernel
def rk4_stage(stage: int, h: float, q: np.ndarray, v: np.ndarray, a: np.ndarray, work: np.ndarray):
    """Fold RK4 stage ``stage`` (0..3) of (q, q̇) into the step, in place in ``work``.

    Stage k has the state (q_k, q̇_k) and the derivative (q̇_k, a_k = q̈(q_k, q̇_k)); with
    (q_1, q̇_1) = (q, q̇), the next stage state is (q + c q̇_k, q̇ + c a_k), c = h/2, h/2, h, and
    after the last stage (q, q̇) + h/6 Σ w_k (q̇_k, a_k), w = 1, 2, 2, 1: the classical RK4.

    Parameters
    ----------
    stage : k − 1, 0 to 3.
    h : step [s].
    q, v : state at the start of the step [rad], [rad/s], shape (n,).
    a : a_k [rad/s^2], shape (n,).
    work : rows (q_next, q̇_next, Σ w q̇_k, Σ w a_k, q_{k+1}, q̇_{k+1}), shape (6, n); rows 4
        and 5 hold (q_k, q̇_k) on entry for stage > 0, rows 0 and 1 the result after stage 3.
    """
    for i in range(q.size):
        v_k = v[i] if stage == 0 else work[5, i]
        if stage == 0:
            work[2, i] = v_k
            work[3, i] = a[i]
        elif stage == 3:
            work[2, i] += v_k
            work[3, i] += a[i]
        else:
            work[2, i] += 2.0 * v_k
            work[3, i] += 2.0 * a[i]
        if stage < 3:
            c = 0.5 * h if stage < 2 else h
            work[4, i] = q[i] + c * v_k
            work[5, i] = v[i] + c * a[i]
        else:
            work[0, i] = q[i] + h / 6.0 * work[2, i]
            work[1, i] = v[i] + h / 6.0 * work[3, i]


def rk4_step(
    plant: PinocchioPlant,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    h: float,
    contact: ContactState | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Classical 4th-order Runge-Kutta step of (q, q̇) over ``h`` [s] (see :func:`rk4_stage`).

    The contact force is re-evaluated at every stage.
    """
    work = np.empty((6, q.size))
    q_stage, v_stage = work[4], work[5]
    rk4_stage(0, h, q, v, plant.acceleration(q, v, tau, contact), work)
    for stage in (1, 2, 3):
        rk4_stage(stage, h, q, v, plant.acceleration(q_stage, v_stage, tau), work)
    return work[0], work[1]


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
