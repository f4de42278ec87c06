"""A tool orientation that follows the surface normal: R_d(t), ω_d(t), ω̇_d(t).

The tool axis â (a unit vector in the task frame, e.g. its z axis) is kept at the angle α
(``tilt``) to the inward normal −n̂, tilted toward a tangent direction t̂. At the start the
tool is turned, if it is not there already, from its start orientation R₀ onto that
direction by the smallest rotation exp(φ_A), along a minimum-jerk profile s(t) over
``align_duration``. Along the path the whole tool frame is then carried by the *swing*
S(t): the smallest rotation taking the start normal n̂₀ to the normal n̂(t),

    S = c I + [k]ₓ + k kᵀ/(1 + c),   k = n̂₀ × n̂,  c = n̂₀ · n̂,
    R_d(t) = S(t) exp(s(t) φ_A) R₀.

S(t) depends on n̂(t) only, so the tool does not wind up about its axis over repeated
circles (a parallel-transported frame would, by the holonomy of a curved surface). The
references are what the task space reads on its orientation rows
(:mod:`afsmc_pin.robot.task_space`): the rotation vector φ_d = log₃(R_d R_oᵀ), the *world
angular velocity* ω_d and its rate ω̇_d, from n̂, ṅ, n̈ in closed form (not from
differences of angles):

    ω_S = n̂ × ṅ − g n̂,  g = (k · ṅ)/(1 + c),
    ω̇_S = n̂ × n̈ − ġ n̂ − g ṅ,  ġ = ((k · n̈)(1 + c) − (k · ṅ)(n̂₀ · ṅ))/(1 + c)²,
    ω_d = ω_S + ṡ S φ_A,  ω̇_d = ω̇_S + s̈ S φ_A + ṡ ω_S × (S φ_A).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import NormalRates
from afsmc_pin.references.minimum_jerk import minimum_jerk_profile
from afsmc_pin.robot.so3 import exp3_into, rotation_vector_into
from afsmc_pin.validation import StrictModel

#: Largest angle between the start tool axis and the inward normal that is aligned [deg];
#: beyond it the tool axis is more likely the wrong axis than a tool to turn over.
MAX_START_ANGLE_DEG = 90.0


class ToolOrientationParams(StrictModel):
    """How the tool axis follows the surface normal (``orientation: normal`` of a path)."""

    axis: tuple[float, float, float] = pydantic.Field(
        (0.0, 0.0, 1.0),
        description="the tool axis in the task frame, pointing into the surface (ISO 9787: z)",
    )
    tilt: float = pydantic.Field(
        0.0, ge=0.0, lt=90.0, description="angle of the tool axis to the inward normal [deg]"
    )
    tilt_direction: tuple[float, float, float] | None = pydantic.Field(
        None,
        description="world direction the tool leans toward (default: the path's direction)",
    )
    align_duration: float = pydantic.Field(
        1.0, ge=0.0, description="minimum-jerk turn onto the normal at the start [s]"
    )


class Orientations(NamedTuple):
    """Rotations and their rates on N rows.

    Attributes
    ----------
    rotation : R_d, world frame, shape (N, 3, 3).
    angular_velocity : ω_d, world [rad/s], shape (N, 3).
    angular_acceleration : ω̇_d, world [rad/s²], shape (N, 3).
    """

    rotation: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray


def swing_rates(start_normal: np.ndarray, normal: NormalRates) -> Orientations:
    """S(t), ω_S, ω̇_S of the smallest rotation from ``start_normal`` to n̂(t) (module)."""
    n, rate, acceleration = (np.atleast_2d(part) for part in normal)
    k = np.cross(start_normal, n)
    c = n @ start_normal
    rows = len(n)
    skew = np.zeros((rows, 3, 3))
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    skew -= np.transpose(skew, (0, 2, 1))
    outer = k[:, :, None] * k[:, None, :] / (1.0 + c)[:, None, None]
    swing = c[:, None, None] * np.eye(3) + skew + outer
    k_rate = np.sum(k * rate, axis=1)
    g = k_rate / (1.0 + c)
    g_rate = (np.sum(k * acceleration, axis=1) * (1.0 + c) - k_rate * (rate @ start_normal)) / (
        1.0 + c
    ) ** 2
    omega = np.cross(n, rate) - g[:, None] * n
    omega_rate = np.cross(n, acceleration) - g_rate[:, None] * n - g[:, None] * rate
    return Orientations(swing, omega, omega_rate)


class ToolOrientation:
    """R_d(t) of a tool that follows the surface normal (module docstring).

    Parameters
    ----------
    start_rotation : R₀, the task frame's orientation at the start, world, shape (3, 3).
    start_normal : outward normal n̂₀ at the start point, shape (3,).
    tilt_direction : world direction the tool leans toward, not along n̂₀, shape (3,).
    params : tool axis, tilt, alignment duration.
    config_key : config key of the tool section, for error messages.
    """

    def __init__(
        self,
        start_rotation: np.ndarray,
        start_normal: np.ndarray,
        tilt_direction: np.ndarray,
        params: ToolOrientationParams,
        config_key: str,
    ) -> None:
        self.params = params
        axis = np.asarray(params.axis, dtype=float)
        if not float(np.linalg.norm(axis)) > 1e-12:
            raise ConfigError(config_key + ".axis", f"{axis.tolist()} has zero length")
        #: â, the tool axis in the task frame
        self.tool_axis = axis / np.linalg.norm(axis)
        self.start_rotation = np.array(start_rotation, dtype=float)
        self.start_normal = np.asarray(start_normal, dtype=float)
        lean = tilt_direction - (tilt_direction @ self.start_normal) * self.start_normal
        lean /= np.linalg.norm(lean)
        tilt = np.deg2rad(params.tilt)
        #: the tool axis wanted at the start, world frame
        self.start_direction = -np.cos(tilt) * self.start_normal + np.sin(tilt) * lean
        axis_world = self.start_rotation @ self.tool_axis
        angle_to_normal = np.degrees(np.arccos(np.clip(-axis_world @ self.start_normal, -1, 1)))
        if angle_to_normal > MAX_START_ANGLE_DEG:
            raise ConfigError(
                config_key + ".axis",
                f"the tool axis {list(params.axis)} of the task frame points away from the "
                f"surface at the start ({angle_to_normal:.1f}° from the inward normal, at most "
                f"{MAX_START_ANGLE_DEG:g}° allowed): give the frame axis that points into the "
                "surface",
            )
        #: φ_A, world rotation vector turning the start tool axis onto start_direction
        self.alignment = _smallest_rotation(axis_world, self.start_direction)

    def alignment_profile(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """s(t), ṡ, s̈ of the start alignment (1, 0, 0 once aligned or with no duration)."""
        duration = self.params.align_duration
        if duration <= 0.0:
            return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
        profile = minimum_jerk_profile(t / duration)
        return (
            np.asarray(profile.value) + 0.0 * t,
            np.asarray(profile.rate) / duration + 0.0 * t,
            np.asarray(profile.acceleration) / duration**2 + 0.0 * t,
        )

    def sample(self, t: np.ndarray, normal: NormalRates) -> Orientations:
        """R_d, ω_d, ω̇_d at the times ``t`` [s] (N,) where the normal is ``normal`` (N, 3)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        swing = swing_rates(self.start_normal, normal)
        s, s_rate, s_acceleration = self.alignment_profile(t)
        aligned = np.empty((len(t), 3, 3))
        for row, fraction in enumerate(s):
            exp3_into(fraction * self.alignment, aligned[row])
        rotation = swing.rotation @ aligned @ self.start_rotation
        turned = swing.rotation @ self.alignment  # S φ_A, (N, 3)
        omega = swing.angular_velocity + s_rate[:, None] * turned
        omega_rate = (
            swing.angular_acceleration
            + s_acceleration[:, None] * turned
            + s_rate[:, None] * np.cross(swing.angular_velocity, turned)
        )
        return Orientations(rotation, omega, omega_rate)


def rotation_vectors(rotations: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """φ = log₃(R R_oᵀ) of N rotations (N, 3, 3) relative to R_o (3, 3) [rad], shape (N, 3)."""
    out = np.empty((len(rotations), 3))
    scratch = np.empty((3, 3))
    origin = np.ascontiguousarray(origin, dtype=float)
    for row, rotation in enumerate(rotations):
        rotation_vector_into(np.ascontiguousarray(rotation), origin, scratch, out[row])
    return out


def _smallest_rotation(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation vector of the smallest rotation taking unit ``source`` onto unit ``target``."""
    axis = np.cross(source, target)
    sine = float(np.linalg.norm(axis))
    angle = float(np.arctan2(sine, float(source @ target)))
    if sine < 1e-12:
        return np.zeros(3)
    return angle * axis / sine
