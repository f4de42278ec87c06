"""How fast a redundant arm's self-motion drifts, told apart from the motion its path drives.

e(t) = J⁻(q)(q − q_d) is the part of the posture error the task does not fix (the
self-motion the J⁻ s_q term of eq. (16) must hold). On a cyclic path (a circle) it moves lap
after lap with the path, by tenths of a radian, without going anywhere: a least-squares slope
of e over the last half of a run reads that periodic motion as a walk (a part of amplitude A
and angular frequency ω biases it by up to ~12 A / (ω T²) over a window T: 110 mrad/min on a
40 s TIAGo run whose posture repeats to 1e-15 rad every 2 s lap). So the drift is measured
between instants at which the run's *references* are the same, where a posture that only
follows its path is the same too (:func:`posture_drift`):

- **periods**: the reference state (desired task coordinates x_d, force F_d and posture q_d
  and their change per log row, which tells a stroke's way out from its way back) at the end
  of the run repeats at earlier rows of the last half: t₁ the first, P the period (at least
  two periods, spanning half the last half). e is averaged over each period from a row that
  repeats (the same phases in every period), and the drift is the least-squares slope of
  those period means against their centres: a fit over whole periods.
- **hold**: the references are constant over at least the second half of the last half (a
  hold on the surface): the least-squares slope of e over that hold, as nothing repeats there.
- neither (the references move without repeating, e.g. a slow stroke through the whole last
  half, or laps longer than a quarter of the run): not measured (None); a posture that
  follows a path which never returns cannot be told from one that walks away from it.

The bound, for e = c + βt + p(t) + u(t), p with the references' period, u the rest (a limit
cycle of its own, noise, a transient), L the span of the period centres (≥ P): the walk β
is recovered exactly (the mean of a line over the phases is its value at their mean); p
has the same mean in every period but for the phase mismatch ε of each period's first row
(0 when P is a whole number of log rows, as a 2 s lap at 1 ms control, else ≤ h/2 for rows h
apart), which biases the slope by ≤ 3 max‖ṗ‖ ε / L (a least-squares slope of values within
±E over a span L is ≤ 3E/L): ≤ 2 mrad/min for 0.4 rad at π rad/s, h = 1 ms, L = 56 s, and
1e-7 rad/min measured with P = 2.00037 s; u errs by ≤ 3 max_k ‖ū_k − ū‖ / L over its period
means ū_k, ≤ 6 A′ / (ω′ P L) for a sinusoid of its own (amplitude A′, angular frequency ω′:
its mean over a period is ≤ 2 A′ / (ω′ P)); measured, as small as the slope over the whole
window makes it (~12 A′ / (ω′ T²)). The slope over the whole last half T that this replaces
read p itself as a walk, by up to ~12 A / (ω T²). A hold errs by ≤ 12 A′ / (ω′ T²) for an
oscillation of its own over the hold's length T.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

#: Relative span (of a state component over the window, × (1 + its largest |value|)) below
#: which the component counts as constant: numerical dust of a reference that has arrived.
CONSTANT_SPAN = 1e-6
#: The largest mismatch, × each moving component's span over the window, of a row that
#: counts as repeating the end's reference state (the match itself is within about one
#: row's change at the end, which is smaller unless a row moves the reference by > 1 %).
REPEAT_TOLERANCE = 0.01
#: A row whose mismatch to the end's state (× span) is at most this holds the same reference.
HOLD_MISMATCH = 1e-9
#: Rows at most where e is evaluated (evenly strided; the same phases in every period).
SAMPLES = 1000
#: The measurement must span at least this fraction of the last half [-].
MIN_SPAN_FRACTION = 0.5


class PostureDrift(NamedTuple):
    """The drift of e = J⁻(q − q_d) over the last half of a run.

    Attributes
    ----------
    rate : 60 ‖de/dt‖ [rad/min], None when not measured (``method`` says why).
    method : ``periods``, ``hold`` or ``not measured`` (module docstring).
    start : the first instant of the measurement [s] (t₁; the hold's start), or None.
    period : the references' period P [s] (``periods``), else None.
    """

    rate: float | None
    method: str
    start: float | None = None
    period: float | None = None


def reference_state(x_d: np.ndarray, F_d: np.ndarray, q_d: np.ndarray) -> np.ndarray:
    """What a run is asked at each log row: x_d, F_d, q_d and their change per row, (N, k)."""
    state = np.hstack([np.reshape(part, (len(x_d), -1)) for part in (x_d, F_d, q_d)])
    change = np.diff(state, axis=0, prepend=state[:1])
    change[0] = change[1] if len(state) > 1 else 0.0
    return np.hstack([state, change])


def slope_rate(t: np.ndarray, vectors: np.ndarray) -> float | None:
    """60 ‖β‖ [rad/min], β the least-squares slope of e ≈ α + β t (one per joint); None < 2 rows."""
    if len(t) < 2:
        return None
    times = t - float(np.mean(t))
    values = vectors - np.mean(vectors, axis=0)
    return 60.0 * float(np.linalg.norm(times @ values / float(times @ times)))


def _mismatch(window: np.ndarray) -> np.ndarray | None:
    """Per row of ``window``: max over moving components of |r − r_end| / span; None: none move."""
    span = np.ptp(window, axis=0)
    moving = span > CONSTANT_SPAN * (1.0 + np.max(np.abs(window), axis=0))
    if not moving.any():
        return None
    return np.max(np.abs(window[:, moving] - window[-1, moving]) / span[moving], axis=1)


def _repeats(distance: np.ndarray) -> np.ndarray:
    """Window rows that repeat the end's state: the best row of each run of matching rows."""
    tolerance = min(REPEAT_TOLERANCE, 1.5 * float(distance[-2]) + 1e-12)
    rows = np.flatnonzero(distance <= tolerance)
    runs = np.split(rows, np.flatnonzero(np.diff(rows) > 1) + 1)
    return np.array([run[np.argmin(distance[run])] for run in runs], dtype=int)


def posture_drift(
    t: np.ndarray,
    reference: np.ndarray,
    posture_at: Callable[[np.ndarray], np.ndarray],
) -> PostureDrift:
    """The self-motion's drift over the last half of a run (module docstring).

    Parameters
    ----------
    t : log times [s], (N,), evenly spaced.
    reference : the reference state per row (:func:`reference_state`), (N, k).
    posture_at : e = J⁻(q)(q − q_d) at given log rows [rad], (rows,) → (rows, n).
    """
    begin = int(np.searchsorted(t, 0.5 * (float(t[0]) + float(t[-1]))))
    window, times = reference[begin:], t[begin:]
    if len(times) < 3:
        return PostureDrift(None, "not measured")
    span = float(times[-1] - times[0])
    distance = _mismatch(window)
    if distance is None:  # constant references: the whole last half holds
        rows = _strided(0, len(times), SAMPLES)
        return PostureDrift(
            slope_rate(times[rows], posture_at(begin + rows)), "hold", float(times[0])
        )
    held = len(distance) - int(np.argmax(distance[::-1] > HOLD_MISMATCH))  # the end's hold
    if distance[-2] <= HOLD_MISMATCH and times[-1] - times[held] >= MIN_SPAN_FRACTION * span:
        rows = _strided(held, len(times), SAMPLES)
        return PostureDrift(
            slope_rate(times[rows], posture_at(begin + rows)), "hold", float(times[held])
        )
    repeats = _repeats(distance)
    if len(repeats) < 3 or times[-1] - times[repeats[0]] < MIN_SPAN_FRACTION * span:
        return PostureDrift(None, "not measured")
    lengths = np.diff(repeats)
    period = int(lengths[-1])
    if np.any(np.abs(lengths - period) > 1):
        return PostureDrift(None, "not measured")  # not periodic: repeats at odd intervals
    # Each period from a row that repeats the end's state, on the same phases: the mean of
    # a part with the references' period is the same in every one of them.
    phases = _strided(0, int(lengths.min()), max(SAMPLES // len(lengths), 1))
    starts = repeats[:-1]
    rows = (starts[:, None] + phases[None, :]).ravel()
    means = posture_at(begin + rows).reshape(len(starts), len(phases), -1).mean(axis=1)
    centres = times[starts] + float(np.mean(times[phases] - times[0]))
    return PostureDrift(
        slope_rate(centres, means),
        "periods",
        float(times[repeats[0]]),
        float(times[repeats[-1]] - times[repeats[-2]]),
    )


def _strided(start: int, stop: int, samples: int) -> np.ndarray:
    """About ``samples`` rows of [start, stop), evenly strided."""
    return np.arange(start, stop, max((stop - start) // samples, 1))
