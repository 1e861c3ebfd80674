"""The inputs each wheelset of a vehicle receives from the track.

Axle i sits at the longitudinal position a_i [m] of the vehicle (positive forward, x of
``docs/conventions.md``). With the vehicle's reference point at s(t) = s₀ + V·t, axle i sees the
irregularity at x = s(t) + a_i, so the leading axle (largest a) sees a feature first and axle i
sees it Δx_i/V later, with Δx_i = a_lead − a_i ≥ 0.

In the frequency domain the input of axle i is the leading axle's times exp(−iωΔx_i/V), and the
cross-spectral density of axles i and j (convention S_ij = E[U_i·conj(U_j)]) is

    S_ij(ω) = S_t(ω)·exp(−iω(Δx_i − Δx_j)/V),   S_t(ω) = S(ω/V)/V   [m²/(rad/s)].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn._args import finite
from freightdyn.errors import InvalidInputError
from freightdyn.track.irregularities import TrackIrregularities
from freightdyn.track.spectra import Spectrum

__all__ = ["WheelsetInputs", "axle_delays", "phase_factors", "wheelset_cross_spectra", "wheelset_inputs"]


def _axles(axle_positions: Sequence[float]) -> NDArray[np.float64]:
    a = np.asarray([finite("axle_positions", v) for v in axle_positions], dtype=np.float64)
    if a.size == 0:
        raise InvalidInputError("axle_positions must list at least one axle position [m]")
    return a


def _speed(speed: float) -> float:
    v = finite("speed", speed)
    if v <= 0:
        raise InvalidInputError(f"speed = {v} m/s must be positive")
    return v


def axle_delays(axle_positions: Sequence[float], speed: float) -> NDArray[np.float64]:
    """Time delay of each axle behind the leading one [s]: (a_lead − a_i)/V."""
    a = _axles(axle_positions)
    return np.asarray((a.max() - a) / _speed(speed), dtype=np.float64)


def phase_factors(
    axle_positions: Sequence[float], speed: float, angular_frequency: ArrayLike
) -> NDArray[np.complex128]:
    """exp(−iωΔx_i/V) per axle and frequency, shape (n_axles, n_ω); ω in [rad/s]."""
    w = np.atleast_1d(np.asarray(angular_frequency, dtype=np.float64))
    return np.asarray(np.exp(-1j * np.outer(axle_delays(axle_positions, speed), w)), dtype=np.complex128)


def wheelset_cross_spectra(
    spectrum: Spectrum,
    channel: str,
    axle_positions: Sequence[float],
    speed: float,
    angular_frequency: ArrayLike,
) -> NDArray[np.complex128]:
    """S_ij(ω) [m²/(rad/s)], shape (n_axles, n_axles, n_ω), one-sided in ω [rad/s] (module doc)."""
    w = np.atleast_1d(np.asarray(angular_frequency, dtype=np.float64))
    st = spectrum.temporal_psd(channel, w, speed)
    p = phase_factors(axle_positions, speed, w)
    return np.asarray(st[None, None, :] * p[:, None, :] * np.conj(p)[None, :, :], dtype=np.complex128)


@dataclass(frozen=True)
class WheelsetInputs:
    """Time histories of the track inputs at each axle.

    Attributes
    ----------
    time : ndarray
        Time [s] from when the rearmost axle is at the start of the record.
    axle_positions : ndarray
        a_i [m].
    channels : dict[str, ndarray]
        Per channel, shape (n_axles, n_t) [m].
    speed : float
        V [m/s].
    """

    time: NDArray[np.float64]
    axle_positions: NDArray[np.float64]
    channels: dict[str, NDArray[np.float64]]
    speed: float


def wheelset_inputs(
    track: TrackIrregularities,
    axle_positions: Sequence[float],
    speed: float,
    *,
    time_step: float | None = None,
    channels: Sequence[str] | None = None,
) -> WheelsetInputs:
    """Each axle's input [m] versus time while the whole vehicle is on the record.

    Parameters
    ----------
    track : TrackIrregularities
        The irregularities (uniform grid).
    axle_positions : Sequence[float]
        Longitudinal positions a_i of the axles on the vehicle [m], positive forward.
    speed : float
        Forward speed V [m/s].
    time_step : float, optional
        Output step [s] (default step/V, one track sample per step); values between track samples
        are interpolated linearly.
    channels : Sequence[str], optional
        Which channels (default all of the track's).
    """
    a = _axles(axle_positions)
    v = _speed(speed)
    dt = track.step / v if time_step is None else finite("time_step", time_step)
    if dt <= 0:
        raise InvalidInputError(f"time_step = {dt} s must be positive")
    x0, x1 = float(track.distance[0]), float(track.distance[-1])
    span = float(a.max() - a.min())
    travel = x1 - x0 - span
    if travel <= 0:
        raise InvalidInputError(
            f"the record ({x1 - x0:.6g} m) is not longer than the axle spread ({span:.6g} m)"
        )
    nt = math.floor(travel / (v * dt) * (1 + 1e-12)) + 1
    t = np.asarray(dt * np.arange(nt), dtype=np.float64)
    s = x0 - a.min() + v * t  # vehicle reference point: rearmost axle starts at x0
    names = list(track.channels) if channels is None else list(channels)
    out = {c: np.stack([np.interp(s + ai, track.distance, track[c]) for ai in a]) for c in names}
    return WheelsetInputs(t, a, out, v)
