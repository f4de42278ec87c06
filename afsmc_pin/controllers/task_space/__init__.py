"""The classical task-space family: τ = Jᵀ F_task + model compensation + posture.

``task_space_controller`` (the base, its workspace layout and shared kernels), ``hybrid_pid``
(Raibert–Craig selection matrices) and ``impedance``. The public names are re-exported by
:mod:`afsmc_pin.controllers`.
"""

__all__ = ["hybrid_pid", "impedance", "task_space_controller"]
