"""dhlab: Denavit-Hartenberg kinematics for teaching.

Load a robot, compute forward kinematics, solve inverse kinematics in closed form:

>>> import dhlab
>>> puma = dhlab.load_robot("puma560")
>>> T = puma.fk(puma.configurations["qn"])
>>> len(puma.ik(T, limits=False))  # all 8 closed-form solutions; q3 = 180° of qn is outside the limits
8

``import dhlab`` stays light: numpy and the standard library only. pandas, sympy,
matplotlib, pybullet and meshcat are imported by the features that need them.
"""

from . import transforms
from .ik import IKSolution, IKSolutions, NoClosedForm, classify
from .robot import ImmutableRobotError, Robot, load_robot
from .robot_file import RobotFileError
from .units import DegreesWarning

__all__ = [
    "Robot",
    "load_robot",
    "RobotFileError",
    "ImmutableRobotError",
    "DegreesWarning",
    "NoClosedForm",
    "classify",
    "IKSolution",
    "IKSolutions",
    "transforms",
]
__version__ = "0.1.0"
