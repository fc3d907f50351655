"""robustarm export: every law × model family compiles without a warning and its closed loop
matches the Python controller's torques to 1e-10 (short loops here; the 10 s figures are in
docs/export.md); the privileged V̇ is refused; the seed's code is small and carries its
parameters."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from robustarm import __version__
from robustarm.cli import main
from robustarm.config import ConfigError, load_experiment
from robustarm.config.builders import build
from robustarm.config.controllers import CONTROLLERS
from robustarm.experiments import resolve_experiment
from robustarm.export.check import TOLERANCE, check_library, compile_shared
from robustarm.export.command import export_library
from robustarm.simulate import run_simulation

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")

DIFFERENCE = ("controller.vdot_source=difference",)
SCARA_CLOSED = ("plant.robot=scara", "model.robot=scara_wrong")
PD_GRAVITY = ("controller.type=pid_gravity", "controller.Ki=[40.0, 20.0]")
PD_PLUS_CONSTANT = (
    "controller.Kp={type='constant', matrix=[[200.0, 10.0], [10.0, 100.0]]}",
    "controller.Kd={type='constant', matrix=[40.0, 20.0]}",
)
ADAPTIVE_OPTIONS = (
    "controller.vdot_source=filtered_difference",
    "controller.vdot_filter_time=0.01",
    # V̇_th < 0 so that ρ adapts (V̇ is negative from the start) and reaches ρ_max in 0.3 s
    "controller.rho={type='adaptive', rate=1000.0, rho0=2.0, dead_zone=0.001, "
    "vdot_threshold=-20.0, leakage=0.5, rho_max=20.0}",
)
SLOTINE_SCARA = (
    # K_D within what the light wrist (I ≈ 2.5e-6 kg·m²) takes at T_s = 1 ms
    "controller={type='slotine_li', Lambda=[5.0, 5.0, 5.0, 5.0], Kd=[0.5, 0.1, 20.0, 0.0005], "
    "Gamma=[1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]}",
)
# viscous and Coulomb friction in the controller's model (and the plant's, so that q̇ changes sign)
FRICTION = tuple(
    f"{part}.friction={{viscous=[2.0, 1.0], coulomb=[1.5, 0.5]}}" for part in ("plant", "model")
)
UR5_FRICTION = ("model.friction={viscous=[2.0, 2.0, 1.0, 0.5, 0.5, 0.2], "
                "coulomb=[1.0, 1.0, 0.5, 0.2, 0.2, 0.1]}",)  # fmt: skip
UR5_SLIDING = (
    "controller={type='sliding_mode', Lambda=[5.0, 5.0, 5.0, 5.0, 5.0, 5.0], "
    "Kd=[20.0, 20.0, 10.0, 5.0, 5.0, 2.0], k=[5.0, 5.0, 2.0, 1.0, 1.0, 0.5], "
    "phi=[0.2, 0.2, 0.2, 0.2, 0.2, 0.2]}",
)
LAGRANGE_SLOTINE = (
    "plant.robot=two_link_lagrange",
    "controller={type='slotine_li', Lambda=[5.0, 5.0], Kd=[500.0, 200.0], "
    f"Gamma=[{', '.join(['50.0'] * 22)}]}}",
)
LAGRANGE_TWO_LINK = ("plant.robot=two_link_lagrange", *DIFFERENCE)

CASES = {
    # the two-link closed form, every law
    "robust adaptive, eps=0.07": ("seed_adaptive_k1000_eps007", DIFFERENCE),
    "robust adaptive, every option": ("seed_adaptive_k1000", ADAPTIVE_OPTIONS),
    "robust fixed rho": ("seed_fixed_rho16", DIFFERENCE),
    "robust bound rho": (
        "seed_fixed_rho16",
        ("controller.rho={type='bound', alpha=0.3, Q_M=10.0, Phi=50.0, B_M=0.1}", *DIFFERENCE),
    ),
    "computed torque": ("seed_ct_uncertain", ()),
    "computed torque, model friction": ("seed_ct_uncertain", FRICTION),
    "pd gravity": ("seed_pd_gravity", ()),
    "pid gravity": ("seed_pd_gravity", PD_GRAVITY),
    "pd+ nonlinear gains": ("seed_pdplus_payload", ()),
    "pd+ constant gains": ("seed_pdplus_payload", PD_PLUS_CONSTANT),
    "sliding mode": ("seed_sliding_mode", ()),
    "slotine-li, anti-windup": ("seed_slotine_li", ("controller.torque_limit=[400.0, 150.0]",)),
    # the SCARA closed form
    "scara robust": ("seed_scara_k1000_eps007", (*SCARA_CLOSED, *DIFFERENCE)),
    "scara slotine-li": ("seed_scara_k1000", (*SCARA_CLOSED, *SLOTINE_SCARA)),
    # a Lagrangian chain
    "lagrange two-link robust": ("seed_robust_payload", LAGRANGE_TWO_LINK),
    # rigid-body trees: B, n (robust), the inverse dynamics (computed torque), C and g
    "panda robust": ("panda_robust", DIFFERENCE),
    "ur5 computed torque": ("ur5_computed_torque", ()),
    "ur5 computed torque, model friction": ("ur5_computed_torque", UR5_FRICTION),
    "ur5 sliding mode": ("ur5_computed_torque", UR5_SLIDING),
    # Slotine–Li's regressor on a Lagrangian chain (sympy) and on a tree (taped RNEA columns)
    "lagrange two-link slotine-li": ("seed_robust_payload", LAGRANGE_SLOTINE),
    "panda slotine-li": ("panda_slotine_li", ()),
}
# The Lagrangian plant is slow in Python; the trees' code takes a while to compile.
SECONDS = {"lagrange two-link robust": 0.1, "panda robust": 0.2, "ur5 computed torque": 0.2,
           "ur5 computed torque, model friction": 0.1,
           "ur5 sliding mode": 0.2, "lagrange two-link slotine-li": 0.05,
           "panda slotine-li": 0.05}  # fmt: skip


def _experiment(name: str, overrides: tuple[str, ...]):  # type: ignore[no-untyped-def]
    return build(load_experiment(resolve_experiment(name), overrides))


@needs_cc
@pytest.mark.parametrize("case", sorted(CASES))
def test_every_law_and_family_matches_the_python_controller(case: str, tmp_path: Path) -> None:
    name, overrides = CASES[case]
    experiment = _experiment(name, overrides)
    lib = export_library(experiment, version=__version__, date="test")
    result = check_library(lib, experiment, tmp_path, t_final=SECONDS.get(case, 0.5))
    assert result.steps == round(SECONDS.get(case, 0.5) / 1e-3) + 1
    assert not result.diverged
    assert result.torque_difference <= TOLERANCE, result.line()
    assert result.state_difference <= 1e-8  # ρ, V, V̇, z, π̂, ... follow the Python state


# Every registered law's examples (those export takes: no privileged V̇): a law joins export
# by its registration alone, its C hand-written or taped from its Python (codegen/laws/traced.py).
SEED = _experiment("seed_sliding_mode", ())
REGISTERED = {
    f"{name}/{i}": controller
    for name, entry in CONTROLLERS.items()
    for i, example in enumerate(entry.examples)
    if not (controller := entry.build(example, SEED.model)).needs_plant_acceleration
}


@needs_cc
@pytest.mark.parametrize("key", sorted(REGISTERED))
def test_every_registered_law_exports_and_matches_its_python(key: str, tmp_path: Path) -> None:
    import dataclasses

    experiment = dataclasses.replace(SEED, controller=REGISTERED[key])
    lib = export_library(experiment, version=__version__, date="test")
    result = check_library(lib, experiment, tmp_path, t_final=0.5)
    assert not result.diverged
    assert result.torque_difference <= TOLERANCE, result.line()
    assert result.state_difference <= 1e-8


@needs_cc
@pytest.mark.slow
def test_the_seed_robust_law_matches_over_the_whole_10_s_run(tmp_path: Path) -> None:
    """The seed's two-link law with online ρ over its whole 10 s (the other cases above run
    shorter windows to keep the suite's cost; benchmarks/export_check.py runs each for 10 s)."""
    experiment = _experiment("seed_adaptive_k1000_eps007", DIFFERENCE)
    lib = export_library(experiment, version=__version__, date="test")
    result = check_library(lib, experiment, tmp_path, t_final=10.0)
    assert result.steps == 10_001 and not result.diverged
    assert result.torque_difference <= TOLERANCE, result.line()


@needs_cc
def test_the_adaptive_bound_is_reported_as_saturated(tmp_path: Path) -> None:
    experiment = _experiment("seed_adaptive_k1000", ADAPTIVE_OPTIONS)
    lib = export_library(experiment, version=__version__, date="test")
    result = check_library(lib, experiment, tmp_path, t_final=0.3)
    assert result.statuses.get(1, 0) > 0  # ρ reached ρ_max = 20 within 0.3 s
    assert result.torque_difference <= TOLERANCE


def test_privileged_vdot_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main(["export", "seed_adaptive_k1000", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    for word in ("vdot_source", "plant_acceleration", "'difference'", "'filtered_difference'"):
        assert word in err
    assert not out.exists()
    with pytest.raises(ConfigError, match="privileged"):
        export_library(_experiment("seed_adaptive_k1000", ()), version=__version__)


def test_the_seed_code_is_small_and_carries_its_parameters() -> None:
    lib = export_library(
        _experiment("seed_adaptive_k1000", DIFFERENCE), version=__version__, date="2026-12-17"
    )
    lines = lib.source.count("\n") + lib.header.count("\n")
    assert lines < 400, lines
    header = lib.header
    for text in ("seed_adaptive_k1000", "robustarm", "2026-12-17",
                 "Kp = [[49.0, 0.0], [0.0, 68.0]]", "rho.rate = 1000.0", "a1 = 0.5", "a2 = 0.7",
                 "m_l1 = 50.0", "epsilon = 0.0", "vdot_source = difference",
                 "dt_control = 0.001"):  # fmt: skip
        assert text in header, text
    assert "malloc" not in lib.source and "#include <math.h>" in lib.source


@needs_cc
def test_the_cli_checks_and_writes_the_build_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "ctrl"
    argv = ["export", "seed_fixed_rho16", "--out", str(out), "--check", "--set",
            "simulation.t_final=0.05", "--set", "controller.vdot_source=difference"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out.strip().splitlines()
    assert printed[-1].startswith("max relative torque difference: ")
    assert printed[-1].endswith(" over 51 steps")
    if shutil.which("g++") is not None:
        assert printed[-2].startswith("compiles as C++ too")
    assert float(printed[-1].split()[4]) <= TOLERANCE
    names = {p.name for p in out.iterdir()}
    assert {"Makefile", "CMakeLists.txt", "main.c", "seed_fixed_rho16_controller.h"} <= names
    # main.c replays the check from the logged_inputs.csv that --check wrote (docs/export.md's
    # last command): one output row per checked step, the Python law's torques.
    exe = tmp_path / "main"
    subprocess.run(["cc", "-Wall", "-Wextra", "-Werror", "-std=c99", "-O2", "-I", str(out),
                    str(out / "main.c"), str(out / "seed_fixed_rho16_controller.c"), "-lm",
                    "-o", str(exe)], check=True)  # fmt: skip
    done = subprocess.run([str(exe), str(out / "logged_inputs.csv")], capture_output=True,
                          text=True, check=True)  # fmt: skip
    lines = done.stdout.strip().splitlines()
    assert lines[0].startswith("t,tau_1,tau_2,status,rho,V,Vdot")
    assert len(lines) == 1 + 51
    tau_c = np.array([line.split(",")[1:3] for line in lines[1:]], dtype=float)
    e = _experiment("seed_fixed_rho16",
                    ("simulation.t_final=0.05", "controller.vdot_source=difference"))  # fmt: skip
    tau_py = run_simulation(e.plant, e.controller, e.trajectory, e.options, engine="reference").tau
    np.testing.assert_allclose(tau_c, tau_py, rtol=1e-12, atol=1e-9)


@pytest.mark.skipif(shutil.which("g++") is None, reason="no C++ compiler")
def test_the_library_also_compiles_as_cxx(tmp_path: Path) -> None:
    lib = export_library(_experiment("seed_slotine_li", ()), version=__version__, date="test")
    assert compile_shared(lib, tmp_path, cxx=True).exists()


def test_without_a_compiler_the_check_says_so_and_skips(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from robustarm.export import check
    from robustarm.export.command import run_export
    from robustarm.fast import toolchain

    monkeypatch.setattr(check.shutil, "which", lambda name: None)
    monkeypatch.setattr(toolchain.shutil, "which", lambda name: None)  # the one discovery
    monkeypatch.setattr(toolchain, "zig_compiler", lambda: None)
    monkeypatch.delenv("CC", raising=False)
    toolchain.compiler.cache_clear()
    try:
        config = load_experiment(resolve_experiment("seed_pd_gravity"),
                                 ("simulation.t_final=0.01",))  # fmt: skip
        files, lines, passed = run_export(config, tmp_path / "out", version=__version__,
                                          check=True)  # fmt: skip
    finally:
        toolchain.compiler.cache_clear()
    assert passed and "seed_pd_gravity_controller.c" in files
    assert lines == ["C++ not checked: no C++ compiler (g++, c++) on PATH",
                     f"check skipped: {toolchain.INSTALL}"]  # fmt: skip
