"""The 5 DOF half car's stable, flange-bounded limit cycles (issue 17 acceptance, 5 DOF case).

The L&N hopper (configuration 6, 5 DOF) hunts on cycles bounded by the flange: the geometry table
rises from 110 N to 291 kN of lateral force between its nodes at 12.25 and 12.5 mm. Checked here:

* the quasi-linear curve (harmonic balance) into the flange against long constant-speed
  simulations of the same model (RK4 with the elements' force laws, no describing functions):
  amplitude within the acceptance's 10 % on the stable branch, the curve's corner (point A, where
  the unstable branch meets the stable one) inside the simulation's bracket and within 5 % of the
  slow ramp-downs extrapolated to zero rate (slow);
* the continuation's unstable branch, which ends at the flange node: its last orbit against the
  ramps' point A (0.5 %) and the quasi-linear corner (5 %) (slow);
* the continuation started from a simulated cycle (``continuation(start_speed=...)``) on the
  flanged restrained wheelset, a smooth flow, against a settled simulation;
* the known limitation: the shooting does not converge on the 5 DOF car's flange-bounded cycles
  (``xfail``, strict: it fails loudly once it does; docs/validation/limit_cycles.md, "The shooting
  on the flange-bounded cycles does not converge: why").
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, quasi_linear, simulated_cycle
from freightdyn.cli import main
from freightdyn.errors import ConvergenceError, InvalidInputError
from freightdyn.hunting import cycle_measures, leading_wheelset, limit_cycle_ramp, rate_extrapolation
from freightdyn.models import Model
from freightdyn.models.builders import restrained_wheelset
from freightdyn.models.vehicles import vehicle
from freightdyn.simulation import simulate

STEP = 1e-4  # simulation step [s]


@pytest.fixture(scope="module")
def car() -> Model:
    return vehicle("ln-hopper", 6, "5dof")


@pytest.fixture(scope="module")
def flange_curve(car: Model) -> LimitCycleBranch:
    """The quasi-linear curve through the corner at the flange's root, in 5 µm amplitude steps.

    With Newton's method on the element amplitudes (and pseudo-arclength steps where the
    continuation in amplitude finds no cycle) it runs past 12.2988 mm (31.7 m/s), where the relaxed
    substitution used to stop, to the end of the range (14.5 mm); if it stops, what it found is kept.
    """
    try:
        return quasi_linear(
            car,
            amplitude_min=0.0121,
            amplitude_max=0.0145,
            amplitude_step=5e-6,
            speed_max=80.0,
            speed_guess=22.1,
        )
    except ConvergenceError as exc:
        assert isinstance(exc.partial, LimitCycleBranch)
        return exc.partial


def settled(model: Model, speed: float, duration: float = 40.0) -> tuple[float, float, float]:
    """(amplitude [m], frequency [Hz], spread of the last ten cycles' amplitudes [m]) at `speed`."""
    k, dof, coef = leading_wheelset(model)
    r = simulate(model, speed, duration=duration, step=STEP, decimation=5, initial={dof: 0.0125 / coef})
    assert r.stopped_by is None
    cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
    return float(cm.amplitude[-1]), float(cm.frequency[-1]), float(np.ptp(cm.amplitude[-10:]))


def corner(b: LimitCycleBranch) -> int:
    """Index of the lowest speed up to 12.3 mm (point A: the falling branch turns into the rising one).

    Beyond the flange node the curve rises to point B and falls again (to 13 m/s at 14.5 mm, past
    the table's force peak at 12.5 mm), so the corner is the lowest speed near the node.
    """
    near = np.flatnonzero(b.amplitude <= 0.0123)
    k = int(near[np.argmin(b.speed[near])])
    assert 0 < k < len(b) - 1
    return k


def top(b: LimitCycleBranch) -> int:
    """Index of the first speed maximum after the corner (the quasi-linear point B)."""
    k = corner(b)
    falls = np.flatnonzero(np.diff(b.speed[k:]) < 0)
    assert falls.size > 0
    return k + int(falls[0])


def test_quasi_linear_curve_turns_at_the_flange_onto_a_stable_branch(flange_curve: LimitCycleBranch) -> None:
    b = flange_curve
    k = corner(b)
    # The corner lies at the table's flange node (12.25 mm), 22.02 m/s: below it the falling
    # (unstable) branch, above it the stable one rising steeply in speed with amplitude.
    assert abs(b.amplitude[k] - 0.01225) < 1e-8
    assert 21.5 < b.speed[k] < 22.5
    kb = top(b)
    assert np.all(np.diff(b.speed[: k + 1]) < 0) and np.all(np.diff(b.speed[k : kb + 1]) > 0)
    assert b.speed[kb] > 32.5  # the stable part reaches past the simulation table's 32.5 m/s
    # Stable (dRe(lambda)/dA < 0) from the corner to point B; the flag turns two points (10 µm) early.
    assert np.all(b.stable[k : kb + 1]) and not b.stable[: k - 2].any()
    # The curve no longer stops where the relaxed substitution did (12.2988 mm, 31.69 m/s).
    assert b.amplitude.max() > 0.0125


def test_quasi_linear_point_b_is_the_fold_of_the_stable_branch(flange_curve: LimitCycleBranch) -> None:
    # Point B: the highest speed of a stable cycle, an interior maximum of V(A) (a fold), located
    # by a parabola through the points around the curve's first speed maximum (measured 34.163 m/s at
    # 12.323 mm, where the trailing wheelset reaches the flange node at 12.25 mm).
    b = flange_curve
    kb = top(b)
    pb = b.point_b
    assert pb is not None and pb.fold
    assert abs(pb.speed - b.speed[kb]) < 0.01 and abs(pb.amplitude - b.amplitude[kb]) < 5e-6
    assert b.speed[b.stable].max() <= pb.speed + 0.01


@pytest.mark.xfail(
    strict=True,
    reason="issue 17: the quasi-linear point B (34.2 m/s) is 38 % below the simulations' B (hunting to "
    "54 m/s, Nadal's limit at 55 m/s); docs/validation/limit_cycles.md, 5 DOF half car section",
)
def test_quasi_linear_point_b_against_the_simulations(flange_curve: LimitCycleBranch) -> None:
    # Independent: the long simulations of the docs table hunt on flange-bounded cycles up to
    # 54 m/s and stop at Nadal's limit at 55 m/s (studies.md's B = 55 m/s).
    pb = flange_curve.point_b
    assert pb is not None
    assert abs(pb.speed - 55.0) < 0.05 * 55.0


@pytest.mark.parametrize("speed", [25.0, 30.0, 32.5])
def test_quasi_linear_stable_branch_against_settled_simulation(
    car: Model, flange_curve: LimitCycleBranch, speed: float
) -> None:
    b = flange_curve
    k, kb = corner(b), top(b)  # the rising stable part, from point A to point B
    q = float(np.interp(speed, b.speed[k : kb + 1], b.amplitude[k : kb + 1]))
    qf = float(np.interp(speed, b.speed[k : kb + 1], b.frequency[k : kb + 1]))
    amp, freq, spread = settled(car, speed)
    # Settled: the last ten cycles agree to 1e-4 (measured 3.4e-5 at 25 m/s, 5.3e-5 at 30 m/s: a small
    # cycle-to-cycle modulation remains, see limit_cycles.md).
    assert spread < 1e-4 * amp
    # Acceptance: 10 % in amplitude (measured 0.07 % at 25 and 30 m/s: both are pinned at the flange).
    assert abs(q - amp) < 0.10 * amp
    # The frequency is the sharper check: measured -3.6 % (25 m/s), -1.8 % (30 m/s), 32.5 m/s below.
    assert abs(qf - freq) < 0.05 * freq


def test_quasi_linear_point_a_inside_the_simulated_bracket(
    car: Model, flange_curve: LimitCycleBranch
) -> None:
    # At 22 m/s the simulated car hunts on a flange-bounded cycle, at 21 m/s the same disturbance
    # decays: the lowest hunting speed lies between them, and the quasi-linear corner (22.02 m/s) is
    # within 5 % of both ends of the bracket.
    k, dof, coef = leading_wheelset(car)
    amp, _, spread = settled(car, 22.0)
    assert amp > 0.0122 and spread < 1e-4 * amp
    r = simulate(car, 21.0, duration=40.0, step=STEP, decimation=5, initial={dof: 0.0125 / coef})
    cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
    assert cm.amplitude[-1] < 1e-3
    a_ql = float(flange_curve.speed[corner(flange_curve)])
    for end in (21.0, 22.0):
        assert abs(a_ql - end) < 0.05 * end


@pytest.mark.slow
def test_point_a_against_ramp_downs(car: Model, flange_curve: LimitCycleBranch) -> None:
    # Ramp-downs 23 -> 20.5 m/s at 0.025, 0.00625, 0.0015625 m/s per s from the settled cycle
    # (about 5 minutes); the collapse speeds (below 1 mm) extrapolated to zero rate with the exponent
    # estimated. Measured collapses 20.923, 21.456, 21.617 m/s, extrapolated 21.686 m/s (p = 0.87);
    # the quasi-linear corner 22.018 m/s is 1.5 % above it.
    rates = (0.025, 0.00625, 0.0015625)
    collapse = []
    for rate in rates:
        b = limit_cycle_ramp(
            car, 23.0, 20.5, rate, settle=8.0, initial_amplitude=0.0125, step=STEP, decimation=20, segment=1e4
        )
        collapse.append(b.point_a)
    assert collapse[0] < collapse[1] < collapse[2]  # a slower ramp collapses later (higher speed)
    v0, _ = rate_extrapolation(rates, collapse)
    a_ql = float(flange_curve.speed[corner(flange_curve)])
    assert abs(a_ql - v0) < 0.05 * v0
    # The continuation's unstable branch from the quasi-linear cycle at 8 mm down to the flange
    # node, where the corrector's trials leave the table and the branch stops (about 75 s): its
    # last orbit (measured 12.2497 mm, 21.6812 m/s) is point A of the exact orbits. Acceptance:
    # 0.5 % against the ramps (measured -0.02 %), 5 % against the quasi-linear corner (+1.55 %).
    with pytest.raises(ConvergenceError) as info:
        continuation(
            car,
            start_amplitude=0.008,
            amplitude_step=2.5e-4,
            max_points=25,
            directions=(-1,),
            speed_min=5.0,
            speed_max=80.0,
        )
    ex = info.value.partial
    assert isinstance(ex, LimitCycleBranch) and len(ex) >= 8
    assert not ex.stable.any()
    end = int(np.argmin(ex.speed))
    assert end == len(ex) - 1 and abs(ex.amplitude[end] - 0.01225) < 2e-5
    a_ex = float(ex.speed[end])
    assert abs(a_ex - v0) < 0.005 * v0
    assert abs(a_ql - a_ex) < 0.05 * a_ex


def flanged_wheelset() -> Model:
    """Wickens' restrained wheelset with the dead-band flange (δ = 9.1 mm, k₀ = 14.6 MN/m)."""
    return restrained_wheelset().add_clearance("flange", {"wheelset.lateral": 1.0}, 9.1e-3, 1.46e7)


def test_continuation_from_a_simulated_cycle_on_the_flanged_wheelset() -> None:
    ws = flanged_wheelset().compile()
    b = continuation(
        ws,
        start_speed=100.0,
        start_amplitude=0.012,
        max_points=2,
        directions=(1,),
        speed_min=80.0,
        speed_max=300.0,
    )
    assert len(b) == 2 and b.speed[0] == 100.0
    assert b.stable[0] and b.floquet_max[0] < 1.0
    # The same cycle from an independent long simulation (RK4 at 1e-4 s against the shooting's
    # 1000 steps per period): amplitude and frequency agree to 1e-4 (measured 1e-6 on this model's
    # other orbits, docs/validation/limit_cycles.md).
    k, dof, coef = leading_wheelset(ws)
    r = simulate(ws, 100.0, duration=8.0, step=STEP, decimation=5, initial={dof: 0.012 / coef})
    cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
    assert abs(cm.amplitude[-1] / b.amplitude[0] - 1.0) < 1e-4
    assert abs(cm.frequency[-1] / b.frequency[0] - 1.0) < 1e-4


def test_simulated_cycle_and_start_speed_errors() -> None:
    ws = flanged_wheelset().compile()
    state, period = simulated_cycle(ws, 100.0, initial_amplitude=0.012, settle=4.0)
    assert state.shape == (4,) and 0.1 < period < 0.3
    with pytest.raises(InvalidInputError, match="no sustained limit cycle at speed = 50"):
        simulated_cycle(ws, 50.0, settle=4.0)  # below the linear critical speed 86.07 m/s: decays
    with pytest.raises(InvalidInputError, match="reference"):
        continuation(ws, start_speed=100.0, reference="wheelset.lateral", max_points=1)
    with pytest.raises(InvalidInputError, match="start_speed"):
        continuation(ws, start_speed=-1.0, max_points=1)


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    raises=ConvergenceError,
    reason="open in issue 17: shooting diverges on the flange-bounded cycles, the fixed-step flow's "
    "one-period map being rough below a band of width proportional to the step (limit_cycles.md, "
    "'The shooting on the flange-bounded cycles does not converge: why')",
)
def test_continuation_converges_on_the_flange_bounded_cycle(car: Model) -> None:
    # Open (docs/validation/limit_cycles.md): the settled motion is a band whose width is
    # proportional to the step (periodic in the limit h -> 0: 12.26379 mm, 1.13094 Hz at 25 m/s),
    # and the fixed-step flow's one-period map expands perturbations below that scale about tenfold
    # per period at every step, so the finite-difference Jacobian describes nothing Newton can use.
    # Once the shooting converges here (event-located table nodes and Jenkins transitions, or
    # collocation), this test fails and the acceptance numbers against the continuation can be
    # asserted instead.
    continuation(
        car, start_speed=25.0, start_amplitude=0.0125, steps_per_period=2000, max_points=1, directions=(1,)
    )


def test_cli_start_speed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model_file = tmp_path / "ws.toml"
    flanged_wheelset().save(model_file)
    out = tmp_path / "branch.csv"
    args = [
        "limit-cycles",
        "--model-file",
        str(model_file),
        "--method",
        "continuation",
        "--speeds",
        "288:1080",
    ]
    args += ["--units", "km/h", "--start-speed", "360", "--start-amplitude", "0.012", "--max-points", "1"]
    assert main([*args, "--settle", "4", "--out", str(out)]) == 0
    capsys.readouterr()
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    # One orbit per direction from the simulated start at 360 km/h (100 m/s).
    assert [float(r["speed"]) for r in rows] == pytest.approx([360.0], rel=1e-12)
    assert float(rows[0]["amplitude"]) > 0.0091
    assert main([*args, "--settle-step", "0"]) == 2  # argparse: must be > 0
    assert "settle-step" in capsys.readouterr().err
