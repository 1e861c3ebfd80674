"""The step check sees the flange root of the geometry tables (issue 15).

The 9 DOF L&N hopper (configuration 6) with its tabulated AAR-1B geometry at 25 mph: the centred
linearisation allows RK4 2.6 ms, but over the table's flange-root segment (12.25-12.50 mm: the
contact angle and lateral force jump over one 0.25 mm row, the roll slope -11 rad/m) the lateral
creep damping gives a real eigenvalue of -3732 1/s and RK4's limit is 0.746 ms. On FRA class 4
alignment the runs at 0.8 ms and above are unstable in flange contact while 0.75 ms and below agree
with 0.125 ms (docs/validation/simulation.md, "The step check").
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from freightdyn import track
from freightdyn.errors import InvalidInputError
from freightdyn.models import Model, vehicles
from freightdyn.simulation import SimulationResult, simulate, stable_step
from freightdyn.units import MPH
from track_start import start_on_track

SPEED = 25.0 * MPH  # [m/s]


@pytest.fixture(scope="module")
def hopper() -> Model:
    return vehicles.vehicle("ln-hopper", 6, "9dof")


def test_one_millisecond_is_refused_before_the_run(hopper: Model) -> None:
    calls: list[tuple[int, int]] = []
    with pytest.raises(InvalidInputError) as info:
        simulate(hopper, SPEED, duration=10.0, step=1e-3, progress=lambda d, t: calls.append((d, t)))
    msg = str(info.value)
    assert "stability limit 7.46" in msg and "rk4-events" in msg
    # the root segment of either flange (12.25-12.50 mm from the centre; the table is odd)
    assert "flange contact of front_truck.leading_contact" in msg and "12.25" in msg and "12.50 mm" in msg
    assert calls == []  # no step was taken


def test_the_limit_is_the_flange_root_and_half_a_millisecond_runs(hopper: Model) -> None:
    h = stable_step(hopper, SPEED)
    assert h is not None and 0.74e-3 < h < 0.75e-3
    r = simulate(hopper, SPEED, duration=0.05, step=5e-4)  # the study's simulation_time_step
    assert r.stable_step == pytest.approx(h, rel=1e-12)
    # Semi-implicit Euler has its own limit, below RK4's.
    h_sie = stable_step(hopper, SPEED, "semi-implicit-euler")
    assert h_sie is not None and h_sie < h


def _run(model: Model, step: float) -> SimulationResult:
    length, band = 700.0, (1.524, 120.0)
    tr = track.synthesize(
        track.spectrum("fra-class-4"), ["alignment"], length=length, step=0.25, seed=1, wavelength_band=band
    )
    init, spread, _ = start_on_track(model.to_dict(), tr)
    return simulate(
        model,
        SPEED,
        duration=(length - spread - 5.0) / SPEED,
        step=step,
        decimation=max(1, round(1e-3 / step)),
        track=tr,
        track_start=spread,
        initial=init,
        stop_on_derailment=False,
        check_stability=False,
    )


def _mismatch(r: SimulationResult) -> float:
    """Largest over the DOFs of std(Δq − ∫q̇)/std(Δq) over 1 s windows after 20 s [-]."""
    keep = r.time > 20.0
    t = r.time[keep]
    k = round(1.0 / float(t[1] - t[0]))
    worst = 0.0
    for i in range(len(r.dof_names)):
        q = r.displacement[keep, i]
        integral = cumulative_trapezoid(r.velocity[keep, i], t, initial=0.0)
        dq, di = q[k:] - q[:-k], integral[k:] - integral[:-k]
        worst = max(worst, float(np.std(dq - di) / np.std(dq)))
    return worst


@pytest.mark.slow
def test_what_the_limit_refuses_is_unstable_and_what_it_allows_is_converged(hopper: Model) -> None:
    # Above the limit (0.8 ms) the displacement stops being the integral of the velocity and
    # spurious Nadal events appear; below it (0.7 ms) the run is converged: mismatch 0.03
    # (0.012 at 0.5 ms; the trapezoidal rule on the 1 ms record), no events. Measured: 4.5 and 0.032.
    above, below = _run(hopper, 0.8e-3), _run(hopper, 0.7e-3)
    assert _mismatch(above) > 1.0 and len(above.events) > 0
    assert _mismatch(below) < 0.05 and not below.events
