"""What a controller measures: the checked inputs, a force/torque sensor, x, ẋ, d̂ and F.

``measurement_inputs`` (the boundary's checks), ``force_sensor`` (a sensor's reading to the
force on the environment), ``sensing`` (options, filtered derivatives) and ``feedback`` (the
measurement every law starts from, and its workspace layout). The public names are
re-exported by :mod:`afsmc_pin.controllers`.
"""

__all__ = ["feedback", "force_sensor", "measurement_inputs", "sensing"]
