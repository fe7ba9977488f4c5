"""Control laws of the conveyor: pure numpy, no MuJoCo.

Every controller reads only time and measured package positions, and returns voltages.
"""

from controllers.allocation import allocate_wheel_voltages
from controllers.conveyor import ControllerConfig, ControllerSettings, ControlOutput, ConveyorController, FloorQuery, Obstacles
from controllers.fica import FicaParams, fica_adjust
from controllers.fstc import FstcParams
from controllers.pid import PidParams

__all__ = [
    "ControlOutput",
    "ControllerConfig",
    "ControllerSettings",
    "ConveyorController",
    "FicaParams",
    "FloorQuery",
    "FstcParams",
    "Obstacles",
    "PidParams",
    "allocate_wheel_voltages",
    "fica_adjust",
]
