"""Creep theories against the independent reference data in tests/data/refdata.

Kalker's table (``kalker_coefficients.csv``, Kalker 1990 Table E.3) and CONTACT's Hertzian creep
curves (``contact/creep_curves_ab1.csv``: a = b = 6 mm, N = 100 kN, μ = 0.3, G = 82 GPa,
ν = 0.28, 80 × 80 grid). CONTACT reports forces on its body 1 with Fx = -G·c²·C11·ξ at small
ξ — the same signs as ours (forces on the wheel opposing the wheel's creepage): no mapping.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from freightdyn import creep

#: Reference files and profiles in the repository (tests/data/README.md: sources, licences).
DATA = Path(__file__).resolve().parent / "data"

MUN = 0.3 * 1.0e5


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def test_kalker_table_exact() -> None:
    rows = _rows(DATA / "refdata" / "kalker_coefficients.csv")
    assert len(rows) == 57
    for r in rows:
        ab = float(r["a_over_b"])
        if ab > 1.0:
            ab = 1.0 / (round(10.0 / ab) / 10.0)  # the file rounds 1/(b/a) to six digits
        k = creep.kalker_coefficients(a_over_b=ab, poisson_ratio=float(r["nu"]))
        assert (k.c11, k.c22, k.c23) == (float(r["C11"]), float(r["C22"]), float(r["C23"]))


@pytest.mark.parametrize(("method", "bound"), [("fastsim_ell", "elliptic"), ("fastsim_par", "parabolic")])
@pytest.mark.parametrize("flexibility", ["three", "blended"])
def test_fastsim_against_contact(method: str, bound: str, flexibility: str) -> None:
    rows = [r for r in _rows(DATA / "refdata" / "contact" / "creep_curves_ab1.csv") if r["method"] == method]
    worst: dict[str, float] = {}
    for r in rows:
        res = creep.fastsim(
            a=6e-3,
            b=6e-3,
            normal_force=1e5,
            friction=0.3,
            longitudinal=float(r["cx"]),
            lateral=float(r["cy"]),
            spin=float(r["phi_per_m"]),
            grid=(80, 80),
            bound=bound,  # type: ignore[arg-type]
            flexibility=flexibility,  # type: ignore[arg-type]
            window=80 / 76,
        )
        d = max(abs(res.fx / MUN - float(r["FX_over_muN"])), abs(res.fy / MUN - float(r["FY_over_muN"])))
        worst[r["sweep"]] = max(worst.get(r["sweep"], 0.0), d)
    # Pure ξ or η uses one flexibility, where CONTACT's blended FASTSIM equals Kalker's: 1 %.
    assert worst["cx"] < 0.01 and worst["cy"] < 0.01, worst
    if flexibility == "three":
        # The original FASTSIM differs from CONTACT's blended variant (Vollebregt 2022) by up to
        # 4.1 % of μN in the combined cases (measured; docs/validation/creep.md).
        assert worst["spin"] < 0.01 and worst["comb"] < 0.045, worst
    else:
        # Our blended variant reproduces CONTACT's FASTSIM within 1 % of μN on every sweep.
        assert worst["spin"] < 0.01 and worst["comb"] < 0.01, worst


@pytest.mark.parametrize("sweep_index", [("cx", 8), ("cy", 9), ("spin", 8), ("comb", 4)])
def test_exact_sample_within_one_percent(sweep_index: tuple[str, int]) -> None:
    sweep, index = sweep_index
    rows = [
        r
        for r in _rows(DATA / "refdata" / "contact" / "creep_curves_ab1.csv")
        if r["method"] == "exact" and r["sweep"] == sweep
    ]
    r = rows[index]
    res = creep.exact(
        a=6e-3,
        b=6e-3,
        normal_force=1e5,
        friction=0.3,
        longitudinal=float(r["cx"]),
        lateral=float(r["cy"]),
        spin=float(r["phi_per_m"]),
        grid=(80, 80),
        tolerance=1e-6,
    )
    assert abs(res.fx / MUN - float(r["FX_over_muN"])) < 0.01
    assert abs(res.fy / MUN - float(r["FY_over_muN"])) < 0.01
    assert abs(res.mz / (MUN * 6e-3) - float(r["MZ_over_muNc"])) < 0.01


@pytest.mark.slow
def test_exact_all_sweeps_within_one_percent() -> None:
    rows = [r for r in _rows(DATA / "refdata" / "contact" / "creep_curves_ab1.csv") if r["method"] == "exact"]
    for r in rows:
        res = creep.exact(
            a=6e-3,
            b=6e-3,
            normal_force=1e5,
            friction=0.3,
            longitudinal=float(r["cx"]),
            lateral=float(r["cy"]),
            spin=float(r["phi_per_m"]),
            grid=(80, 80),
            tolerance=1e-6,
        )
        assert abs(res.fx / MUN - float(r["FX_over_muN"])) < 0.01, r
        assert abs(res.fy / MUN - float(r["FY_over_muN"])) < 0.01, r


@pytest.mark.slow
@pytest.mark.parametrize("a_over_b", [0.2, 0.5, 1.0, 2.0, 5.0])
def test_exact_coefficients_within_two_percent(a_over_b: float) -> None:
    k, _ = creep.exact_kalker_coefficients(a_over_b=a_over_b, poisson_ratio=0.25, n=40)
    t = creep.kalker_coefficients(a_over_b=a_over_b, poisson_ratio=0.25)
    for got, want in ((k.c11, t.c11), (k.c22, t.c22), (k.c23, t.c23)):
        assert got == pytest.approx(want, rel=0.02)
