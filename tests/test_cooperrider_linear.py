"""The Cooperrider builder against the literature-form equations of ``cooperrider_reference``.

The reference writes the README's force laws wheel by wheel (creepages of conical wheels,
Vermeulen–Johnson saturation, dead-band flange) and the suspension spring by spring; its linear
model is the finite-difference Jacobian at the stationary solution, its eigenvalues numpy's. The
builder goes through freightdyn's elements and analysis. Tolerances are stated at each assert.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import cooperrider_reference as ref
from freightdyn.analysis import critical_speed
from freightdyn.hunting import limit_cycle_branch
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie
from freightdyn.models.vehicles import vehicle
from freightdyn.simulation import simulate

# freightdyn's DOF order → the reference's (y1, ψ1, y2, ψ2, yf, ψf, φf).
ORDER = (
    "leading_wheelset.lateral",
    "leading_wheelset.yaw",
    "trailing_wheelset.lateral",
    "trailing_wheelset.yaw",
    "frame.lateral",
    "frame.yaw",
    "frame.roll",
)


def _permutation(model: Model) -> list[int]:
    names = list(model.dof_names)
    return [names.index(n) for n in ORDER]


def _saturating(flange: bool = True) -> Model:
    """The builder with the refdata's Vermeulen–Johnson law (μ = 0.15, N = 66.82 kN per wheel)."""
    return cooperrider_bogie(flange=flange, creep_saturation=True)


def test_parameters_match_params_toml() -> None:
    # A transcription check of the builder against refdata/cooperrider/params.toml through the
    # compiled description (values as printed there; f11, f22 = G·π·a_e·b_e/φ, /ψ).
    d = cooperrider_bogie().to_dict()
    p = ref.Params()
    el = {e["name"]: e for e in d["elements"]}
    c = el["leading_wheelset.contact"]
    assert c["creep"]["f11"] == pytest.approx(p.f11, rel=1e-14)
    assert c["creep"]["f22"] == pytest.approx(p.f22, rel=1e-14)
    assert (c["conicity"], c["rolling_radius"], c["contact_half_spacing"]) == (p.lam, p.r0, p.a)
    assert el["leading_wheelset.primary_lateral"]["stiffness"] == pytest.approx(2 * p.k1, rel=1e-15)
    assert el["leading_wheelset.primary_yaw"]["stiffness"] == pytest.approx(2 * p.k2 * p.d1**2, rel=1e-15)
    assert el["frame.roll_primary"]["stiffness"] == pytest.approx(4 * p.k3 * p.d1**2, rel=1e-15)
    assert el["frame.roll_secondary"]["stiffness"] == pytest.approx(2 * p.k5 * p.d2**2, rel=1e-15)
    assert el["frame.roll_damper"]["damping"] == pytest.approx(2 * p.c1 * p.d2**2, rel=1e-15)
    assert el["frame.secondary_lateral"]["stiffness"] == pytest.approx(2 * p.k4, rel=1e-15)
    assert el["frame.secondary_damper"]["damping"] == pytest.approx(2 * p.c2, rel=1e-15)
    assert el["leading_wheelset.flange"]["gap"] == p.delta
    assert el["leading_wheelset.flange"]["stiffness"] == p.k0
    inertia = {(b["name"], q["kind"]): q["inertia"] for b in d["bodies"] for q in b["dofs"]}
    assert inertia[("leading_wheelset", "lateral")] == p.mw and inertia[("leading_wheelset", "yaw")] == p.iw
    assert inertia[("frame", "lateral")] == p.mf and inertia[("frame", "yaw")] == p.i_f
    assert inertia[("frame", "roll")] == p.ifx
    # The saturating variant: the refdata's μ and normal load in every wheel/rail element's contact,
    # and built-in vehicle "cooperrider" configuration 3 is that bogie with its flange.
    sat = cooperrider_bogie(creep_saturation=True).to_dict()
    for e in sat["elements"]:
        if e["type"] == "wheel_rail":
            assert e["contact"] == {
                "creep_law": {"law": "vermeulen_johnson"},
                "friction_coefficient": p.mu,
                "axle_load": 2.0 * p.n,
            }
    assert "contact" not in c
    assert vehicle("cooperrider", 3).to_dict() == sat


@pytest.mark.parametrize("v", [20.0, 55.0, 90.0])
def test_eigenvalues_match_the_literature_form(v: float) -> None:
    model = cooperrider_bogie()
    perm = _permutation(model)
    n = len(perm)
    idx = perm + [n + i for i in perm]
    ours = model.state_matrices([v])[0][np.ix_(idx, idx)]
    theirs = ref.jacobian(v, ref.Params())
    # The saturating law's Jacobian by central differences (error O(h), h = 1e-12): 1e-6 relative.
    np.testing.assert_allclose(ours, theirs, rtol=1e-6, atol=1e-6 * np.abs(theirs).max())
    lo = np.sort_complex(np.linalg.eigvals(ours))
    lt = np.sort_complex(np.linalg.eigvals(theirs))
    assert np.max(np.abs(lo - lt)) < 1e-6 * np.max(np.abs(lt))


def test_critical_speed_matches_the_literature_form() -> None:
    cs = critical_speed(cooperrider_bogie(), v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-7)
    assert cs is not None
    v_lin = ref.critical_speed(ref.Params(saturation=False), v_lo=40.0, step=5.0)
    v_sat = ref.critical_speed(ref.Params(), v_lo=40.0, step=5.0)
    # Linear law: exact Jacobian, both bisections to 1e-7 m/s or better.
    assert cs.speed == pytest.approx(v_lin, abs=1e-6)
    # Saturating law's finite-difference Jacobian: measured 1.2e-8 m/s off.
    assert cs.speed == pytest.approx(v_sat, abs=1e-6)
    assert cs.frequency == pytest.approx(ref.hopf_frequency(v_lin, ref.Params(saturation=False)), rel=1e-6)
    # The documented numbers (docs/validation/stability.md), to their printed digits.
    assert cs.speed == pytest.approx(55.097, abs=5e-4)
    assert cs.frequency == pytest.approx(3.164, abs=5e-4)


def test_vermeulen_johnson_law_of_the_element_matches_the_readme() -> None:
    # The element's law against the README's formula at creepages from linear to full sliding.
    p = ref.Params()
    for xi in (1e-5, 1e-4, 1e-3, 3e-3, 1e-2):
        fx, fy = ref.creep_force(p, xi, -0.5 * xi)
        lin = math.hypot(p.f11 * xi, p.f22 * 0.5 * xi)
        u = lin / (p.mu * p.n)
        fr = p.mu * p.n * (u - u * u / 3 + u**3 / 27) if u < 3 else p.mu * p.n
        assert math.hypot(fx, fy) == pytest.approx(fr, rel=1e-12)
        assert fx / fy == pytest.approx(-2.0 * p.f11 / p.f22, rel=1e-12)


@pytest.mark.parametrize(("v", "y0"), [(60.0, 0.1), (50.0, 0.005)])
def test_nonlinear_run_matches_scipy_on_the_literature_form(v: float, y0: float) -> None:
    # Seydel's initial state y1(0) = y0, the rest 0; the simulator (RK4 with events, h = 1e-4 s)
    # against solve_ivp (RK45, rtol 1e-8) on the reference's right-hand side over 1 s.
    model = _saturating()
    r = simulate(model, v, duration=1.0, step=1e-4, decimation=10, initial={"leading_wheelset.lateral": y0})
    perm = _permutation(model)
    x0 = np.zeros(14)
    x0[ref.Y1] = y0
    p = ref.Params()
    sol = solve_ivp(
        lambda t, x: ref.rhs(x, v, p), (0.0, 1.0), x0, method="RK45", rtol=1e-8, atol=1e-11, t_eval=r.time
    )
    assert sol.success
    ours = r.displacement[:, perm]
    scale = float(np.max(np.abs(sol.y[:7].T)))
    # Agreement to 1e-4 of the motion's size: measured 3.8e-5 from y1(0) = 0.1 m (flange impacts
    # at the fixed step) and below 1e-5 from 5 mm inside the dead band.
    assert float(np.max(np.abs(ours - sol.y[:7].T))) < 1e-4 * scale


def test_point_a_bracket_of_the_saturating_bogie() -> None:
    # Speed stepping down from the cycle at 70 m/s (docs/validation/simulation.md): the cycle
    # survives at 53.5 m/s and is lost at 53.0 m/s; the continuation's fold is 53.255 m/s. The
    # bracket was checked independently with solve_ivp (see the slow test below).
    b = limit_cycle_branch(_saturating(), [70.0, 53.5, 53.0], dwell=10.0, window=3.0, step=1e-3, decimation=2)
    assert b.hunting.tolist() == [True, True, False]
    # Documented amplitudes (leading wheelset, final 3 s) to their printed digits.
    assert b.amplitude[0] == pytest.approx(11.51e-3, abs=5e-6)
    assert b.amplitude[1] == pytest.approx(9.64e-3, abs=5e-6)
    assert b.point_a == 53.5


@pytest.mark.slow
def test_point_a_bracket_with_scipy_on_the_literature_form() -> None:
    # The independent equations, started from freightdyn's cycle at 70 m/s, then stepped down as
    # the sweep does: 10 s at 54, 20 s at 53.5 and 20 s at 53.0 m/s. The cycle keeps its size at
    # 53.5 (measured ratio 1.0000, 9.642 mm) and decays at 53.0 (0.69). About 90 s.
    model = _saturating()
    perm = _permutation(model)
    r = simulate(
        model, 70.0, duration=10.0, step=1e-4, decimation=10, initial={"leading_wheelset.lateral": 5e-3}
    )
    x = np.concatenate([r.displacement[-1, perm], r.velocity[-1, perm]])
    p = ref.Params()
    ratio, amp = {}, {}
    for v, duration in ((54.0, 10.0), (53.5, 20.0), (53.0, 20.0)):
        sol = solve_ivp(
            lambda t, s, v=v: ref.rhs(s, v, p),
            (0.0, duration),
            x,
            method="RK45",
            rtol=1e-8,
            atol=1e-11,
            dense_output=True,
        )
        y1 = sol.sol(np.arange(duration - 3.0, duration, 1e-3))[ref.Y1]
        third = y1.size // 3
        ratio[v] = float(np.abs(y1[-third:]).max() / np.abs(y1[:third]).max())
        amp[v] = float(np.abs(y1).max())
        x = sol.y[:, -1]
    assert ratio[53.5] > 0.99 and amp[53.5] == pytest.approx(9.64e-3, abs=5e-6)
    assert ratio[53.0] < 0.9


@pytest.mark.parametrize(
    ("change", "documented"),
    [({"d1": 0.978}, 68.671), ({"b": 1.074 * 1.313}, 68.654), ({"lam": 0.05 * 0.666}, 68.645)],
)
def test_readings_that_reach_the_published_hopf_point(change: dict[str, float], documented: float) -> None:
    # docs/validation/stability.md: single changes that move V_c to about 68.66 m/s. The builder's
    # description changed accordingly against the reference with the same change, and the
    # documented value to its printed digits.
    d = cooperrider_bogie().to_dict()
    p = ref.Params().with_(**change)
    for e in d["elements"]:
        if e["type"] == "wheel_rail":
            e["conicity"] = p.lam
        if e["name"].endswith("primary_lateral"):
            e["deflection"]["frame.yaw"] = math.copysign(p.b, e["deflection"]["frame.yaw"])
        if e["name"].endswith("primary_yaw"):
            e["stiffness"] = 2 * p.k2 * p.d1**2
        if e["name"] == "frame.roll_primary":
            e["stiffness"] = 4 * p.k3 * p.d1**2
    cs = critical_speed(Model.from_dict(d), v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-7)
    assert cs is not None
    assert cs.speed == pytest.approx(
        ref.critical_speed(p.with_(saturation=False), v_lo=40.0, step=5.0), abs=1e-6
    )
    assert cs.speed == pytest.approx(documented, abs=5e-4)
