"""Nonlinear time-domain simulation: results, files, batches, events and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from freightdyn.errors import FreightDynError, InvalidInputError
from freightdyn.models import Model, presets
from freightdyn.models.vehicles import vehicle
from freightdyn.simulation import Forcer, RunSpec, SpeedRamp, simulate, simulate_batch, stable_step
from freightdyn.track import TrackIrregularities


@pytest.fixture(scope="module")
def hopper() -> Model:
    return vehicle("ln-hopper", 6, "9dof")


def test_a_run_has_named_arrays_with_units(hopper: Model) -> None:
    r = simulate(hopper, 20.0, duration=0.5, step=1e-3, decimation=5, initial={"front_truck.lateral": 3e-3})
    assert r.time.shape == (101,) and r.displacement.shape == (101, 9)
    assert r.dof_names[3] == "front_truck.lateral"
    assert r.displacement[0, 3] == pytest.approx(3e-3)
    assert r.element_forces.shape == (101, len(r.element_names))
    assert r.wheelset_lateral.shape == (101, 4)
    assert "lateral_creepage" in r.wheels and r.wheels["lateral_creepage"].shape == (101, 4, 2)
    # The hopper's elements carry their axle load W (issue 16, cross-level): the load channels are
    # there, each wheel of the element's numbers or its tables without per-wheel columns at W/2.
    p = presets.ln_hopper(6)
    w = 9.80665 * (p.body.mass / 4 + p.truck.side_frame_mass + p.wheelset.mass)
    assert np.allclose(r.wheels["normal_force"], w / 2, rtol=1e-12)
    assert np.isfinite(r.wheels["l_over_v"]).all()
    cols = r.columns()
    assert cols["time"][1] == "s" and cols["front_truck.yaw"][1] == "rad"
    assert all(np.isfinite(v).all() for v, _ in cols.values())
    assert r.method == "rk4-events" and r.step == 1e-3 and r.stable_step is not None
    assert r.stable_step > 1e-3


def test_files_round_trip(hopper: Model, tmp_path: Path) -> None:
    r = simulate(hopper, 15.0, duration=0.2, step=1e-3, decimation=10, initial={"front_truck.lateral": 2e-3})
    r.to_csv(tmp_path / "run.csv")
    header = (tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "time [s]" and "front_truck.lateral [m]" in header
    data = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(
        data[:, header.index("front_truck.lateral [m]")], r.dof("front_truck.lateral")
    )
    netcdf4 = pytest.importorskip("netCDF4")
    r.write(tmp_path / "run.nc")
    with netcdf4.Dataset(str(tmp_path / "run.nc")) as ds:
        np.testing.assert_array_equal(ds["front_truck.lateral"][:], r.dof("front_truck.lateral"))
        assert ds["front_truck.lateral"].units == "m" and ds.method == "rk4-events"
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        with pytest.raises(FreightDynError, match="pyarrow"):
            r.to_parquet(tmp_path / "run.parquet")


def test_batches_equal_serial_runs_bit_for_bit(hopper: Model) -> None:
    x = np.arange(4000, dtype=np.float64) * 0.25
    track = TrackIrregularities(x, {"alignment": 3e-3 * np.sin(2 * np.pi * x / 37.0)}, 0.25)
    # 0.5 ms: at 12 m/s the flange root of the hopper's table limits RK4 to 0.80 ms (issue 15)
    specs = [RunSpec(speed=v, duration=0.5, step=5e-4, track=track, decimation=5) for v in (12.0, 16.0, 20.0)]
    batch = simulate_batch([(hopper, s) for s in specs], threads=2)
    for s, b in zip(specs, batch, strict=True):
        a = simulate_batch([(hopper, s)], threads=1)[0]
        assert np.array_equal(a.displacement, b.displacement) and np.array_equal(
            a.wheels["spin_creepage"], b.wheels["spin_creepage"]
        )
        assert np.abs(a.displacement).max() > 0


def test_a_speed_ramp_is_followed(hopper: Model) -> None:
    # 0.5 ms: at 10 m/s the flange root of the hopper's table limits RK4 below 1 ms (issue 15)
    r = simulate(hopper, SpeedRamp(20.0, 10.0, 0.0, 1.0), duration=1.0, step=5e-4, decimation=200)
    np.testing.assert_allclose(r.speed, 20.0 - 10.0 * r.time, rtol=1e-12)
    np.testing.assert_allclose(r.distance, 20.0 * r.time - 5.0 * r.time**2, rtol=1e-12, atol=1e-12)


def test_bad_input_is_refused_before_running(hopper: Model) -> None:
    with pytest.raises(InvalidInputError, match="speed"):
        simulate(hopper, -3.0, duration=1.0)
    with pytest.raises(InvalidInputError, match="stability limit"):
        simulate(hopper, 20.0, duration=1.0, step=0.05)
    with pytest.raises(InvalidInputError, match="unknown DOF"):
        simulate(hopper, 20.0, duration=1.0, initial={"nope": 1.0})
    short = TrackIrregularities(np.arange(10, dtype=np.float64) * 0.5, {"alignment": np.zeros(10)}, 0.5)
    with pytest.raises(InvalidInputError, match="record covers"):
        simulate(hopper, 20.0, duration=1.0, step=1e-3, track=short)
    gap = TrackIrregularities(np.array([0.0, 0.5, 2.0]), {"alignment": np.zeros(3)}, 0.5)
    with pytest.raises(InvalidInputError, match="gap"):
        simulate(hopper, 20.0, duration=0.01, step=1e-3, track=gap)
    with pytest.raises(InvalidInputError, match="unexpected keyword"):
        simulate(hopper, 20.0, duration=1.0, nonsense=1)
    assert stable_step(hopper, 20.0) == pytest.approx(
        simulate(hopper, 20.0, duration=0.01, step=1e-3).stable_step
    )


def test_beyond_the_geometry_table_the_run_stops_with_finite_results(hopper: Model) -> None:
    # The hopper carries its axle load, so this push lifts a wheel first; the derailment checks
    # must not stop the run for the table's end to be reached.
    f = Forcer({"front_truck.lateral": 1.0}, 6e6, release=3.0, rise=0.2)
    r = simulate(hopper, 15.0, duration=3.0, step=1e-3, decimation=1, forcers=[f], stop_on_derailment=False)
    assert r.stopped_by is not None and r.stopped_by.kind == "divergence"
    assert "geometry table" in r.stopped_by.message
    assert r.time[-1] < 1.0 and np.isfinite(r.displacement).all() and np.isfinite(r.element_forces).all()


def _flanging_wheelset(friction: float) -> Model:
    """A restrained wheelset on S1002/UIC60 with per-wheel contact, axle load and saturating creep."""
    from freightdyn.geometry import constraint_table
    from freightdyn.models import WheelRailGeometry
    from freightdyn.profiles import builtin_profile

    axle_load = 1.0e5
    table = constraint_table(
        wheel=builtin_profile("S1002"),
        rail=builtin_profile("UIC60"),
        y_min=-0.012,
        y_max=0.012,
        y_step=0.00025,
    )
    geom = WheelRailGeometry.from_table(table, axle_load=axle_load, per_wheel=True)
    m = Model("flanging wheelset").add_body("ws", lateral=1250.0, yaw=700.0)
    m.add_spring("ky", {"ws.lateral": 1.0}, 1.0e5)
    m.add_spring("kpsi", {"ws.yaw": 1.0}, 2.0e6)
    m.add_wheel_rail(
        "contact",
        lateral={"ws.lateral": 1.0},
        yaw={"ws.yaw": 1.0},
        f11=8.0e6,
        f22=7.0e6,
        rolling_radius=0.46,
        contact_half_spacing=0.75,
        geometry=geom,
        contact={
            "creep_law": {"law": "vermeulen_johnson"},
            "friction_coefficient": friction,
            "axle_load": axle_load,
        },
    )
    return m


def test_a_flange_climb_ends_in_a_derailment_event_with_results_kept() -> None:
    # A lateral force rising to 0.9 W with the wheelset yawed 10 mrad (an angle of attack) and
    # high friction: the flanging wheel's L/V passes Nadal's limit and stays above it.
    m = _flanging_wheelset(0.6)
    f = Forcer({"ws.lateral": 1.0}, 0.9e5, release=5.0, rise=1.0)
    r = simulate(m, 30.0, duration=3.0, step=1e-4, decimation=10, forcers=[f], initial={"ws.yaw": 0.01})
    assert r.stopped_by is not None, [e.message for e in r.events]
    assert r.stopped_by.kind in ("nadal", "wheel_lift"), r.stopped_by.message
    assert r.time[-1] < 3.0 and r.time.size > 100
    for v in (r.displacement, r.velocity, r.element_forces, *r.wheels.values()):
        assert np.isfinite(v).all()
    if r.stopped_by.kind == "nadal":
        lv = r.wheels["l_over_v"][:, 0, r.stopped_by.wheel or 0]
        delta = float(
            np.max(
                np.abs(json.loads(m.compile().to_json())["elements"][2]["geometry"]["right"]["contact_angle"])
            )
        )
        limit = (math.tan(delta) - 0.5) / (1 + 0.5 * math.tan(delta))
        # The last 0.05 s of the record are above Nadal's limit (sampled every 1 ms).
        assert (lv[-50:] > limit).all()


def test_the_adaptive_method_matches_rk4_on_the_recording_grid(hopper: Model) -> None:
    # Dormand–Prince at tight tolerances against RK4 with events at 1e-4 s (orders 5 and 4,
    # different steps): the recorded displacements agree to 1e-6 of the motion's size.
    kw = dict(duration=0.3, step=1e-4, decimation=10, initial={"front_truck.lateral": 3e-3})
    rk = simulate(hopper, 20.0, **kw)  # type: ignore[arg-type]
    dp = simulate(hopper, 20.0, method="dopri5", rtol=1e-9, atol=1e-12, **kw)  # type: ignore[arg-type]
    assert dp.method == "dopri5" and dp.stable_step is None
    np.testing.assert_array_equal(rk.time, dp.time)
    scale = float(np.max(np.abs(rk.displacement)))
    assert float(np.max(np.abs(rk.displacement - dp.displacement))) < 1e-6 * scale
    with pytest.raises(InvalidInputError, match="rtol"):
        simulate(hopper, 20.0, duration=0.1, method="dopri5", rtol=0.0)
    with pytest.raises(InvalidInputError, match="dopri5"):
        stable_step(hopper, 20.0, "dopri5")
