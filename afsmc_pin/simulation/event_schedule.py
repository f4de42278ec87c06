"""The events of a run, asked by the simulator at each control instant."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from afsmc_pin.contacts.contact_model import CONTACT_MODELS, ContactModel
from afsmc_pin.contacts.friction import FrictionParams, build_contact_model
from afsmc_pin.exceptions import AfsmcError, ConfigError
from afsmc_pin.geometry.surface import SURFACES, Surface
from afsmc_pin.registry import build_plugin
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation import (  # noqa: F401 (the modules register the event kinds)
    environment_events,
    push,
    reference_change,
    sensor_faults,
)
from afsmc_pin.simulation.environment_events import ContactGap, EnvironmentParameterChange
from afsmc_pin.simulation.event import (
    EVENTS,
    TIME_TOLERANCE,
    Disturbance,
    EnvironmentChange,
    Event,
    SensorContext,
    SensorFault,
)
from afsmc_pin.simulation.push import Push


class EventSchedule:
    """Applies scheduled events to the true environment, the force sensor and the plant.

    At each control instant the simulator calls :meth:`update` (the environment events
    that start or end change the contact model it returns), :meth:`measure` (the sensor
    faults corrupt the measured wrench) and :meth:`external_torque` (pushes).

    Parameters
    ----------
    events : the events, in config order (faults apply in this order).
    contact_section, surface_section : the true environment's config sections, from which
        the environment is rebuilt when an environment event starts or ends.
    seed : seed of the faults' random generator (sensor noise events).
    """

    def __init__(
        self,
        events: Sequence[Event] = (),
        contact_section: Mapping[str, Any] | None = None,
        surface_section: Mapping[str, Any] | None = None,
        seed: int = 0,
    ) -> None:
        self.events = list(events)
        self.contact_section = dict(contact_section or {})
        self.surface_section = dict(surface_section or {})
        self.environment_events = [e for e in self.events if isinstance(e, EnvironmentChange)]
        self.sensor_faults = [e for e in self.events if isinstance(e, SensorFault)]
        self.disturbances = [e for e in self.events if isinstance(e, Disturbance)]
        self.seed = int(seed)
        self.reset()

    def __bool__(self) -> bool:
        """Whether there is any event."""
        return bool(self.events)

    def reset(self) -> None:
        """Back to the start of a run: no event active, the faults' generator reseeded."""
        self._active: tuple[int, ...] | None = None  # None: rebuild at the first update
        self._next_change = -np.inf  # time [s] from which the active environment events differ
        self._previous: np.ndarray | None = None
        self.rng = np.random.default_rng(self.seed)

    def environment(
        self, active: Sequence[EnvironmentChange]
    ) -> tuple[ContactModel, dict[str, Any], dict[str, Any]]:
        """The true contact model with the ``active`` changes applied, and its sections."""
        contact, surface_section = self.contact_section, self.surface_section
        for event in active:
            contact, surface_section = event.changed_sections(contact, surface_section)
        surface: Surface = build_plugin(SURFACES, surface_section, "environment.surface")
        for event in active:
            if isinstance(event, ContactGap):
                surface = event.withdraw(surface)
        model = build_contact_model(contact, "environment.contact", surface)
        return model, contact, surface_section

    def update(self, t: float) -> ContactModel | None:
        """The true contact model from time ``t`` [s] on if events started or ended, else None.

        Times increase from one call to the next (:meth:`reset` starts again); between the
        start or end of two events nothing is evaluated.
        """
        if not self.environment_events or t < self._next_change:
            return None
        active = tuple(i for i, e in enumerate(self.environment_events) if e.active(t))
        # The set changes only where an event starts or ends (times increase over a run).
        self._next_change = min(
            (
                edge - TIME_TOLERANCE
                for e in self.environment_events
                for edge in (e.start, e.end)
                if edge - TIME_TOLERANCE > t
            ),
            default=np.inf,
        )
        if active == self._active:
            return None
        self._active = active
        return self.environment([self.environment_events[i] for i in active])[0]

    def measure(self, t: float, wrench: np.ndarray) -> np.ndarray:
        """The wrench the sensor reports at ``t`` [s] given the one it receives [N], (3,)."""
        if not self.sensor_faults:
            return wrench
        previous = wrench if self._previous is None else self._previous
        context = SensorContext(previous, self.rng)
        for fault in self.sensor_faults:
            if fault.active(t):
                wrench = fault.corrupt(t, wrench, context)
        self._previous = np.array(wrench, dtype=float)
        return wrench

    def external_torque(self, t: float, q: np.ndarray) -> np.ndarray | float:
        """Joint torques of the pushes active at ``t`` [N·m], (n,) (0.0 if none)."""
        total: np.ndarray | float = 0.0
        for disturbance in self.disturbances:
            if disturbance.active(t):
                total = total + disturbance.joint_torque(q)
        return total

    def records(self) -> list[dict[str, Any]]:
        """Every event as logged in ``meta['events']`` (kind, start, end, parameters)."""
        return [event.record() for event in self.events]


def parameter_owners(contact_section: Mapping[str, Any], surface: Mapping[str, Any]) -> dict:
    """Environment parameter name → section (``contact``, ``friction``, ``surface``)."""
    owners = {name: "surface" for name in SURFACES.get(str(surface["type"])).Params.model_fields}
    owners.update((name, "friction") for name in FrictionParams.model_fields)
    contact_cls = CONTACT_MODELS.get(str(contact_section["type"]))
    owners.update((name, "contact") for name in contact_cls.Params.model_fields)
    return owners


def build_event_schedule(
    sections: Sequence[Any],
    duration: float,
    contact_section: Mapping[str, Any],
    surface_section: Mapping[str, Any],
    robot: RobotModel,
    frame: str,
    seed: int = 0,
) -> EventSchedule:
    """Validate the ``events:`` list of a config and build its schedule.

    Each event must start and end within the run; environment parameters must be named as
    in the config sections and give a valid environment (each event's environment is built
    once here, so a bad value fails before the first step).

    Parameters
    ----------
    sections : the ``events`` list (``{type: kind, at: t, ...}`` mappings).
    duration : simulated time [s].
    contact_section, surface_section : the true environment's sections.
    robot : the true robot (pushes act on it).
    frame : the task frame (a push's default frame).
    seed : the experiment's seed (the faults' generator uses another stream).
    """
    events: list[Event] = []
    owners = parameter_owners(contact_section, surface_section)
    for index, section in enumerate(sections):
        key = f"events.{index}"
        event: Event = build_plugin(EVENTS, section, key)
        if event.start >= duration - TIME_TOLERANCE:
            raise ConfigError(
                f"{key}.at",
                f"{event.start} s is not within the run (simulation.duration = {duration} s)",
            )
        if np.isfinite(event.end) and event.end > duration + TIME_TOLERANCE:
            raise ConfigError(
                f"{key}.duration",
                f"the event ends at {event.end:g} s, after the run (simulation.duration = "
                f"{duration} s)",
            )
        if isinstance(event, EnvironmentParameterChange):
            event.bind(owners, key)
        if isinstance(event, Push):
            event.bind(robot, frame, key)
        events.append(event)
    schedule = EventSchedule(events, contact_section, surface_section, seed + 1)
    for index, event in enumerate(events):
        if isinstance(event, EnvironmentChange):
            try:
                schedule.environment([event])
            except ConfigError as error:
                raise ConfigError(
                    f"events.{index}", f"gives an invalid environment: {error}"
                ) from None
            except AfsmcError as error:
                raise ConfigError(f"events.{index}", str(error)) from None
    return schedule
