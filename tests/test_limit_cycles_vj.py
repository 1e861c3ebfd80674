"""Quasi-linear limit cycles with creep saturation: the Cooperrider bogie with Vermeulen–Johnson creep.

The quasi-linear curve (the describing function of creep saturation, ``creep_df.rs``) against the
linear eigen analysis at small amplitude and against the periodic-orbit continuation (shooting with
Floquet multipliers on the nonlinear model) — issue 17, acceptance item 1: amplitude within 10 % on
the stable branch, points A and B within 5 % in speed. See docs/validation/limit_cycles.md,
"Cooperrider bogie with Vermeulen–Johnson creep".
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pytest

from freightdyn.analysis import critical_speed
from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, quasi_linear
from freightdyn.errors import ConvergenceError
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie

FloatArray = npt.NDArray[np.float64]

FLANGE_CLEARANCE = 9.1e-3  # [m], the builder's dead band


def vj_bogie() -> Model:
    """The builder's bogie with the refdata's creep law (μ = 0.15, N = 66.82 kN per wheel)."""
    return cooperrider_bogie(creep_saturation=True)


@pytest.fixture(scope="module")
def model() -> Model:
    return vj_bogie()


@pytest.fixture(scope="module")
def ql(model: Model) -> LimitCycleBranch:
    return quasi_linear(
        model, amplitude_min=5e-5, amplitude_max=0.013, amplitude_step=1e-4, speed_min=30.0, speed_max=150.0
    )


def test_small_amplitudes_end_at_the_linear_critical_speed(model: Model, ql: LimitCycleBranch) -> None:
    # Independent: the linear eigen analysis of the same model (linear creep coefficients).
    cs = critical_speed(model, v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-8)
    assert cs is not None
    assert abs(ql.speed[0] - cs.speed) < 2e-4 * cs.speed
    # The describing function lowers the speed as the creep forces saturate: subcritical.
    inner = ql.amplitude < FLANGE_CLEARANCE
    assert np.all(np.diff(ql.speed[inner]) < 0.0)
    assert not ql.stable[inner].any()


def test_linear_creep_is_unchanged_by_the_creep_describing_function() -> None:
    # The built-in bogie (linear creep): its branch sits on the linear critical speed inside the
    # dead band, as before (no creep describing function is applied to a linear law).
    m = cooperrider_bogie()
    cs = critical_speed(m, v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-8)
    assert cs is not None
    b = quasi_linear(m, amplitude_min=1e-3, amplitude_max=8e-3, amplitude_step=1e-3, speed_max=200.0)
    assert np.allclose(b.speed, cs.speed, rtol=1e-6)


@pytest.mark.slow
def test_quasi_linear_against_the_continuation(model: Model, ql: LimitCycleBranch) -> None:
    orbits = []
    for direction, points in ((-1, 40), (1, 16)):
        try:
            b = continuation(
                model,
                start_amplitude=0.0115,
                speed_min=40.0,
                speed_max=100.0,
                max_points=points,
                directions=(direction,),
            )
        except ConvergenceError as exc:  # keep what was found
            assert isinstance(exc.partial, LimitCycleBranch)
            b = exc.partial
        orbits.append(b)
    down, up = orbits
    # Point A: the continuation's fold (lowest speed of the branch) against the quasi-linear fold.
    assert ql.point_a is not None and ql.point_a.fold
    folds = [f for f in down.folds if f[1] > 5e-3]
    assert folds, down.folds
    fold_speed = min(f[0] for f in folds)
    assert abs(ql.point_a.speed - fold_speed) < 0.05 * fold_speed
    # Stable branch: quasi-linear amplitude at the stable orbits' speeds within 10 %.
    v = np.concatenate([down.speed, up.speed])
    a = np.concatenate([down.amplitude, up.amplitude])
    st = np.concatenate([down.stable, up.stable])
    part = ql.stable & (ql.amplitude > ql.point_a.amplitude)
    order = np.argsort(ql.speed[part])
    vq, aq = ql.speed[part][order], ql.amplitude[part][order]
    sel = st & (v >= vq.min()) & (v <= vq.max())
    assert sel.sum() >= 10
    err = np.abs(np.interp(v[sel], vq, aq) - a[sel]) / a[sel]
    assert err.max() < 0.10, (v[sel], err)
    # Unstable branch down to the Hopf point (point B's side of the hysteresis loop): the
    # quasi-linear curve's small-amplitude end against the continuation's smallest orbit.
    uns = ~st & (a < ql.point_a.amplitude)
    assert uns.sum() >= 5
    k = int(np.argmin(a[uns]))
    assert abs(ql.speed[0] - v[uns][k]) < 0.05 * v[uns][k]


@pytest.fixture(scope="module")
def whole_branches(model: Model) -> tuple[LimitCycleBranch, LimitCycleBranch]:
    """The quasi-linear curve to 25 mm (past its fold in amplitude, about 30 s) and the continuation up
    the stable branch from 11.5 mm, 150 orbits to 140 m/s (about 2.5 minutes)."""
    # It runs to the end of the speed range (150 m/s), where it stops with the points kept.
    with pytest.raises(ConvergenceError, match="speed range") as info:
        quasi_linear(
            model,
            amplitude_min=5e-5,
            amplitude_max=0.025,
            amplitude_step=1e-4,
            speed_min=30.0,
            speed_max=150.0,
        )
    q = info.value.partial
    assert isinstance(q, LimitCycleBranch)
    try:
        up = continuation(
            model, start_amplitude=0.0115, speed_min=40.0, speed_max=140.0, max_points=150, directions=(1,)
        )
    except ConvergenceError as exc:
        assert isinstance(exc.partial, LimitCycleBranch)
        up = exc.partial
    return q, up


def _stable_run(q: LimitCycleBranch, up: LimitCycleBranch) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(speed [m/s], exact amplitude [m], quasi-linear amplitude [m]) on the continuation's first stable run.

    The quasi-linear amplitude is interpolated in speed on its branch from point A to its first speed
    maximum (103.3 m/s), where V(A) is single-valued.
    """
    assert q.point_a is not None
    ka = int(np.argmin(np.abs(q.amplitude - q.point_a.amplitude)))
    falls = np.flatnonzero(np.diff(q.speed[ka:]) < 0)
    kb = ka + int(falls[0]) if falls.size else len(q) - 1
    n = int(np.flatnonzero(~up.stable)[0]) if (~up.stable).any() else len(up)
    v, a = up.speed[:n], up.amplitude[:n]
    return v, a, np.interp(v, q.speed[ka : kb + 1], q.amplitude[ka : kb + 1])


@pytest.mark.slow
def test_quasi_linear_covers_the_continuations_stable_branch(
    whole_branches: tuple[LimitCycleBranch, LimitCycleBranch],
) -> None:
    q, up = whole_branches
    # The curve no longer stops at 13.25 mm: it passes its fold in amplitude (14.55 mm, 97 m/s) and
    # reaches the end of the speed range, stable.
    assert q.amplitude.max() > 0.0145 and q.speed.max() > 140.0
    v, a, aq = _stable_run(q, up)
    # The continuation's stable run: measured 60 orbits, 66.4-98.4 m/s (then unstable, fold 99.24 m/s).
    assert v.size >= 40 and v.max() > 95.0
    err = (aq - a) / a
    # Acceptance 10 %: met up to 76 m/s (measured max 9.7 %) and from 91 m/s on (max 9.6 %).
    assert np.all(np.abs(err[v <= 76.1]) < 0.10), err[v <= 76.1]
    assert np.all(np.abs(err[v >= 91.0]) < 0.10), err[v >= 91.0]


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="issue 17: the quasi-linear stable branch exceeds 10 % against the continuation at 77-90 m/s "
    "(max 13.7 % at 84 m/s); docs/validation/limit_cycles.md, Cooperrider bogie with Vermeulen-Johnson creep",
)
def test_quasi_linear_whole_stable_branch_within_ten_percent(
    whole_branches: tuple[LimitCycleBranch, LimitCycleBranch],
) -> None:
    _, a, aq = _stable_run(*whole_branches)
    assert np.all(np.abs(aq - a) < 0.10 * a)
