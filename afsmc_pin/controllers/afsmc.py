"""Adaptive fuzzy sliding-mode controller, Theorem 1 (eqs. 42-44).

The law acts per coordinate of σ = Tᵀ s. With T = I (``coordinates: joints``, the paper's)
σ = s and the law is per joint. With ``coordinates: inertia``, T = M̂₀^{1/2} diag(m_j)^{-1/2}
(:func:`~afsmc_pin.controllers.model_gains.inertia_coordinates`, M̂₀ = M̂(q0)), the
kinetic energy is ½ Σ_j m_j σ_j² and the robust term's damping T diag(K_P) Tᵀ = κ M̂₀: every
mode of the velocity loop at κ, where per-joint gains leave a mode of two nearly aligned
joint axes 100 times slower. Theorem 1 holds in σ unchanged: τ = −T u(σ) gives
sᵀτ = −σᵀu, and sᵀ(z + JᵀF̄) = σᵀ T⁻¹(z + JᵀF̄), so each u_j(σ_j) meets the torque
T⁻¹(z + JᵀF̄) along its own coordinate (``docs/theory/aligned_axes.md``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import (
    copy_vector,
    fill_vector,
    kernel,
    layout,
    matrix_part,
    vector_part,
)
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.feedback import (
    feedback_parts,
    index_views,
    measure_on_fixed_surface,
    measured_views,
)
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import (
    INTEGRAL_FRACTION,
    inertia_coordinates,
    sliding_mode_rates,
    start_model,
)
from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.controllers.sliding_mode import (
    SlidingModeController,
    SlidingModeParams,
    SlidingVariable,
    advance_surfaces,
    sliding_mode_workspace,
    sliding_variable_into,
    sliding_views,
)
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.controllers.tsk_fuzzy import (
    MEMBERSHIP_PRESETS,
    RULE_ROWS,
    MembershipFunction,
    TSKFuzzy,
    fuzzy_output,
    fuzzy_weights,
)
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_state import state_parts

#: Table 2 of the paper: AFSMC's design on its 2-link arm (``configs/paper/nominal.yaml``).
PAPER_TABLE2: dict[str, Any] = {
    "lambda": 1.0,
    "gamma": (1.0, 1.0, 1.0),
    "K_P0": 1000.0,
    "K_I0": 10000.0,
    "e_hat0": 0.5,
    "theta0": (-7.5, -5.0, -2.5, 0.0, 2.5, 5.0),
}


#: Entries of AFSMC's settings array (:attr:`AFSMC.law_settings`); COUPLED is 1 where the
#: law acts on σ = Tᵀ s with T ≠ I (``coordinates: inertia``), 0 for σ = s.
PERIOD, SIGN, GAMMA1, GAMMA2, GAMMA3, COUPLED = range(6)
LAW_SETTINGS = 6
#: The coordinates σ = Tᵀ s the law can act on (module docstring).
COORDINATES = ("joints", "inertia")


@layout
def afsmc_sizes(n, n_rules):
    """Floats of AFSMC's own signals (ê, K_P, K_I, ∫σ; θ̂, W) and of its other buffers.

    The other buffers: the rule base (RULE_ROWS, n_r), the law's settings, τ (n), σ (n), a
    scratch u (n) and T (n, n).
    """
    return 4 * n + 2 * n * n_rules, RULE_ROWS * n_rules + LAW_SETTINGS + 3 * n + n * n


@layout
def afsmc_parts(signals, rest, n, n_rules):
    """AFSMC's buffers in its parts of the workspace (:func:`afsmc_sizes`).

    The adapted vectors and matrices (:func:`afsmc_views`), the rule base, the law's
    settings, τ, σ = Tᵀ s, a scratch u and T.
    """
    adapted, at = vector_part(signals, 0, 4 * n)
    adapted_matrices, _ = matrix_part(signals, at, n, 2 * n_rules)
    rules, at = matrix_part(rest, 0, RULE_ROWS, n_rules)
    law_settings, at = vector_part(rest, at, LAW_SETTINGS)
    tau, at = vector_part(rest, at, n)
    sigma, at = vector_part(rest, at, n)
    u, at = vector_part(rest, at, n)
    T, _ = matrix_part(rest, at, n, n)
    return adapted, adapted_matrices, rules, law_settings, tau, sigma, u, T


@layout
def afsmc_views(vectors, matrices, n_rules):
    """AFSMC's adapted state as views.

    θ̂, W (n, n_r) of ``matrices`` (n, 2 n_r); ê, K_P, K_I, ∫σ (n each) of ``vectors`` (4n).
    """
    n = matrices.shape[0]
    return (
        matrices[:, 0:n_rules],
        matrices[:, n_rules : 2 * n_rules],
        vectors[0:n],
        vectors[n : 2 * n],
        vectors[2 * n : 3 * n],
        vectors[3 * n : 4 * n],
    )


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
def afsmc_torque(s, rules, adapted, adapted_matrices, sign, tau, T, coupled, u):
    """Eqs. (42)-(43) into ``tau``: τ = −sign T (θ̂ᵀW(σ) + K_P σ + K_I ∫σ); W (eq. 31) is kept.

    ``s`` is σ = Tᵀ s (:func:`law_coordinates`); where not ``coupled`` T = I and the
    product is skipped (``u`` is then unused).
    """
    n = s.size
    theta, W, _, K_P, K_I, s_integral = afsmc_views(adapted, adapted_matrices, rules.shape[1])
    fuzzy_weights(s, rules, W)
    fuzzy_output(theta, W, tau)  # eq. (37)
    for j in range(n):
        robust = K_P[j] * s[j] + K_I[j] * s_integral[j]  # eq. (43)
        tau[j] = -sign * (tau[j] + robust)
    if coupled != 0.0:  # τ = T u, u the law of each coordinate σ_j
        copy_vector(u, tau)
        fill_vector(tau, 0.0)
        matvec_add(T, u, tau)


@kernel(inline=True)
def afsmc_adapt(s, adapted, adapted_matrices, n_rules, settings):
    """Eq. (44) over one period Δt with the W of the torque, then ∫σ += σ Δt.

    ``s`` is σ (:func:`law_coordinates`; s itself for ``coordinates: joints``):
    θ̂_j += Δt γ1 σ_j W_j;  ê_j += Δt γ2 |σ_j|;  [K_Pj, K_Ij] += Δt γ3 σ_j [σ_j, ∫σ_j].
    """
    theta, W, e_hat, K_P, K_I, s_integral = afsmc_views(adapted, adapted_matrices, n_rules)
    dt = settings[PERIOD]
    gamma1, gamma2, gamma3 = settings[GAMMA1], settings[GAMMA2], settings[GAMMA3]
    for j in range(s.size):
        for r in range(n_rules):
            theta[j, r] = theta[j, r] + dt * gamma1 * s[j] * W[j, r]
        e_hat[j] = e_hat[j] + dt * gamma2 * abs(s[j])
        K_P_rate = gamma3 * s[j] * s[j]
        K_I_rate = gamma3 * s[j] * s_integral[j]
        K_P[j] = K_P[j] + dt * K_P_rate
        K_I[j] = K_I[j] + dt * K_I_rate
        s_integral[j] = s_integral[j] + dt * s[j]


@kernel(inline=True)
def afsmc_step(
    sliding, sliding_matrices, J, x, xdot, q, v, force, K_hat, references, row, integrals,
    settings, rows, rules, adapted, adapted_matrices, law_settings, tau, sigma, u, T,
):  # fmt: skip
    """One AFSMC control step after the measurement, in one compiled call.

    s (eqs. 13, 16), σ = Tᵀ s, τ (eqs. 42-43), the adaptation (eq. 44) and the surfaces'
    integrals.
    """
    sliding_variable_into(
        sliding, sliding_matrices, J, x, xdot, q, v, force, K_hat, references, row,
        integrals, settings, rows,
    )  # fmt: skip
    l, m = K_hat.shape
    n = q.size
    s = sliding_views(sliding, sliding_matrices, n, m, l)[10]
    coupled = law_settings[COUPLED]
    law_coordinates(s, T, coupled, sigma)
    afsmc_torque(sigma, rules, adapted, adapted_matrices, law_settings[SIGN], tau, T, coupled, u)
    afsmc_adapt(sigma, adapted, adapted_matrices, rules.shape[1], law_settings)
    advance_surfaces(integrals, sliding, sliding_matrices, n, m, l, law_settings[PERIOD])


@layout
def afsmc_workspace(workspace, indices):
    """The arrays of AFSMC's step from its workspace and index array (:class:`AFSMC`).

    The measurement's buffers (feedback vectors, d̂, K̂, the state's kinematics vectors and
    matrices, R_o), the sliding variable's, the integrals, settings, reference table, the
    frame's support columns and task rows, and AFSMC's own (:func:`afsmc_parts`).
    """
    n, m, l, n_rules, columns, rows = index_views(indices)
    signal_size, rest_size = afsmc_sizes(n, n_rules)
    (
        feedback, sliding, signals, state, sliding_matrices, integrals, settings, rest, table, _,
    ) = sliding_mode_workspace(workspace, n, m, l, signal_size, rest_size)  # fmt: skip
    feedback_vectors, direction, K_hat, _ = feedback_parts(feedback, 0, m, l)
    kinematics, kinematic_matrices, _, orientation_origin, _ = state_parts(state, 0, n, m)
    adapted, adapted_matrices, rules, law_settings, tau, sigma, u, T = afsmc_parts(
        signals, rest, n, n_rules
    )
    return (
        feedback_vectors, direction, K_hat, kinematics, kinematic_matrices, orientation_origin,
        sliding, sliding_matrices, integrals, settings, table, columns, rows, rules, adapted,
        adapted_matrices, law_settings, tau, sigma, u, T,
    )  # fmt: skip


@kernel
def afsmc_step_on_fixed_surface(
    q, v, measured_wrench, row, workspace, indices, joint_jacobians, frame_translation,
    frame_rotation,
):  # fmt: skip
    """Measurement and control step in one compiled call (d̂, K̂ known before it).

    :func:`measure_on_fixed_surface` on the buffers of :func:`afsmc_workspace` and
    Pinocchio's joint Jacobians and frame placement, then :func:`afsmc_measured_step`
    (called, not inlined: numba's inlining would compile the law twice, ≈ 20 s more on a
    fresh machine).
    """
    (
        feedback, direction, K_hat, kinematics, kinematic_matrices, orientation_origin, _, _, _,
        _, _, columns, rows, _, _, _, _, _, _, _, _,
    ) = afsmc_workspace(workspace, indices)  # fmt: skip
    measure_on_fixed_surface(
        feedback, kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
        frame_rotation, columns, rows, orientation_origin, measured_wrench, direction,
    )  # fmt: skip
    afsmc_measured_step(row, workspace, indices, K_hat)


@kernel
def afsmc_measured_step(row, workspace, indices, K_hat):
    """The control step after a measurement made in Python (:meth:`AFSMC.measure`).

    :func:`afsmc_step` on the buffers of :func:`afsmc_workspace`, with the K̂ of this
    measurement (an online estimate's, a curved surface's).
    """
    (
        feedback, _, _, kinematics, kinematic_matrices, _, sliding, sliding_matrices,
        integrals, settings, references, _, rows, rules, adapted, adapted_matrices,
        law_settings, tau, sigma, u, T,
    ) = afsmc_workspace(workspace, indices)  # fmt: skip
    n, m = indices[0], rows.size
    own_q, own_v, J, x, xdot, _, force = measured_views(
        feedback, kinematics, kinematic_matrices, n, m
    )
    afsmc_step(
        sliding, sliding_matrices, J, x, xdot, own_q, own_v, force, K_hat, references, row,
        integrals, settings, rows, rules, adapted, adapted_matrices, law_settings, tau, sigma,
        u, T,
    )  # fmt: skip


class AFSMCParams(SlidingModeParams):
    """AFSMC design parameters; the paper's Table 2 is ``configs/paper/nominal.yaml``.

    ``gamma`` = (γ_j1, γ_j2, γ_j3) of eq. (44), the same for every joint. ``membership`` is a
    preset name (``paper_steep``: eq. 56 read as MATLAB's sigmf with slope 50, the default;
    ``paper_as_printed``) or a list of membership functions. ``theta0`` has one entry per
    membership function (shared by every joint) or one such list per joint. ``sign`` = +1 is
    the stable law τ = −(θ̂ᵀW + K_P s + K_I ∫s); −1 flips the overall sign (ERRATA: it
    diverges; kept to demonstrate the guard).

    ``coordinates`` is what the law acts on, per coordinate of σ = Tᵀ s (module docstring):
    ``joints`` (T = I, σ = s: the paper's law, per joint) or ``inertia``
    (T = M̂₀^{1/2} diag(m_j)^{-1/2}: every velocity-loop mode at one rate, also where two
    joint axes nearly align). Left out, it is ``inertia`` when K_P0 is derived and
    ``joints`` when the config gives K_P0. The gains, θ̂, ê and ∫σ are per coordinate.

    Left out (None), the initial gains come from the estimated model at q0 (see
    :mod:`~afsmc_pin.controllers.model_gains`): K_P0_j = κ m_j, the inner rate κ times the
    inertia of coordinate j (joint j with the others free), κ the largest rate inside the
    sampled-loop bound for the coordinates' damping T diag(m) Tᵀ (κ = 0.5/Δt for
    ``inertia``, where it is κ M̂₀); K_I0 = K_P0 κ/4 (M ṡ = −K_P s − K_I∫s critically damped
    per mode); θ0 = −T⁻¹ τ_0 on every rule, with τ_0 = Ĝ(q0) + J_linᵀ d̂ F_d(0), so that
    −T θ̂ᵀW = τ_0 whatever s (ΣW = 1): the fuzzy system starts as the torque that holds the
    arm and the first set-point, and adapts from there.

    **K_I and joint friction.** K_I∫s is an integrator in series with the surfaces' own
    λ²∫η̃ (eq. 13), and with Coulomb friction on a joint the pair makes a stick-slip cycle.
    One joint of inertia I, s = q̇ + 2λq + λ²∫q (a joint-space surface), τ = −(K_P +
    K_I/p) s − F sign(q̇): the friction, a relay on q̇, meets the linear part 1/D(p),
    D(p) = I p + (K_P + K_I/p)(1 + λ/p)². A relay (describing function 4F/(πA), any positive
    value) oscillates where D(jω) is real and negative. Im D(jω) = 0 at
    I ω⁴ − (2λK_P + K_I) ω² + K_I λ² = 0, whose smaller root is ω² ≈ K_I λ² / (2λK_P + K_I)
    < λ², and there Re D = K_P (1 − λ²/ω²) − 2λK_I/ω² < 0: for every K_I > 0 there is a
    cycle near ω, with an amplitude proportional to F. With K_I = 0, Im D = 0 at
    ω² = 2λK_P/I and Re D < 0 needs K_P/I < λ/2, which the derived gains (K_P/I = κ ≥ 20λ)
    exclude while the model's inertia is right. On the xArm 7 with 1 N·m friction per joint
    the derived K_I0 (κ = 265 1/s, λ = 10 1/s: ω ≈ 8.8 rad/s predicted for one joint)
    stick-slips between 8.3 and 11.9 N at 0.78 Hz, and ``K_I0: 0`` removes the cycle
    (``afsmc-pin friction``). K_I0 = 0 is not the default: without the PI pair s converges
    only as fast as θ̂ adapts, and on arms without friction the force error over the last
    2 s of the acceptance runs grows to 14 % (asr_twodof), 11 % (kinova) and 5.4 %
    (panda_table_circle). Where friction is known, ``friction_compensation`` removes the
    cycle instead (README, "Joint friction and armature").
    """

    gamma: tuple[float, float, float] = (1.0, 1.0, 1.0)
    K_P0: Gain | None = pydantic.Field(
        None, description="initial K_P [N·m·s/rad], one value or one per joint"
    )
    K_I0: Gain | None = pydantic.Field(
        None, description="initial K_I [N·m/rad], one value or one per joint"
    )
    e_hat0: float = pydantic.Field(0.5, description="initial ê [N·m]")
    theta0: tuple[float, ...] | tuple[tuple[float, ...], ...] | None = None
    membership: str | tuple[MembershipFunction, ...] = "paper_steep"
    sign: int = pydantic.Field(1, description="+1 (stable) or -1 (diverges)")
    coordinates: str | None = pydantic.Field(
        None, description="joints (the paper's) or inertia; left out: inertia if K_P0 is"
    )

    @pydantic.field_validator("coordinates")
    @classmethod
    def _known_coordinates(cls, coordinates: str | None) -> str | None:
        if coordinates is not None and coordinates not in COORDINATES:
            raise ValueError(
                f"unknown coordinates '{coordinates}' (known: {', '.join(COORDINATES)})"
            )
        return coordinates

    @classmethod
    def paper_table2(cls, **overrides: Any) -> AFSMCParams:
        """The paper's Table 2 design (λ = 1, K_P0 = 1000, K_I0 = 10⁴, θ0 = ±7.5 N·m...)."""
        return cls.model_validate({**PAPER_TABLE2, **overrides})

    @pydantic.field_validator("gamma")
    @classmethod
    def _positive_gamma(cls, gamma: tuple[float, float, float]) -> tuple[float, float, float]:
        if min(gamma) <= 0:
            raise ValueError(f"every adaptation gain must be > 0, got {list(gamma)}")
        return gamma

    @pydantic.field_validator("sign")
    @classmethod
    def _unit_sign(cls, sign: int) -> int:
        if sign not in (1, -1):
            raise ValueError(f"sign must be +1 or -1, got {sign}")
        return sign


@CONTROLLERS.register("afsmc")
class AFSMC(SlidingModeController):
    """Model-free AFSMC: a TSK fuzzy equivalent control plus an adaptive PI robust term.

    Per joint j (eq. 42-43): τ_j = −(θ̂_jᵀ W_j(s_j) + K_Pj s_j + K_Ij ∫s_j).
    Adaptation (eq. 44), explicit Euler over one control period Δt, after the torque:
    θ̂_j += Δt γ_j1 s_j W_j;  ê_j += Δt γ_j2 |s_j|;  [K_Pj, K_Ij] += Δt γ_j3 s_j [s_j, ∫s_j];
    then ∫s_j += Δt s_j. ê is adapted but, as in the paper, never enters the law (ERRATA 4).
    With ``coordinates: inertia`` the same law runs on σ = Tᵀ s and τ = T u (module
    docstring). Only J (from the estimated link lengths) and K̂ are used in the loop: no M,
    C, G (M̂(q0) shapes T once, at construction).

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : design parameters (Table 2 defaults).
    """

    Params = AFSMCParams

    params: AFSMCParams

    def __init__(self, context: ControllerContext, params: AFSMCParams) -> None:
        super().__init__(context, params)
        params = self.params
        functions = _membership_functions(params.membership)
        n, n_rules = self.robot.nq, len(functions)
        #: ê, K_P, K_I, ∫σ and θ̂, W in two arrays (:func:`afsmc_views`), the rule base, the
        #: law's settings, τ, σ = Tᵀ s, a scratch and T: parts of the workspace
        #: (:func:`afsmc_parts`)
        (
            self.adapted, self.adapted_matrices, rules, self.law_settings, self._tau,
            self.sigma, self._u, self.T,
        ) = afsmc_parts(self.own_signals, self.own_rest, n, n_rules)  # fmt: skip
        self.fuzzy = TSKFuzzy(functions, rules)
        self.theta_hat, self._W, self.e_hat, self.K_P, self.K_I, self.s_integral = afsmc_views(
            self.adapted, self.adapted_matrices, n_rules
        )
        self._theta0 = _initial_theta(params.theta0, n, n_rules)
        self.law_settings[[PERIOD, SIGN]] = self.period, params.sign
        self.law_settings[[GAMMA1, GAMMA2, GAMMA3]] = params.gamma
        #: T of σ = Tᵀ s (module docstring): I for ``coordinates: joints``
        self.T[:] = (
            inertia_coordinates(start_model(context))
            if params.coordinates == "inertia"
            else np.eye(n)
        )
        self.law_settings[COUPLED] = float(params.coordinates == "inertia")
        self._diagnostics: dict[str, np.ndarray] | None = None
        self._update_state, self._grid_row = self.feedback.state.update, self.references.row
        state = self.feedback.state
        joint_jacobians, frame_translation, frame_rotation, _ = state.pinocchio_views
        #: the arrays of :func:`afsmc_step_on_fixed_surface` after (q, v, wrench, row), or
        #: None when the measurement must come first (online estimates, curved surfaces,
        #: an external position measurement, Ḟ from the filtered force derivative)
        self._fixed_surface_step = None if not self.measures_in_kernel else (
            self.workspace, self.indices, joint_jacobians, frame_translation, frame_rotation
        )  # fmt: skip
        self.reset()

    def own_sizes(self, n: int, m: int, l: int) -> tuple[int, int]:
        """Floats of the adapted state, and of the rules, settings and τ (:func:`afsmc_sizes`)."""
        return afsmc_sizes(n, self.own_index())

    def own_index(self) -> int:
        """The number of fuzzy rules n_r."""
        return len(_membership_functions(self.params.membership))

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_P0, K_I0, θ0 and the coordinates left out: from the model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        coordinates = params.coordinates or ("inertia" if params.K_P0 is None else "joints")
        update: dict[str, Any] = {"coordinates": coordinates}
        if params.K_P0 is not None and params.K_I0 is not None and params.theta0 is not None:
            return params.model_copy(update=update)
        start = start_model(context)
        rates = sliding_mode_rates(start, params.bandwidth, params.lam, coordinates)
        K_P0 = params.K_P0
        if K_P0 is None:
            K_P0 = update["K_P0"] = tuple(float(gain) for gain in rates.joint_gain)
        if params.K_I0 is None:
            K_P = gain_vector(K_P0, context.robot.nq, "controller.K_P0")
            update["K_I0"] = tuple(float(g) for g in K_P * rates.inner * INTEGRAL_FRACTION)
        if params.theta0 is None:
            n_rules = len(_membership_functions(params.membership))
            holding = start.holding_torque  # τ_0 = −T θ0: θ0 = −T⁻¹ τ_0
            if coordinates == "inertia":
                holding = np.linalg.solve(inertia_coordinates(start), holding)
            update["theta0"] = tuple((float(-torque),) * n_rules for torque in holding)
        return params.model_copy(update=update)

    def reset(self) -> None:
        """Table 2 initial values for θ̂, ê, K_P, K_I; zero integrals, W and τ."""
        super().reset()
        n = self.robot.nq
        self.adapted[:] = 0.0
        self.adapted_matrices[:] = 0.0
        self.theta_hat[:] = self._theta0
        self.e_hat[:] = float(self.params.e_hat0)
        self.K_P[:] = _initial_gain(self.params.K_P0, n, "controller.K_P0")
        self.K_I[:] = _initial_gain(self.params.K_I0, n, "controller.K_I0")
        self._tau[:] = 0.0

    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Measure, then s → τ → adaptation → integrals as one kernel (:func:`afsmc_step`).

        The same kernels as :meth:`sliding_variable`, :meth:`control_law` and :meth:`adapt`;
        the returned torque is the controller's buffer, overwritten by the next call.
        """
        if self._fixed_surface_step is not None:  # d̂, K̂ fixed: one kernel measures too
            self._update_state(q, v, False)  # the Pinocchio calls; the kernel does the rest
            sliding = self.last = self.sliding
            sliding.t, sliding.row = t, self._grid_row(t)
            afsmc_step_on_fixed_surface(q, v, force_world, sliding.row, *self._fixed_surface_step)
        else:
            sliding = self.measure(t, q, v, force_world, measured_task)
            afsmc_measured_step(sliding.row, self.workspace, self.indices, sliding.feedback.K_hat)
            self.last = sliding
        if self.friction_compensation is not None:  # at q̇_r = q̇ − s
            self.friction_compensation.add_at_reference(sliding.state.v, sliding.s, self._tau)
        return self._tau

    def control_law(self, sliding: SlidingVariable) -> np.ndarray:
        """Eqs. (42)-(43): τ = −T (θ̂ᵀW(σ) + K_P σ + K_I ∫σ), σ = Tᵀ s (T = I: per joint).

        Plus the friction compensation, when the controller has one.
        """
        n = self.robot.nq
        tau, sigma, u = np.empty(n), np.empty(n), np.empty(n)
        coupled = float(self.law_settings[COUPLED])
        law_coordinates(sliding.s, self.T, coupled, sigma)
        afsmc_torque(
            sigma, self.fuzzy.rules, self.adapted, self.adapted_matrices,
            float(self.params.sign), tau, self.T, coupled, u,
        )  # fmt: skip
        if self.friction_compensation is not None:
            self.friction_compensation.add_at_reference(sliding.state.v, sliding.s, tau)
        return tau

    def adapt(self, sliding: SlidingVariable) -> None:
        """Eq. (44) over one control period on σ = Tᵀ s, then ∫σ += σ Δt."""
        sigma = np.empty(self.robot.nq)
        law_coordinates(sliding.s, self.T, float(self.law_settings[COUPLED]), sigma)
        afsmc_adapt(
            sigma, self.adapted, self.adapted_matrices, self.fuzzy.n_rules, self.law_settings
        )

    @property
    def joint_damping(self) -> np.ndarray:
        """T diag(K_P) Tᵀ, the robust term's damping of s in joint space now [N·m·s/rad], (n, n)."""
        return self.T @ np.diag(self.K_P) @ self.T.T

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Sliding variables plus the adapted parameters θ̂, ê, K_P, K_I.

        Views of the controller's buffers (the next step overwrites them; copy to keep).
        """
        if self.last is None:
            return {}
        if self._diagnostics is None:  # the same views every step
            self._diagnostics = super().diagnostics()
            self._diagnostics.update(
                self.workspace_views(
                    self.workspace,
                    theta_hat=self.theta_hat,
                    e_hat=self.e_hat,
                    K_P=self.K_P,
                    K_I=self.K_I,
                )
            )
        return self._diagnostics


def _membership_functions(
    membership: str | tuple[MembershipFunction, ...],
) -> tuple[MembershipFunction, ...]:
    """The membership functions of a preset name or an explicit list (at least two)."""
    if not isinstance(membership, str):
        if len(membership) < 2:
            raise ConfigError(
                "controller.membership",
                f"has {len(membership)} membership function(s): a TSK rule base needs at "
                f"least two (or a preset: {', '.join(MEMBERSHIP_PRESETS)})",
            )
        return membership
    if membership not in MEMBERSHIP_PRESETS:
        raise ConfigError(
            "controller.membership",
            f"unknown preset '{membership}' "
            f"(known: {', '.join(MEMBERSHIP_PRESETS)} or a list of functions)",
        )
    return MEMBERSHIP_PRESETS[membership]


def _initial_theta(theta0: Any, n: int, n_rules: int) -> np.ndarray:
    """θ̂(0) of shape (n, n_rules) from one list of n_rules values (every joint) or n lists."""
    theta = np.asarray(theta0, dtype=float)
    if theta.ndim == 1:
        theta = np.tile(theta, (n, 1))
    if theta.shape != (n, n_rules):
        raise ConfigError(
            "controller.theta0",
            f"has shape {list(theta.shape)}: give {n_rules} values (one per membership "
            f"function) or {n} lists of {n_rules} (one per joint)",
        )
    return theta


def _initial_gain(value: float | tuple[float, ...] | None, n: int, key: str) -> np.ndarray:
    """One initial gain per joint from a scalar (broadcast) or a list of n values, all ≥ 0.

    A light wrist joint needs a far smaller gain than a heavy shoulder: K_P Δt / M_jj must
    stay well below 2 for the discrete loop to be stable.
    """
    gain = gain_vector(value, n, key)
    if np.any(gain < 0):
        raise ConfigError(key, f"gains must be >= 0, got {gain.tolist()}")
    return gain
