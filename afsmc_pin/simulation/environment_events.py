"""Events on the true environment: a parameter change and a contact gap."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.simulation.event import EVENTS, EnvironmentChange, EventTiming


@EVENTS.register("environment")
class EnvironmentParameterChange(EnvironmentChange):
    """Set or scale parameters of the true contact model or surface.

    Names are the parameters of the config sections: those of ``environment.contact``
    (``stiffness``, ``damping``...), of its ``friction`` (``coulomb``, ``viscous``...) and of
    ``environment.surface`` (``point``, ``normal``...). ``set`` gives new values, ``scale``
    multiplies the current ones. With a ``duration`` the values come back at its end; the
    surface may so move (a step of ``point``) or tilt (``normal``).
    """

    class Params(EventTiming):
        """Timing, and the values to set and the factors to apply."""

        set: dict[str, float | list[float]] = {}
        scale: dict[str, float] = {}

        @pydantic.model_validator(mode="after")
        def _something(self) -> EnvironmentParameterChange.Params:
            if not self.set and not self.scale:
                raise ValueError("give 'set' and/or 'scale' (parameter name → value)")
            return self

    params: Params

    def changed_sections(
        self, contact: dict[str, Any], surface: dict[str, Any]
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Copies of the sections with each named parameter set or scaled.

        A name goes to the section that has it (see :meth:`parameter_owner`); the names
        were checked when the schedule was built.
        """
        contact = {**contact, "friction": dict(contact.get("friction") or {})}
        surface = dict(surface)
        sections = {"contact": contact, "friction": contact["friction"], "surface": surface}
        for name, value in self.params.set.items():
            sections[self.owner[name]][name] = value
        for name, factor in self.params.scale.items():
            section = sections[self.owner[name]]
            if name not in section:
                raise ConfigError(
                    f"scale.{name}", "is not given in the config, so it cannot be scaled: use 'set'"
                )
            section[name] = (np.asarray(section[name], dtype=float) * factor).tolist()
        if not contact["friction"]:
            del contact["friction"]
        return contact, surface

    def bind(self, owners: dict[str, str], key: str) -> None:
        """Check every name against ``owners`` (name → section) and keep where each goes.

        Raises
        ------
        ConfigError
            For a name no section has, listing the known ones.
        """
        self.owner: dict[str, str] = {}
        for field in ("set", "scale"):
            for name in getattr(self.params, field):
                if name not in owners:
                    raise ConfigError(
                        f"{key}.{field}.{name}",
                        f"unknown environment parameter (known: {', '.join(sorted(owners))})",
                    )
                self.owner[name] = owners[name]


class WithdrawnSurface(Surface):
    """A surface moved by ``depth`` along its inward normal (away from free space).

    Parameters
    ----------
    surface : the surface before the gap.
    depth : how far it withdraws [m].
    """

    def __init__(self, surface: Surface, depth: float) -> None:
        self.surface = surface
        self.depth = float(depth)

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> WithdrawnSurface:
        """Not configurable: built by the :class:`ContactGap` event."""
        raise TypeError("WithdrawnSurface is built by the 'gap' event")

    def signed_distance(self, position_world: np.ndarray) -> float:
        """Distance from the withdrawn surface [m]: the original distance plus ``depth``."""
        return self.surface.signed_distance(position_world) + self.depth

    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """The original surface's outward normal."""
        return self.surface.normal_at(position_world)


@EVENTS.register("gap")
class ContactGap(EnvironmentChange):
    """The surface withdraws by ``depth`` [m] for ``duration`` [s] (the tool crosses a gap).

    With a ``depth`` larger than the penetration the contact opens: the force drops to zero
    and the arm moves toward the surface until the gap closes.
    """

    class Params(EventTiming):
        """Timing (``duration`` required) and depth of the gap."""

        duration: float = pydantic.Field(gt=0, allow_inf_nan=False, description="[s]")
        depth: float = pydantic.Field(gt=0, allow_inf_nan=False, description="[m]")

    params: Params

    def changed_sections(
        self, contact: dict[str, Any], surface: dict[str, Any]
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """The sections unchanged: the gap wraps the built surface (:meth:`withdraw`)."""
        return contact, surface

    def withdraw(self, surface: Surface) -> Surface:
        """The surface moved inward by the gap's depth."""
        return WithdrawnSurface(surface, self.params.depth)
