"""Gains: one value or one per joint (``gain``), and those derived from the model (``model_gains``).

The public names are re-exported by :mod:`afsmc_pin.controllers`.
"""

__all__ = ["gain", "model_gains"]
