"""Distributions of a Monte Carlo study's parameters, and how a draw changes the config.

Each entry of a study's ``parameters`` names a dotted config key and a distribution::

    environment.contact.stiffness: {distribution: lognormal, median: 1.0e4, sigma: 0.5}
    environment.surface.point: {distribution: uniform, low: -0.005, high: 0.005,
                                apply: add, elements: [0]}
    estimates.robot.mass_scale: {distribution: uniform, low: 0.8, high: 1.2}
    sensing.force_rate: {distribution: choice, values: [model, filtered_derivative]}

``apply`` says what the drawn number d does to the base value b: ``value`` (default) sets
b = d, ``add`` sets b + d, ``scale`` sets b·d. A vector base value is drawn per element
(independent draws), all elements or the 0-based ``elements`` listed.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from statistics import NormalDist
from typing import Annotated, Any, Literal

import numpy as np
import pydantic

from afsmc_pin.validation import StrictModel

Apply = Literal["value", "add", "scale"]


class DistributionBase(StrictModel):
    """What every distribution shares: how the draw is applied, and to which elements."""

    apply: Apply = "value"
    # None: every element; an empty list would silently draw every element too: refused.
    elements: list[pydantic.NonNegativeInt] | None = pydantic.Field(None, min_length=1)

    @abstractmethod
    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """``size`` independent draws."""


class Uniform(DistributionBase):
    """Uniform on [low, high)."""

    distribution: Literal["uniform"]
    low: float
    high: float

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"needs finite low < high (got low={self.low}, high={self.high})")
        return self

    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """Draws from U(low, high)."""
        return rng.uniform(self.low, self.high, size).tolist()


class Normal(DistributionBase):
    """Normal with mean ``mean`` and standard deviation ``std`` > 0."""

    distribution: Literal["normal"]
    mean: float = pydantic.Field(allow_inf_nan=False)
    std: float = pydantic.Field(gt=0, allow_inf_nan=False)

    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """Draws from N(mean, std²)."""
        return rng.normal(self.mean, self.std, size).tolist()


class TruncatedNormal(DistributionBase):
    """Normal N(mean, std²) conditioned on [low, high] (inverse-CDF sampling)."""

    distribution: Literal["truncated_normal"]
    mean: float = pydantic.Field(allow_inf_nan=False)
    std: float = pydantic.Field(gt=0, allow_inf_nan=False)
    low: float
    high: float

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> TruncatedNormal:
        if not self.low < self.high:
            raise ValueError(f"needs low < high (got low={self.low}, high={self.high})")
        normal = NormalDist(self.mean, self.std)
        if normal.cdf(self.high) - normal.cdf(self.low) < 1e-12:
            raise ValueError(
                f"[{self.low}, {self.high}] holds no probability of N({self.mean}, {self.std}²)"
            )
        return self

    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """U ~ U(Φ(a), Φ(b)), x = Φ⁻¹(u)."""
        normal = NormalDist(self.mean, self.std)
        lower, upper = normal.cdf(self.low), normal.cdf(self.high)
        # Clipped inside (0, 1) for inv_cdf; the result is clipped to [low, high] against
        # round-off at the bounds.
        draws = np.clip(rng.uniform(lower, upper, size), 1e-300, 1.0 - 1e-16)
        return [float(np.clip(normal.inv_cdf(float(u)), self.low, self.high)) for u in draws]


class LogNormal(DistributionBase):
    """Log-normal: ``median``·exp(``sigma``·z), z ~ N(0, 1)."""

    distribution: Literal["lognormal"]
    median: float = pydantic.Field(gt=0, allow_inf_nan=False)
    sigma: float = pydantic.Field(gt=0, allow_inf_nan=False)

    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """Draws of median·exp(σ z)."""
        return (self.median * np.exp(self.sigma * rng.standard_normal(size))).tolist()


class Choice(DistributionBase):
    """One of ``values`` (any YAML values), with optional ``weights`` (normalised)."""

    distribution: Literal["choice"]
    values: list[Any] = pydantic.Field(min_length=1)
    weights: list[float] | None = None

    @pydantic.model_validator(mode="after")
    def _weights(self) -> Choice:
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise ValueError(f"has {len(self.weights)} weights for {len(self.values)} values")
            if any(not math.isfinite(w) or w < 0 for w in self.weights) or sum(self.weights) <= 0:
                raise ValueError(f"weights must be ≥ 0 with a positive sum (got {self.weights})")
        if self.apply != "value" and not all(_is_number(v) for v in self.values):
            raise ValueError(f"apply: {self.apply} needs numeric values (got {self.values})")
        return self

    def sample(self, rng: np.random.Generator, size: int) -> list[Any]:
        """Draws of the values (by index, so any YAML value can be chosen)."""
        p = None if self.weights is None else np.asarray(self.weights) / sum(self.weights)
        return [self.values[int(i)] for i in rng.choice(len(self.values), size, p=p)]


#: Any distribution, told apart by its ``distribution`` key.
Distribution = Annotated[
    Uniform | Normal | TruncatedNormal | LogNormal | Choice,
    pydantic.Field(discriminator="distribution"),
]


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def apply_draw(base: Any, draw: Any, apply: Apply) -> Any:
    """The new value of a scalar key: the draw itself, base + draw, or base·draw."""
    if apply == "value":
        return draw
    if apply == "add":
        return base + draw
    return base * draw
