"""The report's model hierarchy built from the one description: sizes, limits, consistency."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from freightdyn.analysis import critical_speed, eigen
from freightdyn.errors import InvalidInputError, InvalidModelError
from freightdyn.models import Linearization
from freightdyn.models.builders import restrained_wheelset
from freightdyn.models.freight import MODELS, build, flexible_wheelset
from freightdyn.models.presets import LN_HOPPER_CONFIGURATIONS, flat_car, ln_hopper, report_cases


@pytest.mark.parametrize("name", list(MODELS))
def test_model_sizes_and_positive_definite_mass(name: str) -> None:
    m = build(ln_hopper(6), name)
    assert len(m.dof_names) == MODELS[name]
    mass, _, _ = m.matrices(20.0)
    np.testing.assert_allclose(mass, mass.T)
    assert np.all(np.linalg.eigvalsh(mass) > 0.0)


@pytest.mark.parametrize("config", sorted(LN_HOPPER_CONFIGURATIONS))
def test_every_configuration_builds_and_has_a_critical_speed(config: int) -> None:
    cs = critical_speed(build(ln_hopper(config), "9dof"), v_min=1.0, v_max=150.0, step=2.0, tolerance=0.05)
    assert cs is not None and 1.0 < cs.speed < 150.0


def critical(model_name: str, **changes: object) -> float:
    cs = critical_speed(
        build(ln_hopper(6).with_(**changes), model_name), v_min=1.0, v_max=120.0, step=1.0, tolerance=1e-3
    )
    assert cs is not None
    return cs.speed


def test_generalized_truck_tends_to_roller_bearing_truck() -> None:
    # Stiff pedestals make the wheelsets move with the frame: 17 DOF → 9 DOF, 11 DOF → 5 DOF.
    stiff = {
        "primary_lateral_stiffness": 1e12,
        "primary_yaw_stiffness": 1e12,
        "axle_torsional_stiffness": 1e12,
    }
    assert critical("17dof", **stiff) == pytest.approx(critical("9dof"), rel=1e-3)
    assert critical("11dof", **stiff) == pytest.approx(critical("5dof"), rel=1e-3)


def test_rigid_body_and_axle_limits() -> None:
    # A stiff two-mass body is the rigid body (19 → 17); a stiff axle is a rigid one (23 → 19).
    assert critical("19dof", bending_stiffness=1e13, torsional_stiffness=1e13) == pytest.approx(
        critical("17dof"), rel=1e-3
    )
    assert critical("23dof", axle_torsional_stiffness=1e13) == pytest.approx(critical("19dof"), rel=1e-3)


def test_creep_scale_moves_a_conical_car_critical_speed() -> None:
    # The report (ch. 3, "Creep Coefficients"): with conical wheels the critical speed rises with the
    # creep coefficients. Check the direction, not the report's proportionality (other parameters).
    assert critical("9dof", creep_scale=0.5) < critical("9dof", creep_scale=1.0)


def test_flexible_wheelset_tends_to_rigid() -> None:
    # The rigid builder has creep f11, f22 and conicity only: compare like with like.
    ws = replace(
        ln_hopper(6).wheelset,
        geometry=None,
        f23=0.0,
        f33=0.0,
        gravitational_stiffness=0.0,
        gravitational_yaw_stiffness=0.0,
        contact_angle_slope=0.0,
        roll_slope=0.0,
    )
    rigid = restrained_wheelset(
        mass=ws.mass,
        yaw_inertia=ws.yaw_inertia,
        lateral_stiffness=1e6,
        yaw_stiffness=2e6,
        f11=ws.f11,
        f22=ws.f22,
        conicity=ws.conicity,
        rolling_radius=ws.rolling_radius,
        contact_half_spacing=ws.contact_half_spacing,
    )
    v_rigid = critical_speed(rigid, v_min=1.0, v_max=400.0, step=2.0, tolerance=1e-3)
    flex = flexible_wheelset(
        replace(ws, axle_torsional_stiffness=1e12),
        lateral_stiffness=1e6,
        yaw_stiffness=2e6,
    )
    v_flex = critical_speed(flex, v_min=1.0, v_max=400.0, step=2.0, tolerance=1e-3)
    assert v_rigid is not None and v_flex is not None
    assert v_flex.speed == pytest.approx(v_rigid.speed, rel=1e-3)


def test_axle_torsion_creep_terms() -> None:
    # Q_ϑ = (r0/2)(F_xL − F_xR) with F_xR = −F_xL = f11 (λ y/r0 + l ψ̇/V + r0 ϑ̇/(2V)) (docs).
    ws = ln_hopper(6).wheelset
    m = flexible_wheelset(ws, lateral_stiffness=0.0, yaw_stiffness=0.0)
    v = 20.0
    _, c, k = m.matrices(v)
    f11, lam, r0, l = ws.f11, ws.conicity, ws.rolling_radius, ws.contact_half_spacing
    assert k[2, 0] == pytest.approx(f11 * lam, rel=1e-14)
    assert k[2, 2] == pytest.approx(ws.axle_torsional_stiffness, rel=1e-14)
    assert c[2, 2] == pytest.approx(f11 * r0**2 / (2 * v), rel=1e-14)
    assert c[1, 2] == c[2, 1] == pytest.approx(f11 * l * r0 / v, rel=1e-14)


def test_flat_car_and_bad_inputs() -> None:
    assert len(build(flat_car(loaded=True), "23dof").dof_names) == 23
    with pytest.raises(InvalidInputError):
        build(ln_hopper(6), "12dof")
    with pytest.raises(InvalidInputError):
        ln_hopper(0)
    with pytest.raises(InvalidInputError):
        ln_hopper(6).with_(wingspan=3.0)
    with pytest.raises(InvalidInputError, match="half_mass_offset"):
        build(ln_hopper(6).with_(half_mass_offset=10.0), "19dof")


def test_eigen_residuals_23dof() -> None:
    modes = eigen(build(ln_hopper(7), "23dof"), np.linspace(2.0, 60.0, 30))
    assert np.max(modes.residuals) < 1e-10


def test_new_wheel_preset_takes_its_geometry_from_the_profiles() -> None:
    ws = ln_hopper(6).wheelset
    # A 1:20 cone on a crowned head: conicity a little above the taper (wheelset roll raises it,
    # taper/(1 − taper·r0/l) for a knife-edge rail ≈ 0.0515), restoring lateral gravitational
    # stiffness, destabilising (negative) yaw gravitational stiffness, contacts ~1.48 m apart.
    assert 0.05 < ws.conicity < 0.055
    assert ws.gravitational_stiffness > 0.0
    assert ws.gravitational_yaw_stiffness < 0.0
    assert 0.72 < ws.contact_half_spacing < 0.76
    assert ws.rolling_radius == pytest.approx(0.4191, abs=1e-3)


def test_tabulated_geometry_is_linearised_at_the_operating_amplitude() -> None:
    # The new-wheel preset carries its constraint functions: the linearisation evaluates them at
    # its own amplitude, and gives the same matrices as the numbers the table yields there.
    p = ln_hopper(6)
    geometry = p.wheelset.geometry
    assert geometry is not None
    for amplitude in (1.0e-3, 3.175e-3, 6.0e-3):
        lin = Linearization(amplitude=amplitude)
        numbers = geometry.linearised(amplitude=amplitude)
        tabulated = build(p, "17dof").matrices(20.0, lin)
        fixed = build(p.with_(**numbers), "17dof").matrices(20.0, lin)
        assert p.with_(**numbers).wheelset.geometry is None
        for a, b in zip(tabulated, fixed, strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9 * np.abs(a).max())
    # The 1:20 cone's conicity hardly depends on amplitude; the roll slope is close to −λ/l.
    n1 = geometry.linearised(amplitude=1.0e-3)
    assert n1["roll_slope"] == pytest.approx(-n1["conicity"] / p.wheelset.contact_half_spacing, rel=0.05)
    # Beyond the table (±15 mm) the linearisation refuses.
    with pytest.raises(InvalidModelError, match="amplitude"):
        build(p, "9dof").matrices(20.0, Linearization(amplitude=0.02))


def test_report_linearisation_cases() -> None:
    cases = report_cases()
    assert set(cases) == {"a", "b", "c"}
    assert cases["b"].linearization.amplitude < cases["a"].linearization.amplitude
    assert cases["b"].linearization.frequency < cases["a"].linearization.frequency
    p = ln_hopper(6)
    c = cases["c"].apply(p)
    assert c.wheelset.conicity == 0.2 and c.wheelset.geometry is None
    # Case (c) keeps the other geometry gains at its amplitude.
    assert p.wheelset.geometry is not None
    small = p.wheelset.geometry.linearised(amplitude=cases["c"].linearization.amplitude)
    assert c.wheelset.gravitational_stiffness == small["gravitational_stiffness"]
    assert cases["a"].apply(p) is p
    speeds = [
        critical_speed(build(case.apply(p), "9dof"), v_min=1.0, v_max=80.0, linearization=case.linearization)
        for case in cases.values()
    ]
    assert all(s is not None for s in speeds)
