"""Shared algebra of every sliding-mode controller: sliding variables of eqs. (13)-(17)."""

from __future__ import annotations

from abc import abstractmethod
from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import (
    copy_vector,
    fill_vector,
    kernel,
    layout,
    matrix_part,
    new_workspace,
    vector_part,
)
from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.decomposition import Decomposition, decompose_into, recombine_into
from afsmc_pin.controllers.feedback import Feedback, feedback_size
from afsmc_pin.controllers.friction_compensation import friction_compensation
from afsmc_pin.controllers.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.sensing import FilteredDerivative, TaskMeasurement
from afsmc_pin.controllers.sliding_surface import SlidingSurface, advance_integral, sliding_surface
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import (
    ReferenceGrid,
    reference_views,
    table_part,
    table_size,
)
from afsmc_pin.robot.robot_state import RobotState, state_size
from afsmc_pin.robot.task_space import task_error_into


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


#: Entries of a sliding-mode settings array (:attr:`SlidingModeController.settings`).
LAMBDA, SINGULAR_THRESHOLD, MAX_DAMPING, POSTURE_TERM, FORCE_RATE_GIVEN, LOG_ERROR = range(6)
SETTINGS = 6


@layout
def sliding_views(vectors, matrices, n, m, l):
    """The named arrays of a sliding-variable buffer pair (n joints, m task axes, l forces).

    Returns F̃, F̃̇, Ḟ (l each), x̃, x̃̇ (m each), q̃, q̃̇ (n each), s_F (l), s_x (m), s_q (n),
    s (n), a task-rate scratch (m), the integrands İ_x (m) and İ_q (n) of
    :func:`sliding_variable_into` — views of ``vectors`` (``sliding_size(n, m, l)``) — and
    J⁺ (n, m), J⁻ (n, n), K⁺ (m, l), K⁻ (m, m), a solver scratch (m, 2m + 9) — views of
    ``matrices`` (n, 4m + n + l + 9), for Python (:class:`SlidingVariable`) and kernels.
    """
    a = 3 * l  # F̃, F̃̇, Ḟ
    b = a + 2 * m  # x̃, x̃̇
    c = b + 2 * n  # q̃, q̃̇
    d = c + l + m + 2 * n  # s_F, s_x, s_q, s
    e = m + n  # J⁺, J⁻
    f = d + 2 * m  # task-rate scratch, İ_x
    return (
        vectors[0:l], vectors[l : 2 * l], vectors[2 * l : a],
        vectors[a : a + m], vectors[a + m : b],
        vectors[b : b + n], vectors[b + n : c],
        vectors[c : c + l], vectors[c + l : c + l + m], vectors[c + l + m : c + l + m + n],
        vectors[c + l + m + n : d], vectors[d : d + m], vectors[d + m : f], vectors[f : f + n],
        matrices[:, 0:m], matrices[:, m:e], matrices[0:m, e : e + l],
        matrices[0:m, e + l : e + l + m], matrices[0:m, e + l + m : e + l + 3 * m + 9],
    )  # fmt: skip


@layout
def sliding_size(n, m, l):
    """Floats in the vector buffer of a sliding variable (see :func:`sliding_views`)."""
    return 4 * l + 5 * m + 5 * n


@layout
def sliding_columns(n, m, l):
    """Columns of the (n, ·) matrix buffer of a sliding variable (see :func:`sliding_views`)."""
    return 4 * m + n + l + 9


@layout
def sliding_mode_workspace(workspace, n, m, l, signal_size, rest_size):
    """The parts of a sliding-mode controller's workspace (:attr:`SlidingModeController.workspace`).

    In this order (the logged signals first, compact): the feedback's buffers
    (:func:`~afsmc_pin.controllers.feedback.feedback_parts`), the sliding variable's vectors,
    ``signal_size`` floats of the controller's own signals; then the robot state's buffers
    (:func:`~afsmc_pin.robot.robot_state.state_parts`), the sliding variable's matrices,
    the integral states I_F, I_x, I_q, the settings, ``rest_size`` floats of the
    controller's own and the reference table
    (:func:`~afsmc_pin.references.reference_grid.table_part`). Returns the ten parts and the
    offset after them.
    """
    feedback, at = vector_part(workspace, 0, feedback_size(m, l))
    sliding, at = vector_part(workspace, at, sliding_size(n, m, l))
    signals, at = vector_part(workspace, at, signal_size)
    state, at = vector_part(workspace, at, state_size(n, m))
    sliding_matrices, at = matrix_part(workspace, at, n, sliding_columns(n, m, l))
    integrals, at = vector_part(workspace, at, l + m + n)
    settings, at = vector_part(workspace, at, SETTINGS)
    rest, at = vector_part(workspace, at, rest_size)
    table, at = table_part(workspace, at, l, m, n)
    return (
        feedback, sliding, signals, state, sliding_matrices, integrals, settings, rest, table, at
    )  # fmt: skip


def sliding_mode_workspace_size(n: int, m: int, l: int, signal_size: int, rest_size: int) -> int:
    """Floats of a sliding-mode controller's workspace (:func:`sliding_mode_workspace`)."""
    return (
        feedback_size(m, l) + sliding_size(n, m, l) + signal_size + state_size(n, m)
        + n * sliding_columns(n, m, l) + (l + m + n) + SETTINGS + rest_size + table_size(l, m, n)
    )  # fmt: skip


@kernel(inline=True)
def sliding_variable_into(
    vectors,
    matrices,
    J,
    x,
    xdot,
    q,
    v,
    force,
    K_hat,
    references,
    row,
    integrals,
    settings,
    rows,
):
    """Eqs. (13), (6) and (16) into a sliding-variable buffer, and the integrands.

    F̃ = F − F_d, Ḟ = K̂ ẋ (eq. 8; unless the buffer's Ḟ is given), x̃ = x − x_d (on the
    orientation rows of a full orientation task the SO(3) log of R R_dᵀ, see
    :mod:`~afsmc_pin.robot.task_space`), q̃ = q − q_d and their rates; s_η of
    eq. (13) for η = F, x, q with the integral states I_F, I_x, I_q; J⁺, J⁻, K⁺, K⁻
    (eq. 6); s = J⁺[K⁺ s_F + K⁻ s_x] + J⁻ s_q (eq. 16, J⁻ s_q only with the posture term);
    and the rates at which :func:`advance_surfaces` moves the integral states,

        İ_F = F̃,    İ_x = K⁻ x̃,    İ_q = J⁻ q̃ (n > m; q̃ where n ≤ m).

    Only what acts is integrated. Away from the damping band of J⁺, JJ⁺ = I and
    J⁻J⁺ = 0, and K K⁺ = I, K⁻K⁺ = 0, so s = 0 holds exactly when s_F = 0, K⁻ s_x = 0 and
    J⁻ s_q = 0: the rest of s_x and s_q never reaches the torque. That rest is
    persistent: the tool must sink F/k̂ into the surface to press (x̃ along the normal,
    K⁺K x̃), and a task that moves the tool moves the joints away from q_d in the row
    space of J (J⁺J q̃). The paper's ∫x̃ and ∫q̃ integrate it without bound; K⁻∫x̃ hides
    it only while K̂ stays constant, and J⁻(q)∫q̃ lets it back as J⁻ turns with q: a
    redundant arm's posture drifts until it leaves its joint range. With the projected
    integrands the integral states stay in the ranges of K⁻ and J⁻ (up to the turn of
    those ranges, a bounded forcing), each channel of s = 0 is the stable
    ÿ + 2λẏ + λ² y = forcing of y = ∫ (K⁻x̃ or J⁻q̃), and nothing grows. Where n ≤ m,
    J⁻ = 0 in exact arithmetic away from the damping band and J⁻ s_q is rounding noise:
    the integrand stays q̃ there, which keeps the paper's 2-link results bit for bit.
    The derivation, and the damped J⁺, a changing K̂ and AFSMC's own states:
    ``docs/theory/integral_states.md``.

    Parameters
    ----------
    vectors, matrices : sliding-variable buffers (:func:`sliding_views`).
    J, x, xdot, q, v : the estimated model's task Jacobian (m, n), x, ẋ (m), q, q̇ (n).
    force : measured F along d̂ [N], (l,).
    K_hat : K̂ (l, m).
    references, row : a reference-grid table and the row of this instant.
    integrals : the integral states I_F (l), I_x (m), I_q (n) in one array.
    settings : λ, ε, μ_max, posture term, Ḟ given, SO(3)-log error (module constants).
    rows : the task rows among the world-aligned [x, y, z, rx, ry, rz].
    """
    l, m = K_hat.shape
    n = q.size
    (
        force_error, force_error_rate, force_rate, position_error, position_error_rate,
        posture_error, posture_error_rate, s_F, s_x, s_q, s, task_rate, position_integrand,
        posture_integrand, J_plus, J_minus, K_plus, K_minus, scratch,
    ) = sliding_views(vectors, matrices, n, m, l)  # fmt: skip
    F_d, F_d_rate, _, x_d, x_d_rate, _, q_d, q_d_rate, _ = reference_views(references, row, l, m, n)
    if settings[FORCE_RATE_GIVEN] == 0.0:
        fill_vector(force_rate, 0.0)
        matvec_add(K_hat, xdot, force_rate)  # Ḟ = K̂ ẋ, eq. (8)
    for i in range(l):
        force_error[i] = force[i] - F_d[i]
        force_error_rate[i] = force_rate[i] - F_d_rate[i]
    task_error_into(
        x, x_d, rows, settings[LOG_ERROR], scratch[0, 0:3], scratch[1, 0:3], scratch[2, 0:3],
        scratch[0:3, 3:12], position_error,
    )  # fmt: skip
    for i in range(m):
        position_error_rate[i] = xdot[i] - x_d_rate[i]
    for j in range(n):
        posture_error[j] = q[j] - q_d[j]
        posture_error_rate[j] = v[j] - q_d_rate[j]
    lam = settings[LAMBDA]
    sliding_surface(force_error, force_error_rate, integrals[0:l], lam, s_F)
    sliding_surface(position_error, position_error_rate, integrals[l : l + m], lam, s_x)
    sliding_surface(posture_error, posture_error_rate, integrals[l + m :], lam, s_q)
    decompose_into(
        J, K_hat, settings[SINGULAR_THRESHOLD], settings[MAX_DAMPING],
        J_plus, J_minus, K_plus, K_minus, scratch,
    )  # fmt: skip
    posture = s_q if settings[POSTURE_TERM] != 0.0 else s_q[0:0]
    recombine_into(J_plus, J_minus, K_plus, K_minus, s_F, s_x, posture, task_rate, s)  # eq. (16)
    fill_vector(position_integrand, 0.0)
    matvec_add(K_minus, position_error, position_integrand)  # İ_x = K⁻ x̃
    if n > m:
        fill_vector(posture_integrand, 0.0)
        matvec_add(J_minus, posture_error, posture_integrand)  # İ_q = J⁻ q̃
    else:
        copy_vector(posture_integrand, posture_error)  # no null space: the paper's q̃


@kernel(inline=True)
def advance_surfaces(integrals, vectors, matrices, n, m, l, dt):
    """I_F, I_x, I_q += (F̃, K⁻x̃, J⁻q̃) dt (:func:`sliding_variable_into`), after the torque."""
    views = sliding_views(vectors, matrices, n, m, l)
    force_error, position_integrand, posture_integrand = views[0], views[12], views[13]
    advance_integral(integrals[0:l], force_error, dt)
    advance_integral(integrals[l : l + m], position_integrand, dt)
    advance_integral(integrals[l + m :], posture_integrand, dt)


class SlidingVariable:
    """Everything computed from one measurement on the way to s (eq. 16).

    One object per controller: its arrays are views of one buffer that the next control
    step overwrites (copy what you keep). Shapes: n joints, m task coordinates, l force
    directions.

    Attributes
    ----------
    t : time of the measurement [s].
    feedback : the measurement (its ``state``, x, ẋ, K̂, d̂, F and wrench).
    force_error, force_error_rate, force_rate : F̃ = F − F_d, its rate, Ḟ [N, N/s], (l,).
    position_error, position_error_rate : x̃, its rate [m, m/s], (m,).
    posture_error, posture_error_rate : q̃ = q − q_d, its rate [rad, rad/s], (n,).
    s_F, s_x, s_q : eq. (13) for η = F (l), x (m), q (n).
    position_integrand, posture_integrand : İ_x = K⁻x̃ [m] (m,) and İ_q = J⁻q̃ (q̃ where
        n ≤ m) [rad] (n,), the rates of the integral states (:func:`sliding_variable_into`).
    s : joint-space sliding vector of eq. (16) [rad/s], (n,).
    decomposition : J⁺, J⁻, K⁺, K⁻ of eq. (6).

    Parameters
    ----------
    feedback, grid : the controller's measurement and reference grid.
    vectors, matrices : the buffers (``sliding_size(n, m, l)`` floats and an
        (n, ``sliding_columns(n, m, l)``) array, parts of a controller's workspace), or
        None for arrays of its own.
    """

    def __init__(
        self,
        feedback: Feedback,
        grid: ReferenceGrid,
        vectors: np.ndarray | None = None,
        matrices: np.ndarray | None = None,
    ) -> None:
        self.feedback = feedback
        self.grid = grid
        self.t = 0.0
        self.row = 0
        self._samples_row = -1
        l, m, n = grid.sizes
        self.vectors = np.zeros(sliding_size(n, m, l)) if vectors is None else vectors
        self.matrices = np.zeros((n, sliding_columns(n, m, l))) if matrices is None else matrices
        if self.vectors.shape != (sliding_size(n, m, l),) or self.matrices.shape != (
            n, sliding_columns(n, m, l)
        ):  # fmt: skip
            raise ValueError("sliding-variable buffers of the wrong shape")
        (
            self.force_error, self.force_error_rate, self.force_rate, self.position_error,
            self.position_error_rate, self.posture_error, self.posture_error_rate,
            self.s_F, self.s_x, self.s_q, self.s, _, self.position_integrand,
            self.posture_integrand, *projectors, _,
        ) = sliding_views(self.vectors, self.matrices, n, m, l)  # fmt: skip
        self.decomposition = Decomposition(*projectors)

    @property
    def state(self) -> RobotState:
        """Kinematics and dynamics of the estimated model at the measured (q, q̇)."""
        return self.feedback.state

    @property
    def x(self) -> np.ndarray:
        """Task coordinates the controller believes [m], (m,)."""
        return self.feedback.x

    @property
    def xdot(self) -> np.ndarray:
        """Task velocity [m/s], (m,)."""
        return self.feedback.xdot

    @property
    def force(self) -> np.ndarray:
        """Measured force along d̂ [N], (l,)."""
        return self.feedback.force

    @property
    def K_hat(self) -> np.ndarray:
        """K̂ = k̂ d̂ᵀ [N/m], (l, m)."""
        return self.feedback.K_hat

    @property
    def force_direction_world(self) -> np.ndarray:
        """Unit force directions d̂, world, (l, 3)."""
        return self.feedback.force_direction_world

    @property
    def wrench_world(self) -> np.ndarray:
        """Measured force on the environment, world [N], (3,)."""
        return self.feedback.wrench_world

    def _references(self) -> tuple[ReferenceSample, ReferenceSample, ReferenceSample]:
        if self._samples_row != self.row:  # views of the grid row, made once per row
            self._samples, self._samples_row = self.grid.samples(self.row), self.row
        return self._samples

    @property
    def force_reference(self) -> ReferenceSample:
        """F_d and its rates at t."""
        return self._references()[0]

    @property
    def position_reference(self) -> ReferenceSample:
        """x_d and its rates at t."""
        return self._references()[1]

    @property
    def posture_reference(self) -> ReferenceSample:
        """q_d and its rates at t."""
        return self._references()[2]


class SlidingModeController(Controller):
    """Base of AFSMC, SMC and the ideal law: computes s, leaves the law to subclasses.

    Every float buffer of the controller (its feedback, robot state, sliding variable,
    integrals, settings, reference table and a subclass's own, :meth:`own_sizes`) is a part
    of one array, :attr:`workspace` (:func:`sliding_mode_workspace`), and every integer a
    step kernel needs is in :attr:`indices`: a step kernel takes those two arrays (and
    Pinocchio's) where it took one per buffer.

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
        l = context.references.force.size
        lam = float(params.lam)  # derived above when the config leaves it out
        signal_size, rest_size = self.own_sizes(n, m, l)
        #: every float buffer of the controller (:func:`sliding_mode_workspace`)
        self.workspace = new_workspace(sliding_mode_workspace_size(n, m, l, signal_size, rest_size))
        (
            feedback_workspace, sliding_vectors, self.own_signals, state_workspace,
            sliding_matrices, integrals, self.settings, self.own_rest, table, _,
        ) = sliding_mode_workspace(self.workspace, n, m, l, signal_size, rest_size)  # fmt: skip
        #: the integral states I_F, I_x, I_q of eq. (13) in one array (:func:`advance_surfaces`);
        #: the surfaces hold views of it
        self.integrals = integrals
        self.force_surface = SlidingSurface(l, lam, self.integrals[:l])
        self.position_surface = SlidingSurface(m, lam, self.integrals[l : l + m])
        self.posture_surface = SlidingSurface(n, lam, self.integrals[l + m :])
        self._force_rate_filter = FilteredDerivative(
            1, self.period, context.sensing.force_rate_cutoff
        )
        self.feedback = Feedback(
            self.robot, self.task, context.environment, context.sensing, feedback_workspace,
            state_workspace,
        )  # fmt: skip
        self.references = ReferenceGrid(context.references, self.period, table)
        #: environment changes already answered (:meth:`preload_force_integral`)
        self._changes_seen = self.feedback.environment.changes
        self.sliding = SlidingVariable(
            self.feedback, self.references, sliding_vectors, sliding_matrices
        )
        self.settings[[LAMBDA, SINGULAR_THRESHOLD, MAX_DAMPING]] = (
            lam, params.singular_threshold, params.max_damping,
        )  # fmt: skip
        self.settings[POSTURE_TERM] = float(params.posture_term)
        self.settings[FORCE_RATE_GIVEN] = float(context.sensing.force_rate != "model")
        self.settings[LOG_ERROR] = float(self.task.uses_log_error)
        #: whether a step kernel may measure too: d̂ and K̂ known before the measurement and
        #: Ḟ = K̂ ẋ (a filtered Ḟ is fed by Python before the kernel)
        self.measures_in_kernel = (
            self.feedback.directions_fixed and not self.settings[FORCE_RATE_GIVEN]
        )
        #: sizes, support columns, task rows (:func:`~afsmc_pin.controllers.feedback.index_views`)
        self.indices = self.feedback.indices(self.own_index())
        self.last: SlidingVariable | None = None
        #: the model's joint friction at q̇_r, added to τ (``friction_compensation``), or None
        self.friction_compensation = friction_compensation(
            self.robot,
            params.friction_compensation,
            params.friction_velocity,
        )

    @abstractmethod
    def own_sizes(self, n: int, m: int, l: int) -> tuple[int, int]:
        """Floats of the subclass's signals and of its other buffers in :attr:`workspace`.

        The signals (what :meth:`diagnostics` gives) lie next to the sliding variable's
        vectors; a subclass lays both parts out (:attr:`own_signals`, :attr:`own_rest`).
        """

    def own_index(self) -> int:
        """The subclass's own size in :attr:`indices` (0: none)."""
        return 0

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """λ left out: the bandwidth, kept LOOP_SEPARATION times below the inner loop."""
        params = super().with_model_gains(params, context)
        if params.lam is not None:
            return params
        rates = sliding_mode_rates(start_model(context), params.bandwidth)
        return params.model_copy(update={"lam": rates.lam})

    # ------------------------------------------------------------------ sliding variables
    def measure(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> SlidingVariable:
        """The sliding variable before :func:`sliding_variable_into` fills it.

        Feedback, the reference row of t and what the kernel is not given (a filtered Ḟ).
        """
        feedback = self.feedback.measure(q, v, measured_wrench, measured_task)
        sliding = self.sliding
        sliding.t = t
        sliding.row = self.references.row(t)
        if feedback.environment.changes != self._changes_seen:
            self._changes_seen = feedback.environment.changes
            self.preload_force_integral(
                feedback.force, sliding.row, feedback.environment.change_force_step
            )
        if self.settings[FORCE_RATE_GIVEN]:
            sliding.force_rate[:] = self._force_rate_filter.update(feedback.force)
        return sliding

    def sliding_variable(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> SlidingVariable:
        """Compute s and its parts from one measurement (eqs. 13, 16, 17)."""
        sliding = self.measure(t, q, v, measured_wrench, measured_task)
        feedback = sliding.feedback
        state = feedback.state
        sliding_variable_into(
            sliding.vectors, sliding.matrices, state.J, feedback.x, feedback.xdot, state.q, state.v,
            feedback.force, feedback.K_hat, self.references.table, sliding.row,
            self.integrals, self.settings, self.task.rows,
        )  # fmt: skip
        return sliding

    # ------------------------------------------------------------------ control loop
    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Sliding variable → control law → adaptation → advance the integrals."""
        sliding = self.sliding_variable(t, q, v, force_world, measured_task)
        tau = self.control_law(sliding)
        self.adapt(sliding)
        self.advance_surfaces(sliding)
        self.last = sliding
        return tau

    def preload_force_integral(self, force: np.ndarray, row: int, step: float) -> None:
        """∫F̃ −= ΔF/λ: a detected change of the environment, answered at the rate λ.

        A step of the environment (a new material, a moved surface) makes F̃ jump to F̃₀
        at an arm at rest. On the sliding surface s_F = F̃̇ + 2λF̃ + λ²∫F̃ = 0 (eq. 13) the
        error then follows F̃ = (F̃₀ − (λF̃₀ + λ²ΔI) t) e^(−λt), ΔI the integral's offset
        from where it held the force before: with ΔI = 0, F̃₀ (1 − λt) e^(−λt), which
        undershoots by e⁻² F̃₀ and is within 10 % of F_d after a ×5 step only at 5.1/λ.
        Pre-loading ΔI = −F̃₀/λ gives F̃₀ e^(−λt), within β|F_d| after ln(|F̃₀|/(β|F_d|))/λ
        (3.7/λ for the ×5 step), and the transient adds back exactly ∫F̃ = F̃₀/λ: the
        integral ends where it was, so what it held against steady disturbances is kept.
        F̃₀ is the force step ΔF the estimator attributes to the change, taken only as far
        as the error shows it (same sign, at most |F̃|): a change detected while the force
        was away from F_d for another reason moves the integral by no more than the error
        itself. Called once per change the controller's online estimator reports
        (:attr:`~afsmc_pin.controllers.online_estimator.OnlineEstimator.changes`).

        Parameters
        ----------
        force : measured force along the force directions [N], shape (l,).
        row : the reference-grid row of this instant.
        step : ΔF, the force step of the change [N] (the estimator's innovation).
        """
        force_reference = self.references.samples(row)[0]
        error = np.asarray(force, dtype=float) - force_reference.value
        shown = np.where(
            error * step > 0.0, np.sign(error) * np.minimum(abs(step), abs(error)), 0.0
        )
        self.force_surface.error_integral[:] -= shown / self.force_surface.lam

    def advance_surfaces(self, sliding: SlidingVariable) -> None:
        """I_F, I_x, I_q += (F̃, K⁻x̃, J⁻q̃) Δt (:func:`advance_surfaces`), after the torque."""
        l, m, n = self.references.sizes
        advance_surfaces(self.integrals, sliding.vectors, sliding.matrices, n, m, l, self.period)

    @abstractmethod
    def control_law(self, sliding: SlidingVariable) -> np.ndarray:
        """Joint torques from the sliding variable [N·m], shape (n,)."""

    @abstractmethod
    def adapt(self, sliding: SlidingVariable) -> None:
        """Advance the controller's own states over one period, after the torque is computed."""

    def reset(self) -> None:
        """Zero the sliding-surface integrals and the force-rate filter."""
        super().reset()
        self.integrals[:] = 0.0
        self._force_rate_filter.reset()
        self._changes_seen = self.feedback.environment.changes
        self.last = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Sliding variables and the controller's own x of the last step.

        NumPy views of :attr:`workspace` (their ``base``), the same every step: the
        feedback's x and the sliding variable's s_F, s_x, s_q, s lie in its first
        ``feedback_size + sliding_size`` floats, a subclass's signals right after them.
        """
        if self.last is None:
            return {}
        sliding = self.sliding
        return self.workspace_views(
            self.workspace,
            s=sliding.s,
            s_F=sliding.s_F,
            s_x=sliding.s_x,
            s_q=sliding.s_q,
            x_hat=sliding.x,
        )
