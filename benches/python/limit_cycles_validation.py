"""Validation runs of the limit-cycle analyses for docs/validation/limit_cycles.md.

Runs the quasi-linear curve and the periodic-orbit continuation on the flanged restrained wheelset
and the Cooperrider bogie, the quasi-linear curve on the 5 DOF half car (its friction wedges make the
shooting inapplicable), prints the comparison numbers and writes the figures into
docs/validation/img/. Usage: python benches/python/limit_cycles_validation.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, plot_limit_cycles, quasi_linear
from freightdyn.errors import ConvergenceError
from freightdyn.models import vehicles
from freightdyn.models.builders import restrained_wheelset

IMG = Path(__file__).resolve().parents[2] / "docs" / "validation" / "img"


def compare(name: str, ql: LimitCycleBranch, ex: LimitCycleBranch, floor: float) -> None:
    part = ql.stable & (ql.amplitude > floor)
    order = np.argsort(ql.speed[part])
    vq, aq = ql.speed[part][order], ql.amplitude[part][order]
    sel = ex.stable & (ex.speed >= vq.min()) & (ex.speed <= vq.max())
    interp = np.interp(ex.speed[sel], vq, aq)
    err = np.abs(interp - ex.amplitude[sel]) / ex.amplitude[sel]
    print(f"{name}: {sel.sum()} stable exact orbits in {vq.min():.2f}..{vq.max():.2f} m/s")
    for v, a, q, e in zip(ex.speed[sel], ex.amplitude[sel], interp, err, strict=True):
        print(
            f"   V {v:8.3f}  exact {a * 1e3:7.3f} mm  quasi-linear {q * 1e3:7.3f} mm  diff {100 * e:5.1f} %"
        )
    print(f"   max diff {100 * err.max():.1f} %, median {100 * np.median(err):.1f} %")
    for label, b in (("quasi-linear", ql), ("continuation", ex)):
        print(
            f"   {label}: point A {b.point_a}, point B {b.point_b}, folds {b.folds}, PD {b.period_doublings}"
        )


def run(name: str, model, ql_kw: dict, ex_kw: dict, floor: float) -> None:
    t = time.perf_counter()
    ql = quasi_linear(model, **ql_kw)
    t_ql = time.perf_counter() - t
    t = time.perf_counter()
    try:
        ex = continuation(model, **ex_kw)
    except ConvergenceError as exc:
        print(f"{name}: continuation stopped: {exc}")
        ex = exc.partial
    t_ex = time.perf_counter() - t
    print(
        f"{name}: quasi-linear {len(ql)} points in {t_ql:.2f} s; continuation {len(ex)} orbits in {t_ex:.1f} s"
    )
    compare(name, ql, ex, floor)
    fig = plot_limit_cycles([ql, ex])
    fig.axes[0].set_title(name)
    fig.savefig(IMG / f"limit_cycles_{name}.png", dpi=110)


def main() -> None:
    ws = restrained_wheelset().add_clearance("flange", {"wheelset.lateral": 1.0}, 9.1e-3, 1.46e7)
    run(
        "wheelset",
        ws,
        {"amplitude_min": 2e-3, "amplitude_max": 0.025, "amplitude_step": 2.5e-4, "speed_max": 400.0},
        {
            "start_amplitude": 0.02,
            "speed_min": 80.0,
            "speed_max": 300.0,
            "steps_per_period": 1000,
            "max_points": 40,
        },
        9.2e-3,
    )
    bogie = vehicles.vehicle("cooperrider", 1, "")
    run(
        "cooperrider",
        bogie,
        {"amplitude_min": 1e-3, "amplitude_max": 0.025, "amplitude_step": 2.5e-4, "speed_max": 300.0},
        {
            "start_amplitude": 0.02,
            "speed_min": 40.0,
            "speed_max": 200.0,
            "steps_per_period": 1000,
            "max_points": 40,
        },
        9.2e-3,
    )
    car = vehicles.vehicle("ln-hopper", 6, "5dof")
    t = time.perf_counter()
    try:
        ql = quasi_linear(car, amplitude_min=5e-4, amplitude_max=0.012, amplitude_step=2.5e-4, speed_max=80.0)
    except ConvergenceError as exc:
        print(f"5dof: quasi-linear stopped: {exc}")
        ql = exc.partial
    print(f"5dof: quasi-linear {len(ql)} points in {time.perf_counter() - t:.2f} s")
    print(f"   point A {ql.point_a}, point B {ql.point_b}")
    for i in range(0, len(ql), max(1, len(ql) // 12)):
        print(
            f"   A {ql.amplitude[i] * 1e3:7.3f} mm  V {ql.speed[i]:7.3f} m/s  f {ql.frequency[i]:.3f} Hz  stable {ql.stable[i]}"
        )
    fig = plot_limit_cycles([ql])
    fig.axes[0].set_title("5dof L&N hopper, configuration 6 (quasi-linear)")
    fig.savefig(IMG / "limit_cycles_5dof.png", dpi=110)


if __name__ == "__main__":
    main()
