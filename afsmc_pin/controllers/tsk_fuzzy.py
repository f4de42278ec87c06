"""Zero-order TSK fuzzy system of eqs. (28)-(31): τ_j = θ_jᵀ W_j(s_j)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
import pydantic

from afsmc_pin.validation import StrictModel


class MembershipFunction(StrictModel):
    """One fuzzy set on a sliding variable.

    ``gaussian``: μ(s) = exp(−((s − center)/sigma)²), eq. (28).
    ``sigmoid``: μ(s) = 1/(1 + exp(−slope (s − center))), MATLAB's ``sigmf``; a negative
    slope gives a left shoulder (NB), a positive one a right shoulder (PB).
    """

    type: Literal["gaussian", "sigmoid"]
    center: float
    sigma: float | None = pydantic.Field(None, gt=0, description="gaussian width")
    slope: float | None = pydantic.Field(None, description="sigmoid slope [1/(unit of s)]")

    @pydantic.model_validator(mode="after")
    def _check_shape_parameter(self) -> MembershipFunction:
        if self.type == "gaussian" and (self.sigma is None or self.slope is not None):
            raise ValueError("a gaussian membership function takes 'sigma' (and no 'slope')")
        if self.type == "sigmoid" and (self.slope is None or self.sigma is not None):
            raise ValueError("a sigmoid membership function takes 'slope' (and no 'sigma')")
        return self


_GAUSSIAN_SIGMA = float(np.sqrt(0.0008))

#: Eq. (56) read as MATLAB's sigmf with slope 50 (ERRATA 2): NB NM NS PS PM PB.
PAPER_STEEP = (
    MembershipFunction(type="sigmoid", center=-0.2, slope=-50.0),
    MembershipFunction(type="gaussian", center=-0.12, sigma=_GAUSSIAN_SIGMA),
    MembershipFunction(type="gaussian", center=-0.04, sigma=_GAUSSIAN_SIGMA),
    MembershipFunction(type="gaussian", center=0.04, sigma=_GAUSSIAN_SIGMA),
    MembershipFunction(type="gaussian", center=0.12, sigma=_GAUSSIAN_SIGMA),
    MembershipFunction(type="sigmoid", center=0.2, slope=50.0),
)

#: Eq. (56) as printed: 1/(1 + exp((s ± 0.2)/∓50)), NB and PB ≈ 0.5 everywhere (ERRATA 2).
PAPER_AS_PRINTED = (
    MembershipFunction(type="sigmoid", center=-0.2, slope=-1.0 / 50.0),
    *PAPER_STEEP[1:5],
    MembershipFunction(type="sigmoid", center=0.2, slope=1.0 / 50.0),
)

MEMBERSHIP_PRESETS = {"paper_steep": PAPER_STEEP, "paper_as_printed": PAPER_AS_PRINTED}


class TSKFuzzy:
    """Singleton fuzzifier, product inference, centre-average defuzzifier (eq. 29).

    The same rule base is applied to every joint's sliding variable s_j.

    Parameters
    ----------
    membership_functions : the n_r fuzzy sets A^r.
    """

    def __init__(self, membership_functions: Sequence[MembershipFunction]) -> None:
        if len(membership_functions) < 2:
            raise ValueError("a TSK rule base needs at least two membership functions")
        kinds = np.array([mf.type == "gaussian" for mf in membership_functions])
        self.n_rules = len(membership_functions)
        self._is_gaussian = kinds
        self._center = np.array([mf.center for mf in membership_functions])
        self._sigma = np.array([mf.sigma or 1.0 for mf in membership_functions])
        self._slope = np.array([mf.slope or 0.0 for mf in membership_functions])

    def memberships(self, s: np.ndarray) -> np.ndarray:
        """μ_r(s_j) for each joint j and rule r, shape (n, n_r)."""
        offset = np.atleast_1d(s)[:, None] - self._center
        gaussian = np.exp(-((offset / self._sigma) ** 2))
        # exp(±700) stays finite (np.minimum/np.maximum: a clip without np.clip's overhead)
        exponent = np.minimum(np.maximum(-self._slope * offset, -700.0), 700.0)
        sigmoid = 1.0 / (1.0 + np.exp(exponent))
        return np.where(self._is_gaussian, gaussian, sigmoid)

    def weights(self, s: np.ndarray) -> np.ndarray:
        """Normalised firing strengths W_j^r = μ_r(s_j)/Σ_r μ_r(s_j), eq. (31), shape (n, n_r).

        Each row sums to 1. Where every membership underflows (a rule base with gaps), the
        nearest rule takes the whole weight.
        """
        mu = self.memberships(s)
        total = mu.sum(axis=1, keepdims=True)
        empty = total[:, 0] < 1e-300
        if empty.any():
            nearest = np.argmin(np.abs(np.atleast_1d(s)[empty, None] - self._center), axis=1)
            mu[empty] = 0.0
            mu[np.flatnonzero(empty), nearest] = 1.0
            total = mu.sum(axis=1, keepdims=True)
        return mu / total

    @staticmethod
    def output(theta: np.ndarray, W: np.ndarray) -> np.ndarray:
        """τ_j = θ_jᵀ W_j for every joint, eq. (30); θ and W of shape (n, n_r)."""
        return (theta * W).sum(axis=1)
