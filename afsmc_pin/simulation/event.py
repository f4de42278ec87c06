"""Scheduled events: changes the simulator applies to the plant, environment and sensors.

An event acts at a time ``at`` [s], over an interval if it has a ``duration`` [s]. Events
change the *true* world only (the environment, the force sensor, external pushes), never
what the controller believes. The kinds register in :data:`EVENTS`; a config names them
in its ``events:`` list (``{type: gap, at: 2.0, duration: 0.01, depth: 0.002}``).
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, ClassVar, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.registry import Plugin, Registry
from afsmc_pin.validation import StrictModel

#: Tolerance on event times against the control instants [s].
TIME_TOLERANCE = 1e-9


class EventTiming(StrictModel):
    """When an event acts: from ``at`` [s], for ``duration`` [s] (None: to the end)."""

    at: float = pydantic.Field(ge=0, allow_inf_nan=False, description="start [s]")
    duration: float | None = pydantic.Field(
        None, gt=0, allow_inf_nan=False, description="[s]; none: until the end of the run"
    )


class Event(Plugin):
    """A scheduled change of the true world, active on [start, end).

    Parameters
    ----------
    params : the event's validated parameters (timing included).
    """

    Params: ClassVar[type[StrictModel]] = EventTiming

    def __init__(self, params: EventTiming) -> None:
        self.params = params
        self.start = float(params.at)
        self.end = np.inf if params.duration is None else self.start + float(params.duration)

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> Event:
        """Build from the validated parameters; events need no context."""
        return cls(params)

    def active(self, t: float) -> bool:
        """Whether the event acts at time ``t`` [s]."""
        return self.start - TIME_TOLERANCE <= t < self.end - TIME_TOLERANCE

    def record(self) -> dict[str, Any]:
        """The event as logged in ``meta['events']``: kind, start, end [s] and parameters."""
        end = None if not np.isfinite(self.end) else self.end
        return {
            "type": self.registered_name,
            "start": self.start,
            "end": end,
            **self.params.model_dump(mode="json", exclude={"at", "duration"}),
        }


class EnvironmentChange(Event):
    """An event that changes the true environment while it is active."""

    @abstractmethod
    def changed_sections(
        self, contact: dict[str, Any], surface: dict[str, Any]
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """The contact model and surface config sections with this event's change applied."""


class SensorContext(NamedTuple):
    """What a sensor fault may use besides the wrench.

    Attributes
    ----------
    previous : the wrench the sensor reported at the previous control instant [N], (3,).
    rng : the faults' own random generator (seeded, independent of the sensor noise).
    """

    previous: np.ndarray
    rng: np.random.Generator


class SensorFault(Event):
    """An event that corrupts the measured force while it is active."""

    @abstractmethod
    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """The wrench the faulty sensor reports [N], shape (3,), for the wrench it receives."""


class Disturbance(Event):
    """An event that adds joint torques to the plant while it is active."""

    @abstractmethod
    def joint_torque(self, q: np.ndarray) -> np.ndarray:
        """Generalised force of the disturbance at joint positions ``q`` [N·m], shape (n,)."""


EVENTS: Registry[type[Event]] = Registry("event", Event)
