"""The ``freightdyn`` command line.

Each subcommand lives in its own module under :mod:`freightdyn.commands` and is listed in
:data:`freightdyn.commands.MODULES`. Subcommands:

* ``freightdyn hertz``: Hertz contact of a wheel on a rail (a worked freight-car example by
  default); ``--json`` for machine-readable output.

Every failure ends in one line on stderr, ``freightdyn COMMAND: error: ...``, and one of the
exit statuses of :data:`EXIT_STATUSES`; a Python traceback is shown only with ``--debug`` (or
the environment variable ``FREIGHTDYN_DEBUG=1``).
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from freightdyn import __version__
from freightdyn.commands import MODULES
from freightdyn.errors import FreightDynError, PlausibilityWarning

__all__ = ["EXIT_STATUSES", "main"]

#: Exit statuses of the command line.
EXIT_STATUSES = {
    0: "success",
    1: "input error: a bad value, file or model (the message names it), or an internal error",
    2: "usage error: unknown option, missing or malformed argument (argparse)",
    130: "interrupted (Ctrl-C / SIGINT); no partial output file is left behind",
    141: "the reader of the output went away (broken pipe)",
}

_EPILOG = "exit status: " + "; ".join(f"{k} {v}" for k, v in EXIT_STATUSES.items())

#: Negative numbers, also in exponent form and ``-inf``: arguments, not options (argparse alone
#: takes ``-1e-3`` for an option).
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-inf(inity)?$", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser that reads negative numbers in any float form as values."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        """A usage error: one line naming the argument, then exit status 2."""
        _fail(self.prog, f"{message} (see --help)")
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="freightdyn", description="Lateral dynamics of railway freight cars.", epilog=_EPILOG
    )
    parser.add_argument("--version", action="version", version=f"freightdyn {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the Python traceback of an error (for bug reports)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in MODULES:
        importlib.import_module(f"freightdyn.commands.{name}").register(sub)
    return parser


def _fail(prog: str, message: str) -> None:
    text = " ".join(str(message).split())  # one line
    print(f"{prog}: error: {text}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit status (see :data:`EXIT_STATUSES`)."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help / --version (0) or a usage error (2)
        return exc.code if isinstance(exc.code, int) else 2
    if not hasattr(args, "run"):
        parser.print_help()
        return 2
    debug = bool(args.debug) or os.environ.get("FREIGHTDYN_DEBUG", "") not in ("", "0")
    command = f"freightdyn {args.command}"
    try:
        with warnings.catch_warnings():
            # Plausibility warnings: one line each on stderr, the run goes on.
            warnings.simplefilter("always", PlausibilityWarning)
            warnings.showwarning = lambda message, *_a, **_k: print(
                f"{command}: warning: {message}", file=sys.stderr
            )
            status: int = args.run(args)
    except KeyboardInterrupt:
        if debug:
            raise
        _fail(command, "interrupted")
        return 130
    except BrokenPipeError:
        # The reader went away (``freightdyn ... | head``): stop quietly, as Unix tools do, and
        # keep the interpreter from complaining again when it flushes stdout at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except FreightDynError as exc:
        if debug:
            raise
        _fail(command, str(exc))
        return 1
    except OSError as exc:
        if debug:
            raise
        where = f" '{exc.filename}'" if exc.filename else ""
        _fail(command, f"cannot access{where}: {exc.strerror or exc}")
        return 1
    except (UnicodeError, MemoryError, RecursionError, ValueError, TypeError, ArithmeticError) as exc:
        # Not raised on purpose: a gap in the validation layer. Still one line, never a traceback.
        if debug:
            raise
        _fail(command, f"{type(exc).__name__}: {exc} (please report this; --debug shows where)")
        return 1
    except Exception as exc:
        if debug:
            raise
        _fail(command, f"internal error: {type(exc).__name__}: {exc} (please report; --debug shows where)")
        return 1
    return status
