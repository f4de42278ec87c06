"""A reference that switches to another one at a given time (a scheduled set-point change)."""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc_pin.references.reference import Reference, ReferenceSample


class Switched(Reference):
    """η_d(t) = before(t) for t < ``at``, after(t − at) from ``at`` on.

    The new reference's clock starts at the switch, so a ramp or a minimum-jerk move starts
    there (its ``start`` is the old reference's value at ``at``, see ``reference`` events).

    Parameters
    ----------
    before : the reference up to the switch.
    after : the reference from the switch on (same size).
    at : switch time [s].
    """

    def __init__(self, before: Reference, after: Reference, at: float) -> None:
        if before.size != after.size:
            raise ValueError(f"sizes differ: {before.size} and {after.size}")
        super().__init__(before.size)
        self.before, self.after, self.at = before, after, float(at)

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> Switched:
        """Not configurable by itself: built from ``reference`` events."""
        raise TypeError("Switched is built from 'reference' events")

    @property
    def vectorized(self) -> bool:  # type: ignore[override]
        """Whether both references broadcast over times."""
        return self.before.vectorized and self.after.vectorized

    def sample(self, t: float) -> ReferenceSample:
        """The old reference before the switch, the new one (on its own clock) after."""
        if np.ndim(t) == 0:
            if t < self.at - 1e-9:
                return self.before.sample(t)
            return self.after.sample(t - self.at)
        before = (np.asarray(t) < self.at - 1e-9)[:, None]
        old, new = self.before.sample(t), self.after.sample(t - self.at)
        return ReferenceSample(*(np.where(before, a, b) for a, b in zip(old, new, strict=True)))
