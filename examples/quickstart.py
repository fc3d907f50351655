"""The seed's robust controller on its wrong model, in a few lines of the Python API.

python examples/quickstart.py [T_FINAL_SECONDS]
"""

import sys

import numpy as np

from robustarm import (
    AdaptiveRho,
    ComputedTorque,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)

t_final = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0

plant = Plant(TwoLinkArm())  # the true arm: the seed's parameters (§3.1)
model = TwoLinkArm().replace(a1=0.5, a2=0.7)  # what the controller believes (§3.2.2)
reference = seed_reference()

computed_torque = ComputedTorque(model, Kp=[49, 68], Kd=[15, 28])
robust = RobustInverseDynamics(model, Kp=[49, 68], Kd=[15, 28], rho_law=AdaptiveRho(rate=1000))

for name, controller in [("computed torque", computed_torque), ("online rho", robust)]:
    result = simulate(plant, controller, reference, t_final=t_final, dt_control=1e-3)
    metrics = result.metrics()
    late = np.array2string(metrics["late_max_error"], precision=4)
    print(f"{name:16s} late max |e| = {late} rad, final rho = {metrics.get('rho_final', '-')}")
