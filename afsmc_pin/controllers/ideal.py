"""The ideal (computed-torque) sliding-mode law of eq. (22), the base of SMC1/SMC2 (eq. 25)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel, layout, matrix_part, vector_part
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.feedback import (
    feedback_parts,
    index_views,
    measure_on_fixed_surface,
    measured_views,
)
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.reference_motion import (
    ReferenceMotion,
    motion_columns,
    motion_of,
    motion_size,
    motion_views,
    reference_motion,
    reference_motion_into,
)
from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.controllers.sliding_mode import (
    LAMBDA,
    SlidingModeController,
    SlidingModeParams,
    SlidingVariable,
    advance_surfaces,
    sliding_mode_workspace,
    sliding_variable_into,
    sliding_views,
)
from afsmc_pin.robot.robot_state import (
    frame_jacobian_rate,
    kinematics_views,
    rate_views,
    state_parts,
)

#: Entries after the five n-vectors of a model-based law's buffer (:func:`law_views`).
PERIOD, SWITCHING, WIDTH = range(3)


@layout
def law_views(law, n):
    """K_D, K_p, ẑ, τ_e, τ (n each) and the settings Δt, switching kind, width w of a buffer.

    One array for the gains and outputs of eqs. (20), (22) and (25) (5n + 3 floats).
    """
    return (
        law[0:n], law[n : 2 * n], law[2 * n : 3 * n], law[3 * n : 4 * n], law[4 * n : 5 * n],
        law[5 * n :],
    )  # fmt: skip


@layout
def law_size(n):
    """Floats of a model-based law's buffer (:func:`law_views`)."""
    return 5 * n + 3


@layout
def ideal_sizes(n, m, l):
    """Floats of the ideal law's own signals (its law buffer, then q̇_r, q̈_r...) and of the rest.

    The rest: the reference motion's matrices (:func:`motion_views`).
    """
    return law_size(n) + motion_size(n, m, l), n * motion_columns(n, m)


@layout
def ideal_parts(signals, rest, n, m, l):
    """The law buffer and the reference motion's vectors and matrices in their workspace parts."""
    law, at = vector_part(signals, 0, law_size(n))
    motion, _ = vector_part(signals, at, motion_size(n, m, l))
    motion_matrices, _ = matrix_part(rest, 0, n, motion_columns(n, m))
    return law, motion, motion_matrices


@layout
def ideal_workspace(workspace, indices):
    """The arrays of a model-based step from its workspace and index array (:class:`IdealSMC`).

    The measurement's buffers (feedback vectors, d̂, K̂, the state's kinematics vectors and
    matrices, J̇, R_o), the sliding variable's, the integrals, settings, reference table, the
    support columns and task rows, the law buffer and the reference motion's buffers.
    """
    n, m, l, _, columns, rows = index_views(indices)
    signal_size, rest_size = ideal_sizes(n, m, l)
    (
        feedback, sliding, signals, state, sliding_matrices, integrals, settings, rest, table, _,
    ) = sliding_mode_workspace(workspace, n, m, l, signal_size, rest_size)  # fmt: skip
    feedback_vectors, direction, K_hat, _ = feedback_parts(feedback, 0, m, l)
    kinematics, kinematic_matrices, rate_matrices, orientation_origin, _ = state_parts(
        state, 0, n, m
    )
    law, motion, motion_matrices = ideal_parts(signals, rest, n, m, l)
    return (
        feedback_vectors, direction, K_hat, kinematics, kinematic_matrices, rate_matrices,
        orientation_origin, sliding, sliding_matrices, integrals, settings, table, columns, rows,
        law, motion, motion_matrices,
    )  # fmt: skip


@kernel(inline=True)
def equivalent_torque_into(M, C, G, qdot_r, qddot_r, jacobian_linear, wrench, z_hat, tau_e):
    """Eq. (20) into ``z_hat`` and ``tau_e``: ẑ = M q̈_r + C q̇_r + G (ERRATA), τ_e = Jᵀ F̄.

    M is read from its upper triangle (what Pinocchio's ``crba`` fills); ``jacobian_linear``
    is the world-aligned linear Jacobian (3, n), ``wrench`` F̄ the measured force, world.
    """
    n = G.size
    for i in range(n):
        inertial = 0.0
        for j in range(n):
            inertial += (M[i, j] if j >= i else M[j, i]) * qddot_r[j]
        coriolis = 0.0
        for j in range(n):
            coriolis += C[i, j] * qdot_r[j]
        z_hat[i] = inertial + coriolis + G[i]
        tau_e[i] = (
            jacobian_linear[0, i] * wrench[0]
            + jacobian_linear[1, i] * wrench[1]
            + jacobian_linear[2, i] * wrench[2]
        )


@kernel(inline=True)
def ideal_torque_into(tau_e, z_hat, s, K_D, tau):
    """Eq. (22) into ``tau``: τ = τ_e + ẑ − K_D s."""
    for j in range(s.size):
        tau[j] = (tau_e[j] + z_hat[j]) - K_D[j] * s[j]


@kernel(inline=True)
def ideal_step(
    sliding, sliding_matrices, J, x, xdot, q, v, force, K_hat, references, row, integrals,
    settings, rows, kinematics, kinematic_matrices, joint_jacobians, columns, wrench, M, C, G,
    joint_jacobian_rates, rate_matrices, motion, motion_matrices, law,
):  # fmt: skip
    """One step of the ideal law after the measurement, in one compiled call.

    s (eqs. 13, 16), J̇ (:func:`frame_jacobian_rate`), q̇_r and q̈_r
    (:func:`reference_motion_into`), ẑ and τ_e (eq. 20), τ (eq. 22), then the surfaces'
    integrals. M, C, G and Pinocchio's joint-Jacobian rates are those of the same (q, q̇).
    """
    sliding_variable_into(
        sliding, sliding_matrices, J, x, xdot, q, v, force, K_hat, references, row,
        integrals, settings, rows,
    )  # fmt: skip
    l, m = K_hat.shape
    n = q.size
    frame_jacobian_rate(
        rate_matrices, kinematics, kinematic_matrices, joint_jacobians, joint_jacobian_rates,
        columns, rows,
    )  # fmt: skip
    Jdot = rate_views(rate_matrices, m)[1]
    reference_motion_into(
        sliding, sliding_matrices, J, Jdot, references, row, integrals, settings[LAMBDA],
        motion, motion_matrices,
    )  # fmt: skip
    motion_arrays = motion_views(motion, motion_matrices, n, m, l)
    qdot_r, qddot_r = motion_arrays[0], motion_arrays[1]
    jacobian_world = kinematics_views(kinematics, kinematic_matrices, n, m)[9]
    K_D, _, z_hat, tau_e, tau, law_settings = law_views(law, n)
    equivalent_torque_into(M, C, G, qdot_r, qddot_r, jacobian_world[0:3], wrench, z_hat, tau_e)
    s = sliding_views(sliding, sliding_matrices, n, m, l)[10]
    ideal_torque_into(tau_e, z_hat, s, K_D, tau)
    advance_surfaces(integrals, sliding, sliding_matrices, n, m, l, law_settings[PERIOD])


@kernel
def ideal_step_on_fixed_surface(
    q, v, measured_wrench, row, workspace, indices, joint_jacobians, frame_translation,
    frame_rotation, M, C, G, joint_jacobian_rates,
):  # fmt: skip
    """Measurement and ideal-law step in one compiled call (d̂, K̂ known before it).

    :func:`measure_on_fixed_surface` on the buffers of :func:`ideal_workspace`, then
    :func:`ideal_measured_step` with Pinocchio's arrays of the same (q, q̇); the law is
    compiled once, there, and called (numba's inlining would compile it twice: ≈ 40 s more
    on a fresh machine, and SMC's kernels call these two as well).
    """
    (
        feedback, direction, K_hat, kinematics, kinematic_matrices, _, orientation_origin, _, _,
        _, _, _, columns, rows, _, _, _,
    ) = ideal_workspace(workspace, indices)  # fmt: skip
    measure_on_fixed_surface(
        feedback, kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
        frame_rotation, columns, rows, orientation_origin, measured_wrench, direction,
    )  # fmt: skip
    ideal_measured_step(
        row, K_hat, workspace, indices, joint_jacobians, M, C, G, joint_jacobian_rates
    )


@kernel
def ideal_measured_step(row, K_hat, workspace, indices, joint_jacobians, M, C, G,
                        joint_jacobian_rates):  # fmt: skip
    """The ideal-law step after a measurement made in Python (online estimates, curved surfaces).

    :func:`ideal_step` on the buffers of :func:`ideal_workspace`, with this measurement's K̂.
    """
    (
        feedback, _, _, kinematics, kinematic_matrices, rate_matrices, _, sliding,
        sliding_matrices, integrals, settings, references, columns, rows, law, motion,
        motion_matrices,
    ) = ideal_workspace(workspace, indices)  # fmt: skip
    n, m = indices[0], rows.size
    own_q, own_v, J, x, xdot, wrench, force = measured_views(
        feedback, kinematics, kinematic_matrices, n, m
    )
    ideal_step(
        sliding, sliding_matrices, J, x, xdot, own_q, own_v, force, K_hat, references, row,
        integrals, settings, rows, kinematics, kinematic_matrices, joint_jacobians, columns,
        wrench, M, C, G, joint_jacobian_rates, rate_matrices, motion, motion_matrices,
        law,
    )  # fmt: skip


class IdealParams(SlidingModeParams):
    """Parameters of the ideal law of eq. (22).

    ``K_D`` [N·m·s/rad], one value for every joint or one per joint (the paper gives no
    value, ERRATA). With the exact model M ṡ + C s = −K_D s, and the sampled loop needs
    μ_max(K_D, M) Δt < 2. Left out, K_D_j = κ m_j, the inner rate κ times the inertia joint j
    feels with the others free, inside a quarter of that bound
    (:func:`~afsmc_pin.controllers.model_gains.sliding_mode_rates`); the paper configs give
    K_D = 1000 (M's eigenvalues lie between 0.75 and 12 kg·m² on the paper's path, so s
    decays within 0.75 ms to 12 ms). λ (``lambda``) and the J⁺ damping are those of every
    sliding-mode controller.
    """

    K_D: Gain | None = pydantic.Field(None, description="[N·m·s/rad]")


@CONTROLLERS.register("ideal")
class IdealSMC(SlidingModeController):
    """Eq. (22): τ = τ_e + ẑ − K_D s, with ẑ = M̂ q̈_r + Ĉ q̇_r + Ĝ (ERRATA) and τ_e = Jᵀ F̄.

    M̂, Ĉ, Ĝ and J come from the controller's *estimated* model at the measured (q, q̇);
    F̄ is the measured force on the environment (the plant feels −Jᵀ F̄, eq. 1), mapped
    through the world-aligned linear Jacobian of the task frame. q̇_r and q̈_r are those of
    :func:`~afsmc_pin.controllers.reference_motion.reference_motion` (J̇, d(J⁺)/dt and
    d(J⁻)/dt included). With the exact model, eq. (24) gives dL/dt = −sᵀK_D s for
    L = ½ sᵀ M s: the law is "ideal" because it needs the model to be exact.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : K_D, λ and the J⁺ damping.
    """

    Params = IdealParams

    params: IdealParams

    #: the compiled steps (:class:`~afsmc_pin.controllers.smc.SMC` adds its switching term)
    measured_step = staticmethod(ideal_measured_step)
    step_on_fixed_surface = staticmethod(ideal_step_on_fixed_surface)

    def __init__(self, context: ControllerContext, params: IdealParams) -> None:
        super().__init__(context, params)
        n, m, l = self.robot.nq, self.task.m, context.references.force.size
        #: K_D, K_p, ẑ, τ_e, τ and the law's settings (:func:`law_views`); q̇_r, q̈_r and the
        #: projector rates of the compiled step (:func:`motion_views`): workspace parts
        self.law, self.motion_vectors, self.motion_matrices = ideal_parts(
            self.own_signals, self.own_rest, n, m, l
        )
        self.K_D, self.K_p, self.z_hat, self.tau_e, self._tau, law_settings = law_views(self.law, n)
        self.K_D[:] = gain_vector(self.params.K_D, n, "controller.K_D")
        law_settings[PERIOD] = self.period
        self.motion: ReferenceMotion | None = None
        self._step_motion = motion_of(self.motion_vectors, self.motion_matrices, n, m, l)
        state = self.feedback.state
        state.prefetch({"M", "C", "G", "Jdot"})
        joint_jacobians, frame_translation, frame_rotation, _ = state.pinocchio_views
        M, C, G, joint_jacobian_rates = state.dynamics_views
        #: what the compiled step reads after the reference row and K̂
        self._step_arguments = (
            self.workspace,
            self.indices,
            joint_jacobians,
            M,
            C,
            G,
            joint_jacobian_rates,
        )
        #: the arrays of the step on a fixed surface after (q, v, wrench, row), or None when
        #: the measurement must come first (online estimates, curved surfaces, filtered Ḟ)
        self._fixed_surface_arguments = None if not self.measures_in_kernel else (
            self.workspace, self.indices, joint_jacobians, frame_translation, frame_rotation, M,
            C, G, joint_jacobian_rates,
        )  # fmt: skip

    def own_sizes(self, n: int, m: int, l: int) -> tuple[int, int]:
        """Floats of the law and reference-motion buffers (:func:`ideal_sizes`)."""
        return ideal_sizes(n, m, l)

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_D left out: κ m_j from the estimated model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        if params.K_D is not None:
            return params
        rates = sliding_mode_rates(start_model(context), params.bandwidth, params.lam)
        return params.model_copy(update={"K_D": tuple(float(g) for g in rates.joint_gain)})

    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Measure, then s → q̇_r, q̈_r → τ → integrals as one kernel (:func:`ideal_step`).

        The same kernels as :meth:`sliding_variable`, :meth:`control_law` and
        :func:`~afsmc_pin.controllers.reference_motion.reference_motion`; the returned
        torque is the controller's buffer, overwritten by the next call.
        """
        sliding = self.sliding
        if self._fixed_surface_arguments is not None:  # d̂, K̂ fixed: one kernel measures too
            self.feedback.state.update(q, v, kinematics=False)
            sliding.t, sliding.row = t, self.references.row(t)
            self.step_on_fixed_surface(
                q, v, force_world, sliding.row, *self._fixed_surface_arguments
            )
        else:
            sliding = self.measure(t, q, v, force_world, measured_task)
            self.measured_step(sliding.row, sliding.feedback.K_hat, *self._step_arguments)
        self.last, self.motion = sliding, self._step_motion
        if self.friction_compensation is not None:  # after eq. (22)/(25): at q̇_r
            self.friction_compensation.add(self._step_motion.qdot_r, self._tau)
        return self._tau

    def control_law(self, sliding: SlidingVariable) -> np.ndarray:
        """Eq. (22): τ = τ_e + ẑ − K_D s (+ the model's friction at q̇_r, if compensated)."""
        self.equivalent_torque(sliding)
        tau = np.empty(self.robot.nq)
        ideal_torque_into(self.tau_e, self.z_hat, sliding.s, self.K_D, tau)
        if self.friction_compensation is not None and self.motion is not None:
            self.friction_compensation.add(self.motion.qdot_r, tau)
        return tau

    def equivalent_torque(self, sliding: SlidingVariable) -> np.ndarray:
        """−τ^eq = τ_e + ẑ of eq. (21) from the estimated model [N·m], shape (n,).

        ẑ and τ_e (eq. 20) by the step's kernel, into :attr:`z_hat` and :attr:`tau_e`.
        """
        state = sliding.state
        motion = reference_motion(
            sliding, self.force_surface, self.position_surface, self.posture_surface
        )
        equivalent_torque_into(
            state.M, state.C, state.G, motion.qdot_r, motion.qddot_r,
            state.jacobian_world_aligned[:3], sliding.wrench_world, self.z_hat, self.tau_e,
        )  # fmt: skip
        self.motion = motion
        return self.tau_e + self.z_hat

    def adapt(self, sliding: SlidingVariable) -> None:
        """Nothing adapts in a model-based law: only the surfaces' integrals advance."""

    def reset(self) -> None:
        """Zero the integrals and forget the last reference motion."""
        super().reset()
        self.motion = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Sliding variables plus q̇_r, q̈_r, ẑ and τ_e of the last step."""
        signals = super().diagnostics()
        if self.motion is not None:
            signals.update(
                self.workspace_views(
                    self.workspace,
                    qdot_r=self.motion.qdot_r,
                    qddot_r=self.motion.qddot_r,
                    z_hat=self.z_hat,
                    tau_e=self.tau_e,
                )
            )
        return signals
