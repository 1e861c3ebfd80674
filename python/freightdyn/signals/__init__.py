"""Test-data analysis: records, spectra, damping estimation, random decrement, hunting statistics.

What a test engineer runs on a day of field data (the report, chapter 4, "Data Analysis
Techniques" and "Results"):

* :mod:`~freightdyn.signals.records`: read CSV/HDF5/NetCDF records, calibrate channels, combine them
  into model variables, cut windows, resample, detrend, statistics, time-history plots;
* :mod:`~freightdyn.signals.spectral`: PSD, CSD, correlation, transfer functions, coherence;
* :mod:`~freightdyn.signals.damping`: frequency and damping ratio by the half-power bandwidth, the
  random decrement technique and the logarithmic decrement (with Coulomb-friction decay);
* :mod:`~freightdyn.signals.modes`: mode shapes from cross-spectra;
* :mod:`~freightdyn.signals.hunting`: hunting bursts, percent of time hunting per speed, damping and
  frequency vs speed outside the hunting periods.

Numbers are in the channels' own units (SI when the record is calibrated so); times [s],
frequencies [Hz], damping ratios [-].
"""

from __future__ import annotations

from freightdyn.signals.damping import (
    FreeDecay,
    ModalEstimate,
    RandomDecrement,
    half_power,
    log_decrement,
    random_decrement,
    triggers,
)
from freightdyn.signals.hunting import (
    HuntingDetection,
    HuntingStatistics,
    damping_vs_speed,
    detect_hunting,
    hunting_by_speed,
)
from freightdyn.signals.modes import ModeShape, mode_shape
from freightdyn.signals.records import Record, Statistics, plot_time_histories, read, statistics
from freightdyn.signals.spectral import (
    Spectrum,
    TransferFunction,
    coherence,
    correlation,
    csd,
    psd,
    transfer_function,
)

__all__ = [
    "FreeDecay",
    "HuntingDetection",
    "HuntingStatistics",
    "ModalEstimate",
    "ModeShape",
    "RandomDecrement",
    "Record",
    "Spectrum",
    "Statistics",
    "TransferFunction",
    "coherence",
    "correlation",
    "csd",
    "damping_vs_speed",
    "detect_hunting",
    "half_power",
    "hunting_by_speed",
    "log_decrement",
    "mode_shape",
    "plot_time_histories",
    "psd",
    "random_decrement",
    "read",
    "statistics",
    "transfer_function",
    "triggers",
]
