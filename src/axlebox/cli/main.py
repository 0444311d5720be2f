"""Entry point of the ``axlebox`` command.

Each command group lives in its own module with ``register(subparsers)``; the
parser calls the chosen command's ``func(args)``.  User errors
(:class:`axlebox.errors.InputError`) print one line to stderr and exit with status 2.

Start-up: only the module of the command named on the command line is imported (the
others pull in numba, scipy and xarray, about 2 s); ``axlebox --help`` and an unknown
command import them all.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import warnings

from axlebox import __version__
from axlebox.cli.options import end_on_interrupts
from axlebox.errors import InputError, closest_name_hint

#: Each command and the module that registers it, in the order of ``--help``.
#: One line per command; a module may register several commands.
COMMANDS: dict[str, str] = {
    "params": "axlebox.cli.params_cmd",
    "citations": "axlebox.cli.params_cmd",
    "bearing-static": "axlebox.cli.bearing_cmd",
    "contact-table": "axlebox.cli.contact_cmd",
    "vehicle": "axlebox.cli.vehicle_cmd",
    "wheel": "axlebox.cli.wheel_cmd",
    "track-receptance": "axlebox.cli.track_cmd",
    "track": "axlebox.cli.track_cmd",
    "response": "axlebox.cli.response_cmd",
    "scenario": "axlebox.cli.scenario_cmd",
    "run": "axlebox.cli.run_cmd",
    "summary": "axlebox.cli.results_cmd",
    "plot": "axlebox.cli.results_cmd",
    "sweep": "axlebox.cli.sweep_cmd",
    "sweep-plot": "axlebox.cli.sweep_cmd",
    "identify": "axlebox.cli.identify_cmd",
    "compare": "axlebox.cli.identify_cmd",
    "life": "axlebox.cli.life_cmd",
    "threshold": "axlebox.cli.life_cmd",
}

#: Modules that register sub-commands, in the order they appear in ``--help``.
COMMAND_MODULES = list(dict.fromkeys(COMMANDS.values()))

EXIT_INPUT_ERROR = 2


class _Parser(argparse.ArgumentParser):
    """argparse with one-line usage errors (exit status 2, no usage dump)."""

    def error(self, message: str):
        self.exit(EXIT_INPUT_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _command_in(argv: list[str]) -> str | None:
    """The command word of ``argv`` (its first token not starting with '-'), if any."""
    for token in argv:
        if not token.startswith("-"):
            return token
        if token in ("-h", "--help", "--version"):
            return None
    return None


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; with ``argv`` naming a known command, only that command's module."""
    parser = _Parser(
        prog="axlebox",
        description="Vehicle-track coupled dynamics of high-speed trains with per-roller "
                    "axle-box bearing models.",
    )
    parser.add_argument("--version", action="version", version=f"axlebox {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    command = _command_in(argv) if argv is not None else None
    modules = [COMMANDS[command]] if command in COMMANDS else COMMAND_MODULES
    for name in modules:
        importlib.import_module(name).register(subparsers)
    return parser


#: Commands whose process ends without the interpreter's teardown once they are done
#: (their files are closed and renamed by then): freeing the ~2000 modules that numba,
#: scipy, pandas, xarray and dask bring cost 0.3-1 s of a ~5 s ``axlebox run``
#: (benchmarks/run_end_to_end.py); ``summary`` and ``plot`` likewise once they have printed
#: or saved what they make.
QUICK_EXIT_COMMANDS = ("run", "summary", "plot")

#: Commands whose process hides dask from the libraries it loads (on the process's own
#: command line): nothing they run uses dask, but xarray imports dask and dask.array for its
#: duck-array check when it makes its first Variable, whenever dask can be imported (it is
#: installed for the sweeps' clusters), and its reading of the file consults dask: dask's
#: imports 0.19 s and 0.065 s of the closing summary, of a ~4.9 s ``axlebox run``
#: (benchmarks/run_end_to_end.py); of ``axlebox summary`` of the default's file, 1.3-1.9 s,
#: dask.array is 0.13 s.  xarray then works as without dask installed.
NO_DASK_COMMANDS = ("run", "summary", "plot")


def main(argv: list[str] | None = None) -> int:
    """Run the command of ``argv`` (default: this process's command line); returns the
    exit status.  On the process's own command line (``argv`` None) a command of
    :data:`QUICK_EXIT_COMMANDS` ends the process itself (:func:`_quick_exit`), and one of
    :data:`NO_DASK_COMMANDS` runs with dask hidden (:func:`_hide_dask`)."""
    if argv is None and _command_in(sys.argv[1:]) in NO_DASK_COMMANDS:
        _hide_dask()
    status, command = _main(argv)
    if argv is None and command in QUICK_EXIT_COMMANDS:
        _quick_exit(status)
    return status


def _hide_dask() -> None:
    """Make ``import dask`` fail in this process, as if dask were not installed (a None in
    ``sys.modules`` stops the import; ``importlib.util.find_spec`` then finds nothing, so
    xarray's checks for dask arrays answer no without importing it).  Only before xarray
    and dask are imported: xarray remembers at its import whether dask can be imported
    (``module_available`` is cached), and a process that has dask keeps it."""
    if "dask" not in sys.modules and "xarray" not in sys.modules:
        sys.modules["dask"] = None


def _quick_exit(status: int) -> None:
    """End the process now with ``status``: flush stdout and stderr, run the exit
    handlers (``atexit``: multiprocessing, logging, coverage), then ``os._exit``, which
    skips only the teardown of the interpreter's modules and objects."""
    import atexit
    import os

    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # the command is done: a late kill just ends it
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # closed, or a reader that stopped (head)
            pass
    atexit._run_exitfuncs()
    os._exit(status)


def _main(argv: list[str] | None) -> tuple[int, str | None]:
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_in(argv)
    if command is not None and command not in COMMANDS:
        print(f"axlebox: error: unknown command '{command}'{closest_name_hint(command, COMMANDS)}; "
              f"commands: {', '.join(COMMANDS)} (see axlebox --help)", file=sys.stderr)
        return EXIT_INPUT_ERROR, None
    parser = build_parser(argv)
    args = parser.parse_args(argv)
    end_on_interrupts()
    warnings.formatwarning = _one_line_warning
    try:
        return args.func(args) or 0, args.command
    except InputError as exc:
        print(f"axlebox {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR, args.command
    except BrokenPipeError:  # output piped into a program that stopped reading (head)
        sys.stderr.close()
        return 0, args.command
    except KeyboardInterrupt:
        print(f"axlebox {args.command}: interrupted", file=sys.stderr)
        return 130, args.command


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    """Warnings (e.g. an unconverged track window margin) as one line, no source line."""
    return f"axlebox: warning: {message}\n"


if __name__ == "__main__":
    sys.exit(main())
