"""Errors raised while building a model from a robot description."""

from __future__ import annotations

from robustarm.resources import InputError


class RobotDescriptionError(InputError):
    """A robot description (URDF file or string, chain, frame name) that cannot be built.

    The message names the file, or ``<URDF string>`` for XML given in memory, so a command line
    can print it as is (and exit with status 2).
    """
