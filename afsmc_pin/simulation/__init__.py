"""Plant integration, the simulation loop, the log."""

from afsmc_pin.simulation.integrators import INTEGRATORS, rk4_step, semi_implicit_euler_step
from afsmc_pin.simulation.log import LOG_FIELDS, Log, load_log, save_log
from afsmc_pin.simulation.pinocchio_plant import PinocchioPlant
from afsmc_pin.simulation.plant import ContactState, Plant
from afsmc_pin.simulation.simulator import Guards, SimulationOptions, SimulationResult, Simulator

__all__ = [
    "INTEGRATORS",
    "LOG_FIELDS",
    "ContactState",
    "Guards",
    "Log",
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
