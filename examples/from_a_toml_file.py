"""Load a bundled experiment file, change it in Python, run it and save a run folder.

python examples/from_a_toml_file.py [T_FINAL_SECONDS] [OUTPUT_FOLDER]
"""

import sys
from pathlib import Path

from robustarm import load_experiment, run_experiment
from robustarm.experiments import bundled_experiments
from robustarm.output.folders import atomic_folder
from robustarm.workflows.run import write_run

t_final = sys.argv[1] if len(sys.argv) > 1 else "10"
out = Path(sys.argv[2] if len(sys.argv) > 2 else "out/k15_midpoint")

# Overrides use the same KEY=VALUE form as the command line's --set.
config = load_experiment(
    bundled_experiments()["seed_adaptive_k15"],
    (f"simulation.t_final={t_final}", "model.com=midpoint"),
)
experiment, result = run_experiment(config)
with atomic_folder(out, kind="run") as folder:
    write_run(folder, experiment, result)
print(f"late max |e| = {result.metrics()['late_max_error']} rad; wrote {out}")
