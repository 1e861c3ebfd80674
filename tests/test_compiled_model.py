"""The compiled-model handle: compiled once, reused by every analysis; parameters and overrides."""

from __future__ import annotations

import numpy as np
import pytest

from freightdyn import _core
from freightdyn.analysis import critical_speed, eigen
from freightdyn.errors import InvalidModelError
from freightdyn.models import Linearization, presets
from freightdyn.models.builders import restrained_wheelset
from freightdyn.models.freight import build


def test_model_compiles_once_and_recompiles_after_a_change() -> None:
    m = restrained_wheelset()
    c = m.compile()
    assert isinstance(c, _core.CompiledModel)
    assert m.compile() is c
    assert c.dof_names == list(m.dof_names)
    m.add_spring("extra", {c.dof_names[0]: 1.0}, 1.0e5)
    assert m.compile() is not c
    assert "extra" in m.compile().element_names


def test_analyses_accept_the_compiled_model() -> None:
    m = build(presets.ln_hopper(6), "9dof")
    c = m.compile()
    speeds = np.linspace(5.0, 30.0, 6)
    a = eigen(m, speeds)
    b = eigen(c, speeds)
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
    cs_a = critical_speed(m, v_min=5.0, v_max=40.0)
    cs_b = critical_speed(c, v_min=5.0, v_max=40.0)
    assert cs_a is not None and cs_b is not None
    assert cs_a.speed == cs_b.speed


def test_with_parameter_equals_rebuilding_with_the_changed_value() -> None:
    m = restrained_wheelset()
    spring = "lateral_restraint"
    data = m.to_dict()
    element = next(e for e in data["elements"] if e["name"] == spring)
    changed = m.with_parameter(f"{spring}.stiffness", 2.0 * element["stiffness"])
    element["stiffness"] *= 2.0
    rebuilt = type(m).from_dict(data)
    np.testing.assert_array_equal(changed.matrices(20.0)[2], rebuilt.matrices(20.0)[2])
    assert not np.array_equal(changed.matrices(20.0)[2], m.matrices(20.0)[2])
    # Nested fields of an element: the creep coefficients of the wheel/rail element.
    f22 = m.with_parameter("contact.creep.f22", 1.0e6).to_dict()["elements"][2]["creep"]["f22"]
    assert f22 == 1.0e6
    with pytest.raises(InvalidModelError, match=r"nothing\.stiffness"):
        m.with_parameter("nothing.stiffness", 1.0)


def test_conicity_override_is_the_report_case_c() -> None:
    # Case (c) imposes λ = 0.2 on every wheelset while the other geometry gains stay at the case's
    # amplitude: the Python case (parameters replaced) and the Rust override must agree.
    cases = presets.report_cases()
    c = cases["c"]
    car = presets.ln_hopper(6)
    by_params = critical_speed(build(c.apply(car), "9dof"), linearization=c.linearization)
    lin = Linearization(
        amplitude=c.linearization.amplitude,
        frequency=c.linearization.frequency,
        overrides={"*.conicity": 0.2},
    )
    by_override = critical_speed(build(car, "9dof"), linearization=lin)
    assert by_params is not None and by_override is not None
    assert by_override.speed == pytest.approx(by_params.speed, abs=2 * by_params.tolerance)


def test_unknown_override_names_the_key() -> None:
    m = build(presets.ln_hopper(6), "9dof")
    with pytest.raises(InvalidModelError, match="colour"):
        eigen(m, [10.0], Linearization(overrides={"*.colour": 1.0}))
