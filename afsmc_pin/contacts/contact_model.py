"""Contact model plugin interface: the force the end effector exerts on the environment."""

from __future__ import annotations

from abc import abstractmethod
from typing import NamedTuple

import numpy as np

from afsmc_pin.geometry.surface import Surface
from afsmc_pin.registry import Plugin, Registry


class ContactForce(NamedTuple):
    """Result of a contact model evaluation.

    Attributes
    ----------
    force_on_environment : F̄ of eq. (1), the force the end effector exerts on the
        environment, world frame [N], shape (3,); the robot feels −F̄.
    penetration : depth of the contact point inside the material [m] (< 0: free space).
    in_contact : whether the environment exerts a force at all.
    """

    force_on_environment: np.ndarray
    penetration: float
    in_contact: bool


class ContactModel(Plugin):
    """An environment: a surface plus a force law.

    Parameters
    ----------
    surface : geometry of the environment.
    """

    def __init__(self, surface: Surface) -> None:
        self.surface = surface

    @abstractmethod
    def contact_force(self, position_world: np.ndarray, velocity_world: np.ndarray) -> ContactForce:
        """Force on a contact point at ``position_world`` [m], velocity ``velocity_world`` [m/s].

        Called at every plant stage. The plant may pass read-only views of its own buffers,
        valid during the call: copy them to keep them.
        """

    def compiled_law(self) -> np.ndarray | None:
        """Parameters of this model's compiled law, or None: a plugin's law runs in Python.

        The built-in models have one (:mod:`afsmc_pin.contacts.compiled_law`).
        """
        return None


CONTACT_MODELS: Registry[type[ContactModel]] = Registry("contact model", ContactModel)
