"""Plots of eigen results: damping ratio and frequency vs speed, root locus, mode shape."""

from __future__ import annotations

from typing import Any

import numpy as np

from freightdyn._plotting import pyplot
from freightdyn.analysis.eigen import Modes

__all__ = ["mode_label", "plot_mode_shape", "plot_root_locus", "plot_stability"]


def _oscillatory(modes: Modes, max_frequency: float) -> list[int]:
    """Columns that are oscillatory (positive imaginary part) and below ``max_frequency`` [Hz].

    Overdamped (real) roots have no frequency and are left out: their damping ratio is 1 and their
    "frequency" 0, which would only draw lines along the axes.
    """
    lam = modes.eigenvalues
    cols = []
    for j in range(lam.shape[1]):
        if np.median(lam[:, j].imag) > 1e-9 and np.median(modes.frequency[:, j]) <= max_frequency:
            cols.append(j)
    return cols


def mode_label(modes: Modes, mode: int) -> str:
    """A name for a tracked mode: its two largest DOFs at the middle speed (``truck.yaw + body.lateral``)."""
    i = modes.speeds.size // 2
    shape = np.abs(modes.mode_shape(i, mode))
    order = np.argsort(shape)[::-1]
    names = [modes.dof_names[k] for k in order[:2] if shape[k] >= 0.3 * shape[order[0]]]
    return " + ".join(names)


def plot_stability(modes: Modes, *, max_frequency: float = 20.0, speed_unit: str = "m/s") -> Any:
    """Damping ratio and frequency of each oscillatory mode vs speed (the report's Figure 2-3).

    Each mode is labelled by its dominant DOFs (:func:`mode_label`) in a legend; the least damped
    mode at the highest speed is drawn thicker; overdamped real roots are left out (their number is
    given in the title); markers show every computed speed, so a single speed is visible too.

    Args:
        modes: tracked eigen results.
        max_frequency: leave out modes above this frequency [Hz].
        speed_unit: ``"m/s"``, ``"mph"`` or ``"km/h"`` for the horizontal axis.

    Returns:
        The matplotlib figure.
    """
    plt = pyplot()
    factor = {"m/s": 1.0, "mph": 0.44704, "km/h": 1.0 / 3.6}[speed_unit]
    v = modes.speeds / factor
    cols = _oscillatory(modes, max_frequency)
    n_real = int(np.sum(np.median(modes.eigenvalues.imag, axis=0) <= 1e-9))
    least = int(modes.least_damped()[-1])
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 7))
    marker = "o" if v.size <= 40 else None
    for j in cols:
        lw = 2.4 if j == least else 1.2
        label = mode_label(modes, j) + (" (least damped)" if j == least else "")
        (line,) = ax1.plot(v, modes.damping_ratio[:, j], lw=lw, marker=marker, ms=3, label=label)
        ax2.plot(v, modes.frequency[:, j], lw=lw, marker=marker, ms=3, color=line.get_color())
    ax1.axhline(0.0, color="k", lw=0.8)
    ax1.set_ylabel("damping ratio ζ [-]")
    ax2.set_ylabel("frequency [Hz]")
    ax2.set_xlabel(f"speed [{speed_unit}]")
    ax1.set_title(
        f"{len(cols)} oscillatory modes below {max_frequency:g} Hz"
        + (f"; {n_real} overdamped real roots not shown" if n_real else ""),
        fontsize="small",
    )
    ax1.grid(True, alpha=0.3)
    ax2.grid(True, alpha=0.3)
    if cols:
        ax1.legend(fontsize="x-small", loc="best", ncol=1 if len(cols) <= 8 else 2)
    fig.tight_layout()
    return fig


def plot_root_locus(modes: Modes, *, max_frequency: float = 20.0) -> Any:
    """Root locus: the tracked eigenvalues in the complex plane as speed varies."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 5))
    for j in _oscillatory(modes, max_frequency):
        lam = modes.eigenvalues[:, j]
        (line,) = ax.plot(lam.real, lam.imag / (2 * np.pi), "-", label=mode_label(modes, j))
        ax.plot(lam.real[-1], lam.imag[-1] / (2 * np.pi), "o", ms=4, color=line.get_color())
    ax.set_title("root locus; dots at the highest speed", fontsize="small")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="x-small")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("Re λ [1/s]")
    ax.set_ylabel("Im λ / 2π [Hz]")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_mode_shape(modes: Modes, speed_index: int, mode: int) -> Any:
    """Amplitude and phase of each DOF in one mode."""
    plt = pyplot()
    shape = modes.mode_shape(speed_index, mode)
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    x = np.arange(len(shape))
    ax1.bar(x, np.abs(shape))
    ax2.bar(x, np.degrees(np.angle(shape)))
    ax1.set_ylabel("relative amplitude [-]")
    ax2.set_ylabel("phase [deg]")
    ax2.set_xticks(x, modes.dof_names, rotation=45, ha="right")
    lam = modes.eigenvalues[speed_index, mode]
    ax1.set_title(
        f"V = {modes.speeds[speed_index]:.3g} m/s, f = {abs(lam.imag) / (2 * np.pi):.3g} Hz, "
        f"ζ = {modes.damping_ratio[speed_index, mode]:.3g}"
    )
    fig.tight_layout()
    return fig
