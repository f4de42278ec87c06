"""Shared algebra of every sliding-mode controller: sliding variables of eqs. (13)-(17)."""

from __future__ import annotations

from typing import Any, ClassVar, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.friction_compensation import friction_compensation
from afsmc_pin.controllers.gains.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.measurement.feedback import Feedback, FeedbackBuffers
from afsmc_pin.controllers.measurement.measurement_inputs import (  # noqa: F401 - named in layouts
    CLOCK_SIZE,
    GUARD_SIZE,
)
from afsmc_pin.controllers.measurement.sensing import FilteredDerivative, TaskMeasurement
from afsmc_pin.controllers.sliding_mode.decomposition import (
    Decomposition,
    decompose_into,
    recombine_into,
)
from afsmc_pin.controllers.sliding_mode.law_coordinates import COORDINATES
from afsmc_pin.controllers.sliding_mode.sliding_surface import (
    SlidingSurface,
    advance_integral,
    sliding_surface,
)
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import BLOCK, ReferenceGrid, reference_views  # noqa: F401 - named in layouts
from afsmc_pin.robot.robot_state import RobotState, state_size  # noqa: F401 - named in layouts
from afsmc_pin.robot.task_space import task_error_into
from afsmc_pin.workspace import (
    Dims,
    carve,
    copy_vector,
    declare,
    fill_vector,
    layout_size,
    new_workspace,
)


class SlidingModeParams(ControllerParams):
    """Parameters shared by the sliding-mode controllers.

    ``lambda`` is λ of eq. (13) [1/s]; left out, it is the bandwidth ω_b, lowered if the
    control period cannot give the inner loop LOOP_SEPARATION times that rate
    (:func:`~afsmc_pin.controllers.gains.model_gains.sliding_mode_rates`). ``singular_threshold``
    and ``max_damping`` set the
    damping of J⁺ near singularities (see :func:`damped_pseudo_inverse`). ``posture_term``
    keeps the null-space term J⁻ s_q of eq. (16) (default); false drops it, leaving the
    self-motion of a redundant arm (n > m) uncontrolled (to show that the term matters).
    ``coordinates`` is what the law's velocity-loop part acts on, per coordinate of
    σ = Tᵀ s: ``joints`` (T = I, the paper's per-joint law) or ``inertia``
    (T = M̂₀^{1/2} diag(m_j)^{-1/2}: every mode of the velocity loop at one rate, also where
    two joint axes nearly align); left out, ``inertia`` where the law derives that gain
    (AFSMC's K_P0, K_D of the ideal law and SMC) and ``joints`` where the config gives it
    (:mod:`~afsmc_pin.controllers.sliding_mode.law_coordinates`).
    """

    lam: float | None = pydantic.Field(None, gt=0, alias="lambda", description="λ [1/s]")
    singular_threshold: float = pydantic.Field(0.05, gt=0, description="ε [task units]")
    max_damping: float = pydantic.Field(0.05, ge=0, description="μ at σ_min = 0")
    posture_term: bool = pydantic.Field(True, description="keep J⁻ s_q in eq. (16)")
    coordinates: str | None = pydantic.Field(
        None, description="joints (the paper's) or inertia; left out: inertia if the gain is"
    )

    @pydantic.field_validator("coordinates")
    @classmethod
    def _known_coordinates(cls, coordinates: str | None) -> str | None:
        if coordinates is not None and coordinates not in COORDINATES:
            raise ValueError(
                f"unknown coordinates '{coordinates}' (known: {', '.join(COORDINATES)})"
            )
        return coordinates


#: Entries of a sliding-mode settings array (:attr:`SlidingModeController.settings`).
LAMBDA, SINGULAR_THRESHOLD, MAX_DAMPING, POSTURE_TERM, FORCE_RATE_GIVEN, LOG_ERROR = range(6)
SETTINGS = 6


class SlidingSignals(NamedTuple):
    """The vectors of a sliding variable (:func:`sliding_variable_into`), in their layout."""

    force_error: Any = "l"  # F̃ = F − F_d
    force_error_rate: Any = "l"
    force_rate: Any = "l"  # Ḟ
    position_error: Any = "m"  # x̃
    position_error_rate: Any = "m"
    posture_error: Any = "n"  # q̃
    posture_error_rate: Any = "n"
    s_F: Any = "l"  # eq. (13), η = F
    s_x: Any = "m"
    s_q: Any = "n"
    s: Any = "n"  # eq. (16)
    task_rate: Any = "m"  # K⁺ s_F + K⁻ s_x (scratch)
    position_integrand: Any = "m"  # İ_x = K⁻ x̃
    posture_integrand: Any = "n"  # İ_q = J⁻ q̃


class SlidingMatrices(NamedTuple):
    """The projectors of eq. (6) and the scratch of a sliding variable, in their layout."""

    J_plus: Any = ("n", "m")
    J_minus: Any = ("n", "n")
    K_plus: Any = ("m", "l")
    K_minus: Any = ("m", "m")
    scratch: Any = ("m", "2 * m")  # decompose_into's
    phi: Any = "3"  # task_error_into's SO(3) scratch
    phi_desired: Any = "3"
    rotation_error: Any = "3"
    rotation_scratch: Any = ("3", "9")


def sliding_mode_layout(name: str, module: str, signals: Any, rest: Any) -> Any:
    """The workspace declaration of a sliding-mode controller with its own parts.

    In this order (the logged signals first, compact): the feedback's buffers, the sliding
    variable's vectors, the law's ``signals``; then the robot state's buffers
    (:func:`~afsmc_pin.robot.robot_state.state_parts`), the sliding variable's matrices,
    the integral states I_F, I_x, I_q, the settings, the law's ``rest``, the reference
    table (:func:`~afsmc_pin.references.reference_grid.table_part`) and the checked inputs
    (:class:`~afsmc_pin.controllers.measurement.measurement_inputs.InputBuffers`).
    """
    return declare(
        name, module, __name__, feedback=FeedbackBuffers, sliding=SlidingSignals,
        signals=signals, state="state_size(n, m)", projectors=SlidingMatrices,
        integrals="l + m + n", settings="SETTINGS", rest=rest,
        table=("BLOCK + 1", "3 * (l + m + n)"), inputs="4 * n + 6 + CLOCK_SIZE + GUARD_SIZE",
    )  # fmt: skip


@kernel(inline=True)
def sliding_variable_into(
    sliding,
    projectors,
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
    sliding, projectors : the sliding variable's views (:class:`SlidingSignals`,
        :class:`SlidingMatrices`).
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
    S, P = sliding, projectors
    reference = reference_views(references, row, l, m, n)
    F_d, F_d_rate, x_d, x_d_rate = (
        reference.F_d,
        reference.F_d_rate,
        reference.x_d,
        reference.x_d_rate,
    )
    q_d, q_d_rate = reference.q_d, reference.q_d_rate
    if settings[FORCE_RATE_GIVEN] == 0.0:
        fill_vector(S.force_rate, 0.0)
        matvec_add(K_hat, xdot, S.force_rate)  # Ḟ = K̂ ẋ, eq. (8)
    for i in range(l):
        S.force_error[i] = force[i] - F_d[i]
        S.force_error_rate[i] = S.force_rate[i] - F_d_rate[i]
    task_error_into(
        x, x_d, rows, settings[LOG_ERROR], P.phi, P.phi_desired, P.rotation_error,
        P.rotation_scratch, S.position_error,
    )  # fmt: skip
    for i in range(m):
        S.position_error_rate[i] = xdot[i] - x_d_rate[i]
    for j in range(n):
        S.posture_error[j] = q[j] - q_d[j]
        S.posture_error_rate[j] = v[j] - q_d_rate[j]
    lam = settings[LAMBDA]
    sliding_surface(S.force_error, S.force_error_rate, integrals[0:l], lam, S.s_F)
    sliding_surface(S.position_error, S.position_error_rate, integrals[l : l + m], lam, S.s_x)
    sliding_surface(S.posture_error, S.posture_error_rate, integrals[l + m :], lam, S.s_q)
    decompose_into(
        J, K_hat, settings[SINGULAR_THRESHOLD], settings[MAX_DAMPING],
        P.J_plus, P.J_minus, P.K_plus, P.K_minus, P.scratch,
    )  # fmt: skip
    posture = S.s_q if settings[POSTURE_TERM] != 0.0 else S.s_q[0:0]
    recombine_into(
        P.J_plus, P.J_minus, P.K_plus, P.K_minus, S.s_F, S.s_x, posture, S.task_rate, S.s
    )  # eq. (16)
    fill_vector(S.position_integrand, 0.0)
    matvec_add(P.K_minus, S.position_error, S.position_integrand)  # İ_x = K⁻ x̃
    if n > m:
        fill_vector(S.posture_integrand, 0.0)
        matvec_add(P.J_minus, S.posture_error, S.posture_integrand)  # İ_q = J⁻ q̃
    else:
        copy_vector(S.posture_integrand, S.posture_error)  # no null space: the paper's q̃


@kernel(inline=True)
def advance_surfaces(integrals, sliding, dt):
    """I_F, I_x, I_q += (F̃, K⁻x̃, J⁻q̃) dt (:func:`sliding_variable_into`), after the torque."""
    l, m = sliding.force_error.size, sliding.position_error.size
    advance_integral(integrals[0:l], sliding.force_error, dt)
    advance_integral(integrals[l : l + m], sliding.position_integrand, dt)
    advance_integral(integrals[l + m :], sliding.posture_integrand, dt)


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
    sliding, projectors : its views (:class:`SlidingSignals`, :class:`SlidingMatrices`,
        parts of a controller's workspace), or None for buffers of its own.
    """

    def __init__(
        self,
        feedback: Feedback,
        grid: ReferenceGrid,
        sliding: SlidingSignals | None = None,
        projectors: SlidingMatrices | None = None,
    ) -> None:
        self.feedback = feedback
        self.grid = grid
        self.t = 0.0
        self.row = 0
        self._samples_row = -1
        l, m, n = grid.sizes
        dims = Dims(n, m, l)
        if sliding is None:
            sliding = carve(SlidingSignals, np.zeros(layout_size(SlidingSignals, dims)), 0, dims)[0]
        if projectors is None:
            buffer = np.zeros(layout_size(SlidingMatrices, dims))
            projectors = carve(SlidingMatrices, buffer, 0, dims)[0]
        #: the views of the step kernel (:class:`SlidingSignals`, :class:`SlidingMatrices`)
        self.buffers, self.projectors = sliding, projectors
        self.force_error, self.force_error_rate = sliding.force_error, sliding.force_error_rate
        self.force_rate = sliding.force_rate
        self.position_error = sliding.position_error
        self.position_error_rate = sliding.position_error_rate
        self.posture_error, self.posture_error_rate = (
            sliding.posture_error, sliding.posture_error_rate,
        )  # fmt: skip
        self.s_F, self.s_x, self.s_q, self.s = sliding.s_F, sliding.s_x, sliding.s_q, sliding.s
        self.position_integrand = sliding.position_integrand
        self.posture_integrand = sliding.posture_integrand
        self.decomposition = Decomposition(
            projectors.J_plus, projectors.J_minus, projectors.K_plus, projectors.K_minus
        )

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
    integrals, settings, reference table and a subclass's own) is a part of one array,
    :attr:`workspace`, laid out by the subclass's :attr:`Workspace` declaration
    (:func:`sliding_mode_layout`), and every integer a step kernel needs is in
    :attr:`indices`: a subclass's one step kernel takes those two arrays (and Pinocchio's)
    and carves the same named views (:func:`~afsmc_pin.workspace.carve`).

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : λ and the J⁺ damping.
    """

    #: the layout of :attr:`workspace` (:func:`sliding_mode_layout` with the law's own parts)
    Workspace: ClassVar[Any]

    def __init__(self, context: ControllerContext, params: SlidingModeParams) -> None:
        super().__init__(context)
        params = type(self).with_model_gains(params, context)
        self.params = params
        n, m = self.robot.nq, self.task.m
        l = context.references.force.size
        lam = float(params.lam)  # derived above when the config leaves it out
        #: the sizes the workspace is laid out in (:class:`~afsmc_pin.workspace.Dims`)
        self.dims = dims = Dims(n, m, l, self.own_index())
        #: every float buffer of the controller (:attr:`Workspace`)
        self.workspace = new_workspace(layout_size(self.Workspace, dims))
        #: the named views of :attr:`workspace` (an instance of :attr:`Workspace`)
        self.buffers = buffers = carve(self.Workspace, self.workspace, 0, dims)[0]
        self.inputs.use_buffer(buffers.inputs)  # the step kernel stages the checked inputs there
        self.own_signals, self.own_rest = buffers.signals, buffers.rest
        self.settings = buffers.settings
        #: the integral states I_F, I_x, I_q of eq. (13) in one array (:func:`advance_surfaces`);
        #: the surfaces hold views of it
        self.integrals = buffers.integrals
        self.force_surface = SlidingSurface(l, lam, self.integrals[:l])
        self.position_surface = SlidingSurface(m, lam, self.integrals[l : l + m])
        self.posture_surface = SlidingSurface(n, lam, self.integrals[l + m :])
        self._force_rate_filter = FilteredDerivative(
            1, self.period, context.sensing.force_rate_cutoff
        )
        self.feedback = Feedback(
            self.robot, self.task, context.environment, context.sensing,
            buffers.feedback, buffers.state,
        )  # fmt: skip
        self.references = ReferenceGrid(context.references, self.period, buffers.table)
        #: environment changes already answered (:meth:`preload_force_integral`)
        self._changes_seen = self.feedback.environment.changes
        self.sliding = SlidingVariable(
            self.feedback, self.references, buffers.sliding, buffers.projectors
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
        #: sizes, support columns, task rows (:func:`.index_views`)
        self.indices = self.feedback.indices(self.own_index(), self.measures_in_kernel)
        self.last: SlidingVariable | None = None
        #: the model's joint friction at q̇_r, added to τ (``friction_compensation``), or None
        self.friction_compensation = friction_compensation(
            self.robot,
            params.friction_compensation,
            params.friction_velocity,
        )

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
        (:attr:`~afsmc_pin.controllers.estimation.online_estimator.OnlineEstimator.changes`).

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
        feedback's x and the sliding variable's s_F, s_x, s_q, s lie at its start, a
        subclass's signals right after them (:func:`sliding_mode_layout`).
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
