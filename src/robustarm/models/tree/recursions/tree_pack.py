"""Pack a Pinocchio tree into the flat parameter array of
:mod:`robustarm.models.tree.recursions.rigid_body`.

The recursions read one float64 array, theta, so a tree's structure goes into it too (integers
stored as floats); a batch's varying entries of it are the compiled loop's per-run inputs.
Layout, for n joints (joint i of the array is Pinocchio's joint i + 1; parents come before
children, as Pinocchio orders them):

====================  ======  ===========================================================
section               size    contents
====================  ======  ===========================================================
header                10      n, then the offsets of the sections below, then the size
parent                n       parent joint's index in this array, −1 for the world
type                  n       0 revolute, 1 prismatic
axis                  3n      the joint's unit axis u in its own frame
rotation              9n      the joint placement's rotation (row-major), parent frame
translation           3n      the joint placement's translation, parent frame
inertia               10n     m, h = m c, I about the joint frame's origin (xx xy xz yy yz zz)
armature              n       rotor inertia on B's diagonal (Pinocchio's ``model.armature``)
gravity               6       Pinocchio's ``model.gravity`` (linear, angular)
====================  ======  ===========================================================

Importing this module does not need Pinocchio (a ``pinocchio.Model`` is read through
its attributes).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.models.tree.recursions.spatial import (
    H_ARMATURE,
    H_AXIS,
    H_GRAVITY,
    H_INERTIA,
    H_N,
    H_PARENT,
    H_ROTATION,
    H_SIZE,
    H_TRANSLATION,
    H_TYPE,
    HEADER,
    PRISMATIC,
    REVOLUTE,
)

_ALIGNED = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _joint(joint: Any) -> tuple[int, tuple[float, float, float]] | str:
    """(type, axis) of a Pinocchio joint model, or why it has no compiled form."""
    name = str(joint.shortname())
    for prefix, kind in (("JointModelR", REVOLUTE), ("JointModelP", PRISMATIC)):
        if name in (prefix + "X", prefix + "Y", prefix + "Z"):
            return kind, _ALIGNED[name[-1]]
    unaligned = {"JointModelRevoluteUnaligned": REVOLUTE, "JointModelPrismaticUnaligned": PRISMATIC}
    if name in unaligned:
        axis = np.asarray(joint.extract().axis, dtype=float)
        return unaligned[name], (float(axis[0]), float(axis[1]), float(axis[2]))
    return (
        f"the joint type {name} has no compiled form (revolute and prismatic joints only, "
        "aligned or not)"
    )


def _inertia(inertia: Any) -> list[float]:
    """(m, h, I about the frame's origin) of a ``pinocchio.Inertia`` (m, c, I about c)."""
    m = float(inertia.mass)
    c = np.asarray(inertia.lever, dtype=float)
    Ic = np.asarray(inertia.inertia, dtype=float)
    Io = Ic + m * (float(c @ c) * np.eye(3) - np.outer(c, c))
    h = m * c
    return [m, *h, Io[0, 0], Io[0, 1], Io[0, 2], Io[1, 1], Io[1, 2], Io[2, 2]]


def _depth_first(tree: Any, j: int) -> bool:
    """Whether joint j's parent is the world or on the path from joint j − 1 to the root."""
    parent = int(tree.parents[j])
    k = j - 1
    while k > 0 and k != parent:
        k = int(tree.parents[k])
    return parent == 0 or k == parent


def pack_tree(tree: Any) -> np.ndarray | str:
    """theta (P,) of the ``pinocchio.Model`` ``tree``, or why it has no compiled form."""
    n = int(tree.njoints) - 1
    if n < 1:
        return "the tree has no joints"
    if int(tree.nq) != n or int(tree.nv) != n:
        return "every joint must have one coordinate (nq = nv = 1)"
    parents: list[float] = []
    types: list[float] = []
    axes: list[float] = []
    rotations: list[float] = []
    translations: list[float] = []
    inertias: list[float] = []
    for j in range(1, n + 1):
        joint = tree.joints[j]
        if int(joint.nq) != 1 or int(joint.nv) != 1 or int(joint.idx_v) != j - 1:
            return f"joint {tree.names[j]!r} is not one coordinate at index {j - 1}"
        kind = _joint(joint)
        if isinstance(kind, str):
            return f"joint {tree.names[j]!r}: {kind}"
        parent = int(tree.parents[j])
        if not _depth_first(tree, j):
            # Pinocchio's own algorithms assume each subtree's joints are consecutive: a tree
            # built otherwise would run differently on the two engines.
            return f"joint {tree.names[j]!r} breaks the depth-first order of the tree's joints"
        placement = tree.jointPlacements[j]
        parents.append(float(parent - 1))
        types.append(float(kind[0]))
        axes.extend(kind[1])
        rotations.extend(np.asarray(placement.rotation, dtype=float).reshape(9).tolist())
        translations.extend(np.asarray(placement.translation, dtype=float).reshape(3).tolist())
        inertias.extend(_inertia(tree.inertias[j]))
    armature = np.asarray(tree.armature, dtype=float).reshape(-1)
    if armature.shape != (n,):
        return f"the armature has {armature.size} values: expected {n}"
    gravity = [float(x) for x in (*tree.gravity.linear, *tree.gravity.angular)]
    sections: tuple[list[float], ...] = (
        parents,
        types,
        axes,
        rotations,
        translations,
        inertias,
        armature.tolist(),
        gravity,
    )
    header = np.zeros(HEADER)
    header[H_N] = n
    offset = HEADER
    for slot, section in zip(
        (H_PARENT, H_TYPE, H_AXIS, H_ROTATION, H_TRANSLATION, H_INERTIA, H_ARMATURE, H_GRAVITY),
        sections,
        strict=True,
    ):
        header[slot] = offset
        offset += len(section)
    header[H_SIZE] = offset
    theta = np.concatenate([header, *(np.asarray(s, dtype=float) for s in sections)])
    return np.ascontiguousarray(theta)
