"""What a controller believes about the environment, and how it learns it online.

``environment_estimate`` (the estimated surface and stiffness: d̂, K̂), ``online_estimator``
(the estimator plugin interface), ``rls_environment`` (recursive least squares) and
``online_environment_estimate`` (an estimate an estimator updates). The public names are
re-exported by :mod:`afsmc_pin.controllers`.
"""

__all__ = [
    "environment_estimate",
    "online_environment_estimate",
    "online_estimator",
    "rls_environment",
]
