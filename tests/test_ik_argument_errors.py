"""A bad argument is named in the error: the subproblems' vectors and the orientation forms of
``robot.ik``. (Mutation testing found the names unchecked, docs/testing.md.)"""

import re

import numpy as np
import pytest

import dhlab
from dhlab.ik import subproblems as sp

X, Y, Z = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]


def test_subproblem_1_names_a_short_p2():
    with pytest.raises(ValueError, match=re.escape("p2 must be 3 finite numbers, got [1.0, 0.0]")):
        sp.sp1(X, [1.0, 0.0], Z)


def test_subproblem_5_names_a_short_p3():
    with pytest.raises(ValueError, match=re.escape("p3 must be 3 finite numbers, got [0.0, 0.0]")):
        sp.sp5([0.0, 0.0, 0.0], X, Y, [0.0, 0.0], Z, Y, X)


def test_ik_names_a_short_rpy():
    arm = dhlab.load_robot("puma560")
    with pytest.raises(ValueError, match=re.escape("rpy must have 3 numbers, got shape (2,)")):
        arm.ik(position=[0.3, 0.1, 0.2], rpy=[1.0, 2.0])


@pytest.mark.parametrize(
    ("kwargs", "names"),
    [
        ({"rpy": [0.0, 0.0, 0.0], "quat": [1.0, 0.0, 0.0, 0.0]}, "rpy, quat"),
        ({"orientation": np.eye(3), "zyz": [0.0, 0.0, 0.0]}, "orientation, zyz"),
    ],
)
def test_ik_names_the_orientations_given_together(kwargs, names):
    arm = dhlab.load_robot("puma560")
    with pytest.raises(ValueError, match=re.escape(f"give at most one orientation, got {names}")):
        arm.ik(position=[0.3, 0.1, 0.2], **kwargs)


def test_subproblem_2_names_a_short_p2():
    with pytest.raises(ValueError, match=re.escape("p2 must be 3 finite numbers, got [1.0]")):
        sp.sp2(X, [1.0], Z, Y)
