"""Metrics section 4 of the paper needs beyond a run's standard ones.

:func:`paper_metrics` runs in each sweep worker on the case's full log (before thinning),
so peaks are those of every control step.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc_pin.experiments.runs.metrics import TORQUE_TV_AFTER, settling_time

#: The force has risen when it first reaches this fraction of its final reference.
RISE_FRACTION = 0.9
#: A position has settled when it stays within this fraction of its stroke
#: |x_d(end) − x_d(0)| (1 % of the paper's 0.5 m: 5 mm).
POSITION_SETTLING_BAND = 0.01


def paper_metrics(arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> dict[str, Any]:
    """Per task axis: the peak of x and the settling time of x; the final joint speed.

    Returns
    -------
    ``task_position_max_m`` {axis: max x [m]} (Table 3's max(x1));
    ``position_settling_time_s`` {axis: [s] or None} for every axis whose reference moves
    (into ±``POSITION_SETTLING_BAND`` of the stroke, None if it never settles);
    ``joint_speed_final_max_rad_s`` max_j |q̇_j| at the end [rad/s];
    ``torque_max_abs_after_kick_Nm`` per joint max |τ| for t > 0.1 s [N·m] (after the
    initial kick); ``force_rise_time_s`` first time F reaches ``RISE_FRACTION``·F_d(end)
    [s] (None if never); ``force_peak_at_end`` whether max F is the last sample, i.e. the
    force is still rising when the run ends and the overshoot is only a lower bound.
    """
    t, x, x_d = arrays["t"], arrays["x"], arrays["x_d"]
    axes = list(meta["axes"])
    settling: dict[str, float | None] = {}
    for i, axis in enumerate(axes):
        stroke = float(x_d[-1, i] - x_d[0, i])
        if abs(stroke) > 1e-9:
            settling[axis] = settling_time(t, x[:, i], x_d[:, i], POSITION_SETTLING_BAND, stroke)
    F, F_d = arrays["F"][:, 0], arrays["F_d"][:, 0]
    risen = np.flatnonzero(F >= RISE_FRACTION * F_d[-1]) if len(F) else np.array([], int)
    late = t > TORQUE_TV_AFTER
    tau = arrays["tau"]
    return {
        "task_position_max_m": {axis: float(np.max(x[:, i])) for i, axis in enumerate(axes)},
        "position_settling_time_s": settling,
        "force_rise_time_s": float(t[risen[0]]) if risen.size else None,
        "force_peak_at_end": bool(len(F) > 1 and int(np.argmax(F)) == len(F) - 1),
        "joint_speed_final_max_rad_s": float(np.max(np.abs(arrays["v"][-1]))),
        "torque_max_abs_after_kick_Nm": [
            float(value) for value in np.max(np.abs(tau[late]), axis=0, initial=0.0)
        ],
    }
