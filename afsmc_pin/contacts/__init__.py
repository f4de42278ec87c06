"""Contact models (plugins registered by name) and surface geometry."""

from afsmc_pin.contacts.compiled_contact import contact_response
from afsmc_pin.contacts.compiled_law import CompiledLawContact
from afsmc_pin.contacts.contact_model import CONTACT_MODELS, ContactForce, ContactModel
from afsmc_pin.contacts.cylinder import Cylinder
from afsmc_pin.contacts.friction import FrictionalContact, FrictionParams, build_contact_model
from afsmc_pin.contacts.hunt_crossley import HuntCrossley
from afsmc_pin.contacts.kelvin_voigt import KelvinVoigt
from afsmc_pin.contacts.linear_spring import LinearSpring
from afsmc_pin.contacts.plane import Plane
from afsmc_pin.contacts.sphere import Sphere
from afsmc_pin.contacts.surface import SURFACES, Surface
from afsmc_pin.contacts.unilateral_contact import UnilateralContact

__all__ = [
    "CONTACT_MODELS",
    "CompiledLawContact",
    "SURFACES",
    "ContactForce",
    "ContactModel",
    "Cylinder",
    "FrictionParams",
    "FrictionalContact",
    "HuntCrossley",
    "KelvinVoigt",
    "LinearSpring",
    "Plane",
    "Sphere",
    "Surface",
    "UnilateralContact",
    "build_contact_model",
    "contact_response",
]
