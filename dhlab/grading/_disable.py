"""Switch parts of dhlab off while a student's code is graded, so the points are earned.

``with disabled(["ik"]):`` replaces dhlab's solvers by functions that raise
:class:`SolverDisabled`, blocks ``import dhlab.ik...`` and restores everything on exit.
The grader's sandbox enters it before running any student code and never leaves; the
in-notebook :func:`dhlab.grading.check` enters it around the calls to the student's functions.

Parts that can be disabled:

``"ik"``
    ``dhlab.ik`` (every solver), ``dhlab.classify``, ``Robot.ik``, ``Robot.ik_batch``,
    ``Robot.geometry``.
``"classify"``
    ``dhlab.classify`` and ``Robot.geometry`` (included in ``"ik"``).
``"trajectory"``
    ``dhlab.trajectory``.
``"fk"``
    ``dhlab.dh`` link transforms and FK, ``Robot.fk``, ``Robot.frames``, ``Robot.fk_symbolic``.
``"transforms"``
    the rotation and transform builders of ``dhlab.transforms``.
``"zyz"``
    ``dhlab.transforms.zyz_from_matrix``.
``"jacobian"``
    ``dhlab.jacobian``, ``dhlab.numeric``, ``Robot.jacobian``, ``Robot.jacobian_symbolic``,
    ``Robot.manipulability``.
"""

from __future__ import annotations

import contextlib
import importlib.abc
import sys
import types

__all__ = ["SolverDisabled", "disabled", "PARTS"]

MESSAGE = "dhlab's {what} is disabled while grading this task: write it yourself"


class SolverDisabled(RuntimeError):
    """Raised when a student's code calls a part of dhlab that the exercise asks them to write."""


def _raiser(what):
    def disabled_function(*args, **kwargs):
        raise SolverDisabled(MESSAGE.format(what=what))
    disabled_function.__doc__ = MESSAGE.format(what=what)
    return disabled_function


class _StubModule(types.ModuleType):
    """Stands in for a disabled module: every attribute but the harmless ones raises."""

    def __init__(self, name, what, keep):
        super().__init__(name)
        self.__dict__.update(keep)
        self._what = what

    def __getattr__(self, attr):
        if attr.startswith("__") and attr not in ("__path__", "__all__"):
            raise AttributeError(attr)
        raise SolverDisabled(MESSAGE.format(what=object.__getattribute__(self, "_what")))


class _Blocker(importlib.abc.MetaPathFinder):
    def __init__(self, prefixes):
        self.prefixes = prefixes

    def find_spec(self, name, path=None, target=None):
        for prefix, what in self.prefixes.items():
            if name == prefix or name.startswith(prefix + "."):
                raise SolverDisabled(MESSAGE.format(what=what))
        return None


_TRANSFORM_BUILDERS = ("rotx", "roty", "rotz", "transl", "pose", "inv_transform", "matrix_from_rpy",
                       "matrix_from_zyz", "matrix_from_axis_angle", "matrix_from_quaternion")

PARTS = ("ik", "classify", "trajectory", "fk", "transforms", "zyz", "jacobian")


@contextlib.contextmanager
def disabled(parts):
    """Disable the named parts of dhlab inside the ``with`` block (see the module docstring)."""
    import dhlab
    from dhlab import dh, robot, transforms

    unknown = set(parts) - set(PARTS)
    if unknown:
        raise ValueError(f"cannot disable {sorted(unknown)}: the parts are {PARTS}")
    saved = []          # (object, attribute, old value or _MISSING)
    saved_modules = {}  # name -> module or None
    blocked = {}

    def patch(obj, attr, value):
        saved.append((obj, attr, obj.__dict__.get(attr, _MISSING) if isinstance(obj, type)
                      else getattr(obj, attr, _MISSING)))
        setattr(obj, attr, value)

    def stub_module(name, what, keep=()):
        for mod_name in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
            saved_modules[mod_name] = sys.modules.pop(mod_name)
        saved_modules.setdefault(name, None)
        real = saved_modules.get(name)
        kept = {k: getattr(real, k) for k in keep if real is not None and hasattr(real, k)}
        sys.modules[name] = _StubModule(name, what, kept)
        parent, _, child = name.rpartition(".")
        if parent in sys.modules:
            patch(sys.modules[parent], child, sys.modules[name])
        blocked[name] = what

    if "ik" in parts or "classify" in parts:
        what = "IK solver" if "ik" in parts else "classifier"
        patch(dhlab, "classify", _raiser("classifier"))
        patch(robot.Robot, "geometry", property(_raiser("classifier")))
        if "ik" in parts:
            patch(robot.Robot, "ik", _raiser("IK solver"))
            patch(robot.Robot, "ik_batch", _raiser("IK solver"))
            stub_module("dhlab.ik", what, keep=("NoClosedForm", "IKSolution", "IKSolutions"))
        elif "dhlab.ik" in sys.modules:
            patch(sys.modules["dhlab.ik"], "classify", _raiser("classifier"))
    if "trajectory" in parts:
        stub_module("dhlab.trajectory", "trajectory generator")
    if "fk" in parts:
        for name in ("standard_link", "modified_link", "fk_chain", "fk_batch"):
            patch(dh, name, _raiser("forward kinematics"))
        for name in ("fk", "frames", "fk_symbolic", "_fk_one"):
            patch(robot.Robot, name, _raiser("forward kinematics"))
    if "transforms" in parts:
        for name in _TRANSFORM_BUILDERS:
            patch(transforms, name, _raiser("transforms module"))
    if "zyz" in parts:
        patch(transforms, "zyz_from_matrix", _raiser("ZYZ conversion"))
    if "jacobian" in parts:
        for name in ("jacobian", "jacobian_symbolic", "manipulability"):
            patch(robot.Robot, name, _raiser("Jacobian"))
        stub_module("dhlab.jacobian", "Jacobian")
        stub_module("dhlab.numeric", "numerical IK")
    blocker = _Blocker(blocked)
    sys.meta_path.insert(0, blocker)
    try:
        yield
    finally:
        sys.meta_path.remove(blocker)
        for obj, attr, old in reversed(saved):
            if old is _MISSING:
                delattr(obj, attr)
            else:
                setattr(obj, attr, old)
        for name, mod in saved_modules.items():
            if mod is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = mod


_MISSING = object()
