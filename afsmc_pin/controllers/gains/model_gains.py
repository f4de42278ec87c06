"""Gains from the controller's estimated model at the initial state: the shared algebra.

Every controller fills the gains a config leaves out (``None``) from what it knows before
the first step (:class:`ControllerContext`): its estimated model at q0, the control period
Δt, the estimated stiffness k̂ and the force direction d̂. One knob, the task bandwidth ω_b
[1/s] (``controller.bandwidth``, default 10), sets how fast force and position
errors are to decay; everything else follows from the model:

- **Joint inertia felt by joint j** with the others free, m_j = 1 / (M̂⁻¹)_jj [kg·m²]: the
  smallest inertia a torque on joint j meets (a light wrist gets a small gain).
- **Sampled-loop bound.** A velocity loop τ = −D (q̇ − q̇_r) around M q̈ = τ, sampled every
  Δt with a zero-order hold, is stable iff μ_max Δt < 2, μ_max the largest generalised
  eigenvalue of (D, M̂) (eigenvalues of M̂⁻¹D). Derived gains keep
  μ_max Δt ≤ :data:`SAMPLED_LOOP_MARGIN` = 0.5, a quarter of the bound (discrete pole at 0.5).
- **Inner rate** κ [1/s] of the sliding-mode laws: D = κ diag(m_j), κ = κ_max from the
  bound above. The outer rate λ of eq. (13) must stay well below the inner one:
  λ = min(ω_b, κ / :data:`LOOP_SEPARATION`).
- **Coupled modes.** Per-joint gains D = κ diag(m_j) put M̂⁻¹D's modes anywhere between
  κ m_j-scaled extremes: where two joint axes nearly align, the two joints turning together
  move the whole distal arm (inertia I_b) while each m_j is only the small inertia I_a
  between them, and that mode's rate is about κ I_a / (2 I_b) (2.5 s⁻¹ against κ = 246 s⁻¹
  on an xArm 7 with joint 2 at 0.04 rad). No diagonal D fixes it: the spread of M̂⁻¹D over
  diagonal D is bounded below by M̂'s coupling, about 4 I_b / I_a. The inertia coordinates
  σ = Tᵀ s, T = M̂^{1/2} diag(m_j)^{-1/2} (:func:`inertia_coordinates`) keep the gain κ m_j
  of each coordinate and make the damping T diag(κ m_j) Tᵀ = κ M̂: every mode at κ, and
  κ_max = 0.5/Δt.
- **Task-space gains in the task-space inertia** (Khatib's operational space; the task-space
  analogue of the inertia coordinates). The contact holds d̂, so the free directions move on
  the task-space inertia restricted to them, Λ_f = Bᵀ Λ̂ B (B an orthonormal basis of the
  range of S_x = I − d̂d̂ᵀ), and a free-direction spring K and damper D have the modes
  K_f φ = μ Λ_f φ, K_f = Bᵀ K B. Per-axis gains m_i ω² on m_i = 1/(J M̂⁻¹ Jᵀ)_ii
  (:attr:`StartModel.task_axis_inertia`) put μ at ω² only where Λ̂ is diagonal: TIAGo at q0
  has diag Λ̂ = 1.7 … 5.7e-5 against m_i = 0.70 … 4.0e-6 and √μ = 5.2, 9.8, 24.8, 34, 50.6
  rad/s against ω = 30 (a 0.8 Hz roll the circle's accelerations drive). The derived gains
  are matrices, K = ω² S_x Λ̂ S_x and D = 2ω S_x Λ̂ S_x (:func:`task_space_gains`): K_f =
  ω² Λ_f, every free mode at ω, critically damped. Through the arm they act as Jᵀ D J: for
  S_x = I, Jᵀ Λ̂ J = M̂^{1/2} P M̂^{1/2} ≤ M̂ in the Loewner order (P the orthogonal projector
  onto the range of M̂^{-1/2} Jᵀ), so μ_max(Jᵀ D J, M̂) ≤ 2ω however light the wrist; with
  the selection, μ_max = 2ω ‖Λ̂^{1/2} S_x Λ̂^{-1/2}‖² (an oblique projector's norm, 1 where d̂
  is an eigenvector of Λ̂; 1.16 on TIAGo at q0). The force direction keeps its own damping
  (c_F of the hybrid law, 2 m_F ω of the impedance law) and the one factor f ≤ 1 of the
  sampled-loop bound (:func:`task_space_damping_limit`) covers both.
- **Task-space inertia** Λ = (J M̂⁻¹ Jᵀ)⁻¹ and the inertia along the force direction,
  m_F = 1 / (d̂ᵀ J M̂⁻¹ Jᵀ d̂) [kg]; with k̂ they give the contact frequency
  ω_c = √(k̂ / m_F), which the period must resolve (ω_c Δt ≤ :data:`CONTACT_RESOLUTION`).
- **Initial torque** τ_0 = Ĝ(q0) + J_linᵀ d̂ F_d(0): holding the arm against gravity and
  pressing with the initial set-point from the first step (no drop before an integrator
  catches up).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.controllers.controller import ControllerContext
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_state import RobotState

#: Largest μ_max Δt of a derived velocity loop (the sampled-loop bound is 2).
SAMPLED_LOOP_MARGIN = 0.5
#: Ratio of the inner (velocity-loop) rate to the outer (task-error) rate.
LOOP_SEPARATION = 20.0
#: Integral rate of the AFSMC PI term as a fraction of the inner rate: K_I = K_P κ / 4
#: (M ṡ = −K_P s − K_I ∫s critically damped for K_P = κ M).
INTEGRAL_FRACTION = 0.25
#: Position-loop natural frequency of the task-space baselines, in units of ω_b.
POSITION_BANDWIDTH_RATIO = 3.0
#: How far a derived position integral stays below the rate at which its PID loop loses
#: stability (:func:`position_integral_rate`).
INTEGRAL_STABILITY_MARGIN = 6.0
#: Largest ω_c Δt before the period is too long to resolve the contact oscillation.
CONTACT_RESOLUTION = 0.5
#: Model error a derived switching gain K_p is sized to reject, as a fraction of the model's
#: own torque at the task (the paper's masses ×0.9: |ΔG| = 0.1 |G|) (:func:`switching_gain`).
MODEL_ERROR_FRACTION = 0.1
#: The task's force tolerance as :class:`~afsmc_pin.experiments.config.TaskCriteria` defaults
#: it: 5 % of |F_d|, at least 0.5 N; a sign relay's force ripple is kept to
#: :data:`CHATTER_TOLERANCE_FRACTION` of it (:func:`switching_gain`).
FORCE_TOLERANCE_FRACTION, FORCE_TOLERANCE_MIN = 0.05, 0.5
CHATTER_TOLERANCE_FRACTION = 0.2
#: How far a derived force integral k_iF stays below the largest one that no contact
#: stiffness destabilises (:func:`force_integral_rate`).
FORCE_INTEGRAL_MARGIN = 2.0


class StartModel(NamedTuple):
    """What the controller's estimated model says at the initial state (q0, q̇ = 0).

    Shapes: n joints, m task coordinates.

    Attributes
    ----------
    q : initial joint angles [rad], (n,).
    M : joint-space inertia M̂(q0) [kg·m²], (n, n).
    M_inv : M̂(q0)⁻¹, (n, n).
    G : gravity torque Ĝ(q0) [N·m], (n,).
    J : task Jacobian at q0, (m, n).
    jacobian_linear : world-aligned linear Jacobian of the task frame, (3, n).
    Lambda : task-space inertia (J M̂⁻¹ Jᵀ)⁻¹ (pseudo-inverse near a singularity), (m, m).
    singular_values : σ of J, descending, (m,).
    direction_task : unit force direction d̂ in task coordinates, (m,).
    direction_world : unit force direction d̂ (into the material), world frame, (3,).
    stiffness : k̂ [N/m].
    force_initial : F_d(0) [N].
    period : control period Δt [s].
    """

    q: np.ndarray
    M: np.ndarray
    M_inv: np.ndarray
    G: np.ndarray
    J: np.ndarray
    jacobian_linear: np.ndarray
    Lambda: np.ndarray
    singular_values: np.ndarray
    direction_task: np.ndarray
    direction_world: np.ndarray
    stiffness: float
    force_initial: float
    period: float

    @property
    def joint_inertia(self) -> np.ndarray:
        """m_j = 1 / (M̂⁻¹)_jj, the inertia joint j feels with the others free [kg·m²], (n,)."""
        return 1.0 / np.diag(self.M_inv)

    @property
    def task_axis_inertia(self) -> np.ndarray:
        """1 / (J M̂⁻¹ Jᵀ)_ii, the inertia task axis i feels with the other axes free, (m,).

        The task-space analogue of :attr:`joint_inertia`: a per-axis gain sized on it keeps
        the coupled directions inside the sampled-loop bound (Λ_ii can be far larger).
        """
        return 1.0 / np.diag(self.J @ self.M_inv @ self.J.T)

    @property
    def force_direction_inertia(self) -> float:
        """m_F = 1 / (d̂ᵀ J M̂⁻¹ Jᵀ d̂), the inertia the tool has along d̂ [kg]."""
        d = self.direction_task
        return float(1.0 / (d @ self.J @ self.M_inv @ self.J.T @ d))

    @property
    def contact_frequency(self) -> float:
        """ω_c = √(k̂ / m_F) [rad/s], the tool bouncing on the estimated surface."""
        return float(np.sqrt(self.stiffness / self.force_direction_inertia))

    @property
    def holding_torque(self) -> np.ndarray:
        """τ_0 = Ĝ(q0) + J_linᵀ d̂ F_d(0) [N·m], (n,): holds the start and the first set-point."""
        return self.G + self.jacobian_linear.T @ (self.direction_world * self.force_initial)


def start_model(context: ControllerContext) -> StartModel:
    """Evaluate the controller's estimated model at ``context.initial_q``.

    Raises
    ------
    ConfigError
        If the context has no initial configuration (gains cannot be derived).
    """
    if context.initial_q is None:
        raise ConfigError(
            "controller",
            "gains left out must be derived from the model at the initial state, but the "
            "controller context has no initial_q: give every gain or the initial joints",
        )
    robot, task = context.robot, context.task
    q = np.asarray(context.initial_q, dtype=float)
    state = RobotState(robot, task, q, np.zeros(robot.nq))
    M = state.M
    M_inv = np.linalg.inv(M)
    J = state.J
    singular_values = np.linalg.svd(J, compute_uv=False)
    Lambda = np.linalg.pinv(J @ M_inv @ J.T, rcond=1e-9)
    directions = context.environment.force_directions(state.position_world, task)
    direction_task = directions.K_hat[0] / np.linalg.norm(directions.K_hat[0])
    force_initial = float(context.references.force.sample(0.0).value[0])
    return StartModel(
        q, M, M_inv, state.G, J, state.jacobian_world_aligned[:3], Lambda, singular_values,
        direction_task, directions.direction_world[0], context.environment.stiffness,
        force_initial, float(context.period),
    )  # fmt: skip


def generalised_rates(M: np.ndarray, D: np.ndarray) -> np.ndarray:
    """Generalised eigenvalues of (D, M), ascending [1/s]: the rates of M q̈ = −D q̇'s modes.

    M⁻¹D is similar to the symmetric L⁻¹ D L⁻ᵀ (M = L Lᵀ), so they are real.
    """
    L_inv = np.linalg.inv(np.linalg.cholesky(M))
    return np.linalg.eigvalsh(L_inv @ D @ L_inv.T)


def largest_rate(M: np.ndarray, D: np.ndarray) -> float:
    """μ_max: the largest generalised eigenvalue of (D, M), D symmetric ≥ 0, M > 0 [1/s]."""
    return float(generalised_rates(M, D)[-1])


def smallest_rate(M: np.ndarray, D: np.ndarray) -> float:
    """The slowest mode's rate: the smallest generalised eigenvalue of (D, M) [1/s]."""
    return float(generalised_rates(M, D)[0])


def sampled_rate_limit(M: np.ndarray, D_shape: np.ndarray, period: float) -> float:
    """The largest κ with κ μ_max(D_shape, M) Δt ≤ :data:`SAMPLED_LOOP_MARGIN` [1/s].

    Parameters
    ----------
    M : joint-space inertia [kg·m²], (n, n).
    D_shape : joint-space damping per unit rate [kg·m²], (n, n), symmetric ≥ 0.
    period : control period Δt [s].
    """
    return SAMPLED_LOOP_MARGIN / (largest_rate(M, D_shape) * period)


def inertia_coordinates(start: StartModel) -> np.ndarray:
    """T = M̂^{1/2} diag(m_j)^{-1/2} at q0: the coordinates σ = Tᵀ s of a decoupled law, (n, n).

    M̂^{1/2} is the symmetric square root (M̂ = M̂^{1/2} M̂^{1/2}) and m_j =
    :attr:`StartModel.joint_inertia`. Then sᵀ M̂ s = Σ_j m_j σ_j² (the kinetic energy is
    diagonal in σ with the inertias m_j), a law u_j = κ m_j σ_j per coordinate damps
    with τ = T u = κ M̂ s (every mode of M̂⁻¹ at κ), and T = I where M̂ is diagonal.
    """
    eigenvalues, eigenvectors = np.linalg.eigh(start.M)
    root = eigenvectors @ np.diag(np.sqrt(eigenvalues)) @ eigenvectors.T
    return root / np.sqrt(start.joint_inertia)[np.newaxis, :]


class SlidingModeRates(NamedTuple):
    """Rates of the sliding-mode laws derived from the model.

    Attributes
    ----------
    inner : κ [1/s], the velocity-loop rate: gains K = κ m_j.
    lam : λ of eq. (13) [1/s].
    joint_gain : κ m_j [N·m·s/rad], (n,).
    """

    inner: float
    lam: float
    joint_gain: np.ndarray


def sliding_mode_rates(
    start: StartModel, bandwidth: float, lam: float | None = None, coordinates: str = "joints"
) -> SlidingModeRates:
    """κ, λ and the gains κ m_j of a sliding-mode law's coordinates (module docstring).

    Parameters
    ----------
    start : the estimated model at q0.
    bandwidth : ω_b [1/s].
    lam : λ if the config gives it [1/s] (κ then aims at LOOP_SEPARATION max(ω_b, λ)).
    coordinates : ``joints`` (damping κ diag(m_j)) or ``inertia`` (κ M̂,
        :func:`inertia_coordinates`): the shape whose sampled-loop bound sets κ.
    """
    inertia = start.joint_inertia
    shape = start.M if coordinates == "inertia" else np.diag(inertia)
    inner = sampled_rate_limit(start.M, shape, start.period)
    derived_lam = min(bandwidth, inner / LOOP_SEPARATION) if lam is None else lam
    return SlidingModeRates(inner, derived_lam, inner * inertia)


def task_space_damping_limit(start: StartModel, damping_task: np.ndarray) -> float:
    """Factor (≤ 1) that brings a task-space damping inside the sampled-loop bound.

    Parameters
    ----------
    start : the estimated model at q0.
    damping_task : task-space damping matrix D_x [N·s/m], (m, m); it acts in joint space as
        Jᵀ D_x J.
    """
    D_joint = start.J.T @ damping_task @ start.J
    rate = largest_rate(start.M, D_joint)
    if rate <= 0:
        return 1.0
    return min(1.0, SAMPLED_LOOP_MARGIN / (rate * start.period))


class TaskSpaceGains(NamedTuple):
    """Critically damped task-space gains in the task-space inertia, inside the sampled bound.

    Attributes
    ----------
    stiffness : K = (ω f)² S Λ̂ S [N/m, N·m/rad], (m, m), S the selection.
    damping : D = 2 ω f S Λ̂ S [N·s/m, N·m·s/rad], (m, m).
    force_damping : the damping along the force direction, times f [N·s/m].
    scale : f ≤ 1, the factor on ω the sampled-loop bound imposed [-].
    """

    stiffness: np.ndarray
    damping: np.ndarray
    force_damping: float
    scale: float


def task_space_gains(
    start: StartModel,
    omega: float,
    force_damping: float = 0.0,
    selection: np.ndarray | None = None,
) -> TaskSpaceGains:
    """Spring and damper of natural frequency ω on the task-space inertia (module docstring).

    K = ω² S Λ̂ S and D = 2ω S Λ̂ S act on the axes ``selection`` S keeps (the free
    directions of a hybrid law; all axes if None): every mode of K_f φ = μ Λ_f φ at ω. With
    ``force_damping`` along d̂, the joint-space damping Jᵀ (D + c d̂d̂ᵀ) J is kept inside the
    sampled-loop bound by scaling ω (and the force damping) by one factor f ≤ 1.

    Parameters
    ----------
    start : the estimated model at q0.
    omega : natural frequency ω [rad/s].
    force_damping : damping along the force direction d̂ [N·s/m].
    selection : projector onto the axes the spring and damper act on, (m, m).
    """
    m = start.Lambda.shape[0]
    S = np.eye(m) if selection is None else selection
    inertia = S @ start.Lambda @ S.T
    inertia = 0.5 * (inertia + inertia.T)
    d = start.direction_task
    damping_task = 2.0 * omega * inertia + force_damping * np.outer(d, d)
    scale = task_space_damping_limit(start, damping_task)
    return TaskSpaceGains(
        inertia * (omega * scale) ** 2, 2.0 * omega * scale * inertia, force_damping * scale, scale
    )


def position_integral_rate(
    start: StartModel,
    stiffness: np.ndarray,
    damping: np.ndarray,
    selection: np.ndarray,
    bandwidth: float,
) -> float:
    """ω_i [1/s] of a free-direction integral K_I = ω_i K_P: min(ω_b, c μ_min / 6).

    On the free directions (B an orthonormal basis of the range of ``selection``) the PID
    loop is Λ_f ẍ + D_f ẋ + K_f x + ω_i K_f ∫x, with Λ_f = Bᵀ Λ̂ B, K_f = Bᵀ K_P B, D_f =
    Bᵀ K_D B. Where D_f = c K_f (the derived gains: c = 2/ω_p), each mode φ of
    K_f φ = μ Λ_f φ is the PID axis s³ + cμ s² + μ s + μ ω_i, stable (Routh) iff ω_i < cμ;
    the same bound keeps a Coulomb relay on the axis velocity from a stick-slip cycle (the
    loop m p + K_D + K_P/p + K_I/p² is real and negative at ω² = μ only for ω_i > cμ).
    :data:`INTEGRAL_STABILITY_MARGIN` below the slowest mode: ω_i = min(ω_b, c μ_min / 6), c
    the smallest generalised eigenvalue of (D_f, K_f) (min_i K_D,i / K_P,i for per-axis
    gains; exact where D = cK). With the derived gains in the task-space inertia
    (:func:`task_space_gains`) μ = ω_p² on every free mode and c μ / 6 = ω_p / 3 = ω_b. With
    per-axis gains on 1/(J M̂⁻¹ Jᵀ)_ii the coupled translation-rotation modes of a 7-joint arm
    sit far lower (Panda at q0 of panda_table_circle: μ_min = 42 1/s² against ω_p² = 900),
    where ω_i = ω_b made the loop unstable (contact lost at 4.4 s).

    Parameters
    ----------
    start : the estimated model at q0.
    stiffness, damping : K_P and K_D [N/m, N·s/m], (m, m).
    selection : projector onto the free directions (S_x = I − d̂d̂ᵀ), (m, m).
    bandwidth : ω_b [1/s], the rate the integral is asked for.
    """
    values, vectors = np.linalg.eigh(selection)
    basis = vectors[:, values > 0.5]
    if basis.shape[1] == 0:
        return float(bandwidth)
    K_f, D_f = basis.T @ stiffness @ basis, basis.T @ damping @ basis
    if np.linalg.eigvalsh(K_f)[0] <= 1e-12 * max(float(np.max(np.abs(K_f))), 1e-300):
        return float(bandwidth)  # a free direction without a spring: no PID loop to keep
    ratio = float(generalised_rates(K_f, D_f)[0])
    try:
        mu_min = float(generalised_rates(basis.T @ start.Lambda @ basis, K_f)[0])
    except np.linalg.LinAlgError:  # Λ̂ singular on the free directions: per axis
        free = np.flatnonzero(np.abs(selection).sum(axis=1) > 0)
        mu_min = float(np.min(np.diag(stiffness)[free] / start.task_axis_inertia[free]))
    return float(min(bandwidth, ratio * mu_min / INTEGRAL_STABILITY_MARGIN))


def translational_stiffness(stiffness: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """K_t = K − K R (R K R)⁺ R K: the stiffness the translations feel with the rotations free.

    The Schur complement of the rotational block (R the 0/1 diagonal selecting the rotation
    axes) sits in the translational rows and columns only, and 0 ≤ K_t ≤ K in the Loewner
    order ([K R; R K R] (R K R)⁺ [R K, R K R] ≥ 0). With K = ω_p² Λ_f on the free directions,
    an integral K_I = ω_i K_t then keeps every mode's Routh condition of
    :func:`position_integral_rate` (the generalised eigenvalues of (K_I, Λ_f) stay ≤ ω_i ω_p²),
    while it holds the path (the translations) only: on the xArm 7, whose URDF declares joint
    friction, an integral on the rotations ratcheted the self-motion through the wrist's
    friction (20 s: 37 mrad/min with K_I on the rotations alone, 0 on the translations).

    Parameters
    ----------
    stiffness : K [N/m, N·m/rad], (m, m), symmetric ≥ 0.
    rotation : True for the rotation axes, (m,).
    """
    R = np.diag(np.asarray(rotation, dtype=float))
    coupling = stiffness @ R
    return stiffness - coupling @ np.linalg.pinv(R @ stiffness @ R, rcond=1e-12) @ coupling.T


def force_integral_limit(
    start: StartModel,
    stiffness: np.ndarray,
    damping: np.ndarray,
    integral: np.ndarray | None = None,
) -> float:
    """The largest force-integral gain k_iF [1/s] that no contact stiffness k > 0 destabilises.

    With Ĉq̇ + Ĝ and the reference's acceleration compensated the task-space loop is
    Λ̂ ẍ̃ + D ẋ̃ + K x̃ = −d̂ (F̃ + k_iF ∫F̃) with F̃ = k p, p = d̂ᵀ x̃ the indentation: a force
    integral on a contact is an integral on p times k. With h(s) = Λ̂ s² + D s + K in an
    orthonormal basis (B, d̂), B across d̂, the free rows give x̃_f = −h_ff⁻¹ h_fd p and d̂'s
    row the scalar loop H(s) + k (1 + k_iF / s) = 0, H = h_dd − h_df h_ff⁻¹ h_fd the arm as
    the force loop meets it (passive: Re(H(jν)/jν) ≥ 0). A root on the imaginary axis at
    s = jν needs k = −Re H(jν) and k_iF = −ν Im H / Re H; below the smallest such k_iF
    over ν (where Re H < 0) no k puts a root on the axis, and k_iF → 0 is stable, so the
    loop is stable for every contact. For the derived gains (K = ω² S Λ̂ S, D = 2ω S Λ̂ S +
    c d̂d̂ᵀ, every free mode at ω) it is, with r = Λ̂_dd − m_F ≥ 0,

        Re H = −ν² [m_F + r ω² (ω² + 3ν²) / (ω² + ν²)²],  Im H = ν [c + 2ω r ν⁴ / (ω² + ν²)²]:

    below ω the free springs hold the free directions and d̂ moves Λ̂_dd (up to 9/8 of it),
    above ω only m_F; the scalar test k_iF < c/m_F sees only the second. Where d̂ is no
    eigenvector of Λ̂ (KR210 at q0: Λ̂_dd = 545 kg, m_F = 34 kg, c = 1020 N·s/m, ω = 14.9
    rad/s) a contact whose mode √(k/Λ̂_dd) falls below ω needs k_iF < c/Λ̂_dd: the bound is
    1.85 1/s (6.98 1/s at k = 10⁵ N/m, where k_iF = 10 oscillated at 2.3 Hz). Where d̂ is an
    eigenvector (r = 0) it is c/m_F for every k.

    A proportional force gain k_pF (the hybrid law) only scales the contact: H + k (1 + k_pF)
    (1 + k_iF / ((1 + k_pF) s)), so its bound is (1 + k_pF) times this one.

    Parameters
    ----------
    start : the estimated model at q0.
    stiffness, damping : the task force's K and D as the law applies them, −K x̃ − D ẋ̃
        [N/m, N·s/m], (m, m).
    integral : a position integral's K_I, −K_I ∫x̃ [N/(m·s)], (m, m), if the law has one.
    """
    d = start.direction_task
    values, vectors = np.linalg.eigh(np.eye(len(d)) - np.outer(d, d))
    Q = np.column_stack([vectors[:, values > 0.5], d])
    zero = np.zeros_like(stiffness)
    inertia, spring, damper, summed = (
        Q.T @ A @ Q
        for A in (start.Lambda, stiffness, damping, zero if integral is None else integral)
    )
    nu = np.geomspace(1e-3, np.pi / start.period, 4000)[:, None, None]
    h = -(nu**2) * inertia + 1j * nu * damper + spring + summed / (1j * nu)
    nu = nu[:, 0, 0]
    f = inertia.shape[0] - 1
    H = h[:, f, f]
    if f > 0:
        try:
            coupling = np.linalg.solve(h[:, :f, :f], h[:, :f, f:])
        except np.linalg.LinAlgError:  # Λ̂ singular across d̂ (its pseudo-inverse)
            coupling = np.linalg.pinv(h[:, :f, :f]) @ h[:, :f, f:]
        H = H - (h[:, f:, :f] @ coupling)[:, 0, 0]
    crossing = H.real < 0
    if not np.any(crossing):
        return float("inf")
    return float(np.min(-nu[crossing] * H.imag[crossing] / H.real[crossing]))


def force_integral_rate(
    start: StartModel, stiffness: np.ndarray, damping: np.ndarray, bandwidth: float
) -> float:
    """k_iF = min(ω_b, k_iF,max / :data:`FORCE_INTEGRAL_MARGIN`) [1/s].

    k_iF,max from :func:`force_integral_limit`, the bound over every contact stiffness (the
    softest contacts set it; at the estimated k̂ the margin is larger). Where d̂ is an
    eigenvector of Λ̂, k_iF,max = c/m_F = 2 ω_p f and k_iF = ω_b unless the sampled-loop
    factor f of :func:`task_space_gains` is below 1/3 (ω_p = 3 ω_b).
    """
    limit = force_integral_limit(start, stiffness, damping)
    return float(min(bandwidth, limit / FORCE_INTEGRAL_MARGIN))


def largest_force(context: ControllerContext, horizon: float = 10.0) -> float:
    """The largest |F_d| over the first ``horizon`` seconds [N], sampled every 10 ms."""
    force = context.references.force
    times = np.linspace(0.0, horizon, int(round(horizon / 0.01)) + 1)
    return float(max(abs(float(force.sample(float(t)).value[0])) for t in times))


class SwitchingGain(NamedTuple):
    """A sign relay's derived gain and what sized it (:func:`switching_gain`).

    Attributes
    ----------
    gain : K_p per coordinate of σ = Tᵀ s [N·m], (n,).
    rejected : |T⁻¹ Δz| it is sized to dominate (before the chatter cap) [N·m], (n,).
    ripple : the force ripple its chatter makes on the estimated contact [N].
    scale : the factor (≤ 1) the chatter budget put on ``rejected``.
    """

    gain: np.ndarray
    rejected: np.ndarray
    ripple: float
    scale: float


def switching_gain(
    start: StartModel, T: np.ndarray, force: float, unmodelled: np.ndarray | None = None
) -> SwitchingGain:
    """K_p of a sign relay (SMC1): what eq. (27) asks it to reject, inside the chatter budget.

    **What it must reject.** Eq. (27) needs K_pj ≥ |(T⁻¹ Δz)_j|, Δz = ẑ − z the error of the
    law's model (per coordinate of σ = Tᵀ s, ``docs/theory/aligned_axes.md``). The
    controller cannot know Δz (with the estimated model equal to the plant it is 0 and the
    ideal law holds the force to 1e-10 N); it is sized as :data:`MODEL_ERROR_FRACTION` of
    the model's torque at the task, τ_F = Ĝ(q0) + J_linᵀ d̂ F (the paper's masses ×0.9,
    |ΔG| = 0.1 |G|), plus the joint friction the law does not compensate, summed with the
    worst signs: rejected = 0.1 |T⁻¹ τ_F| + |T⁻¹| F_s.

    **What the sampled loop allows.** Held for one period, a relay of amplitude K_pj moves
    σ_j by K_pj Δt / m_j (Tᵀ M̂⁻¹ T = diag(m_j)⁻¹ in the inertia coordinates): at the
    Nyquist rate the relay's limit cycle swings σ by ± K_pj Δt / (2 m_j), and the tool's
    velocity along d̂ by v = ½ Δt Σ_j |(d̂ᵀ J_lin M̂⁻¹ T)_j| K_pj with the worst signs. On a
    contact of stiffness k̂ that is a force ripple of k̂ v Δt (the spring's share is k̂ v Δt/4
    between samples; a contact damping c adds c v, at most k̂ v Δt while c ≤ k̂ Δt). It is
    kept within :data:`CHATTER_TOLERANCE_FRACTION` of the task's default force tolerance
    (5 % of |F|, at least 0.5 N) by one factor on ``rejected``. The former K_p = ½ K_D w
    rejected nothing in particular: it scales with κ m_j, 2.1e4 N·m on the KR210's joint 2,
    4.4 times the whole gravity torque there, and chattered the force by ±3.56 N.

    Parameters
    ----------
    start : the estimated model at q0.
    T : the law's coordinates (σ = Tᵀ s), (n, n).
    force : the largest desired force |F_d| [N].
    unmodelled : torque the law's ẑ leaves out that the model states (the static joint
        friction F_s when it is not compensated) [N·m], (n,).
    """
    T_inv = np.linalg.inv(T)
    task_torque = start.G + start.jacobian_linear.T @ (start.direction_world * force)
    rejected = MODEL_ERROR_FRACTION * np.abs(T_inv @ task_torque)
    if unmodelled is not None:
        rejected = rejected + np.abs(T_inv) @ np.abs(unmodelled)
    reach = np.abs(start.direction_world @ start.jacobian_linear @ start.M_inv @ T)
    velocity = 0.5 * start.period * float(reach @ rejected)
    ripple = start.stiffness * velocity * start.period
    budget = CHATTER_TOLERANCE_FRACTION * max(FORCE_TOLERANCE_FRACTION * force, FORCE_TOLERANCE_MIN)
    scale = 1.0 if ripple <= budget else budget / ripple
    return SwitchingGain(rejected * scale, rejected, ripple * scale, scale)
