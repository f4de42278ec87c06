"""Shared algebra of every sliding-mode controller: sliding variables of eqs. (13)-(17)."""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.decomposition import Decomposition, decompose
from afsmc_pin.controllers.feedback import measure_feedback
from afsmc_pin.controllers.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.sensing import FilteredDerivative, TaskMeasurement
from afsmc_pin.controllers.sliding_surface import SlidingSurface
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.robot.robot_state import RobotState


class SlidingModeParams(ControllerParams):
    """Parameters shared by the sliding-mode controllers.

    ``lambda`` is λ of eq. (13) [1/s]; left out, it is the bandwidth ω_b, lowered if the
    control period cannot give the inner loop LOOP_SEPARATION times that rate
    (:func:`~afsmc_pin.controllers.model_gains.sliding_mode_rates`). ``singular_threshold``
    and ``max_damping`` set the
    damping of J⁺ near singularities (see :func:`damped_pseudo_inverse`). ``posture_term``
    keeps the null-space term J⁻ s_q of eq. (16) (default); false drops it, leaving the
    self-motion of a redundant arm (n > m) uncontrolled (to show that the term matters).
    """

    lam: float | None = pydantic.Field(None, gt=0, alias="lambda", description="λ [1/s]")
    singular_threshold: float = pydantic.Field(0.05, gt=0, description="ε [task units]")
    max_damping: float = pydantic.Field(0.05, ge=0, description="μ at σ_min = 0")
    posture_term: bool = pydantic.Field(True, description="keep J⁻ s_q in eq. (16)")


class SlidingVariable(NamedTuple):
    """Everything computed from one measurement on the way to s (eq. 16).

    Shapes: n joints, m task coordinates, l force directions.
    """

    t: float
    state: RobotState
    decomposition: Decomposition
    K_hat: np.ndarray
    force_direction_world: np.ndarray
    force: np.ndarray
    wrench_world: np.ndarray
    force_rate: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    force_reference: ReferenceSample
    position_reference: ReferenceSample
    posture_reference: ReferenceSample
    force_error: np.ndarray
    force_error_rate: np.ndarray
    position_error: np.ndarray
    position_error_rate: np.ndarray
    posture_error: np.ndarray
    posture_error_rate: np.ndarray
    s_F: np.ndarray
    s_x: np.ndarray
    s_q: np.ndarray
    s: np.ndarray


class SlidingModeController(Controller):
    """Base of AFSMC, SMC and the ideal law: computes s, leaves the law to subclasses.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : λ and the J⁺ damping.
    """

    def __init__(self, context: ControllerContext, params: SlidingModeParams) -> None:
        super().__init__(context)
        params = type(self).with_model_gains(params, context)
        self.params = params
        n, m = self.robot.nq, self.task.m
        lam = float(params.lam)  # derived above when the config leaves it out
        self.force_surface = SlidingSurface(1, lam)
        self.position_surface = SlidingSurface(m, lam)
        self.posture_surface = SlidingSurface(n, lam)
        self._force_rate_filter = FilteredDerivative(
            1, self.period, context.sensing.force_rate_cutoff
        )
        self.last: SlidingVariable | None = None

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """λ left out: the bandwidth, kept LOOP_SEPARATION times below the inner loop."""
        params = super().with_model_gains(params, context)
        if params.lam is not None:
            return params
        rates = sliding_mode_rates(start_model(context), params.bandwidth)
        return params.model_copy(update={"lam": rates.lam})

    # ------------------------------------------------------------------ sliding variables
    def sliding_variable(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> SlidingVariable:
        """Compute s and its parts from one measurement (eqs. 13, 16, 17)."""
        context = self.context
        feedback = measure_feedback(
            self.robot, self.task, context.environment, context.sensing,
            q, v, measured_wrench, measured_task,
        )  # fmt: skip
        state, x, xdot, K_hat, force = (
            feedback.state, feedback.x, feedback.xdot, feedback.K_hat, feedback.force
        )  # fmt: skip
        if context.sensing.force_rate == "model":
            force_rate = K_hat @ xdot  # Ḟ = K̂ ẋ, eq. (8)
        else:
            force_rate = self._force_rate_filter.update(force)
        force_ref, position_ref, posture_ref = self.context.references.sample(t)
        force_error = force - force_ref.value
        force_error_rate = force_rate - force_ref.rate
        position_error = self.task.error(x, position_ref.value)
        position_error_rate = xdot - position_ref.rate
        posture_error = state.q - posture_ref.value
        posture_error_rate = state.v - posture_ref.rate
        # Eq. (13) for η = F, x, q.
        s_F = self.force_surface.evaluate(force_error, force_error_rate)
        s_x = self.position_surface.evaluate(position_error, position_error_rate)
        s_q = self.posture_surface.evaluate(posture_error, posture_error_rate)
        dec = decompose(state.J, K_hat, self.params.singular_threshold, self.params.max_damping)
        # Eq. (16): s = J+ [K+ s_F + K- s_x] + J- s_q
        s = dec.J_plus @ (dec.K_plus @ s_F + dec.K_minus @ s_x)
        if self.params.posture_term:
            s = s + dec.J_minus @ s_q
        return SlidingVariable(
            t, state, dec, K_hat, feedback.force_direction_world, force, feedback.wrench_world,
            force_rate, x, xdot,
            force_ref, position_ref, posture_ref, force_error, force_error_rate,
            position_error, position_error_rate, posture_error, posture_error_rate,
            s_F, s_x, s_q, s,
        )  # fmt: skip

    # ------------------------------------------------------------------ control loop
    def compute_torque(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Sliding variable → control law → adaptation → advance the integrals."""
        sliding = self.sliding_variable(t, q, v, measured_wrench, measured_task)
        tau = self.control_law(sliding)
        self.adapt(sliding)
        self.force_surface.advance(sliding.force_error, self.period)
        self.position_surface.advance(sliding.position_error, self.period)
        self.posture_surface.advance(sliding.posture_error, self.period)
        self.last = sliding
        return tau

    @abstractmethod
    def control_law(self, sliding: SlidingVariable) -> np.ndarray:
        """Joint torques from the sliding variable [N·m], shape (n,)."""

    @abstractmethod
    def adapt(self, sliding: SlidingVariable) -> None:
        """Advance the controller's own states over one period, after the torque is computed."""

    def reset(self) -> None:
        """Zero the sliding-surface integrals and the force-rate filter."""
        self.force_surface.reset()
        self.position_surface.reset()
        self.posture_surface.reset()
        self._force_rate_filter.reset()
        self.last = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Sliding variables and the controller's own x of the last step."""
        if self.last is None:
            return {}
        return {
            "s": self.last.s,
            "s_F": self.last.s_F,
            "s_x": self.last.s_x,
            "s_q": self.last.s_q,
            "x_hat": self.last.x,
        }
