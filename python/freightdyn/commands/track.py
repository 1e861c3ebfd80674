"""The ``track`` subcommand: synthesise a track from a spectrum, or estimate a measured track's PSD.

``freightdyn track --spectrum fra-class-4 --channel alignment --length 2000 --step 0.25 --seed 1
--out track.csv --plot psd.png`` writes ``distance`` [m] and one column per channel [m];
``freightdyn track --input measured.csv --psd --plot psd.png`` reads a measured track (units in the
header, e.g. ``alignment [mm]``) and estimates its spectra with Welch's method.
"""

from __future__ import annotations

import argparse
import math

from freightdyn.errors import InvalidInputError
from freightdyn.track import (
    CHANNELS,
    LENGTH_UNITS,
    METHODS,
    SynthesizedTrack,
    TrackIrregularities,
    default_band,
    plot_psd,
    read_csv,
    spectrum,
    synthesize,
)
from freightdyn.track.irregularities import write_csv_atomic

__all__ = ["register"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``track`` subcommand."""
    p = sub.add_parser(
        "track",
        help="track irregularities: synthesise from a spectrum, or estimate a measured track's PSD",
        description=(
            "Synthesise track irregularities (alignment, profile, cross_level, gauge [m]) from a "
            "published spectrum, or read a measured track CSV and estimate its spectra (Welch). "
            "Spectra are one-sided in the spatial angular frequency [rad/m]; lengths in metres."
        ),
    )
    p.add_argument(
        "--spectrum",
        default="fra-class-4",
        help="fra-class-1 ... fra-class-6, erri-low or erri-high (default %(default)s)",
    )
    p.add_argument(
        "--channel",
        action="append",
        choices=CHANNELS,
        default=None,
        help="channel to synthesise; repeat for several (default alignment)",
    )
    p.add_argument("--length", type=float, default=2000.0, help="track length [m] (default %(default)s)")
    p.add_argument("--step", type=float, default=0.25, help="sampling step [m] (default %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random phases (default %(default)s)")
    p.add_argument("--method", choices=METHODS, default="ifft", help="synthesis method (default %(default)s)")
    p.add_argument(
        "--components",
        type=int,
        default=None,
        help="cosines only: number of jittered components instead of the FFT grid (default: grid)",
    )
    p.add_argument(
        "--wavelength-min",
        type=float,
        default=None,
        help="shortest wavelength [m] (default: the spectrum's validity, at least 2*step)",
    )
    p.add_argument(
        "--wavelength-max",
        type=float,
        default=None,
        help="longest wavelength [m] (default: the spectrum's validity, at most --length)",
    )
    p.add_argument(
        "--coherence",
        type=float,
        default=None,
        help="correlation coefficient between every pair of synthesised channels [-] (default: independent)",
    )
    p.add_argument("--input", default=None, help="measured track CSV to read instead of synthesising")
    p.add_argument(
        "--units",
        choices=sorted(LENGTH_UNITS),
        default=None,
        help="unit of --input columns whose header gives none (default: the header must give it)",
    )
    p.add_argument("--resample", type=float, default=None, help="resample --input onto this step [m]")
    p.add_argument(
        "--max-gap",
        type=float,
        default=1.5,
        help="--input: a spacing above this many median spacings is a gap (error) (default %(default)s)",
    )
    p.add_argument(
        "--spike-threshold",
        type=float,
        default=10.0,
        help="--input: spike test threshold in robust standard deviations of the first difference; "
        "0 disables (default %(default)s)",
    )
    p.add_argument("--psd", action="store_true", help="estimate and print the PSD of each channel (Welch)")
    p.add_argument(
        "--segment-length",
        type=float,
        default=None,
        help="Welch segment length [m] (default: an eighth of the record, at most 4096 samples)",
    )
    p.add_argument(
        "--out",
        default=None,
        help="CSV to write: the synthesised track, or with --input --psd the PSD table (omega [rad/m], "
        "one column per channel [m^2/(rad/m)])",
    )
    p.add_argument("--plot", default=None, help="draw the PSDs (estimate and target) into this image")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    channels = args.channel or ["alignment"]
    target = None
    if args.input is not None:
        track: TrackIrregularities = read_csv(
            args.input,
            units=args.units,
            step=args.resample,
            max_gap=args.max_gap,
            spike_threshold=args.spike_threshold or None,
        )
        channels = list(track.channels)
        print(
            f"read {len(track.distance)} samples at {track.step:.6g} m from {args.input}; "
            f"channels {', '.join(channels)}"
        )
    else:
        target = spectrum(args.spectrum)
        band = None
        if args.wavelength_min is not None or args.wavelength_max is not None:
            dlo, dhi = default_band(target, channels, args.step, args.length)
            band = (
                dlo if args.wavelength_min is None else args.wavelength_min,
                dhi if args.wavelength_max is None else args.wavelength_max,
            )
        corr = None
        if args.coherence is not None:
            if not -1.0 < args.coherence < 1.0:
                raise InvalidInputError(f"--coherence = {args.coherence} must lie strictly between -1 and 1")
            n = len(channels)
            corr = [[1.0 if i == j else args.coherence for j in range(n)] for i in range(n)]
        track = synthesize(
            target,
            channels,
            length=args.length,
            step=args.step,
            seed=args.seed,
            method=args.method,
            wavelength_band=band,
            components=args.components,
            correlation=corr,
        )
        for c in channels:
            print(
                f"{c}: rms {float(track[c].std()):.6g} m (target {math.sqrt(track.variance[c]):.6g} m over "
                f"{track.wavelength_band[0]:.6g}-{track.wavelength_band[1]:.6g} m)"
            )
        if args.out is not None:
            track.to_csv(args.out)
            print(f"wrote {len(track.distance)} rows to {args.out}")
    if args.input is None and not (args.psd or args.plot):
        return 0
    estimates = {c: track.psd(c, segment_length=args.segment_length) for c in channels}
    if args.psd:
        for c, (w, s) in estimates.items():
            rms = math.sqrt(float(sum(s)) * float(w[1] - w[0])) if len(w) > 1 else float("nan")
            print(
                f"{c}: {len(w)} PSD values, {w[0]:.4g}-{w[-1]:.4g} rad/m; "
                f"rms over these frequencies {rms:.6g} m"
            )
        if args.out is not None and args.input is not None:
            import numpy as np

            w0 = next(iter(estimates.values()))[0]
            write_csv_atomic(
                args.out, ["omega", *channels], np.column_stack([w0, *(s for _, s in estimates.values())])
            )
            print(f"wrote the PSDs to {args.out}")
    if args.plot is not None:
        plot_channel = channels[0]
        w, s = estimates[plot_channel]
        curves = [(f"{plot_channel} (Welch estimate)", w, s)]
        if target is not None and isinstance(track, SynthesizedTrack):
            short, long_ = track.wavelength_band
            inband = (w >= 2 * math.pi / long_) & (w <= 2 * math.pi / short)
            curves.append(
                (f"{target.name} target (synthesised band)", w[inband], target.psd(plot_channel, w[inband]))
            )
        plot_psd(curves, channel=plot_channel, path=args.plot)
        print(f"wrote {args.plot}")
    return 0
