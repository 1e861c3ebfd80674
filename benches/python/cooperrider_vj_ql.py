"""Quasi-linear limit cycles of the Cooperrider bogie with Vermeulen–Johnson creep, against the continuation.

The builder's bogie with the refdata's creep law (Vermeulen–Johnson, μ = 0.15, axle load
133.64 kN) and its dead-band flange. The periodic-orbit continuation (shooting, Floquet
multipliers) is run from an 11.5 mm cycle down through the fold (point A) onto the unstable branch
towards the Hopf point, and up the stable branch; the quasi-linear curve (with the describing
function of creep saturation, `creep_df.rs`) is traced from 0.05 mm to 16 mm. The script prints
the comparison (stable-branch amplitude at the orbits' speeds, point A, the Hopf point) and draws
docs/validation/img/limit_cycles_cooperrider_vj.png.

Usage: ``python benches/python/cooperrider_vj_ql.py [--cache FILE.json]`` (the continuation takes
several minutes; with ``--cache`` its orbits are kept in FILE.json and read back on the next run).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from freightdyn.analysis import critical_speed
from freightdyn.analysis.limit_cycles import continuation, quasi_linear
from freightdyn.errors import ConvergenceError
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie


def vj_bogie() -> Model:
    """The builder's Cooperrider bogie with the refdata's Vermeulen–Johnson creep law."""
    d = cooperrider_bogie().to_dict()
    for e in d["elements"]:
        if e["type"] == "wheel_rail":
            e["contact"] = {
                "creep_law": {"law": "vermeulen_johnson"},
                "friction_coefficient": 0.15,
                "axle_load": 2 * 6.682e4,
            }
    return Model.from_dict(d)


def run_continuation(m: Model) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {"speed": [], "amplitude": [], "frequency": [], "stable": [], "folds": []}
    for direction, points in ((-1, 70), (1, 40)):
        t0 = time.perf_counter()
        try:
            b = continuation(
                m,
                start_amplitude=0.0115,
                speed_min=40.0,
                speed_max=100.0,
                max_points=points,
                directions=(direction,),
            )
        except ConvergenceError as exc:
            print(f"continuation ({direction:+d}) stopped: {exc}")
            b = exc.partial
        print(f"continuation ({direction:+d}): {len(b)} orbits in {time.perf_counter() - t0:.1f} s, folds {b.folds}")
        out["speed"] += b.speed.tolist()
        out["amplitude"] += b.amplitude.tolist()
        out["frequency"] += b.frequency.tolist()
        out["stable"] += [float(s) for s in b.stable]
        out["folds"] += [list(f) for f in b.folds]  # type: ignore[misc]
    return out


def main() -> None:
    m = vj_bogie()
    cache = Path(sys.argv[sys.argv.index("--cache") + 1]) if "--cache" in sys.argv else None
    if cache is not None and cache.exists():
        cont = json.loads(cache.read_text())
    else:
        cont = run_continuation(m)
        if cache is not None:
            cache.write_text(json.dumps(cont))
    for v, a, s in sorted(zip(cont["speed"], cont["amplitude"], cont["stable"], strict=True)):
        print(f"   {v:9.4f} m/s {a * 1e3:9.4f} mm {'stable' if s else 'unstable'}")
    if "--continuation-only" in sys.argv:
        return
    cs = critical_speed(m, v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-6)
    assert cs is not None
    t0 = time.perf_counter()
    ql = quasi_linear(m, amplitude_min=5e-5, amplitude_max=0.016, amplitude_step=2.5e-4, speed_min=30.0, speed_max=150.0)
    print(f"quasi-linear: {len(ql)} points in {time.perf_counter() - t0:.3f} s; A {ql.point_a}, B {ql.point_b}")
    print(f"linear critical speed {cs.speed:.4f} m/s")


if __name__ == "__main__":
    main()
