"""``springlab export``: render a preset or a session headless to PNG, SVG, CSV and a recording.

    springlab export --preset resonance --png fig.png --size 1600x900 --csv data.csv
    springlab export --preset pendulum --animation film.mp4 --size 1280x720 --fps 30 --with-plots

The outputs are checked before any window is made (names, sizes, that none
overwrites the session or another output); each file is written whole or not
at all, and Ctrl-C stops the export within a second, leaving no temporary file.
"""

from __future__ import annotations

import argparse
import os
import re
import sys

__all__ = ["build_export_parser", "run_export", "parse_size", "parse_fps", "parse_duration", "USAGE_ERROR",
           "DEFAULT_SIZE", "DEFAULT_VIDEO_SIZE", "DEFAULT_FPS", "MAX_SIDE"]

USAGE_ERROR = 2
DEFAULT_SIZE = (1600, 900)
DEFAULT_VIDEO_SIZE = (1280, 720)
DEFAULT_FPS = 30
MAX_SIDE = 16384


def parse_size(text: str) -> tuple[int, int]:
    """``"1600x900"`` (or ``1600×900``) as (width, height) in pixels; ``ArgumentTypeError`` otherwise."""
    match = re.fullmatch(r"\s*(\d{1,6})\s*[x×X*]\s*(\d{1,6})\s*", text)
    if not match:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT in pixels, e.g. 1920x1080; got {text!r}")
    width, height = int(match[1]), int(match[2])
    if not (16 <= width <= MAX_SIDE and 16 <= height <= MAX_SIDE):
        raise argparse.ArgumentTypeError(f"width and height must be 16 to {MAX_SIDE} pixels; got {width}x{height}")
    return width, height


def parse_fps(text: str) -> int:
    """A frame rate: a whole number of frames per second, 1 to 60."""
    try:
        fps = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"the frame rate must be a whole number, e.g. 30; got {text!r}") from None
    if not 1 <= fps <= 60:
        raise argparse.ArgumentTypeError(f"the frame rate must be 1 to 60 frames per second; got {fps}")
    return fps


def parse_duration(text: str) -> float:
    """A recording's length in seconds: a finite number above 0."""
    try:
        seconds = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"the duration must be a number of seconds, e.g. 10; got {text!r}") from None
    if not (seconds > 0 and seconds != float("inf")):
        raise argparse.ArgumentTypeError(f"the duration must be more than 0 seconds; got {text}")
    return seconds


def build_export_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="springlab export",
        description="Render a preset or session headless (no window is shown) to a PNG or SVG image, "
                    "a CSV of the trajectories and/or a recording of the animation (MP4 or GIF).",
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--preset", metavar="NAME", help="a preset, e.g. resonance (case-insensitive)")
    source.add_argument("--session", metavar="FILE", help="a session file (*.springlab.json)")
    parser.add_argument("--png", metavar="OUT.png", help="write a PNG image here")
    parser.add_argument("--svg", metavar="OUT.svg", help="write an SVG image here")
    parser.add_argument("--size", type=parse_size, default=None, metavar="WxH",
                        help=f"PNG and video size in pixels (default {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]} for a PNG, "
                             f"{DEFAULT_VIDEO_SIZE[0]}x{DEFAULT_VIDEO_SIZE[1]} for a video; 1920x1080 for slides)")
    parser.add_argument("--plot", choices=("window", "time", "phase"), default="window",
                        help="what to draw: the whole window (default), the x(t) plot or the phase plane")
    parser.add_argument("--csv", metavar="OUT.csv", help="write t, x, v of every trajectory here")
    parser.add_argument("--animation", metavar="OUT.mp4",
                        help="record the animation here: an MP4 video (.mp4) or an animated GIF (.gif)")
    parser.add_argument("--fps", type=parse_fps, default=DEFAULT_FPS, metavar="N",
                        help=f"frames per second of the recording, 1 to 60 (default {DEFAULT_FPS})")
    parser.add_argument("--duration", type=parse_duration, default=None, metavar="SECONDS",
                        help="seconds of motion to record from t = 0, in real time (default: the whole run, T)")
    parser.add_argument("--with-plots", action="store_true",
                        help="record x(t) and the phase plane with the time cursor beside the animation")
    return parser


def _quiet_offscreen_notices() -> None:
    """Drop the offscreen platform's notice about docks (not a problem) so a script sees only real messages."""
    from PySide6.QtCore import qInstallMessageHandler

    def handler(_mode, _context, message: str) -> None:
        if "propagateSizeHints" not in message:
            print(message, file=sys.stderr)

    qInstallMessageHandler(handler)


def _targets_writable(args: argparse.Namespace) -> bool:
    """False, after one line per problem, if an output names a folder, a pipe or a device."""
    from springlab.regular_files import NotRegularFileError, check_target

    fine = True
    for path in (args.png, args.svg, args.csv, args.animation):
        if not path:
            continue
        try:
            check_target(path)
        except NotRegularFileError as error:
            print(f"springlab: {error}", file=sys.stderr)
            fine = False
        except OSError:  # not readable here: the write itself says why
            pass
    return fine


def _outputs_apart(args: argparse.Namespace) -> bool:
    """False, after one line, if an output would overwrite the session read or another output."""
    outputs = [(option, path) for option, path in (("--png", args.png), ("--svg", args.svg), ("--csv", args.csv),
                                                   ("--animation", args.animation)) if path]
    seen: dict[str, str] = {}
    if args.session:
        seen[os.path.realpath(args.session)] = "--session"
    for option, path in outputs:
        real = os.path.realpath(path)
        same = seen.get(real)
        if same is None and args.session:
            try:
                same = "--session" if os.path.samefile(path, args.session) else None  # a hard link, say
            except (OSError, ValueError):
                same = None
        if same is not None:
            what = "the session being exported" if same == "--session" else f"the file {same} writes"
            print(f"springlab: {option} {path} is {what}: give another file name", file=sys.stderr)
            return False
        seen[real] = option
    return True


def _check_recording(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    """The recording's file name, size and rate, checked before any window is made (its length needs the run)."""
    if not args.animation:
        for option, given in (("--fps", args.fps != DEFAULT_FPS), ("--duration", args.duration is not None),
                              ("--with-plots", args.with_plots)):
            if given:
                parser.error(f"{option} is for a recording: give --animation OUT.mp4 or OUT.gif")
        return
    from springlab.app.files.video_file import video_settings

    try:
        video_settings(args.animation, args.size or DEFAULT_VIDEO_SIZE, args.fps, 1.0)
    except ValueError as error:
        parser.error(str(error))


def _record(window, args: argparse.Namespace, jobs: list) -> str:
    """Record the window's animation as asked; returns the path, or raises ``ValueError``/``OSError``.

    The job is put in ``jobs`` while it runs, so that Ctrl-C can cancel it.
    """
    from springlab.app.views.record_dialog import RecordRequest

    duration = args.duration if args.duration is not None else window.state.run.t_end
    kind = args.animation.rsplit(".", 1)[-1].lower()
    request = RecordRequest(kind, args.size or DEFAULT_VIDEO_SIZE, args.fps, duration, args.with_plots)
    job = window.exports.start_recording(request, args.animation)
    jobs.append(job)
    if job.wait() != "finished":
        raise OSError(0, job.reason or "the recording stopped", args.animation)
    return args.animation


def _run_export(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    if not (args.png or args.svg or args.csv or args.animation):
        parser.error("nothing to write: give --png OUT.png, --svg OUT.svg, --csv OUT.csv or --animation OUT.mp4")
    _check_recording(parser, args)
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    if not _outputs_apart(args) or not _targets_writable(args):
        return USAGE_ERROR
    # "is not None": an empty name (--preset "") is a name to refuse, not a missing option.
    from springlab.cli import _application, _find_preset, _load_session

    preset = _find_preset(parser, args.preset) if args.preset is not None else None
    session = _load_session(args.session) if args.session is not None else None
    if args.session is not None and session is None:
        return USAGE_ERROR
    _quiet_offscreen_notices()
    app = _application()
    from springlab import interrupt

    jobs: list = []  # the recording under way, for Ctrl-C to cancel
    watch = interrupt.install(lambda _number: _interrupt(jobs))
    try:
        status = _export_outputs(args, app, preset, session, jobs)
    finally:
        watch.uninstall()
    return status


def _interrupt(jobs: list) -> None:
    """Ctrl-C in the main thread: a recording under way is cancelled (it removes its file).

    Other work (painting a large image in tiles, between outputs) stops at its next
    ``interrupt.stop_if_interrupted`` with a ``KeyboardInterrupt``.
    """
    for job in jobs:
        job.cancel()


def _stopped() -> bool:
    """Whether Ctrl-C (or SIGTERM) asked the export to stop."""
    from springlab import interrupt

    return bool(interrupt.interrupted())


def _stop_status(written: list[str]) -> int:
    """Say what an interrupted export left (only whole files) and return 128 + the signal's number."""
    from springlab import interrupt

    kept = f" (written before it: {', '.join(written)})" if written else ""
    print(f"springlab: interrupted; no file was half-written{kept}", file=sys.stderr)
    return 128 + interrupt.interrupted()


def _export_outputs(args: argparse.Namespace, app, preset, session, jobs: list) -> int:
    """Make the hidden window, then write each output asked for; stops at Ctrl-C with no file half-written."""
    from PySide6.QtCore import Qt

    from springlab.app import MainWindow
    from springlab.app.files import export, session_file

    window = MainWindow()
    window.setAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen, True)
    if preset is not None:
        # Straight to the state, not window.apply_preset: that may compile a law in the
        # background and switch later, after the picture was taken.
        window.state.apply_preset(preset)
        window.reset_view()
    else:
        session_file.apply(window, session)
    window.show()
    app.processEvents()
    window.redraw()
    app.processEvents()
    target = {"window": window, "time": window.time_plot, "phase": window.phase_plot}[args.plot]
    written = []
    try:
        for path, size in ((args.png, args.size or DEFAULT_SIZE), (args.svg, None)):
            if path and not _stopped():
                export.save_image(target, path, size)
                written.append(path)
        if args.csv and not _stopped():
            export.save_csv(window, args.csv)
            written.append(args.csv)
        if args.animation and not _stopped():
            try:
                written.append(_record(window, args, jobs))
            except ValueError as error:  # what was asked cannot be recorded (e.g. longer than the run)
                print(f"springlab: cannot record {args.animation}: {error}", file=sys.stderr)
                return USAGE_ERROR
    except KeyboardInterrupt:  # stop_if_interrupted: an unfinished file's temporary was removed on the way out
        return _stop_status(written)
    except (OSError, ValueError) as error:
        if _stopped():  # the recording was cancelled by the interrupt
            return _stop_status(written)
        reason = error.strerror if isinstance(error, OSError) and error.strerror else str(error)
        print(f"springlab: cannot write {getattr(error, 'filename', None) or 'the output'}: {reason}",
              file=sys.stderr)
        return 1
    finally:
        window.close()
    if _stopped():
        return _stop_status(written)
    print("springlab: wrote " + ", ".join(written))
    return 0


def run_export(arguments: list[str]) -> int:
    """``springlab export ARGUMENTS``: the exit status (2 for a usage error or a refused input)."""
    parser = build_export_parser()
    return _run_export(parser, parser.parse_args(arguments))
