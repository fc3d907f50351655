"""A whole identification experiment, simulated: excite, log, identify, control with the result.

python examples/identify_two_link.py [T_FINAL_SECONDS] [OUTPUT_PNG]

The seed's two-link arm with motors (k_r = 100) and joint friction tracks an exciting Fourier
trajectory (designed by the excitation search); its log is made to look like a real arm's
(repeats, jitter, skipped ticks, a late torque, sensor noise). robustarm identifies the base
parameters and a physically consistent model from the log, then the robust law runs once with
the model the user started from (masses and friction unknown) and once with the identified one.
"""

import dataclasses
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from robustarm import FixedRho, Plant, RobustInverseDynamics, TwoLinkArm, TwoLinkParams, simulate
from robustarm.models.friction import Friction
from robustarm.trajectories import seed_reference
from robustarm.workflows.identify import Cleaning, IdentifyOptions, identify
from robustarm.workflows.identify.excite import Limits, design_excitation
from robustarm.workflows.identify.synthetic import Faults, realistic, tracking_log

t_final = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
output = sys.argv[2] if len(sys.argv) > 2 else "identify_two_link.png"

start = TwoLinkArm(TwoLinkParams(k_r1=100, k_r2=100))  # the gearing is known, nothing else
true_params = dataclasses.replace(start.params, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01)
true = TwoLinkArm(true_params, Friction((30.0, 20.0), (10.0, 5.0)))

excitation = design_excitation(start, Limits.of(start, 2.0, 10.0, 0.8), iterations=10)
print(
    f"exciting trajectory: cond(W_b) = {excitation.condition:.3g} "
    f"(a plain sinusoid: {excitation.baseline_condition:.3g})"
)
log = tracking_log(true, excitation.trajectory, max(t_final, 0.5))
noisy = realistic(log, Faults(noise_tau=1.0, noise_q=1e-5, noise_dq=1e-3), np.random.default_rng(0))
# Short runs (the examples' test) keep a thin margin; a 20 s log affords the 2 Hz filter's.
cleaning = Cleaning(cutoff=2.0) if t_final >= 10 else Cleaning(cutoff=20.0, trim=0.02)
ident = identify([noisy], start, IdentifyOptions(cleaning=cleaning, holdout=0.3))
for name, value, std in zip(ident.base_names, ident.fit.value, ident.fit.std, strict=True):
    print(f"  {name:40s} {value:12.6g} ± {std:.2g}")
for label, r in ident.validation.items():
    print(f"  held-out torque RMS, {label:10s}: {r.rms_residual_all:.4g} N·m")

plant = Plant(true)
errors = {}
for label, model in (("start model", start), ("identified model", ident.physical)):
    controller = RobustInverseDynamics(
        model, np.array([49.0, 68.0]), np.array([15.0, 28.0]), FixedRho(1.0)
    )
    result = simulate(plant, controller, seed_reference(), t_final=t_final)
    errors[label] = result
    late = result.t >= result.t[-1] / 2
    print(f"{label:17s}: late max |e| = {np.abs(result.e[late]).max(axis=0)} rad")

fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
for label, result in errors.items():
    ax.semilogy(result.t, np.linalg.norm(result.e, axis=1) + 1e-12, label=label)
ax.set_xlabel("t [s]")
ax.set_ylabel("‖q̃‖ [rad]")
ax.set_title("Robust law (ρ = 1) with the start model and with the identified one")
ax.legend()
fig.savefig(output, dpi=110)
print(f"wrote {output}")
