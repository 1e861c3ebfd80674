"""Plots of track spectra on log-log axes, with the FRA classes drawn for comparison."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from freightdyn._plotting import pyplot
from freightdyn.track.spectra import fra

__all__ = ["plot_psd"]


def plot_psd(
    curves: Sequence[tuple[str, NDArray[np.float64], NDArray[np.float64]]],
    *,
    channel: str,
    path: str | os.PathLike[str] | None = None,
    fra_classes: Sequence[int] = (1, 2, 3, 4, 5, 6),
    wavelength_band: tuple[float, float] | None = None,
) -> object:
    """Draw PSDs (label, Ω [rad/m], S [m²/(rad/m)]) against wavelength-labelled Ω on log-log axes.

    The FRA classes in ``fra_classes`` are drawn in grey for comparison. With ``path`` the figure is
    written there (atomically) and closed; otherwise it is returned.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 5))
    if wavelength_band is None:
        lo = min(float(np.min(w)) for _, w, _ in curves) if curves else 2 * math.pi / 300
        hi = max(float(np.max(w)) for _, w, _ in curves) if curves else 2 * math.pi / 1.5
    else:
        lo, hi = 2 * math.pi / wavelength_band[1], 2 * math.pi / wavelength_band[0]
    grid = np.geomspace(lo, hi, 300)
    for c in fra_classes:
        ax.loglog(grid, fra(c).psd(channel, grid), color="0.6", lw=0.8, ls="--")
        ax.annotate(f"FRA {c}", (grid[0], float(fra(c).psd(channel, grid[:1])[0])), fontsize=7, color="0.4")
    for label, w, s in curves:
        keep = (w > 0) & (s > 0)
        ax.loglog(w[keep], s[keep], label=label, lw=1.2)
    ax.set_xlabel("spatial frequency Ω [rad/m]")
    ax.set_ylabel(f"{channel} PSD [m²/(rad/m)]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    top = ax.secondary_xaxis(
        "top",
        functions=(
            lambda w: 2 * np.pi / np.maximum(w, 1e-12),
            lambda lam: 2 * np.pi / np.maximum(lam, 1e-12),
        ),
    )
    top.set_xlabel("wavelength [m]")
    fig.tight_layout()
    if path is None:
        return fig
    target = os.fspath(path)
    root, ext = os.path.splitext(target)
    tmp = f"{root}.tmp{os.getpid()}{ext}"
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, target)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)
    return None
