"""Ctrl-C (SIGINT) ends every long command within a second: status 130, no partial output file.

Each command is started as a real process, given time to get deep into its Rust computation,
interrupted with SIGINT, and must exit within 1 s with status 130, one line on stderr, and leave
neither the output file nor a temporary file behind. The Python API raises KeyboardInterrupt
just as promptly (the long Rust calls poll a cancel token).
"""

from __future__ import annotations

import _thread
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from freightdyn import creep
from freightdyn.geometry import constraint_table
from freightdyn.profiles import builtin_profile

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")

CREEP_EXACT = (
    "creep --theory exact --grid 512 512 --a 0.006 --b 0.004 --normal-force 1e5 --mu 0.3 "
    "--shear-modulus 8.2e10 --poisson-ratio 0.28 --cx 1e-3 --cy 0 --spin 0"
)
LONG_COMMANDS = {
    # About 120 000 contact searches (more than ten seconds).
    "geometry": "geometry --wheel S1002 --rail UIC60 --y-step 2e-7 --out {out}",
    # One exact solve on a 512 x 512 grid (more than a minute).
    "creep-exact": CREEP_EXACT,
    # 99 000 eigen solutions of the 9-DOF hopper (tens of seconds).
    "stability": "stability --model 9dof --speeds 1:100:0.001 --out {out}",
}


def _wait_started(proc: subprocess.Popen[str], seconds: float) -> None:
    """Let the process import and start computing (a busy CPU: wait for it to use some time)."""
    deadline = time.monotonic() + 30.0
    start_cpu = None
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        try:
            with open(f"/proc/{proc.pid}/stat") as fh:
                fields = fh.read().rsplit(")", 1)[1].split()
            cpu = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
        except (OSError, IndexError, ValueError):
            time.sleep(seconds)
            return
        if start_cpu is None:
            start_cpu = cpu
        # Imports take about a second of CPU; then the computation.
        if cpu - start_cpu >= seconds:
            return
        time.sleep(0.05)


@pytest.mark.parametrize("name", sorted(LONG_COMMANDS))
def test_sigint_ends_a_long_command_within_a_second(name: str, tmp_path: Path) -> None:
    out = tmp_path / "out.csv"
    argv = [sys.executable, "-m", "freightdyn", *LONG_COMMANDS[name].format(out=out).split()]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path)
    try:
        _wait_started(proc, 2.0)
        assert proc.poll() is None, "the command ended before it could be interrupted"
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        elapsed = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert elapsed < 1.0, f"{name}: exited {elapsed:.2f} s after SIGINT"
    assert "Traceback" not in err and err.strip().endswith("interrupted"), err
    assert len(err.strip().splitlines()) == 1, err
    assert list(tmp_path.iterdir()) == [], "an output or temporary file was left behind"


def _interrupt_after(seconds: float) -> threading.Timer:
    timer = threading.Timer(seconds, _thread.interrupt_main)
    timer.start()
    return timer


def test_the_python_api_is_interrupted_promptly() -> None:
    w, r = builtin_profile("S1002"), builtin_profile("UIC60")
    for call in (
        lambda: constraint_table(wheel=w, rail=r, y_step=2e-7),
        lambda: creep.exact(
            a=0.006,
            b=0.004,
            normal_force=1e5,
            friction=0.3,
            shear_modulus=8.2e10,
            poisson_ratio=0.28,
            longitudinal=1e-3,
            grid=(512, 512),
        ),
    ):
        timer = _interrupt_after(0.5)
        started = time.perf_counter()
        try:
            with pytest.raises(KeyboardInterrupt):
                call()
        finally:
            timer.cancel()
        assert time.perf_counter() - started < 1.5
