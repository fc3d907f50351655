"""Fixed, bound-based and online ρ, with and without a boundary layer, on the seed's case.

python examples/compare_rho_laws.py [T_FINAL_SECONDS] [OUTPUT_PNG]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from robustarm import (
    AdaptiveRho,
    BoundRho,
    FixedRho,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)

t_final = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
png = sys.argv[2] if len(sys.argv) > 2 else "compare_rho_laws.png"

plant = Plant(TwoLinkArm())
model = TwoLinkArm().replace(a1=0.5, a2=0.7)
laws = {
    "fixed ρ = 16": (FixedRho(16.0), 0.0),
    # Illustrative bounds for eq. 3.34, not derived for this arm.
    "bound ρ (α = 0.3)": (BoundRho(alpha=0.3, Q_M=3.0, Phi=250.0, B_M=0.16), 0.0),
    "online ρ, K = 1000": (AdaptiveRho(1000.0), 0.0),
    "online ρ, K = 1000, ε = 0.07": (AdaptiveRho(1000.0), 0.07),
}
fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
for label, (law, epsilon) in laws.items():
    controller = RobustInverseDynamics(model, [49, 68], [15, 28], law, epsilon=epsilon)
    result = simulate(plant, controller, seed_reference(), t_final=t_final)
    m = result.metrics()
    print(
        f"{label:30s} late max |e| {m['late_max_error'].round(4)} rad, "
        f"TV(u) {m['torque_total_variation'].sum():.3g} N·m, final ρ {m['rho_final']:.4g}"
    )
    ax.semilogy(result.t, abs(result.e).max(axis=1) + 1e-12, label=label)
ax.set(xlabel="time t [s]", ylabel="max joint error |q_d − q| [rad]")
ax.legend()
fig.savefig(png, dpi=100)
print(f"wrote {png}")
