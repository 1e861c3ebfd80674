"""A small sample of the CLI fuzzing (the long run is benches/python/fuzz_cli.py): random command
lines over every command end with status 0, 1 or 2, never a traceback, and on failure with one
line on stderr."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli_fuzz import command_line
from freightdyn.cli import main


@given(seed=st.integers(0, 2**32 - 1))
@settings(max_examples=150, deadline=None)
def test_random_command_lines_never_raise(seed: int, tmp_path_factory: pytest.TempPathFactory) -> None:
    tmp = tmp_path_factory.mktemp("fuzz")
    argv = command_line(random.Random(seed), tmp)
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    assert status in (0, 1, 2), (argv, status, err.getvalue())
    assert "Traceback" not in err.getvalue()
    if status != 0 and "--help" not in argv and argv[0] != "profiles":  # profiles: a line per file
        lines = [ln for ln in err.getvalue().splitlines() if ln.strip()]
        assert len(lines) == 1, (argv, err.getvalue())
    assert not [p for p in Path(tmp).iterdir() if ".partial" in p.name]
