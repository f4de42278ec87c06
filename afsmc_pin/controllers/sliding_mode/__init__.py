"""The sliding-mode family: the paper's AFSMC, SMC1/SMC2 and the ideal law, and their algebra.

``sliding_mode_controller`` (the base: s of eqs. 13-17 and the workspace layout),
``sliding_surface`` (eq. 13), ``decomposition`` (J⁺, J⁻, K⁺, K⁻ of eq. 6),
``reference_motion`` (q̇_r, q̈_r), ``tsk_fuzzy`` (eqs. 28-31), ``switching`` (φ of eq. 25),
and the laws ``afsmc`` (eqs. 42-44), ``ideal`` (eq. 22) and ``smc`` (eq. 25). The public
names are re-exported by :mod:`afsmc_pin.controllers`.
"""

__all__ = [
    "afsmc",
    "decomposition",
    "ideal",
    "reference_motion",
    "sliding_mode_controller",
    "sliding_surface",
    "smc",
    "switching",
    "tsk_fuzzy",
]
