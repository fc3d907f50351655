"""``robustarm identify`` and ``robustarm excite``: a model and its uncertainty from logged data,
and the trajectory that excites it."""

from __future__ import annotations

import argparse
import math
import os
from pathlib import Path
from typing import Any

from robustarm.config import ConfigError

MAX_HARMONICS = 50  # per joint: 100,000 ran for minutes before any check
MAX_ITERATIONS = 100_000
EXCITE_SIGNATURE = "# An exciting trajectory for "  # the first line excite writes


def _params(assignments: list[str]) -> dict[str, float]:
    out = {}
    for text in assignments:
        key, sep, value = text.partition("=")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not key.strip():
            raise ConfigError(f"--param {text!r}: expected NAME=NUMBER, e.g. k_r1=100")
    return out


def _add_robot(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a closed-form robot's parameter the start model has (repeatable), e.g. its gear "
        "ratios k_r1=100 (the regressor depends on geometry and gearing)",
    )


def register(sub: Any) -> None:
    """Add ``identify`` and ``excite`` to the ``robustarm`` subcommands."""
    p = sub.add_parser(
        "identify",
        help="identify a robot's model and its uncertainty from logged trajectories",
        description="Read logged trajectories (CSV or Parquet with columns t, q1..qn, "
        "[dq1..dqn], tau1..taun, or a run folder's series.npz), clean them, identify the base "
        "parameters (with friction), fit a physically consistent model, validate it against the "
        "start model on held-out data, and write DIR/identification.json, model.toml (and "
        "model.urdf for a tree), experiment.toml and campaign.toml (plants from the confidence "
        "region), provenance.toml and torque_validation.png. Bad data: one line, exit 2.",
    )
    p.add_argument("data", nargs="+", type=Path, metavar="DATA", help="log files or run folders")
    p.add_argument("--robot", required=True, help="the start model: a built-in robot or a .urdf")
    p.add_argument("--lock", action="append", default=[], metavar="JOINT",
                   help="a joint of the .urdf to hold at zero and remove, e.g. a gripper's "
                   "finger the log does not have (repeatable)")  # fmt: skip
    p.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    p.add_argument("--validate", action="append", default=[], type=Path, metavar="FILE",
                   help="a held-out log (repeatable; default: the last --holdout)")  # fmt: skip
    p.add_argument("--columns", type=Path, default=None, metavar="FILE",
                   help="a TOML file whose [log] table names the logs' columns and time (t, "
                   "time_unit, rate, q, dq, tau; e.g. q = 'Position{i}'); default t, q1.., "
                   "dq1.., tau1..")  # fmt: skip
    p.add_argument("--holdout", type=float, default=0.2, help="fraction held out (default 0.2)")
    p.add_argument("--cutoff", type=float, default=10.0,
                   help="low-pass cutoff [Hz] (zero-phase Butterworth; 10; 0: off)")  # fmt: skip
    p.add_argument("--order", type=int, default=4, help="the Butterworth order (default 4)")
    p.add_argument("--dt", type=float, default=None, help="grid step [s] (default: median step)")
    p.add_argument("--decimate", type=int, default=1, help="keep every k-th sample (default 1)")
    p.add_argument("--trim", type=float, default=None,
                   help="seconds dropped at each end (default 5 / cutoff)")  # fmt: skip
    p.add_argument("--torque-shift", type=float, default=0.0, metavar="SECONDS",
                   help="the logged torque stamped t acted at t + SECONDS (half the control "
                   "period for a simulated run's held torques)")  # fmt: skip
    p.add_argument("--no-viscous", action="store_true", help="no viscous friction columns")
    p.add_argument("--no-coulomb", action="store_true", help="no Coulomb friction columns")
    p.add_argument("--smooth-coulomb", type=float, default=0.0, metavar="V",
                   help="Coulomb friction as tanh(q̇ / V) [rad/s] instead of sgn(q̇)")  # fmt: skip
    p.add_argument("--offset", action="store_true", help="a constant torque offset per joint")
    p.add_argument("--ols", action="store_true", help="ordinary instead of weighted least squares")
    p.add_argument("--base", default=None, metavar="EXPERIMENT",
                   help="the experiment whose controller and trajectory experiment.toml and "
                   "campaign.toml use (default: the robot's bundled robust-law one)")  # fmt: skip
    _add_robot(p)
    p.set_defaults(handler=cmd_identify)

    e = sub.add_parser(
        "excite",
        help="design an exciting trajectory (a Fourier series) for identification",
        description="Design a finite Fourier series per joint whose coefficients minimise the "
        "condition number of the stacked base regressor within the position, velocity and "
        'acceleration limits, and write it as a [trajectory] table (type = "fourier").',
    )
    e.add_argument("robot", help="a built-in robot or a .urdf file")
    e.add_argument("--out", required=True, type=Path, metavar="FILE", help="the TOML file")
    e.add_argument("--period", type=float, default=10.0, help="the period [s] (default 10)")
    e.add_argument("--harmonics", type=int, default=5, help="harmonics per joint (default 5)")
    e.add_argument("--max-velocity", type=float, default=2.0, help="[rad/s] (default 2)")
    e.add_argument("--max-acceleration", type=float, default=10.0, help="[rad/s²] (default 10)")
    e.add_argument("--margin", type=float, default=0.8,
                   help="fraction of each joint's position range used (default 0.8)")  # fmt: skip
    e.add_argument("--iterations", type=int, default=60, help="optimiser iterations (default 60)")
    e.add_argument("--seed", type=int, default=0, help="the optimiser's random start (default 0)")
    e.add_argument("--force", action="store_true",
                   help="overwrite FILE even if robustarm did not write it")  # fmt: skip
    _add_robot(e)
    e.set_defaults(handler=cmd_excite)


def cmd_identify(args: argparse.Namespace) -> int:
    from robustarm.models.regressors import FrictionTerms
    from robustarm.workflows.identify import Cleaning, IdentifyOptions
    from robustarm.workflows.identify.command import run_identify

    try:
        terms = FrictionTerms(
            not args.no_viscous, not args.no_coulomb, args.smooth_coulomb, args.offset
        )
    except ValueError as exc:
        raise ConfigError(f"--smooth-coulomb: {exc}") from None
    cleaning = Cleaning(
        args.cutoff, args.order, args.dt, args.decimate, args.trim, args.torque_shift
    )
    options = IdentifyOptions(terms, cleaning, args.holdout, weighted=not args.ols)
    print(
        run_identify(
            args.data,
            robot=args.robot,
            out=args.out,
            options=options,
            params=_params(args.param),
            validate=args.validate,
            base=args.base,
            columns=args.columns,
            locked=tuple(args.lock),
        )
    )
    return 0


def cmd_excite(args: argparse.Namespace) -> int:
    from robustarm.workflows.identify.command import start_model
    from robustarm.workflows.identify.excite import Limits, design_excitation, trajectory_toml

    for name in ("period", "max_velocity", "max_acceleration", "margin"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(
                f"--{name.replace('_', '-')} = {value!r}: expected a finite value > 0"
            )
    if not 1 <= args.harmonics <= MAX_HARMONICS or not 1 <= args.iterations <= MAX_ITERATIONS:
        raise ConfigError(
            f"--harmonics {args.harmonics}, --iterations {args.iterations}: expected integers in "
            f"1..{MAX_HARMONICS} and 1..{MAX_ITERATIONS}"
        )
    from robustarm.output.folders import claim_file

    claim_file(args.out, force=args.force, signature=EXCITE_SIGNATURE)  # before the search
    model = start_model(args.robot, _params(args.param))
    limits = Limits.of(model, args.max_velocity, args.max_acceleration, args.margin)
    excitation = design_excitation(
        model, limits, period=args.period, harmonics=args.harmonics,
        iterations=args.iterations, seed=args.seed,
    )  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    partial = args.out.with_name(f".{args.out.name}.partial")
    partial.write_text(trajectory_toml(excitation, args.robot), encoding="utf-8")
    os.replace(partial, args.out)  # whole, or the old file as it was
    print(
        f"cond(W_b) = {excitation.condition:.4g} (a plain sinusoid of the same limits: "
        f"{excitation.baseline_condition:.4g}); wrote {args.out}"
    )
    return 0
