"""Cost of the quasi-linear forced response (issue 17 item 4) on the 9 DOF hopper.

Run: ``python benches/python/forced_response.py`` (prints one line per case: wall time per sweep
and per frequency, linear solves per frequency). The reference for the cost is the linear
``frequency_response`` on the same grid (one linear solve per frequency) and one simulated settled
sinusoid (what a time-domain sweep would pay per frequency and amplitude).
"""

from __future__ import annotations

import math
import time

import numpy as np

from freightdyn import simulation as sim
from freightdyn.analysis import forced
from freightdyn.analysis import response as resp
from freightdyn.models import freight, presets
from freightdyn.track import TrackIrregularities

V = 40 * 0.44704  # 40 mph [m/s]


def best(fn, repeat: int = 1) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    model = freight.build(presets.ln_hopper(6), "9dof")
    f = np.geomspace(0.2, 5.0, 100)
    for a in (2e-3, 5e-3, 10e-3):
        r = forced.quasi_linear_response(model, V, f, amplitude=a, strict=False)
        t = best(lambda a=a: forced.quasi_linear_response(model, V, f, amplitude=a, strict=False))
        print(
            f"9dof hopper cfg 6, 40 mph, alignment a = {a * 1e3:g} mm, 100 frequencies: {t:.3f} s per sweep, "
            f"{t / f.size * 1e3:.2f} ms per frequency, {r.forward.iterations.mean():.1f} linear solves per "
            f"frequency, {int((~r.converged).sum())} unconverged, {len(r.elements)} nonlinear elements"
        )
    t_lin = best(lambda: resp.frequency_response(model, V, f))
    print(f"linear frequency_response, same grid: {t_lin * 1e3:.2f} ms")
    # One settled sinusoid in the simulator (RK4, 1 ms, 20 s + 5 periods at 1 Hz; 2 ms until issue 15's
    # step check refused it: the flange root of the hopper's table limits RK4 to 1.25 ms at 40 mph).
    p = presets.ln_hopper(6)
    spread = 2 * p.body.truck_half_spacing + 2 * p.truck.half_wheelbase
    dur = 25.0
    x = np.arange(0.0, spread + V * dur + 1.0, 0.02)
    track = TrackIrregularities(
        distance=x, channels={"alignment": 5e-3 * np.cos(2 * math.pi * (x - spread) / V)}, step=0.02
    )
    spec = sim.RunSpec(
        speed=V, duration=dur, step=1e-3, method="rk4-events", decimation=5, track=track, track_start=spread
    )
    t_sim = best(lambda: sim.simulate_batch([(model, spec)], threads=1), repeat=1)
    print(f"one simulated settled sinusoid (25 s, RK4-events 1 ms): {t_sim:.2f} s")


if __name__ == "__main__":
    main()
