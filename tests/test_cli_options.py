"""The command line reaches the API's options, its defaults work and its help shows them (issue 12)."""

from __future__ import annotations

import argparse
import csv
import re
from pathlib import Path

import numpy as np
import pytest

from freightdyn import _plotting
from freightdyn.cli import _parser, main
from freightdyn.commands.stability import CARS, CONFIGS, VEHICLES
from freightdyn.creep import STEEL_POISSON_RATIO, STEEL_SHEAR_MODULUS, creep_forces
from freightdyn.geometry import CSV_COLUMNS, ELASTIC_CSV_COLUMNS, Smoothing, Track, constraint_table
from freightdyn.models import Model, builders
from freightdyn.profiles import orientation_warnings, read_profile
from freightdyn.units import MPH

#: Reference files and profiles in the repository (tests/data/README.md: sources, licences).
DATA = Path(__file__).resolve().parent / "data"
WHEEL = DATA / "profiles" / "Car7216_0001r.whl"
RAIL = DATA / "profiles" / "avg_HR.BAN"

#: The acceptance case: Car7216 wheel on the averaged MiniProf high rail, which is mirrored
#: (gauge face at +y in the file) and canted in the file; gauge 1435 mm at 16 mm, flange backs
#: 1353 mm apart at the wheel file's y = 0, nominal radius 431.8 mm (CONTACT's setting for these
#: wheels), 60 kN per wheel, smoothing λ = 1e-8 m³ (CONTACT's SMOOTH = 10).
GEOMETRY_ARGS = [
    "geometry",
    "--wheel",
    str(WHEEL),
    "--wheel-flange-back-position",
    "0",
    "--rail",
    str(RAIL),
    "--rail-canted",
    "--gauge",
    "1.435",
    "--gauge-height",
    "0.016",
    "--flange-back",
    "1.353",
    "--nominal-radius",
    "0.4318",
    "--wheel-load",
    "6e4",
    "--smoothing",
    "1e-8",
]


def _api_table(mirror_y: bool) -> object:
    wheel = read_profile(WHEEL).with_options(flange_back=0.0)
    rail = read_profile(RAIL, mirror_y=mirror_y, canted=True)
    return constraint_table(
        wheel=wheel,
        rail=rail,
        track=Track(
            gauge=1.435, gauge_height=0.016, flange_back_distance=1.353, nominal_radius=0.4318, cant=0.025
        ),
        smoothing=Smoothing(smoothing=1e-8),
        wheel_load=6e4,
    )


def test_geometry_cli_gives_the_api_table_for_a_mirrored_miniprof_rail(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "cli.csv"
    assert main([*GEOMETRY_ARGS, "--rail-mirror-y", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning" not in err, err
    table = _api_table(mirror_y=True)
    ref = tmp_path / "api.csv"
    table.to_csv(ref, columns=CSV_COLUMNS + ELASTIC_CSV_COLUMNS)  # type: ignore[attr-defined]
    assert out.read_text() == ref.read_text()
    # and it is a sensible table: contacts inside the rail profile, rolling line near the centre
    rail = read_profile(RAIL, mirror_y=True, canted=True)
    yc = table["rail_contact_y_left"]  # type: ignore[index]
    assert np.all(yc > rail.y.min() + 1e-3) and np.all(yc < rail.y.max() - 1e-3)
    assert abs(table.rolling_line_offset) < 1e-3  # type: ignore[attr-defined]


def test_geometry_cli_warns_about_a_mirrored_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*GEOMETRY_ARGS, "--out", str(tmp_path / "t.csv")]) == 0
    err = capsys.readouterr().err
    assert "looks mirrored" in err and "--rail-mirror-y" in err, err
    assert "sits at the end of profile" in err, err
    # the profile check names the same flag
    assert main(["profiles", str(RAIL)]) == 0
    assert "--mirror-y" in capsys.readouterr().err
    assert main(["profiles", "--mirror-y", str(RAIL)]) == 0
    assert "warning" not in capsys.readouterr().err


@pytest.mark.parametrize("name", sorted(p.name for p in (DATA / "profiles").iterdir() if p.suffix != ".md"))
def test_orientation_check_on_every_test_profile(name: str) -> None:
    # The files as CONTACT's test inputs use them (tests/data/profiles/README_CONTACT.md): the
    # MiniProf rails need mirror_y. avg_HR.BAN is measured 25 mm down its gauge face and 1.3 mm on
    # the field side, so the check flags it; avg_low2.ban reaches 33 mm on both sides (a full head),
    # so the depth test cannot tell and stays silent (the contact-at-end check is the other guard).
    f = DATA / "profiles" / name
    needs_mirror = name == "avg_HR.BAN"
    assert bool(orientation_warnings(read_profile(f))) == needs_mirror
    if needs_mirror:
        assert orientation_warnings(read_profile(f, mirror_y=True)) == []


def test_geometry_per_side_options_and_builtin_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = ["geometry", "--wheel", "S1002", "--out", str(tmp_path / "t.csv")]
    # the right rail inherits the left's options unless given its own
    args = [*base, "--rail", str(RAIL), "--rail-right", str(RAIL), "--rail-mirror-y", "--rail-canted"]
    assert main(args) == 0
    assert "looks mirrored" not in capsys.readouterr().err
    assert main([*args, "--no-rail-right-mirror-y"]) == 0
    err = capsys.readouterr().err
    assert "--rail-right-mirror-y" in err and "--rail-mirror-y)" not in err, err
    # reader options do not apply to built-in profiles
    assert main([*base, "--rail", "UIC60", "--rail-mirror-y"]) == 1
    assert "built-in" in capsys.readouterr().err


def test_geometry_scale_option_reads_a_table_in_inches(tmp_path: Path) -> None:
    rail = read_profile(DATA / "profiles" / "uic60_true.prr")
    f = tmp_path / "rail_in.txt"
    f.write_text(
        "\n".join(f"{float(y) / 0.0254!r} {float(z) / 0.0254!r}" for y, z in zip(rail.y, rail.z, strict=True))
    )
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    common = ["geometry", "--wheel", "S1002", "--y-min", "-0.004", "--y-max", "0.004", "--y-step", "0.002"]
    assert main([*common, "--rail", str(DATA / "profiles" / "uic60_true.prr"), "--out", str(a)]) == 0
    assert main([*common, "--rail", str(f), "--rail-scale", "in", "--out", str(b)]) == 0
    with a.open() as fa, b.open() as fb:
        ra, rb = list(csv.DictReader(fa)), list(csv.DictReader(fb))
    for x, y in zip(ra, rb, strict=True):
        assert float(x["r_left"]) == pytest.approx(float(y["r_left"]), abs=1e-9)


def test_creep_has_steel_defaults_and_one_name_for_poissons_ratio(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["creep", "--theory", "fastsim", "--a", "0.006", "--b", "0.006", "--normal-force", "1e5"]
    args += ["--mu", "0.3", "--cy", "0.001", "--json"]
    assert main(args) == 0
    out = capsys.readouterr().out
    ref = creep_forces(
        theory="fastsim",
        a=0.006,
        b=0.006,
        normal_force=1e5,
        friction=0.3,
        longitudinal=np.array([0.0]),
        lateral=np.array([0.001]),
        spin=np.array([0.0]),
        shear_modulus=STEEL_SHEAR_MODULUS,
        poisson_ratio=STEEL_POISSON_RATIO,
        grid=(20, 20),
    )
    assert f'"fy": {float(ref.fy[0])!r}' in out
    assert main([*args, "--poisson-ratio", "0.3"]) == 0
    new = capsys.readouterr()
    assert main([*args, "--poisson", "0.3"]) == 0
    old = capsys.readouterr()
    assert old.out == new.out and "deprecated" in old.err and "--poisson-ratio" in old.err


def test_help_of_every_command_shows_every_default() -> None:
    parser = _parser()
    choices = next(a for a in parser._actions if a.dest == "command").choices
    assert isinstance(choices, dict)
    subs: dict[str, argparse.ArgumentParser] = choices
    for name, p in subs.items():
        text = p.format_help().split("\noptions:", 1)[1]
        assert p.description, name
        for action in p._actions:
            if not action.option_strings or action.default in (None, False, "==SUPPRESS=="):
                continue
            flag = action.option_strings[0]
            # the help entry of the option, up to the next option
            m = re.search(re.escape(flag) + r"[ ,\n].*?(?=\n  -|\Z)", text, re.S)
            assert m is not None and "default" in m.group(0), f"{name} {flag}: {m and m.group(0)}"
    geometry_help = subs["geometry"].format_help()
    assert "m³" in geometry_help and "SMOOTH" in geometry_help


# -- stability and critical speed -------------------------------------------------------------

ALL_VEHICLES = [(car, c) for car in CARS for c in CONFIGS[car]] + [(v, None) for v in VEHICLES]


def _vehicle_args(vehicle: str, config: int | None) -> list[str]:
    return ["--vehicle", vehicle] + ([] if config is None else ["--config", str(config)])


@pytest.mark.parametrize(("vehicle", "config"), ALL_VEHICLES)
def test_every_command_runs_with_its_defaults_on_every_vehicle(
    vehicle: str, config: int | None, capsys: pytest.CaptureFixture[str]
) -> None:
    args = _vehicle_args(vehicle, config)
    assert main(["stability", *args]) == 0, capsys.readouterr().err
    assert main(["critical-speed", *args]) == 0, capsys.readouterr().err
    out = capsys.readouterr().out
    assert "critical speed" in out or "stable from" in out or "already unstable" in out


def test_other_commands_run_with_their_defaults(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["hertz"]) == 0
    assert main(["profiles"]) == 0
    assert main(["geometry", "--wheel", "S1002", "--rail", "UIC60", "--out", str(tmp_path / "g.csv")]) == 0
    args = [
        "creep",
        "--theory",
        "linear",
        "--a",
        "0.006",
        "--b",
        "0.004",
        "--normal-force",
        "1e5",
        "--mu",
        "0.3",
    ]
    assert main(args) == 0
    assert "warning" not in capsys.readouterr().err


def _critical(args: list[str], capsys: pytest.CaptureFixture[str]) -> float:
    assert main(["critical-speed", *args]) == 0, capsys.readouterr().err
    line = capsys.readouterr().out.splitlines()[0]
    return float(line.split("(")[1].split(" m/s")[0])


def test_builder_options_reach_the_freight_car(capsys: pytest.CaptureFixture[str]) -> None:
    base = ["--vehicle", "ln-hopper", "--config", "6", "--v-max", "80"]
    nominal = _critical(base, capsys)
    named = _critical([*base, "--creep-scale", "0.5"], capsys)
    by_set = _critical([*base, "--set", "creep_scale=0.5"], capsys)
    assert named == by_set and named != nominal
    # a unit on a --set value: 2000 lbf side-bearing preload equals its SI value
    a = _critical([*base, "--set", "side_bearing_preload=2000lbf"], capsys)
    b = _critical([*base, "--side-bearing-preload", str(2000 * 4.4482216152605)], capsys)
    assert a == pytest.approx(b, rel=1e-12)


def test_options_that_do_not_apply_are_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "ws.toml"
    builders.restrained_wheelset().save(f)
    cases = [
        ["--vehicle", "wickens-wheelset", "--config", "3"],
        ["--vehicle", "wickens-wheelset", "--model", "17dof"],
        ["--vehicle", "rigid-truck", "--creep-scale", "0.5"],
        ["--vehicle", str(f), "--config", "2"],
        ["--model-file", str(f), "--set", "f11=1e6"],
        ["--vehicle", "ln-hopper", "--set", "no_such_parameter=1"],
        ["--vehicle", "wickens-wheelset", "--set", "no_such_parameter=1"],
        ["--vehicle", "flat-car", "--config", "3"],
        ["--vehicle", "wickens-wheelset", "--case", "c"],
    ]
    for extra in cases:
        assert main(["critical-speed", *extra]) == 1, extra
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "Traceback" not in err, err


def test_vehicle_toml_and_validation_builder_parameters(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "ws.toml"
    builders.restrained_wheelset(conicity=0.1).save(f)
    from_file = _critical(["--vehicle", str(f), "--tolerance", "0.001"], capsys)
    from_set = _critical(
        ["--vehicle", "wickens-wheelset", "--set", "conicity=0.1", "--tolerance", "0.001"], capsys
    )
    assert from_file == from_set
    assert Model.load(f).name == "restrained_wheelset"


def test_tolerance_and_csv_speeds_follow_units(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["critical-speed", "--vehicle", "wickens-wheelset", "--units", "mph", "--tolerance", "0.01"]
    args += ["--v-max", "250"]
    assert main(args) == 0
    out = capsys.readouterr().out
    m = re.search(r"critical speed ([\d.]+) mph ± ([\de.\-]+) mph", out)
    assert m is not None, out
    # Wickens' closed form for the builder's defaults: 86.0744 m/s (test_stability.py)
    assert float(m.group(1)) == pytest.approx(86.0744 / MPH, abs=0.01)
    assert float(m.group(2)) <= 0.005
    csv_path = tmp_path / "modes.csv"
    assert (
        main(
            [
                "stability",
                "--vehicle",
                "wickens-wheelset",
                "--speeds",
                "10:30:10",
                "--units",
                "mph",
                "--out",
                str(csv_path),
            ]
        )
        == 0
    )
    with csv_path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["speed_mph"]) for r in rows[::4]] == [10.0, 20.0, 30.0]


def test_plot_without_matplotlib_fails_before_computing(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else real(name, *a)
    )
    called = []
    monkeypatch.setattr("freightdyn.commands.stability.eigen", lambda *a, **k: called.append(1))
    assert main(["stability", "--vehicle", "wickens-wheelset", "--plot", str(tmp_path / "f.png")]) == 1
    assert "pip install 'freightdyn[plot]'" in capsys.readouterr().err and not called
    assert (
        main(
            [
                "geometry",
                "--wheel",
                "S1002",
                "--rail",
                "UIC60",
                "--out",
                str(tmp_path / "g.csv"),
                "--plot",
                str(tmp_path / "g.png"),
            ]
        )
        == 1
    )
    assert _plotting.MISSING in capsys.readouterr().err
    assert not (tmp_path / "g.csv").exists()


def test_getting_started_toml_is_wickens_wheelset(capsys: pytest.CaptureFixture[str]) -> None:
    # The file the user guide explains key by key: the builder's restrained wheelset, whose
    # critical speed is Wickens' closed form 86.0744 m/s (test_stability.py).
    f = Path(__file__).resolve().parents[1] / "docs" / "examples" / "wheelset.toml"
    assert _critical(["--vehicle", str(f), "--tolerance", "0.001"], capsys) == pytest.approx(
        86.0744, abs=1e-3
    )
