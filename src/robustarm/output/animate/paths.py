"""What an animation shows, computed once before any drawing: which samples become frames, the
stick figures of the arm and of the desired pose at those frames, and the tip's path.

Any model with forward kinematics can be drawn: it needs only ``joint_positions(q) -> (..., m, 3)``
(:class:`Kinematics`); a ``tip_position(q) -> (..., 3)`` is used when the model has one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from robustarm.result import Result
from robustarm.types import Array, Index

# The trailing tip path is decimated to about this many vertices: a longer line looks the same
# and only makes every frame's redraw slower.
MAX_TRAIL_POINTS = 4000
# A run whose points all stay this close to z = 0 [m] is planar and drawn in 2-D.
PLANAR_TOLERANCE = 1e-9


@runtime_checkable
class Kinematics(Protocol):
    """Forward kinematics, enough to draw a stick figure."""

    def joint_positions(self, q: Array) -> Array:
        """Points along the arm, base to tip, in the world frame : (..., m, 3) [m]."""
        ...


@runtime_checkable
class HasTip(Protocol):
    def tip_position(self, q: Array) -> Array:
        """The tool point in the world frame : (..., 3) [m]."""
        ...


def stick_points(kinematics: Kinematics, q: Array) -> Array:
    """The stick figure's vertices for configurations ``q : (..., n)`` : (..., m', 3) [m].

    The joint positions, preceded by the world origin when the first joint is not there (a
    URDF robot's first joint sits on a pedestal; the origin is where the robot stands) and
    followed by the tip when the model reports one beyond its last joint frame.
    """
    points = np.asarray(kinematics.joint_positions(q), dtype=float)
    if points.ndim < 2 or points.shape[-1] != 3:
        raise ValueError(f"joint_positions returned shape {points.shape}: expected (..., m, 3)")
    parts = [points]
    if not np.allclose(points[..., 0, :], 0.0):
        parts.insert(0, np.zeros_like(points[..., :1, :]))
    if isinstance(kinematics, HasTip):
        tip = np.asarray(kinematics.tip_position(q), dtype=float)[..., None, :]
        if not np.allclose(tip, points[..., -1:, :]):
            parts.append(tip)
    return np.concatenate(parts, axis=-2)


def frame_indices(t: Array, *, fps: float, speedup: float) -> Index:
    """The sample shown in each frame : (F,) indices into ``t``.

    Frame k shows the run at t_0 + k·speedup/fps (the sample nearest that time), so a GIF
    played at ``fps`` runs ``speedup`` times faster than real time; the last frame is at or
    just before the run's end.
    """
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return np.zeros(t.size, dtype=np.intp)
    step = speedup / fps
    # The small slack keeps a frame exactly at the end despite rounding in t.
    count = int(np.floor((t[-1] - t[0]) / step + 1e-9)) + 1
    times = t[0] + step * np.arange(count)
    right = np.clip(np.searchsorted(t, times), 1, t.size - 1)
    left = right - 1
    return np.where(times - t[left] <= t[right] - times, left, right)


@dataclass(frozen=True)
class ArmPaths:
    """Everything the frames draw, in the world frame [m].

    t : (F,) frame times [s]; arm, ghost : (F, m, 3) the stick figures of the plant's q and of
    the desired q_ref; trail_t : (K,) sample times of the tip paths [s]; tip, tip_ref : (K, 3)
    the tip's actual and desired paths; planar : every point stays in the x–y plane.
    """

    t: Array
    arm: Array
    ghost: Array
    trail_t: Array
    tip: Array
    tip_ref: Array
    planar: bool

    def trail_length(self, k: int) -> int:
        """How many trail vertices lie at or before frame k."""
        return int(np.searchsorted(self.trail_t, self.t[k], side="right"))

    def bounds(self) -> tuple[Array, Array]:
        """Lower and upper corners (3,) of a box holding every finite point [m]."""
        points = np.concatenate(
            [self.arm.reshape(-1, 3), self.ghost.reshape(-1, 3), self.tip, self.tip_ref]
        )
        points = points[np.isfinite(points).all(axis=1)]
        if points.size == 0:
            return -np.ones(3), np.ones(3)
        return points.min(axis=0), points.max(axis=0)


def arm_paths(kinematics: Kinematics, result: Result, *, fps: float, speedup: float) -> ArmPaths:
    """The stick figures at the frames of ``result`` and the tip paths between them."""
    frames = frame_indices(result.t, fps=fps, speedup=speedup)
    T = result.t.size
    even = np.linspace(0, T - 1, min(T, MAX_TRAIL_POINTS)).round().astype(int)
    # The frames' own samples join the trail so that it ends exactly at the drawn tip.
    trail = np.union1d(even, frames)
    arm = stick_points(kinematics, result.q[frames])
    ghost = stick_points(kinematics, result.q_ref[frames])
    tip = stick_points(kinematics, result.q[trail])[:, -1, :]
    tip_ref = stick_points(kinematics, result.q_ref[trail])[:, -1, :]
    everything = np.concatenate([arm.reshape(-1, 3), ghost.reshape(-1, 3), tip, tip_ref])
    z = everything[np.isfinite(everything).all(axis=1), 2]
    return ArmPaths(
        t=result.t[frames],
        arm=arm,
        ghost=ghost,
        trail_t=result.t[trail],
        tip=tip,
        tip_ref=tip_ref,
        planar=bool(np.all(np.abs(z) <= PLANAR_TOLERANCE)),
    )
