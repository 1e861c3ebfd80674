"""Records (CSV, HDF5, NetCDF), calibration, model variables, windows, statistics; spectra and correlation."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import signal as sps
from scipy import stats

from freightdyn.errors import InvalidInputError
from freightdyn.signals import (
    Record,
    correlation,
    csd,
    psd,
    read,
    statistics,
    transfer_function,
)
from freightdyn.signals.records import plot_time_histories
from freightdyn.signals.spectral import plot_spectrum, plot_transfer
from synth_signals import sdof_random

FS = 50.0


def _channels(n: int = 500) -> dict[str, np.ndarray]:
    t = np.arange(n) / FS
    return {"y_front": 0.01 * np.sin(2 * np.pi * 1.4 * t), "y_rear": 0.01 * np.sin(2 * np.pi * 1.4 * t - 0.5)}


def _save(fig: Any, path: Path) -> None:
    import matplotlib.pyplot as plt

    fig.savefig(path)
    plt.close(fig)


def test_csv_with_time_column_and_units(tmp_path: Path) -> None:
    ch = _channels()
    t = 2.0 + np.arange(500) / FS
    path = tmp_path / "run.csv"
    with path.open("w") as fh:
        fh.write("# test run\ntime [s],y_front [m],y_rear [m]\n")
        for i in range(500):
            fh.write(f"{t[i]:.6f},{ch['y_front'][i]:.9e},{ch['y_rear'][i]:.9e}\n")
    rec = read(path)
    assert rec.fs == pytest.approx(FS, rel=1e-6)
    assert rec.t0 == pytest.approx(2.0)
    assert rec.units == {"y_front": "m", "y_rear": "m"}
    np.testing.assert_allclose(rec["y_rear"], ch["y_rear"], rtol=1e-8, atol=1e-15)
    with pytest.raises(InvalidInputError, match="disagrees"):
        read(path, fs=10.0)


def test_csv_without_time_needs_fs(tmp_path: Path) -> None:
    path = tmp_path / "raw.csv"
    path.write_text("a,b\n1,2\n3,4\n5,6\n")
    with pytest.raises(InvalidInputError, match="sampling rate"):
        read(path)
    assert read(path, fs=100.0).n == 3
    bad = tmp_path / "uneven.csv"
    bad.write_text("t,a\n0,1\n0.1,2\n0.3,3\n")
    with pytest.raises(InvalidInputError, match="equally spaced"):
        read(bad)


def test_hdf5_and_netcdf(tmp_path: Path) -> None:
    h5py = pytest.importorskip("h5py")
    netcdf4 = pytest.importorskip("netCDF4")
    ch = _channels()
    h5 = tmp_path / "run.h5"
    with h5py.File(h5, "w") as f:
        f.attrs["fs"] = FS
        for k, v in ch.items():
            f[k] = v
            f[k].attrs["units"] = "m"
    rec = read(h5)
    assert rec.fs == FS and rec.units["y_front"] == "m"
    np.testing.assert_array_equal(rec["y_front"], ch["y_front"])
    nc = tmp_path / "run.nc"
    with netcdf4.Dataset(nc, "w") as ds:
        ds.createDimension("time", 500)
        tv = ds.createVariable("time", "f8", ("time",))
        tv[:] = np.arange(500) / FS
        tv.units = "s"
        for k, v in ch.items():
            var = ds.createVariable(k, "f8", ("time",))
            var[:] = v
            var.units = "m"
    rec = read(nc)
    assert rec.fs == pytest.approx(FS)
    assert set(rec.channels) == set(ch)
    np.testing.assert_array_equal(rec["y_rear"], ch["y_rear"])


def test_calibrate_combine_window_resample_detrend() -> None:
    ch = _channels(1000)
    raw = {k: v / 2e-3 + 0.5 for k, v in ch.items()}  # volts: 2 mV per metre... and an offset
    rec = Record(raw, FS, {k: "V" for k in raw})
    eng = rec.calibrate({k: 2e-3 for k in raw}, {k: -1e-3 for k in raw}, {k: "m" for k in raw})
    np.testing.assert_allclose(eng["y_front"], ch["y_front"], atol=1e-15)
    # The report's model variables: truck lateral = mean, warp-like = difference over a 1.7 m base.
    mv = eng.combine(
        {"lateral": {"y_front": 0.5, "y_rear": 0.5}, "warp": {"y_front": 1 / 1.7, "y_rear": -1 / 1.7}},
        units={"warp": "rad"},
    )
    np.testing.assert_allclose(mv["lateral"], 0.5 * (ch["y_front"] + ch["y_rear"]), atol=1e-15)
    assert mv.units == {"lateral": "m", "warp": "rad"}
    w = mv.window(2.0, 4.0)
    assert w.n == 100 and w.t0 == pytest.approx(2.0)
    r = mv.resample(25.0)
    assert r.fs == 25.0 and r.n == 500
    # The 1.4 Hz sine survives the polyphase filter (amplitude within 1 % away from the ends).
    assert np.max(np.abs(r["lateral"][50:-50])) == pytest.approx(np.max(np.abs(mv["lateral"])), rel=0.01)
    drift = Record({"x": np.arange(100.0) * 0.3 + 2.0}, 10.0).detrend("linear")
    assert np.max(np.abs(drift["x"])) < 1e-12
    with pytest.raises(InvalidInputError, match="no channel"):
        rec["nope"]
    with pytest.raises(InvalidInputError, match="leaves"):
        rec.window(100.0, 200.0)


def test_statistics_of_gaussian() -> None:
    x = np.random.default_rng(4).normal(0.2, 1.5, 200_000)
    st = statistics(x, bins=80)
    assert st.mean == pytest.approx(0.2, abs=0.01)
    assert st.std == pytest.approx(1.5, rel=0.01)
    assert np.sum(st.density * np.diff(st.edges)) == pytest.approx(1.0)
    assert st.distribution[-1] == pytest.approx(1.0)
    centre = 0.5 * (st.edges[1:] + st.edges[:-1])
    k = np.abs(centre - 0.2) < 3.0
    np.testing.assert_allclose(st.density[k], stats.norm.pdf(centre[k], 0.2, 1.5), atol=0.01)
    cdf = stats.norm.cdf(st.edges[1:], 0.2, 1.5)
    assert np.max(np.abs(st.distribution - cdf)) < 0.005


def test_psd_white_noise_level_and_parseval() -> None:
    x = np.random.default_rng(5).standard_normal(100_000)
    spec = psd(x, FS, nperseg=1024)
    # One-sided PSD of unit white noise: 2 σ²/fs; integrates to the variance.
    assert float(np.mean(spec.density[5:-5])) == pytest.approx(2.0 / FS, rel=0.02)
    assert float(np.sum(spec.density) * spec.resolution) == pytest.approx(np.var(x), rel=0.02)
    assert spec.enbw_bins == pytest.approx(1.5, rel=0.01)  # Hann


def test_prewhitening_recolours_and_lowers_leakage() -> None:
    # A displacement spectrum falling as 1/f⁴: with a boxcar window the leakage of the 1 Hz peak
    # (sidelobes falling as 1/f²) swamps the true spectrum at high frequency; first-difference
    # pre-whitening removes that bias (Hann, whose sidelobes fall faster, is the reference) and
    # leaves the estimate unchanged where it was right.
    x = sdof_random(1.0, 0.05, FS, 200_000, seed=3)
    hann = psd(x, FS, nperseg=2048)
    f = hann.frequency
    assert np.allclose(psd(x, FS, nperseg=2048, prewhiten=0.95).density[3:], hann.density[3:], rtol=0.01)
    box = psd(x, FS, nperseg=2048, window="boxcar")
    box_pre = psd(x, FS, nperseg=2048, window="boxcar", prewhiten=0.95)
    for lo in (5.0, 10.0, 20.0):
        k = (f > lo) & (f < lo + 5)
        ratio = float(np.median(box.density[k] / hann.density[k]))
        ratio_pre = float(np.median(box_pre.density[k] / hann.density[k]))
        assert ratio > 3.0
        assert ratio_pre == pytest.approx(1.0, abs=0.25)


def test_transfer_function_and_coherence() -> None:
    rng = np.random.default_rng(8)
    x = rng.standard_normal(80_000)
    b, a = sps.butter(2, 4.0, fs=FS)
    y = sps.lfilter(b, a, x)
    tf = transfer_function(x, y, FS, nperseg=512)
    _, h = sps.freqz(b, a, worN=tf.frequency, fs=FS)
    k = tf.frequency < 8.0
    np.testing.assert_allclose(np.abs(tf.h[k]), np.abs(h[k]), rtol=0.02, atol=1e-3)
    np.testing.assert_allclose(np.angle(tf.h[k] / h[k]), 0.0, atol=0.05)
    assert np.all(tf.coherence[k] > 0.98)
    # Output noise: H1 stays unbiased, H2 reads high, H1/H2 = coherence.
    yn = y + 0.5 * rng.standard_normal(y.size)
    h1 = transfer_function(x, yn, FS, nperseg=512)
    h2 = transfer_function(x, yn, FS, nperseg=512, estimator="H2")
    j = (tf.frequency > 0.5) & (tf.frequency < 3.0)
    np.testing.assert_allclose(np.abs(h1.h[j]), np.abs(h[j]), rtol=0.08)
    assert np.all(np.abs(h2.h[j]) > np.abs(h1.h[j]))
    np.testing.assert_allclose(np.abs(h1.h[j] / h2.h[j]), h1.coherence[j], rtol=1e-6)
    g = csd(x, y, FS, nperseg=512)
    assert g.density.shape == tf.frequency.shape


def test_correlation_against_numpy() -> None:
    rng = np.random.default_rng(9)
    x = rng.standard_normal(5000)
    y = np.roll(x, 7) + 0.1 * rng.standard_normal(5000)
    lags, r = correlation(x, y, FS, max_lag=0.5, scale="coefficient")
    assert lags[np.argmax(r)] == pytest.approx(7 / FS)
    lags, r0 = correlation(x, fs=FS, max_lag=0.2)
    xm = x - x.mean()
    direct = np.array([np.sum(xm[: xm.size - k] * xm[k:]) / xm.size for k in range(11)])
    np.testing.assert_allclose(r0[lags >= 0], direct, rtol=1e-9, atol=1e-12)
    assert r0[lags == 0][0] == pytest.approx(np.var(x))


def test_plots(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    rec = Record(_channels(), FS, {"y_front": "m", "y_rear": "m"})
    _save(plot_time_histories(rec, shade=[(1.0, 2.0)]), tmp_path / "t.png")
    x = np.random.default_rng(1).standard_normal(4000)
    _save(plot_spectrum(psd(x, FS), mark=3.0), tmp_path / "p.png")
    _save(plot_transfer(transfer_function(x, np.roll(x, 2), FS)), tmp_path / "h.png")
    assert all((tmp_path / n).stat().st_size > 5000 for n in ("t.png", "p.png", "h.png"))


def test_spectral_bad_input() -> None:
    x = np.random.default_rng(1).standard_normal(1000)
    with pytest.raises(InvalidInputError, match="nperseg"):
        psd(x, FS, nperseg=5000)
    with pytest.raises(InvalidInputError, match="overlap"):
        psd(x, FS, overlap=1.0)
    with pytest.raises(InvalidInputError, match="prewhiten"):
        psd(x, FS, prewhiten=1.0)
    with pytest.raises(InvalidInputError, match="differ in length"):
        csd(x, x[:500], FS)
    with pytest.raises(InvalidInputError, match="constant"):
        psd(np.ones(1000), FS)
    assert math.isfinite(psd(x, FS).density.sum())
