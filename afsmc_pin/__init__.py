"""afsmc_pin: hybrid force/position control of robot arms in uncertain contact.

Adaptive fuzzy sliding-mode control (AFSMC) and its baselines on any URDF arm, with
Pinocchio supplying M, C, G, J and J̇q̇. Sub-packages: ``robot``, ``contacts``,
``controllers``, ``references``, ``simulation``, ``experiments``, ``viz``.
"""

from afsmc_pin.exceptions import AfsmcError

__version__ = "0.1.0"

__all__ = ["AfsmcError", "__version__"]
