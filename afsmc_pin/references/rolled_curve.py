"""A plane curve rolled onto a surface: the surface curve of the same arc length and turning.

Rolling the tangent plane over the surface without slipping or twisting (Cartan's
development) carries a plane curve c(τ) = (a, b) to the surface curve p(τ) with

    ṗ = E ċ,    ė_i = −(e_i · ṅ) n̂    (E = [e₁ e₂], the tangent frame, parallel-transported),

started at the start point with E = [û ŵ]. Speed is kept (|ṗ| = |ċ|), so arc length along
the surface equals arc length of the plane curve, and so is the geodesic curvature: a
straight line becomes a geodesic (a great circle on a sphere), a circle of radius r a curve
of geodesic curvature 1/r. On a developable surface (plane, cylinder) rolling is the
isometric unrolling itself: the circle is a circle on the unrolled cylinder.

The ODE is integrated by RK4 on a grid of steps of at most :data:`ROLL_STEP`, each point
projected back onto the surface (:meth:`Surface.closest_point`) and E re-orthonormalised in
its tangent plane; between grid points p is the quintic Hermite interpolant of p, ṗ and
p̈ = E c̈ − n̂ (ṗ · ṅ), so value, rate and acceleration are consistent (the rate is the
derivative of the value) and the curve stays on the surface within ≈ 1e-12 m. The grid grows
on demand, in whole chunks from τ = 0, so a sample does not depend on what was asked before.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from afsmc_pin.geometry.surface import Surface
from afsmc_pin.references.reference import ReferenceSample

#: Largest integration step of the rolling ODE [s].
ROLL_STEP = 5e-3
#: Integration steps added at once when a later time is asked for.
CHUNK_STEPS = 1000


class RolledCurve:
    """The surface curve p(τ) of a plane curve rolled from ``origin`` (see the module).

    Parameters
    ----------
    surface : the surface rolled on.
    origin : start point on the surface [m], shape (3,).
    basis : [û ŵ], orthonormal tangent vectors at ``origin`` with ŵ = n̂ × û, shape (3, 2).
    plane_sample : c(τ) [m], ċ, c̈ for τ ≥ 0 [s]: value, rate, acceleration of shape (..., 2)
        for τ of shape (...) (it broadcasts over an array of times).
    duration : τ after which the plane curve rests at its last point [s], None for never.
    """

    def __init__(
        self,
        surface: Surface,
        origin: np.ndarray,
        basis: np.ndarray,
        plane_sample: Callable[..., ReferenceSample],
        duration: float | None = None,
    ) -> None:
        self.surface = surface
        self.plane_sample = plane_sample
        self.duration = None if duration is None else float(duration)
        if self.duration is None:
            self.step = ROLL_STEP
        else:
            self.step = self.duration / max(int(np.ceil(self.duration / ROLL_STEP)), 1)
        origin = np.asarray(origin, dtype=float)
        first = self._derivatives_at(plane_sample(0.0), origin, np.asarray(basis, dtype=float))
        self._state = np.concatenate([origin, basis[:, 0], basis[:, 1]])
        #: grid values p, ṗ, p̈ [m, m/s, m/s²], shape (K, 3) each
        self._points, self._rates, self._accelerations = ([part] for part in first)

    @property
    def _grid_end(self) -> float:
        return (len(self._points) - 1) * self.step

    def _derivatives_at(
        self, plane: ReferenceSample, point: np.ndarray, frame: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """p, ṗ = E ċ and p̈ = E c̈ − n̂ (ṗ·ṅ) for a point on the surface, ``plane`` = (·, ċ, c̈)."""
        rate = frame @ plane.rate
        normal = self.surface.normal_rates(point, rate, np.zeros(3))
        acceleration = frame @ plane.acceleration - normal.normal * float(rate @ normal.rate)
        return point, rate, acceleration

    def _flow(self, plane_rate: np.ndarray, state: np.ndarray) -> np.ndarray:
        """d/dτ of (p, e₁, e₂): (E ċ, −(e₁·ṅ) n̂, −(e₂·ṅ) n̂) for the plane rate ċ [m/s]."""
        point, frame = state[:3], state[3:].reshape(2, 3).T
        rate = frame @ plane_rate
        normal = self.surface.normal_rates(point, rate, np.zeros(3))
        turn = -np.outer(frame.T @ normal.rate, normal.normal)
        return np.concatenate([rate, turn.ravel()])

    def _extend(self, tau: float) -> None:
        """Integrate whole chunks until the grid covers ``tau`` (or the curve's duration)."""
        if self.duration is not None:
            tau = min(tau, self.duration)
        while self._grid_end < tau - 1e-12:
            steps = CHUNK_STEPS
            if self.duration is not None:
                steps = min(steps, round((self.duration - self._grid_end) / self.step))
            h, state, start = self.step, self._state, self._grid_end
            steps = max(steps, 1)
            # ċ at every RK4 stage time of the chunk at once: τ_k, τ_k + h/2, τ_k + h.
            half_steps = start + 0.5 * h * np.arange(2 * steps + 1)
            plane = self.plane_sample(half_steps)
            for k in range(steps):
                rate, middle, end = plane.rate[2 * k], plane.rate[2 * k + 1], plane.rate[2 * k + 2]
                k1 = self._flow(rate, state)
                k2 = self._flow(middle, state + 0.5 * h * k1)
                k3 = self._flow(middle, state + 0.5 * h * k2)
                k4 = self._flow(end, state + h * k3)
                state = state + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
                point = self.surface.closest_point(state[:3])
                normal = np.asarray(self.surface.normal_at(point), dtype=float)
                first = state[3:6] - (state[3:6] @ normal) * normal
                first /= np.linalg.norm(first)
                frame = np.stack([first, np.cross(normal, first)], axis=1)
                state = np.concatenate([point, frame[:, 0], frame[:, 1]])
                for column, part in zip(
                    (self._points, self._rates, self._accelerations),
                    self._derivatives_at(
                        ReferenceSample(plane.value[2 * k + 2], end, plane.acceleration[2 * k + 2]),
                        point,
                        frame,
                    ),
                    strict=True,
                ):
                    column.append(part)
            self._state = state

    def sample(self, tau: np.ndarray | float) -> ReferenceSample:
        """p(τ) [m], ṗ [m/s], p̈ [m/s²] for τ [s] (scalar or array): shape (..., 3) each.

        Before τ = 0 the curve rests at its origin; after its duration at its last point.
        """
        tau = np.asarray(tau, dtype=float)
        after_end = np.zeros(tau.shape, dtype=bool)
        if self.duration is not None:
            after_end = tau >= self.duration
        clipped = np.clip(tau, 0.0, self.duration if self.duration is not None else np.inf)
        self._extend(max(float(np.max(clipped, initial=0.0)), self.step))
        points, rates, accelerations = (
            np.asarray(column) for column in (self._points, self._rates, self._accelerations)
        )
        h = self.step
        index = np.minimum((clipped / h).astype(int), len(points) - 2)
        s = (clipped / h - index)[..., None]
        p0, p1 = points[index], points[index + 1]
        v0, v1 = h * rates[index], h * rates[index + 1]
        a0, a1 = h * h * accelerations[index], h * h * accelerations[index + 1]
        # Quintic Hermite p(s) = Σ c_j s^j matching p, h ṗ, h² p̈ at s = 0 and 1.
        c2 = 0.5 * a0
        gap = p1 - p0 - v0 - c2
        slope = v1 - v0 - 2.0 * c2
        bend = a1 - 2.0 * c2
        c3 = 10.0 * gap - 4.0 * slope + 0.5 * bend
        c4 = -15.0 * gap + 7.0 * slope - bend
        c5 = 6.0 * gap - 3.0 * slope + 0.5 * bend
        value = p0 + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        rate = (v0 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h
        acceleration = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h)
        resting = ((tau <= 0.0) | after_end)[..., None]
        return ReferenceSample(
            value,
            np.where(resting, 0.0, rate),
            np.where(resting, 0.0, acceleration),
        )
