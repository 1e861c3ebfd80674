"""The nonlinear studies' helpers (``freightdyn.study.nonlinear``).

The equivalent-viscous car is checked against Caughey's closed-form describing function of an
elasto-plastic (Jenkins) element, written here from the hysteresis loop; the sweeps' speed grid,
the branch-top rule and the random alignment against their definitions. The studies themselves run
end to end in ``tests/test_study_report.py`` (``--quick``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from freightdyn.models import freight, presets
from freightdyn.study.nonlinear import (
    FRICTION_TYPES,
    _Sweep,
    _top_of_branch,
    equivalent_viscous,
    random_alignment,
    run_step,
    sweep_speeds,
)

X = 3.175e-3  # [m] the linear analysis' default amplitude (1/8 in)
OMEGA = 2.0 * math.pi * 2.0  # [rad/s] its default frequency (2 Hz)


def _caughey(break_out: float, stick: float, amplitude: float, omega: float) -> tuple[float, float]:
    """(k_eq [N/m], c_eq [N·s/m]) of a spring ``stick`` in series with a slider ``break_out``.

    Caughey (1960): with x_y = F/k_s below the amplitude X and cos β = 1 − 2 x_y/X, the fundamental
    of the hysteresis loop gives k_eq = (k_s/π)(β − sin 2β / 2) and ω c_eq = (4F/(πX))(1 − x_y/X).
    """
    xy = break_out / stick
    beta = math.acos(1.0 - 2.0 * xy / amplitude)
    k = stick / math.pi * (beta - 0.5 * math.sin(2.0 * beta))
    c = 4.0 * break_out / (math.pi * amplitude) * (1.0 - xy / amplitude) / omega
    return k, c


@pytest.mark.parametrize("model", ["5dof", "9dof"])
def test_equivalent_viscous_keeps_the_linear_matrices_and_has_no_friction(model: str) -> None:
    car = freight.build(presets.ln_hopper(6), model)
    smooth = equivalent_viscous(car)
    assert not [e for e in smooth.to_dict()["elements"] if e["type"] in FRICTION_TYPES]
    for v in (5.0, 20.0, 40.0):
        m0, c0, k0 = car.matrices(v)
        m1, c1, k1 = smooth.matrices(v)
        assert np.array_equal(m0, m1)
        assert np.abs(c1 - c0).max() <= 1e-12 * np.abs(c0).max()
        assert np.abs(k1 - k0).max() <= 1e-12 * np.abs(k0).max()


def test_equivalent_gains_are_caugheys_describing_function() -> None:
    car = freight.build(presets.ln_hopper(6), "5dof")
    elements = {e["name"]: e for e in car.to_dict()["elements"]}
    smooth = {e["name"]: e for e in equivalent_viscous(car).to_dict()["elements"]}
    checked = 0
    for name, e in elements.items():
        if e["type"] != "coulomb_friction":
            continue
        load = e.get("load")
        force = e["break_out"] + (load["friction_coefficient"] * load["static_load"] if load else 0.0)
        k, c = _caughey(force, e["stick_stiffness"], X, OMEGA)
        assert smooth[f"{name}.equivalent_damper"]["damping"] == pytest.approx(c, rel=1e-9)
        assert smooth[f"{name}.equivalent_spring"]["stiffness"] == pytest.approx(k, rel=1e-9)
        checked += 1
    assert checked == 4  # warp, two lateral wedges, roll


def test_sweep_speeds_keep_both_ends_in_either_direction() -> None:
    assert sweep_speeds((30.0, 10.0, 5.0)).tolist() == [30.0, 25.0, 20.0, 15.0, 10.0]
    assert sweep_speeds((10.0, 20.0, 2.5)).tolist() == [10.0, 12.5, 15.0, 17.5, 20.0]
    assert sweep_speeds((10.0, 11.0, 3.0)).tolist() == [10.0]


def test_branch_top_is_the_last_bounded_cycle_before_the_branch_is_lost() -> None:
    v = np.arange(30.0, 75.0, 5.0)
    hunting = np.array([False, True, True, True, False, True, True, False, False])
    stopped = ("", "", "", "", "divergence", "", "", "", "")
    s = _Sweep(v, np.ones(v.size), np.ones(v.size), hunting, stopped)
    top, why = _top_of_branch(s)
    assert top == 45.0 and "divergence at 50.0" in why  # a fresh start above it does not count
    quiet = _Sweep(v, np.ones(v.size), np.ones(v.size), np.zeros(v.size, dtype=bool), ("",) * v.size)
    assert math.isnan(_top_of_branch(quiet)[0])


def test_random_alignment_has_the_rms_and_is_reproducible() -> None:
    rms = 0.04 * 0.0254
    a = random_alignment(800.0, rms, seed=3)
    b = random_alignment(800.0, rms, seed=3)
    y = np.asarray(a["alignment"])
    assert float(np.sqrt(np.mean(y * y))) == pytest.approx(rms, rel=1e-12)
    assert abs(float(y.mean())) < 1e-15
    assert np.array_equal(y, np.asarray(b["alignment"]))
    assert a.distance[-1] >= 800.0 and np.allclose(np.diff(a.distance), a.step)
    assert not np.array_equal(y, np.asarray(random_alignment(800.0, rms, seed=4)["alignment"]))


@pytest.mark.parametrize(("configuration", "speed"), [(6, 8.0), (6, 20.0), (7, 8.0), (7, 14.0), (7, 30.0)])
def test_run_step_is_the_configured_step_or_its_largest_fraction_under_the_stability_limit(
    configuration: int, speed: float
) -> None:
    from freightdyn.simulation import simulate, stable_step
    from freightdyn.study.config import StudyConfig
    from freightdyn.study.nonlinear import STEP_MARGIN

    cfg = StudyConfig()
    model = freight.build(presets.ln_hopper(configuration), "9dof")
    limit = stable_step(model, speed, "rk4-events")
    assert limit is not None
    h = run_step(cfg, model, speed)
    k = round(cfg.simulation_time_step / h)
    assert math.isclose(k * h, cfg.simulation_time_step, rel_tol=1e-12)  # an integer fraction
    assert h <= STEP_MARGIN * limit * (1 + 1e-12)
    if k > 1:  # and the largest such fraction
        assert cfg.simulation_time_step / (k - 1) > STEP_MARGIN * limit
    else:
        assert h == cfg.simulation_time_step
    # the simulator accepts it (its own check refuses a step above the limit before any step)
    simulate(model, speed, duration=10 * h, step=h)
