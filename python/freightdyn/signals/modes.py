"""Mode shapes from cross-spectra: amplitude ratios and phases between channels at a mode's frequency."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from freightdyn.errors import InvalidInputError
from freightdyn.signals._checks import positive, sampling_rate, series
from freightdyn.signals.spectral import csd, psd

__all__ = ["ModeShape", "mode_shape"]


@dataclass(frozen=True)
class ModeShape:
    """Operating deflection shape at ``frequency`` relative to the ``reference`` channel.

    Attributes
    ----------
    frequency
        Analysis frequency [Hz] (the PSD bin nearest the requested one).
    reference
        Name of the reference channel.
    amplitude
        Channel -> |G_rj / G_rr| [unit_j / unit_r] (H1 from the reference to the channel).
    phase
        Channel -> phase of channel j relative to the reference [deg], in (−180, 180].
    coherence
        Channel -> coherence with the reference at ``frequency`` [-] (near 1 where one mode
        dominates; a low value means the ratio is not a mode shape).
    """

    frequency: float
    reference: str
    amplitude: dict[str, float]
    phase: dict[str, float]
    coherence: dict[str, float]

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict with units."""
        return {
            "frequency": self.frequency,
            "reference": self.reference,
            "amplitude": self.amplitude,
            "phase": self.phase,
            "coherence": self.coherence,
            "units": {
                "frequency": "Hz",
                "amplitude": "channel unit / reference unit",
                "phase": "deg",
                "coherence": "-",
            },
        }


def mode_shape(
    channels: Mapping[str, ArrayLike],
    fs: float,
    frequency: float,
    *,
    reference: str | None = None,
    nperseg: int | None = None,
    window: str = "hann",
    overlap: float = 0.5,
) -> ModeShape:
    """Amplitude ratios and phases of ``channels`` at ``frequency`` [Hz] from Welch cross-spectra.

    Near a lightly damped, well separated mode the response is dominated by that mode, so
    H1 = G_rj/G_rr at its frequency is the ratio of the mode-shape components j and r (the report,
    chapter 4: "cross spectral density and transfer function analysis ... to estimate mode shapes,
    i.e., amplitude and phase angle relationships between component motions").

    Parameters
    ----------
    channels
        Name -> record (equal lengths) [their units].
    fs
        Sampling rate [Hz].
    frequency
        The mode's frequency [Hz] (e.g. from :func:`random_decrement` or :func:`half_power`).
    reference
        Reference channel (default: the first).
    nperseg, window, overlap
        Welch options (:mod:`freightdyn.signals.spectral`).
    """
    fs = sampling_rate(fs)
    f0 = positive("frequency", frequency, "Hz")
    if f0 >= fs / 2:
        raise InvalidInputError(f"frequency = {f0} Hz must be below fs/2 = {fs / 2} Hz")
    if not channels:
        raise InvalidInputError("mode_shape needs at least one channel")
    data = {k: series(f"channel {k!r}", v, min_length=16) for k, v in channels.items()}
    ref = reference if reference is not None else next(iter(data))
    if ref not in data:
        raise InvalidInputError(f"reference channel {ref!r} is not among {', '.join(data)}")
    kw: dict[str, Any] = {"nperseg": nperseg, "window": window, "overlap": overlap}
    grr = psd(data[ref], fs, **kw)
    i = int(np.argmin(np.abs(grr.frequency - f0)))
    amp, ph, coh = {}, {}, {}
    for name, x in data.items():
        g = csd(data[ref], x, fs, **kw).density[i]
        gjj = psd(x, fs, **kw).density[i]
        h = g / grr.density[i]
        amp[name] = float(abs(h))
        ph[name] = float(np.degrees(np.angle(h)))
        coh[name] = float(abs(g) ** 2 / (grr.density[i] * gjj))
    return ModeShape(float(grr.frequency[i]), ref, amp, ph, coh)
