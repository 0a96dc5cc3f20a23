"""vrpguide: the Virtual-Reference-Point kinematic guidance law for underactuated AUVs.

Symbolic CasADi expressions of the Remus 100 model, the path, the Handy Matrix,
the guidance law, the inner loop and the Lyapunov analysis of "A Virtual
Reference Point Kinematic Guidance Law for 3-D Path-Following of Autonomous
Underwater Vehicles", verified symbolically and compiled to C.

The public API is what this module re-exports; the submodules are mapped in
the README.  A run is ``vrpguide.simulate.simulate(scenario)``; a batch on
every core ``vrpguide.simulate_batch(scenario, runs)``.
"""

from vrpguide import (
    closed_loop,
    control,
    guidance,
    handy,
    kinematics,
    lyapunov,
    metrics,
    path,
    plots,
    registry,
    remus100,
    scenario,
    simulate,
    verify,
)
from vrpguide.batch import BatchResult, simulate_batch
from vrpguide.current import ConstantCurrent, GaussMarkovCurrent, MssCurrentProfile
from vrpguide.parameters import GuidanceSettings
from vrpguide.path import WaypointPath
from vrpguide.remus100 import Remus100Parameters
from vrpguide.scenario import MeasurementNoise, Scenario
from vrpguide.trajectory import Trajectory

__all__ = [
    "BatchResult",
    "ConstantCurrent",
    "GaussMarkovCurrent",
    "GuidanceSettings",
    "MeasurementNoise",
    "MssCurrentProfile",
    "Remus100Parameters",
    "Scenario",
    "Trajectory",
    "WaypointPath",
    "closed_loop",
    "control",
    "guidance",
    "handy",
    "kinematics",
    "lyapunov",
    "metrics",
    "path",
    "plots",
    "registry",
    "remus100",
    "scenario",
    "simulate",
    "simulate_batch",
    "verify",
]
__version__ = "0.1.0"
