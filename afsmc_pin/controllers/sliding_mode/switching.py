"""The switching functions φ(s; w) of eq. (25) (SMC1's sign, SMC2's boundary layers)."""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

import numpy as np

from afsmc_pin.compiled import kernel

#: Codes of the switching functions φ in a law's settings (:func:`switching_value`); a
#: negative code is no switching term (the ideal law of eq. 22).
SWITCHING_KINDS: dict[str, int] = {"sign": 0, "tanh": 1, "saturation": 2}
NO_SWITCHING = -1.0


@kernel(inline=True)
def switching_value(s, kind, width):
    """φ(s; w) of eq. (25), in [−1, 1]: sign(s) (kind 0), tanh(s/w) (1) or sat(s/w) (2)."""
    if kind == 0.0:
        if s > 0.0:
            return 1.0
        if s < 0.0:
            return -1.0
        return s * 0.0  # 0, or NaN for NaN as np.sign
    if kind == 1.0:
        return math.tanh(s / width)
    return min(max(s / width, -1.0), 1.0)


@kernel(inline=True)
def subtract_switching(s, K_p, kind, width, tau):
    """Eq. (25): τ ← τ − K_p φ(s), on the ideal law's τ of eq. (22)."""
    for j in range(s.size):
        tau[j] = tau[j] - K_p[j] * switching_value(s[j], kind, width)


@kernel
def switching_into(s, kind, width, out):
    """φ(s; w) elementwise into ``out`` (:func:`switching_value`)."""
    for j in range(s.size):
        out[j] = switching_value(s[j], kind, width)


def _switching(name: str, s: np.ndarray, width: float) -> np.ndarray:
    s = np.asarray(s, dtype=float)
    out = np.empty(s.shape)
    switching_into(s, float(SWITCHING_KINDS[name]), float(width), out)
    return out


#: φ(s; width) of eq. (25), elementwise, each with values in [−1, 1].
SWITCHING_FUNCTIONS: dict[str, Callable[[np.ndarray, float], np.ndarray]] = {
    name: partial(_switching, name) for name in SWITCHING_KINDS
}
