"""The command line: default worked example, JSON output, errors."""

from __future__ import annotations

import io
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from freightdyn import __version__
from freightdyn.cli import main
from freightdyn.contact import hertz


def test_default_example_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["hertz"]) == 0
    out = capsys.readouterr().out
    assert "semi-axis a" in out and "maximum pressure" in out


def test_json_matches_api(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["hertz", "--rail-profile-radius", "0.3", "--normal-force", "1.5e5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    h = hertz(radii=(0.4191, math.inf, math.inf, 0.3), normal_force=1.5e5)
    assert data["result"]["a"] == h.a
    assert data["result"]["max_pressure"] == h.max_pressure
    assert data["input"]["wheel_profile_radius"] == "inf"


def test_bad_input_exit_status(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["hertz", "--normal-force", "-1"]) == 1
    assert "normal_force" in capsys.readouterr().err


def test_module_entry_point() -> None:
    run = subprocess.run(
        [sys.executable, "-m", "freightdyn", "--version"], capture_output=True, text=True, check=True
    )
    assert __version__ in run.stdout


def test_closed_pipe_ends_quietly(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    # `freightdyn ... | head -1`: the reader leaves early; the command stops with the shell's
    # SIGPIPE status instead of a traceback.
    sink = (tmp_path / "sink").open("w")

    class ClosedPipe(io.TextIOBase):
        def write(self, text: str) -> int:
            raise BrokenPipeError

        def fileno(self) -> int:
            return sink.fileno()

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    assert main(["critical-speed", "--vehicle", "wickens-wheelset"]) == 141
    sink.close()


def test_command_line_starts_without_scipy() -> None:
    # Every command module is imported to build the parser; the heavy analysis modules (scipy
    # through freightdyn.signals) must load only when a command runs, so that start-up stays fast
    # and Ctrl-C during start-up is rare.
    import subprocess
    import sys

    code = (
        "import importlib, sys\n"
        "import freightdyn.cli\n"
        "from freightdyn.commands import MODULES\n"
        "for m in MODULES: importlib.import_module('freightdyn.commands.' + m)\n"
        "print(sorted(k for k in sys.modules if k == 'scipy' or k.startswith('scipy.'))[:3])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
