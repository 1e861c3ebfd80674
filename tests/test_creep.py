"""Creep theories through the Python API and the CLI: closed forms, limits and properties."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freightdyn import creep
from freightdyn.cli import main
from freightdyn.errors import ConvergenceError, InvalidInputError

A = B = 0.006
N, MU = 1.0e5, 0.3
MUN = MU * N
G = creep.STEEL_SHEAR_MODULUS


def test_table_values_and_coefficients() -> None:
    # Kalker 1990, Table E.3, a/b = 1, ν = 0.25: 4.12, 3.67, 1.47, 1.19.
    k = creep.kalker_coefficients(a_over_b=1.0, poisson_ratio=0.25)
    assert (k.c11, k.c22, k.c23, k.c33) == (4.12, 3.67, 1.47, 1.19)
    f = creep.creep_coefficients(a=A, b=B, poisson_ratio=0.25, scale=0.5)
    assert f.f11 == pytest.approx(0.5 * G * A * B * 4.12, rel=1e-12)
    assert f.f23 == pytest.approx(0.5 * G * (A * B) ** 1.5 * 1.47, rel=1e-12)
    with pytest.raises(InvalidInputError):
        creep.kalker_coefficients(a_over_b=-1.0, poisson_ratio=0.25)


def test_unequal_materials() -> None:
    m = creep.combined_material(
        shear_modulus=82e9, poisson_ratio=0.28, shear_modulus_2=41e9, poisson_ratio_2=0.5
    )
    assert m.shear_modulus == pytest.approx(2.0 / (1 / 82e9 + 1 / 41e9))
    assert m.difference_parameter == pytest.approx(m.shear_modulus / 4 * (0.44 / 82e9))


@pytest.mark.parametrize("theory", ["fastsim", "shen-hedrick-elkins", "polach", "exact"])
def test_small_creepage_is_linear(theory: str) -> None:
    f = creep.creep_coefficients(a=A, b=B)
    curve = creep.creep_forces(
        theory=theory,  # type: ignore[arg-type]
        a=A,
        b=B,
        normal_force=N,
        friction=MU,
        longitudinal=[1e-7],
        grid=(30, 30),
    )
    # FASTSIM and the laws reproduce f11 closely; the discrete exact theory converges to first
    # order in the element size (3 % above Kalker at 30 × 30).
    tol = 0.04 if theory == "exact" else 2e-3
    assert curve.fx[0] == pytest.approx(-f.f11 * 1e-7, rel=tol)


@pytest.mark.parametrize("theory", ["fastsim", "shen-hedrick-elkins", "polach"])
def test_full_slip_gives_mu_n(theory: str) -> None:
    curve = creep.creep_forces(theory=theory, a=A, b=B, normal_force=N, friction=MU, longitudinal=[0.3])  # type: ignore[arg-type]
    assert abs(curve.fx[0]) == pytest.approx(MUN, rel=1e-3)


@settings(max_examples=30, deadline=None)
@given(
    xi=st.floats(-0.02, 0.02),
    eta=st.floats(-0.02, 0.02),
    phi=st.floats(-5.0, 5.0),
    theory=st.sampled_from(["fastsim", "shen-hedrick-elkins", "polach"]),
)
def test_bounded_and_odd(xi: float, eta: float, phi: float, theory: str) -> None:
    kw = {"theory": theory, "a": A, "b": 0.004, "normal_force": N, "friction": MU}
    c = creep.creep_forces(longitudinal=[xi, -xi], lateral=[eta, eta], spin=[phi, phi], **kw)  # type: ignore[arg-type]
    assert np.all(np.hypot(c.fx, c.fy) <= MUN * (1 + 1e-9))
    assert c.fx[0] == pytest.approx(-c.fx[1], abs=1e-9 * MUN)
    d = creep.creep_forces(longitudinal=[xi, xi], lateral=[eta, -eta], spin=[phi, -phi], **kw)  # type: ignore[arg-type]
    assert d.fy[0] == pytest.approx(-d.fy[1], abs=1e-9 * MUN)


@pytest.mark.parametrize("theory", ["fastsim", "shen-hedrick-elkins", "polach"])
def test_monotone_saturation(theory: str) -> None:
    s = np.linspace(0.0, 0.03, 61)
    c = creep.creep_forces(theory=theory, a=A, b=B, normal_force=N, friction=MU, longitudinal=s)  # type: ignore[arg-type]
    assert np.all(np.diff(-c.fx) >= -1e-9 * MUN)


def test_fastsim_fields_and_exact_fields() -> None:
    r = creep.fastsim(
        a=A, b=B, normal_force=N, friction=MU, longitudinal=0.001, lateral=0.001, spin=0.5, fields=True
    )
    assert r.px.shape == (400,) and r.slip.dtype == bool
    assert float(np.sum(r.px * r.area)) == pytest.approx(r.fx, rel=1e-9)
    e = creep.exact(a=A, b=B, normal_force=N, friction=MU, longitudinal=0.001, grid=(20, 20))
    assert e.adhesion_area > 0 and e.slip_area > 0
    assert e.adhesion_area + e.slip_area == pytest.approx(e.contact_area)
    assert set(np.unique(e.state)) <= {0, 1, 2}


def test_exact_convergence_error_has_residual() -> None:
    with pytest.raises(ConvergenceError, match="residual"):
        creep.exact(
            a=A, b=B, normal_force=N, friction=MU, longitudinal=0.001, grid=(16, 16), max_iterations=1
        )


def test_table_against_fastsim() -> None:
    table = creep.CreepTable(ellipse_ratios=(0.5, 1.0, 2.0), points=17, creepage_range=(1.5, 1.5, 12.0))
    s = np.array([0.0005, 0.001, 0.002, 0.004])
    t = table.forces(a=A, b=B, normal_force=N, friction=MU, longitudinal=s)
    f = creep.creep_forces(theory="fastsim", a=A, b=B, normal_force=N, friction=MU, longitudinal=s)
    assert np.max(np.abs(t.fx - f.fx)) / MUN < 0.01


def test_plots() -> None:
    fig = creep.plot_creep_curves(a=A, b=B, normal_force=N, friction=MU, points=9)
    assert len(fig.axes) == 3
    e = creep.exact(a=A, b=B, normal_force=N, friction=MU, longitudinal=0.001, grid=(16, 16))
    fig2 = creep.plot_traction(e)
    assert len(fig2.axes) >= 2


def test_cli_single_and_cases(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    common = ["--a", "0.006", "--b", "0.006", "--normal-force", "1e5", "--mu", "0.3"]
    common += ["--shear-modulus", "82e9", "--poisson", "0.28"]
    assert main(["creep", "--theory", "fastsim", *common, "--cx", "0.001", "--cy", "0", "--spin", "0"]) == 0
    out = capsys.readouterr().out
    expected = creep.fastsim(a=A, b=B, normal_force=N, friction=MU, longitudinal=0.001).fx
    assert f"fx = {expected:.6e} N" in out
    cases = tmp_path / "cases.csv"
    cases.write_text("cx,cy,spin\n0.001,0,0\n0,0.002,1.5\n")
    result = tmp_path / "out.csv"
    for theory in ("linear", "shen-hedrick-elkins", "polach", "table"):
        assert main(["creep", "--theory", theory, *common, "--cases", str(cases), "--out", str(result)]) == 0
        with result.open() as fh:
            rows = list(csv.DictReader(fh))
        assert list(rows[0]) == ["cx", "cy", "spin", "fx", "fy", "mz"]
        assert float(rows[0]["fx"]) < 0 and math.isfinite(float(rows[1]["mz"]))
    assert main(["creep", "--theory", "exact", *common, "--grid", "16", "16", "--cx", "0.002"]) == 0
    assert main(["creep", "--theory", "fastsim", *common, "--cases", str(cases)]) == 1
    bad = tmp_path / "bad.csv"
    bad.write_text("cx,cy\n0.001,0\n")
    assert main(["creep", "--theory", "fastsim", *common, "--cases", str(bad), "--out", str(result)]) == 1
    assert "spin" in capsys.readouterr().err
