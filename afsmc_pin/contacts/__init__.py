"""Contact models: the wrench the environment applies (plugins registered by name).

The surfaces they act on live in :mod:`afsmc_pin.geometry`; ``Plane``, ``Sphere``,
``Cylinder``, ``Surface`` and ``SURFACES`` are re-exported here so that
``from afsmc_pin.contacts import LinearSpring, Plane`` keeps working.
"""

from afsmc_pin.contacts.compiled_contact import contact_response
from afsmc_pin.contacts.compiled_law import CompiledLawContact
from afsmc_pin.contacts.contact_model import CONTACT_MODELS, ContactForce, ContactModel
from afsmc_pin.contacts.friction import FrictionalContact, FrictionParams, build_contact_model
from afsmc_pin.contacts.hunt_crossley import HuntCrossley
from afsmc_pin.contacts.kelvin_voigt import KelvinVoigt
from afsmc_pin.contacts.linear_spring import LinearSpring
from afsmc_pin.contacts.unilateral_contact import UnilateralContact
from afsmc_pin.geometry import SURFACES, Cylinder, Plane, Sphere, Surface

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
