"""A sweep run as a separate process by tests/test_study_sweep.py (killed midway there).

``python tests/study_sweep_driver.py DIR N`` runs the N-point creep-scale sweep of :func:`points`
through a local Dask cluster of threads, each run slowed by ``delay`` [s] so that the test can kill
the process between results.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Mapping
from typing import Any

from freightdyn.study.sweep import critical_speed_point, grid, run_sweep


def points(n: int, delay: float) -> list[dict[str, Any]]:
    """N points: creep scale from 0.3 to 1.0 on configuration 6, 9 DOF."""
    base = {"config": 6, "model": "9dof", "step": 2.0, "tolerance": 0.05, "delay": delay}
    return grid(base, **{"*contact.creep_scale": [0.3 + 0.7 * i / (n - 1) for i in range(n)]})


def slow_point(point: Mapping[str, Any]) -> dict[str, Any]:
    """:func:`critical_speed_point` after sleeping ``point["delay"]`` [s]."""
    p = dict(point)
    time.sleep(float(p.pop("delay")))
    return critical_speed_point(p)


if __name__ == "__main__":
    run_sweep(points(int(sys.argv[2]), 0.25), sys.argv[1], fn=slow_point, workers=2, processes=False)
