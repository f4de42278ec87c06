"""The three references of a hybrid task: force F_d(t), task position x_d(t), posture q_d(t)."""

from __future__ import annotations

from typing import NamedTuple

from afsmc_pin.references.reference import Reference, ReferenceSample


class ReferenceSet(NamedTuple):
    """Desired force (l), task position (m) and joint posture (n) trajectories."""

    force: Reference
    position: Reference
    posture: Reference

    def sample(self, t: float) -> tuple[ReferenceSample, ReferenceSample, ReferenceSample]:
        """Force, position and posture samples at time ``t`` [s]."""
        return self.force.sample(t), self.position.sample(t), self.posture.sample(t)
