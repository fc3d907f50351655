"""Physical validity of rigid-body trees: what a URDF's links and a changed tree must meet.

A URDF's ``<inertial>`` is read from the XML itself, because urdfdom turns an unreadable number
(``mass="nan"``) into 0 without a word. A link with mass m > 0 needs a finite, symmetric,
positive semidefinite inertia tensor whose principal moments satisfy the triangle inequality; a
link of mass 0 (a frame such as a tool flange) must have no inertia either. A tree must also
have a positive definite joint-space inertia B(q): every joint must move some mass or inertia.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.models.bodies import check_inertia_tensor
from robustarm.models.tree.errors import RobotDescriptionError

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _number(link: str, quantity: str, text: str | None) -> float:
    try:
        value = float(text) if text is not None else 0.0
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise RobotDescriptionError(
            f"link {link!r}: {quantity} = {text!r}: expected a finite number"
        )
    return value


URDF_STRING = "<URDF string>"  # how a URDF given as text is named in messages


def check_urdf_source(source: str | os.PathLike[str]) -> None:
    """Raise RobotDescriptionError, naming the file, for a URDF (a path, or a document starting
    with ``<``) that is missing, not XML, or has an inertial no rigid body can have. Needs no
    Pinocchio, so a bad file is refused before that import."""
    text = os.fspath(source)
    if isinstance(source, str) and text.lstrip().startswith("<"):
        origin, xml = URDF_STRING, text
    else:
        path = Path(text)
        if not path.is_file():
            raise RobotDescriptionError(f"{path}: URDF file not found")
        origin, xml = str(path), path.read_text(encoding="utf-8", errors="replace")
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as error:
        raise RobotDescriptionError(
            f"{origin}: not a valid URDF model (not XML: {error})"
        ) from None
    try:
        check_urdf_inertials(root)
    except RobotDescriptionError as error:
        raise RobotDescriptionError(f"{origin}: {error}") from None


def check_urdf_inertials(root: ET.Element) -> None:
    """Raise RobotDescriptionError naming the link, the quantity and the value of the first
    ``<inertial>`` of the URDF document ``root`` that no rigid body can have."""
    for link in root.iter("link"):
        name = link.get("name", "?")
        inertial = link.find("inertial")
        if inertial is None:
            continue  # a massless frame
        mass_tag = inertial.find("mass")
        mass = _number(name, "mass", None if mass_tag is None else mass_tag.get("value"))
        tensor = inertial.find("inertia")
        values = {
            k: _number(name, k, None if tensor is None else tensor.get(k, "0")) for k in _INERTIA
        }
        inertia = np.array(
            [
                [values["ixx"], values["ixy"], values["ixz"]],
                [values["ixy"], values["iyy"], values["iyz"]],
                [values["ixz"], values["iyz"], values["izz"]],
            ]
        )
        if mass < 0:
            raise RobotDescriptionError(
                f"link {name!r}: mass = {mass:g}: expected a mass >= 0 [kg]"
            )
        if mass == 0:
            if np.any(inertia != 0):
                raise RobotDescriptionError(
                    f"link {name!r}: mass = 0 with inertia {inertia.tolist()}: a massless link "
                    "has no inertia (give it its mass, or zero inertia for a frame)"
                )
            continue
        try:
            check_inertia_tensor(f"link {name!r}", inertia, triangle=True)
        except ValueError as exc:
            raise RobotDescriptionError(str(exc)) from None


def _joint_of(tree: Any, index: int) -> str:
    """The name of the joint that velocity ``index`` belongs to."""
    for j in range(1, tree.njoints):
        joint = tree.joints[j]
        if joint.idx_v <= index < joint.idx_v + joint.nv:
            return str(tree.names[j])
    return "?"


def check_mass_matrix(tree: Any) -> None:
    """Raise RobotDescriptionError unless B(q) of the Pinocchio ``tree`` is positive definite
    at its neutral configuration and two fixed others (a joint that moves nothing makes B
    singular, and the forward dynamics undefined)."""
    import pinocchio as pin

    data = tree.createData()
    neutral = pin.neutral(tree)
    for step in (0.0, 0.3, 0.7):
        q = pin.integrate(tree, neutral, np.full(tree.nv, step))
        B = pin.crba(tree, data, q)
        B = np.triu(B) + np.triu(B, 1).T  # crba fills the upper triangle
        eigenvalues = np.linalg.eigvalsh(B)
        if np.all(np.isfinite(eigenvalues)) and eigenvalues.min() > 1e-12 * max(
            1.0, float(eigenvalues.max())
        ):
            continue
        joint = _joint_of(tree, int(np.argmin(np.diag(B))))
        raise RobotDescriptionError(
            f"the joint-space inertia B(q) is not positive definite (smallest eigenvalue "
            f"{eigenvalues.min():.3g} at q = {np.round(q, 3).tolist()}): joint {joint!r} moves "
            "no mass or inertia, or a body has a negative one"
        )
