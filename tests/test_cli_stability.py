"""The stability and critical-speed subcommands."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from freightdyn.cli import main
from freightdyn.models.builders import restrained_wheelset


def test_critical_speed_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["critical-speed", "--vehicle", "wickens-wheelset", "--tolerance", "0.001"]) == 0
    out = capsys.readouterr().out
    # Wickens' closed form for the builder's defaults is 86.0744 m/s (see test_stability.py).
    assert "critical speed 86.07" in out


def test_stability_command_writes_csv_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model_file = tmp_path / "ws.toml"
    restrained_wheelset().save(model_file)
    out_csv, fig = tmp_path / "modes.csv", tmp_path / "fig.png"
    args = ["stability", "--model-file", str(model_file), "--speeds", "10:60:10", "--units", "mph"]
    assert main([*args, "--out", str(out_csv), "--plot", str(fig)]) == 0
    with out_csv.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 * 4
    assert float(rows[0]["speed_mph"]) == pytest.approx(10.0)  # speeds in --units
    assert fig.stat().st_size > 10_000


def test_unknown_vehicle(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stability", "--vehicle", "tank-car"]) == 1
    assert "built-in vehicles" in capsys.readouterr().err
    assert main(["stability", "--vehicle", "ln-hopper", "--config", "9"]) == 1
    assert "1..8" in capsys.readouterr().err


def test_issue_example_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "modes.csv"
    args = ["stability", "--vehicle", "ln-hopper", "--config", "6", "--model", "9dof"]
    assert main([*args, "--speeds", "5:60:5", "--units", "mph", "--out", str(out)]) == 0
    with out.open() as fh:
        assert len(list(csv.DictReader(fh))) == 12 * 18
    assert main(["critical-speed", "--vehicle", "ln-hopper", "--config", "6", "--model", "17dof"]) == 0
    assert "unstable mode" in capsys.readouterr().out


def test_report_case_option(capsys: pytest.CaptureFixture[str]) -> None:
    # Case (c) imposes λ = 0.2 at small amplitude: a far lower critical speed than case (a).
    def critical(case: str) -> float:
        args = ["critical-speed", "--vehicle", "ln-hopper", "--model", "9dof", "--v-max", "60"]
        assert main([*args, "--case", case]) == 0
        line = capsys.readouterr().out.splitlines()[0]
        return float(line.split("critical speed ")[1].split(" m/s")[0])

    # With the presets' friction as Jenkins elements (stick stiffness in series) the ratio is 0.62
    # (16.51 / 26.64 m/s; it was 0.36 with rigid sliders, docs/validation/stability.md).
    assert critical("c") < 0.7 * critical("a")
    assert main(["critical-speed", "--vehicle", "no-such-car"]) != 0
    assert "built-in vehicles" in capsys.readouterr().err
