"""Movie writers for :mod:`robustarm.output.animate`: GIF through matplotlib's PillowWriter, MP4
through ffmpeg where it is on PATH; the file name's suffix picks one."""

from __future__ import annotations

import shutil
from io import BytesIO
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.animation import AbstractMovieWriter, FFMpegWriter, PillowWriter
from matplotlib.figure import Figure
from PIL import Image

from robustarm.config import ConfigError

# A GIF stores frame durations in hundredths of a second and browsers replace durations
# below 20 ms by 100 ms, so a faster GIF would play slower, not faster.
MAX_GIF_FPS = 50


class PaletteGifWriter(PillowWriter):
    """PillowWriter that maps every frame onto one palette as it is grabbed.

    PillowWriter keeps full RGB frames and quantizes each one when saving (median cut, about
    40 ms a frame at 640 × 560); one shared palette, taken from the first frame (which already
    shows every colour the figure uses), needs a byte a pixel instead of three, maps a frame
    in a few ms, and keeps colours from flickering between frames.
    """

    def setup(self, fig: Figure, outfile: str | Path, dpi: float | None = None) -> None:
        super().setup(fig, outfile, dpi=dpi)
        self._palette: Image.Image | None = None
        self._indexed: list[Image.Image] = []

    def grab_frame(self, **savefig_kwargs: Any) -> None:
        # The signature is PillowWriter's; every frame is drawn the same way, without options.
        if savefig_kwargs:
            raise TypeError(f"unexpected savefig options {sorted(savefig_kwargs)}")
        buf = BytesIO()
        self.fig.savefig(buf, format="rgba", dpi=self.dpi)
        rgb = Image.frombuffer("RGBA", self.frame_size, buf.getvalue(), "raw", "RGBA", 0, 1)
        rgb = rgb.convert("RGB")
        if self._palette is None:
            self._palette = rgb.quantize(colors=256, method=Image.Quantize.MEDIANCUT)
        self._indexed.append(rgb.quantize(palette=self._palette, dither=Image.Dither.NONE))

    def finish(self) -> None:
        if not self._indexed:
            return
        self._indexed[0].save(
            self.outfile,
            save_all=True,
            append_images=self._indexed[1:],
            duration=gif_durations(len(self._indexed), self.fps),
            loop=0,
        )


def gif_durations(frames: int, fps: int) -> list[int]:
    """Per-frame durations [ms], multiples of 10 ms (the GIF's resolution) whose running sum
    stays within 5 ms of k·1000/fps, so playback keeps real time on average (30 fps:
    30, 40, 30, 30, 40, ... ms rather than a constant 30 ms that runs 10 % fast)."""
    ends = np.round(np.arange(1, frames + 1) * 100.0 / fps)
    return [int(10 * d) for d in np.diff(ends, prepend=0.0)]


def movie_writer(out_path: Path, fps: int) -> AbstractMovieWriter:
    """The writer for ``out_path``'s format; ConfigError naming the path if it cannot be made."""
    suffix = out_path.suffix.lower()
    if suffix == ".gif":
        if fps > MAX_GIF_FPS:
            raise ConfigError(
                f"{out_path}: fps = {fps} is too fast for a GIF (at most {MAX_GIF_FPS}); "
                "lower --fps or raise --speedup"
            )
        return PaletteGifWriter(fps=fps)
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise ConfigError(
                f"{out_path}: writing an MP4 needs ffmpeg on PATH (not found); "
                "install ffmpeg or write a .gif"
            )
        # yuv420p: the pixel format every browser and player decodes.
        return FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])
    raise ConfigError(f"{out_path}: expected a file name ending in .gif or .mp4")
