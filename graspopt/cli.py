"""The ``graspopt`` command. The only place in graspopt that prints.

Sub-commands live in :mod:`graspopt.commands`, one module each, discovered at start-up:
a module defines ``register(subparsers)`` and sets ``func=handler`` on its parser, where
``handler(args) -> int`` returns the exit code.

Exit codes: 0 success; 1 the task could not be done (infeasible, no CP before the stroke
limit, safety stop, no planner) or the environment failed (unreachable scheduler or driver,
unwritable output); 2 bad input (the message names the file, key, row or flag).

:func:`main` is the one error boundary: every exception ends as one line on stderr (see :func:`_failure`),
never a traceback; ``GRASPOPT_DEBUG=1`` prints the traceback too. Library warnings and log records go to
the ``logging`` tree, which prints nothing unless ``-v`` is given.
"""

from __future__ import annotations

import argparse
import atexit
import gc
import importlib
import logging
import os
import pkgutil
import sys
import traceback
import warnings
from collections.abc import Sequence

from graspopt import __version__
from graspopt.errors import GraspOptError, InvalidInput

# The CLI's linear algebra is tiny (tens of rows): OpenBLAS's thread pool only costs start-up (measured
# ~90 ms of `graspopt plan` on 2 busy cores, in its first solve). Set before NumPy is imported (the
# commands import it); an explicit setting of the user wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__all__ = ["main", "build_parser"]


def _columns() -> int:
    """The terminal's width, as ``shutil.get_terminal_size().columns`` gives it (``COLUMNS``, else the terminal
    of ``sys.__stdout__``, else 80), without importing :mod:`shutil` (and zlib, bz2 and lzma with it: about 3 ms
    of every command's start-up, for a width read once per parser)."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns > 0:
        return columns
    try:
        return os.get_terminal_size(sys.__stdout__.fileno()).columns or 80
    except (AttributeError, ValueError, OSError):
        return 80


class _Formatter(argparse.HelpFormatter):
    """argparse's formatter at the terminal's width (:func:`_columns`: argparse's default would import shutil)."""

    def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24, width: int | None = None):
        super().__init__(prog, indent_increment, max_help_position, _columns() - 2 if width is None else width)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # argparse exits 2 on bad usage: same as bad input, one line
        self.exit(2, f"{self.prog}: error: {_one_line(message)} (see {self.prog} --help)\n")


#: the longest message line (a 100 000-character value in a file must not flood the terminal)
MAX_LINE = 600


def _one_line(msg: object) -> str:
    text = " ".join(str(msg).split()) or "(no message)"
    return text if len(text) <= MAX_LINE else f"{text[: MAX_LINE - 60]} ... ({len(text)} characters)"


#: GraspOptError subclasses → the words the message starts with (not class names)
_LABELS = {
    "Infeasible": "infeasible",
    "SolverFailed": "solver failed",
    "NoPlanner": "no planner",
    "SafetyStop": "safety stop",
    "DriverError": "driver error",
    "OutputError": "cannot write",
    "Unreachable": "unreachable",
}


def _failure(e: BaseException) -> tuple[int, str]:
    """Exit code and the one line for an exception that reached the CLI.

    Bad input exits 2: :class:`InvalidInput`, and what only bad input raises this far (values too large or
    nested too deeply for the parsers, undecodable text, a missing input path). A task that cannot be done or
    a failing environment exits 1: every other :class:`GraspOptError`, an unreachable service, an unwritable
    output, anything else (an internal error: the line says so and how to see the traceback)."""
    if isinstance(e, InvalidInput):
        return 2, f"graspopt: error: {_one_line(e)}"
    if isinstance(e, GraspOptError):
        label = next((v for k, v in _LABELS.items() if any(c.__name__ == k for c in type(e).__mro__)), "error")
        return e.exit_code, f"graspopt: {label}: {_one_line(e)}"
    if isinstance(e, RecursionError):
        return 2, "graspopt: error: input nested too deeply (arrays or tables inside each other)"
    if isinstance(e, UnicodeError):
        return 2, f"graspopt: error: input is not UTF-8 text ({_one_line(e)})"
    if isinstance(e, OverflowError):
        return 2, f"graspopt: error: a number is out of range ({_one_line(e)})"
    if isinstance(e, ConnectionError | TimeoutError):
        return 1, f"graspopt: error: cannot reach the service: {_one_line(e)}"
    if isinstance(e, FileNotFoundError | IsADirectoryError | NotADirectoryError) and e.filename:
        return 2, f"graspopt: error: {e.filename}: {e.strerror or _one_line(e)}"
    if isinstance(e, OSError):
        where = f"{e.filename}: " if e.filename else ""
        return 1, f"graspopt: error: {where}{e.strerror or _one_line(e)}"
    if isinstance(e, MemoryError):
        return 1, "graspopt: error: out of memory"
    if isinstance(e, ValueError):  # what escapes this far is a value from the user (e.g. a NUL in a path)
        return 2, f"graspopt: error: invalid value ({_one_line(e)})"
    return 1, (f"graspopt: internal error: {type(e).__name__}: {_one_line(e)} (GRASPOPT_DEBUG=1 shows the traceback)")


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The whole parser (every command module imported and registered), or with ``only`` the parser of
    the one command module of that name (start-up: ``graspopt plan`` imports only what ``plan`` needs)."""
    parser = _Parser(prog="graspopt", description="Plan and execute grasps for soft grippers.")
    parser.add_argument("--version", action="version", version=f"graspopt {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log to stderr (-vv for debug)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    import graspopt.commands as pkg

    for mod in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if mod.name.startswith("_") or (only is not None and mod.name != only):
            continue
        module = importlib.import_module(f"{pkg.__name__}.{mod.name}")
        module.register(sub)
    return parser


def _debug() -> bool:
    return os.environ.get("GRASPOPT_DEBUG", "").strip().lower() not in ("", "0", "false", "no")


class _Quiet(logging.Handler):
    """Without ``-v``: swallow log records and warnings (the CLI prints the one line that matters)."""

    def emit(self, record: logging.LogRecord) -> None:
        return None


_QUIET = _Quiet()
_LOUD: logging.Handler | None = None


def _setup_logging(verbose: int) -> None:
    """``-v``: INFO (``-vv`` DEBUG) records on stderr; else none (no last-resort printing of pymodbus's or the
    library's records, nor of warnings, which are routed into logging)."""
    global _LOUD
    root = logging.getLogger()
    logging.captureWarnings(True)  # RuntimeWarning & co. become log records, not stray stderr lines
    for h in (_QUIET, _LOUD):
        if h is not None and h in root.handlers:
            root.removeHandler(h)
    if verbose:
        _LOUD = logging.StreamHandler(sys.stderr)
        _LOUD.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
        root.addHandler(_LOUD)
        root.setLevel(logging.DEBUG if verbose > 1 else logging.INFO)
    else:
        root.addHandler(_QUIET)


_PARSERS: dict[str | None, argparse.ArgumentParser] = {}


def _parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser, built once per process and command. When the first word of ``argv`` names a command
    module that registers that command, only that module is imported; anything else (``--help``, no or
    an unknown command) gets the whole parser (discovery imports every command module)."""
    words = list(sys.argv[1:] if argv is None else argv)
    first = next((w for w in words if not w.startswith("-")), None)
    only = first if first and first.isidentifier() and _command_module_exists(first) else None
    if only is not None and only not in _PARSERS:
        one = build_parser(only)
        sub = next(a for a in one._actions if isinstance(a, argparse._SubParsersAction))
        _PARSERS[only] = one if only in sub.choices else _parser([])
    if only is None and None not in _PARSERS:
        _PARSERS[None] = build_parser()
    return _PARSERS[only]


def _command_module_exists(name: str) -> bool:
    import graspopt.commands as pkg

    return not name.startswith("_") and any(m.name == name for m in pkgutil.iter_modules(pkg.__path__))


_FROZEN = False


def _startup_done(collect: bool) -> None:
    """After start-up (parser and command module imported): the objects made so far (modules, functions,
    classes) live until the process ends, so the first call moves them to the cyclic collector's permanent
    generation (``gc.freeze``), where later collections, and the final ones at exit (``atexit``), do not scan
    them again (about 20 ms of `graspopt plan`'s collections at start-up, 20 ms at exit); ``collect``
    re-enables the collector."""
    global _FROZEN
    if not _FROZEN:
        _FROZEN = True
        gc.freeze()
        atexit.register(gc.freeze)  # at exit: what the command made need not be scanned either
    if collect:
        gc.enable()


def main(argv: Sequence[str] | None = None) -> int:
    collect = gc.isenabled()
    gc.disable()  # start-up: imports make no garbage worth scanning for (see _startup_done)
    try:
        parser = _parser(argv)
    finally:
        _startup_done(collect)
    args = parser.parse_args(argv)
    _setup_logging(args.verbose)
    if not getattr(args, "func", None):
        parser.print_help()
        print("graspopt: error: expected a command (see graspopt --help)", file=sys.stderr)
        return 2
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("graspopt: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `graspopt ... | head`
        sys.stderr.close()
        return 0
    except SystemExit:
        raise
    except BaseException as e:  # the one error boundary
        code, line = _failure(e)
        if _debug():
            traceback.print_exc(file=sys.stderr)
        print(line, file=sys.stderr)
        return code
    finally:
        logging.shutdown()
        logging.captureWarnings(False)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
