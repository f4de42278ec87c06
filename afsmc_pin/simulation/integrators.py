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
"""``step(plant, q, v, tau, h, contact=None, first=None) -> (q_next, v_next)``; ``contact`` is
the plant's contact state at (q, v) when the caller already has it, ``first`` q̈ at (q, v, τ)
when the caller has computed it (the plant's friction step)."""


@kernel(inline=True)
def _rk4_fold(
    stage: int,
    h: float,
    q: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    work: np.ndarray,
    q_next: np.ndarray,
    v_next: np.ndarray,
) -> None:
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
    work : rows (Σ w q̇_k, Σ w a_k, q_{k+1}, q̇_{k+1}, ...), shape (≥ 4, n); rows 2 and 3
        hold (q_k, q̇_k) on entry for stage > 0.
    q_next, v_next : the step's result after stage 3, written in place, shape (n,).
    """
    for i in range(q.size):
        v_k = v[i] if stage == 0 else work[3, i]
        if stage == 0:
            work[0, i] = v_k
            work[1, i] = a[i]
        elif stage == 3:
            work[0, i] += v_k
            work[1, i] += a[i]
        else:
            work[0, i] += 2.0 * v_k
            work[1, i] += 2.0 * a[i]
        if stage < 3:
            c = 0.5 * h if stage < 2 else h
            work[2, i] = q[i] + c * v_k
            work[3, i] = v[i] + c * a[i]
        else:
            q_next[i] = q[i] + h / 6.0 * work[0, i]
            v_next[i] = v[i] + h / 6.0 * work[1, i]


@kernel
def rk4_first_stage(h: float, q: np.ndarray, v: np.ndarray, a: np.ndarray, work: np.ndarray):
    """Stage 1 of :func:`_rk4_fold`; keeps (q, q̇) in rows 4 and 5 of ``work`` for the others.

    ``work`` : shape (6, n) (see :data:`RK4_WORK_ROWS`).
    """
    for i in range(q.size):
        work[4, i] = q[i]
        work[5, i] = v[i]
    _rk4_fold(0, h, q, v, a, work, q, v)


@kernel
def rk4_stage(stage: int, h: float, a: np.ndarray, work: np.ndarray):
    """Stage 2 or 3 (``stage`` 1 or 2) of :func:`_rk4_fold`, (q, q̇) from rows 4, 5 of ``work``."""
    _rk4_fold(stage, h, work[4], work[5], a, work, a, a)


@kernel
def rk4_last_stage(
    h: float, a: np.ndarray, work: np.ndarray, q_next: np.ndarray, v_next: np.ndarray
):
    """Stage 4 of :func:`_rk4_fold`: the step's (q, q̇) into ``q_next``, ``v_next``."""
    _rk4_fold(3, h, work[4], work[5], a, work, q_next, v_next)


#: rows of an RK4 work buffer: Σ w q̇_k, Σ w a_k, q_k, q̇_k, q, q̇ (see :func:`_rk4_fold`)
RK4_WORK_ROWS = 6


def rk4_step(
    plant: PinocchioPlant,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    h: float,
    contact: ContactState | None = None,
    first: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Classical 4th-order Runge-Kutta step of (q, q̇) over ``h`` [s] (see :func:`_rk4_fold`).

    The contact force is re-evaluated at every stage. The stages work in the plant's
    ``integration_work`` (shape (:data:`RK4_WORK_ROWS`, n)); the result is two fresh arrays.
    ``first``, if given, is the first stage's q̈ at (q, q̇, τ).
    """
    work = plant.integration_work
    q_stage, v_stage = plant.integration_stage
    acceleration = plant.stage_acceleration
    if first is None:
        first = (
            acceleration(q, v, tau) if contact is None else plant.acceleration(q, v, tau, contact)
        )
    rk4_first_stage(h, q, v, first, work)
    rk4_stage(1, h, acceleration(q_stage, v_stage, tau), work)
    rk4_stage(2, h, acceleration(q_stage, v_stage, tau), work)
    q_next, v_next = np.empty(q.size), np.empty(q.size)
    rk4_last_stage(h, acceleration(q_stage, v_stage, tau), work, q_next, v_next)
    return q_next, v_next


def semi_implicit_euler_step(
    plant: PinocchioPlant,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    h: float,
    contact: ContactState | None = None,
    first: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Symplectic Euler: q̇ ← q̇ + h q̈(q, q̇), then q ← q + h q̇ (``first``: q̈ if known)."""
    a = plant.acceleration(q, v, tau, contact) if first is None else first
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
