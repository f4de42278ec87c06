"""A scheduled change of a reference: a new force, position or posture set-point at a time."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pydantic

from afsmc_pin.references.reference import REFERENCES
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.references.switched import Switched
from afsmc_pin.registry import build_plugin
from afsmc_pin.simulation.event import EVENTS, Event, EventTiming

PluginSection = dict[str, Any]


@EVENTS.register("reference")
class ReferenceChange(Event):
    """From ``at`` on, the force, position and/or posture reference is a new one.

    Each is a reference section as under ``references`` (``{type: constant, value: 30}``);
    its clock starts at ``at`` and it starts from the old reference's value there. This is
    a change of the *command* (an operator's new set-point), which the controller sees, as
    it would on a real robot; the change lasts to the end of the run (no ``duration``).
    """

    class Params(EventTiming):
        """Timing and the new reference sections."""

        force: PluginSection | None = None
        position: PluginSection | None = None
        posture: PluginSection | None = None

        @pydantic.model_validator(mode="after")
        def _valid(self) -> ReferenceChange.Params:
            if self.duration is not None:
                raise ValueError("a reference change lasts to the end: no 'duration'")
            if self.force is None and self.position is None and self.posture is None:
                raise ValueError("give 'force', 'position' and/or 'posture'")
            return self

    def switch(self, references: ReferenceSet, key: str, **position_context: Any) -> ReferenceSet:
        """The references with this event's new ones switched in at ``at``."""
        changed = {}
        for name in ("force", "position", "posture"):
            section = getattr(self.params, name)
            if section is None:
                continue
            old = getattr(references, name)
            extra = position_context if name == "position" else {}
            new = build_plugin(
                REFERENCES, section, f"{key}.{name}", size=old.size,
                start=old.sample(self.start).value, config_key=f"{key}.{name}", **extra,
            )  # fmt: skip
            changed[name] = Switched(old, new, self.start)
        return references._replace(**changed)


def switch_references(
    references: ReferenceSet, sections: Sequence[Any], **position_context: Any
) -> ReferenceSet:
    """Apply the ``reference`` events of an ``events:`` list, in their order.

    Parameters
    ----------
    references : the references of ``references:``.
    sections : the ``events`` list (other kinds are skipped here; the schedule applies them).
    position_context : what a position reference on a surface needs (``task``, ``surface``,
        ``position_world``), as for ``references.position``.
    """
    for index, section in enumerate(sections):
        if isinstance(section, dict) and section.get("type") == "reference":
            event = build_plugin(EVENTS, section, f"events.{index}")
            references = event.switch(references, f"events.{index}", **position_context)
    return references
