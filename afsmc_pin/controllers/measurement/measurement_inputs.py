"""What crosses ``compute_torque``: t, q, q̇ and the measured wrench, checked once at the edge.

A driver hands a controller its own arrays: a list, a float32 array, a strided view of a
bigger state vector, a read-only array, a (6,) wrench. One inlined kernel,
:func:`check_and_stage`, the only copy of the checks, takes float64 arrays of any layout,
writeable or not, checks the lengths and that every value is finite, and only then copies
q, q̇ and the wrench into the controller's own buffer (:class:`MeasurementInputs`); the
kernels past the edge read that buffer and may trust it. It runs at the top of each law's
one step kernel (``afsmc_step``..., through :func:`step_inputs`; one fixed signature each,
:func:`step_signature`, :meth:`~afsmc_pin.controllers.controller.Controller.use_step`), so
that a call is one compiled call, or alone as :func:`stage_inputs` (one fixed signature)
before a step that needs the staged inputs in Python first (a force sensor adapter), which
then runs the same step kernel with its checks off. Neither compiles inside a call.
Anything else (a list, another dtype) is converted once in Python and checked again: numba
refuses it with a ``TypeError`` that costs 0.1-0.3 ms to build, so after one such call the
next ones are converted first without trying (:attr:`MeasurementInputs.converts_first`).
What cannot be converted is a one-line :class:`~afsmc_pin.exceptions.MeasurementError`
(a ``ValueError``) naming the argument, what was received and what is expected. A refused
call writes nothing.

The same call keeps the clock of the calls: when their mean spacing over
:data:`SPACING_WINDOW` calls differs from the controller's period by more than
:data:`SPACING_TOLERANCE`, it warns once (the integrals and the adaptation advance by the
period at every call, whatever the clock says); a t before the previous call's is refused
(the clock went back: ``reset()`` restarts it).

A driver's checks (:meth:`MeasurementInputs.guard`, armed by ``load_controller``; off in a
simulation, whose plant may leave the joint ranges and whose events fake sensor faults):
q outside the URDF limits by more than a margin (an encoder offset, a wrong joint order) is
refused, and so is a force that pulls out of the material along d̂ for a while (without a
force sensor adapter the wrench is the force ON the environment: a flipped sign pulls; the
adapter has its own such check on the reading it converts). The pull stops the controller
until ``reset()``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any, NamedTuple, cast

import numpy as np
from numba import typeof, types

from afsmc_pin.compiled import kernel, layout
from afsmc_pin.exceptions import ImplausibleForce, MeasurementError
from afsmc_pin.workspace import Dims, carve, layout_size, new_workspace

#: Calls over which the mean spacing of the calls is compared with the period.
SPACING_WINDOW = 100
#: Largest relative difference of that mean spacing from the period before a warning.
SPACING_TOLERANCE = 0.2

#: How far beyond its URDF limits a joint may read in a guarded call [rad or m]
#: (:meth:`MeasurementInputs.guard`): a reading at a hard stop, not an offset.
LIMIT_MARGIN = 0.05

#: Entries of the clock part of an inputs buffer (:class:`InputBuffers`).
PERIOD, WINDOW_START, CALLS, WARNED, MEAN_SPACING, LAST_TIME, STARTED = range(7)
CLOCK_SIZE = 7
#: Entries of the guard part: the pull check (:meth:`MeasurementInputs.guard`) and d̂ (world).
PULL_LIMIT, PULL_STEPS, PULLING, DIRECTION = 0, 1, 2, 3
GUARD_SIZE = 6

#: What :func:`stage_inputs` found (0: accepted and staged).
(
    ACCEPTED, SPACING_OFF, BAD_TIME, Q_SIZE, V_SIZE, WRENCH_SIZE, Q_NOT_FINITE, V_NOT_FINITE,
    WRENCH_NOT_FINITE, TIME_BACKWARDS, Q_OUT_OF_LIMITS, FORCE_PULLS,
) = range(12)  # fmt: skip

WRENCH_EXPECTED = "(3,) force [N] or (6,) wrench (force [N], torque [N·m])"

#: A float64 vector of any layout, writeable or not: what :func:`stage_inputs` takes.
_ANY_VECTOR = types.Array(types.float64, 1, "A", readonly=True)
#: The numba types of (t, q, q̇, wrench, inputs buffer) in every checked call.
CHECKED_INPUTS = (types.float64, _ANY_VECTOR, _ANY_VECTOR, _ANY_VECTOR, types.float64[::1])
#: Calls after a converted one that convert first, before the compiled call is tried again.
CONVERT_FIRST_CALLS = 1000


class InputBuffers(NamedTuple):
    """The layout of an inputs buffer (:func:`~afsmc_pin.workspace.carve`)."""

    q: Any = "n"
    v: Any = "n"
    wrench: Any = "6"  # force, torque
    clock: Any = "CLOCK_SIZE"
    lower: Any = "n"  # the joint limits the driver's checks allow (±inf: not checked)
    upper: Any = "n"
    guard: Any = "GUARD_SIZE"


def input_size(n: int) -> int:
    """Floats of the inputs buffer of an n-joint controller (:class:`InputBuffers`)."""
    return layout_size(InputBuffers, Dims(n, 0, 0))


@layout
def staged_inputs(buffer):
    """The named views of an inputs buffer (:class:`InputBuffers`) of an n-joint controller."""
    n = (buffer.shape[0] - 6 - CLOCK_SIZE - GUARD_SIZE) // 4
    return carve(InputBuffers, buffer, 0, Dims(n, 0, 0, 0))[0]


@kernel(inline=True)
def check_and_stage(t, q, v, wrench, buffer):
    """Check (t, q, q̇, wrench), then copy them into ``buffer``; returns what it found.

    Nothing is written unless every check passes: t finite and not before the previous
    accepted call's, q and q̇ of n entries, the wrench of 3 (a force; the torque is then 0)
    or 6 (force, torque), every value finite, q within the guard's limits, the force not
    pulling along the guard's d̂ for its pull steps (that count is the one thing a refused
    call advances; once reached, every call is refused until ``reset()``). An accepted call
    advances the clock of :data:`SPACING_WINDOW` calls and returns
    ``SPACING_OFF`` (once) when their mean spacing is off the period. The one copy of the
    checks: :func:`stage_inputs` runs it alone, a law's step kernel first (:func:`step_inputs`;
    :func:`accepted` tells whether the step may follow).
    """
    n = (buffer.shape[0] - 6 - CLOCK_SIZE - GUARD_SIZE) // 4
    if not math.isfinite(t):
        return BAD_TIME
    if q.shape[0] != n:
        return Q_SIZE
    if v.shape[0] != n:
        return V_SIZE
    k = wrench.shape[0]
    if k != 3 and k != 6:
        return WRENCH_SIZE
    for i in range(n):
        if not math.isfinite(q[i]):
            return Q_NOT_FINITE
    for i in range(n):
        if not math.isfinite(v[i]):
            return V_NOT_FINITE
    for i in range(k):
        if not math.isfinite(wrench[i]):
            return WRENCH_NOT_FINITE
    staged = staged_inputs(buffer)
    clock, guard = staged.clock, staged.guard
    if clock[STARTED] != 0.0 and t < clock[LAST_TIME]:
        return TIME_BACKWARDS
    for i in range(n):
        if q[i] < staged.lower[i] or q[i] > staged.upper[i]:
            return Q_OUT_OF_LIMITS
    if guard[PULLING] >= guard[PULL_STEPS]:
        return FORCE_PULLS
    along = 0.0
    for i in range(3):
        along += guard[DIRECTION + i] * wrench[i]
    if along < -guard[PULL_LIMIT]:
        guard[PULLING] += 1.0
        if guard[PULLING] >= guard[PULL_STEPS]:
            return FORCE_PULLS
    else:
        guard[PULLING] = 0.0
    for i in range(n):
        staged.q[i] = q[i]
        staged.v[i] = v[i]
    for i in range(6):
        staged.wrench[i] = wrench[i] if i < k else 0.0
    clock[LAST_TIME] = t
    clock[STARTED] = 1.0
    if clock[CALLS] == 0.0:
        clock[WINDOW_START] = t
    clock[CALLS] += 1.0
    if clock[CALLS] > SPACING_WINDOW:
        spacing = clock[MEAN_SPACING] = (t - clock[WINDOW_START]) / SPACING_WINDOW
        clock[WINDOW_START] = t
        clock[CALLS] = 1.0
        period = clock[PERIOD]
        if abs(spacing - period) > SPACING_TOLERANCE * period and clock[WARNED] == 0.0:
            clock[WARNED] = 1.0
            return SPACING_OFF
    return ACCEPTED


@kernel(inline=True)
def accepted(code):
    """Whether :func:`check_and_stage` staged the call (the step may run on it)."""
    return code == ACCEPTED or code == SPACING_OFF


@kernel(inline=True)
def step_inputs(checks, t, q, v, wrench, buffer):
    """What a law's step kernel reads: (code, q, q̇, force), checked here or before.

    With ``checks`` (``compute_torque``'s one compiled call): :func:`check_and_stage`'s code
    and, if it :func:`accepted` them, the staged copies of q, q̇ and the force (refused: the
    arguments, which the step does not read: it returns the code at once). Without (the
    step on inputs already checked and staged in Python: ``control_step``): ``ACCEPTED``
    and the arguments as given, ``wrench`` the force (3,). numba types the views as the
    arguments' (any layout, read-only): the step compiles once for both.
    """
    if not checks:
        return ACCEPTED, q, v, wrench
    code = check_and_stage(t, q, v, wrench, buffer)
    if not accepted(code):
        return code, q, v, wrench
    staged = staged_inputs(buffer)
    return code, staged.q, staged.v, staged.wrench[0:3]


@kernel(signature=types.int64(*CHECKED_INPUTS))
def stage_inputs(t, q, v, wrench, buffer):
    """:func:`check_and_stage` as a compiled call of its own (one fixed signature)."""
    return check_and_stage(t, q, v, wrench, buffer)


def step_signature(*arrays: np.ndarray) -> Any:
    """The one signature of a law's step kernel: (t, q, q̇, wrench, row, checks, ...) -> code.

    (t, q, q̇, wrench) as :func:`stage_inputs` takes them, the reference row, whether the
    kernel checks them (:func:`step_inputs`), then the numba types of ``arrays``: the step
    kernel's own (its workspace, which holds the inputs buffer, its indices, Pinocchio's
    arrays). A call of any other types is a ``TypeError`` at dispatch, never a compile
    (:func:`~afsmc_pin.compiled.fixed_signature`); the controller's own C-contiguous buffers
    convert to it without one.
    """
    arguments = (*CHECKED_INPUTS[:4], types.int64, types.boolean)
    return types.int64(*arguments, *(typeof(array) for array in arrays))


class MeasurementInputs:
    """The checked measurement of the current call, in the controller's own buffer.

    Parameters
    ----------
    joint_names : the joints, in the order of q, q̇ and τ (named in errors).
    period : the controller's period [s] (the calls' spacing is compared with it).

    Attributes
    ----------
    q, v : the staged joint positions [rad] and velocities [rad/s], (n,).
    wrench : the staged wrench (force [N], torque [N·m]), (6,); the torque is 0 after a
        (3,) force.
    force : its force part, (3,).
    buffer : the one array all of them are views of (:class:`InputBuffers`).
    limit_margin : how far beyond the URDF limits q may read [rad or m] (:meth:`guard`), or
        None while unguarded.
    """

    def __init__(self, joint_names: Sequence[str], period: float) -> None:
        self.joint_names = tuple(joint_names)
        self.period = float(period)
        self.limit_margin: float | None = None
        self._pulled: ImplausibleForce | None = None  # the error that stopped the calls
        self.use_buffer(new_workspace(input_size(len(self.joint_names))))
        #: calls left that convert before staging (after a call numba's signature refused)
        self.converts_first = 0

    def use_buffer(self, buffer: np.ndarray) -> None:
        """Keep the inputs in ``buffer`` (``input_size(n)`` floats, a controller's workspace part).

        What the old buffer held (the clock of the calls) is carried over.
        """
        old = getattr(self, "buffer", None)
        views = staged_inputs(buffer)
        if old is not None:
            buffer[:] = old
        else:
            buffer[:] = 0.0
            views.lower[:], views.upper[:] = -np.inf, np.inf
            views.guard[PULL_LIMIT] = views.guard[PULL_STEPS] = np.inf
        self.buffer = buffer
        self.q, self.v, self.wrench, self.clock = views.q, views.v, views.wrench, views.clock
        self.lower, self.upper, self.guard_state = views.lower, views.upper, views.guard
        self.force = self.wrench[0:3]
        self.clock[PERIOD] = self.period

    def reset(self) -> None:
        """Start the clock of the calls afresh; clear the pull count.

        The next call opens a new window and may have any t; a controller stopped by a
        pulling force resumes.
        """
        self.clock[CALLS] = self.clock[STARTED] = 0.0
        self.guard_state[PULLING] = 0.0
        self._pulled = None

    def guard(
        self,
        lower: np.ndarray,
        upper: np.ndarray,
        limit_margin: float,
        direction: np.ndarray | None,
        pull_limit: float,
        pull_steps: int,
    ) -> None:
        """Arm a driver's checks: q within [lower − margin, upper + margin], and no pull.

        Parameters
        ----------
        lower, upper : the URDF's joint limits [rad or m], (n,); a joint without (lower ≥
            upper, or infinite) is not checked.
        limit_margin : how far beyond them a reading may be [rad or m], ≥ 0.
        direction : d̂, the force direction (world, (3,)), along which the force ON the
            environment must not pull; None: no pull check (a force sensor adapter checks
            its own reading).
        pull_limit : a pull beyond this [N] counts...
        pull_steps : ...and this many calls in a row of it stop the controller.
        """
        lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        limited = (lower < upper) & np.isfinite(lower) & np.isfinite(upper)
        self.lower[:] = np.where(limited, lower - limit_margin, -np.inf)
        self.upper[:] = np.where(limited, upper + limit_margin, np.inf)
        self.limit_margin = float(limit_margin)
        guard = self.guard_state
        if direction is None:
            guard[PULL_LIMIT] = guard[PULL_STEPS] = np.inf
        else:
            guard[DIRECTION : DIRECTION + 3] = direction
            guard[PULL_LIMIT], guard[PULL_STEPS] = pull_limit, pull_steps
        guard[PULLING] = 0.0

    @property
    def pull_guarded(self) -> bool:
        """Whether :meth:`guard` armed the pull check."""
        return bool(np.isfinite(self.guard_state[PULL_LIMIT]))

    def guard_direction(self, direction: np.ndarray) -> None:
        """The current d̂ (world, (3,)) for the pull check (a curved or estimated surface)."""
        self.guard_state[DIRECTION : DIRECTION + 3] = direction

    def accept(self, t: float, q: object, v: object, measured_wrench: object) -> None:
        """Check and stage one call's measurement, or raise :class:`MeasurementError`.

        Float64 arrays (any layout, read-only too) go straight to :func:`stage_inputs`;
        anything else is converted once (:meth:`converted`), and the next
        :data:`CONVERT_FIRST_CALLS` calls convert first. Nothing is staged from a refused
        call.
        """
        if self.converts_first:
            self.converts_first -= 1
            code = stage_inputs(*self.converted(t, q, v, measured_wrench), self.buffer)
        else:
            try:
                code = stage_inputs(t, q, v, measured_wrench, self.buffer)
            except TypeError:
                self.converts_first = CONVERT_FIRST_CALLS
                code = stage_inputs(*self.converted(t, q, v, measured_wrench), self.buffer)
        if code != ACCEPTED:
            self.report(code, t, q, v, measured_wrench, stacklevel=4)

    def converted(
        self, t: object, q: object, v: object, measured_wrench: object
    ) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """The time as a float and the arrays as float64 C-contiguous writeable copies (checked)."""
        n = len(self.joint_names)
        return (
            _time(t),
            _float_vector("q", q, (n,), self._joints_expected()),
            _float_vector("v", v, (n,), self._joints_expected()),
            _float_vector("measured_wrench", measured_wrench, (3, 6), WRENCH_EXPECTED),
        )

    def _joints_expected(self) -> str:
        names = self.joint_names
        listed = ", ".join(names) if len(names) <= 8 else f"{names[0]} … {names[-1]}"
        return f"({len(names)},), one value per joint in the order {listed}"

    def report(
        self, code: int, t: object, q: object, v: object, wrench: object, stacklevel: int
    ) -> None:
        """Raise the error of ``code`` (or warn about the calls' spacing).

        ``code`` is what :func:`check_and_stage` found; ``stacklevel`` that of the warning
        from here (the driver's line that called ``compute_torque``).
        """
        if code == SPACING_OFF:
            warnings.warn(
                f"compute_torque: the calls are {self.clock[MEAN_SPACING]:.4g} s apart on "
                f"average over {SPACING_WINDOW} calls, the controller's period is "
                f"{self.period:g} s: "
                "the integrals and the adaptation advance by the period at every call (set "
                "controller.period to the loop's period)",
                RuntimeWarning,
                stacklevel=stacklevel,
            )
            return
        if code == BAD_TIME:
            raise MeasurementError(f"compute_torque: t is {t!r}; expected a finite time [s]")
        if code == TIME_BACKWARDS:
            raise MeasurementError(
                f"compute_torque: t = {float(cast(Any, t)):.6g} s is before the previous call's "
                f"{self.clock[LAST_TIME]:.6g} s: the clock went back (reset() restarts the "
                "controller and its clock)"
            )
        if code == Q_OUT_OF_LIMITS:
            values = np.asarray(q, dtype=float)
            index = int(np.flatnonzero((values < self.lower) | (values > self.upper))[0])
            margin = cast(float, self.limit_margin)
            raise MeasurementError(
                f"compute_torque: q[{index}] ({self.joint_names[index]}) is "
                f"{values[index]:.6g}, outside its URDF limits [{self.lower[index] + margin:.6g}, "
                f"{self.upper[index] - margin:.6g}] by more than {margin:g}: an encoder offset "
                "or the joints in another order than joints.names?"
            )
        if code == FORCE_PULLS:
            if self._pulled is not None:  # stopped: the same error until reset()
                raise self._pulled
            guard = self.guard_state
            limit, duration = guard[PULL_LIMIT], guard[PULL_STEPS] * self.period
            direction = guard[DIRECTION : DIRECTION + 3]
            along = float(np.dot(direction, np.asarray(wrench, dtype=float)[:3]))
            self._pulled = ImplausibleForce(
                float(cast(Any, t)),
                f"the measured force is {along:.3g} N along the force direction (pulling) for "
                f"{duration:g} s, beyond {limit:g} N: a contact only pushes; measured_wrench is "
                "the force the tool exerts ON the environment, world axes (the opposite of an "
                "F/T sensor's reading and of Franka's external wrench); reset() to resume",
            )
            raise self._pulled
        sizes = {
            Q_SIZE: ("q", q, self._joints_expected()),
            V_SIZE: ("v", v, self._joints_expected()),
            WRENCH_SIZE: ("measured_wrench", wrench, WRENCH_EXPECTED),
        }
        if code in sizes:
            name, value, expected = sizes[code]
            shape = tuple(np.shape(cast(Any, value)))
            raise MeasurementError(f"compute_torque: {name} has shape {shape}; expected {expected}")
        name, value = {Q_NOT_FINITE: ("q", q), V_NOT_FINITE: ("v", v)}.get(
            code, ("measured_wrench", wrench)
        )
        values = np.asarray(value, dtype=float)
        index = int(np.flatnonzero(~np.isfinite(values))[0])
        raise MeasurementError(
            f"compute_torque: {name}[{index}] is {values[index]}; expected finite values"
        )


def _time(t: object) -> float:
    """``t`` as a float, or a one-line error."""
    if isinstance(t, bool) or not isinstance(t, (int, float, np.integer, np.floating)):
        kind = type(t).__name__
        raise MeasurementError(f"compute_torque: t is a {kind}; expected a finite time [s]")
    return float(t)


def _float_vector(name: str, value: object, sizes: tuple[int, ...], expected: str) -> np.ndarray:
    """``value`` (an array of any float dtype or layout, or a sequence of numbers) as float64.

    A new C-contiguous writeable array; an integer, complex or object array, a non-numeric
    sequence or a wrong shape is a one-line :class:`MeasurementError`.
    """
    if isinstance(value, np.ndarray):
        if value.dtype.kind != "f":
            raise MeasurementError(
                f"compute_torque: {name} has dtype {value.dtype}; expected floats (an array "
                "of any float dtype, or a sequence of numbers)"
            )
        array = value
    else:
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise MeasurementError(
                f"compute_torque: {name} is a {type(value).__name__} that is not a sequence "
                f"of numbers; expected {expected}"
            ) from None
    if array.ndim != 1 or array.shape[0] not in sizes:
        raise MeasurementError(
            f"compute_torque: {name} has shape {array.shape}; expected {expected}"
        )
    return array.astype(np.float64, copy=False)
