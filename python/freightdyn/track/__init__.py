"""Track irregularities: spectra, synthesised and measured track, chord measurements, layouts.

* :mod:`~freightdyn.track.spectra` — FRA classes 1–6, ERRI / ORE B176 low/high, user tables and
  rational spectra; one-sided in Ω [rad/m]; temporal and cycles/m conversions.
* :mod:`~freightdyn.track.synthesis` — realisations by inverse FFT or sum of cosines from a seed.
* :mod:`~freightdyn.track.irregularities` — records on a uniform grid, CSV reading with checks,
  resampling, per-rail positions ↔ irregularities, Welch PSD estimates.
* :mod:`~freightdyn.track.chord` — mid-chord offsets and their regularised inverse.
* :mod:`~freightdyn.track.wheelset` — each axle's delayed input, phase factors, cross-spectra.
* :mod:`~freightdyn.track.layout` — tangents, curves, clothoids, cant and cant deficiency.

``docs/validation/track.md`` gives the sources, the confidence of the constants and the checks.
"""

from __future__ import annotations

from freightdyn.track.chord import (
    DEFAULT_CHORD,
    alignment_from_mco,
    compensate_mco_psd,
    mco_transfer,
    mco_zeros,
    mid_chord_offset,
)
from freightdyn.track.irregularities import (
    LENGTH_UNITS,
    RAIL_CHANNELS,
    TrackIrregularities,
    estimate_psd,
    irregularities_to_rails,
    rails_to_irregularities,
    read_csv,
)
from freightdyn.track.layout import Layout, Segment
from freightdyn.track.plots import plot_psd
from freightdyn.track.spectra import (
    CHANNELS,
    Spectrum,
    erri,
    fra,
    from_cycles,
    from_table,
    rational,
    spectrum,
    to_cycles,
)
from freightdyn.track.synthesis import METHODS, SynthesizedTrack, default_band, synthesize
from freightdyn.track.wheelset import (
    WheelsetInputs,
    axle_delays,
    phase_factors,
    wheelset_cross_spectra,
    wheelset_inputs,
)

__all__ = [
    "CHANNELS",
    "DEFAULT_CHORD",
    "LENGTH_UNITS",
    "METHODS",
    "RAIL_CHANNELS",
    "Layout",
    "Segment",
    "Spectrum",
    "SynthesizedTrack",
    "TrackIrregularities",
    "WheelsetInputs",
    "alignment_from_mco",
    "axle_delays",
    "compensate_mco_psd",
    "default_band",
    "erri",
    "estimate_psd",
    "fra",
    "from_cycles",
    "from_table",
    "irregularities_to_rails",
    "mco_transfer",
    "mco_zeros",
    "mid_chord_offset",
    "phase_factors",
    "plot_psd",
    "rails_to_irregularities",
    "rational",
    "read_csv",
    "spectrum",
    "synthesize",
    "to_cycles",
    "wheelset_cross_spectra",
    "wheelset_inputs",
]
