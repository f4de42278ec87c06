"""The coordinates σ = Tᵀ s a sliding-mode law acts in: per joint, or per inertia coordinate.

Every sliding-mode law of the family has a velocity-loop part that acts on s per
coordinate: AFSMC's robust term K_P s + K_I ∫s (eq. 43), the ideal law's K_D s (eq. 22),
SMC's K_D s + K_p φ(s) (eq. 25). Per joint (T = I, ``coordinates: joints``, the paper's),
the damping of s in joint space is diag(K); where two joint axes nearly align that leaves
a coupled mode far slower than the others (``docs/theory/aligned_axes.md``). Acting per
coordinate of

    σ = Tᵀ s,    τ_robust = −T u(σ),    T = M̂₀^{1/2} diag(m_j)^{-1/2}

(``coordinates: inertia``; M̂₀ = M̂(q0), m_j = 1/(M̂₀⁻¹)_jj,
:func:`~afsmc_pin.controllers.gains.model_gains.inertia_coordinates`), a gain κ m_j per
coordinate damps s with T diag(κ m_j) Tᵀ = κ M̂₀: every mode of the velocity loop at κ.
The kinetic energy is ½ sᵀM̂₀s = ½ Σ m_j σ_j², sᵀ T u = σᵀ u, and a torque error Δ meets
coordinate j as (T⁻¹ Δ)_j: each law's Lyapunov argument (Theorem 1, eq. 24, eq. 27) holds
per coordinate of σ with T⁻¹Δ in place of Δ.

One choice for every law: ``coordinates`` left out is ``inertia`` where the law derives
its velocity-loop gain from the model (AFSMC's K_P0, the ideal law's and SMC's K_D) and
``joints`` where the config gives it, so the paper's configs (which give their gains) keep
the per-joint law and their results bit for bit.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import ControllerContext
from afsmc_pin.controllers.gains.model_gains import inertia_coordinates, start_model
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.workspace import copy_vector

#: The coordinates σ = Tᵀ s a law can act on (module docstring).
COORDINATES = ("joints", "inertia")


class CoordinateBuffers(NamedTuple):
    """σ = Tᵀ s, the law's output per coordinate u, and T: a part of a law's workspace."""

    sigma: Any = "n"
    u: Any = "n"
    T: Any = ("n", "n")


def law_coordinates_for(coordinates: str | None, gain_derived: bool) -> str:
    """The coordinates a law runs in: as given, else ``inertia`` if its gain is derived.

    Parameters
    ----------
    coordinates : ``controller.coordinates`` (None: left out).
    gain_derived : whether the law's velocity-loop gain is left out of the config (and
        derived from the model at q0).
    """
    if coordinates is not None:
        return coordinates
    return "inertia" if gain_derived else "joints"


def coordinate_matrix(coordinates: str | None, context: ControllerContext) -> np.ndarray:
    """T of σ = Tᵀ s [-], (n, n): the inertia coordinates at q0, or I for ``joints`` (None)."""
    if coordinates == "inertia":
        return inertia_coordinates(start_model(context))
    return np.eye(context.robot.nq)


def joint_damping(T: np.ndarray, gain: np.ndarray) -> np.ndarray:
    """T diag(gain) Tᵀ: a per-coordinate gain on σ as a damping of s in joint space, (n, n)."""
    return T @ np.diag(gain) @ T.T


@kernel(inline=True)
def law_coordinates(s, T, coupled, sigma):
    """σ = Tᵀ s into ``sigma`` (module docstring); σ = s where not ``coupled``."""
    if coupled == 0.0:
        copy_vector(sigma, s)
        return
    for j in range(s.size):
        total = 0.0
        for k in range(s.size):
            total += T[k, j] * s[k]
        sigma[j] = total


@kernel(inline=True)
def add_joint_torque(T, u, tau):
    """τ += T u: a law's output per coordinate of σ as joint torques (module docstring)."""
    matvec_add(T, u, tau)
