"""A tree's identification output: model.urdf + model.toml as an experiment's [model], and the
campaign of URDF plants drawn from the confidence region."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main
from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.workflows.identify import write_csv
from robustarm.workflows.identify.physical import pseudo_inertia
from robustarm.workflows.identify.synthetic import Faults, realistic, sampled_log
from tests.workflows.identify.identify_arms import exciting, panda_true


@pytest.mark.slow  # 10 s alone; minutes where other jobs crowd the BLAS threads
def test_panda_model_urdf_is_the_identified_tree_and_its_campaign_runs(
    panda_start: object, tmp_path: Path
) -> None:
    log = sampled_log(panda_true(), exciting(panda_start), 12.0)  # type: ignore[arg-type]
    real = realistic(
        log, Faults(noise_tau=0.3, noise_q=1e-5, noise_dq=1e-3), np.random.default_rng(5)
    )
    write_csv(tmp_path / "panda.csv", real.t, real.q, real.tau, real.dq)
    out = tmp_path / "out"
    argv = ["identify", str(tmp_path / "panda.csv"), "--robot", "panda", "--out", str(out)]
    assert main([*argv, "--cutoff", "2"]) == 0
    # The experiment's controller model is the identified tree, read back from model.urdf.
    experiment = build(load_experiment(out / "experiment.toml"))
    model = experiment.model
    assert type(model).__name__ == "PinocchioModel" and model.n == 7
    bodies = model.parameter_vector()[:70].reshape(7, 10)  # type: ignore[attr-defined]
    assert all(np.linalg.eigvalsh(pseudo_inertia(b)).min() > 0 for b in bodies)
    assert model.joint_friction.viscous  # type: ignore[attr-defined]
    q = np.asarray(real.q[1000:1005])
    true_tau = panda_true().inverse_dynamics(q, q * 0.1, q * 0.2)  # type: ignore[attr-defined]
    start_tau = panda_start.inverse_dynamics(q, q * 0.1, q * 0.2)  # type: ignore[attr-defined]
    ident_tau = model.inverse_dynamics(q, q * 0.1, q * 0.2)  # type: ignore[attr-defined]
    assert np.abs(ident_tau - true_tau).max() < 0.5 * np.abs(start_tau - true_tau).max()
    campaign = ["campaign", str(out / "campaign.toml"), "--out", str(tmp_path / "campaign")]
    assert main([*campaign, "--set", "set.simulation.t_final=0.02"]) == 0
    assert len(list((out / "plants").glob("*.urdf"))) == 8
