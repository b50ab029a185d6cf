"""The walk as an animation: a GIF (Pillow) or an MP4 (ffmpeg) of the stick figure walking.

::

    from walkctl.io.files.walk import read_walk
    from walkctl.report.animation import animate_walk
    animate_walk(read_walk("results/acrobot_multi_step.h5"), "walk.gif")

Every frame draws every segment of the robot from the points stored per sample (``/simulation/points``,
relative to each step's stance foot, placed in the world by :func:`walkctl.report.figures.world_points`),
the ground with its slope, the stance foot of every step so far, the trace of the swing foot over the last
steps, and the time, the step counter and the playback speed.  A walk that fits the view is drawn in a fixed
view; a longer one is followed by the camera.

Frames are taken at a real-time rate by default: one every ``1 / fps`` seconds of the walk (the recorded
sample at or just before that time, so an impact is never blended), the last sample always included.  A walk
that would need more than ``max_frames`` frames is played faster than real time, evenly over its duration,
and the frames say at what speed; ``every=K`` takes every K-th recorded sample instead (also bounded by
``max_frames``).  The file is written through :func:`walkctl.numerics.atomic.atomic_path` with an explicit
writer and format, so it is never half-written.
"""

from __future__ import annotations

import math
import shutil
import textwrap
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path
from typing import Any, cast

import numpy as np
from matplotlib import animation
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..exceptions import ConfigError, ResultFileError
from ..io.files.walk import WalkData
from ..numerics.atomic import atomic_path
from ..simulation.result import fall_phrase
from . import figures as F
from .style import style_context

#: default frame rate [frames per second]; 25 is exact in the GIF's 10 ms delay units
DEFAULT_FPS = 25.0
#: frame rates accepted per format (browsers slow down GIF delays below 20 ms)
FPS_RANGE = {"gif": (1.0, 50.0), "mp4": (1.0, 120.0)}
#: at most this many frames unless asked otherwise (600 frames: 24 s at 25 fps, a GIF of a few MB)
MAX_FRAMES = 600
#: the largest ``max_frames`` accepted
FRAMES_LIMIT = 100_000
#: size [in] and resolution [dpi] of a frame (960 x 540 pixels)
FRAME_SIZE = (9.6, 5.4)
FRAME_DPI = 100.0
#: the size of every text of a frame [pt]: 11 pt at 100 dpi is 15 px
FRAME_TEXT_PT = 11.0
#: colours of a GIF frame's palette
GIF_COLORS = 96
#: the swing foot's trace covers the current step and this many before it
TRACE_STEPS = 2
#: file suffix -> animation format
ANIMATION_FORMATS = {".gif": "gif", ".mp4": "mp4"}

_STEP_COLORS = ((0.12, 0.47, 0.71), (0.84, 0.15, 0.16))


@dataclass(frozen=True)
class FramePlan:
    """Which recorded samples become frames.

    Attributes
    ----------
    indices : ndarray of int
        Sample index of every frame, increasing, the last sample included.
    fps : float
        Frames per second of the file.
    speed : float
        Walk time per second of playback (1: real time; larger: faster); for ``every`` frames the average.
    real_time : bool
        Whether the frames follow the walk's clock at ``speed`` (else every K-th sample).
    every : int or None
        The K of every K-th sample.
    """

    indices: np.ndarray
    fps: float
    speed: float
    real_time: bool
    every: int | None = None

    @property
    def n_frames(self) -> int:
        return int(len(self.indices))

    def describe(self) -> str:
        """E.g. ``"150 frames at 25 fps, real time"`` or ``"600 frames at 25 fps, 3.2x real time"``."""
        if not self.real_time:
            pace = f"every {self.every} samples" + (f", about {self.speed:.3g}x real time"
                                                     if math.isfinite(self.speed) else "")
        elif abs(self.speed - 1.0) < 1e-9:
            pace = "real time"
        else:
            pace = f"{self.speed:.3g}x real time"
        return f"{self.n_frames} frames at {self.fps:g} fps, {pace}"


def frame_plan(t: np.ndarray, fps: float = DEFAULT_FPS, every: int | None = None,
               max_frames: int = MAX_FRAMES) -> FramePlan:
    """The frames of a walk recorded at times ``t`` (see the module).

    Parameters
    ----------
    t : ndarray, shape (M,)
        Sample times [s], non-decreasing, ``M >= 1``.
    fps : float
        Frames per second.
    every : int, optional
        Take every ``every``-th sample instead of resampling to ``fps``.
    max_frames : int
        At most this many frames (at least 2).

    Returns
    -------
    FramePlan
    """
    t = np.asarray(t, dtype=float)
    n = t.size
    if n == 0:
        raise ValueError("no samples")
    max_frames = max(int(max_frames), 2)
    duration = float(t[-1] - t[0])
    if every is not None:
        idx = np.arange(0, n, max(int(every), 1))
        if idx[-1] != n - 1:
            idx = np.append(idx, n - 1)
        k = max(int(every), 1)
        if idx.size > max_frames:  # bounded: every K-th sample with a larger K
            idx = np.unique(np.round(np.linspace(0, n - 1, max_frames)).astype(int))
            k = int(round(float(np.mean(np.diff(idx)))))
        speed = float((t[idx[-1]] - t[idx[0]]) * fps / (idx.size - 1)) if idx.size > 1 else math.nan
        return FramePlan(idx, float(fps), speed, False, k)
    n_real = int(math.floor(duration * fps + 1e-9)) + 1
    if n_real <= max_frames:
        times = t[0] + np.arange(n_real) / fps
        speed = 1.0
    else:
        times = np.linspace(t[0], t[-1], max_frames)
        speed = duration * fps / (max_frames - 1)
    idx = np.clip(np.searchsorted(t, times + 1e-12, side="right") - 1, 0, n - 1)
    if idx[-1] != n - 1:  # the end of the walk (a fall) is always shown
        if idx.size < max_frames:
            idx = np.append(idx, n - 1)
        else:
            idx[-1] = n - 1
    return FramePlan(np.unique(idx), float(fps), float(speed), True)


def animation_format(path: str | Path) -> str:
    """``"gif"`` or ``"mp4"`` from the suffix of ``path``.

    Raises
    ------
    ConfigError
        For another suffix, a directory, or an MP4 without ffmpeg on PATH.
    """
    path = Path(path)
    fmt = ANIMATION_FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise ConfigError(f"{path}: an animation is written as .gif (Pillow, always available) or .mp4 (needs "
                          f"ffmpeg); name the output walk.gif or walk.mp4.")
    if path.is_dir():
        raise ConfigError(f"{path}: is a directory; give the animation's file name, e.g. {path / 'walk.gif'}.")
    if fmt == "mp4" and not mp4_available():
        raise ConfigError(f"{path}: writing MP4 needs ffmpeg, which is not on PATH. Install ffmpeg (e.g. "
                          f"'apt-get install ffmpeg' or 'conda install ffmpeg') or write a GIF instead "
                          f"({path.with_suffix('.gif').name}).")
    return fmt


def mp4_available() -> bool:
    """Whether matplotlib's ffmpeg writer can run (ffmpeg on PATH, or ``animation.ffmpeg_path``)."""
    return bool(animation.writers.is_available("ffmpeg")) or shutil.which("ffmpeg") is not None


def check_options(fmt: str, fps: float, every: int | None, max_frames: int) -> None:
    """Raise :class:`ConfigError` for options out of their ranges (one paragraph naming the accepted range)."""
    lo, hi = FPS_RANGE[fmt]
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and lo <= fps <= hi):
        raise ConfigError(f"--fps {fps}: a {fmt.upper()} accepts {lo:g} to {hi:g} frames per second.")
    if every is not None and (int(every) != every or every < 1):
        raise ConfigError(f"--every {every}: give a whole number of samples, 1 or more.")
    if int(max_frames) != max_frames or not 2 <= max_frames <= FRAMES_LIMIT:
        raise ConfigError(f"--max-frames {max_frames}: accepted are 2 to {FRAMES_LIMIT} frames.")


class _GifWriter(animation.PillowWriter):
    """Pillow's GIF writer, with frames kept as palette images (4x less memory) and an explicit format, so that
    the temporary file of :func:`atomic_path` (``.tmp``) is written as a GIF."""

    _frames: list[Any]

    def grab_frame(self, **savefig_kwargs: Any) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from PIL import Image

        if savefig_kwargs or self.fig.dpi != self.dpi:  # the general path of matplotlib's writer
            buf = BytesIO()
            self.fig.savefig(buf, **{**savefig_kwargs, "format": "rgba", "dpi": self.dpi})
            im = Image.frombuffer("RGBA", self.frame_size, buf.getvalue(), "raw", "RGBA", 0, 1)
        else:  # the figure's own Agg canvas, drawn in place: about twice as fast as savefig
            canvas = self.fig.canvas if isinstance(self.fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(self.fig)
            canvas.draw()
            im = Image.fromarray(np.asarray(canvas.buffer_rgba()))
        self._frames.append(im.convert("RGB").quantize(colors=GIF_COLORS, method=Image.Quantize.FASTOCTREE,
                                                       dither=Image.Dither.NONE))

    def finish(self) -> None:
        self._frames[0].save(self.outfile, format="GIF", save_all=True, append_images=self._frames[1:],
                             duration=int(round(1000 / self.fps)), loop=0)


def _writer(fmt: str, fps: float) -> animation.AbstractMovieWriter:
    rate = cast(int, fps)  # matplotlib's writers take any positive number (typed int)
    if fmt == "gif":
        return _GifWriter(fps=rate)
    return animation.FFMpegWriter(fps=rate, codec="h264", extra_args=["-f", "mp4"])


@dataclass
class Scene:
    """The world coordinates of a walk and what its frames need."""

    t: np.ndarray
    step: np.ndarray
    world: np.ndarray
    origins: np.ndarray
    segments: np.ndarray
    swing: np.ndarray
    swing_foot: int
    hip: int
    slope: float
    leg: float


def walk_scene(data: WalkData) -> Scene:
    """The walk of ``data`` in world coordinates, with what a frame draws (also the HTML page's player)."""
    geo = data.geometry
    label = data.name or "the walk"
    t, pts, step = data.t, data.points, data.step
    if t.size == 0:
        raise ResultFileError(f"{label}: the result has no samples (/simulation/t is empty), so there is no walk "
                              f"to animate; the simulation ended before its first sample. Run it again (walkctl "
                              f"simulate) and animate the new file.")
    names = list(geo.get("points") or [])
    joints = list(geo.get("joints") or [])
    if pts.ndim != 3 or len(pts) != t.size or not geo.get("segments") or "swing_foot" not in names or len(joints) < 2 \
            or joints[1] not in names:
        raise ResultFileError(f"{label}: the result stores no joint positions per sample (/simulation/points) or "
                              f"no robot geometry (root attribute robot), which the animation draws; files of "
                              f"walkctl 0.1.0 lack them. Re-run the walk with this walkctl (walkctl simulate) and "
                              f"animate the new file.")
    step = np.asarray(step, dtype=int) if step.size == t.size else np.zeros(t.size, dtype=int)
    world, origins = F.world_points(pts, step, names.index("swing_foot"))
    seg = np.asarray(geo["segments"], dtype=int).reshape(-1, 2)
    swing = np.zeros(len(seg), dtype=bool)
    flags = list(geo.get("swing_segments") or [])[:len(seg)]
    swing[:len(flags)] = np.asarray(flags, dtype=bool)
    leg = float(geo.get("leg_length") or np.nanmax(np.abs(pts[..., 1])) or 1.0)
    return Scene(np.asarray(t, dtype=float), step, world, origins, seg, swing, names.index("swing_foot"),
                  names.index(joints[1]), float(geo.get("slope", 0.0)), leg)


#: margin around the robot in a frame, in leg lengths
MARGIN = 0.15


def follow_window(scene: Scene, aspect: float) -> tuple[float, float, float]:
    """The size of the window that follows the hip, so that it holds the whole robot at every sample.

    The window is centred on the hip horizontally and stands on the ground below the hip.  Its extent comes
    from the walk itself (every stored point of every sample, any table): the farthest any point gets from the
    hip horizontally, the highest above and the lowest below the ground under the hip, plus :data:`MARGIN`
    leg lengths; at least 2.8 leg lengths wide, and widened or heightened to ``aspect``.

    Returns
    -------
    (float, float, float)
        Width and height [m] of the window, and how far its bottom lies below the ground under the hip [m].
    """
    hip = scene.world[:, scene.hip][:, None, :]
    ground = -math.tan(scene.slope) * hip[..., 0]
    dx = np.abs(scene.world[..., 0] - hip[..., 0])
    dy = scene.world[..., 1] - ground
    ok = np.isfinite(dx) & np.isfinite(dy)
    reach = float(dx[ok].max()) if ok.any() else scene.leg
    top = float(dy[ok].max()) if ok.any() else scene.leg
    low = float(dy[ok].min()) if ok.any() else 0.0
    margin = MARGIN * scene.leg
    below = max(0.0, -low) + margin + 0.1 * scene.leg  # a strip of ground under the feet
    width = max(2.8 * scene.leg, 2.0 * (reach + margin))
    height = max(width / aspect, below + max(top, 0.0) + margin)
    return height * aspect, height, below


def fall_note(data: WalkData) -> str:
    """``"fell in step 3 after 2 completed steps"`` for a walk that ended early, ``""`` for a completed one: the
    words of the summary, the player, the GIF, the step table and the messages
    (:func:`walkctl.simulation.result.fall_phrase`)."""
    if data.walk_status == "completed":
        return ""
    return fall_phrase(len(data.impacts["t"]))


def clock_step(step: int, n_steps: int, fell: str) -> str:
    """The step counter of a frame: ``"step 2 of 20"``, or for a walk that fell ``"step 2; fell in step 3 after 2
    completed steps"`` (``step`` counted from 0, shown from 1)."""
    return f"step {step + 1}; {fell}" if fell else f"step {step + 1} of {n_steps}"


def _view(scene: Scene, k: int, fixed: tuple[float, float, float, float] | None, aspect: float,
          follow: tuple[float, float, float] | None = None) -> tuple[float, float, float, float]:
    """Axes limits of frame ``k``: the fixed view, or the window of :func:`follow_window` following the hip."""
    if fixed is not None:
        return fixed
    width, height, below = follow if follow is not None else follow_window(scene, aspect)
    hip = scene.world[k, scene.hip]
    bottom = -math.tan(scene.slope) * hip[0] - below
    return hip[0] - 0.5 * width, hip[0] + 0.5 * width, bottom, bottom + height


def scale_bar_length(width: float) -> float:
    """A round length [m] (1, 2 or 5 times a power of ten) near a sixth of a view ``width`` [m] wide."""
    target = max(width, 1e-9) / 6.0
    power = 10.0 ** math.floor(math.log10(target))
    return max((m * power for m in (1.0, 2.0, 5.0) if m * power <= target), default=power)


def fixed_view(scene: Scene, aspect: float) -> tuple[float, float, float, float] | None:
    """A view holding the whole walk, if it is not much wider than the follow window."""
    p = scene.world.reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    if not p.size:
        return None
    x0, x1 = float(p[:, 0].min()) - 0.2 * scene.leg, float(p[:, 0].max()) + 0.2 * scene.leg
    g = -math.tan(scene.slope) * np.array([x0, x1])
    y0 = min(float(p[:, 1].min()), float(g.min())) - 0.15 * scene.leg
    y1 = max(float(p[:, 1].max()), float(g.max())) + 0.35 * scene.leg  # every point of every sample, any table
    if x1 - x0 > 4.5 * scene.leg or y1 - y0 > 3.0 * scene.leg:
        return None
    width, height = x1 - x0, y1 - y0
    if width / height < aspect:  # widen to the frame's aspect, keep the ground low
        pad = 0.5 * (height * aspect - width)
        x0, x1 = x0 - pad, x1 + pad
    else:
        y1 = y0 + width / aspect
    return x0, x1, y0, y1


def _trace(scene: Scene, k: int) -> np.ndarray:
    """The swing foot's path over the current step and :data:`TRACE_STEPS` before it, up to sample ``k``."""
    s = scene.step[k]
    lo = np.searchsorted(scene.step, s - TRACE_STEPS, side="left")
    sel = np.arange(lo, k + 1)
    xy = scene.world[sel, scene.swing_foot].copy()
    breaks = np.flatnonzero(np.diff(scene.step[sel])) + 1  # a new swing foot after every impact
    return np.insert(xy, breaks, np.nan, axis=0) if breaks.size else xy


def animate_walk(data: WalkData, path: str | Path, fps: float = DEFAULT_FPS, every: int | None = None,
                 max_frames: int = MAX_FRAMES, dpi: float = FRAME_DPI, size: Sequence[float] = FRAME_SIZE,
                 style: str | Path | None = None, on_frame: Callable[[int, int], None] | None = None) -> Path:
    """Write the walk of ``data`` as an animation (GIF or MP4 by the suffix of ``path``).

    Parameters
    ----------
    data : WalkData
        A walk in memory (:func:`walkctl.io.files.walk.read_walk`), with its samples and the robot geometry.
    path : str or Path
        ``*.gif`` (Pillow) or ``*.mp4`` (ffmpeg, when it is on PATH).
    fps : float
        Frames per second of the file (default 25).
    every : int, optional
        Every ``every``-th recorded sample becomes a frame, instead of frames at a real-time rate.
    max_frames : int
        At most this many frames (default 600); a longer walk plays faster than real time.
    dpi, size : float, (float, float)
        Resolution [dpi] and size [in] of a frame.
    style : str or Path, optional
        A preset, matplotlib style or style file for the fonts and lines (:mod:`walkctl.report.style`).
    on_frame : callable, optional
        ``on_frame(done, total)`` after each frame (a progress display).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ConfigError
        For a suffix other than .gif and .mp4, an MP4 without ffmpeg, or options out of range.
    ResultFileError
        If the walk has no samples or no stored joint positions.
    """
    path = Path(path)
    fmt = animation_format(path)
    check_options(fmt, fps, every, max_frames)
    scene = walk_scene(data)
    plan = frame_plan(scene.t, fps, every, max_frames)
    with style_context(style):
        fig = _draw_frames(data, plan, fmt, path, dpi, size, on_frame)
    fig.clear()
    return path


class WalkFrames:
    """The figure of an animation and its artists; :meth:`show` draws one frame (the walk at one sample).

    Parameters
    ----------
    data : WalkData
    plan : FramePlan, optional
        For the playback-speed note of the clock (default: real time).
    dpi, size : float, (float, float)
        Resolution [dpi] and size [in] of a frame.

    Attributes
    ----------
    fig : Figure
    stance, swing : LineCollection
        The segments of the stance and the swing leg (and of everything on them) at the shown sample.
    feet, trace, hip : Line2D
        Stance feet so far, the swing foot's trace, the hip.
    clock : Text
        Time, step counter and playback speed.
    bar, bar_label : Line2D, Text
        The scale bar (a round length near a sixth of the view's width) and its length.
    """

    def __init__(self, data: WalkData, plan: FramePlan | None = None, dpi: float = FRAME_DPI,
                 size: Sequence[float] = FRAME_SIZE):
        self.data = data
        self.scene = scene = walk_scene(data)
        self.plan = plan
        self.fig = fig = Figure(figsize=(float(size[0]), float(size[1])), dpi=dpi)
        box = (0.1, 0.13, 0.87, 0.78)
        self.ax = ax = fig.add_axes(box)
        self.aspect = (box[2] * size[0]) / (box[3] * size[1])
        self.fixed = fixed_view(scene, self.aspect)
        self.follow = follow_window(scene, self.aspect)
        text = FRAME_TEXT_PT * FRAME_DPI / dpi  # [pt]: the same size in pixels at any dpi
        self.n_steps = int(scene.step.max()) + 1 if scene.step.size else 1
        self.fell = fall_note(data)

        p = scene.world.reshape(-1, 2)
        p = p[np.isfinite(p).all(axis=1)]
        gx = np.array([float(p[:, 0].min()) - 5 * scene.leg, float(p[:, 0].max()) + 5 * scene.leg])
        gy = -math.tan(scene.slope) * gx
        ax.plot(gx, gy, color="0.3", linewidth=1.5, zorder=1)
        ax.fill_between(gx, gy, gy.min() - 50 * scene.leg, color="0.9", linewidth=0, zorder=0)
        self.feet, = ax.plot([], [], "k^", markersize=5, zorder=4, label="stance foot of each step")
        self.trace, = ax.plot([], [], color="tab:green", linewidth=1.0, alpha=0.8, zorder=2,
                              label="swing foot trace")
        self.stance = LineCollection([], linewidths=2.4, zorder=5, capstyle="round")
        self.swing = LineCollection([], linewidths=2.4, alpha=0.5, zorder=3, capstyle="round")
        ax.add_collection(self.stance)
        ax.add_collection(self.swing)
        self.hip, = ax.plot([], [], "o", markersize=6, zorder=6)
        self.clock = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", ha="left", family="monospace",
                             fontsize=text)
        self.ending = ax.text(0.99, 0.97, "", transform=ax.transAxes, va="top", ha="right", fontsize=text,
                              color="tab:red")
        self.bar, = ax.plot([], [], color="k", linewidth=3, solid_capstyle="butt", zorder=7)
        self.bar_label = ax.text(0, 0, "", ha="center", va="bottom", fontsize=text, zorder=7)
        ax.set_aspect("equal", adjustable="datalim" if self.fixed is None else "box")
        ax.set_xlabel("x [m]", fontsize=text)
        ax.set_ylabel("y [m]", fontsize=text)
        ax.tick_params(labelsize=text)
        ax.grid(True, alpha=0.25)
        for axis in (ax.xaxis, ax.yaxis):  # few ticks: the tick labels are most of a frame's drawing time
            axis.set_major_locator(MaxNLocator(5))
        ax.legend(loc="lower right", fontsize=text, frameon=False)
        status = "" if data.status == "completed" else f" [{data.status}]"
        ax.set_title(f"{data.name or 'walk'}: {F.saturation_label(data.saturation)}{status}", fontsize=text)
        self.pace = ""
        if plan is not None and not plan.real_time:
            self.pace = f"  (every {plan.every} samples)"
        elif plan is not None and abs(plan.speed - 1.0) > 1e-9:
            self.pace = f"  ({plan.speed:.3g}x real time)"
        self._stance_idx, self._swing_idx = scene.segments[~scene.swing], scene.segments[scene.swing]

    def show(self, k: int, last: bool = False) -> None:
        """Draw the walk at sample ``k``; ``last``: the final frame, which names how a failed walk ended."""
        scene = self.scene
        s = int(scene.step[k])
        pts = scene.world[k]
        color = _STEP_COLORS[s % 2]
        self.stance.set_segments(list(pts[self._stance_idx]))
        self.swing.set_segments(list(pts[self._swing_idx]))
        self.stance.set_color(color)
        self.swing.set_color(color)
        self.hip.set_data([pts[scene.hip, 0]], [pts[scene.hip, 1]])
        self.hip.set_color(color)
        o = scene.origins[: s + 1]
        self.feet.set_data(o[:, 0], o[:, 1])
        tr = _trace(scene, int(k))
        self.trace.set_data(tr[:, 0], tr[:, 1])
        self.clock.set_text(f"t = {scene.t[k]:7.3f} s   {clock_step(s, self.n_steps, self.fell)}{self.pace}")
        ended = last and self.data.status != "completed"
        self.ending.set_text("\n".join(textwrap.wrap(f"{self.data.status}: {self.data.attrs.get('message', '')}",
                                                      52)[:3]) if ended else "")
        x0, x1, y0, y1 = _view(scene, int(k), self.fixed, self.aspect, self.follow)
        self.ax.set_xlim(x0, x1)
        self.ax.set_ylim(y0, y1)
        length = scale_bar_length(x1 - x0)  # the scale bar, lower left, above the ground's strip
        bx, by = x0 + 0.04 * (x1 - x0), y0 + 0.04 * (y1 - y0)
        self.bar.set_data([bx, bx + length], [by, by])
        self.bar_label.set_position((bx + 0.5 * length, by + 0.01 * (y1 - y0)))
        self.bar_label.set_text(f"{length:g} m")


def _draw_frames(data: WalkData, plan: FramePlan, fmt: str, path: Path, dpi: float,
                 size: Sequence[float], on_frame: Callable[[int, int], None] | None = None) -> Figure:
    frames = WalkFrames(data, plan, dpi, size)
    with atomic_path(path) as tmp:
        writer = _writer(fmt, plan.fps)
        with writer.saving(frames.fig, str(tmp), dpi):
            for n, k in enumerate(plan.indices):
                frames.show(int(k), last=n == plan.n_frames - 1)
                writer.grab_frame()
                if on_frame is not None:
                    on_frame(n + 1, plan.n_frames)
    return frames.fig
