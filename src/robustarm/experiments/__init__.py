"""The seed's experiments as TOML files, and the figures ``robustarm reproduce`` makes of them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

FOLDER = Path(__file__).parent


@dataclass(frozen=True)
class SeedFigure:
    """One figure of the seed: the bundled experiments behind it and which plot shows them.

    runs : (label, experiment) pairs; a lone run has the label "".
    """

    name: str
    caption: str
    runs: tuple[tuple[str, str], ...]
    plot: str

    @property
    def experiments(self) -> tuple[str, ...]:
        return tuple(experiment for _, experiment in self.runs)


def _one(name: str, caption: str, experiment: str, plot: str) -> SeedFigure:
    return SeedFigure(name, caption, (("", experiment),), plot)


_PD_VS_ROBUST = (("PD+", "seed_pdplus_payload"), ("robust", "seed_robust_payload"))


FIGURES = {
    f.name: f
    for f in (
        _one(
            "fig3_2",
            "Fig. 3.2: Error convergence with small gains kp1 = 4, kp2 = 9, kd1 = 4, kd2 = 9",
            "seed_ct_small_gains",
            "error",
        ),
        _one(
            "fig3_3",
            "Fig. 3.3: Error convergence with big gains kp1 = 49, kp2 = 64, kd1 = 28, kd2 = 48",
            "seed_ct_big_gains",
            "error",
        ),
        _one(
            "fig3_5",
            "Fig. 3.5: Error behavior with the presence of uncertainties",
            "seed_ct_uncertain",
            "error",
        ),
        _one("fig3_7", "Fig. 3.7: Error convergence, ρ = 16", "seed_fixed_rho16", "error"),
        _one(
            "fig3_8",
            "Analogue of Fig. 3.8: Error trajectory with robust control (phase portrait, K = 1000)",
            "seed_adaptive_k1000",
            "phase",
        ),
        _one(
            "fig3_9",
            "Analogue of Fig. 3.9: Error trajectory with robust control and "
            "chattering elimination (ε = 0.07)",
            "seed_adaptive_k1000_eps007",
            "phase",
        ),
        _one("fig3_10", "Fig. 3.10: Error convergence, K = 1000", "seed_adaptive_k1000", "error"),
        _one("fig3_11", "Fig. 3.11: ρ evolution with K = 1000", "seed_adaptive_k1000", "rho"),
        _one("fig3_12", "Fig. 3.12: Error convergence, K = 15", "seed_adaptive_k15", "error"),
        _one("fig3_13", "Fig. 3.13: ρ evolution with K = 15", "seed_adaptive_k15", "rho"),
        _one(
            "fig3_14",
            "Fig. 3.14: The derivative of the Lyapunov function when K = 15",
            "seed_adaptive_k15",
            "vdot",
        ),
        _one("fig3_15", "Fig. 3.15: u1, u2 with chattering", "seed_adaptive_k1000", "torque"),
        _one(
            "fig3_16",
            "Fig. 3.16: u1, u2 without chattering",
            "seed_adaptive_k1000_eps007",
            "torque",
        ),
        _one(
            "fig3_17",
            "Fig. 3.17: Error convergence, K = 1000, ε = 0.07",
            "seed_adaptive_k1000_eps007",
            "error",
        ),
        SeedFigure(
            "fig3_18",
            "Fig. 3.18: Error convergence (PD+ and robust, payload 1 kg, nominal 0.5 kg)",
            _PD_VS_ROBUST,
            "error",
        ),
        _one(
            "fig3_19", "Fig. 3.19: K_p, K_d of the PD+ controller", "seed_pdplus_payload", "gains"
        ),
        SeedFigure("fig3_20", "Fig. 3.20: Controllers outputs", _PD_VS_ROBUST, "torque"),
        _one(
            "fig3_21",
            "Fig. 3.21: ρ of the robust controller (K = 1000, ε = 0.001)",
            "seed_robust_payload",
            "rho",
        ),
        _one(
            "fig4_3",
            "Fig. 4.3: SCARA, error convergence with chattering (K = 1000, ε = 0)",
            "seed_scara_k1000",
            "error",
        ),
        _one("fig4_4", "Fig. 4.4: SCARA, ρ with chattering", "seed_scara_k1000", "rho"),
        _one(
            "fig4_5",
            "Fig. 4.5: SCARA, controller output with chattering",
            "seed_scara_k1000",
            "torque",
        ),
        _one(
            "fig4_6",
            "Fig. 4.6: SCARA, controller output without chattering (ε = 0.07)",
            "seed_scara_k1000_eps007",
            "torque",
        ),
        _one(
            "fig4_7",
            "Fig. 4.7: SCARA, error convergence without chattering (ε = 0.07)",
            "seed_scara_k1000_eps007",
            "error",
        ),
        _one(
            "fig4_8",
            "Fig. 4.8: SCARA, ρ without chattering (ε = 0.07)",
            "seed_scara_k1000_eps007",
            "rho",
        ),
    )
}


def shipped_files(folder: Path) -> dict[str, Path]:
    """Name → path of every TOML file shipped in ``folder`` (experiments, campaigns, tunings)."""
    return {p.stem: p for p in sorted(folder.glob("*.toml"))}


def resolve_name(folder: Path, name_or_path: str) -> Path:
    """A path as given, or the file of that name shipped in ``folder`` when no such file exists
    (a folder of that name, e.g. the outputs a shipped league's notes make, is not one)."""
    path = Path(name_or_path)
    if path.exists() and not (path.is_dir() and name_or_path in shipped_files(folder)):
        return path
    stem = path.stem if path.suffix == ".toml" else name_or_path
    return shipped_files(folder).get(stem, path)


def bundled_experiments() -> dict[str, Path]:
    """Name → path of every experiment file shipped with robustarm."""
    return shipped_files(FOLDER)


def resolve_experiment(name_or_path: str) -> Path:
    """A path as given, or the bundled experiment of that name when no such file exists."""
    return resolve_name(FOLDER, name_or_path)
