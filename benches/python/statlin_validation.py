"""Statistical linearisation against long random simulations: the 9 DOF car on FRA class 4 alignment.

For docs/validation/limit_cycles.md (section "Statistical linearisation"). The L&N hopper,
configuration 6, 9 DOF model (friction wedges, centre plates, tabulated wheel/rail geometry) at three
speeds: the statistical-linearisation RMS of every nonlinear element's coordinate (each wheelset's
lateral displacement relative to the track, the trucks' lateral suspension deflection, warp and
centre-plate rotation) and of every DOF, against the same quantities from simulations of the
nonlinear model on synthesised FRA class 4 alignment (same spectrum, same wavelength band, several
seeds), and the figure (Figures 5-2/5-3 style) at the middle speed.

Usage: python benches/python/statlin_validation.py [--length 8000] [--seeds 2] [--quick]
[--cache sims.json] [--track fra-class-4 ...] (--quick: one short seed per speed; --cache keeps the
simulated RMS values, which do not depend on the statistical linearisation, between runs).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from freightdyn import track
from freightdyn.analysis.statlin import (
    DEFAULT_BOUC_WEN_EXPONENT,
    JENKINS_CLOSURES,
    plot_random_response,
    statistical_linearization,
)
from freightdyn.errors import ConvergenceError
from freightdyn.models import vehicles
from freightdyn.simulation import simulate
from freightdyn.units import MPH

IMG = Path(__file__).resolve().parents[2] / "docs" / "validation" / "img"
BAND = (1.524, 120.0)  # wavelengths [m]: the spectrum's short limit, long enough for the car's modes
SPEEDS_MPH = (25.0, 30.0, 35.0)
SETTLE = 20.0  # [s] discarded at the start of each run
# RK4 step [s]. 1 ms (the earlier runs) is NOT converged on this car and track although it is below
# the linearised stable_step (2.6 ms): flange and friction states drive a ~320 Hz numerical
# oscillation (omega*h ~ 2) in the truck DOFs, the recorded displacements stop being the integral
# of the recorded velocities (1 s drift 8e-3 rad in truck yaw) and warp comes out 12x too large.
# 0.5, 0.25 and 0.125 ms agree to 0.1-1 % in every RMS (docs/validation/limit_cycles.md).
STEP = 0.25e-3


def coordinates(model_dict: dict, res, tr, start: float) -> dict[str, np.ndarray]:
    """Every nonlinear element's coordinate history in the simulation (wheel/rail: relative to the track)."""
    q = {n: res.displacement[:, i] for i, n in enumerate(res.dof_names)}
    lead = max(e["position"] for e in model_dict["elements"] if e["type"] == "wheel_rail")
    out: dict[str, np.ndarray] = {}
    for e in model_dict["elements"]:
        if e["type"] == "wheel_rail":
            y = sum(c * q[d] for d, c in e["lateral"].items())
            s = start + res.distance - (lead - e["position"])
            out[e["name"]] = y - np.interp(s, tr.distance, tr["alignment"])
        elif "deflection" in e:
            out[e["name"]] = sum(c * q[d] for d, c in e["deflection"].items())
    return out


def simulated(model, md, spec, mph: float, length: float, seeds: int) -> dict[str, list[float]]:
    """RMS of every nonlinear element coordinate and DOF in simulations of ``seeds`` tracks.

    Besides the RMS lists (one per seed), the dictionary holds under ``"psd <name>"`` the Welch PSD
    [unit²/Hz] of the panels of Figures 5-2/5-3 (mean over the seeds; ``"psd frequency"`` [Hz]),
    under ``"peak <name>"`` the largest |coordinate| of each wheel/rail element [m] and under
    ``"flange <name>"`` the fraction of time beyond the flange root (|y| > FLANGE) [-].
    """
    v = mph * MPH
    wr = [e["position"] for e in md["elements"] if e["type"] == "wheel_rail"]
    spread = max(wr) - min(wr)
    sims: dict[str, list[float]] = {}
    for seed in range(1, seeds + 1):
        tr = track.synthesize(spec, ["alignment"], length=length, step=0.25, seed=seed, wavelength_band=BAND)
        # Start on the track: each truck (and the body) at the alignment under its centre.
        lead = max(wr)
        init: dict[str, float] = {}
        for truck in ("front_truck", "rear_truck"):
            xs = [
                e["position"]
                for e in md["elements"]
                if e["type"] == "wheel_rail" and e["name"].startswith(truck)
            ]
            s0 = spread - (lead - float(np.mean(xs)))
            init[f"{truck}.lateral"] = float(np.interp(s0, tr.distance, tr["alignment"]))
        init["body.lateral"] = float(np.interp(spread - lead, tr.distance, tr["alignment"]))
        res = simulate(
            model,
            v,
            duration=(length - spread - 5.0) / v,
            step=STEP,
            decimation=4,
            track=tr,
            track_start=spread,
            initial=init,
            # Flange impacts of the rigid-wheelset statics give brief wheel-lift / Nadal events
            # on this track: recorded (counted below), not stopped at; a divergence still stops.
            stop_on_derailment=False,
        )
        if res.stopped_by is not None:
            print(f"  simulation seed {seed} stopped: {res.stopped_by}")
        kinds = [e.kind for e in res.events]
        sims.setdefault("events wheel_lift", []).append(float(kinds.count("wheel_lift")))
        sims.setdefault("events nadal", []).append(float(kinds.count("nadal")))
        keep = res.time > SETTLE
        drift = integration_drift(res, keep)
        sims.setdefault("drift", []).append(drift)
        if drift > 0.1:
            print(
                f"  simulation seed {seed}: displacement and integrated velocity disagree "
                f"({drift:.1e}): step too long"
            )
        coords = coordinates(md, res, tr, spread)
        fs = 1.0 / float(res.time[1] - res.time[0])
        for name, x in coords.items():
            x = x[keep]
            sims.setdefault(name, []).append(float(np.sqrt(np.mean((x - x.mean()) ** 2))))
            if name.endswith("_contact"):
                sims.setdefault(f"peak {name}", []).append(float(np.max(np.abs(x))))
                sims.setdefault(f"flange {name}", []).append(float(np.mean(np.abs(x) > FLANGE)))
            if name in PSD_PANELS:
                _welch(sims, name, x, fs, seed)
        for i, name in enumerate(res.dof_names):
            if name in PSD_PANELS:
                _welch(sims, name, res.displacement[keep, i], fs, seed)
        for i, name in enumerate(res.dof_names):
            x = res.displacement[keep, i]
            sims.setdefault(name, []).append(float(np.sqrt(np.mean((x - x.mean()) ** 2))))
    return sims


def integration_drift(res, keep: np.ndarray, window: float = 1.0) -> float:
    """Largest over the DOFs of std(Δq − ∫q̇ dt) / std(Δq) over ``window`` [s] (0 for a converged run).

    The recorded displacement must be the integral of the recorded velocity; with too long an RK4
    step on this car (1 ms) a numerical ~320 Hz oscillation of the trucks makes the two disagree
    by the order of the motion itself (0.5-1.1 for the truck DOFs), while 0.25 ms gives 0.009-0.016
    (the trapezoidal rule on the 1 ms record).
    """
    from scipy.integrate import cumulative_trapezoid

    t = res.time[keep]
    k = round(window / float(t[1] - t[0]))
    worst = 0.0
    for i in range(res.displacement.shape[1]):
        q = res.displacement[keep, i]
        big_q = cumulative_trapezoid(res.velocity[keep, i], t, initial=0.0)
        dq, dint = q[k:] - q[:-k], big_q[k:] - big_q[:-k]
        worst = max(worst, float(np.std(dq - dint) / np.std(dq)))
    return worst


PSD_PANELS = (
    "front_truck.lateral",
    "rear_truck.lateral",
    "front_truck.lateral_friction_right",
    "rear_truck.lateral_friction_right",
    "front_truck.leading_contact",
    "rear_truck.leading_contact",
)
FLANGE = 12.3e-3  # [m] the geometry table's flange root (Δr jumps between 12.25 and 12.5 mm)


def _welch(sims: dict, name: str, x: np.ndarray, fs: float, seed: int) -> None:
    """Accumulate the seeds' mean Welch PSD (one-sided, per Hz; 64 s Hann segments) of ``x``."""
    from scipy.signal import welch

    f, p = welch(x - x.mean(), fs=fs, nperseg=min(x.size, int(64 * fs)))
    band = (f > 0) & (f <= 20.0)
    key = f"psd {name}"
    if key not in sims:
        sims["psd frequency"] = f[band].tolist()
        sims[key] = (p[band] / seed).tolist()
    else:
        sims[key] = ((np.asarray(sims[key]) * (seed - 1) + p[band]) / seed).tolist()


def main() -> None:
    ap = argparse.ArgumentParser(formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--length", type=float, default=8000.0, help="track length per seed [m]")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument(
        "--cache", type=Path, help="JSON file of simulated RMS values (read if present, else written)"
    )
    ap.add_argument("--track", action="append", help="track spectra (default fra-class-4)")
    ap.add_argument("--sims-only", action="store_true", help="only run (and cache) the simulations")
    ap.add_argument(
        "--geometry-tail",
        choices=("refuse", "hold"),
        default="hold",
        help="statlin's geometry describing functions beyond the tables (see statistical_linearization)",
    )
    ap.add_argument(
        "--start",
        choices=("default", "simulation"),
        default="default",
        help="starting RMS: the default operating point, or every friction element at its simulated RMS",
    )
    ap.add_argument(
        "--scan",
        action="store_true",
        help="also scan the map sigma -> sigma' of the lateral wedges (held at a range of RMS values)",
    )
    ap.add_argument("--frequencies", type=int, default=4000, help="log-spaced frequencies over the band")
    ap.add_argument(
        "--jenkins-closure",
        choices=JENKINS_CLOSURES,
        default="rayleigh",
        help="statlin's closure of the Jenkins joints (see statistical_linearization)",
    )
    ap.add_argument(
        "--bouc-wen-exponent", type=float, default=DEFAULT_BOUC_WEN_EXPONENT, help="n of the bouc-wen closure"
    )
    args = ap.parse_args()
    length, seeds = (3000.0, 1) if args.quick else (args.length, args.seeds)
    model = vehicles.vehicle("ln-hopper", 6, "9dof")
    md = model.to_dict()
    cache: dict[str, dict[str, list[float]]] = {}
    if args.cache and args.cache.exists():
        cache = json.loads(args.cache.read_text())
    worst_all = 0.0
    for track_name in args.track or ["fra-class-4"]:
        spec = track.spectrum(track_name)
        for mph in SPEEDS_MPH:
            key = f"{track_name} {mph:g} {length:g} {seeds}"
            t0 = time.perf_counter()
            if key not in cache:
                cache[key] = simulated(model, md, spec, mph, length, seeds)
                if args.cache:
                    args.cache.write_text(json.dumps(cache))
            t_sim = time.perf_counter() - t0
            if args.sims_only:
                print(f"{key}: simulated in {t_sim:.0f} s")
                continue
            worst_all = max(
                worst_all, compare(model, md, spec, track_name, mph, cache[key], t_sim, seeds, length, args)
            )
    print(f"\nlargest |diff| over all cases and quantities: {100 * worst_all:.1f} %")


WEDGES = tuple(f"{t}.lateral_friction_{s}" for t in ("front_truck", "rear_truck") for s in ("right", "left"))


def table_limit(md: dict) -> float:
    """Smallest |end| of the wheel/rail geometry tables [m]."""
    ys = [e["geometry"]["y"] for e in md["elements"] if e["type"] == "wheel_rail" and e.get("geometry")]
    return min(min(abs(y[0]), abs(y[-1])) for y in ys)


def scan(model, v: float, spec, f: np.ndarray, tail: str, closure: str, exponent: float) -> None:
    """The map sigma_w -> sigma_w' of the lateral wedges: all four held at sigma_w, the rest iterated."""
    print(f"  scan of the lateral wedges (held at sigma_w, everything else iterated; geometry {tail}):")
    print(
        f"    {'sigma_w [mm]':>12} {'sigma_w_prime [mm] (front, rear)':>34} {'ratio':>7} "
        f"{'wheelset [mm]':>14}"
    )
    prev = None
    for sw in np.geomspace(0.02e-3, 3e-3, 16):
        start = dict.fromkeys(WEDGES, float(sw))
        try:
            r = statistical_linearization(
                model,
                v,
                spec,
                frequency=f,
                geometry_tail=tail,
                start_rms=start,
                hold=WEDGES,
                relaxation=0.5,
                jenkins_closure=closure,
                bouc_wen_exponent=exponent,
            )
        except ConvergenceError as exc:
            r = exc.partial
        out = [float(r.element_response_rms[r.elements.index(w)]) for w in WEDGES]
        ratio = float(np.mean(out)) / sw
        flag = ""
        if prev is not None and (prev - 1) * (ratio - 1) < 0:
            flag = "  <- fixed point between this and the previous row"
        prev = ratio
        print(
            f"    {sw * 1e3:12.4f} {out[0] * 1e3:16.4f} {out[2] * 1e3:16.4f} {ratio:7.3f} "
            f"{r.rms_of('front_truck.leading_contact') * 1e3:14.3f}{flag}"
            f"{'' if r.converged else ' (not converged)'}"
        )


def compare(
    model, md, spec, track_name: str, mph: float, sims, t_sim: float, seeds: int, length: float, args
) -> float:
    """Print statlin against the simulations at one speed; the largest relative difference."""
    v = mph * MPH
    f = np.geomspace(v / BAND[1], v / BAND[0], args.frequencies)
    start = None
    if args.start == "simulation":
        start = {
            n: float(np.mean(x))
            for n, x in sims.items()
            if " " not in n and ("friction" in n or "centerplate" in n)
        }
    t0 = time.perf_counter()
    note = ""
    try:
        r = statistical_linearization(
            model,
            v,
            spec,
            frequency=f,
            geometry_tail=args.geometry_tail,
            start_rms=start,
            jenkins_closure=args.jenkins_closure,
            bouc_wen_exponent=args.bouc_wen_exponent,
        )
    except ConvergenceError as exc:
        r = exc.partial
        note = f" NOT VALID: {exc}"
    t_sl = time.perf_counter() - t0
    print(
        f"\n{track_name}, {mph:g} mph ({v:.2f} m/s): statlin {r.iterations} iterations in {t_sl:.2f} s "
        f"(converged {r.converged}, geometry {args.geometry_tail}, start {args.start}, "
        f"Jenkins closure {args.jenkins_closure}"
        f"{f' n = {args.bouc_wen_exponent:g}' if args.jenkins_closure == 'bouc-wen' else ''}){note}; "
        f"{seeds} simulations of {length:g} m in {t_sim:.0f} s"
    )
    print(f"  simulation integration drift (0: converged): {sims.get('drift', [float('nan')])}")
    ev = {k: sims.get(f"events {k}", [float("nan")]) for k in ("wheel_lift", "nadal")}
    print(
        f"  simulation events per run (recorded, not stopped at): wheel lift {ev['wheel_lift']}, "
        f"Nadal {ev['nadal']}"
    )
    print(f"  {'quantity':<40} {'statlin':>11} {'simulation':>11} {'seeds min-max':>23} {'diff':>7}")
    worst = 0.0
    for name in [*r.elements, *(o for o in r.outputs if not o.endswith(" force"))]:
        a = r.rms_of(name)
        b = float(np.mean(sims[name]))
        d = (a - b) / b
        worst = max(worst, abs(d))
        print(
            f"  {name:<40} {a:11.4e} {b:11.4e} "
            f"{min(sims[name]):11.4e}-{max(sims[name]):11.4e} {100 * d:6.1f}%"
        )
    print(f"  largest |diff| at {mph:g} mph: {100 * worst:.1f} %")
    ymax = table_limit(md)
    print(
        f"  wheelsets: Gaussian P(|y| > flange root {FLANGE * 1e3:g} mm), "
        f"P(|y| > table end {ymax * 1e3:g} mm)"
    )
    print("  against the simulated fraction of time beyond the flange root and the peak |y|:")
    for name in (e for e in r.elements if e.endswith("_contact")):
        sg = r.rms_of(name)
        p_fl, p_end = math.erfc(FLANGE / (sg * math.sqrt(2))), math.erfc(ymax / (sg * math.sqrt(2)))
        fl = float(np.mean(sims.get(f"flange {name}", [float("nan")])))
        pk = max(sims.get(f"peak {name}", [float("nan")]))
        print(f"    {name:<36} {p_fl:8.4f} {p_end:8.4f}   simulated {fl:8.4f}, peak {pk * 1e3:6.2f} mm")
    if args.scan:
        scan(
            model,
            v,
            spec,
            np.geomspace(v / BAND[1], v / BAND[0], min(args.frequencies, 1000)),
            args.geometry_tail,
            args.jenkins_closure,
            args.bouc_wen_exponent,
        )
    if mph == SPEEDS_MPH[0] and r.converged:
        fs = np.asarray(sims.get("psd frequency", []))
        ref = {}
        for name in PSD_PANELS:
            if f"psd {name}" in sims:
                ref[f"{name}:simulation (Welch, {seeds} seeds)"] = (fs, np.asarray(sims[f"psd {name}"]))
        fig = plot_random_response(
            r,
            title=f"L&N hopper config 6, 9 DOF, {mph:g} mph, {track_name} alignment "
            f"({BAND[0]:g}-{BAND[1]:g} m)\nstatistical linearisation (geometry tail {args.geometry_tail}, "
            f"Jenkins closure {args.jenkins_closure}) "
            "against simulation",
            reference=ref,
        )
        for ax in fig.axes:
            ax.set_xlim(v / BAND[1], 10.0)
        tag = "" if args.jenkins_closure == "rayleigh" else f"_boucwen{args.bouc_wen_exponent:g}"
        out = IMG / f"statlin_9dof_{track_name}_{mph:g}mph{tag}.png"
        fig.savefig(out, dpi=110)
        print(f"  wrote {out}")
    return worst


if __name__ == "__main__":
    main()
