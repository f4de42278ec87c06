"""Which log rows become animation frames: the log is downsampled to a frame rate.

A log has one row per control step (5000 rows per simulated second for the paper's
0.2 ms period). A replay shows the row nearest to every 1/fps of simulated time, plus the
last row, so a 10 s run at the default 30 frames per second has 301 frames. Runs longer than
``max_frames / fps`` get a lower frame rate so that the page stays small.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

from afsmc_pin.exceptions import ConfigError

if TYPE_CHECKING:  # numpy is imported by select_frames: the CLI's parser reads the constants
    import numpy as np

#: Frames per simulated second of a replay, unless asked otherwise.
DEFAULT_FPS = 30.0
#: Most frames a replay holds (100 s at 30 frames per second).
MAX_FRAMES = 3001


class FrameSelection(NamedTuple):
    """Log rows shown as animation frames.

    Attributes
    ----------
    indices : log rows, increasing, shape (K,).
    times : their times [s], shape (K,).
    fps : frames per simulated second actually used [1/s] (lower than asked for long runs).
    """

    indices: np.ndarray
    times: np.ndarray
    fps: float


def select_frames(
    t: np.ndarray, fps: float = DEFAULT_FPS, max_frames: int = MAX_FRAMES
) -> FrameSelection:
    """Rows nearest to t0 + k/fps (k = 0, 1, ...) and the last row.

    Parameters
    ----------
    t : log times [s], increasing, shape (N,).
    fps : frames per simulated second [1/s], > 0.
    max_frames : upper bound on the number of frames (>= 2); the frame rate is lowered to
        (max_frames - 1) / duration if needed.
    """
    import numpy as np

    if not (np.isfinite(fps) and fps > 0):
        raise ConfigError("--fps", f"frames per second must be > 0 (got {fps})")
    if max_frames < 2:
        raise ConfigError("max_frames", f"must be >= 2 (got {max_frames})")
    t = np.asarray(t, dtype=float)
    duration = float(t[-1] - t[0])
    if duration <= 0.0:
        return FrameSelection(np.array([len(t) - 1]), t[-1:], float(fps))
    fps = min(float(fps), (max_frames - 1) / duration)
    targets = t[0] + np.arange(int(np.floor(duration * fps + 1e-9)) + 1) / fps
    right = np.clip(np.searchsorted(t, targets), 1, len(t) - 1)
    nearer_left = (targets - t[right - 1]) <= (t[right] - targets)
    indices = np.unique(np.append(np.where(nearer_left, right - 1, right), len(t) - 1))
    return FrameSelection(indices, t[indices], fps)
