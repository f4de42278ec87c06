"""The rotation vector of a rotation and back: log₃ and exp₃ of SO(3), compiled.

The orientation task coordinates and their error (:mod:`afsmc_pin.robot.task_space`) are
rotation vectors φ = θ û (|φ| = θ ∈ [0, π]). These kernels run inside a control step;
the test suite checks them against Pinocchio's ``log3``/``exp3``.
"""

from __future__ import annotations

import math

from afsmc_pin.compiled import kernel

#: Below this angle [rad] the series of θ/(2 sin θ) and of sin θ/θ, (1 − cos θ)/θ² are used.
SMALL_ANGLE = 1e-4


@kernel
def log3_into(R, out):
    """φ = log₃(R) into ``out`` (3,) for a rotation matrix R (3, 3), |φ| ≤ π.

    θ = atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2) (well conditioned at 0, unlike acos);
    φ = θ/(2 sin θ) vee(R − Rᵀ) away from π; near π the axis comes from the diagonal
    (R + I = 2 ûûᵀ at θ = π), its signs from the off-diagonal sums.
    """
    cos_theta = min(max(0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0), -1.0), 1.0)
    vee0, vee1, vee2 = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    sin_theta = 0.5 * math.sqrt(vee0 * vee0 + vee1 * vee1 + vee2 * vee2)
    theta = math.atan2(sin_theta, cos_theta)
    if theta < SMALL_ANGLE:
        factor = 0.5 + theta * theta / 12.0
        out[0], out[1], out[2] = factor * vee0, factor * vee1, factor * vee2
        return
    if math.pi - theta > 1e-3:
        factor = theta / (2.0 * sin_theta)
        out[0], out[1], out[2] = factor * vee0, factor * vee1, factor * vee2
        return
    # Near π: û_i² = (R_ii − cos θ)/(1 − cos θ); the largest component fixes the signs.
    scale = 1.0 / (1.0 - cos_theta)
    axis0 = math.sqrt(max((R[0, 0] - cos_theta) * scale, 0.0))
    axis1 = math.sqrt(max((R[1, 1] - cos_theta) * scale, 0.0))
    axis2 = math.sqrt(max((R[2, 2] - cos_theta) * scale, 0.0))
    if axis0 >= axis1 and axis0 >= axis2:
        axis0 = math.copysign(axis0, vee0) if vee0 != 0.0 else axis0
        axis1 = math.copysign(axis1, (R[0, 1] + R[1, 0]) * axis0)
        axis2 = math.copysign(axis2, (R[0, 2] + R[2, 0]) * axis0)
    elif axis1 >= axis2:
        axis1 = math.copysign(axis1, vee1) if vee1 != 0.0 else axis1
        axis0 = math.copysign(axis0, (R[0, 1] + R[1, 0]) * axis1)
        axis2 = math.copysign(axis2, (R[1, 2] + R[2, 1]) * axis1)
    else:
        axis2 = math.copysign(axis2, vee2) if vee2 != 0.0 else axis2
        axis0 = math.copysign(axis0, (R[0, 2] + R[2, 0]) * axis2)
        axis1 = math.copysign(axis1, (R[1, 2] + R[2, 1]) * axis2)
    norm = math.sqrt(axis0 * axis0 + axis1 * axis1 + axis2 * axis2)
    out[0], out[1], out[2] = theta * axis0 / norm, theta * axis1 / norm, theta * axis2 / norm


@kernel
def exp3_into(phi, out):
    """R = exp₃(φ) into ``out`` (3, 3): Rodrigues, I + (sin θ/θ)[φ]ₓ + ((1 − cos θ)/θ²)[φ]ₓ²."""
    theta_squared = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]
    theta = math.sqrt(theta_squared)
    if theta < SMALL_ANGLE:
        a = 1.0 - theta_squared / 6.0
        b = 0.5 - theta_squared / 24.0
    else:
        a = math.sin(theta) / theta
        b = (1.0 - math.cos(theta)) / theta_squared
    x, y, z = phi[0], phi[1], phi[2]
    out[0, 0] = 1.0 - b * (y * y + z * z)
    out[1, 1] = 1.0 - b * (x * x + z * z)
    out[2, 2] = 1.0 - b * (x * x + y * y)
    out[0, 1] = -a * z + b * x * y
    out[1, 0] = a * z + b * x * y
    out[0, 2] = a * y + b * x * z
    out[2, 0] = -a * y + b * x * z
    out[1, 2] = -a * x + b * y * z
    out[2, 1] = a * x + b * y * z


@kernel
def multiply_transposed(A, B, out):
    """Out = A Bᵀ for 3×3 A, B."""
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[j, 0] + A[i, 1] * B[j, 1] + A[i, 2] * B[j, 2]


@kernel
def rotation_vector_into(R, origin, scratch, out):
    """φ = log₃(R R_oᵀ) into ``out`` (3,): the orientation R relative to R_o.

    ``scratch`` is at least (3, 3).
    """
    relative = scratch[:, 0:3]
    multiply_transposed(R, origin, relative)
    log3_into(relative, out)


@kernel
def rotation_error_into(phi, phi_desired, scratch, out):
    """log₃(exp₃(φ) exp₃(φ_d)ᵀ) into ``out`` (3,): the rotation from R_d to R, world frame.

    ``scratch`` is at least (3, 9).
    """
    R, R_desired, relative = scratch[:, 0:3], scratch[:, 3:6], scratch[:, 6:9]
    exp3_into(phi, R)
    exp3_into(phi_desired, R_desired)
    multiply_transposed(R, R_desired, relative)
    log3_into(relative, out)
