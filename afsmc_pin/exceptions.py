"""Exceptions of afsmc_pin: one base class, specific errors keep their context."""

from __future__ import annotations

import difflib
from collections.abc import Sequence


class AfsmcError(Exception):
    """Base class of every error raised by afsmc_pin."""


class AfsmcWarning(UserWarning):
    """Base class of every warning afsmc_pin gives (``afsmc-pin`` prints them on one line)."""


class ConfigError(AfsmcError, ValueError):
    """A configuration value is missing, misspelled, of the wrong type or out of range.

    Parameters
    ----------
    key : dotted path of the offending key, e.g. ``controller.lambda``.
    message : what is wrong and what is allowed.
    """

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.message = message
        super().__init__(f"{key}: {message}" if key else message)


class UnknownPluginError(ConfigError):
    """A plugin name (contact model, controller, reference...) is not registered."""

    def __init__(self, kind: str, name: str, known: Sequence[str], key: str = "") -> None:
        self.kind = kind
        self.name = name
        self.known = list(known)
        super().__init__(
            key or kind,
            f"unknown {kind} '{name}' (known: {', '.join(sorted(self.known))}; "
            "or give 'package.module:Class')",
        )


class RobotLoadError(AfsmcError):
    """A URDF file or example-robot-data name could not be loaded."""


class FrameNotFound(AfsmcError):
    """A frame name is not in the robot model."""

    def __init__(self, frame: str, frames: Sequence[str]) -> None:
        self.frame = frame
        self.frames = list(frames)
        close = difflib.get_close_matches(frame, self.frames, n=3, cutoff=0.6)
        hint = f"did you mean {', '.join(close)}? " if close else ""
        super().__init__(
            f"frame '{frame}' is not in the model ({hint}frames: {', '.join(self.frames)})"
        )


class DimensionError(AfsmcError, ValueError):
    """Arrays given to a component do not have the sizes it needs."""


class MeasurementError(AfsmcError, ValueError):
    """What a driver handed ``compute_torque`` is not a measurement the controller can use.

    A wrong shape, dtype or a non-finite value; the message names the argument, what was
    received and what is expected. The controller's state is unchanged.
    """


class ImplausibleForce(AfsmcError):
    """The measured force cannot be right (a sign, frame, tare or tool error): stop the robot.

    Parameters
    ----------
    time : the call's t [s].
    reason : what was measured and what to check.
    """

    def __init__(self, time: float, reason: str) -> None:
        self.time = time
        self.reason = reason
        super().__init__(f"measured force implausible at t = {time:.4f} s: {reason}")


class SimulationDiverged(AfsmcError):
    """The simulation left the region of finite, bounded states.

    Parameters
    ----------
    time : simulated time at which the guard fired [s].
    reason : which guard fired and with what value.
    """

    def __init__(self, time: float, reason: str) -> None:
        self.time = time
        self.reason = reason
        super().__init__(f"simulation diverged at t = {time:.4f} s: {reason}")


class RunDirectoryError(AfsmcError):
    """A run directory lacks the files or fields a command needs."""


class AmbiguousFrame(AfsmcError):
    """Several frames of the model share a name and nothing chooses one."""

    def __init__(self, frame: str, kinds: Sequence[str], wanted: str | None = None) -> None:
        self.frame = frame
        self.kinds = list(kinds)
        self.wanted = wanted
        found = ", ".join(self.kinds)
        if wanted is None:
            message = (
                f"frame '{frame}' names {len(self.kinds)} frames ({found}): choose one with "
                f"robot.frame: {{name: {frame}, type: <one of {found}>}}"
            )
        else:
            message = f"frame '{frame}' of type '{wanted}' is not unique or absent (types: {found})"
        super().__init__(message)
