"""afsmc_pin: hybrid force/position control of robot arms in uncertain contact.

Adaptive fuzzy sliding-mode control (AFSMC) and its baselines on any URDF arm, with
Pinocchio supplying M, C, G, J and J̇q̇. ``afsmc_pin.load_controller(config)`` builds a
controller for a real robot's loop from its config alone. Sub-packages: ``robot``,
``geometry``, ``contacts``, ``controllers``, ``references``, ``simulation``, ``experiments``,
``reproduce``, ``viz`` (``docs/developer/architecture.md``).
"""

from typing import Any

from afsmc_pin.exceptions import AfsmcError

__version__ = "0.1.0"

__all__ = ["AfsmcError", "__version__", "load_controller"]


def __getattr__(name: str) -> Any:
    """``afsmc_pin.load_controller``, imported on first use (``--help`` stays light)."""
    if name == "load_controller":
        from afsmc_pin.experiments.runs.controller_build import load_controller

        return load_controller
    raise AttributeError(f"module 'afsmc_pin' has no attribute {name!r}")
