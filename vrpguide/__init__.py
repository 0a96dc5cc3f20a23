"""vrpguide: the Virtual-Reference-Point kinematic guidance law for underactuated AUVs.

Symbolic CasADi expressions of the Remus 100 model, the path, the Handy Matrix,
the guidance law, the inner loop and the Lyapunov analysis of "A Virtual
Reference Point Kinematic Guidance Law for 3-D Path-Following of Autonomous
Underwater Vehicles", verified symbolically and compiled to C.

The public API is what this module re-exports; submodules are documented in
the README's map of the repository.
"""

from vrpguide import kinematics, remus100
from vrpguide.remus100 import Remus100Parameters

__all__ = ["kinematics", "remus100", "Remus100Parameters"]
__version__ = "0.1.0"
