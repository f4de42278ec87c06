"""Sliding surface of eq. (13): s_η = (d/dt + λ)² ∫η̃ = η̃̇ + 2λη̃ + λ²∫η̃."""

from __future__ import annotations

import numpy as np

from afsmc_pin.compiled import kernel


@kernel(inline=True)
def sliding_surface(error, error_rate, error_integral, lam, out):
    """Eq. (13) into ``out``: s_η = η̃̇ + 2λη̃ + λ²∫η̃."""
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = error_rate[i] + two_lam * error[i] + lam_squared * error_integral[i]


@kernel(inline=True)
def reference_rate_into(rate_desired, error, error_integral, lam, out):
    """Eq. (17) into ``out``: η̇_r = η̇_d − 2λη̃ − λ²∫η̃, so that s_η = η̇ − η̇_r."""
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = rate_desired[i] - two_lam * error[i] - lam_squared * error_integral[i]


@kernel(inline=True)
def reference_acceleration_into(acceleration_desired, error, error_rate, lam, out):
    """The time derivative of eq. (17) into ``out``: η̈_r = η̈_d − 2λη̃̇ − λ²η̃."""
    two_lam, lam_squared = 2.0 * lam, lam**2
    for i in range(out.size):
        out[i] = acceleration_desired[i] - two_lam * error_rate[i] - lam_squared * error[i]


@kernel(inline=True)
def advance_integral(error_integral, error, dt):
    """∫η̃ ← ∫η̃ + η̃ dt in place (explicit Euler over one control period ``dt`` [s])."""
    for i in range(error_integral.size):
        error_integral[i] = error_integral[i] + error[i] * dt


class SlidingSurface:
    """Sliding variable of one quantity η (force F, task position x or posture q).

    The integral ∫η̃ is the controller's state, advanced by explicit Euler at the control rate.

    Parameters
    ----------
    size : dimension of η.
    lam : λ > 0 [1/s].
    error_integral : the array that holds ∫η̃ (a controller's shared buffer), or None for a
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
        """∫η̃, the surface's state (a view of its controller's integrals, if it has one)."""
        return self._error_integral

    @error_integral.setter
    def error_integral(self, value: np.ndarray) -> None:
        """Set ∫η̃ in place (the controller's kernels read the same array)."""
        self._error_integral[:] = value

    def reset(self) -> None:
        """Zero the error integral."""
        self.error_integral[:] = 0.0

    def evaluate(self, error: np.ndarray, error_rate: np.ndarray) -> np.ndarray:
        """Eq. (13): s_η = η̃̇ + 2λη̃ + λ²∫η̃ with the current integral."""
        out = np.empty(self.size)
        sliding_surface(
            np.asarray(error, dtype=float), np.asarray(error_rate, dtype=float),
            self.error_integral, self.lam, out,
        )  # fmt: skip
        return out

    def reference_rate(self, rate_desired: np.ndarray, error: np.ndarray) -> np.ndarray:
        """η̇_r = η̇_d − 2λη̃ − λ²∫η̃, so that s_η = η̇ − η̇_r (eq. 17)."""
        out = np.empty(self.size)
        reference_rate_into(
            np.asarray(rate_desired, dtype=float), np.asarray(error, dtype=float),
            self.error_integral, self.lam, out,
        )  # fmt: skip
        return out

    def reference_acceleration(
        self, acceleration_desired: np.ndarray, error: np.ndarray, error_rate: np.ndarray
    ) -> np.ndarray:
        """η̈_r = η̈_d − 2λη̃̇ − λ²η̃, the time derivative of :meth:`reference_rate`."""
        out = np.empty(self.size)
        reference_acceleration_into(
            np.asarray(acceleration_desired, dtype=float), np.asarray(error, dtype=float),
            np.asarray(error_rate, dtype=float), self.lam, out,
        )  # fmt: skip
        return out

    def advance(self, error: np.ndarray, dt: float) -> None:
        """∫η̃ ← ∫η̃ + η̃ dt (explicit Euler over one control period ``dt`` [s]), in place."""
        advance_integral(self.error_integral, np.asarray(error, dtype=float), float(dt))
