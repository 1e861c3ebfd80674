"""Continuation against long simulations on a model with a fold of cycles at a finite amplitude.

The refdata's Cooperrider bogie (Vermeulen–Johnson creep, μ = 0.15, axle load 133.64 kN; dead-band
flange δ = 9.1 mm, k₀ = 14.6 MN/m) has a subcritical Hopf point at V_c = 55.097 m/s and its stable
cycles end at a fold near 53.25 m/s, 9.45 mm (docs/validation/limit_cycles.md). The continuation
(shooting and Newton on one period) and the simulator (settled constant-speed runs, ramp-downs
through the fold) integrate the same model independently; issue 17 asks 1 % in amplitude and 0.5 %
in speed. Near a fold the slow passage of a ramp lags by c·r^(2/3) (Riccati normal form
du/dt = a·ε − b·u², u = A − A_f, ε = V − V_f; its solution through Airy's function gives
c = |a₁|·(ab)^(−1/3), a₁ the first zero of Ai), and a collapse threshold A_f − Δ just below the fold
amplitude is crossed earlier by r/(bΔ). b/a is the curvature V''/2 of the continuation's V(A) at the
fold, b the critical Floquet exponent λ = −2·b·u of the stable orbit nearest the fold, measured from
the rate at which a simulation settles onto it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import curve_fit
from scipy.special import ai_zeros

from freightdyn._core import CompiledModel
from freightdyn.analysis import critical_speed
from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation
from freightdyn.errors import ConvergenceError
from freightdyn.hunting import LimitCycleBranch as RampBranch
from freightdyn.hunting import cycle_measures, leading_wheelset, limit_cycle_ramp, rate_extrapolation
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie
from freightdyn.simulation import simulate

V_START = 55.3  # the settled cycle every simulation starts from [m/s] (above V_c: it grows there)
STEP_CONST = 1e-4  # constant-speed runs [s]; the continuation's 500 steps per period are 6.6e-4 s
STEP_RAMP = 2e-4  # ramps [s]


def vj_bogie() -> Model:
    """The builder's bogie with the refdata's Vermeulen–Johnson law (N = 66.82 kN per wheel)."""
    return cooperrider_bogie(creep_saturation=True)


@pytest.fixture(scope="module")
def model() -> CompiledModel:
    return vj_bogie().compile()


def _branch(model: CompiledModel, steps: int, points: int, step: float) -> LimitCycleBranch:
    try:
        return continuation(
            model,
            # The quasi-linear cycle (creep describing function) at 55.11 m/s, where the earlier
            # linear-creep start at 9.5 mm sat: the same orbits along the continuation.
            start_amplitude=0.009965,
            speed_min=45.0,
            speed_max=75.0,
            steps_per_period=steps,
            max_points=points,
            step=step,
            directions=(-1,),
        )
    except ConvergenceError as exc:  # pragma: no cover - reported with what was found
        raise AssertionError(f"continuation stopped: {exc}") from exc


def _fold(b: LimitCycleBranch) -> tuple[float, float]:
    """The fold of the stable branch at finite amplitude (speed [m/s], amplitude [m])."""
    folds = [f for f in b.folds if f[1] > 5e-3]
    assert len(folds) >= 1, b.folds
    return folds[0]


def _settled_state(model: CompiledModel) -> dict[str, dict[str, float]]:
    """The state at the end of a cycle settled at V_START from an 11.5 mm lateral disturbance."""
    _, dof, coef = leading_wheelset(model)
    r = simulate(model, V_START, duration=15.0, step=STEP_CONST, decimation=5, initial={dof: 0.0115 / coef})
    names = list(model.dof_names)
    return {
        "initial": {n: float(x) for n, x in zip(names, r.displacement[-1], strict=True)},
        "initial_velocity": {n: float(x) for n, x in zip(names, r.velocity[-1], strict=True)},
    }


def _run_at(
    model: CompiledModel, speed: float, start: dict[str, dict[str, float]], frequency: float
) -> tuple[float, float, float]:
    """(amplitude [m], frequency [Hz], change over the last 5 cycles) settled at ``speed``."""
    k = leading_wheelset(model)[0]
    h = min(STEP_CONST, 1.0 / (1000.0 * frequency))
    h = 12.0 / math.ceil(12.0 / h)
    spec = start
    names = list(model.dof_names)
    for _ in range(10):
        r = simulate(
            model,
            speed,
            duration=12.0,
            step=h,
            decimation=5,
            initial=spec["initial"],
            initial_velocity=spec["initial_velocity"],
        )
        cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
        drift = abs(cm.amplitude[-1] - cm.amplitude[-6]) / cm.amplitude[-1]
        if drift < 1e-5:
            break
        spec = {
            "initial": {n: float(x) for n, x in zip(names, r.displacement[-1], strict=True)},
            "initial_velocity": {n: float(x) for n, x in zip(names, r.velocity[-1], strict=True)},
        }
    return float(cm.amplitude[-1]), float(cm.frequency[-1]), float(drift)


def _collapse(speed: np.ndarray, amplitude: np.ndarray, threshold: float) -> float:
    """Speed where a ramp's per-cycle amplitude first falls below ``threshold`` [m/s]."""
    j = int(np.flatnonzero(amplitude < threshold)[0])
    f = (amplitude[j - 1] - threshold) / (amplitude[j - 1] - amplitude[j])
    return float(speed[j - 1] + f * (speed[j] - speed[j - 1]))


def _ramp(model: CompiledModel, rate: float) -> RampBranch:
    # Ends past the 1 mm collapse at every rate used here (lag below 5 r^(2/3), decay below 40 s).
    end = 53.25 - 5.0 * rate ** (2.0 / 3.0) - 40.0 * rate - 0.02
    return limit_cycle_ramp(
        model, V_START, end, rate, settle=15.0, initial_amplitude=0.0115, step=STEP_RAMP, decimation=5
    )


def test_fold_at_finite_amplitude_against_settled_runs_and_a_ramp(model: CompiledModel) -> None:
    b = _branch(model, steps=500, points=14, step=0.05)
    v_f, a_f = _fold(b)
    # Subcritical: the fold lies below the linear critical speed (the Hopf point, from the
    # eigenvalues), and its cycle is larger than the flange clearance.
    cs = critical_speed(model, v_min=40.0, v_max=70.0, step=1.0, tolerance=1e-6)
    assert cs is not None
    assert v_f < cs.speed - 1.0 and a_f > 9.1e-3
    # (a) Constant speed, started from the cycle settled at 55.3 m/s: the highest stable orbit of
    # this stretch and the lowest one that settles in a few seconds (critical multiplier < 0.9).
    # Acceptance 1 %; the two integrations agree to about 1e-6, asserted 1e-4.
    stable = np.flatnonzero(b.stable & (b.floquet_max < 0.9))
    pick = [int(stable[np.argmax(b.speed[stable])]), int(stable[np.argmin(b.speed[stable])])]
    assert b.speed[pick[1]] < 54.0
    start = _settled_state(model)
    for i in pick:
        amp, freq, drift = _run_at(model, float(b.speed[i]), start, float(b.frequency[i]))
        assert drift < 1e-5, (b.speed[i], drift)
        assert amp == pytest.approx(b.amplitude[i], rel=1e-4), b.speed[i]
        assert freq == pytest.approx(b.frequency[i], rel=1e-4), b.speed[i]
    # (b) One ramp-down at 0.016 m/s per s through the fold: the cycle follows the stable branch and
    # collapses (below 9 mm, 0.45 mm under the fold's amplitude) late, by the slow-passage lag
    # (about 0.14 m/s, 0.26 %): below the fold, within the acceptance's 0.5 %.
    ramp = _ramp(model, 0.016)
    v9 = _collapse(ramp.speed, ramp.amplitude, 9.0e-3)
    assert v_f * (1 - 0.005) < v9 < v_f
    assert math.isfinite(ramp.point_a) and ramp.point_a < v9  # the 1 mm collapse comes later still


@pytest.mark.slow
def test_slow_passage_through_the_fold_follows_the_two_thirds_law(model: CompiledModel) -> None:
    b = _branch(model, steps=1000, points=30, step=0.02)
    v_f, a_f = _fold(b)
    # The fold and the normal form from the orbits around it: V(A) a parabola through the four orbits
    # of lowest speed within 0.5 mm of the fold (V − V_f = (b/a)·u²).
    cand = np.flatnonzero(np.abs(b.amplitude - a_f) < 5e-4)
    near = cand[np.argsort(b.speed[cand])[:4]]
    p = np.polyfit((b.amplitude[near] - a_f) * 1e3, b.speed[near], 2)
    x = -p[1] / (2.0 * p[0])
    v_fold, a_fold, b_over_a = float(np.polyval(p, x)), a_f + 1e-3 * x, float(p[0])
    assert v_fold == pytest.approx(v_f, abs=2e-3)  # the continuation's own fold estimate
    # b from the critical Floquet exponent λ = −2·b·(A − A_f) of the two stable orbits nearest the
    # fold, measured by simulation: the rate at which an 80 s run from the 55.3 m/s cycle settles
    # onto each (the continuation's multipliers this close to the fold are 0.01–0.02 too near 1; see
    # the docs); b = −Δλ/(2ΔA) between them.
    start = _settled_state(model)
    k = leading_wheelset(model)[0]
    stable = np.flatnonzero(b.stable)
    settled = []
    for i in stable[np.argsort(b.speed[stable])][:2]:
        r = simulate(
            model,
            float(b.speed[i]),
            duration=80.0,
            step=STEP_CONST,
            decimation=5,
            initial=start["initial"],
            initial_velocity=start["initial_velocity"],
        )
        cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
        late = cm.time > 27.0
        t0 = float(cm.time[late][0])

        def settling(t: np.ndarray, a_inf: float, c0: float, lam: float, t0: float = t0) -> np.ndarray:
            return a_inf + c0 * np.exp(lam * (t - t0))

        y = cm.amplitude[late] * 1e3
        guess = (b.amplitude[i] * 1e3, y[0] - b.amplitude[i] * 1e3, -0.1)
        fit = curve_fit(settling, cm.time[late], y, p0=guess)[0]
        assert fit[0] == pytest.approx(b.amplitude[i] * 1e3, rel=1e-5)  # it settles on the orbit
        settled.append((float(fit[0]), float(fit[2])))
    (a0, lam0), (a1, lam1) = settled
    b_nf = -(lam1 - lam0) / (2.0 * (a1 - a0))
    c_nf = -float(ai_zeros(1)[0][0]) * (b_nf * b_nf / b_over_a) ** (-1.0 / 3.0)
    rates = np.array([0.016, 0.004, 0.001])
    ramps = [_ramp(model, float(r)) for r in rates]
    delta = a_fold - 9.0e-3
    v9 = np.array([_collapse(r.speed, r.amplitude, 9.0e-3) for r in ramps])
    v1 = np.array([r.point_a for r in ramps])
    assert (np.diff(v9) > 0).all() and (v9 < v_fold).all()  # late, less so when slower
    # Zero-rate extrapolation (three rates, exponent estimated) against the fold: 0.5 %, for the
    # threshold just below the fold (9 mm) and for the 1 mm of decay towards the stationary state.
    (v0_9, p_9), (v0_1, p_1) = rate_extrapolation(rates, v9), rate_extrapolation(rates, v1)
    assert v0_9 == pytest.approx(v_fold, rel=0.005) and v0_1 == pytest.approx(v_fold, rel=0.005)
    # The raw three-rate exponent carries the O(r) term of the threshold: just below the fold it is
    # crossed earlier than the Riccati blow-up by r/(bΔ) (exponent below 2/3; 0.555 measured), at
    # 1 mm later by r times the ~20 s decay to the stationary state (above 2/3; 0.759 measured).
    assert 0.45 < p_9 < 2.0 / 3.0 < p_1 < 0.9
    # With the normal form's r/(bΔ) removed the exponent is 2/3: 2 % (measured +0.5 % on these rates,
    # b = 0.73 1/(s mm)).
    corrected = v9 - rates / (b_nf * delta * 1e3)
    _, p_c = rate_extrapolation(rates, corrected)
    assert p_c == pytest.approx(2.0 / 3.0, rel=0.02)
    # The lag's coefficient against the normal form's |a₁|·(ab)^(-1/3): 5 %.
    lag = v_fold - corrected
    c_meas = float(np.polyfit(rates ** (2.0 / 3.0), lag, 1)[0])
    assert c_meas == pytest.approx(c_nf, rel=0.05)
    # The slowest ramp along the stable branch, on the continuation's stable orbits between the
    # ramp's start and the fold: 1 %.
    slow = ramps[-1]
    o = np.argsort(slow.speed)
    for j in np.flatnonzero(b.stable & (b.speed > v_fold + 1e-3) & (b.speed < V_START - 0.1)):
        a = float(np.interp(b.speed[j], slow.speed[o], slow.amplitude[o]))
        assert a == pytest.approx(b.amplitude[j], rel=0.01), b.speed[j]
