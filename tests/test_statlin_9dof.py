"""Statistical linearisation of the 9 DOF car (L&N hopper, configuration 6) against simulation.

The issue 17 acceptance case at one of its speeds (25 mph, FRA class 4 alignment over 1.524–120 m,
one 5 km simulation, RK4 at 0.25 ms): what docs/validation/limit_cycles.md ("9 DOF car") finds met —
body and truck lateral displacements within 15 % — is asserted; what is open — the wheelsets'
displacement relative to the track, −24 to −40 % — is a strict xfail, so that a closure that meets it
shows up here. The simulation itself is checked for step convergence first (its displacement the
integral of its velocity): at 1 ms it is not converged on this car and track.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from freightdyn import track
from freightdyn.analysis.statlin import RandomResponse, statistical_linearization
from freightdyn.models import vehicles
from freightdyn.simulation import SimulationResult, simulate
from freightdyn.units import MPH
from track_start import start_on_track

pytestmark = pytest.mark.slow

BAND = (1.524, 120.0)  # [m] wavelengths of the alignment
SPEED = 25.0 * MPH  # [m/s]
LENGTH = 5000.0  # [m]
SETTLE = 20.0  # [s] discarded
TOLERANCE = 0.15  # the acceptance's relative RMS tolerance


@pytest.fixture(scope="module")
def case() -> dict[str, Any]:
    model = vehicles.vehicle("ln-hopper", 6, "9dof")
    md = model.to_dict()
    spec = track.spectrum("fra-class-4")
    tr = track.synthesize(spec, ["alignment"], length=LENGTH, step=0.25, seed=1, wavelength_band=BAND)
    # start on the track: each truck at the alignment under its centre, the body under the car's
    init, spread, lead = start_on_track(md, tr)
    res = simulate(
        model,
        SPEED,
        duration=(LENGTH - spread - 5.0) / SPEED,
        step=0.25e-3,
        decimation=4,
        track=tr,
        track_start=spread,
        initial=init,
        stop_on_derailment=False,
    )
    f = np.geomspace(SPEED / BAND[1], SPEED / BAND[0], 2000)
    sl = statistical_linearization(model, SPEED, spec, frequency=f, geometry_tail="hold")
    return {"md": md, "track": tr, "res": res, "statlin": sl, "spread": spread, "lead": lead}


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def test_simulation_is_converged_in_the_step(case: dict[str, Any]) -> None:
    res: SimulationResult = case["res"]
    keep = res.time > SETTLE
    t = res.time[keep]
    k = round(1.0 / float(t[1] - t[0]))
    for i, name in enumerate(res.dof_names):
        q = res.displacement[keep, i]
        integral = cumulative_trapezoid(res.velocity[keep, i], t, initial=0.0)
        dq, di = q[k:] - q[:-k], integral[k:] - integral[:-k]
        # 0.009-0.016 at 0.25 ms (the trapezoidal rule on the 1 ms record); 0.5-1.1 at 1 ms
        assert np.std(dq - di) / np.std(dq) < 0.05, name
    assert res.stopped_by is None


@pytest.mark.parametrize("dof", ["body.lateral", "front_truck.lateral", "rear_truck.lateral"])
def test_body_and_truck_lateral_within_15_percent(case: dict[str, Any], dof: str) -> None:
    res: SimulationResult = case["res"]
    sl: RandomResponse = case["statlin"]
    keep = res.time > SETTLE
    sim = _rms(res.dof(dof)[keep])
    assert sl.converged
    assert abs(sl.rms_of(dof) - sim) / sim < TOLERANCE, (sl.rms_of(dof), sim)


@pytest.mark.xfail(
    strict=True,
    reason="open in issue 17: the Gaussian wheel/rail closure gives -24 to -40 % here "
    "(limit_cycles.md, '9 DOF car'); a strict xfail so that a closure meeting 15 % shows up",
)
@pytest.mark.parametrize("element", ["front_truck.leading_contact", "front_truck.trailing_contact"])
def test_wheelsets_relative_to_the_track_within_15_percent(case: dict[str, Any], element: str) -> None:
    res: SimulationResult = case["res"]
    sl: RandomResponse = case["statlin"]
    md, tr = case["md"], case["track"]
    e = next(x for x in md["elements"] if x["name"] == element)
    keep = res.time > SETTLE
    y = sum(c * res.dof(d) for d, c in e["lateral"].items())
    s = case["spread"] + res.distance - (case["lead"] - e["position"])
    sim = _rms((y - np.interp(s, tr.distance, tr["alignment"]))[keep])
    assert abs(sl.rms_of(element) - sim) / sim < TOLERANCE, (sl.rms_of(element), sim)
