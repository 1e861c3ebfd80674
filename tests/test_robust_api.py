"""Adversarial input at the Python face (issue 13): each class of defect, tested as a class.

Endless loops (below floating-point resolution), unbounded work, silent nonsense (decimal commas,
truncated files, windows and ellipse ratios out of range, degenerate Hertz contact, implausible
models), and non-atomic output files.
"""

from __future__ import annotations

import math
import re
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freightdyn import _args, _io, contact, creep
from freightdyn.analysis import critical_speed, eigen
from freightdyn.errors import (
    FreightDynError,
    InvalidInputError,
    InvalidModelError,
    InvalidProfileError,
    PlausibilityWarning,
)
from freightdyn.geometry import Smoothing, constraint_table
from freightdyn.models import Linearization, Model, builders
from freightdyn.profiles import builtin_profile, parse_profile

# -- loops with a guaranteed end ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"tolerance": 1e-14}, "tolerance"),
        ({"tolerance": 1e-15}, "tolerance"),
        ({"tolerance": 5e-324}, "tolerance"),
        ({"step": 1e-17}, "step"),
        ({"step": 1e-9}, "scan speeds"),
        ({"v_min": 1.0, "v_max": 1.0 + 2.0**-52}, "v_max"),
        ({"v_min": 30.0, "v_max": math.nextafter(30.0, 31.0)}, "v_max"),
        ({"tolerance": math.nan}, "tolerance"),
        ({"v_max": math.inf}, "v_max"),
    ],
)
def test_critical_speed_below_resolution_is_refused_at_once(kwargs: dict[str, float], name: str) -> None:
    model = builders.restrained_wheelset()
    started = time.perf_counter()
    with pytest.raises(InvalidInputError, match=name):
        critical_speed(model, **kwargs)  # type: ignore[arg-type]
    assert time.perf_counter() - started < 2.0


def test_critical_speed_at_the_finest_meaningful_tolerance_ends() -> None:
    model = builders.restrained_wheelset()
    coarse = critical_speed(model, v_max=100.0, tolerance=1e-3)
    fine = critical_speed(model, v_max=100.0, tolerance=1e-12)
    assert coarse is not None and fine is not None
    assert abs(fine.speed - coarse.speed) <= 1e-3
    assert fine.tolerance <= 1e-12


# -- bounded work ---------------------------------------------------------------------------------


def test_geometry_refuses_an_absurd_grid_up_front_with_the_count() -> None:
    w, r = builtin_profile("S1002"), builtin_profile("UIC60")
    for step in (1e-12, 1e-9, 1e-30, 5e-324):
        started = time.perf_counter()
        with pytest.raises(InvalidInputError, match=r"y_step = .* gives [0-9.e+]+ points"):
            constraint_table(wheel=w, rail=r, y_step=step)
        assert time.perf_counter() - started < 1.0
    with pytest.raises(InvalidInputError, match="rows"):
        constraint_table(wheel=w, rail=r, y=np.zeros(_args.MAX_GEOMETRY_ROWS + 1))


def test_eigen_refuses_more_speeds_than_memory_allows() -> None:
    with pytest.raises(InvalidInputError, match="speeds: 1e\\+06 needed"):
        eigen(builders.restrained_wheelset(), np.linspace(1, 100, 1_000_000))
    with pytest.raises(InvalidInputError, match="finite"):
        eigen(builders.restrained_wheelset(), [1.0, math.inf])


@given(
    lo=st.floats(allow_nan=True, allow_infinity=True),
    hi=st.floats(allow_nan=True, allow_infinity=True),
    step=st.floats(allow_nan=True, allow_infinity=True),
)
@settings(max_examples=300, deadline=None)
def test_grid_count_is_bounded_or_refused(lo: float, hi: float, step: float) -> None:
    try:
        n = _args.grid_count(("lo", lo), ("hi", hi), ("step", step), "m", 1e6)
    except InvalidInputError as e:
        assert re.match(r"^(lo|hi|step)", str(e))
        return
    assert 1 <= n <= 1e6
    assert lo + step * (n - 1) <= hi + 1e-9 * step


# -- silent nonsense ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("fmt", "text"),
    [
        ("whl", "(Sd/Sh/qR)\n0 -20\n30,98 9,12\n40 0\n"),
        ("ban", '"ColumnDef=X,Y"\n-10;-5\n30,98;9,12\n'),
        ("csv", "0 0\n30,98 9,12\n"),
    ],
)
def test_decimal_commas_are_refused_not_misread(fmt: str, text: str) -> None:
    with pytest.raises(InvalidProfileError, match="decimal commas"):
        parse_profile(text, format=fmt, kind="rail" if fmt != "whl" else "wheel")  # type: ignore[arg-type]


@pytest.mark.parametrize("announced", [12, 1000])
def test_a_file_with_fewer_points_than_announced_is_refused(announced: int) -> None:
    pts = "".join(f"{y},{-0.02 * y * y}\n" for y in range(-20, 21, 5))  # 9 points
    text = f'XYPoints={announced}\n"ColumnDef=X,Y"\n{pts}'
    with pytest.raises(InvalidProfileError, match=f"announces {announced} points, the file holds 9"):
        parse_profile(text, format="ban")


@pytest.mark.parametrize("window", [0.5, 4.5, 50.0, 1e300, math.inf, math.nan])
def test_fastsim_window_out_of_range_is_refused(window: float) -> None:
    with pytest.raises(InvalidInputError, match="window"):
        creep.fastsim(a=0.006, b=0.004, normal_force=1e5, friction=0.3, longitudinal=1e-3, window=window)


def test_fastsim_window_in_range_agrees_with_the_strips() -> None:
    kw = {"a": 0.006, "b": 0.004, "normal_force": 1e5, "friction": 0.3, "longitudinal": 1e-4}
    strips = creep.fastsim(**kw, grid=(60, 60))  # type: ignore[arg-type]
    for window in (1.0, 1.1, 2.0):
        grid = creep.fastsim(**kw, grid=(120, 120), window=window)  # type: ignore[arg-type]
        assert grid.fx == pytest.approx(strips.fx, rel=0.05)


@pytest.mark.parametrize("ratio", [1e300, 1e-300, 1e5, 1e-5, math.inf, 0.0, -1.0, math.nan])
def test_kalker_coefficients_outside_their_range_are_refused(ratio: float) -> None:
    with pytest.raises(InvalidInputError, match="a_over_b"):
        creep.kalker_coefficients(a_over_b=ratio, poisson_ratio=0.28)


@given(ratio=st.floats(1e-4, 1e4), nu=st.floats(0.0, 0.5))
@settings(max_examples=200, deadline=None)
def test_kalker_coefficients_in_range_are_finite(ratio: float, nu: float) -> None:
    k = creep.kalker_coefficients(a_over_b=ratio, poisson_ratio=nu)
    assert all(math.isfinite(v) and v > 0 for v in (k.c11, k.c22, k.c33))


@given(
    radii=st.tuples(*(st.floats(1e-320, 1e320, allow_infinity=True) for _ in range(4))),
    force=st.floats(1e-320, 1e300),
)
@settings(max_examples=300, deadline=None)
def test_hertz_never_returns_a_degenerate_contact(radii: tuple[float, ...], force: float) -> None:
    try:
        h = contact.hertz(radii=radii, normal_force=force)
    except InvalidInputError:
        return
    values = (h.a, h.b, h.max_pressure, h.mean_pressure, h.approach)
    assert all(math.isfinite(v) and v > 0 for v in values), values


def _wheelset_toml(**replace: str) -> str:
    text = builders.restrained_wheelset().to_toml()
    for key, value in replace.items():
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, flags=re.M)
        assert n >= 1, key
    return text


@pytest.mark.parametrize(
    ("key", "value", "unit"),
    [
        ("rolling_radius", "457.2", " m "),
        ("contact_half_spacing", "746.0", " m "),
        ("conicity", "40.0", " - "),
    ],
)
def test_a_model_in_wrong_units_is_refused_naming_quantity_unit_and_range(
    key: str, value: str, unit: str
) -> None:
    with pytest.raises(InvalidModelError, match="usual range") as info:
        Model.from_toml(_wheelset_toml(**{key: value}))
    assert key in str(info.value) and unit in str(info.value)


def test_an_unusual_model_value_warns() -> None:
    with pytest.warns(PlausibilityWarning, match=r"rolling_radius = 0\.8 m"):
        Model.from_toml(_wheelset_toml(rolling_radius="0.8"))


def test_a_model_without_elements_is_refused() -> None:
    text = 'name = "bare"\n[[bodies]]\nname = "ws"\ndofs = [{ kind = "lateral", inertia = 1250.0 }]\n'
    with pytest.raises(InvalidModelError, match="no elements"):
        Model.from_toml(text)


def test_the_built_in_models_are_plausible() -> None:
    from freightdyn.models import freight, presets

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for config in range(1, 9):
            for name in freight.MODELS:
                assert freight.build(presets.ln_hopper(config), name).plausibility() == []


@pytest.mark.parametrize("lam", [10.0, 1.0, 1e-3])
def test_an_absurd_smoothing_parameter_is_refused(lam: float) -> None:
    w, r = builtin_profile("S1002"), builtin_profile("UIC60")
    with pytest.raises(InvalidInputError, match="smoothing"):
        constraint_table(wheel=w, rail=r, smoothing=Smoothing(smoothing=lam), y_min=0.0, y_max=0.0)


@pytest.mark.parametrize(
    ("field", "value"), [("amplitude", math.nan), ("frequency", -12.0), ("excitation", "x")]
)
def test_linearisation_is_validated_before_it_reaches_the_core(field: str, value: object) -> None:
    with pytest.raises(InvalidInputError, match=field) as info:
        Linearization(**{field: value})  # type: ignore[arg-type]
    assert "line 1 column" not in str(info.value)


def test_text_choices_are_reported_with_the_text_given() -> None:
    with pytest.raises(FreightDynError, match='mirror_z = "maybe"') as info:
        parse_profile("0 0\n1 1\n2 4\n", format="csv", kind="rail", mirror_z="maybe")  # type: ignore[arg-type]
    assert "NaN" not in str(info.value)


# -- atomic output ------------------------------------------------------------------------------


def test_an_interrupted_write_leaves_no_file(tmp_path: Path) -> None:
    target = tmp_path / "table.csv"
    with pytest.raises(KeyboardInterrupt), _io.atomic_write(target) as fh:
        fh.write("half a table\n")
        raise KeyboardInterrupt
    assert list(tmp_path.iterdir()) == []
    target.write_text("old\n")
    with pytest.raises(RuntimeError), _io.atomic_write(target) as fh:
        fh.write("new\n")
        raise RuntimeError
    assert target.read_text() == "old\n" and len(list(tmp_path.iterdir())) == 1
    with _io.atomic_write(target) as fh:
        fh.write("new\n")
    assert target.read_text() == "new\n" and len(list(tmp_path.iterdir())) == 1


def test_output_paths_are_checked_before_the_work(tmp_path: Path) -> None:
    with pytest.raises(InvalidInputError, match="does not exist"):
        _io.check_output("--out", tmp_path / "missing" / "x.csv")
    with pytest.raises(InvalidInputError, match="is a folder"):
        _io.check_output("--out", tmp_path)
    with pytest.raises(InvalidInputError, match="unknown image format"):
        _io.check_output("--plot", tmp_path / "x.docx", plot=True)
    assert _io.check_output("--plot", tmp_path / "x.PNG", plot=True).name == "x.PNG"
