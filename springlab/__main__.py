"""Start SpringLab: ``springlab`` or ``python -m springlab`` (arguments: see ``springlab --help``)."""

from __future__ import annotations

import logging
import os
import sys

logger = logging.getLogger("springlab")


def _display_available() -> bool:
    if sys.platform != "linux" or os.environ.get("QT_QPA_PLATFORM"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _guard_once_qt_runs(exc_type, exc, tb) -> None:
    """sys.excepthook for real users: once a QApplication exists, an error in a slot is logged and
    shown once (``springlab.app.shell.error_guard``) and the session goes on; before that, the usual printout.

    Imports the guard (and Qt) only when an error happens, so ``--help`` and friends stay Qt-free.
    """
    widgets = sys.modules.get("PySide6.QtWidgets")
    if widgets is None or widgets.QApplication.instance() is None:
        sys.__excepthook__(exc_type, exc, tb)
        return
    from springlab.app.shell.error_guard import install_error_guard, stop_application

    if issubclass(exc_type, (KeyboardInterrupt, SystemExit)):  # Ctrl-C in a slot: quit, do not carry on
        stop_application(exc_type, exc, tb)
        return
    install_error_guard().handle(exc_type, exc, tb)  # the guard is sys.excepthook from now on


def use_writable_numba_cache() -> bool:
    """Point numba at a writable cache folder when none of its own is writable; False when there is none.

    The entry point's process policy, set before numba is imported: numba
    raises when a ``cache=True`` kernel cannot be cached anywhere, so a
    read-only install on a machine whose home is read-only too would not
    start. The library itself never sets it (:mod:`springlab.jit_cache`).
    """
    from springlab import jit_cache

    choice = jit_cache.choose()
    if choice.needs_setting:
        os.environ["NUMBA_CACHE_DIR"] = choice.path
        logger.warning("SpringLab: no writable cache for compiled kernels (%s); caching them in %s instead.",
                       choice.reason, choice.path)
    elif choice.path is None:
        print(f"springlab: no folder can hold the compiled kernels ({choice.reason}); "
              "set NUMBA_CACHE_DIR to a writable folder and start again", file=sys.stderr)
        return False
    elif choice.reason:  # the user's NUMBA_CACHE_DIR is unusable: numba quietly skips it, so say so
        logger.warning("SpringLab: %s; numba caches compiled kernels in %s instead.", choice.reason, choice.path)
    return True


def main(argv: list[str] | None = None) -> int:
    """Run the command line (``springlab.cli``): the app, a preset, a session, or a headless export.

    ``argv`` are the arguments after the program name (default ``sys.argv[1:]``).
    Without ``argv`` a start of the window first starts the process again with
    malloc as Python's object allocator (``process_policy.object_allocator``).
    With no display on Linux the app prints one line about QT_QPA_PLATFORM
    instead of letting Qt abort.
    """
    arguments = sys.argv[1:] if argv is None else argv
    if argv is None:  # the process's own command, not a call from a program or a test
        from springlab.process_policy import object_allocator

        if object_allocator.opens_a_window(arguments):
            object_allocator.restart_with_malloc()  # returns only when the process is not started again
    previous_hook = sys.excepthook
    sys.excepthook = _guard_once_qt_runs
    from springlab import interrupt

    interrupt.install_for_commands()
    try:
        if "numba" not in sys.modules and not use_writable_numba_cache():
            return 2
        if arguments[:1] == ["--prepare"]:
            from springlab.prepare import main as prepare_main

            status = prepare_main(arguments[1:])
        else:
            from springlab.cli import main as cli_main

            status = cli_main(arguments, display_available=_display_available)
        sys.stdout.flush()  # here, where a closed pipe is caught below, not at exit
        if interrupt.interrupted() and status == 0:  # a signal arrived as the command finished
            raise KeyboardInterrupt
        interrupt.exit_now_if_interrupted(status)  # Ctrl-C stopped the command: no slow teardown
        return status
    except KeyboardInterrupt:  # Ctrl-C before the application's own handler was installed
        print("springlab: interrupted", file=sys.stderr)
        interrupt.exit_now_if_interrupted(130)  # no teardown of what the interrupt left half-built
        return 130
    except BrokenPipeError:  # the reader went away (springlab --list-presets | head -1): nothing left to say
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that flushing stdout at exit does not raise again
        return 0
    except Exception:
        if interrupt.interrupted():  # Ctrl-C in C code that made it an error of its own (a module's import)
            print("springlab: interrupted", file=sys.stderr)
            interrupt.exit_now_if_interrupted(130)
        raise
    finally:
        sys.excepthook = previous_hook


if __name__ == "__main__":
    sys.exit(main())
