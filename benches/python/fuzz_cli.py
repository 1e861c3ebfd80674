"""Fuzz the command line at scale.

N random command lines (tests/cli_fuzz.py) through ``freightdyn.cli.main`` in-process; counts
statuses, tracebacks (exceptions escaping ``main``) and multi-line error messages.
Usage: ``python benches/python/fuzz_cli.py [N] [SEED]``.
"""

from __future__ import annotations

import collections
import contextlib
import io
import random
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests"))

from cli_fuzz import command_line
from freightdyn.cli import main


def run(n: int, seed: int) -> int:
    rng = random.Random(seed)
    statuses: collections.Counter[int] = collections.Counter()
    tracebacks, multiline = 0, 0
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as d:
        for _ in range(n):
            argv = command_line(rng, Path(d))
            out, err = io.StringIO(), io.StringIO()
            try:
                with (
                    contextlib.redirect_stdout(out),
                    contextlib.redirect_stderr(err),
                    warnings.catch_warnings(),
                ):
                    warnings.simplefilter("ignore")
                    status = main(argv)
            except BaseException as exc:
                tracebacks += 1
                print(f"TRACEBACK {argv!r}: {type(exc).__name__}: {exc}")
                continue
            statuses[status] += 1
            # `profiles FILE...` reports one line per rejected file.
            if status not in (0, 141) and "--help" not in argv and argv[0] != "profiles":
                if len([ln for ln in err.getvalue().splitlines() if ln.strip()]) != 1:
                    multiline += 1
                    print(f"MULTILINE {argv!r}: {err.getvalue()!r}")
    elapsed = time.perf_counter() - started
    print(
        f"{n} command lines in {elapsed:.0f} s: statuses {dict(sorted(statuses.items()))}, "
        f"{tracebacks} tracebacks, {multiline} multi-line messages"
    )
    return 1 if tracebacks or multiline or set(statuses) - {0, 1, 2} else 0


if __name__ == "__main__":
    sys.exit(
        run(int(sys.argv[1]) if len(sys.argv) > 1 else 10_000, int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    )
