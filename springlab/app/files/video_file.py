"""Video files of the animation: what a recording may be, and its encoder (PyAV, FFmpeg's libraries).

An MP4 holds H.264 (libx264, yuv420p, BT.709, ``+faststart`` so it plays
while it downloads) and plays in browsers, presentation programs and every
player; an animated GIF holds 8-bit palette frames, one palette for the
whole film taken from the most frequent colours of a few frames spread over
it (the theme's flat colours, exact), every other colour mapped to its nearest through a
table of 32³ entries. GIF delays are in hundredths of a second, so a frame
rate that does not divide 100 alternates delays (30 fps: 3, 3, 4 cs) and
keeps the film's length exact.

The encoder writes to a temporary file beside the target (named as
``atomic_write`` names its own, so a crash's leftover is cleaned at the next
start) and renames it over the target only when the film is complete: a
cancelled or failed recording leaves no file behind. PyAV is imported when a
recording starts, never at start-up.
"""

from __future__ import annotations

import contextlib
import fractions
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from springlab.app.state.limits import LONGEST_RECORDING
from springlab.interrupt import hold_temporary, release_temporary
from springlab.regular_files import check_target

__all__ = ["VideoSettings", "VideoEncoder", "video_settings", "VIDEO_KINDS", "FPS_RANGE", "MAX_SIDE", "MAX_PIXELS",
           "MIN_SIDE", "MAX_DURATION", "gif_palette"]

#: Suffix -> container.
VIDEO_KINDS = {".mp4": "mp4", ".gif": "gif"}
#: Frames per second a recording may have.
FPS_RANGE = (1, 60)
MIN_SIDE = 64
#: Longest side, and most pixels in a frame: 4K UHD (3840 × 2160), either way round.
MAX_SIDE = 3840
MAX_PIXELS = 3840 * 2160
#: Longest recording [s].
MAX_DURATION = LONGEST_RECORDING
#: H.264 quality (constant rate factor: lower is better; 18 keeps thin plot lines clean).
MP4_CRF = "18"
MP4_PRESET = "veryfast"


@dataclass(frozen=True)
class VideoSettings:
    """A checked recording: where, its size in pixels, frames per second and length in seconds."""

    path: Path
    size: tuple[int, int]
    fps: int
    duration: float

    @property
    def kind(self) -> str:
        """"mp4" or "gif"."""
        return VIDEO_KINDS[self.path.suffix.lower()]

    @property
    def frame_count(self) -> int:
        return max(1, round(self.duration * self.fps))

    def frame_time(self, n: int) -> float:
        """The simulated time [s] frame ``n`` shows: the film plays the motion in real time."""
        return n / self.fps


def video_settings(path: str | os.PathLike, size: tuple[int, int], fps: int, duration: float, *,
                   longest: float | None = None) -> VideoSettings:
    """Check a recording's settings; ``ValueError`` in one line naming what is wrong and what is allowed.

    ``longest``: the run's duration T, past which there is nothing to show.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in VIDEO_KINDS:
        raise ValueError(f"a recording must end in .mp4 or .gif; got {path.name!r}")
    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or fps != int(fps) \
            or not FPS_RANGE[0] <= fps <= FPS_RANGE[1]:
        raise ValueError(f"the frame rate must be a whole number of frames per second from {FPS_RANGE[0]} "
                         f"to {FPS_RANGE[1]}; got {fps}")
    width, height = (int(side) for side in size)
    if not (MIN_SIDE <= width <= MAX_SIDE and MIN_SIDE <= height <= MAX_SIDE and width * height <= MAX_PIXELS):
        raise ValueError(f"the video size must be {MIN_SIDE} to {MAX_SIDE} pixels a side and at most "
                         f"3840×2160 in all; got {width}×{height}")
    if suffix == ".mp4" and (width % 2 or height % 2):
        raise ValueError(f"an MP4 needs an even width and height (H.264 keeps colour at half resolution); "
                         f"got {width}×{height}")
    limit = MAX_DURATION if longest is None else min(MAX_DURATION, longest)
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and 0 < duration <= limit * (1 + 1e-9)):
        what = f"the run's T = {limit:.6g} s" if longest is not None and longest < MAX_DURATION else f"{limit:g} s"
        got = f"{duration:.6g}" if isinstance(duration, (int, float)) else repr(duration)
        raise ValueError(f"the duration must be more than 0 s and at most {what}; got {got} s")
    return VideoSettings(path, (width, height), int(fps), float(duration))


def gif_palette(pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The film's palette from sample frames (… × 4 BGRA pixels) and the table mapping 15-bit colour to it.

    Returns (palette of 256 ARGB rows, table of 32768 palette indices). The 256 most frequent
    colours are kept exactly; the table sends each 5-bit-per-channel cell to the nearest of them.
    """
    rgb = pixels[..., 2::-1].reshape(-1, 3).astype(np.uint32)
    packed = (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]
    colours, counts = np.unique(packed, return_counts=True)
    kept = colours[np.argsort(counts, kind="stable")[::-1][:256]]
    palette = np.zeros((256, 4), np.uint8)
    palette[:, 0] = 255
    palette[: len(kept), 1] = (kept >> 16) & 255
    palette[: len(kept), 2] = (kept >> 8) & 255
    palette[: len(kept), 3] = kept & 255
    palette[len(kept):, 1:] = palette[0, 1:]  # unused rows repeat the commonest colour
    cells = np.arange(32768, dtype=np.uint32)
    centres = np.stack([(cells >> 10) & 31, (cells >> 5) & 31, cells & 31], axis=1).astype(np.float32) * 8 + 4
    entries = palette[:, 1:].astype(np.float32)
    table = np.empty(32768, np.uint8)
    for start in range(0, 32768, 4096):  # in slices: 4096 × 256 distances at a time
        block = centres[start:start + 4096, None, :] - entries[None, :, :]
        table[start:start + 4096] = np.argmin(np.einsum("ijk,ijk->ij", block, block), axis=1)
    for index in range(len(kept) - 1, -1, -1):  # a kept colour's own cell maps to it; the commoner wins a tie
        colour = int(kept[index])
        table[((colour >> 19) << 10) | (((colour >> 11) & 31) << 5) | ((colour >> 3) & 31)] = index
    return palette, table


class VideoEncoder:
    """Writes frames (H × W × 4 BGRA arrays, as ``QImage.Format_RGB32`` holds them) to ``settings.path``.

    ``finish`` completes the file and puts it in place; ``abort`` removes what was written.
    Safe to use from one worker thread: PyAV releases the GIL while FFmpeg encodes.
    """

    def __init__(self, settings: VideoSettings, samples: list[np.ndarray] | None = None) -> None:
        """``samples``: frames a GIF's palette is taken from (default: its first frame)."""
        import av

        self.settings = settings
        target = settings.path
        check_target(target)
        directory = target.parent if str(target.parent) else Path(".")
        handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=directory)
        os.close(handle)
        self.temporary = Path(temporary)
        hold_temporary(self.temporary)
        self.frames = 0
        self._table: np.ndarray | None = None
        self._palette: np.ndarray | None = None
        if samples and settings.kind == "gif":
            self._palette, self._table = gif_palette(np.concatenate([a.reshape(-1, 4) for a in samples]))
        self._time_base = fractions.Fraction(1, settings.fps)
        width, height = settings.size
        try:
            if settings.kind == "mp4":
                self.container = av.open(str(self.temporary), "w", format="mp4", options={"movflags": "+faststart"})
                stream = self.container.add_stream("libx264", rate=settings.fps)
                stream.pix_fmt = "yuv420p"
                stream.options = {"crf": MP4_CRF, "preset": MP4_PRESET,
                                  "x264-params": "colorprim=bt709:transfer=bt709:colormatrix=bt709"}
            else:
                self.container = av.open(str(self.temporary), "w", format="gif")
                stream = self.container.add_stream("gif", rate=settings.fps)
                stream.pix_fmt = "pal8"
            stream.width, stream.height = width, height
            stream.codec_context.time_base = self._time_base
            self.stream = stream
        except BaseException:
            self.temporary.unlink(missing_ok=True)
            release_temporary(self.temporary)
            raise

    def encode(self, pixels: np.ndarray) -> None:
        """Append one frame."""
        import av

        if self.settings.kind == "mp4":
            frame = av.VideoFrame.from_ndarray(pixels, format="bgra")
            frame = frame.reformat(format="yuv420p", dst_colorspace="ITU709")
        else:
            if self._table is None:
                self._palette, self._table = gif_palette(pixels)
            cells = ((pixels[..., 2].astype(np.uint16) >> 3) << 10) | ((pixels[..., 1].astype(np.uint16) >> 3) << 5) \
                | (pixels[..., 0].astype(np.uint16) >> 3)
            frame = av.VideoFrame.from_ndarray((self._table[cells], self._palette), format="pal8")
        frame.pts = self.frames
        frame.time_base = self._time_base
        for packet in self.stream.encode(frame):
            self.container.mux(packet)
        self.frames += 1

    def finish(self) -> Path:
        """Flush the encoder, close the file and rename it over the target; returns the target."""
        try:
            for packet in self.stream.encode():
                self.container.mux(packet)
            self.container.close()
            os.chmod(self.temporary, _new_file_mode())
            os.replace(self.temporary, self.settings.path)
        except BaseException:
            self.abort()
            raise
        release_temporary(self.temporary)
        return self.settings.path

    def abort(self) -> None:
        """Stop and remove the partial file."""
        with contextlib.suppress(Exception):
            self.container.close()
        self.temporary.unlink(missing_ok=True)
        release_temporary(self.temporary)


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
