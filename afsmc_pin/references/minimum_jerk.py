"""Minimum-jerk motion: η_d moves rest to rest along s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.

:func:`minimum_jerk_profile` is the normalised profile; :func:`minimum_jerk_through` chains
rest-to-rest segments through waypoints (used by the line and raster paths); the reference
:class:`MinimumJerk` is one segment from ``initial`` to ``final``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.references.ramp import Ramp
from afsmc_pin.references.reference import REFERENCES, ReferenceSample


class Profile(NamedTuple):
    """Normalised minimum-jerk profile s(τ) and its τ-derivatives s′, s″ [-]."""

    value: float
    rate: float
    acceleration: float


def minimum_jerk_profile(tau: float | np.ndarray) -> Profile:
    """s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on [0, 1], 0 before and 1 after; s′ = s″ = 0 at both ends.

    The polynomial is exactly (0, 0, 0) at τ = 0 and (1, 0, 0) at τ = 1, so τ is clipped to
    [0, 1]; ``tau`` may be an array.

    Parameters
    ----------
    tau : normalised time t/T [-].
    """
    tau = np.clip(tau, 0.0, 1.0)
    tau2 = tau * tau
    return Profile(
        tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2),
        30.0 * tau2 * (1.0 - 2.0 * tau + tau2),
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2),
    )


def minimum_jerk_through(
    waypoints: np.ndarray, durations: np.ndarray, t: float | np.ndarray
) -> ReferenceSample:
    """Rest-to-rest minimum-jerk segments through ``waypoints``, at time ``t`` [s].

    Segment i moves from waypoint i to i + 1 in ``durations[i]`` seconds; before t = 0 the
    first waypoint is held, after the last segment the last one.

    Parameters
    ----------
    waypoints : shape (k + 1, d).
    durations : segment durations [s], shape (k,), each > 0.
    t : time since the start of the first segment [s].
    """
    t = np.asarray(t, dtype=float)
    ends = np.cumsum(durations)
    segment = np.minimum(np.searchsorted(ends, t, side="right"), len(durations) - 1)
    duration = durations[segment][..., None]
    profile = minimum_jerk_profile(
        (t[..., None] - (ends[segment][..., None] - duration)) / duration
    )
    step = waypoints[segment + 1] - waypoints[segment]
    value = waypoints[segment] + profile.value * step
    # Held at the first and last waypoint exactly (not w_k + 1·(w_k+1 − w_k)).
    value = np.where(t[..., None] <= 0.0, waypoints[0], value)
    value = np.where(t[..., None] >= ends[-1], waypoints[-1], value)
    return ReferenceSample(
        value,
        profile.rate / duration * step,
        profile.acceleration / duration**2 * step,
    )


@REFERENCES.register("minimum_jerk")
class MinimumJerk(Ramp):
    """Rest-to-rest minimum-jerk move from ``initial`` to ``final``, then hold.

    A :class:`Ramp` (same parameters) whose profile is the minimum-jerk s(τ) instead of a
    straight line: velocity and acceleration are zero at both ends.

    Parameters
    ----------
    initial : value until ``start_time``, shape (d,).
    final : value from ``start_time + duration`` on, shape (d,).
    duration : move duration T [s].
    start_time : move start [s].
    """

    def sample(self, t: float | np.ndarray) -> ReferenceSample:
        """η_d = η0 + s((t − t0)/T)(η1 − η0) and its analytic derivatives."""
        waypoints = np.stack([self.initial, self.final])
        return minimum_jerk_through(waypoints, np.array([self.duration]), t - self.start_time)
