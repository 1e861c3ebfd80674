"""The nonlinear wheel/rail element through Python: its Jacobian against the linear matrices, the
flange closed form, the statics against the geometry table, errors, and the Rust describing
functions behind ``WheelRailGeometry.linearised``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freightdyn import geometry, profiles
from freightdyn.errors import InvalidInputError, InvalidModelError
from freightdyn.models import Linearization, Model, WheelRailGeometry, wheel_rail_forces

V = 25.0
F11, F22, F23, F33 = 9.0e6, 8.0e6, 1.5e4, 60.0


def wheelset(**kw: object) -> Model:
    m = Model("wheelset")
    m.add_body("ws", lateral=1250.0, yaw=700.0)
    m.add_wheel_rail(
        "contact",
        lateral={"ws.lateral": 1.0},
        yaw={"ws.yaw": 1.0},
        f11=F11,
        f22=F22,
        f23=F23,
        f33=F33,
        rolling_radius=0.42,
        contact_half_spacing=0.75,
        gravitational_yaw_stiffness=-3.0e4,
        **kw,  # type: ignore[arg-type]
    )
    return m


NUMBERS = {
    "conicity": 0.07,
    "gravitational_stiffness": 2.0e5,
    "contact_angle_slope": 9.0,
    "roll_slope": -0.09,
}


@pytest.mark.parametrize("contact", [None, {"creep_law": {"law": "shen_hedrick_elkins"}}])
def test_jacobian_is_the_linear_matrices(contact: dict[str, object] | None) -> None:
    if contact is not None:
        contact = {**contact, "friction_coefficient": 0.3, "axle_load": 1.4e5}
    m = wheelset(**NUMBERS, contact=contact)
    _, c, k = m.matrices(V, Linearization())
    # A saturating law is C¹ but not C² at zero creepage, so its central difference errs at O(h),
    # not O(h²): it takes steps 100 times smaller for the same accuracy (as in the Rust test).
    h = np.array([1e-7, 1e-8, 1e-8, 1e-6, 1e-6, 1e-6]) * (1.0 if contact is None else 0.01)
    states = np.zeros((12, 6))
    for j in range(6):
        states[2 * j, j] = h[j]
        states[2 * j + 1, j] = -h[j]
    q = wheel_rail_forces(m, "contact", states, V).generalised[:, :2]
    jac = np.stack([(q[2 * j] - q[2 * j + 1]) / (2 * h[j]) for j in (0, 1, 3, 4)], axis=1)
    expect = -np.hstack([k, c])
    scale = np.max(np.abs(expect), axis=1, keepdims=True)
    assert np.max(np.abs(jac - expect) / scale) < 1e-6


def test_flange_dead_band_closed_form() -> None:
    m = Model("flange")
    m.add_body("ws", lateral=1250.0, yaw=700.0)
    m.add_wheel_rail(
        "contact",
        lateral={"ws.lateral": 1.0},
        yaw={"ws.yaw": 1.0},
        f11=0.0,
        f22=0.0,
        rolling_radius=0.42,
        contact_half_spacing=0.75,
        contact={"flange": {"clearance": 9.1e-3, "stiffness": 1.46e7}},
    )
    y = np.linspace(-0.02, 0.02, 41)
    states = np.zeros((y.size, 6))
    states[:, 0] = y
    out = wheel_rail_forces(m, "contact", states, V)
    expect = np.where(np.abs(y) > 9.1e-3, -1.46e7 * (y - 9.1e-3 * np.sign(y)), 0.0)
    np.testing.assert_allclose(out.generalised[:, 0], expect, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(out.flange[:, 0], y > 9.1e-3)
    np.testing.assert_array_equal(out.flange[:, 1], y < -9.1e-3)


@pytest.fixture(scope="module")
def table() -> geometry.GeometryTable:
    wheel = profiles.builtin_profile("CONE_1_20")
    rail = profiles.builtin_profile("CROWNED_RAIL")
    return geometry.constraint_table(wheel=wheel, rail=rail, y_min=-0.01, y_max=0.01, y_step=0.0005)


def test_statics_reproduce_the_tables_gravitational_force(table: geometry.GeometryTable) -> None:
    w = 1.4e5
    g = WheelRailGeometry.from_table(table, axle_load=w, per_wheel=True)
    m = Model("tables")
    m.add_body("ws", lateral=1250.0, yaw=700.0)
    m.add_wheel_rail(
        "contact",
        lateral={"ws.lateral": 1.0},
        yaw={"ws.yaw": 1.0},
        f11=0.0,
        f22=0.0,
        rolling_radius=float(table["r_right"][int(np.argmin(np.abs(table.y)))]),
        contact_half_spacing=0.75,
        geometry=g,
        contact={"axle_load": w},
    )
    states = np.zeros((len(table), 6))
    states[:, 0] = table.y
    out = wheel_rail_forces(m, "contact", states, V)
    np.testing.assert_allclose(
        out.generalised[:, 0], w * table["gravitational_force_per_load"], rtol=0, atol=1e-9 * w
    )
    np.testing.assert_allclose(out.normal_force.sum(axis=1) > 0, True)
    # The linear path reads only the difference columns: same matrices with and without them.
    plain = WheelRailGeometry.from_table(table, axle_load=w)
    assert g.linearised(amplitude=0.004) == plain.linearised(amplitude=0.004)
    with pytest.raises(InvalidInputError, match="beyond"):
        wheel_rail_forces(m, "contact", [0.05, 0, 0, 0, 0, 0], V)


def test_linearised_is_the_rust_describing_function() -> None:
    # A cubic Δr = 2λy + c·y³: sinusoidal DF 2λ + (3/4)c·A², Gaussian 2λ + 3c·σ² (Gelb & Vander
    # Velde), on a dense table (piecewise-linear interpolation error ~1e-6 relative).
    y = np.linspace(-0.02, 0.02, 4001)
    lam, cub = 0.05, 400.0
    g = WheelRailGeometry(
        y=tuple(y),
        delta_r=tuple(2 * lam * y + cub * y**3),
        contact_angle_difference=tuple(0.0 * y),
        roll=tuple(-0.06 * y),
        lateral_force=tuple(-1e5 * y),
    )
    a = 0.008
    sin = g.linearised(amplitude=a)
    assert sin["conicity"] == pytest.approx(lam + 0.375 * cub * a**2, rel=1e-5)
    assert sin["roll_slope"] == pytest.approx(-0.06, rel=1e-9)
    assert sin["gravitational_stiffness"] == pytest.approx(1e5, rel=1e-9)
    gau = g.linearised(amplitude=0.004, excitation="gaussian")
    assert gau["conicity"] == pytest.approx(lam + 1.5 * cub * 0.004**2, rel=1e-3)
    with pytest.raises(InvalidInputError):
        g.linearised(amplitude=0.05)


def test_bad_input() -> None:
    m = wheelset(**NUMBERS)
    with pytest.raises(InvalidInputError, match="speed"):
        wheel_rail_forces(m, "contact", np.zeros(6), 0.0)
    with pytest.raises(InvalidInputError, match="yaw"):
        wheel_rail_forces(m, "contact", [0.0, math.nan, 0, 0, 0, 0], V)
    with pytest.raises(InvalidInputError, match="shape"):
        wheel_rail_forces(m, "contact", np.zeros((3, 5)), V)
    with pytest.raises(InvalidModelError, match="no element"):
        wheel_rail_forces(m, "nothing", np.zeros(6), V)
    with pytest.raises(InvalidModelError, match="friction"):
        wheel_rail_forces(wheelset(contact={"creep_law": {"law": "polach"}}), "contact", np.zeros(6), V)
