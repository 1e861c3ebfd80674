"""The axle-torsion terms of the wheel/rail element against a hand derivation (issue 19).

One wheelset with lateral y, yaw ψ and the wheels' relative rotation ϑ (right wheel +ϑ/2) on
conical wheels (conicity λ, rolling radius r₀, contact half spacing l), linear creep f11, f22 per
wheel, restrained by a lateral spring k_y and a yaw spring k_ψ, axle stiffness k_t, wheel polar
inertia I_w. Derived here from the creepages, not from the element's code:

* longitudinal creepage of the right/left wheel ξ_R,L = ∓(λy/r₀ + lψ̇/V + r₀ϑ̇/(2V)), so the creep
  forces F_xR = −F_xL = f11·(λy/r₀ + lψ̇/V + r₀ϑ̇/(2V));
* yaw moment of the two forces at ±l: Q_ψ = −l·F_xR + l·F_xL = −2 l F_xR;
* virtual work of F_x through the wheels' rotations ±δϑ/2 (contact point moving −r₀·δθ):
  Q_ϑ = −r₀(F_xR − F_xL)/2 = −r₀ F_xR;
* kinetic energy I_w(Ω+ϑ̇/2)²/2 + I_w(Ω−ϑ̇/2)²/2 gives the generalised inertia I_w/2;
* lateral creepage η = ẏ/V − ψ on both wheels: Q_y = −2 f22 (ẏ/V − ψ).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from freightdyn.analysis import critical_speed
from freightdyn.models import freight, presets
from freightdyn.study.studies import rigid_wheelset_of, torsion_number

KY, KPSI = 1.0e6, 1.0e6  # [N/m], [N·m/rad]


def _wheelset() -> freight.WheelsetParams:
    ws = presets.ln_hopper(6).wheelset
    return dataclasses.replace(
        ws,
        geometry=None,
        conicity=0.05,
        f23=0.0,
        f33=0.0,
        gravitational_stiffness=0.0,
        gravitational_yaw_stiffness=0.0,
        contact_angle_slope=0.0,
        roll_slope=0.0,
    )


def _hand(ws: freight.WheelsetParams, v: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    f11, f22 = ws.f11 * ws.creep_scale, ws.f22 * ws.creep_scale
    lam, r0, l, kt = ws.conicity, ws.rolling_radius, ws.contact_half_spacing, ws.axle_torsional_stiffness
    m = np.diag([ws.mass, ws.yaw_inertia, 0.5 * ws.wheel_polar_inertia])
    k = np.array(
        [
            [KY, -2.0 * f22, 0.0],
            [2.0 * f11 * l * lam / r0, KPSI, 0.0],
            [f11 * lam, 0.0, kt],
        ]
    )
    c = np.array(
        [
            [2.0 * f22 / v, 0.0, 0.0],
            [0.0, 2.0 * f11 * l * l / v, f11 * l * r0 / v],
            [0.0, f11 * l * r0 / v, f11 * r0 * r0 / (2.0 * v)],
        ]
    )
    return m, c, k


@pytest.mark.parametrize("speed", [5.0, 30.0, 80.0])
def test_torsion_terms_match_the_hand_derivation(speed: float) -> None:
    ws = _wheelset()
    model = freight.flexible_wheelset(ws, lateral_stiffness=KY, yaw_stiffness=KPSI)
    assert model.dof_names == ("wheelset.lateral", "wheelset.yaw", "wheelset.axle_torsion")
    m, c, k = model.matrices(speed)
    hm, hc, hk = _hand(ws, speed)
    for ours, hand in ((m, hm), (c, hc), (k, hk)):
        np.testing.assert_allclose(ours, hand, rtol=1e-12, atol=1e-9 * np.abs(hand).max())


def test_a_stiff_axle_gives_the_rigid_wheelset() -> None:
    """k_t → ∞: the 3 DOF wheelset's critical speed tends to the 2 DOF rigid one's (0.1 %)."""
    ws = dataclasses.replace(_wheelset(), axle_torsional_stiffness=1e12)
    flex = freight.flexible_wheelset(ws, lateral_stiffness=KY, yaw_stiffness=KPSI)
    rigid = rigid_wheelset_of(flex)
    assert rigid.dof_names == ("wheelset.lateral", "wheelset.yaw")
    a = critical_speed(flex, v_max=300.0, tolerance=1e-3)
    b = critical_speed(rigid, v_max=300.0, tolerance=1e-3)
    assert a is not None and b is not None
    assert a.speed == pytest.approx(b.speed, rel=1e-3)


def test_torsion_number_is_the_damping_over_stiffness_ratio() -> None:
    ws = _wheelset()
    v, f = 20.0, 1.5
    hand = ws.f11 * ws.rolling_radius**2 / (2 * v) * (2 * math.pi * f) / ws.axle_torsional_stiffness
    assert torsion_number(ws, f, v) == pytest.approx(hand, rel=1e-14)
    # The element's C_ϑϑ·ω/k_t is the same number.
    _, c, _ = freight.flexible_wheelset(ws, lateral_stiffness=KY, yaw_stiffness=KPSI).matrices(v)
    assert c[2, 2] * 2 * math.pi * f / ws.axle_torsional_stiffness == pytest.approx(hand, rel=1e-12)
