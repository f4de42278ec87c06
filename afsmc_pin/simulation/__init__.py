"""Plant integration, the simulation loop, the log."""

from typing import TYPE_CHECKING

from afsmc_pin.lazy import lazy_exports

if TYPE_CHECKING:  # the public names, imported on first use (afsmc_pin.lazy)
    from afsmc_pin.simulation.event import EVENTS, Event
    from afsmc_pin.simulation.event_schedule import EventSchedule, build_event_schedule
    from afsmc_pin.simulation.integrators import INTEGRATORS, rk4_step, semi_implicit_euler_step
    from afsmc_pin.simulation.log import LOG_FIELDS, Log, load_log, save_log
    from afsmc_pin.simulation.mujoco_plant import MujocoPlant
    from afsmc_pin.simulation.options import Guards, MujocoOptions, SimulationOptions
    from afsmc_pin.simulation.pinocchio_plant import PinocchioPlant
    from afsmc_pin.simulation.plant import PLANTS, ContactState, Plant
    from afsmc_pin.simulation.simulator import SimulationResult, Simulator

__all__ = [
    "EVENTS",
    "Event",
    "EventSchedule",
    "build_event_schedule",
    "INTEGRATORS",
    "LOG_FIELDS",
    "PLANTS",
    "ContactState",
    "Guards",
    "Log",
    "MujocoOptions",
    "MujocoPlant",
    "PinocchioPlant",
    "Plant",
    "SimulationOptions",
    "SimulationResult",
    "Simulator",
    "load_log",
    "save_log",
    "rk4_step",
    "semi_implicit_euler_step",
]

__getattr__, __dir__ = lazy_exports(__name__, __file__, __all__)
