"""Contact models (plugins registered by name) and surface geometry."""

from afsmc_pin.contacts.contact_model import CONTACT_MODELS, ContactForce, ContactModel
from afsmc_pin.contacts.linear_spring import LinearSpring
from afsmc_pin.contacts.plane import Plane
from afsmc_pin.contacts.surface import SURFACES, Surface

__all__ = [
    "CONTACT_MODELS",
    "SURFACES",
    "ContactForce",
    "ContactModel",
    "LinearSpring",
    "Plane",
    "Surface",
]
