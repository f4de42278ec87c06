"""Force-sensor faults: bias, drift, dropout, extra noise, saturation."""

from __future__ import annotations

from typing import Literal

import numpy as np
import pydantic

from afsmc_pin.simulation.event import EVENTS, EventTiming, SensorContext, SensorFault

Vector3 = tuple[float, float, float]


@EVENTS.register("sensor_bias")
class SensorBias(SensorFault):
    """A constant offset ``value`` [N] (world frame, (3,)) added to the measured force."""

    class Params(EventTiming):
        """Timing and the offset [N]."""

        value: Vector3 = pydantic.Field(description="[N]")

    params: Params

    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """F̄ + bias."""
        return wrench + np.asarray(self.params.value)


@EVENTS.register("sensor_drift")
class SensorDrift(SensorFault):
    """An offset growing at ``rate`` [N/s] from the event's start: F̄ + rate (t − at)."""

    class Params(EventTiming):
        """Timing and the drift rate [N/s]."""

        rate: Vector3 = pydantic.Field(description="[N/s]")

    params: Params

    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """F̄ + rate (t − start)."""
        return wrench + np.asarray(self.params.rate) * (t - self.start)


@EVENTS.register("sensor_dropout")
class SensorDropout(SensorFault):
    """The sensor stops updating: it reports its last value (``hold: last``) or zeros."""

    class Params(EventTiming):
        """Timing and what the sensor reports meanwhile."""

        hold: Literal["last", "zeros"] = "last"

    params: Params

    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """The previous report (held) or zeros."""
        if self.params.hold == "zeros":
            return np.zeros(3)
        return np.array(context.previous, dtype=float)


@EVENTS.register("sensor_noise")
class SensorNoise(SensorFault):
    """Extra white noise of standard deviation ``std`` [N] on each force component."""

    class Params(EventTiming):
        """Timing and the noise level [N]."""

        std: float = pydantic.Field(gt=0, allow_inf_nan=False, description="[N]")

    params: Params

    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """F̄ + N(0, std²) per component."""
        return wrench + context.rng.normal(0.0, self.params.std, 3)


@EVENTS.register("sensor_saturation")
class SensorSaturation(SensorFault):
    """Each force component clipped at ±``limit`` [N] (a sensor's range)."""

    class Params(EventTiming):
        """Timing and the range [N]."""

        limit: float = pydantic.Field(gt=0, allow_inf_nan=False, description="[N]")

    params: Params

    def corrupt(self, t: float, wrench: np.ndarray, context: SensorContext) -> np.ndarray:
        """clip(F̄, −limit, limit)."""
        return np.clip(wrench, -self.params.limit, self.params.limit)
