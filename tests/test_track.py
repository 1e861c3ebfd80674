"""Track irregularities: spectra, synthesis statistics, reproducibility, measured CSV, MCO, inputs, layout.

Independent references: the spectra's closed forms transcribed here from
``tests/data/track_psd_constants.md`` (copied from the reference file), scipy.integrate.quad for
band variances, scipy.signal.welch / csd / coherence for estimates, numpy.fft for the
independence test and the chord inverse.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy import integrate, signal

from freightdyn import track
from freightdyn.cli import main
from freightdyn.errors import InvalidInputError

TWO_PI = 2 * math.pi

# FRA classes (A_v, A_a, Ω_s) [cm²·rad/m, rad/m], k = 0.25, Ω_c = 0.8245 (tests/data/track_psd_constants.md).
FRA = {1: (1.2107, 3.3634, 0.6046), 2: (1.0181, 1.2107, 0.9308), 3: (0.6816, 0.4128, 0.8520),
       4: (0.5376, 0.3027, 1.1312), 5: (0.2095, 0.0762, 0.8209), 6: (0.0339, 0.0339, 0.4380)}  # fmt: skip
ERRI = {"low": (2.119e-7, 4.032e-7, 5.32e-8), "high": (6.125e-7, 1.080e-6, 1.032e-7)}


def fra_closed_form(cls: int, channel: str, w: NDArray[np.float64]) -> NDArray[np.float64]:
    av, aa, ws = FRA[cls]
    k, wc = 0.25, 0.8245
    if channel == "profile":
        return k * av * 1e-4 * wc**2 / (w**2 * (w**2 + wc**2))
    if channel == "alignment":
        return k * aa * 1e-4 * wc**2 / (w**2 * (w**2 + wc**2))
    return 4 * k * av * 1e-4 * wc**2 / ((w**2 + wc**2) * (w**2 + ws**2))


def erri_closed_form(level: str, channel: str, w: NDArray[np.float64]) -> NDArray[np.float64]:
    aa, av, ag = ERRI[level]
    wc, wr, ws, b = 0.8246, 0.0206, 0.4380, 0.75
    base = wc**2 / ((w**2 + wr**2) * (w**2 + wc**2))
    out: dict[str, NDArray[np.float64]] = {
        "profile": av * base,
        "alignment": aa * base,
        # published angle spectrum (A_v/b²)·… times (2b)² for the height difference
        "cross_level": (2 * b) ** 2 * (av / b**2) * base * w**2 / (w**2 + ws**2),
        "gauge": ag * base * w**2 / (w**2 + ws**2),
    }
    return out[channel]


SPECTRA = [f"fra-class-{c}" for c in range(1, 7)] + ["erri-low", "erri-high"]


# ----------------------------------------------------------------------------------------- spectra


@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize("channel", track.CHANNELS)
def test_spectra_match_the_published_closed_forms(name: str, channel: str) -> None:
    w = np.geomspace(0.01, 10.0, 57)
    got = track.spectrum(name).psd(channel, w)
    ref = (
        fra_closed_form(int(name[-1]), channel, w)
        if name.startswith("fra")
        else erri_closed_form(name[5:], channel, w)
    )
    np.testing.assert_allclose(got, ref, rtol=1e-13)


def test_conversions_preserve_variance() -> None:
    s = track.fra(3)
    band = (2.0, 200.0)
    var = s.variance("profile", band)
    lo, hi = TWO_PI / band[1], TWO_PI / band[0]
    ref, _ = integrate.quad(
        lambda w: float(fra_closed_form(3, "profile", np.array([w]))[0]), lo, hi, limit=200
    )
    assert var == pytest.approx(ref, rel=1e-9)
    # cycles/m: ∫ S_f df over the same band
    f = np.geomspace(lo / TWO_PI, hi / TWO_PI, 20001)
    w_back, sf = track.to_cycles(TWO_PI * f, s.psd("profile", TWO_PI * f))
    assert integrate.trapezoid(sf, f) == pytest.approx(ref, rel=1e-6)
    np.testing.assert_allclose(track.from_cycles(*track.to_cycles(w_back, sf))[1], sf, rtol=1e-15)
    # temporal at 20 m/s: ∫ S_t dω over ω = VΩ, and in Hz
    v = 20.0
    om = np.geomspace(lo * v, hi * v, 20001)
    assert integrate.trapezoid(s.temporal_psd("profile", om, v), om) == pytest.approx(ref, rel=1e-6)
    fh = om / TWO_PI
    assert integrate.trapezoid(s.temporal_psd_hz("profile", fh, v), fh) == pytest.approx(ref, rel=1e-6)


def test_user_table_and_rational_spectra() -> None:
    wl = np.array([100.0, 10.0, 1.0])  # wavelengths [m]
    sf = np.array([1e-2, 1e-5, 1e-8])  # [m²/(cycle/m)]: a power law f^-3
    t = track.from_table({"alignment": (wl, sf)}, abscissa="wavelength", per="cycle")
    f = 1 / np.sqrt(10.0 * 100.0)  # between the first two knots
    assert t.psd("alignment", [TWO_PI * f])[0] == pytest.approx(1e-2 * (f * 100) ** -3 / TWO_PI, rel=1e-12)
    with pytest.raises(InvalidInputError, match="outside the table"):
        t.psd("alignment", [TWO_PI * 5.0])
    with pytest.raises(InvalidInputError, match="no 'gauge'"):
        t.psd("gauge", [1.0])
    k, a, wc = 0.25, 0.3027e-4, 0.8245
    r = track.rational({"alignment": ([k * a * wc**2], [0.0, wc**2, 1.0])}, wavelength_band=(1.524, 304.8))
    w = np.geomspace(0.03, 4.0, 11)
    np.testing.assert_allclose(r.psd("alignment", w), track.fra(4).psd("alignment", w), rtol=1e-12)


# ----------------------------------------------------------------------------------- synthesis


def _quad(f: Callable[[float], float], lo: float, hi: float) -> float:
    """scipy quad on 16 log-spaced pieces (one adaptive call over three decades misses ~1e-5)."""
    edges = np.geomspace(lo, hi, 17)
    return float(
        sum(integrate.quad(f, a, b, epsrel=1e-12, limit=200)[0] for a, b in itertools.pairwise(edges))
    )


def _band_ratios(name: str, channel: str, seeds: range) -> tuple[np.ndarray, float]:
    s = track.spectrum(name)
    n, step = 2**16, 0.25
    ratios = []
    var_err = 0.0
    for seed in seeds:
        t = track.synthesize(s, [channel], length=n * step, step=step, seed=seed)
        lo, hi = TWO_PI / t.wavelength_band[1], TWO_PI / t.wavelength_band[0]
        # n is a power of two: the track is one whole period, its variance is the band integral.
        ref = _quad(lambda w: float(s.psd(channel, [w])[0]), lo, hi)
        var_err = max(var_err, abs(float(np.var(t[channel])) / ref - 1))
        w, est = t.psd(channel, segment_length=2048.0)
        keep = (w >= max(10 * w[0], 1.2 * lo)) & (w <= 0.9 * hi)
        edges = np.geomspace(w[keep][0], w[keep][-1] * 1.0001, 9)
        target = s.psd(channel, w)
        ratios.append(
            [
                np.mean(est[(w >= a) & (w < b)]) / np.mean(target[(w >= a) & (w < b)])
                for a, b in itertools.pairwise(edges)
            ]
        )
    return np.array(ratios), var_err


@pytest.mark.parametrize("name", SPECTRA)
def test_synthesised_psd_and_variance_match_the_target(name: str) -> None:
    # Welch (Hann, 2048 m segments, 50 % overlap) on 16.4 km records, 4 seeds, in 8 log-spaced
    # bands from 10 Welch bins (λ ≈ 205 m) or 1.2·Ω_min up to 0.9·Ω_max (the band's sharp edges
    # leak into the Hann window's main lobe, ±2 bins).
    for channel in track.CHANNELS:
        ratios, var_err = _band_ratios(name, channel, range(4))
        mean = ratios.mean(axis=0)
        sem = ratios.std(axis=0, ddof=1) / math.sqrt(ratios.shape[0])
        assert np.all(np.abs(mean - 1) < 0.10), (name, channel, mean, sem)
        assert var_err < 0.02, (name, channel, var_err)
        assert var_err < 1e-6  # in fact exact up to rounding and the quadratures


def test_same_seed_same_bits_and_methods_agree() -> None:
    s = track.fra(4)
    chans = ["alignment", "cross_level"]
    a = track.synthesize(s, chans, length=2048.0, step=0.25, seed=12345, method="ifft")
    b = track.synthesize(s, chans, length=2048.0, step=0.25, seed=12345, method="ifft")
    c = track.synthesize(s, chans, length=2048.0, step=0.25, seed=12345, method="cosines")
    d = track.synthesize(s, chans, length=2048.0, step=0.25, seed=12345, method="cosines")
    for ch in ("alignment", "cross_level"):
        assert a[ch].tobytes() == b[ch].tobytes()
        assert c[ch].tobytes() == d[ch].tobytes()
        np.testing.assert_allclose(c[ch], a[ch], rtol=0, atol=1e-11 * float(np.std(a[ch])))
    # Golden digests (regression of the portable RNG + FFT: a change here breaks reproducibility
    # of published tracks; the values are this code's own output, not a physical reference).
    assert hashlib.sha256(a["alignment"].tobytes()).hexdigest()[:16] == GOLDEN_IFFT
    assert hashlib.sha256(c["alignment"].tobytes()).hexdigest()[:16] == GOLDEN_COSINES


GOLDEN_IFFT = "64493d1da96c11de"
GOLDEN_COSINES = "b092d965ae1b98ff"


def test_different_seeds_are_independent() -> None:
    # Whitened cross-correlation: with the Fourier coefficients normalised to unit modulus, the
    # circular cross-correlation at every lag of two independent-phase tracks is a mean of K unit
    # phasors with random phases, |·| ~ 1/sqrt(K); the same seed gives 1 at lag 0.
    s = track.fra(2)
    n = 2**14
    x = track.synthesize(s, ["profile"], length=n * 0.25, step=0.25, seed=1)["profile"]
    y = track.synthesize(s, ["profile"], length=n * 0.25, step=0.25, seed=2)["profile"]
    fx, fy = np.fft.rfft(x), np.fft.rfft(y)
    band = np.abs(fx) > 1e-9 * np.abs(fx).max()
    k = int(band.sum())
    ux = np.where(band, fx / np.where(band, np.abs(fx), 1), 0)
    uy = np.where(band, fy / np.where(band, np.abs(fy), 1), 0)
    xc = np.fft.irfft(ux * np.conj(uy), n=n) * n / (2 * k)
    auto = np.fft.irfft(ux * np.conj(ux), n=n) * n / (2 * k)
    assert auto[0] == pytest.approx(1.0, abs=1e-3)
    # max over n lags of |N(0, 1/(2K))|-like values: 6 sigma bound
    assert np.max(np.abs(xc)) < 6 / math.sqrt(2 * k), (np.max(np.abs(xc)), k)
    # and the plain correlation coefficient of the tracks is small against its spread
    assert abs(np.corrcoef(x, y)[0, 1]) < 0.5


def test_jittered_components_and_correlated_channels() -> None:
    s = track.fra(4)
    t = track.synthesize(s, ["alignment"], length=4000.0, step=0.25, seed=3, method="cosines", components=400)
    assert t.variance["alignment"] == pytest.approx(s.variance("alignment", t.wavelength_band), rel=1e-9)
    assert math.isinf(t.period)
    with pytest.raises(InvalidInputError, match="cosines method only"):
        track.synthesize(s, length=100.0, step=0.25, components=10)
    # two alignment-like channels with correlation 0.6: magnitude-squared coherence 0.36
    r = 0.6
    e = track.erri("low")
    c = track.synthesize(
        e, ["alignment", "profile"], length=2**15 * 0.25, step=0.25, seed=9, correlation=[[1, r], [r, 1]]
    )
    f, coh = signal.coherence(c["alignment"], c["profile"], fs=4.0, nperseg=1024)
    sel = (f > 1 / 60) & (f < 1.5)
    assert float(np.mean(coh[sel])) == pytest.approx(r**2, abs=0.04)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"wavelength_band": (1.0, 300.0)}, "outside the validity"),
        ({"wavelength_band": (1.6, 1000.0)}, "outside the validity"),
        ({"wavelength_band": (0.3, 50.0), "step": 0.25}, "Nyquist"),
        ({"length": 100.1}, "whole number of steps"),
        ({"method": "fourier"}, "unknown synthesis method"),
        ({"seed": -1}, "seed"),
        ({"step": float("nan")}, "step"),
    ],
)
def test_bad_synthesis_input(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {"length": 100.0, "step": 0.25}
    args.update(kwargs)
    with pytest.raises(InvalidInputError, match=match):
        track.synthesize(track.fra(4), ["alignment"], **args)  # type: ignore[arg-type]


# -------------------------------------------------------------------------------- measured track


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def test_read_csv_units_rails_and_resample(tmp_path: Path) -> None:
    x = np.arange(0, 50.0, 0.5)
    yl, yr = 1.0 * np.sin(x / 5), 1.0 * np.sin(x / 5) + 0.2 * np.cos(x / 3)
    zl, zr = 0.3 * np.cos(x / 7), 0.3 * np.cos(x / 7) + 0.5 * np.sin(x / 4)
    rows = "\n".join(
        f"{a * 1000:.6f},{b:.17g},{c:.17g},{d:.17g},{e:.17g}"
        for a, b, c, d, e in zip(x, yl, yr, zl, zr, strict=True)
    )
    p = _write(
        tmp_path / "m.csv",
        "distance [mm],left_lateral [in],right_lateral [in],left_vertical [in],right_vertical [in]\n" + rows,
    )
    t = read = track.read_csv(p)
    inch = 0.0254
    np.testing.assert_allclose(read.distance, x, atol=1e-9)
    np.testing.assert_allclose(t["alignment"], inch * 0.5 * (yl + yr), atol=1e-12)
    np.testing.assert_allclose(t["gauge"], inch * (yr - yl), atol=1e-12)
    np.testing.assert_allclose(t["cross_level"], inch * (zr - zl), atol=1e-12)
    back = t.rails()
    np.testing.assert_allclose(back["left_vertical"], inch * zl, atol=1e-12)
    np.testing.assert_allclose(back["right_lateral"], inch * yr, atol=1e-12)
    # the right rail 10 mm lower than the left: positive cross-level (positive roll lowers the right)
    assert track.rails_to_irregularities(0, 0, 0.0, 0.010)["cross_level"] == pytest.approx(0.010)
    r = t.resample(0.25)
    assert r.step == 0.25 and r.distance[-1] == pytest.approx(x[-1])
    np.testing.assert_allclose(r["alignment"][::2], t["alignment"], atol=1e-15)
    # bare header + units argument; synthesised CSV round trip
    s = track.synthesize(track.fra(5), ["alignment", "gauge"], length=64.0, step=0.25, seed=1)
    s.to_csv(tmp_path / "s.csv")
    back2 = track.read_csv(tmp_path / "s.csv", units="m")
    np.testing.assert_array_equal(back2["gauge"], s["gauge"])


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ("distance [m],alignment [mm]\n0,1\n1,2\n0.5,3\n3,1\n", "line 4: distance 0.5 m is not above"),
        ("distance [m],alignment [mm]\n0,1\n1,2\n2,3\n9,1\n10,2\n", "lines 4-5: gap of 7 m"),
        ("distance [m],alignment [mm]\n0,1\n1,nan\n2,3\n", "line 3, column 'alignment'"),
        ("distance [m],alignment [furlong]\n0,1\n1,2\n2,3\n", "unknown unit 'furlong'"),
        ("distance [m],alignment\n0,1\n1,2\n2,3\n", "has no unit"),
        ("distance [m],wobble [mm]\n0,1\n1,2\n2,3\n", "unknown quantity"),
        ("distance [m],alignment [mm]\n0,1\n1,x\n2,3\n", "'x' is not a number"),
        ("distance [m],left_lateral [mm]\n0,1\n1,2\n2,3\n", "need all four"),
    ],
)
def test_read_csv_errors_name_the_problem(tmp_path: Path, body: str, match: str) -> None:
    with pytest.raises(InvalidInputError, match=match):
        track.read_csv(_write(tmp_path / "bad.csv", body))


def test_read_csv_spike(tmp_path: Path) -> None:
    x = np.arange(200) * 0.25
    y = 2.0 * np.sin(x / 3)
    y[120] += 40.0
    body = "distance [m],profile [mm]\n" + "\n".join(f"{a},{b}" for a, b in zip(x, y, strict=True))
    with pytest.raises(InvalidInputError, match="line 122, column 'profile': spike"):
        track.read_csv(_write(tmp_path / "spike.csv", body))
    assert track.read_csv(tmp_path / "spike.csv", spike_threshold=None)["profile"][120] == pytest.approx(
        y[120] * 1e-3
    )


# --------------------------------------------------------------------------------------- chords


@pytest.mark.parametrize("wavelength", [3.0, 4.72, 9.45, 12.0, 18.9, 25.0, 37.8, 60.0, 150.0])
def test_mco_of_a_sinusoid_is_exact(wavelength: float) -> None:
    chord, step = 18.9, 0.05  # L/2 = 189 steps
    n = 12000
    x = step * np.arange(n)
    w = TWO_PI / wavelength
    y = np.cos(w * x + 0.3)
    m = track.mid_chord_offset(y, step, chord)
    h = float(track.mco_transfer(w, chord))
    assert h == pytest.approx(1 - math.cos(w * chord / 2), abs=1e-15)
    inner = ~np.isnan(m)
    assert np.max(np.abs(m[inner] - h * y[inner])) < 1e-12


def test_mco_inverse_recovers_band_limited_alignment() -> None:
    chord, step = track.DEFAULT_CHORD, track.DEFAULT_CHORD / 2 / 62  # L/2 = 62 steps
    n = 2**14
    length = n * step
    x = step * np.arange(n)
    rng = np.random.default_rng(5)
    k = np.arange(1, n // 2)
    w = TWO_PI * k / length
    h = track.mco_transfer(w, chord)
    keep = (h >= 0.1) & (w < TWO_PI / 2.0)  # away from the zeros (|H| >= 10 eps, eps = 0.01)
    amps = np.where(keep, 1e-3 * (w / w[0]) ** -1.0, 0.0)
    phases = rng.uniform(0, TWO_PI, k.size)
    spec = np.zeros(n // 2 + 1, dtype=complex)
    spec[1 : n // 2] = 0.5 * n * amps * np.exp(1j * phases)
    y = np.fft.irfft(spec, n=n)  # = Σ amps·cos(Ω x + φ)
    assert y[7] == pytest.approx(float(np.sum(amps * np.cos(w * x[7] + phases))), rel=1e-9)
    m = track.mid_chord_offset(y, step, chord, periodic=True)
    back = track.alignment_from_mco(m, step, chord, regularisation=0.01)
    err = np.max(np.abs(back - y)) / np.max(np.abs(y))
    assert err < 0.01, err
    # the report's compensation S_m/H² is infinite at the zeros; the regularised one is bounded
    z = track.mco_zeros(chord, 2.0)
    assert z[0] == pytest.approx(TWO_PI / (chord / 2))
    assert (
        np.isinf(track.compensate_mco_psd(z[:1], [1.0], chord)[0])
        or track.compensate_mco_psd(z[:1], [1.0], chord)[0] > 1e20
    )
    assert track.compensate_mco_psd(z[:1], [1.0], chord, regularisation=0.01)[0] < 1e-3


# ------------------------------------------------------------------------------ wheelset inputs


def test_wheelset_inputs_are_delayed_copies() -> None:
    t = track.synthesize(track.fra(4), ["alignment"], length=2048.0, step=0.25, seed=4)
    axles = [10.0, 8.25, -8.25, -10.0]  # [m], two two-axle trucks
    v = 25.0
    inp = track.wheelset_inputs(t, axles, v)
    dt = 0.25 / v
    lead = inp.channels["alignment"][0]
    for i, a in enumerate(axles):
        shift = round((10.0 - a) / 0.25)  # samples behind the leading axle
        np.testing.assert_allclose(inp.channels["alignment"][i][shift:], lead[: -shift or None], atol=1e-15)
    np.testing.assert_allclose(track.axle_delays(axles, v), (10.0 - np.array(axles)) / v)
    # cross-spectrum phase against scipy's CSD estimate (scipy: Pxy = E[conj(X)·Y])
    om = np.array([TWO_PI * 0.5])
    sij = track.wheelset_cross_spectra(t.spectrum, "alignment", axles, v, om)
    f, pxy = signal.csd(inp.channels["alignment"][0], inp.channels["alignment"][2], fs=1 / dt, nperseg=2048)
    j = int(np.argmin(np.abs(f - 0.5)))
    expected = np.conj(sij[0, 2, 0])  # E[conj(U_0) U_2] = conj(S_02)
    assert np.angle(pxy[j] / expected) == pytest.approx(0.0, abs=0.15)
    assert sij[0, 0, 0].real == pytest.approx(float(t.spectrum.temporal_psd("alignment", om, v)[0]))
    with pytest.raises(InvalidInputError, match="speed"):
        track.wheelset_inputs(t, axles, 0.0)


# ----------------------------------------------------------------------------------------- layout


def test_layout_closed_forms() -> None:
    lay = track.Layout.simple_curve(radius=-800.0, cant=0.12, transition_length=60.0, curve_length=200.0)
    g, two_b = 9.80665, 1.5
    d = np.array(
        [50.0, 130.0, 250.0, 390.0, 500.0]
    )  # tangent, mid-transition, curve, mid-transition, tangent
    v = 30.0
    out = lay.at(d, v)
    np.testing.assert_allclose(out["curvature"], [0, -1 / 1600, -1 / 800, -1 / 1600, 0], atol=1e-15)
    np.testing.assert_allclose(out["cant"], [0, 0.06, 0.12, 0.06, 0], atol=1e-15)
    phi = math.asin(0.12 / two_b)
    assert out["lateral_acceleration"][2] == pytest.approx(
        v**2 / 800 * math.cos(phi) - g * math.sin(phi), rel=1e-12
    )
    assert out["cant_deficiency"][2] == pytest.approx(two_b * v**2 / (800 * g) - 0.12, rel=1e-12)
    balance = math.sqrt(0.12 * g * 800 / two_b)  # equilibrium speed of the curve
    assert lay.at([250.0], balance)["cant_deficiency"][0] == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(InvalidInputError, match="radius"):
        track.Segment("curve", 100.0, radius=0.0)


# --------------------------------------------------------------------------------------------- CLI


def test_cli_synthesis_and_measured_psd(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out, png = tmp_path / "track.csv", tmp_path / "psd.png"
    argv = [
        "track",
        "--spectrum",
        "fra-class-4",
        "--channel",
        "alignment",
        "--length",
        "2000",
        "--step",
        "0.25",
    ]
    assert main([*argv, "--seed", "1", "--out", str(out), "--plot", str(png)]) == 0
    assert png.stat().st_size > 1000
    header = out.read_text().splitlines()[0]
    assert header == "distance,alignment"
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape == (8000, 2)
    np.testing.assert_array_equal(
        data[:, 1],
        track.synthesize(track.fra(4), ["alignment"], length=2000.0, step=0.25, seed=1)["alignment"],
    )
    assert main(["track", "--input", str(out), "--units", "m", "--psd"]) == 0
    assert "PSD values" in capsys.readouterr().out
    assert main([*argv, "--wavelength-min", "0.2"]) == 1
    assert "Nyquist" in capsys.readouterr().err
    assert main(["track", "--input", str(out), "--psd"]) == 1
    assert "has no unit" in capsys.readouterr().err


def test_report_compensation_puts_peaks_at_the_chord_zeros() -> None:
    # Figure 4-2: dividing a measured MCO spectrum by H² amplifies the measurement noise at the
    # zeros of H (λ = L/2, L/4 for the 62 ft chord); away from them it restores the true spectrum.
    chord = track.DEFAULT_CHORD
    step = chord / 2 / 62
    n = 2**15
    s = track.fra(4)
    y = track.synthesize(s, ["alignment"], length=n * step, step=step, seed=11)["alignment"]
    m = track.mid_chord_offset(y, step, chord, periodic=True)
    m = m + 2e-4 * np.random.default_rng(0).standard_normal(n)  # 0.2 mm rms measurement noise
    w, sm = track.estimate_psd(m, step, segment_length=4096 * step)
    true = s.psd("alignment", w)
    comp = track.compensate_mco_psd(w, sm, chord)
    reg = track.compensate_mco_psd(w, sm, chord, regularisation=0.05)
    for z in track.mco_zeros(chord, 1.5):  # 9.45 m and 4.72 m
        j = int(np.argmin(np.abs(w - z)))
        assert comp[j] > 100 * true[j]
        assert reg[j] < true[j]
    away = (w > 0.1) & (w < 1.0) & (track.mco_transfer(w, chord) > 0.5)
    assert float(np.median(comp[away] / true[away])) == pytest.approx(1.0, abs=0.05)
