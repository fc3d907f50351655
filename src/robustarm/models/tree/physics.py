"""Physical validity of rigid-body trees: what a URDF's links and a changed tree must meet.

A URDF's ``<inertial>`` is read from the XML itself, because urdfdom turns an unreadable number
(``mass="nan"``) into 0 without a word. A link with mass m > 0 needs a finite, symmetric,
positive semidefinite inertia tensor whose principal moments satisfy the triangle inequality; a
link of mass 0 (a frame such as a tool flange) must have no inertia either. A tree must also
have a positive definite joint-space inertia B(q): every joint must move some mass or inertia.

Links welded to the world (the root and what fixed joints attach to it) change no joint torque:
their inertials are never checked. A finite inertia that no rigid body has (not positive
semidefinite, or breaking the triangle inequality: common in vendors' URDFs) is *inconsistent*;
what happens to it is the caller's choice (:data:`Inconsistent`): refused (a plant to simulate),
a warning (``identify``'s start model, which the fit corrects), or balanced — the principal
moments replaced by their mean, as MuJoCo's compiler option ``balanceinertia`` does — with a
warning naming each link repaired.
"""

from __future__ import annotations

import math
import os
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from robustarm.models.bodies import check_inertia_tensor
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.resources import InputError, read_text

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
Inconsistent = Literal["refuse", "warn", "balance"]
"""What to do with a link's inconsistent inertia (see the module's text)."""


class InconsistentInertia(UserWarning):
    """A URDF link's inertia no rigid body has, used as is or balanced (the message says)."""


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


MAX_MOVING_JOINTS = 64
"""The most joints that move a URDF may have: arms have 6-10, humanoids about 40. Pinocchio's
data and the checks grow with n² to n³ (a 1,000-link file took 23.6 GB before this bound)."""
MAX_LINKS = 1024
"""The most links (fixed frames included) a URDF may have (10,000 crashed urdfdom)."""


def urdf_text(source: str | os.PathLike[str]) -> tuple[str, str]:
    """(the name to report, the XML) of a URDF path or document (a string starting with ``<``):
    a file is read once, a regular file of at most TEXT_LIMIT bytes."""
    text = os.fspath(source)
    if isinstance(source, str) and text.lstrip().startswith("<"):
        return URDF_STRING, text
    path = Path(text)
    try:
        return str(path), read_text(path, what="URDF file")
    except InputError as error:
        raise RobotDescriptionError(str(error)) from None


@dataclass(frozen=True)
class CheckedUrdf:
    """A URDF that :func:`check_urdf_source` has read and checked: its name, its XML."""

    origin: str
    xml: str


def check_urdf_source(
    source: str | os.PathLike[str] | CheckedUrdf, inconsistent: Inconsistent = "refuse"
) -> CheckedUrdf:
    """The name to report and the XML to build from of a URDF (see :func:`urdf_text`);
    RobotDescriptionError, naming the file, for one that is missing, not XML, larger than
    robustarm models (:data:`MAX_MOVING_JOINTS`, :data:`MAX_LINKS`) or has an inertial no body
    can have (``inconsistent`` says what to do with a finite but inconsistent one; with
    "balance" the XML returned is the repaired one). Needs no Pinocchio, so a bad file is
    refused before that import. A CheckedUrdf is returned as it is."""
    if isinstance(source, CheckedUrdf):
        return source
    origin, xml = urdf_text(source)
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as error:
        raise RobotDescriptionError(
            f"{origin}: not a valid URDF model (not XML: {error})"
        ) from None
    links = sum(1 for _ in root.iter("link"))
    moving = sum(1 for j in root.iter("joint") if j.get("type", "fixed") not in ("fixed",))
    if moving > MAX_MOVING_JOINTS or links > MAX_LINKS:
        raise RobotDescriptionError(
            f"{origin}: {moving} moving joints and {links} links, over the {MAX_MOVING_JOINTS} "
            f"and {MAX_LINKS} robustarm models (arms have 6-10 joints, humanoids about 40)"
        )
    try:
        check_urdf_structure(root)
        problems = check_urdf_inertials(root)
    except RobotDescriptionError as error:
        raise RobotDescriptionError(f"{origin}: {error}") from None
    if problems and inconsistent == "refuse":
        link, text = problems[0]
        raise RobotDescriptionError(
            f"{origin}: {text}; to simulate it, ask for the repair: balance_inertia = true in "
            "the [plant] table replaces such a link's principal moments by their mean "
            "(MuJoCo's balanceinertia)"
        )
    for link, text in problems:
        if inconsistent == "balance":
            _balance(root, link)
            text += "; balanced: its principal moments replaced by their mean (balance_inertia)"
        else:
            text += "; used as is (the identified model is the physically consistent one)"
        warnings.warn(f"{origin}: {text}", InconsistentInertia, stacklevel=2)
    if problems and inconsistent == "balance":
        xml = ET.tostring(root, encoding="unicode")
    return CheckedUrdf(origin, xml)


MAX_MASS = (
    1e6  # kg: no link of an arm is heavier (1e300 made B(q) overflow and was blamed on a joint)
)
MAX_INERTIA = 1e9  # kg·m²


def check_urdf_structure(root: ET.Element) -> None:
    """RobotDescriptionError for what urdfdom reports with one generic line: a link no joint
    attaches (a URDF is one tree from one root link), a joint origin that is not finite."""
    links = [link.get("name", "") for link in root.iter("link")]
    children = set()
    for joint in root.iter("joint"):
        name = joint.get("name", "?")
        child = joint.find("child")
        if child is not None:
            children.add(child.get("link", ""))
        origin = joint.find("origin")
        for key in ("xyz", "rpy"):
            text = origin.get(key) if origin is not None else None
            if text is None:
                continue
            try:
                values = [float(v) for v in text.split()]
            except ValueError:
                values = [math.nan]
            if len(values) != 3 or not all(math.isfinite(v) for v in values):
                raise RobotDescriptionError(
                    f"joint {name!r}: origin {key} = {text!r}: expected three finite numbers"
                )
    roots = [name for name in links if name not in children]
    if len(roots) > 1:
        raise RobotDescriptionError(
            f"links {roots[:3]} are each attached by no joint: a URDF is one tree from one root "
            "link (attach the others with a joint, fixed if they do not move)"
        )


def welded_links(root: ET.Element) -> set[str]:
    """The links whose pose never changes: the root link(s) and all that fixed joints attach
    to them. Their inertia changes no joint torque."""
    children: dict[str, list[tuple[str, str]]] = {}
    child_links = set()
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue
        p, c = parent.get("link", ""), child.get("link", "")
        children.setdefault(p, []).append((c, joint.get("type", "fixed")))
        child_links.add(c)
    stack = [link.get("name", "") for link in root.iter("link")]
    stack = [name for name in stack if name not in child_links]
    welded = set()
    while stack:
        name = stack.pop()
        if name in welded:
            continue
        welded.add(name)
        stack += [c for c, kind in children.get(name, []) if kind == "fixed"]
    return welded


def check_urdf_inertials(root: ET.Element) -> list[tuple[str, str]]:
    """The links of the URDF document ``root`` (welded ones left out) whose finite inertia is
    inconsistent, as (link, what breaks which rule); RobotDescriptionError naming the link, the
    quantity and the value for an ``<inertial>`` that is not even that (not finite, a negative
    mass, inertia without mass)."""
    welded = welded_links(root)
    problems = []
    for link in root.iter("link"):
        name = link.get("name", "?")
        inertial = link.find("inertial")
        if inertial is None or name in welded:
            continue  # a massless frame, or a body that changes no torque
        mass, inertia = _inertial(name, inertial)
        if mass > MAX_MASS or np.abs(inertia).max() > MAX_INERTIA:
            raise RobotDescriptionError(
                f"link {name!r}: mass = {mass:g} kg, inertia up to {np.abs(inertia).max():g} "
                f"kg·m²: beyond any arm's link (at most {MAX_MASS:g} kg, {MAX_INERTIA:g} kg·m²)"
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
            problems.append((name, str(exc)))
    return problems


def _inertial(name: str, inertial: ET.Element) -> tuple[float, Any]:
    mass_tag = inertial.find("mass")
    mass = _number(name, "mass", None if mass_tag is None else mass_tag.get("value"))
    tensor = inertial.find("inertia")
    values = {k: _number(name, k, None if tensor is None else tensor.get(k, "0")) for k in _INERTIA}
    inertia = np.array(
        [
            [values["ixx"], values["ixy"], values["ixz"]],
            [values["ixy"], values["iyy"], values["iyz"]],
            [values["ixz"], values["iyz"], values["izz"]],
        ]
    )
    return mass, inertia


def _balance(root: ET.Element, link_name: str) -> None:
    """Replace the link's principal moments by their mean: an isotropic tensor trace/3 · I,
    which every body's moments allow (MuJoCo's balanceinertia does the same)."""
    for link in root.iter("link"):
        if link.get("name") != link_name:
            continue
        inertial = link.find("inertial")
        tensor = None if inertial is None else inertial.find("inertia")
        if tensor is None:
            return
        mean = sum(float(tensor.get(k, "0")) for k in ("ixx", "iyy", "izz")) / 3
        for k in _INERTIA:
            tensor.set(k, repr(max(mean, 0.0)) if k in ("ixx", "iyy", "izz") else "0")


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
