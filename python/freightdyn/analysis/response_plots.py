"""Plots of the forced response: PSD panels like the report's Figure 2-6, and Bode plots."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from freightdyn._plotting import pyplot
from freightdyn.analysis.response import FrequencyResponse, ResponsePSD
from freightdyn.errors import InvalidInputError

__all__ = ["dropout_frequencies", "plot_bode", "plot_psd_panels"]


def dropout_frequencies(
    speed: float, spacing: float, f_max: float, *, symmetric: bool = False
) -> list[float]:
    """Frequencies [Hz] where a travelling chord of length ``spacing`` [m] filters out the input.

    A body resting at two points a distance L apart sees (u(t) ± u(t − L/V))/2 for its centre
    (bounce, lateral) and its rotation (pitch, yaw): the rotation vanishes at f = n·V/L, the centre
    (``symmetric``) at f = (n − ½)·V/L, n = 1, 2, ... up to ``f_max`` [Hz].
    """
    if not (speed > 0 and spacing > 0 and f_max > 0):
        raise InvalidInputError("speed, spacing and f_max must be > 0")
    step = speed / spacing
    first = 0.5 * step if symmetric else step
    return [float(x) for x in np.arange(first, f_max, step)]


def plot_psd_panels(
    psd: ResponsePSD,
    outputs: Sequence[str] | None = None,
    *,
    dropouts: Sequence[tuple[str, Sequence[float]]] = (),
    kinematic_from: str | None = None,
    title: str = "",
) -> Any:
    """PSD panels (log scale) of several outputs, like Figure 2-6 of the 1981 report.

    Parameters
    ----------
    psd : ResponsePSD
        Response PSDs [unit²/Hz].
    outputs : Sequence[str] | None
        Outputs to draw, one panel each (default: the first four).
    dropouts : Sequence[tuple[str, Sequence[float]]]
        (label, frequencies [Hz]) families drawn as vertical dashed lines.
    kinematic_from : str | None
        Output whose largest local PSD peak below 2 Hz is marked as the kinematic mode.
    title : str
        Figure title.

    Returns
    -------
    The matplotlib figure.
    """
    plt = pyplot()
    names = list(outputs or psd.outputs[:4])
    rows = (len(names) + 1) // 2
    fig, axes = plt.subplots(rows, 2 if len(names) > 1 else 1, figsize=(10, 3.2 * rows), squeeze=False)
    f = psd.frequency
    peak = None
    if kinematic_from is not None:
        s = psd.get(kinematic_from)
        # The largest interior local maximum below 2 Hz (the input spectrum itself rises
        # towards low frequencies, so the global maximum is often the grid's first point).
        inner = np.arange(1, s.size - 1)
        local = inner[(s[inner] > s[inner - 1]) & (s[inner] >= s[inner + 1]) & (f[inner] <= 2.0)]
        if local.size:
            peak = float(f[local[int(np.argmax(s[local]))]])
    styles = ["C3--", "C2:", "C4-.", "C1--"]
    for ax, name in zip(axes.ravel(), names, strict=False):
        s = psd.get(name)
        ax.semilogy(f, np.maximum(s, np.finfo(float).tiny), "C0-")
        unit = psd.units[psd.outputs.index(name)]
        ax.set_title(name)
        ax.set_ylabel(f"PSD [{unit}²/Hz]")
        ax.set_xlabel("frequency [Hz]")
        for (label, freqs), style in zip(dropouts, styles, strict=False):
            for k, fr in enumerate(freqs):
                if f[0] <= fr <= f[-1]:
                    ax.axvline(
                        fr, color=style[:2], linestyle=style[2:], lw=0.8, label=label if k == 0 else None
                    )
        if peak is not None:
            ax.axvline(peak, color="k", lw=0.8, label=f"kinematic mode {peak:.2f} Hz")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.ravel()[len(names) :]:
        ax.set_visible(False)
    axes.ravel()[0].legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_bode(response: FrequencyResponse, output: str | int, input: str | int = 0) -> Any:
    """Amplitude (log-log) and phase [deg] of one transfer function vs frequency [Hz]."""
    plt = pyplot()
    o, i = response.index(output, input)
    h = response.values[o, i]
    f = response.frequency
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    a1.loglog(f, np.maximum(np.abs(h), np.finfo(float).tiny))
    a1.set_ylabel(f"|H| [{response.units[o]}/m]")
    a1.set_title(f"{response.outputs[o]} / {response.inputs[i]}")
    a1.grid(True, which="both", alpha=0.3)
    a2.semilogx(f, np.degrees(np.unwrap(np.angle(h))))
    a2.set_ylabel("phase [deg]")
    a2.set_xlabel("frequency [Hz]")
    a2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig
