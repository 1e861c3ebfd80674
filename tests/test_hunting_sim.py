"""Hunting from simulation: the window criterion against closed forms, and a limit-cycle branch."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from freightdyn.commands.hunting import sweep
from freightdyn.errors import InvalidInputError
from freightdyn.hunting import leading_wheelset, limit_cycle_branch, window_measures
from freightdyn.models.vehicles import vehicle


def test_window_measures_of_closed_forms() -> None:
    t = np.arange(0.0, 3.0, 1e-3)
    amp, freq, hunting = window_measures(t, 2e-3 * np.sin(2 * np.pi * 2.5 * t) + 1e-4, threshold=1e-3)
    assert amp == pytest.approx(2.1e-3, rel=1e-3) and freq == pytest.approx(2.5, rel=1e-3) and hunting
    # A decaying oscillation (damping ratio 5 %) is a transient, not hunting.
    x = 2e-3 * np.exp(-0.05 * 2 * np.pi * 2.5 * t) * np.sin(2 * np.pi * 2.5 * t)
    assert not window_measures(t, x, threshold=1e-4)[2]
    # Below the threshold: no hunting.
    assert not window_measures(t, 5e-4 * np.sin(2 * np.pi * 2.5 * t), threshold=1e-3)[2]


def test_sweep_parses_downward_speeds() -> None:
    v = sweep("80:50:-0.5", "m/s")
    assert v.size == 61 and v[0] == 80.0 and v[-1] == pytest.approx(50.0)
    with pytest.raises(InvalidInputError):
        sweep("80:50:0.5", "m/s")


def test_leading_wheelset_of_the_hopper() -> None:
    k, dof, coef = leading_wheelset(vehicle("ln-hopper", 6, "9dof"))
    assert k == 0 and dof == "front_truck.lateral" and coef == 1.0


def test_cooperrider_branch_has_a_limit_cycle_above_the_linear_critical_speed(tmp_path: Path) -> None:
    # The flanged bogie well above its linear critical speed hunts into the flange; a lower speed of
    # the downward sweep keeps the cycle while the lowest decays (below point A).
    model = vehicle("cooperrider", 1)
    b = limit_cycle_branch(model, [120.0, 60.0, 20.0], dwell=4.0, window=1.5, step=1e-3, decimation=2)
    assert b.hunting[0] and not b.hunting[-1]
    assert b.amplitude[0] > 9.1e-3  # into the flange spring beyond the 9.1 mm dead band
    assert (math.isfinite(b.point_a) and b.point_a <= 120.0 and b.point_b == 120.0) or b.point_b >= b.point_a
    b.to_csv(tmp_path / "branch.csv")
    lines = [r for r in (tmp_path / "branch.csv").read_text().splitlines() if not r.startswith("#")]
    assert lines[0] == "speed,amplitude,frequency,hunting,stopped" and len(lines) == 4
