"""Contact geometry through the Python API and the CLI: symmetry, closed forms, the Manchester
benchmark (tests/data), quasi-linear functions, station statistics, plots."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freightdyn import _core
from freightdyn.cli import main
from freightdyn.errors import ContactNotFoundError, InvalidInputError, InvalidProfileError
from freightdyn.geometry import (
    CSV_COLUMNS,
    GeometryTable,
    Smoothing,
    Track,
    constraint_table,
    plot_constraints,
    plot_pair,
    station_statistics,
)
from freightdyn.profiles import Profile, builtin_profile, read_profile

#: Reference files and profiles in the repository (tests/data/README.md: sources, licences).
DATA = Path(__file__).resolve().parent / "data"

S1002 = builtin_profile("S1002")
UIC60 = builtin_profile("UIC60")


@pytest.fixture(scope="module")
def table() -> GeometryTable:
    return constraint_table(wheel=S1002, rail=UIC60, y_min=-0.010, y_max=0.010, y_step=0.0005)


def test_symmetric_pair_columns(table: GeometryTable) -> None:
    assert len(table) == 41
    rev = slice(None, None, -1)
    np.testing.assert_allclose(table.delta_r, -table.delta_r[rev], atol=1e-10)
    np.testing.assert_allclose(table["roll"], -table["roll"][rev], atol=1e-10)
    np.testing.assert_allclose(table["rise"], table["rise"][rev], atol=1e-10)
    np.testing.assert_allclose(table["r_left"], table["r_right"][rev], atol=1e-10)
    assert table.rolling_line_offset == pytest.approx(0.0, abs=1e-9)
    # coned tread: Δr grows with y; the flange contacts come with large contact angles and jumps
    assert np.all(np.diff(table.delta_r) >= -1e-7)
    assert table["delta_right"].max() > 0.8 and table["jump_right"].any()
    assert set(np.unique(table["n_contacts_left"])) <= {1, 2}


@settings(max_examples=20, deadline=None)
@given(y=st.floats(min_value=0.0, max_value=0.009))
def test_symmetry_property(y: float) -> None:
    t = constraint_table(wheel=S1002, rail=UIC60, y=[y, -y])
    assert t.delta_r[0] == pytest.approx(-t.delta_r[1], abs=1e-10)
    assert t["roll"][0] == pytest.approx(-t["roll"][1], abs=1e-10)
    assert t["rise"][0] == pytest.approx(t["rise"][1], abs=1e-10)


def test_cone_on_crowned_rail_conicity_is_near_taper() -> None:
    # the parametric 1:20 cone on the parametric crowned rail: a straight tread gives a linear Δr,
    # its slope the taper up to the wheelset-roll coupling (a few per cent, see the Rust closed-form
    # test on a knife edge)
    t = constraint_table(
        wheel=builtin_profile("CONE_1_20"), rail=builtin_profile("CROWNED_RAIL"), y_min=-0.004, y_max=0.004
    )
    lam = t["conicity_secant"][np.abs(t.y) > 1e-9]
    assert np.ptp(lam) < 1e-6
    assert lam[0] == pytest.approx(0.05, rel=0.06)
    # on the crown (radius 0.254 m) the contact sits where the rail's normal is tilted by the
    # taper angle less the cant: y_rail = -R sin(atan(1/20) - cant) in the upright rail's frame
    i = int(np.argmin(np.abs(t.y)))
    expected = -0.254 * math.sin(math.atan(0.05) - math.atan(1 / 40))
    assert t["rail_contact_y_right"][i] == pytest.approx(expected, abs=2e-6)
    assert t["rail_contact_y_left"][i] == pytest.approx(expected, abs=2e-6)


def test_quasilinear_closed_forms() -> None:
    y = np.linspace(-0.012, 0.012, 241)
    dr = 2 * 0.05 * y
    assert _core.conicity_en15302(
        y, dr, amplitude=0.003, half_contact_distance=0.75, nominal_radius=0.46
    ) == (pytest.approx(0.05, rel=1e-9))
    assert _core.describing_function_sinusoidal(y, dr, amplitude=0.005) == pytest.approx(0.1, rel=1e-12)
    assert _core.describing_function_gaussian(y, dr, sigma=0.002) == pytest.approx(0.1, rel=1e-12)
    with pytest.raises(InvalidInputError):
        _core.describing_function_sinusoidal(y, dr, amplitude=0.02)


def test_table_quasilinear_methods(table: GeometryTable) -> None:
    en = table.equivalent_conicity(amplitude=0.003)
    h = table.equivalent_conicity(amplitude=0.003, method="harmonic")
    # S1002/UIC60 1:40 at 1435 mm: both methods agree within a few per cent and lie in 0.1..0.3
    assert 0.1 < en < 0.3 and abs(en - h) < 0.05 * en
    n_roll = table.describing_function("roll", amplitude=0.004)
    n_dd = table.describing_function("delta_angle_difference", sigma=0.002)
    assert n_roll < 0 and n_dd > 0
    with pytest.raises(InvalidInputError):
        table.describing_function("roll")


def test_asymmetric_pair_and_gravitational_stiffness() -> None:
    worn = S1002.with_options()
    bigger = type(worn)(**{**worn.__dict__, "z": worn.z + 0.0005})
    t = constraint_table(wheel=S1002, wheel_right=bigger, rail=UIC60, y_min=-0.006, y_max=0.006)
    assert t.rolling_line_offset < 0
    i = int(np.argmin(np.abs(t.y)))
    assert t["gravitational_stiffness_lateral"][i] > 0
    assert t["gravitational_stiffness_yaw"][i] < 0


def test_station_statistics() -> None:
    stations = [(UIC60, UIC60)] * 2
    res = station_statistics(wheel=S1002, stations=stations, track=Track(), amplitude=0.003)
    s = res.summary(bins=4)
    assert s["conicity"]["count"] == 2 and s["conicity"]["std"] == pytest.approx(0.0, abs=1e-12)
    res2 = station_statistics(
        wheel=S1002, stations=[(UIC60, UIC60)], track=Track(cant=math.atan(1 / 20)), amplitude=0.003
    )
    assert res2.conicity[0] != pytest.approx(res.conicity[0], rel=1e-3)


def test_mbench_flange_jump_and_radii() -> None:
    w = read_profile(DATA / "profiles" / "MBench_S1002_v3.prw").with_options(flange_back=-0.070)
    r = read_profile(DATA / "profiles" / "MBench_UIC60_v3.prr")
    t = constraint_table(wheel=w, rail=r, track=Track(cant=0.0), y_min=-0.010, y_max=0.010, y_step=0.0005)
    rows = [
        row for row in _csv_rows(DATA / "refdata" / "contact" / "mbench_yaw0.csv") if row["side"] == "left"
    ]
    ref_flange = np.array([float(row["contact_angle_deltcp_tr_rad"]) > 0.2 for row in rows])
    ours_flange = t["delta_left"] > 0.2
    np.testing.assert_array_equal(ours_flange, ref_flange)
    # rolling radius on the tread at |y| >= 1.5 mm, CONTACT's reference point lifted by pen/cos δ
    for k, row in enumerate(rows):
        if abs(t.y[k]) >= 0.0015 and not ref_flange[k]:
            ref = float(row["r_roll_mm"]) + float(row["pen_mm"]) / math.cos(
                float(row["contact_angle_deltcp_tr_rad"])
            )
            assert t["r_left"][k] * 1e3 == pytest.approx(ref, abs=0.02)


def _csv_rows(path: Path) -> list[dict[str, str]]:
    with open(path, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_to_pandas(table: GeometryTable) -> None:
    pd = pytest.importorskip("pandas")
    df = table.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == len(table)


def test_errors_are_typed() -> None:
    with pytest.raises(InvalidProfileError):
        constraint_table(wheel=UIC60, rail=UIC60)
    with pytest.raises(InvalidInputError):
        constraint_table(wheel=S1002, rail=UIC60, track=Track(gauge=-1.0))
    with pytest.raises(ContactNotFoundError):
        constraint_table(wheel=S1002, rail=UIC60, y=[0.2])


def test_plots(table: GeometryTable, tmp_path: Path) -> None:
    fig = plot_pair(table, 0.006)
    fig.savefig(tmp_path / "pair.png")
    fig2 = plot_constraints(table)
    fig2.savefig(tmp_path / "constraints.png")
    assert (tmp_path / "pair.png").stat().st_size > 1000


def test_cli_geometry(tmp_path: Path) -> None:
    out = tmp_path / "table.csv"
    png = tmp_path / "fig.png"
    status = main(
        [
            "geometry",
            "--wheel",
            "S1002",
            "--rail",
            "UIC60",
            "--gauge",
            "1.435",
            "--gauge-height",
            "0.014",
            "--cant",
            "0.025",
            "--flange-back",
            "1.360",
            "--nominal-radius",
            "0.46",
            "--y-min",
            "-0.012",
            "--y-max",
            "0.012",
            "--y-step",
            "0.0005",
            "--out",
            str(out),
            "--plot",
            str(png),
        ]
    )
    assert status == 0 and png.exists()
    rows = _csv_rows(out)
    assert len(rows) == 49
    assert list(rows[0].keys()) == list(CSV_COLUMNS)
    required = "y, roll, rise, r_left, r_right, delta_left, delta_right, wheel_contact_y_left, "
    required += (
        "wheel_contact_y_right, rail_contact_y_left, rail_contact_y_right, n_contacts_left, n_contacts_right"
    )
    assert set(required.split(", ")) <= set(rows[0])
    assert float(rows[24]["y"]) == pytest.approx(0.0, abs=1e-12)


def test_cli_north_american_case_reaches_the_flange(tmp_path: Path) -> None:
    # like the report's Figure 2-2: 1:20 cone on a crowned rail at 56.5 in gauge, flange contact
    out = tmp_path / "na.csv"
    args = ["geometry", "--wheel", "CONE_1_20", "--rail", "CROWNED_RAIL", "--gauge", "1.4351"]
    args += ["--gauge-height", "0.015875", "--flange-back", "1.3522", "--nominal-radius", "0.4191"]
    args += ["--y-min", "-0.018", "--y-max", "0.018", "--out", str(out)]
    assert main(args) == 0
    rows = _csv_rows(out)
    assert float(rows[-1]["delta_right"]) > 0.6 and float(rows[0]["delta_left"]) > 0.6


def test_cli_asymmetric_and_smoothing(tmp_path: Path) -> None:
    out = tmp_path / "t.csv"
    status = main(
        [
            "geometry",
            "--wheel",
            "S1002",
            "--wheel-right",
            "CONE_1_40",
            "--rail",
            "UIC60",
            "--rail-right",
            "UIC60",
            "--smoothing-method",
            "quartic",
            "--y-min",
            "-0.004",
            "--y-max",
            "0.004",
            "--out",
            str(out),
        ]
    )
    assert status == 0 and len(_csv_rows(out)) == 17


def test_cli_profiles(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["profiles"]) == 0
    assert "S1002" in capsys.readouterr().out
    bad = tmp_path / "bad.csv"
    bad.write_text("0 0\n1 1\nnan 2\n3 3\n")
    assert main(["profiles", "--kind", "rail", str(bad)]) == 1
    assert "line 3" in capsys.readouterr().err
    assert main(["geometry", "--wheel", "nope", "--rail", "UIC60", "--out", str(tmp_path / "x.csv")]) == 1


def test_smoothing_options_agree(table: GeometryTable) -> None:
    q = constraint_table(
        wheel=S1002,
        rail=UIC60,
        y_min=-0.010,
        y_max=0.010,
        y_step=0.0005,
        smoothing=Smoothing(method="quartic"),
    )
    # on the tread (|y| <= 3 mm) the two fits give the same rolling radii to 0.01 mm
    m = np.abs(table.y) <= 0.003
    np.testing.assert_allclose(q["r_right"][m], table["r_right"][m], atol=1e-5)


def test_mbench_elastic_reference_point() -> None:
    """The elastic reference point for 10 kN per wheel against CONTACT on all 41 rows: positions
    within 0.25 mm and rolling radii within 0.02 mm on the tread (the issue's acceptance)."""
    w = read_profile(DATA / "profiles" / "MBench_S1002_v3.prw").with_options(flange_back=-0.070)
    r = read_profile(DATA / "profiles" / "MBench_UIC60_v3.prr")
    rows = _csv_rows(DATA / "refdata" / "contact" / "mbench_yaw0.csv")
    ys = sorted({float(row["y_ws_mm"]) * 1e-3 for row in rows})
    g = 82e9  # CONTACT's shear modulus [Pa], nu = 0.28
    t = constraint_table(
        wheel=w,
        rail=r,
        track=Track(cant=0.0),
        y=ys,
        wheel_load=1e4,
        young_modulus=2 * g * 1.28,
        poisson_ratio=0.28,
    )
    assert len(ys) == 41
    for row in rows:
        k = ys.index(float(row["y_ws_mm"]) * 1e-3)
        side = row["side"]
        sgn = -1.0 if side == "left" else 1.0  # CONTACT's left lateral axes point to the centre
        if abs(float(row["contact_angle_deltcp_tr_rad"])) < 0.2:
            assert t[f"elastic_wheel_contact_y_{side}"][k] * 1e3 == pytest.approx(
                sgn * float(row["ycp_w_mm"]), abs=0.25
            )
            assert t[f"elastic_rail_contact_y_{side}"][k] * 1e3 == pytest.approx(
                sgn * float(row["ycp_r_mm"]), abs=0.25
            )
            assert t[f"elastic_r_{side}"][k] * 1e3 == pytest.approx(float(row["r_roll_mm"]), abs=0.02)
        assert t["elastic_roll"][k] == pytest.approx(float(row["roll_ws_rad"]), abs=5e-5)


def test_yawed_cone_contact_lead() -> None:
    """Closed form for a cone on a prismatic rail: x = r·tan δ·tan ψ ahead of the axle on the right
    wheel, behind on the left (ψ > 0 turns the front to the right)."""
    w = builtin_profile("CONE_1_40")
    r = builtin_profile("CROWNED_RAIL")
    for psi in (0.01, -0.02):
        t = constraint_table(wheel=w, rail=r, track=Track(cant=0.0), y=[0.0], yaw=psi)
        lead = t["r_right"][0] * math.tan(psi) / 40.0
        assert t["wheel_contact_x_right"][0] == pytest.approx(lead, rel=1e-6)
        assert t["wheel_contact_x_left"][0] == pytest.approx(-lead, rel=1e-6)
    plain = constraint_table(wheel=w, rail=r, y=[0.0])
    assert plain["wheel_contact_x_right"][0] == 0.0
    with pytest.raises(InvalidInputError):
        constraint_table(wheel=w, rail=r, y=[0.0], yaw=0.5)
    with pytest.raises(InvalidInputError):
        constraint_table(wheel=w, rail=r, y=[0.0], yaw=0.01, wheel_load=1e4)
    with pytest.raises(InvalidInputError):
        constraint_table(wheel=w, rail=r, y=[0.0], wheel_load=-1.0)
    with pytest.raises(InvalidInputError):
        constraint_table(wheel=w, rail=r, y=[0.0], wheel_load=1e4, patch_separation=0.0)


def test_classical_kinematics_cone_on_crowned_rail() -> None:
    """The two kinematics modes on a cone and a crowned rail: the exact rotation raises the
    conicity by the roll coupling, λ_exact ≈ λ_classical / (1 − λ_classical·r/l) (a first-order
    relation, here to 5e-4; measured 1.3e-4)."""
    w = builtin_profile("CONE_1_40")
    r = builtin_profile("CROWNED_RAIL")
    ys = [-0.002, -0.001, 0.0, 0.001, 0.002]
    a = constraint_table(wheel=w, rail=r, track=Track(cant=0.0), y=ys)
    b = constraint_table(wheel=w, rail=r, track=Track(cant=0.0), y=ys, classical_kinematics=True)
    la, lb = a["conicity_secant"][4], b["conicity_secant"][4]
    half = 0.5 * (b["track_contact_y_right"][2] - b["track_contact_y_left"][2])
    assert lb < la
    assert la == pytest.approx(lb / (1.0 - lb * b["r_right"][2] / half), rel=5e-4)


def _measured() -> tuple[dict[str, Profile], Profile, Track]:
    p = DATA / "profiles"
    rails = {
        "site_b_hr": read_profile(p / "site_b_hr.prr", canted=True),
        "avg_HR": read_profile(p / "avg_HR.BAN", mirror_y=True, canted=True),
        "avg_low2": read_profile(p / "avg_low2.ban", mirror_y=True, canted=True),
        "uic60_true": read_profile(p / "uic60_true.prr"),
    }
    wheel = read_profile(p / "avg_wheel.whl").with_options(flange_back=0.0)
    # CONTACT's testbank settings for these North-American profiles; the designed, upright UIC60
    # gets the 1:40 cant, the measured rails are used as measured (cant 0 in CONTACT's cases)
    track = Track(
        gauge=1.4351,
        gauge_height=0.015875,
        cant=math.atan(1 / 40),
        flange_back_distance=1.3522,
        nominal_radius=0.4191,
    )
    return rails, wheel, track


def test_station_statistics_on_measured_rails() -> None:
    """16 stations: every left/right combination of the three measured North-American rails and
    the upright UIC60, with the measured average wheel on both sides, smoothed as CONTACT's
    testbank smooths these measured profiles (λ = 10 mm³ = 1e-8 m³)."""
    rails, wheel, track = _measured()
    names = list(rails)
    pairs = [(a, b) for a in names for b in names]
    res = station_statistics(
        wheel=wheel,
        stations=[(rails[a], rails[b]) for a, b in pairs],
        track=track,
        amplitude=0.003,
        smoothing=Smoothing(smoothing=1e-8),
    )
    s = res.summary(bins=5)
    assert s["conicity"]["count"] == 16
    assert all(np.isfinite(res.conicity)) and all(res.conicity > 0)
    assert sum(s["conicity"]["histogram"][0]) == 16
    for k, (a, b) in enumerate(pairs):
        if a == b:
            # symmetric stations: Δr is odd, the rolling line is the centre line
            assert abs(res.rolling_line_offset[k]) < 1e-6
        else:
            # swapping the rails mirrors the problem: same conicity and stiffness, offset negated
            m = pairs.index((b, a))
            assert res.conicity[k] == pytest.approx(res.conicity[m], rel=1e-6)
            assert res.gravitational_stiffness[k] == pytest.approx(res.gravitational_stiffness[m], rel=1e-6)
            assert res.rolling_line_offset[k] == pytest.approx(-res.rolling_line_offset[m], abs=1e-7)
    # the numbers documented in docs/validation/geometry.md
    assert s["conicity"]["mean"] == pytest.approx(0.05224, abs=1e-5)
    assert s["conicity"]["std"] == pytest.approx(0.00036, abs=1e-5)


def test_cli_geometry_options(tmp_path: Path) -> None:
    out = tmp_path / "t.csv"
    base = ["geometry", "--wheel", "S1002", "--rail", "UIC60", "--y-min", "-0.002", "--y-max", "0.002"]
    assert main([*base, "--wheel-load", "1e4", "--classical-kinematics", "--out", str(out)]) == 0
    rows = _csv_rows(out)
    assert "elastic_wheel_contact_y_right" in rows[0] and "elastic_normal_force_left" in rows[0]
    assert float(rows[4]["elastic_normal_force_right"]) == pytest.approx(1e4, rel=0.01)
    assert main([*base, "--yaw", "0.01", "--out", str(out)]) == 0
    rows = _csv_rows(out)
    assert float(rows[4]["wheel_contact_x_right"]) > 0.0 > float(rows[4]["wheel_contact_x_left"])


def test_station_statistics_with_a_measured_wheel_pair() -> None:
    """The same 16 stations with two different measured wheels (Car7216 left, Car7358 right;
    CONTACT's testbank settings for them: flange backs 1347.4 mm, flange back at 0, r0 = 431.8 mm).
    Mirroring the whole set (wheels and rails exchanged) must give the same conicity and stiffness
    and opposite rolling-line offsets."""
    rails, _, _ = _measured()
    p = DATA / "profiles"
    w1 = read_profile(p / "Car7216_0001r.whl").with_options(flange_back=0.0)
    w2 = read_profile(p / "Car7358_0001r.whl").with_options(flange_back=0.0)
    track = Track(
        gauge=1.4351,
        gauge_height=0.015875,
        cant=math.atan(1 / 40),
        flange_back_distance=1.3474,
        nominal_radius=0.4318,
    )
    names = list(rails)
    pairs = [(a, b) for a in names for b in names]
    sm = Smoothing(smoothing=1e-8)
    res = station_statistics(
        wheel=w1,
        wheel_right=w2,
        stations=[(rails[a], rails[b]) for a, b in pairs],
        track=track,
        amplitude=0.003,
        smoothing=sm,
    )
    mirror = station_statistics(
        wheel=w2,
        wheel_right=w1,
        stations=[(rails[b], rails[a]) for a, b in pairs],
        track=track,
        amplitude=0.003,
        smoothing=sm,
    )
    np.testing.assert_allclose(res.conicity, mirror.conicity, rtol=1e-6)
    np.testing.assert_allclose(res.gravitational_stiffness, mirror.gravitational_stiffness, rtol=1e-6)
    np.testing.assert_allclose(res.rolling_line_offset, -mirror.rolling_line_offset, atol=1e-9)
    s = res.summary(bins=5)
    assert s["conicity"]["count"] == 16 and all(res.conicity > 0)
    # the numbers documented in docs/validation/geometry.md
    assert s["conicity"]["mean"] == pytest.approx(0.05336, abs=1e-5)
    assert s["conicity"]["std"] == pytest.approx(0.01454, abs=1e-5)
