"""Sliding surface of eq. (13): s_η = η̃̇ + 2λη̃ + λ² I_η, with I_η the integral state.

The paper's I_η is ∫η̃. A sliding-mode controller integrates, in place of the whole error,
the part of it that its sliding vector can act on (d/dt I_η = P_η η̃, :func:`advance_integral`
with the integrand P_η η̃): the reference acceleration then uses the same integrand,
η̈_r = η̈_d − 2λη̃̇ − λ² P_η η̃, so that it stays the exact time derivative of
η̇_r = η̇_d − 2λη̃ − λ² I_η. Why and which P_η: ``docs/theory/integral_states.md`` and
:func:`~afsmc_pin.controllers.sliding_mode.sliding_mode_controller.sliding_variable_into`.
"""

from __future__ import annotations

import numpy as np

from afsmc_pin.compiled import kernel


@kernel(inline=True)
def sliding_surface(error, error_rate, error_integral, lam, out):
    """Eq. (13) into ``out``: s_η = η̃̇ + 2λη̃ + λ² I_η (``error_integral`` is I_η)."""
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = error_rate[i] + two_lam * error[i] + lam_squared * error_integral[i]


@kernel(inline=True)
def reference_rate_into(rate_desired, error, error_integral, lam, out):
    """Eq. (17) into ``out``: η̇_r = η̇_d − 2λη̃ − λ² I_η, so that s_η = η̇ − η̇_r."""
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = rate_desired[i] - two_lam * error[i] - lam_squared * error_integral[i]


@kernel(inline=True)
def reference_acceleration_into(acceleration_desired, integrand, error_rate, lam, out):
    """The time derivative of eq. (17) into ``out``: η̈_r = η̈_d − 2λη̃̇ − λ² İ_η.

    ``integrand`` is İ_η, what :func:`advance_integral` integrates (η̃, or its part that acts).
    """
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = acceleration_desired[i] - two_lam * error_rate[i] - lam_squared * integrand[i]


@kernel(inline=True)
def advance_integral(error_integral, integrand, dt):
    """I_η ← I_η + İ_η dt in place (explicit Euler over one control period ``dt`` [s])."""
    for i in range(error_integral.size):
        error_integral[i] = error_integral[i] + integrand[i] * dt


class SlidingSurface:
    """Sliding variable of one quantity η (force F, task position x or posture q).

    The integral state I_η is the controller's, advanced by explicit Euler at the control
    rate with an integrand İ_η: the error η̃ itself (the paper's ∫η̃), or the part of it the
    controller's sliding vector acts on (module docstring).

    Parameters
    ----------
    size : dimension of η.
    lam : λ > 0 [1/s].
    error_integral : the array that holds I_η (a controller's shared buffer), or None for a
        new one.
    """

    def __init__(self, size: int, lam: float, error_integral: np.ndarray | None = None) -> None:
        if not lam > 0:
            raise ValueError(f"lambda must be > 0, got {lam}")
        self.size = int(size)
        self.lam = float(lam)
        self._error_integral = np.zeros(self.size) if error_integral is None else error_integral

    @property
    def error_integral(self) -> np.ndarray:
        """I_η, the surface's state (a view of its controller's integrals, if it has one)."""
        return self._error_integral

    @error_integral.setter
    def error_integral(self, value: np.ndarray) -> None:
        """Set I_η in place (the controller's kernels read the same array)."""
        self._error_integral[:] = value

    def reset(self) -> None:
        """Zero the error integral."""
        self.error_integral[:] = 0.0

    def evaluate(self, error: np.ndarray, error_rate: np.ndarray) -> np.ndarray:
        """Eq. (13): s_η = η̃̇ + 2λη̃ + λ² I_η with the current integral."""
        out = np.empty(self.size)
        sliding_surface(
            np.asarray(error, dtype=float), np.asarray(error_rate, dtype=float),
            self.error_integral, self.lam, out,
        )  # fmt: skip
        return out

    def reference_rate(self, rate_desired: np.ndarray, error: np.ndarray) -> np.ndarray:
        """η̇_r = η̇_d − 2λη̃ − λ² I_η, so that s_η = η̇ − η̇_r (eq. 17)."""
        out = np.empty(self.size)
        reference_rate_into(
            np.asarray(rate_desired, dtype=float), np.asarray(error, dtype=float),
            self.error_integral, self.lam, out,
        )  # fmt: skip
        return out

    def reference_acceleration(
        self, acceleration_desired: np.ndarray, integrand: np.ndarray, error_rate: np.ndarray
    ) -> np.ndarray:
        """η̈_r = η̈_d − 2λη̃̇ − λ² İ_η, the time derivative of :meth:`reference_rate`.

        ``integrand`` is İ_η, what :meth:`advance` integrates.
        """
        out = np.empty(self.size)
        reference_acceleration_into(
            np.asarray(acceleration_desired, dtype=float), np.asarray(integrand, dtype=float),
            np.asarray(error_rate, dtype=float), self.lam, out,
        )  # fmt: skip
        return out

    def advance(self, integrand: np.ndarray, dt: float) -> None:
        """I_η ← I_η + İ_η dt (explicit Euler over one control period ``dt`` [s]), in place.

        ``integrand`` is İ_η: the error η̃ (the paper's ∫η̃) or the part of it that acts.
        """
        advance_integral(self.error_integral, np.asarray(integrand, dtype=float), float(dt))
