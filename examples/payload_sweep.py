"""PD+ and the online-ρ robust law over true payloads 0–1 kg, nominal 0.5 kg (§3.3).

    python examples/payload_sweep.py [T_FINAL_SECONDS]

Prints one Markdown table (the one in docs/pd_plus.md was made with T_FINAL = 10).
"""

import sys

import numpy as np

from robustarm import load_experiment, run_experiment
from robustarm.experiments import bundled_experiments

t_final = sys.argv[1] if len(sys.argv) > 1 else "10"
print(
    "| true payload [kg] | controller | settling time [s] | late max \\|e\\| [rad] "
    "| max \\|u\\| [N·m] | TV(u) [N·m] |"
)
print("|---|---|---|---|---|---|")
for payload in (0.0, 0.25, 0.5, 0.75, 1.0):
    for label, name in (("PD+", "seed_pdplus_payload"), ("robust", "seed_robust_payload")):
        config = load_experiment(
            bundled_experiments()[name],
            (f"plant.payload={payload}", "model.payload=0.5", f"simulation.t_final={t_final}"),
        )
        _, result = run_experiment(config)
        m = result.metrics()
        settle = "never" if np.isnan(m["settling_time"]) else f"{m['settling_time']:.2f}"
        late = ", ".join(f"{v:.2e}" for v in m["late_max_error"])
        peak = ", ".join(f"{v:.0f}" for v in m["max_torque"])
        tv = ", ".join(f"{v:.3g}" for v in m["torque_total_variation"])
        print(f"| {payload:g} | {label} | {settle} | {late} | {peak} | {tv} |")
print("(late max |e|: the last half of the run)")
