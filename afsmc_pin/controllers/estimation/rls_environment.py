"""Recursive least squares on force vs. penetration; the normal from the force direction."""

from __future__ import annotations

import math

import numpy as np
import pydantic

from afsmc_pin.controllers.estimation.online_estimator import (
    ESTIMATORS,
    EnvironmentPrior,
    OnlineEstimator,
)
from afsmc_pin.controllers.measurement.sensing import FilteredDerivative
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.validation import StrictModel


@ESTIMATORS.register("rls")
class RLSEnvironment(OnlineEstimator):
    """k̂ and the surface offset by RLS with forgetting; n̂ from the friction-free force.

    **Stiffness and surface position.** Along the estimated inward normal −n̂, the
    penetration from the estimated plane through p_ref is δ = −(p − p_ref) · n̂, p_ref
    sliding along that plane with the contact point (:meth:`_follow`). The model
    F = k δ + b (F = d̂ · F̄ the measured normal force) has the regressor φ = [δ, 1] and
    θ = [k, b]; the true surface lies at depth δ_0 = −b/k, i.e. at p_ref − δ_0 n̂.
    RLS with forgetting factor λ:

        K = P φ / (λ + φᵀ P φ),  θ ← θ + K (F − φᵀ θ),  P ← (P − K φᵀ P) / λ,

    with P bounded by its initial value (no wind-up) and k̂ clipped to its bounds; an
    update that would make θ or P non-finite restarts P at its prior instead. At
    contact onset (the first F > ``contact_force``) b is set so that the surface lies
    where the prior k̂ puts zero force. **Excitation guard:** a sample updates the fit only
    if its penetration differs from that of the last accepted sample by at least
    ``excitation_force`` / k̂ — while the force (and the penetration) barely change, or
    only the force noise moves, the estimate is frozen.

    **Change test** (``detect_change``). The innovation r = F − φᵀθ of every contact sample
    is compared with what the fit expects, σ_F (1 + φᵀPφ)^½ (σ_F = ``force_std``): a
    sample with |r| above ``change_sigma`` times that *and* above ``change_fraction`` |F|
    (model error such as contact damping is not a change) is held out; ``change_samples``
    such samples in a row are a change of the environment (fewer in a row are outliers and
    are dropped). A force step at an unmoved penetration is either a new material (k) or a
    moved surface (b), and one sample cannot tell which: on a change the old data are
    forgotten in both (P restarted to its prior P0), and the sample that confirmed it
    updates the fit, which splits the step between k and b by their prior variances. The
    transient that follows (the controller answers the step, the penetration moves) then
    separates them within a few samples: with clean data two accepted samples at different
    depths give k and b to within the prior's weight (0.5 % for the paper's ×5 step), washed
    out by the samples after them. At one steady operating point k and b cannot be separated:
    the guard keeps the fit frozen there, at what the transient taught it. (Restarting only
    the k direction, a new material at the same surface, reads a moved surface as a change
    of k: k̂ then runs to its bound while the penetration moves.)

    **Normal.** In contact, the component of the measured force along the sliding
    velocity (friction acts along it) is removed: v_t = v − δ̇ (−n̂) with the penetration
    rate δ̇ = Ḟ/k̂ taken from the measured force (low-passed at ``rate_cutoff``), so that a
    wrong n̂ does not tilt v_t (its error enters only through the small δ̇), and
    F̄_⊥ = F̄ − (F̄·v̂_t) v̂_t for |v_t| ≥ ``sliding_speed``, frozen while the point presses
    in faster than it slides (|δ̇| > ``max_pressing`` |v_t|: then v_t is uncertain);
    n̂_meas = −F̄_⊥/|F̄_⊥| is
    low-passed (cut-off ``normal_cutoff``) and n̂ turns by at most ``normal_rate`` per
    second. While n̂ turns faster than ``turning_freeze`` × ``normal_rate`` the fit is
    frozen. Off by default (``normal: false``): while the point slides fast, a normal error
    ε tilts the penetration increments by ε·|v_t|, which the stiffness fit then sees.

    Parameters
    ----------
    prior : the initial k̂, surface and period.
    params : see :class:`RLSEnvironment.Params`.
    """

    class Params(StrictModel):
        """RLS environment estimator parameters."""

        stiffness: bool = pydantic.Field(True, description="estimate k")
        surface_position: bool = pydantic.Field(True, description="estimate the offset b")
        normal: bool = pydantic.Field(False, description="estimate the normal")
        forgetting: float = pydantic.Field(0.95, gt=0.5, le=1.0, description="λ per update")
        stiffness_min: float | None = pydantic.Field(
            None, gt=0, allow_inf_nan=False, description="[N/m]; default prior k̂ / 10"
        )
        stiffness_max: float | None = pydantic.Field(
            None, gt=0, allow_inf_nan=False, description="[N/m]; default 10 × prior k̂"
        )
        stiffness_std: float | None = pydantic.Field(
            None, gt=0, allow_inf_nan=False, description="prior std of k [N/m]; default k̂"
        )
        position_std: float = pydantic.Field(
            5e-3, gt=0, allow_inf_nan=False, description="prior std of the surface [m]"
        )
        force_std: float = pydantic.Field(
            0.1, gt=0, allow_inf_nan=False, description="force measurement std [N]"
        )
        contact_force: float = pydantic.Field(
            0.5, gt=0, allow_inf_nan=False, description="contact detection threshold [N]"
        )
        excitation_force: float = pydantic.Field(
            0.05, gt=0, allow_inf_nan=False, description="PE guard: min change of k̂δ [N]"
        )
        normal_cutoff: float = pydantic.Field(
            5.0, gt=0, allow_inf_nan=False, description="low-pass cut-off of n̂ [Hz]"
        )
        normal_rate: float = pydantic.Field(
            1.0, gt=0, allow_inf_nan=False, description="max turn rate of n̂ [rad/s]"
        )
        sliding_speed: float = pydantic.Field(
            1e-4, gt=0, allow_inf_nan=False, description="friction removal above [m/s]"
        )
        turning_freeze: float = pydantic.Field(
            0.1, gt=0, le=1, description="no k̂ update while n̂ turns faster than this × rate"
        )
        max_pressing: float = pydantic.Field(
            0.2, gt=0, allow_inf_nan=False, description="n̂ frozen while |δ̇| > this × |v_t|"
        )
        rate_cutoff: float = pydantic.Field(
            20.0, gt=0, allow_inf_nan=False, description="low-pass of Ḟ for δ̇ = Ḟ/k̂ [Hz]"
        )
        detect_change: bool = pydantic.Field(True, description="innovation test for a new k")
        change_sigma: float = pydantic.Field(
            5.0, gt=0, allow_inf_nan=False, description="change: |r| > this × expected std"
        )
        change_fraction: float = pydantic.Field(
            0.02, ge=0, allow_inf_nan=False, description="change: and |r| > this × |F|"
        )
        change_samples: int = pydantic.Field(
            3, ge=1, description="change: this many such samples in a row (fewer: outliers)"
        )
        change_settled: int = pydantic.Field(
            20, ge=0, description="change: only of a fit with this many updates since a restart"
        )

    def __init__(self, prior: EnvironmentPrior, params: Params) -> None:
        self.params = params
        k0 = float(prior.stiffness)
        self.stiffness_min = params.stiffness_min or k0 / 10.0
        self.stiffness_max = params.stiffness_max or k0 * 10.0
        if not self.stiffness_min < self.stiffness_max:
            raise ConfigError(
                "estimates.online.stiffness_min",
                f"{self.stiffness_min} N/m must be < stiffness_max = {self.stiffness_max} N/m",
            )
        std_k = params.stiffness_std or k0
        # A parameter that is not estimated has no prior variance: RLS leaves it alone.
        variances = [
            std_k**2 * params.stiffness,
            (k0 * params.position_std) ** 2 * params.surface_position,
        ]
        self.P0 = np.diag(variances) / params.force_std**2
        time_constant = 1.0 / (2.0 * np.pi * params.normal_cutoff)
        self.normal_gain = prior.period / (time_constant + prior.period)
        self.max_turn = params.normal_rate * prior.period
        super().__init__(prior)

    def reset(self) -> None:
        """Back to the prior (k̂ clipped to its bounds): no contact seen, P = P0."""
        super().reset()
        self.stiffness = float(np.clip(self.stiffness, self.stiffness_min, self.stiffness_max))
        self.reference_point = np.array(self.prior.surface_point, dtype=float)
        self.theta = np.array([self.stiffness, 0.0])
        self.P = self.P0.copy()
        self.touched = False
        self.turn = 0.0  # angle of the last normal update [rad]
        self._force_rate = FilteredDerivative(1, self.prior.period, self.params.rate_cutoff)
        self.last_penetration = 0.0  # of the last accepted sample [m]
        self.suspect = 0  # samples in a row that failed the change test
        #: restarts of the fit (changes, and refits of a fit that had not settled)
        self.restarts = 0
        self.since_restart = 0  # accepted updates since contact onset or the last restart
        #: accepted RLS updates so far
        self.updates = 0

    @property
    def estimates_normal(self) -> bool:
        """The ``normal`` parameter."""
        return self.params.normal

    def penetration(self, position_world: np.ndarray) -> float:
        """δ = −(p − p_ref) · n̂ from the estimated plane through p_ref [m]."""
        return -float((position_world - self.reference_point) @ self.normal)

    def _follow(self, position_world: np.ndarray, delta: float) -> None:
        """Slide p_ref along the estimated plane to the foot of ``position_world``.

        The plane stays the same, but a later change of n̂ turns it about a point next to
        the contact instead of about the first contact point: sliding far along the
        surface does not turn a small normal error into a large penetration error.
        """
        self.reference_point = position_world + delta * self.normal

    def update(
        self, position_world: np.ndarray, velocity_world: np.ndarray, wrench_world: np.ndarray
    ) -> None:
        """One step: normal, then the fit of F = k δ + b (see the class docstring)."""
        params = self.params
        magnitude = float(np.linalg.norm(wrench_world))
        if magnitude < params.contact_force:
            self.suspect = 0
            return
        if params.normal:
            self._update_normal(velocity_world, wrench_world)
        force = -float(wrench_world @ self.normal)  # along the inward normal −n̂
        delta = self.penetration(position_world)
        self._follow(position_world, delta)
        if not self.touched:
            self.touched = True
            if params.surface_position:
                # Contact onset: the surface is where the prior k̂ gives zero force.
                self.theta[1] = force - self.theta[0] * delta
            self.last_penetration = delta
            self._publish()
            return
        if self.turn > params.turning_freeze * self.max_turn:
            return  # the normal is still turning: δ is not yet measured along the right axis
        if params.detect_change and self._suspicious(delta, force):
            self.suspect += 1
            if self.suspect < params.change_samples:
                return  # held out: an outlier, or the first samples of a change
            self._restart(force - (self.theta[0] * delta + self.theta[1]))
        elif abs(delta - self.last_penetration) * self.stiffness < params.excitation_force:
            self.suspect = 0
            return  # persistence-of-excitation guard: frozen
        self.suspect = 0
        self.last_penetration = delta
        self._rls(np.array([delta, 1.0]), force)
        self._publish()

    def _suspicious(self, delta: float, force: float) -> bool:
        """Whether the innovation r = F − φᵀθ fails the change test (class docstring)."""
        params, P = self.params, self.P
        k, b = self.theta
        residual = abs(force - (k * delta + b))
        spread = P[0, 0] * delta * delta + 2.0 * P[0, 1] * delta + P[1, 1]  # φᵀPφ
        expected = params.force_std * math.sqrt(1.0 + max(float(spread), 0.0))
        return residual > params.change_sigma * expected and residual > (
            params.change_fraction * abs(force)
        )

    def _restart(self, innovation: float) -> None:
        """A new material or a moved surface: forget the old data in both, P = P0.

        It is a change (:attr:`changes`, :attr:`change_force_step` = the innovation [N])
        if the fit it ends had settled: at least ``change_settled`` accepted updates since
        contact onset or the last restart. A fit that had not (a contact transient, where
        MuJoCo's soft contact or damping puts force off the static law) is restarted the
        same way, counted in :attr:`restarts` only.
        """
        self.P = self.P0.copy()
        self.restarts += 1
        if self.since_restart >= self.params.change_settled:
            self.changes += 1
            self.change_force_step = float(innovation)
        self.since_restart = 0

    def _rls(self, phi: np.ndarray, force: float) -> None:
        params = self.params
        P_phi = self.P @ phi
        denominator = params.forgetting + phi @ P_phi
        if not (np.isfinite(denominator) and denominator > 0.0):
            self.P = self.P0.copy()  # lost positive definiteness: restart the covariance
            return
        gain = P_phi / denominator
        theta = self.theta + gain * (force - phi @ self.theta)
        P = (self.P - np.outer(gain, P_phi)) / params.forgetting
        if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(P))):
            self.P = self.P0.copy()
            return
        # Bound the covariance by its prior (no wind-up under forgetting).
        prior = np.diag(self.P0)
        ratio = np.divide(np.diag(P), prior, out=np.zeros(2), where=prior > 0)
        self.P = 0.5 * (P + P.T) / max(1.0, float(np.max(ratio)))
        theta[0] = float(np.clip(theta[0], self.stiffness_min, self.stiffness_max))
        self.theta = theta
        self.updates += 1
        self.since_restart += 1

    def _update_normal(self, velocity_world: np.ndarray, wrench_world: np.ndarray) -> None:
        params = self.params
        wrench = np.asarray(wrench_world, dtype=float)
        # δ̇ from the measured force (δ̇ = Ḟ/k̂): independent of the normal estimate.
        normal_force = -float(wrench @ self.normal)
        penetration_rate = self._force_rate.update(np.array([normal_force]))[0] / self.stiffness
        tangential = velocity_world + penetration_rate * self.normal  # v_t = v − δ̇ (−n̂)
        speed = float(np.linalg.norm(tangential))
        if speed >= params.sliding_speed:
            if abs(penetration_rate) > params.max_pressing * speed:
                return  # pressing in faster than sliding: v_t is uncertain, frozen
            sliding = tangential / speed
            wrench = wrench - (wrench @ sliding) * sliding  # friction acts along v_t
        norm = float(np.linalg.norm(wrench))
        if norm < params.contact_force:
            return
        measured = -wrench / norm
        target = self.normal + self.normal_gain * (measured - self.normal)
        target /= np.linalg.norm(target)
        angle = float(np.arccos(np.clip(target @ self.normal, -1.0, 1.0)))
        if angle > self.max_turn:
            # Turn by the bounded angle in the plane of the old and the new normal.
            axis = target - (target @ self.normal) * self.normal
            axis /= np.linalg.norm(axis)
            target = np.cos(self.max_turn) * self.normal + np.sin(self.max_turn) * axis
        new = target / np.linalg.norm(target)
        self.turn = float(np.arccos(np.clip(new @ self.normal, -1.0, 1.0)))
        self.normal = new

    def _publish(self) -> None:
        """k̂ and the surface point from θ."""
        k, b = self.theta
        self.stiffness = float(k)
        self.surface_point = self.reference_point + (b / k) * self.normal
