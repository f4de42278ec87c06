"""Adaptive fuzzy sliding-mode controller, Theorem 1 (eqs. 42-44).

The law acts per coordinate of σ = Tᵀ s
(:mod:`~afsmc_pin.controllers.sliding_mode.law_coordinates`, shared with the ideal law and
SMC). With T = I (``coordinates: joints``, the paper's) σ = s and the law is per joint. With
``coordinates: inertia``, T = M̂₀^{1/2} diag(m_j)^{-1/2} (M̂₀ = M̂(q0)), the kinetic energy is
½ Σ_j m_j σ_j² and the robust term's damping T diag(K_P) Tᵀ = κ M̂₀: every mode of the
velocity loop at κ, where per-joint gains leave a mode of two nearly aligned joint axes
100 times slower. Theorem 1 holds in σ unchanged: τ = −T u(σ) gives sᵀτ = −σᵀu, and
sᵀ(z + JᵀF̄) = σᵀ T⁻¹(z + JᵀF̄), so each u_j(σ_j) meets the torque T⁻¹(z + JᵀF̄) along its
own coordinate (``docs/theory/aligned_axes.md``).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import Gain, gain_vector
from afsmc_pin.controllers.gains.model_gains import (
    INTEGRAL_FRACTION,
    inertia_coordinates,
    sliding_mode_rates,
    start_model,
)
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
from afsmc_pin.controllers.sliding_mode.sliding_mode_controller import (
    SlidingModeController,
    SlidingModeParams,
    advance_surfaces,
    sliding_mode_layout,
    sliding_variable_into,
)
from afsmc_pin.controllers.sliding_mode.tsk_fuzzy import (
    MEMBERSHIP_PRESETS,
    RULE_ROWS,  # noqa: F401 - named in AFSMCLaw
    MembershipFunction,
    TSKFuzzy,
    fuzzy_output,
    fuzzy_weights,
)
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.workspace import carve, copy_vector, fill_vector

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


class AFSMCState(NamedTuple):
    """AFSMC's adapted state, per coordinate of σ (own = n_r, the number of fuzzy rules).

    The logged signals: they lie next to the sliding variable's (:func:`sliding_mode_layout`).
    """

    theta_hat: Any = ("n", "own")  # θ̂ of eqs. (37), (44)
    W: Any = ("n", "own")  # W(σ) of eq. (31), from the torque, for eq. (44)
    e_hat: Any = "n"  # ê (adapted, never in the law: ERRATA 4)
    K_P: Any = "n"
    K_I: Any = "n"
    s_integral: Any = "n"  # ∫σ


class AFSMCLaw(NamedTuple):
    """The rest of AFSMC's buffers: the rule base, its settings, τ, and σ = Tᵀ s, u, T."""

    rules: Any = ("RULE_ROWS", "own")
    settings: Any = "LAW_SETTINGS"
    tau: Any = "n"
    coordinates: Any = CoordinateBuffers


#: AFSMC's workspace (:func:`~afsmc_pin.workspace.carve`): the sliding-mode parts and its own.
AFSMCWorkspace = sliding_mode_layout("AFSMCWorkspace", __name__, AFSMCState, AFSMCLaw)


@kernel(inline=True)
def afsmc_torque(s, rules, state, sign, tau, T, coupled, u):
    """Eqs. (42)-(43) into ``tau``: τ = −sign T (θ̂ᵀW(σ) + K_P σ + K_I ∫σ); W (eq. 31) is kept.

    ``s`` is σ = Tᵀ s (:func:`law_coordinates`), ``state`` the :class:`AFSMCState`; where
    not ``coupled`` T = I and the product is skipped (``u`` is then unused).
    """
    n = s.size
    fuzzy_weights(s, rules, state.W)
    fuzzy_output(state.theta_hat, state.W, tau)  # eq. (37)
    for j in range(n):
        robust = state.K_P[j] * s[j] + state.K_I[j] * state.s_integral[j]  # eq. (43)
        tau[j] = -sign * (tau[j] + robust)
    if coupled != 0.0:  # τ = T u, u the law of each coordinate σ_j
        copy_vector(u, tau)
        fill_vector(tau, 0.0)
        add_joint_torque(T, u, tau)


@kernel(inline=True)
def afsmc_adapt(s, state, settings):
    """Eq. (44) over one period Δt with the W of the torque, then ∫σ += σ Δt.

    ``s`` is σ (:func:`law_coordinates`; s itself for ``coordinates: joints``), ``state``
    the :class:`AFSMCState`:
    θ̂_j += Δt γ1 σ_j W_j;  ê_j += Δt γ2 |σ_j|;  [K_Pj, K_Ij] += Δt γ3 σ_j [σ_j, ∫σ_j].
    """
    theta, W, e_hat, K_P, K_I = state.theta_hat, state.W, state.e_hat, state.K_P, state.K_I
    s_integral = state.s_integral
    dt = settings[PERIOD]
    gamma1, gamma2, gamma3 = settings[GAMMA1], settings[GAMMA2], settings[GAMMA3]
    for j in range(s.size):
        for r in range(theta.shape[1]):
            theta[j, r] = theta[j, r] + dt * gamma1 * s[j] * W[j, r]
        e_hat[j] = e_hat[j] + dt * gamma2 * abs(s[j])
        K_P_rate = gamma3 * s[j] * s[j]
        K_I_rate = gamma3 * s[j] * s_integral[j]
        K_P[j] = K_P[j] + dt * K_P_rate
        K_I[j] = K_I[j] + dt * K_I_rate
        s_integral[j] = s_integral[j] + dt * s[j]


@kernel
def afsmc_step(
    t, q, v, measured_wrench, row, checks, workspace, indices, joint_jacobians,
    frame_translation, frame_rotation,
):  # fmt: skip
    """One AFSMC control step in one compiled call: the only compiled copy of the law.

    With ``checks`` it first checks the caller's (t, q, q̇, wrench) and stages them in the
    workspace's ``inputs``
    (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_inputs`), and
    returns their code at once if it refused them; without, they were checked in
    Python (:meth:`AFSMC.control_step`). Where the index array says so (d̂, K̂ known before
    the measurement) it then measures
    (:func:`~afsmc_pin.controllers.measurement.feedback.measure_on_fixed_surface`, from q, q̇, F̄ and
    Pinocchio's joint Jacobians and frame placement); without, the measurement was made in
    Python (:meth:`AFSMC.measure`: an online estimate's K̂, a curved surface's, copied into
    the workspace) and q, q̇, F̄ are not read. Then s (eqs. 13, 16), σ = Tᵀ s, τ
    (eqs. 42-43), the adaptation (eq. 44) and the surfaces' integrals, on the views of
    :data:`AFSMCWorkspace`. Returns the checks' code (``ACCEPTED`` without them).
    """
    index = index_views(indices)
    dims, columns, rows = index.dims, index.columns, index.rows
    ws = carve(AFSMCWorkspace, workspace, 0, dims)[0]
    code, q, v, force = step_inputs(checks, t, q, v, measured_wrench, ws.inputs)
    if not accepted(code):
        return code
    state = state_views(ws.state, dims.n, dims.m)
    feedback, law = ws.feedback, ws.rest
    if index.measure:
        measure_on_fixed_surface(
            feedback, state.kinematics, state.kinematic_matrices, q, v, joint_jacobians,
            frame_translation, frame_rotation, columns, rows, state.orientation_origin, force,
        )  # fmt: skip
    sliding_variable_into(
        ws.sliding, ws.projectors, state.J, feedback.x, feedback.xdot, state.q, state.v,
        feedback.force, feedback.K_hat, ws.table, row, ws.integrals, ws.settings, rows,
    )  # fmt: skip
    coupled, coordinates = law.settings[COUPLED], law.coordinates
    law_coordinates(ws.sliding.s, coordinates.T, coupled, coordinates.sigma)
    afsmc_torque(coordinates.sigma, law.rules, ws.signals, law.settings[SIGN], law.tau,
                 coordinates.T, coupled, coordinates.u)  # fmt: skip
    afsmc_adapt(coordinates.sigma, ws.signals, law.settings)
    advance_surfaces(ws.integrals, ws.sliding, law.settings[PERIOD])
    return code


class AFSMCParams(SlidingModeParams):
    """AFSMC design parameters; the paper's Table 2 is ``configs/paper/nominal.yaml``.

    ``gamma`` = (γ_j1, γ_j2, γ_j3) of eq. (44), the same for every joint. ``membership`` is a
    preset name (``paper_steep``: eq. 56 read as MATLAB's sigmf with slope 50, the default;
    ``paper_as_printed``) or a list of membership functions. ``theta0`` has one entry per
    membership function (shared by every joint) or one such list per joint. ``sign`` = +1 is
    the stable law τ = −(θ̂ᵀW + K_P s + K_I ∫s); −1 flips the overall sign (ERRATA: it
    diverges; kept to demonstrate the guard).

    ``coordinates`` (every sliding-mode law's, :class:`SlidingModeParams`) is what the law
    acts on, per coordinate of σ = Tᵀ s (module docstring): ``joints`` (T = I, σ = s: the
    paper's law, per joint) or ``inertia``. Left out, it is ``inertia`` when K_P0 is derived
    and ``joints`` when the config gives K_P0. The gains, θ̂, ê and ∫σ are per coordinate.

    Left out (None), the initial gains come from the estimated model at q0 (see
    :mod:`~afsmc_pin.controllers.gains.model_gains`): K_P0_j = κ m_j, the inner rate κ times the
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
    (per-joint coordinates, measured before ``inertia`` became the default) the derived K_I0
    (κ = 265 1/s, λ = 10 1/s: ω ≈ 8.8 rad/s predicted for one joint)
    stick-slips between 8.3 and 11.9 N at 0.78 Hz, and ``K_I0: 0`` removes the cycle
    (``afsmc-pin friction``). K_I0 = 0 is not the default: without the PI pair s converges
    only as fast as θ̂ adapts, and on arms without friction the force error over the last
    2 s of the acceptance runs grows to 14 % (asr_twodof), 11 % (kinova) and 5.4 %
    (panda_table_circle). Where friction is known, ``friction_compensation`` removes the
    cycle instead (docs: user/joint_friction.md, theory/joint_friction.md).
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

    Workspace = AFSMCWorkspace

    def __init__(self, context: ControllerContext, params: AFSMCParams) -> None:
        super().__init__(context, params)
        params = self.params
        functions = _membership_functions(params.membership)
        n, n_rules = self.robot.nq, len(functions)
        #: the adapted state θ̂, W, ê, K_P, K_I, ∫σ (:class:`AFSMCState`) and the rule base,
        #: the law's settings, τ, σ = Tᵀ s, a scratch and T (:class:`AFSMCLaw`)
        state, law = self.buffers.signals, self.buffers.rest
        self.law_settings, self._tau = law.settings, law.tau
        self.sigma, self.T = law.coordinates.sigma, law.coordinates.T
        self.fuzzy = TSKFuzzy(functions, law.rules)
        self.theta_hat, self._W, self.e_hat = state.theta_hat, state.W, state.e_hat
        self.K_P, self.K_I, self.s_integral = state.K_P, state.K_I, state.s_integral
        self._theta0 = _initial_theta(params.theta0, n, n_rules)
        self.law_settings[[PERIOD, SIGN]] = self.period, params.sign
        self.law_settings[[GAMMA1, GAMMA2, GAMMA3]] = params.gamma
        #: T of σ = Tᵀ s (module docstring): I for ``coordinates: joints``
        self.T[:] = coordinate_matrix(params.coordinates, context)
        self.law_settings[COUPLED] = float(params.coordinates == "inertia")
        self._diagnostics: dict[str, np.ndarray] | None = None
        self._update_state, self._grid_row = self.feedback.state.update, self.references.row
        joint_jacobians, frame_translation, frame_rotation, _ = self.feedback.state.pinocchio_views
        #: the arrays of :func:`afsmc_step` after (t, q, v, wrench, row, checks)
        self._step_arrays = (
            self.workspace,
            self.indices,
            joint_jacobians,
            frame_translation,
            frame_rotation,
        )
        self.use_step(
            afsmc_step, self._step_arrays, self.measures_in_kernel, self.sliding,
            self._update_state, self._grid_row,
        )  # fmt: skip
        self.reset()

    def own_index(self) -> int:
        """The number of fuzzy rules n_r."""
        return len(_membership_functions(self.params.membership))

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_P0, K_I0, θ0 and the coordinates left out: from the model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        coordinates = law_coordinates_for(params.coordinates, params.K_P0 is None)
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
        for part in self.buffers.signals:
            part[...] = 0.0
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

        The returned torque is the controller's buffer, overwritten by the next call.
        """
        if self.measures_in_kernel:  # d̂, K̂ fixed: the kernel measures too
            self._update_state(q, v, False)  # the Pinocchio calls; the kernel does the rest
            sliding = self.last = self.sliding
            sliding.t, sliding.row = t, self._grid_row(t)
            afsmc_step(t, q, v, force_world, sliding.row, False, *self._step_arrays)
        else:
            sliding = self.measure(t, q, v, force_world, measured_task)
            self.feedback.buffers.K_hat[:] = sliding.feedback.K_hat  # this measurement's
            afsmc_step(t, q, v, force_world, sliding.row, False, *self._step_arrays)
            self.last = sliding
        if self.friction_compensation is not None:  # at q̇_r = q̇ − s
            self.compensate_friction()
        return self._tau

    def compensate_friction(self) -> None:
        """Add the model's joint friction to τ at q̇_r = q̇ − s (after a checked step)."""
        sliding = self.sliding
        self.friction_compensation.add_at_reference(sliding.state.v, sliding.s, self._tau)

    @property
    def joint_damping(self) -> np.ndarray:
        """T diag(K_P) Tᵀ, the robust term's damping of s in joint space now [N·m·s/rad], (n, n)."""
        return joint_damping(self.T, self.K_P)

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
