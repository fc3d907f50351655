"""``robustarm animate``: a GIF (or MP4) of a run folder's arm moving against its desired pose.

:func:`animate_run` rebuilds the robot from the run folder's config.toml, so the animation
draws the plant whose motion series.npz records. Frames are sampled from the series at
fps·speedup; a GIF is written with matplotlib's PillowWriter (pillow ships with matplotlib),
an MP4 with ffmpeg when it is on PATH.
"""

from __future__ import annotations

import math
import os
import zipfile
from pathlib import Path

from robustarm.config import ConfigError, load_experiment
from robustarm.config.builders import build
from robustarm.output.animate.figure import DPI, arm_figure
from robustarm.output.animate.paths import Kinematics, arm_paths
from robustarm.output.animate.writer import movie_writer
from robustarm.output.folders import claim_file, record_file
from robustarm.output.progress import bar
from robustarm.result import Result

DEFAULT_NAME = "animation.gif"


def _check_rate(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} = {value!r}: expected a positive number")


def animate_result(
    kinematics: Kinematics,
    result: Result,
    out_path: str | Path,
    *,
    fps: int = 30,
    speedup: float = 1.0,
    title: str = "",
    progress: bool = True,
) -> Path:
    """Write the animation of ``result`` drawn with ``kinematics`` to ``out_path``.

    fps : frames per second of playback; speedup : simulated seconds per second of playback
    (frame k shows t_0 + k·speedup/fps). The file appears only once complete.
    """
    out_path = Path(out_path)
    _check_rate("fps", fps)
    _check_rate("speedup", speedup)
    writer = movie_writer(out_path, fps)
    paths = arm_paths(kinematics, result, fps=fps, speedup=speedup)
    figure = arm_figure(paths, title=title, speedup=speedup, message=result.message)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    # Same suffix, so the writers pick the format from the name; renamed when complete.
    partial = out_path.with_name(f".{out_path.stem}.partial{out_path.suffix}")
    frames = bar(
        total=figure.frames, desc=f"animate {out_path.name}", unit="frame", enabled=progress
    )
    try:
        with frames, writer.saving(figure.figure, str(partial), DPI):
            for k in range(figure.frames):
                figure.show(k)
                writer.grab_frame()
                frames.update()
        os.replace(partial, out_path)
    finally:
        partial.unlink(missing_ok=True)
    return out_path


def _required(folder: Path, name: str) -> Path:
    path = folder / name
    if not path.is_file():
        raise ConfigError(f"{path}: missing; {folder} is not a complete robustarm run folder")
    return path


def load_run(run_dir: Path) -> tuple[Kinematics, Result, str]:
    """The plant's kinematics, the result and a title of a run folder; ConfigError naming the
    path when the folder is not a readable run folder."""
    if not run_dir.is_dir():
        raise ConfigError(f"{run_dir}: not a folder (expected a robustarm run folder)")
    config = load_experiment(_required(run_dir, "config.toml"))
    _required(run_dir, "series.npz")
    _required(run_dir, "metrics.json")
    try:
        result = Result.load(run_dir)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
        # np.load refuses pickled arrays with ValueError; a missing series raises KeyError;
        # a truncated or corrupt file, EOFError or BadZipFile.
        raise ConfigError(
            f"{run_dir / 'series.npz'}: cannot read the run's series ({exc})"
        ) from None
    model = build(config).plant.model
    if not isinstance(model, Kinematics):
        raise ConfigError(
            f"{run_dir}: the {config.plant.urdf or config.plant.robot} model has no "
            "joint_positions(q), so it cannot be drawn"
        )
    return model, result, f"{config.name}: {config.controller.type.replace('_', ' ')} controller"


def animate_run(
    run_dir: str | Path,
    out_path: str | Path,
    *,
    fps: int = 30,
    speedup: float = 1.0,
    progress: bool = True,
    force: bool = False,
) -> Path:
    """Animate a run folder (written by ``robustarm run`` or
    :func:`robustarm.workflows.run.write_run`) into ``out_path`` (.gif, or .mp4 with ffmpeg on
    PATH); returns ``out_path``. A file there that robustarm did not write is refused
    (ConfigError) unless ``force``."""
    claim_file(Path(out_path), force=force)
    kinematics, result, title = load_run(Path(run_dir))
    path = animate_result(
        kinematics, result, out_path, fps=fps, speedup=speedup, title=title, progress=progress
    )
    record_file(Path(path))
    return path
