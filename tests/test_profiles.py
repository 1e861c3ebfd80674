"""Profiles: readers, validation (every malformed case names its point or line), built-ins, smoothing."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freightdyn.errors import InvalidInputError, InvalidProfileError
from freightdyn.profiles import builtin_names, builtin_profile, load_profile, parse_profile, read_profile

#: Reference files and profiles in the repository (tests/data/README.md: sources, licences).
DATA = Path(__file__).resolve().parent / "data"

HUMP = "\n".join(f"{y} {0.01 * y * y}" for y in range(-20, 21))


def test_builtins_load_and_have_their_defining_features() -> None:
    names = [n for n, _ in builtin_names()]
    assert {"S1002", "UIC60", "CONE_1_20", "CONE_1_40", "CROWNED_RAIL"} <= set(names)
    for n in names:
        p = builtin_profile(n)
        assert len(p) > 100
    s = builtin_profile("S1002")
    # EN 13715 section G: flange top 28 mm above the tape circle at y = -55 mm; flange back at -70 mm
    i = int(np.argmax(s.z))
    assert s.z[i] == pytest.approx(0.028, abs=1e-9)
    assert s.y[i] == pytest.approx(-0.055, abs=1e-4)
    assert s.flange_back == pytest.approx(-0.070)
    u = builtin_profile("60e1")
    assert u.kind == "rail" and not u.canted


def test_every_test_profile_reads() -> None:
    for f in sorted((DATA / "profiles").iterdir()):
        if f.suffix == ".md":
            continue
        p = read_profile(f)
        assert 5e-3 < np.ptp(p.y) < 0.5, f
        if p.kind == "wheel":
            if f.name.startswith("circ"):  # flangeless test wheels
                continue
            # flange (largest radius) on the track-centre side
            assert p.y[int(np.argmax(p.z))] < 0.5 * (p.y.min() + p.y.max()), f
        else:
            # top of rail is the shallowest point and the ends lie below it
            assert p.z[0] > p.z.min() and p.z[-1] > p.z.min(), f
    mb = read_profile(DATA / "profiles" / "MBench_UIC60_v3.prr")
    assert mb.canted
    w = read_profile(DATA / "profiles" / "MBench_S1002_v3.prw")
    # mirror.y = 1 and inversion = 1 applied: flange at negative y, points by ascending y
    assert w.y[0] < w.y[-1] and w.y[int(np.argmax(w.z))] < 0


@pytest.mark.parametrize(
    ("text", "kwargs", "needle"),
    [
        ("0 0\n1 1\nnan 2\n3 3\n", {}, "line 3"),
        ("0 0\n1 1\ninf 2\n3 3\n", {}, "line 3"),
        ("0 0\n1 1\n2 0\n", {}, "at least 4"),
        ("0 0\n5 1\n5 1\n10 3\n20 0\n", {}, "line 3"),
        ("0 0\n10 10\n10 0\n0 10\n5 20\n", {}, "crosses"),
        (HUMP, {"length_unit": 1.0}, "unit"),
        ("0 0\n1 1\nabc def\n3 3\n", {}, "line 3"),
        ("0 0\n1\n2 2\n3 3\n", {}, "line 2"),
    ],
)
def test_malformed_csv_is_rejected_naming_the_point_or_line(
    text: str, kwargs: dict[str, float], needle: str
) -> None:
    with pytest.raises(InvalidProfileError, match=needle):
        parse_profile(text, format="csv", kind="rail", **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("fmt", "text", "needle"),
    [
        ("simpack", "header.begin\n type = 0\nheader.end\npoint.begin\n0 0\n1 x\npoint.end\n", "line 6"),
        ("simpack", "header.begin\n type = 0\nheader.end\npoint.begin\n0 0\n", "point.end"),
        ("simpack", "header.begin\n type = 7\nheader.end\npoint.begin\n0 0\npoint.end\n", "type"),
        ("ban", "ColumnDef=X,Y,A\n0,0,0\n1,1,1\nnan,2,2\n3,3,3\n", "line 4"),
        ("ban", "ColumnDef=A,B\n0,0\n", "no X column"),
        ("whl", "head\n(Sd/Sh/qR)\n0 0\n1 1\n", "at least 4"),
        ("whl", "head\n(Sd/Sh/qR)\n0 0\n1 1\n2 q\n3 3\n", "line 5"),
    ],
)
def test_malformed_files_of_each_format_are_rejected(fmt: str, text: str, needle: str) -> None:
    with pytest.raises(InvalidProfileError, match=needle):
        parse_profile(text, format=fmt)  # type: ignore[arg-type]


def test_non_function_profile_is_rejected_where_a_function_of_y_is_needed() -> None:
    # a hook that doubles back right after the top: only 3 points around the top form z(y)
    p = parse_profile("0 10\n10 0\n12 1\n11 3\n9 3.5\n", format="csv", kind="rail")
    with pytest.raises(InvalidProfileError, match="function of y"):
        p.smoothed()


def test_load_profile_checks_the_kind() -> None:
    with pytest.raises(InvalidProfileError, match="wheel profile"):
        load_profile("S1002", kind="rail")


def test_smoothing_gives_the_defining_slopes_and_curvatures() -> None:
    s = builtin_profile("S1002").smoothed()
    i = int(np.argmin(np.abs(s.y)))
    # section B of EN 13715 near s = 0: dF/ds = -BB + 2 CB s - 3 DB s^2 (s in mm)
    smm = s.y[i] * 1e3
    expected = -3.358537058e-02 + 2 * 1.565681624e-03 * smm - 3 * 2.810427944e-05 * smm**2
    assert s.slope[i] == pytest.approx(expected, abs=2e-6)
    for method in ("spline", "quartic"):
        u = builtin_profile("UIC60").smoothed(method=method)
        j = int(np.argmin(np.abs(u.y)))
        # crown R300: convex, curvature 1/0.3 m
        assert u.curvature[j] == pytest.approx(1 / 0.3, rel=0.02), method
        k = int(np.argmin(np.abs(u.y - 0.030)))
        assert u.curvature[k] == pytest.approx(1 / 0.013, rel=0.03), method
    with pytest.raises(InvalidInputError):
        builtin_profile("UIC60").smoothed(smoothing=-1.0)


def test_smoothing_spline_reduces_noise() -> None:
    rng = np.random.default_rng(1)
    y = np.linspace(-0.03, 0.03, 301)
    z = y**2 / (2 * 0.3) + rng.normal(0, 2e-6, y.size)
    text = "\n".join(f"{a * 1e3} {b * 1e3}" for a, b in zip(y, z, strict=True))
    p = parse_profile(text, format="csv", kind="rail")
    rough = p.smoothed(smoothing=0.0)
    smooth = p.smoothed(smoothing=1e-9)
    ms, mr = np.abs(smooth.y) < 0.02, np.abs(rough.y) < 0.02
    assert np.std(smooth.curvature[ms] - 1 / 0.3) < 0.2 * np.std(rough.curvature[mr] - 1 / 0.3)


TOKENS = st.sampled_from(
    ["0", "1.5", "-3", "1e3", "nan", "inf", "abc", ",", "point.begin", "point.end", "type = 0", "!", "="]
)


@settings(max_examples=300, deadline=None)
@given(
    lines=st.lists(st.lists(TOKENS, max_size=4).map(" ".join), max_size=25),
    fmt=st.sampled_from(["csv", "simpack", "ban", "whl"]),
)
def test_random_input_gives_a_profile_or_a_profile_error(lines: list[str], fmt: str) -> None:
    try:
        p = parse_profile("\n".join(lines), format=fmt, kind="rail" if fmt == "csv" else None)  # type: ignore[arg-type]
    except (InvalidProfileError, InvalidInputError):
        return
    assert np.all(np.isfinite(p.y)) and len(p) >= 4
    assert not math.isnan(float(p.z.sum()))
