"""The binding of the integrators on a compiled model (``_core.integrate_model``)."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from freightdyn import _core
from freightdyn.errors import FreightDynError, InvalidInputError

# One mass of 1 kg on a spring of 1 N/m: x = cos t from x = 1 at rest (closed form).
OSCILLATOR = json.dumps(
    {
        "name": "sdof",
        "bodies": [{"name": "m", "dofs": [{"kind": "lateral", "inertia": 1.0}]}],
        "elements": [{"type": "spring", "name": "k", "deflection": {"m.lateral": 1.0}, "stiffness": 1.0}],
    }
)


def run(method: str, **kw: float) -> dict[str, Any]:
    times = np.linspace(0.0, 4.0 * np.pi, 9)
    return _core.integrate_model(
        OSCILLATOR, speed=1.0, initial_state=np.array([1.0, 0.0]), times=times, method=method, **kw
    )


@pytest.mark.parametrize("rtol", [1e-6, 1e-9])
def test_dopri5_follows_the_closed_form_within_the_tolerance(rtol: float) -> None:
    out = run("dopri5", rtol=rtol, atol=rtol)
    states = np.asarray(out["states"])
    t = np.linspace(0.0, 4.0 * np.pi, 9)
    assert states.shape == (9, 2)
    # Global error over two periods: within 20·tol (measured about 8·tol).
    assert np.max(np.abs(states[:, 0] - np.cos(t))) < 20 * rtol
    assert np.max(np.abs(states[:, 1] + np.sin(t))) < 20 * rtol
    assert out["steps"] > 0 and out["rhs_evaluations"] >= 6 * out["steps"]


def test_fixed_step_rk4_needs_whole_steps_and_is_accurate() -> None:
    t = np.linspace(0.0, 4.0 * np.pi, 9)
    step = float(t[1] / 200)
    states = np.asarray(run("rk4", step=step)["states"])
    # RK4 global error ~ T·h⁴/120 (about 2e-10 here).
    assert np.max(np.abs(states[:, 0] - np.cos(t))) < 1e-8
    with pytest.raises(InvalidInputError, match="whole number of fixed steps"):
        run("rk4", step=0.3)


def test_bad_arguments_raise_clear_errors() -> None:
    with pytest.raises(InvalidInputError, match="rtol"):
        run("dopri5", rtol=0.0)
    with pytest.raises(FreightDynError, match="unknown method"):
        run("euler")
    with pytest.raises(FreightDynError, match="initial_state"):
        _core.integrate_model(
            OSCILLATOR, speed=1.0, initial_state=np.zeros(3), times=np.array([0.0, 1.0]), method="dopri5"
        )
    with pytest.raises(InvalidInputError, match="times"):
        _core.integrate_model(
            OSCILLATOR, speed=1.0, initial_state=np.zeros(2), times=np.array([0.0, 0.0]), method="dopri5"
        )
