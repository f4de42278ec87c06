"""The ideal (computed-torque) sliding-mode law of eq. (22), the base of SMC1/SMC2 (eq. 25).

The feedback part −K_D s (and SMC's −K_p φ(s)) acts per coordinate of σ = Tᵀ s
(:mod:`~afsmc_pin.controllers.sliding_mode.law_coordinates`, shared with AFSMC):

    τ = τ_e + ẑ − T (K_D σ + K_p φ(σ)),    σ = Tᵀ s.

With T = I (``coordinates: joints``, the paper's) this is eq. (22)/(25) per joint. With the
inertia coordinates T = M̂₀^{1/2} diag(m_j)^{-1/2} and the derived K_D = κ m_j the damping
of s is T diag(K_D) Tᵀ = κ M̂₀, so M̂ ṡ ≈ −κ M̂₀ s: every mode of the velocity loop decays at
κ = 0.5/Δt, where per-joint K_D = κ m_j leave the mode of two nearly aligned joint axes at
2.5 1/s (``docs/theory/aligned_axes.md``). The proofs hold per coordinate: with
L = ½ sᵀ M s and M ṡ + C s = τ − τ_e − z (eqs. 19-20), Δz = ẑ − z,

    L̇ = sᵀ Δz − σᵀ K_D σ − σᵀ K_p φ(σ) = Σ_j [σ_j (T⁻¹Δz)_j − K_Dj σ_j² − K_pj σ_j φ(σ_j)],

since sᵀ T u = σᵀ u and sᵀ Δz = σᵀ T⁻¹ Δz: eq. (24) (Δz = 0) gives L̇ = −σᵀ K_D σ ≤ 0, and
eq. (27)'s condition reads K_pj ≥ |(T⁻¹ Δz)_j| per coordinate.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import Gain, gain_vector
from afsmc_pin.controllers.gains.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.measurement.feedback import (
    index_views,
    measure_on_fixed_surface,
    state_views,
)
from afsmc_pin.controllers.measurement.measurement_inputs import accepted, step_inputs
from afsmc_pin.controllers.measurement.sensing import TaskMeasurement
from afsmc_pin.controllers.sliding_mode.law_coordinates import (
    CoordinateBuffers,
    add_joint_torque,
    coordinate_matrix,
    joint_damping,
    law_coordinates,
    law_coordinates_for,
)
from afsmc_pin.controllers.sliding_mode.reference_motion import (
    MotionBuffers,
    ReferenceMotion,
    motion_of,
    reference_motion_into,
)
from afsmc_pin.controllers.sliding_mode.sliding_mode_controller import (
    LAMBDA,
    SlidingModeController,
    SlidingModeParams,
    advance_surfaces,
    sliding_mode_layout,
    sliding_variable_into,
)
from afsmc_pin.controllers.sliding_mode.switching import NO_SWITCHING, subtract_switching
from afsmc_pin.robot.robot_state import frame_jacobian_rate, rate_views
from afsmc_pin.workspace import carve

#: Entries of a model-based law's settings (:class:`ModelLaw`): Δt, the switching
#: function's code (:data:`~afsmc_pin.controllers.sliding_mode.switching.SWITCHING_KINDS`,
#: negative for none: the ideal law), its width w, and 1 where the feedback acts on
#: σ = Tᵀ s with T ≠ I (``coordinates: inertia``), 0 for σ = s.
PERIOD, SWITCHING, WIDTH, COUPLED = range(4)
LAW_SETTINGS = 4


class ModelLaw(NamedTuple):
    """The gains and outputs of eqs. (20), (22) and (25), and the law's settings."""

    K_D: Any = "n"
    K_p: Any = "n"  # eq. (25)'s switching gain (SMC)
    z_hat: Any = "n"  # ẑ of eq. (20)
    tau_e: Any = "n"  # τ_e = Jᵀ F̄
    tau: Any = "n"
    settings: Any = "LAW_SETTINGS"


class ModelRest(NamedTuple):
    """The model-based laws' other buffers: the reference motion, σ = Tᵀ s, u and T."""

    motion: Any = MotionBuffers
    coordinates: Any = CoordinateBuffers


#: The model-based laws' workspace (:func:`~afsmc_pin.workspace.carve`): the sliding-mode
#: parts, the law (logged), the reference motion and the law's coordinates.
IdealWorkspace = sliding_mode_layout("IdealWorkspace", __name__, ModelLaw, ModelRest)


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
def model_law_into(s, law, coordinates):
    """Eq. (22), and eq. (25)'s switching term where the settings name one, into ``law.tau``.

    Per joint (not ``COUPLED``): τ = τ_e + ẑ − K_D s − K_p φ(s). In coordinates σ = Tᵀ s
    (module docstring): u = −K_D σ − K_p φ(σ), τ = τ_e + ẑ + T u.
    """
    settings = law.settings
    if settings[COUPLED] == 0.0:
        ideal_torque_into(law.tau_e, law.z_hat, s, law.K_D, law.tau)
        if settings[SWITCHING] >= 0.0:  # eq. (25)
            subtract_switching(s, law.K_p, settings[SWITCHING], settings[WIDTH], law.tau)
        return
    sigma, u, tau = coordinates.sigma, coordinates.u, law.tau
    law_coordinates(s, coordinates.T, 1.0, sigma)
    for j in range(s.size):
        u[j] = -law.K_D[j] * sigma[j]
        tau[j] = law.tau_e[j] + law.z_hat[j]
    if settings[SWITCHING] >= 0.0:  # eq. (25), per coordinate
        subtract_switching(sigma, law.K_p, settings[SWITCHING], settings[WIDTH], u)
    add_joint_torque(coordinates.T, u, tau)


@kernel
def ideal_step(
    t, q, v, measured_wrench, row, checks, workspace, indices, joint_jacobians,
    frame_translation, frame_rotation, M, C, G, joint_jacobian_rates,
):  # fmt: skip
    """One step of the ideal law (eq. 22) or SMC (eq. 25) in one compiled call.

    With ``checks`` it first checks the caller's (t, q, q̇, wrench) and stages them in the
    workspace's ``inputs``
    (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_inputs`), and
    returns their code at once if it refused them; without, they were checked in
    Python (:meth:`IdealSMC.control_step`). Where the index array says so (d̂, K̂ known
    before the measurement) it then measures from q, q̇, F̄ and Pinocchio's joint Jacobians
    and frame placement; without, the measurement was made in Python (K̂ copied into the
    workspace) and q, q̇, F̄ are not read. Then s (eqs. 13, 16), J̇
    (:func:`frame_jacobian_rate`), q̇_r and q̈_r (:func:`reference_motion_into`), ẑ and τ_e
    (eq. 20), τ (eq. 22), the switching term of eq. (25) when the law's settings name one
    (both per coordinate of σ = Tᵀ s, :func:`model_law_into`), and the surfaces'
    integrals. M, C, G and Pinocchio's joint-Jacobian rates are those of the same (q, q̇).
    The law is compiled once, for the ideal law, SMC1 and SMC2. Returns the checks' code
    (``ACCEPTED`` without them).
    """
    index = index_views(indices)
    dims, columns, rows = index.dims, index.columns, index.rows
    ws = carve(IdealWorkspace, workspace, 0, dims)[0]
    code, q, v, force = step_inputs(checks, t, q, v, measured_wrench, ws.inputs)
    if not accepted(code):
        return code
    state = state_views(ws.state, dims.n, dims.m)
    feedback, law, motion = ws.feedback, ws.signals, ws.rest.motion
    if index.measure:
        measure_on_fixed_surface(
            feedback, state.kinematics, state.kinematic_matrices, q, v, joint_jacobians,
            frame_translation, frame_rotation, columns, rows, state.orientation_origin, force,
        )  # fmt: skip
    sliding_variable_into(
        ws.sliding, ws.projectors, state.J, feedback.x, feedback.xdot, state.q, state.v,
        feedback.force, feedback.K_hat, ws.table, row, ws.integrals, ws.settings, rows,
    )  # fmt: skip
    frame_jacobian_rate(
        state.rate_matrices, state.kinematics, state.kinematic_matrices, joint_jacobians,
        joint_jacobian_rates, columns, rows,
    )  # fmt: skip
    Jdot = rate_views(state.rate_matrices, dims.m).task
    reference_motion_into(
        ws.sliding, ws.projectors, state.J, Jdot, ws.table, row, ws.integrals,
        ws.settings[LAMBDA], motion,
    )  # fmt: skip
    equivalent_torque_into(
        M, C, G, motion.qdot_r, motion.qddot_r, state.jacobian_world[0:3],
        feedback.wrench_world, law.z_hat, law.tau_e,
    )  # fmt: skip
    model_law_into(ws.sliding.s, law, ws.rest.coordinates)
    advance_surfaces(ws.integrals, ws.sliding, law.settings[PERIOD])
    return code


class IdealParams(SlidingModeParams):
    """Parameters of the ideal law of eq. (22).

    ``K_D`` [N·m·s/rad], one value for every joint or one per joint (the paper gives no
    value, ERRATA): per coordinate of σ = Tᵀ s (``coordinates``, module docstring). With the
    exact model M ṡ + C s = −T diag(K_D) Tᵀ s, and the sampled loop needs
    μ_max(T diag(K_D) Tᵀ, M) Δt < 2. Left out, K_D_j = κ m_j, the inner rate κ times the
    inertia joint j feels with the others free, inside a quarter of that bound
    (:func:`~afsmc_pin.controllers.gains.model_gains.sliding_mode_rates`), and the
    coordinates are ``inertia`` (damping κ M̂₀, κ = 0.5/Δt); the paper configs give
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
    :func:`~afsmc_pin.controllers.sliding_mode.reference_motion.reference_motion` (J̇, d(J⁺)/dt and
    d(J⁻)/dt included). With the exact model, eq. (24) gives dL/dt = −sᵀK_D s for
    L = ½ sᵀ M s: the law is "ideal" because it needs the model to be exact.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : K_D, λ and the J⁺ damping.
    """

    Params = IdealParams

    params: IdealParams

    Workspace = IdealWorkspace

    def __init__(self, context: ControllerContext, params: IdealParams) -> None:
        super().__init__(context, params)
        n = self.robot.nq
        #: K_D, K_p, ẑ, τ_e, τ and the law's settings (:class:`ModelLaw`); q̇_r, q̈_r and the
        #: projector rates of the step (:class:`MotionBuffers`); σ, u and T of σ = Tᵀ s
        #: (:class:`CoordinateBuffers`): workspace parts
        self.law, self.motion_buffers = self.buffers.signals, self.buffers.rest.motion
        self.T = self.buffers.rest.coordinates.T
        law = self.law
        self.K_D, self.K_p, self.z_hat, self.tau_e, self._tau = (
            law.K_D, law.K_p, law.z_hat, law.tau_e, law.tau,
        )  # fmt: skip
        self.K_D[:] = gain_vector(self.params.K_D, n, "controller.K_D")
        law.settings[PERIOD], law.settings[SWITCHING] = self.period, NO_SWITCHING
        self.T[:] = coordinate_matrix(self.params.coordinates, context)
        law.settings[COUPLED] = float(self.params.coordinates == "inertia")
        self._step_motion = motion_of(self.motion_buffers)
        state = self.feedback.state
        state.prefetch({"M", "C", "G", "Jdot"})
        joint_jacobians, frame_translation, frame_rotation, _ = state.pinocchio_views
        M, C, G, joint_jacobian_rates = state.dynamics_views
        #: the arrays of :func:`ideal_step` after (t, q, v, wrench, row, checks)
        self._step_arrays = (
            self.workspace, self.indices, joint_jacobians, frame_translation, frame_rotation, M,
            C, G, joint_jacobian_rates,
        )  # fmt: skip
        self.use_step(
            ideal_step, self._step_arrays, self.measures_in_kernel, self.sliding, state.update,
            self.references.row,
        )  # fmt: skip

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_D and the coordinates left out: κ m_j in inertia coordinates (class docstring)."""
        params = super().with_model_gains(params, context)
        coordinates = law_coordinates_for(params.coordinates, params.K_D is None)
        update: dict[str, Any] = {"coordinates": coordinates}
        if params.K_D is None:
            start = start_model(context)
            rates = sliding_mode_rates(start, params.bandwidth, params.lam, coordinates)
            update["K_D"] = tuple(float(g) for g in rates.joint_gain)
        return params.model_copy(update=update)

    @property
    def joint_damping(self) -> np.ndarray:
        """T diag(K_D) Tᵀ, the damping of s in joint space [N·m·s/rad], (n, n)."""
        return joint_damping(self.T, self.K_D)

    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Measure, then s → q̇_r, q̈_r → τ → integrals as one kernel (:func:`ideal_step`).

        The returned torque is the controller's buffer, overwritten by the next call.
        """
        sliding = self.sliding
        if self.measures_in_kernel:  # d̂, K̂ fixed: the kernel measures too
            self.feedback.state.update(q, v, kinematics=False)
            sliding.t, sliding.row = t, self.references.row(t)
            ideal_step(t, q, v, force_world, sliding.row, False, *self._step_arrays)
        else:
            sliding = self.measure(t, q, v, force_world, measured_task)
            self.feedback.buffers.K_hat[:] = sliding.feedback.K_hat  # this measurement's
            ideal_step(t, q, v, force_world, sliding.row, False, *self._step_arrays)
        self.last = sliding
        if self.friction_compensation is not None:  # after eq. (22)/(25): at q̇_r
            self.compensate_friction()
        return self._tau

    def compensate_friction(self) -> None:
        """Add the model's joint friction to τ at q̇_r, after eq. (22)/(25)."""
        self.friction_compensation.add(self._step_motion.qdot_r, self._tau)

    @property
    def motion(self) -> ReferenceMotion | None:
        """q̇_r, q̈_r of the last step (views of the workspace), or None before the first."""
        return None if self.last is None else self._step_motion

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
