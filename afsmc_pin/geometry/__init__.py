"""Surface geometry: where the environment is, its outward normal, paths and drawings on it.

Plugins registered by name in :data:`SURFACES` (``plane``, ``sphere``, ``cylinder``). The
contact laws (:mod:`afsmc_pin.contacts`), the controllers' beliefs of the environment, the
references that run on a surface and the viewer all read a :class:`Surface`; it imports
nothing of theirs.
"""

from afsmc_pin.geometry.cylinder import Cylinder
from afsmc_pin.geometry.plane import Plane
from afsmc_pin.geometry.sphere import Sphere
from afsmc_pin.geometry.surface import SURFACES, NormalRates, Surface

__all__ = ["SURFACES", "Cylinder", "NormalRates", "Plane", "Sphere", "Surface"]
