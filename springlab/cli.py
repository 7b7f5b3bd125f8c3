"""The ``springlab`` command line: open the app on a session or preset, list presets, export headless.

    springlab [SESSION]                 open the app (on a session file if given)
    springlab --preset resonance        open the app on a preset (names are case-insensitive)
    springlab --list-presets            print the presets and exit
    springlab export --preset resonance --png fig.png --size 1600x900 --csv data.csv
    springlab export --preset pendulum --animation film.mp4 --size 1280x720 --fps 30 --with-plots

Parsing, ``--help``, ``--version`` and ``--list-presets`` import no Qt and need
no display. Bad arguments print the usage and exit with status 2; a session
file that cannot be used prints one line naming the problem and exits with 2,
except with ``--desktop`` (how the desktop entry starts the app, where nobody
reads a terminal): the window then opens on the last session and says why the
file was not opened.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

import springlab
from springlab.cli_export import USAGE_ERROR, build_export_parser, parse_duration, parse_fps, parse_size, run_export

__all__ = ["main", "start_window", "build_parser", "build_export_parser", "parse_size", "parse_fps", "parse_duration",
           "NO_DISPLAY_MESSAGE"]

NO_DISPLAY_MESSAGE = ("springlab: no display found (DISPLAY and WAYLAND_DISPLAY are unset). "
                      "Run it on a desktop, or set QT_QPA_PLATFORM=offscreen for headless use.")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="springlab",
        description="SpringLab: explore spring-mass vibrations, resonance and the phase plane.",
        epilog="Headless figures: springlab export (--preset NAME | --session FILE) --png OUT.png "
               "[--size 1600x900] [--csv OUT.csv] [--animation OUT.mp4]; see 'springlab export --help'. "
               "Fit the model to a recorded motion: springlab fit DATA.csv; see 'springlab fit --help'.",
    )
    parser.add_argument("session", nargs="?", metavar="SESSION",
                        help="a session file (*.springlab.json) to open")
    parser.add_argument("--preset", metavar="NAME",
                        help="open on a preset, e.g. resonance (case-insensitive; see --list-presets)")
    parser.add_argument("--list-presets", action="store_true", help="print the presets and exit")
    parser.add_argument("--desktop", action="store_true",
                        help="started from the desktop: a session file that cannot be opened is reported in the "
                             "window, which opens on the last session, instead of on the terminal with status 2")
    parser.add_argument("--version", action="version", version=f"springlab {springlab.__version__}")
    # Handled by springlab.__main__ before anything imports numba; listed here for --help.
    parser.add_argument("--prepare", action="store_true",
                        help="compile the numerical kernels once, so that no start waits for it, and exit")
    return parser


def _print_presets() -> int:
    from springlab.app.state.presets import PRESETS

    width = max(len(p.name) for p in PRESETS)
    for preset in PRESETS:
        print(f"{preset.name:<{width}}  {preset.description}")
    return 0


def _find_preset(parser: argparse.ArgumentParser, name: str):
    from springlab.app.state.presets import find_preset

    try:
        return find_preset(name)
    except ValueError as error:
        parser.error(str(error))  # exits with status 2 after the usage
        raise  # pragma: no cover


def _load_session(path: str):
    """The validated session at ``path``, or ``None`` after printing one line about why not."""
    from springlab.app.files.session_file import load
    from springlab.regular_files import NotRegularFileError
    from springlab.session import SessionError

    try:
        return load(path)
    except SessionError as error:
        print(f"springlab: {path}: {error}", file=sys.stderr)
    except NotRegularFileError as error:
        print(f"springlab: {error}", file=sys.stderr)
    except OSError as error:
        print(f"springlab: {path}: cannot read it: {error.strerror or error}", file=sys.stderr)
    return None


def _import_the_model_before_qt() -> None:
    """numpy and the model, before PySide6 is imported.

    From its import on, PySide6 reads the source of every module imported after it (with
    inspect.getsource, looking for its opt-in ``__feature__`` switches); numpy is a good part
    of the start's modules, and so are numba and llvmlite, which the model's kernels import.
    """
    import springlab.model  # noqa: F401


def _application():
    """The ``QApplication``, named and iconed as the desktop app.

    Exits with status 1 after naming the missing libraries (and their Debian
    packages) when Qt's X11 platform plugin cannot load, where Qt would abort.
    """
    from springlab import qt_platform

    if not qt_platform.check():
        raise SystemExit(1)
    _import_the_model_before_qt()
    from springlab.process_policy.huge_pages import keep_arrays_off_huge_pages

    keep_arrays_off_huge_pages()  # this process's policy: freed heap stays freed (no huge pages refilled)
    from springlab.process_policy.malloc_thresholds import fix_malloc_thresholds

    fix_malloc_thresholds()  # and large arrays in mappings of their own, worker heaps trimmed
    from springlab.process_policy.malloc_arenas import one_malloc_arena

    one_malloc_arena()  # and the worker threads' freed memory in the heap that malloc_trim returns
    from PySide6.QtGui import QGuiApplication
    from PySide6.QtWidgets import QApplication

    from springlab.pg_setup import configure_pyqtgraph

    configure_pyqtgraph()
    app = QApplication.instance() or QApplication([sys.argv[0] if sys.argv and sys.argv[0] else "springlab"])
    app.setApplicationName("SpringLab")
    app.setOrganizationName("SpringLab")
    app.setApplicationVersion(springlab.__version__)
    QGuiApplication.setDesktopFileName("springlab")
    from springlab.app.drawing.icon import app_icon

    app.setWindowIcon(app_icon())
    from springlab.process_policy.gui_thread_gc import collect_in_gui_thread

    collect_in_gui_thread()  # this process's policy: no worker thread ever destroys a Qt object caught in a cycle
    return app


def _run_app(session_path: str | None, preset, *, refused: bool = False) -> int:
    app = _application()
    from springlab import interrupt
    from springlab.app import MainWindow

    window = MainWindow(paint_first=True)  # shown before the first simulation; the curves follow at once
    from springlab.process_policy.idle_memory import release_when_idle

    release_when_idle(window)  # this process's policy: freed heap goes back to the system between bursts
    watch = interrupt.install(lambda number: _quit_on_signal(app, number))
    try:
        start_window(window, session_path, preset, refused=refused)
        return app.exec()
    finally:
        watch.uninstall()
        from springlab.app.shell.features.first_start import stop_loading

        stop_loading()  # the process never exits inside the loading of compiled code


def start_window(window, session_path: str | None, preset, *, refused: bool = False) -> None:
    """Start ``window``'s sessions on ``session_path``, ``preset`` or the last session, and show it.

    A session file already ``refused`` (started from the desktop) is opened
    once the window is on screen, so the window itself says why not, over the
    last session, which stays as it was.
    """
    from PySide6.QtCore import QTimer

    sessions = window.sessions
    sessions.start(restore_last=(session_path is None or refused) and preset is None)
    if session_path is not None and not refused:
        sessions.open_path(session_path, confirmed=False)
    elif preset is not None and sessions.maybe_discard():
        window.apply_preset(preset)
    window.show()
    if session_path is not None and refused:
        QTimer.singleShot(0, window, lambda: sessions.open_path(session_path, confirmed=False))


def _quit_on_signal(app, number: int) -> None:
    """Ctrl-C or SIGTERM: unsaved work goes to each window's recovery file, then the app quits.

    No unsaved-changes question: whoever sent the signal is not at the window. The next
    start offers the work back.
    """
    from PySide6.QtWidgets import QApplication

    for widget in QApplication.topLevelWidgets():
        sessions = getattr(widget, "sessions", None)
        if sessions is not None and getattr(sessions, "started", False):
            sessions.autosave_now()
    app.exit(128 + number)


def main(argv: Sequence[str] | None = None, *, display_available: Callable[[], bool] = lambda: True) -> int:
    """Run the command line; returns the exit status (argparse exits with 2 on bad arguments)."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if args_list[:1] == ["fit"]:
        from springlab.cli_fit import main as fit_main

        return fit_main(args_list[1:])
    if args_list[:1] == ["export"]:
        return run_export(args_list[1:])
    parser = build_parser()
    args = parser.parse_args(args_list)
    if args.prepare:
        from springlab.prepare import main as prepare_main

        return prepare_main()
    if args.list_presets:
        if args.session is not None or args.preset is not None:
            parser.error("--list-presets takes no session or preset")
        return _print_presets()
    if args.session is not None and args.preset is not None:
        parser.error("give a session file or --preset, not both")
    preset = _find_preset(parser, args.preset) if args.preset is not None else None
    refused = args.session is not None and _load_session(args.session) is None
    if refused and not args.desktop:
        return USAGE_ERROR
    if not display_available():
        print(NO_DISPLAY_MESSAGE, file=sys.stderr)
        return USAGE_ERROR
    return _run_app(args.session, preset, refused=refused)
