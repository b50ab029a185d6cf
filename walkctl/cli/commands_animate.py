"""``walkctl animate RESULT.h5 [-o walk.gif|walk.mp4] [--fps N] [--every K]``: the walk as an animation.

Registered by :func:`walkctl.cli.main._register_command_modules` through :func:`register`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

#: result kinds that hold a walk
WALK_KINDS = ("walk", "poincare")


def animate_file(result: Path, output: Optional[Path] = None, fps: float | None = None, every: Optional[int] = None,
                 max_frames: Optional[int] = None, style: Optional[str] = None) -> tuple[Path, str]:
    """Animate the walk of a result file; returns the written file and a description of its frames.

    Raises
    ------
    ConfigError
        For a bad output (the result itself, a folder, a device or FIFO, an unwritable place: before any
        frame is drawn), an MP4 without ffmpeg, options out of range or an unknown style.
    ResultFileError
        If ``result`` is missing, not a walk, or has no samples or stored joint positions.
    """
    from ..exceptions import ResultFileError
    from ..io.files.schema import file_kind
    from ..io.files.walk import read_walk
    from ..report import animation as A
    from ..report.style import check_style

    out = output if output is not None else result.with_suffix(".gif")
    fmt = A.animation_format(out)
    rate = A.DEFAULT_FPS if fps is None else fps
    frames = A.MAX_FRAMES if max_frames is None else max_frames
    A.check_options(fmt, rate, every, frames)
    check_style(style)
    if not result.is_file():
        raise ResultFileError(f"{result}: no such result file. Run 'walkctl simulate' first.")
    from ..io.outputs import check_output

    check_output(out, inputs=(result,), what="animation")  # never the result, a folder or a device; writable
    kind = file_kind(result)
    if kind not in WALK_KINDS:
        raise ResultFileError(f"{result}: a {kind} file, which holds no walk; walkctl animate draws the walk of a "
                              f"file written by 'walkctl simulate' or 'walkctl poincare'.")
    from .display import progress

    data = read_walk(result)
    A.walk_scene(data)  # a walk without samples or positions is refused here, before the frames are planned
    plan = A.frame_plan(data.t, rate, every, frames)
    with progress(f"animating {out.name}", plan.n_frames, "frames") as bar:
        A.animate_walk(data, out, fps=rate, every=every, max_frames=frames, style=style,
                       on_frame=lambda done, total: bar.set(done))
    return out, plan.describe()


def register(app: typer.Typer) -> None:
    """Add ``walkctl animate`` to ``app``."""
    from .common import handled

    @app.command()
    @handled
    def animate(
        result: Path = typer.Argument(..., help="Result file of a walk (walkctl simulate or walkctl poincare)."),
        output: Optional[Path] = typer.Option(None, "--output", "-o", help="walk.gif (Pillow) or walk.mp4 "
                                              "(needs ffmpeg); default: the result's name with .gif."),
        fps: Optional[float] = typer.Option(None, "--fps", help="Frames per second (default 25; GIF 1-50, MP4 "
                                            "1-120). Frames follow the walk's clock in real time."),
        every: Optional[int] = typer.Option(None, "--every", help="Every K-th recorded sample becomes a frame, "
                                            "instead of frames at a real-time rate."),
        max_frames: Optional[int] = typer.Option(None, "--max-frames", help="At most this many frames (default "
                                                 "600); a longer walk plays faster than real time."),
        style: Optional[str] = typer.Option(None, "--style", help="Fonts and lines: journal-column, journal-page, "
                                            "a matplotlib style or a style file."),
    ) -> None:
        """Write the walk of a result file as an animated GIF or MP4: the stick figure of every joint, the ground
        and its slope, the swing foot's trace, the time and the step counter."""
        path, frames = animate_file(result, output, fps, every, max_frames, style)
        typer.echo(f"wrote {path} ({frames})")
