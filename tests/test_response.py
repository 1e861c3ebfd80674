"""Forced response (issue 16): transfer functions, response PSDs, Lyapunov covariance, ride."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from freightdyn.analysis import response as resp
from freightdyn.analysis import ride
from freightdyn.analysis.response_plots import dropout_frequencies
from freightdyn.cli import main
from freightdyn.errors import FreightDynError, InvalidInputError
from freightdyn.models import Model, freight, presets

WHEELSET = {
    "name": "restrained wheelset",
    "bodies": [
        {"name": "ws", "dofs": [{"kind": "lateral", "inertia": 1250.0}, {"kind": "yaw", "inertia": 700.0}]}
    ],
    "elements": [
        {"type": "spring", "name": "ky", "deflection": {"ws.lateral": 1.0}, "stiffness": 1.0e6},
        {"type": "spring", "name": "kpsi", "deflection": {"ws.yaw": 1.0}, "stiffness": 2.0e6},
        {
            "type": "wheel_rail",
            "name": "contact",
            "lateral": {"ws.lateral": 1.0},
            "yaw": {"ws.yaw": 1.0},
            "creep": {"f11": 1.0e7, "f22": 1.0e7},
            "conicity": 0.05,
            "rolling_radius": 0.457,
            "contact_half_spacing": 0.75,
            "roll_slope": -0.066,
            "gravitational_stiffness": 3.0e5,
        },
    ],
}


def test_lyapunov_matches_scipy() -> None:
    # Bartels-Stewart in Rust against scipy.linalg.solve_continuous_lyapunov (A X + X Aᴴ = Q).
    rng = np.random.default_rng(7)
    n = 9
    a = rng.normal(size=(n, n)) - 4.0 * np.eye(n)
    g = rng.normal(size=(n, 3))
    q = g @ g.T
    p = resp.lyapunov(a, q)
    ref = scipy.linalg.solve_continuous_lyapunov(a, -q)
    assert np.max(np.abs(p - ref)) < 1e-11 * np.max(np.abs(ref))
    with pytest.raises(FreightDynError):
        resp.lyapunov(a + 10 * np.eye(n), q)  # unstable: no stationary covariance
    with pytest.raises(FreightDynError):
        resp.lyapunov(a[:3], q)


def test_psd_integral_equals_lyapunov_variance() -> None:
    # Acceptance: ∫ S_y dω = Lyapunov variance within 1 % for a rational (first-order) alignment
    # spectrum; measured to 0.1 % here on a wide log grid.
    model = Model.from_dict(WHEELSET)
    filt = resp.ShapingFilter.first_order(rms=2e-3, corner=0.2)
    outs: list[resp.OutputSpec] = ["ws.lateral", "ws.yaw", resp.force("contact")]
    v = 25.0
    lyap = resp.covariance_rms(model, v, filt, input="alignment", outputs=outs)
    f = np.geomspace(1e-5, 2e3, 40_000)
    fr = resp.frequency_response(model, v, f, inputs=["alignment"], outputs=outs)
    psd = resp.response_psd(fr, filt)
    # With a roll slope the alignment rate enters the lateral creepage, so white noise reaches
    # the contact force directly: its variance is infinite (and its PSD flat at high frequency).
    assert np.isinf(lyap[2])
    np.testing.assert_allclose(psd.rms[:2] ** 2, lyap[:2] ** 2, rtol=1e-3)
    # The filter's own variance is σ².
    omega = np.geomspace(1e-6, 1e5, 100_000)
    assert np.trapezoid(filt.psd(omega), omega) == pytest.approx(4e-6, rel=1e-3)


def test_low_frequency_alignment_is_followed_rigidly() -> None:
    # At wavelengths far longer than the car every body translates with the track and nothing
    # rotates (the wheel/rail forces depend on y − y_a only): H → 1 for lateral DOFs, 0 otherwise.
    model = freight.build(presets.ln_hopper(6), "9dof")
    fr = resp.frequency_response(model, 17.88, [1e-5], outputs=None)
    for name in fr.outputs:
        h = fr.get(name)[0]
        want = 1.0 if name.endswith(".lateral") else 0.0
        assert abs(h - want) < 1e-3, (name, h)


def test_vertical_dropouts_at_wheelbase_and_truck_spacing() -> None:
    # Symmetric vertical car: body bounce ∝ cos(ωL/V)·cos(ωb/V) for truck centres ±L and axles ±b,
    # so it vanishes at f = (n − ½)V/(2L) and (n − ½)V/(2b); pitch ∝ sin(ωL/V) at f = nV/(2L).
    vm = resp.vertical_model("ln-hopper-vertical", 6)
    p = presets.ln_hopper(6)
    spacing, wheelbase = 2 * p.body.truck_half_spacing, 2 * p.truck.half_wheelbase
    v = 40 * 0.44704
    sym = dropout_frequencies(v, spacing, 20.0, symmetric=True)[:4]
    anti = dropout_frequencies(v, spacing, 20.0)[:4]
    wb = dropout_frequencies(v, wheelbase, 40.0, symmetric=True)[:2]
    fr = resp.frequency_response(
        vm, v, [*sym, *anti, *wb], inputs=["profile"], outputs=["body.vertical", "body.pitch"]
    )
    ref = resp.frequency_response(
        vm, v, np.geomspace(0.3, 40, 400), inputs=["profile"], outputs=["body.vertical"]
    )
    scale = np.max(np.abs(ref.get("body.vertical")))
    bounce, pitch = np.abs(fr.get("body.vertical")), np.abs(fr.get("body.pitch"))
    assert np.all(bounce[:4] < 1e-9 * scale)
    assert np.all(bounce[8:] < 1e-9 * scale)
    assert np.all(pitch[4:] < 1e-9 * np.max(pitch[:4]))
    # The model's delays: axles at the truck centres ± b, the leading one first.
    assert sorted(round(d * v, 6) for d in fr.delays[0])[-1] == pytest.approx(spacing + wheelbase)


def test_wavelength_table_and_sinusoidal_response() -> None:
    model = Model.from_dict(WHEELSET)
    v = 20.0
    lam = np.array([5.0, 20.0, 80.0])
    by_wave = resp.wavelength_response(model, v, lam, outputs=["ws.lateral"])
    by_freq = resp.frequency_response(model, v, v / lam, outputs=["ws.lateral"])
    np.testing.assert_allclose(by_wave.values, by_freq.values, rtol=1e-14)
    t = by_wave.table("ws.lateral", "alignment")
    np.testing.assert_allclose(t["wavelength"], lam)
    np.testing.assert_allclose(t["amplitude"], np.abs(by_freq.get("ws.lateral")))
    with pytest.raises(InvalidInputError, match="unknown output"):
        by_wave.get("ws.roll")
    with pytest.raises(InvalidInputError, match="unknown input"):
        resp.frequency_response(model, v, [1.0], inputs=["camber"])
    with pytest.raises(FreightDynError, match="nope"):
        resp.frequency_response(model, v, [1.0], outputs=["nope"])
    with pytest.raises(InvalidInputError):
        resp.frequency_response(model, -1.0, [1.0])


def test_iso_2631_weightings() -> None:
    # Wd at the reference frequency 100 rad/s (15.915 Hz): 0.1261 (ISO 8041's reference value as
    # listed by ZETLAB's weighting-filter page); both weightings fall off outside 0.4-100 Hz.
    assert ride.weighting("Wd", [100 / (2 * math.pi)])[0] == pytest.approx(0.1261, rel=2e-3)
    wk = ride.weighting("Wk", [0.01, 5.0, 1000.0])
    assert wk[0] < 1e-3 and 0.8 < wk[1] < 1.2 and wk[2] < 0.02
    # A flat PSD of (1 m/s²)²/Hz from 4 to 8 Hz through Wk, against a direct quadrature.
    f = np.linspace(4.0, 8.0, 2001)
    a_w = ride.weighted_rms(f, np.ones_like(f), "Wk")
    assert a_w == pytest.approx(math.sqrt(np.trapezoid(ride.weighting("Wk", f) ** 2, f)))
    assert ride.comfort_reaction(0.2) == "not uncomfortable"
    assert ride.comfort_reaction(0.9) == "uncomfortable"
    assert ride.total_value({"y": 0.3, "z": 0.4}) == pytest.approx(0.5)
    with pytest.raises(InvalidInputError):
        ride.weighting("Wz", [1.0])


def test_cli_issue_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, fig = tmp_path / "psd.csv", tmp_path / "fig.png"
    args = ["response", "--vehicle", "ln-hopper", "--config", "6", "--model", "9dof", "--speed", "40"]
    args += ["--units", "mph", "--input", "alignment", "--psd", "fra-class-4"]
    assert main([*args, "--frequencies", "0.05:20:400", "--out", str(out), "--plot", str(fig)]) == 0
    text = capsys.readouterr().out
    assert "front_truck.lateral" in text and "RMS" in text
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 400
    assert float(rows[0]["frequency_hz"]) == pytest.approx(0.05)
    assert all(float(rows[10][k]) > 0 for k in rows[10] if "PSD" in k or "^2/Hz" in k)
    assert fig.stat().st_size > 10_000
    bode = tmp_path / "bode.csv"
    assert main([*args, "--bode", "--frequencies", "0.1:10:50", "--out", str(bode), "--plot", str(fig)]) == 0
    with bode.open() as fh:
        head = next(csv.reader(fh))
    assert "front_truck.lateral/alignment phase [deg]" in head


def test_cli_vertical_ride_and_errors(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["response", "--vehicle", "ln-hopper-vertical", "--speed", "60", "--units", "km/h"]
    assert (
        main([*args, "--psd", "fra-class-4", "--point", "body:4.9", "--ride", "--frequencies", "0.1:30:300"])
        == 0
    )
    out = capsys.readouterr().out
    assert "Wk" in out and "total value" in out
    assert main([*args, "--model", "9dof"]) == 1
    assert "--model" in capsys.readouterr().err
    assert main([*args, "--frequencies", "1:0.5:10"]) == 1
    assert "start < stop" in capsys.readouterr().err
    assert main(["response", "--vehicle", "ln-hopper", "--speed", "20", "--outputs", "body.nope"]) == 1
    err = capsys.readouterr().err
    assert "body.nope" in err and "Traceback" not in err


def test_lateral_car_body_dropouts_near_the_chord_frequencies() -> None:
    # The lateral car is not fore-aft symmetric (creep forces follow the direction of travel), so
    # the body's lateral minima are near, not at, (n − ½)V/L (L the truck-centre spacing): within
    # 0.1 % for n = 2..5 (measured ≤ 1.7e-4); n = 1 sits on the kinematic mode and is shifted 5 %.
    p = presets.ln_hopper(6)
    model = freight.build(p, "9dof").compile()
    v = 40 * 0.44704
    spacing = 2 * p.body.truck_half_spacing
    for n in range(2, 6):
        f0 = (n - 0.5) * v / spacing
        f = np.linspace(0.95 * f0, 1.05 * f0, 2001)
        h = np.abs(resp.frequency_response(model, v, f, outputs=["body.lateral"]).get("body.lateral"))
        fm = f[int(np.argmin(h))]
        assert abs(fm - f0) < 1e-3 * f0, (n, fm, f0)
        assert h.min() < 1e-2 * h.max()
