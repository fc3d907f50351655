"""Animations of run folders: frames sampled at fps·speedup, planar and 3-D stick figures, the
writers, and bad input reported as ConfigError naming the path."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from robustarm.config import ConfigError, load_experiment
from robustarm.experiments import bundled_experiments
from robustarm.output.animate import animate_run, load_run
from robustarm.output.animate.figure import arm_figure
from robustarm.output.animate.paths import arm_paths, frame_indices
from robustarm.output.animate.writer import gif_durations
from robustarm.output.folders import atomic_folder
from robustarm.workflows.run import run_experiment, write_run


def make_run(folder: Path, experiment: str, t_final: float) -> Path:
    """Simulate a bundled experiment for ``t_final`` seconds into a run folder."""
    config = load_experiment(bundled_experiments()[experiment], (f"simulation.t_final={t_final}",))
    built, result = run_experiment(config)
    with atomic_folder(folder, kind="run") as tmp:
        write_run(tmp, built, result)
    return folder


@pytest.fixture(scope="module")
def two_link_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_run(tmp_path_factory.mktemp("animate") / "run", "seed_ct_small_gains", 0.5)


def gif_frames(path: Path) -> int:
    with Image.open(path) as gif:
        return int(gif.n_frames)


@pytest.mark.slow
def test_gif_has_one_frame_per_sampled_instant(two_link_run: Path, tmp_path: Path) -> None:
    out = animate_run(two_link_run, tmp_path / "arm.gif", fps=20, progress=False)
    assert out == tmp_path / "arm.gif"
    # 0.5 s shown at 20 frames per simulated second: t = 0, 0.05, ..., 0.5 s.
    assert gif_frames(out) == 11
    with Image.open(out) as gif:
        assert gif.size == (640, 560)
        assert gif.info["duration"] == 50  # ms: real time at 20 fps
    assert not list(tmp_path.glob(".*partial*"))  # the temporary file was renamed


@pytest.mark.slow
def test_speedup_samples_the_run_more_sparsely(two_link_run: Path, tmp_path: Path) -> None:
    out = animate_run(two_link_run, tmp_path / "fast.gif", fps=10, speedup=2.5, progress=False)
    assert gif_frames(out) == 3  # one frame per 0.25 s of the run: t = 0, 0.25, 0.5 s


def test_frames_are_the_samples_nearest_the_frame_times() -> None:
    t = np.arange(2001) * 1e-3  # 2 s sampled at 1 ms
    idx = frame_indices(t, fps=30, speedup=1.0)
    assert idx.size == 61  # 0 … 2 s every 1/30 s
    assert np.abs(t[idx] - np.arange(61) / 30).max() <= 0.5e-3
    assert frame_indices(t[:1], fps=30, speedup=1.0).tolist() == [0]


def test_gif_durations_keep_real_time_on_average() -> None:
    durations = gif_durations(300, 30)
    assert set(durations) <= {30, 40}
    assert sum(durations) == 10_000  # 300 frames at 30 fps: 10 s


@pytest.mark.slow
def test_two_link_is_drawn_in_its_plane(two_link_run: Path) -> None:
    kinematics, result, title = load_run(two_link_run)
    paths = arm_paths(kinematics, result, fps=30, speedup=1.0)
    assert paths.planar
    assert paths.arm.shape == (16, 3, 3)  # base, elbow, tip at 16 frames
    links = np.linalg.norm(np.diff(paths.arm, axis=1), axis=-1)
    np.testing.assert_allclose(links, 1.0)  # the seed's a1 = a2 = 1 m
    figure = arm_figure(paths, title=title, speedup=1.0)
    assert figure.figure.axes[0].name == "rectilinear"
    assert figure.figure.axes[0].get_xlabel() == "x [m]"


@pytest.mark.slow
def test_scara_is_drawn_as_a_3d_stick_figure(tmp_path: Path) -> None:
    # The SCARA of chapter 4 as a Pinocchio tree: joint_positions gives 3-D points off z = 0.
    pytest.importorskip("pinocchio", reason="the SCARA tree needs Pinocchio")
    run = make_run(tmp_path / "scara", "seed_scara_k1000_eps007", 0.3)
    kinematics, result, title = load_run(run)
    paths = arm_paths(kinematics, result, fps=30, speedup=1.0)
    assert not paths.planar
    assert paths.arm.shape == (10, 6, 3)  # world origin, 4 joint frames, tip; 10 frames
    np.testing.assert_allclose(paths.arm[:, 0], 0.0)
    figure = arm_figure(paths, title=title, speedup=1.0)
    assert figure.figure.axes[0].name == "3d"
    out = animate_run(run, tmp_path / "scara.gif", fps=30, progress=False)
    assert gif_frames(out) == 10


@pytest.mark.slow
def test_mp4_needs_ffmpeg(two_link_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "arm.mp4"
    if shutil.which("ffmpeg") is None:
        with pytest.raises(ConfigError, match="ffmpeg"):
            animate_run(two_link_run, out, fps=10, progress=False)
        assert not out.exists()
    else:
        animate_run(two_link_run, out, fps=10, progress=False)
        assert out.stat().st_size > 0


def test_bad_input_names_the_path(two_link_run: Path, tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="not a folder"):
        animate_run(tmp_path / "nowhere", tmp_path / "a.gif", progress=False)
    incomplete = tmp_path / "incomplete"
    incomplete.mkdir()
    for name in ("config.toml", "metrics.json"):
        shutil.copy(two_link_run / name, incomplete / name)
    with pytest.raises(ConfigError, match=r"incomplete.*series\.npz|series\.npz.*incomplete"):
        animate_run(incomplete, tmp_path / "a.gif", progress=False)
    # An object array can only be read by unpickling, which robustarm never does.
    np.savez(incomplete / "series.npz", t=np.array([0.0, 1.0]), q=np.array([None, 1], object))
    with pytest.raises(ConfigError, match=r"series\.npz"):
        animate_run(incomplete, tmp_path / "a.gif", progress=False)
    (incomplete / "series.npz").write_bytes(b"junk")
    with pytest.raises(ConfigError, match=r"not a NumPy \.npz archive"):
        animate_run(incomplete, tmp_path / "a.gif", progress=False)
    with pytest.raises(ConfigError, match=r"a\.avi.*\.gif or \.mp4"):
        animate_run(two_link_run, tmp_path / "a.avi", progress=False)
    with pytest.raises(ConfigError, match="too fast for a GIF"):
        animate_run(two_link_run, tmp_path / "a.gif", fps=60, progress=False)
    with pytest.raises(ConfigError, match="speedup"):
        animate_run(two_link_run, tmp_path / "a.gif", speedup=0.0, progress=False)


def robustarm(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "robustarm", *args], capture_output=True, text=True, timeout=300
    )


@pytest.mark.slow
def test_cli_animate(two_link_run: Path, tmp_path: Path) -> None:
    assert "--speedup" in robustarm("animate", "--help").stdout
    out = robustarm("animate", str(two_link_run), "--out", str(tmp_path / "a.gif"), "--fps", "4")
    assert out.returncode == 0, out.stderr
    assert gif_frames(tmp_path / "a.gif") == 3
    missing = robustarm("animate", str(tmp_path / "nowhere"))
    assert missing.returncode == 2
    assert str(tmp_path / "nowhere") in missing.stderr
