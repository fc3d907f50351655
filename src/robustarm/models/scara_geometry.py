"""The SCARA (RRPR) of §4.1–4.2: its geometry, and the solid bodies built from it.

The seed builds two rigid-body trees in Simscape, the real robot and the controller's wrong
copy, and gives only these dimensions (§4.2):

=============  ==========  ==========
               real tree   wrong tree
=============  ==========  ==========
base radius    0.04 m      0.04 m
base length    0.05 m      0.03 m
a1             0.1 m       0.088 m
a2             0.2 m       0.3 m
a3             0.15 m      0.2 m
a4             0.01 m      0.02 m
=============  ==========  ==========

It gives no masses. Everything below the table is our engineering choice, made once here and
used by both implementations (:mod:`robustarm.models.closed_form.scara`,
:mod:`robustarm.models.tree.scara`):

* Joints: 1 revolute about z, 2 revolute about z, 3 prismatic along +z (q3 > 0 raises the
  quill), 4 revolute about z. Gravity along −z (g_0 = [0, 0, −g]). At q = 0 the arm points
  along +x.
* The base is a solid cylinder (base radius, base length) standing on the world origin; joint 1
  is on its axis, on its top face (z = base length). The base is fixed: it adds no dynamics.
* a1 and a2 are the horizontal axis-to-axis lengths of the two arms. Each arm is a solid bar
  of length a_i (from its joint axis to the next one), width ``arm_width`` = 0.04 m and height
  ``arm_height`` = 0.02 m, lying on top of the previous body: link 1 on the base, link 2 on
  link 1 (joint 2 at (a1, 0, arm_height) in joint 1's frame).
* a3 is the length of the quill, the vertical shaft that joint 3 slides: a solid cylinder of
  radius ``quill_radius`` = 0.01 m on the axis of joint 3 at the end of link 2, hanging below
  link 2's lower face (joint 3 at (a2, 0, 0) in joint 2's frame; the quill spans z ∈ [−a3, 0]
  of joint 3's frame).
* a4 is the thickness of the tool flange that joint 4 turns: a solid disc of radius
  ``flange_radius`` = 0.02 m at the lower end of the quill (joint 4 at (0, 0, −a3) in joint 3's
  frame; the disc spans z ∈ [−a4, 0]). The tip frame is the flange's lower face.
* Uniform density 1000 kg/m³ (Simscape's default) everywhere; inertias from the solid shapes.
* The cross-sections are the same in both trees (the seed changes only the lengths), so the
  wrong tree's masses follow from its lengths as Simscape's would.

Resulting masses (real / wrong): link 1 0.080 / 0.0704 kg, link 2 0.160 / 0.240 kg, quill
0.0471 / 0.0628 kg, flange 0.01257 / 0.02513 kg; base 0.2513 / 0.1508 kg (fixed).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from robustarm.models.bodies import Placement, RigidBody, solid_box, solid_cylinder


@dataclass(frozen=True)
class ScaraGeometry:
    """The SCARA's dimensions [m] and material density [kg/m³]; defaults: the real tree."""

    base_radius: float = 0.04
    base_length: float = 0.05
    a1: float = 0.1
    a2: float = 0.2
    a3: float = 0.15
    a4: float = 0.01
    arm_width: float = 0.04
    arm_height: float = 0.02
    quill_radius: float = 0.01
    flange_radius: float = 0.02
    density: float = 1000.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = float(getattr(self, f.name))
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{f.name} = {value!r}: expected a positive finite value")
            object.__setattr__(self, f.name, value)


REAL = ScaraGeometry()
"""The real tree of §4.2."""

WRONG = ScaraGeometry(base_length=0.03, a1=0.088, a2=0.3, a3=0.2, a4=0.02)
"""The controller's wrong tree of §4.2."""

JOINT_NAMES = ("joint1", "joint2", "joint3", "joint4")
JOINT_UNITS = ("rad", "rad", "m", "rad")


def base_body(geometry: ScaraGeometry) -> RigidBody:
    """The fixed base cylinder, in the world frame (for the record: it has no dynamics)."""
    g = geometry
    return solid_cylinder(g.base_radius, g.base_length, g.density, (0.0, 0.0, g.base_length / 2))


def link_bodies(geometry: ScaraGeometry) -> tuple[RigidBody, RigidBody, RigidBody, RigidBody]:
    """Links 1–4 (arm, arm, quill, flange), each in its own joint's frame."""
    g = geometry
    w, h = g.arm_width, g.arm_height
    return (
        solid_box((g.a1, w, h), g.density, (g.a1 / 2, 0.0, h / 2)),
        solid_box((g.a2, w, h), g.density, (g.a2 / 2, 0.0, h / 2)),
        solid_cylinder(g.quill_radius, g.a3, g.density, (0.0, 0.0, -g.a3 / 2)),
        solid_cylinder(g.flange_radius, g.a4, g.density, (0.0, 0.0, -g.a4 / 2)),
    )


def joint_placements(
    geometry: ScaraGeometry,
) -> tuple[Placement, Placement, Placement, Placement]:
    """Joint i's frame in joint i−1's frame (the world's for joint 1) at q = 0."""
    g = geometry
    return (
        Placement((0.0, 0.0, g.base_length)),
        Placement((g.a1, 0.0, g.arm_height)),
        Placement((g.a2, 0.0, 0.0)),
        Placement((0.0, 0.0, -g.a3)),
    )


def tip_placement(geometry: ScaraGeometry) -> Placement:
    """The tip frame (the flange's lower face) in joint 4's frame."""
    return Placement((0.0, 0.0, -geometry.a4))
