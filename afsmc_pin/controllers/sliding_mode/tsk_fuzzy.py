"""Zero-order TSK fuzzy system of eqs. (28)-(31): τ_j = θ_jᵀ W_j(s_j)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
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

#: Rows of a rule-base array (:attr:`TSKFuzzy.rules`): centre, width σ, slope, is-gaussian.
CENTER, SIGMA, SLOPE, IS_GAUSSIAN = 0, 1, 2, 3
RULE_ROWS = 4


@kernel(inline=True)
def fuzzy_memberships(s, rules, out):
    """μ_r(s_j) into ``out`` (n, n_r): gaussian exp(−((s − c)/σ)²) (eq. 28) or sigmoid.

    The sigmoid is 1/(1 + exp(−a (s − c))), its exponent clipped to ±700 (exp stays finite).
    """
    for j in range(s.size):
        for r in range(rules.shape[1]):
            offset = s[j] - rules[CENTER, r]
            if rules[IS_GAUSSIAN, r] != 0.0:
                out[j, r] = np.exp(-((offset / rules[SIGMA, r]) ** 2))
            else:
                exponent = min(max(-rules[SLOPE, r] * offset, -700.0), 700.0)
                out[j, r] = 1.0 / (1.0 + np.exp(exponent))


@kernel(inline=True)
def fuzzy_weights(s, rules, out):
    """Eq. (31) into ``out`` (n, n_r): W_j^r = μ_r(s_j)/Σ_r μ_r(s_j).

    Where every membership underflows (a rule base with gaps), the nearest rule takes the
    whole weight.
    """
    fuzzy_memberships(s, rules, out)
    for j in range(s.size):
        total = 0.0
        for r in range(rules.shape[1]):
            total += out[j, r]
        if total < 1e-300:
            out[j, :] = 0.0
            out[j, np.argmin(np.abs(s[j] - rules[CENTER]))] = 1.0
            total = 1.0
        for r in range(rules.shape[1]):
            out[j, r] = out[j, r] / total


@kernel(inline=True)
def fuzzy_output(theta, W, out):
    """Eq. (30) into ``out`` (n,): τ_j = θ_jᵀ W_j for every joint; θ, W of shape (n, n_r)."""
    for j in range(out.size):
        total = 0.0
        for r in range(W.shape[1]):
            total += theta[j, r] * W[j, r]
        out[j] = total


class TSKFuzzy:
    """Singleton fuzzifier, product inference, centre-average defuzzifier (eq. 29).

    The same rule base is applied to every joint's sliding variable s_j.

    Parameters
    ----------
    membership_functions : the n_r fuzzy sets A^r.
    rules : a (RULE_ROWS, n_r) array to hold the rule base (a part of a controller's
        workspace), or None for an array of its own.
    """

    def __init__(
        self, membership_functions: Sequence[MembershipFunction], rules: np.ndarray | None = None
    ) -> None:
        if len(membership_functions) < 2:
            raise ValueError("a TSK rule base needs at least two membership functions")
        self.n_rules = len(membership_functions)
        shape = (RULE_ROWS, self.n_rules)
        if rules is not None and rules.shape != shape:
            raise ValueError(f"a rule base has shape {shape}, got {rules.shape}")
        #: the rule base as rows centre, σ, slope, is-gaussian (CENTER, SIGMA, ...), (4, n_r)
        self.rules = np.empty(shape) if rules is None else rules
        self.rules[:] = np.array(
            [
                [mf.center for mf in membership_functions],
                [mf.sigma or 1.0 for mf in membership_functions],
                [mf.slope or 0.0 for mf in membership_functions],
                [float(mf.type == "gaussian") for mf in membership_functions],
            ]
        )

    def memberships(self, s: np.ndarray) -> np.ndarray:
        """μ_r(s_j) for each joint j and rule r, shape (n, n_r)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.empty((s.size, self.n_rules))
        fuzzy_memberships(s, self.rules, out)
        return out

    def weights(self, s: np.ndarray) -> np.ndarray:
        """Normalised firing strengths W_j^r, eq. (31), shape (n, n_r); rows sum to 1."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.empty((s.size, self.n_rules))
        fuzzy_weights(s, self.rules, out)
        return out

    @staticmethod
    def output(theta: np.ndarray, W: np.ndarray) -> np.ndarray:
        """τ_j = θ_jᵀ W_j for every joint, eq. (30); θ and W of shape (n, n_r)."""
        theta, W = np.asarray(theta, dtype=float), np.asarray(W, dtype=float)
        out = np.empty(W.shape[0])
        fuzzy_output(theta, W, out)
        return out
