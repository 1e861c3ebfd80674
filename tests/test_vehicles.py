"""The built-in vehicles built by the core: by name, `freightdyn init`, the presets' friction."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from freightdyn.analysis import critical_speed
from freightdyn.cli import main
from freightdyn.errors import InvalidInputError
from freightdyn.models import Linearization, Model
from freightdyn.models.freight import MODELS, build
from freightdyn.models.presets import ln_hopper
from freightdyn.models.vehicles import built_in_vehicles, vehicle

DOFS = {"restrained-wheelset": 2, "rigid-truck": 2, "interconnected-truck": 4, "cooperrider": 7}


def test_every_built_in_vehicle_builds_by_name() -> None:
    names = {v.name for v in built_in_vehicles()}
    assert names == {"ln-hopper", "flat-car", *DOFS}
    for v in built_in_vehicles():
        if v.freight_car:
            for model, n in MODELS.items():
                assert len(vehicle(v.name, v.configurations, model).dof_names) == n
        else:
            assert len(vehicle(v.name).dof_names) == DOFS[v.name]
    # By name and from the Python parameters: the same car (the parameters cross as JSON, so to
    # the last bits of the float parser).
    by_name, by_params = vehicle("ln-hopper", 6, "17dof"), build(ln_hopper(6), "17dof")
    assert by_name.element_names == by_params.element_names
    for a, b in zip(by_name.matrices(20.0), by_params.matrices(20.0), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-14 * np.abs(a).max())


def test_unknown_vehicle_configuration_and_model() -> None:
    with pytest.raises(InvalidInputError, match="built-in vehicles: ln-hopper"):
        vehicle("tank-car")
    with pytest.raises(InvalidInputError, match=r"1\.\.8"):
        vehicle("ln-hopper", 9)
    with pytest.raises(InvalidInputError, match="12dof"):
        vehicle("ln-hopper", 6, "12dof")
    with pytest.raises(InvalidInputError, match="no model variants"):
        vehicle("cooperrider", 1, "9dof")
    with pytest.raises(InvalidInputError):
        vehicle("ln-hopper", 0)


def test_init_writes_an_editable_model_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "car.toml"
    args = ["init", "--vehicle", "ln-hopper", "--config", "6", "--model", "17dof", "--out", str(out)]
    assert main(args) == 0
    assert "17 DOF" in capsys.readouterr().out
    written, built = Model.load(out), vehicle("ln-hopper", 6, "17dof")
    assert written.element_names == built.element_names
    for a, b in zip(written.matrices(20.0), built.matrices(20.0), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-14 * np.abs(a).max())
    assert [p.name for p in tmp_path.iterdir()] == ["car.toml"]  # no temporary file left behind
    # An existing file is kept unless --force; a missing directory is a clear error.
    assert main(args) == 1
    assert "--force" in capsys.readouterr().err
    assert main([*args, "--force"]) == 0
    assert main(["init", "--vehicle", "cooperrider", "--out", str(tmp_path / "no" / "c.toml")]) == 1
    err = capsys.readouterr().err
    assert "does not exist" in err and len(err.strip().splitlines()) == 1
    # An edited file is read back by the analyses.
    text = out.read_text(encoding="utf-8").replace("stiffness = 2100000.0", "stiffness = 4200000.0")
    out.write_text(text, encoding="utf-8")
    assert main(["critical-speed", "--model-file", str(out), "--v-max", "60"]) == 0


def test_init_list_and_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["init", "--list"]) == 0
    listing = capsys.readouterr().out
    for v in built_in_vehicles():
        assert v.name in listing
    assert main(["init", "--vehicle", "tank-car", "--out", "x.toml"]) == 1
    assert "built-in vehicles" in capsys.readouterr().err
    assert main(["init", "--vehicle", "ln-hopper"]) == 1
    assert "--out" in capsys.readouterr().err


def test_default_gaussian_linearisation_fits_in_the_geometry_table(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # The Gaussian describing function reads the table over ±4σ; σ = 1/8 in needs ±12.7 mm.
    args = ["critical-speed", "--vehicle", "ln-hopper", "--config", "6", "--excitation", "gaussian"]
    assert main(args) == 0
    assert "critical speed" in capsys.readouterr().out
    geometry = ln_hopper(6).wheelset.geometry
    assert geometry is not None
    assert geometry.y[0] <= -4 * 3.175e-3 and geometry.y[-1] >= 4 * 3.175e-3


def _friction(model: Model) -> list[dict[str, Any]]:
    kinds = ("coulomb_friction", "centerplate_friction", "side_bearings")
    return [e for e in model.to_dict()["elements"] if e["type"] in kinds]


def test_preset_friction_is_jenkins_with_a_quarter_millimetre_slip() -> None:
    # Every friction joint of the truck sticks elastically: stiffness = break-out / (0.25 mm
    # converted to an angle by the lever arm); checked here by hand from the preset's numbers.
    p = ln_hopper(3)  # 2000 lbf side bearings: all five kinds of joint are present
    t, slip, g = p.truck, 2.5e-4, 9.80665
    elements = {e["name"]: e for e in _friction(build(p, "9dof"))}
    assert all(e.get("stick_stiffness", 0.0) > 0.0 for e in elements.values())
    d = t.side_frame_half_spacing
    right = elements["front_truck.lateral_friction_right"]
    load = right["load"]
    # Half the truck's 8.9 kN per side at the static wedge load; the nest's compression d·φ.
    assert load["friction_coefficient"] * load["static_load"] == pytest.approx(8.9e3 / 2, rel=1e-12)
    assert load["coordinate"] == {"body.roll": pytest.approx(d)}
    assert elements["front_truck.lateral_friction_left"]["load"]["coordinate"] == {
        "body.roll": pytest.approx(-d)
    }
    assert right["stick_stiffness"] == pytest.approx(8.9e3 / 2 / slip, rel=1e-12)
    assert elements["front_truck.warp_friction"]["stick_stiffness"] == pytest.approx(
        1.5e4 * d / slip, rel=1e-12
    )
    roll = elements["front_truck.roll_friction"]
    assert roll["stick_stiffness"] == pytest.approx(roll["break_out"] * d / slip, rel=1e-12)
    w, r = p.body.mass * g / 2, t.centerplate_radius
    cp = elements["front_truck.centerplate"]
    assert cp["stick_stiffness"] == pytest.approx(2 / 3 * 0.1 * w * r * r / slip, rel=1e-12)
    sb = elements["front_truck.side_bearings"]
    arm = t.side_bearing_arm
    assert sb["stick_stiffness"] == pytest.approx(
        2 * 0.3 * t.side_bearing_preload * arm * arm / slip, rel=1e-12
    )


def test_stuck_friction_is_its_stick_spring() -> None:
    # Below break-out (X < F/k_s) a Jenkins element is its series spring (Caughey's describing
    # function is exactly k_s there, with no damping): the car linearised at 0.01 mm equals the car
    # with every friction joint replaced by a spring of its stick stiffness.
    m = build(ln_hopper(4), "9dof")
    springs = Model.from_dict(m.to_dict())
    data = springs.to_dict()
    for e in data["elements"]:
        if e["type"] in ("coulomb_friction", "centerplate_friction", "side_bearings"):
            k = e["stick_stiffness"]
            for key in list(e):
                if key not in ("name", "deflection"):
                    del e[key]
            e.update(type="spring", stiffness=k)
    springs = Model.from_dict(data)
    # The wheel/rail elements have no tables here (CN A wheels): amplitude only moves friction.
    lin = Linearization(amplitude=1e-5)
    for a, b in zip(m.matrices(15.0, lin), springs.matrices(15.0, lin), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9 * np.abs(b).max())


def test_sliding_friction_tends_to_the_rigid_slider() -> None:
    # Far above break-out the series spring hardly matters: at 50 mm the stick-stiffness car's
    # critical speed is within 1 % of the rigid-slider car's (configuration 5, CN A wheels).
    lin = Linearization(amplitude=0.05)
    rigid = ln_hopper(5).with_(
        warp_stick_stiffness=0.0,
        lateral_stick_stiffness=0.0,
        roll_stick_stiffness=0.0,
        centerplate_stick_stiffness=0.0,
        side_bearing_stick_stiffness=0.0,
    )
    a = critical_speed(build(ln_hopper(5), "9dof"), v_min=1.0, v_max=150.0, linearization=lin)
    b = critical_speed(build(rigid, "9dof"), v_min=1.0, v_max=150.0, linearization=lin)
    assert a is not None and b is not None
    assert a.speed == pytest.approx(b.speed, rel=0.01)
