"""Oracles for the 9 DOF statistical linearisation: equivalent gains measured in the simulations.

For docs/validation/limit_cycles.md ("9 DOF car", "Diagnosis"). The same 5 km FRA class 4
simulations as ``statlin_validation.py`` (L&N hopper configuration 6, 9 DOF, 25/30/35 mph, seeds
1 and 2), but the element coordinates, rates and forces are kept (``--store DIR``, outside the
repository: about 30 MB per run) so that each element's equivalent gains can be measured on the
simulated distributions instead of assumed Gaussian:

* one-coordinate elements (friction wedges, warp and roll friction, centre plates): the
  least-squares gains k = E[f·d]/E[d²] [N/m] and c = E[f·ḋ]/E[ḋ²] [N·s/m] of the recorded force f
  on the recorded deflection d and its rate ḋ (E[d·ḋ] = 0 for a stationary record, so the two
  are the two-gain least-squares fit);
* wheel/rail elements: each geometry table column f(y) (Δr, δ_R − δ_L, roll, lateral force) at
  the recorded displacement relative to the track y − y_a, N = E[y·f(y)]/E[y²] — Booton's gain
  with the simulated distribution of y in place of the Gaussian.

Oracle A imposes all of these gains (``Linearization.overrides``) and solves the linear random
response once (the statlin path, no iteration left: every gain is imposed); oracle W imposes only
the wheel/rail gains and lets statlin iterate the friction elements; oracle F the other way round.
Usage: python benches/python/statlin_oracle.py --store /tmp/statlin9b [--length 5000] [--seeds 2]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from statlin_validation import BAND, SETTLE, SPEEDS_MPH, STEP

from freightdyn import track
from freightdyn.analysis.statlin import statistical_linearization
from freightdyn.errors import ConvergenceError
from freightdyn.models import Linearization, vehicles
from freightdyn.models.description import Operating
from freightdyn.simulation import simulate
from freightdyn.units import MPH


def run(model, md: dict, spec, mph: float, length: float, seed: int, store: Path) -> Path:
    """Simulate one seed (as statlin_validation.simulated) and store the records [SI] as .npz."""
    out = store / f"sim_{mph:g}mph_{length:g}m_seed{seed}_h{STEP * 1e6:g}us.npz"
    if out.exists():
        return out
    v = mph * MPH
    wr = [e for e in md["elements"] if e["type"] == "wheel_rail"]
    lead = max(e["position"] for e in wr)
    spread = lead - min(e["position"] for e in wr)
    tr = track.synthesize(spec, ["alignment"], length=length, step=0.25, seed=seed, wavelength_band=BAND)
    init: dict[str, float] = {}
    for truck in ("front_truck", "rear_truck"):
        xs = [e["position"] for e in wr if e["name"].startswith(truck)]
        s0 = spread - (lead - float(np.mean(xs)))
        init[f"{truck}.lateral"] = float(np.interp(s0, tr.distance, tr["alignment"]))
    init["body.lateral"] = float(np.interp(spread - lead, tr.distance, tr["alignment"]))
    t0 = time.perf_counter()
    res = simulate(
        model,
        v,
        duration=(length - spread - 5.0) / v,
        step=STEP,
        track=tr,
        track_start=spread,
        initial=init,
        stop_on_derailment=False,
        decimation=1,
    )
    keep = res.time > SETTLE
    ya = np.stack(
        [np.interp(spread + res.distance - (lead - e["position"]), tr.distance, tr["alignment"]) for e in wr],
        axis=1,
    )

    def lp(x: np.ndarray) -> np.ndarray:
        return x[keep][::DECIMATE]

    np.savez(
        out,
        time=res.time[keep][::DECIMATE],
        displacement=lp(res.displacement),
        velocity=lp(res.velocity),
        element_forces=lp(res.element_forces),
        alignment=lp(ya),
        dof_names=np.array(res.dof_names),
        element_names=np.array(res.element_names),
        wheel_names=np.array([e["name"] for e in wr]),
        **{f"wheel_{k}": v[keep][::DECIMATE] for k, v in res.wheels.items() if k == "contact_angle"},
    )
    print(f"  simulated {mph:g} mph seed {seed} in {time.perf_counter() - t0:.0f} s -> {out}", flush=True)
    return out


DECIMATE = 20  # stored every 20th step (5 ms): the moments are means over the samples

WHEEL_RAIL_COLUMNS = {
    # gain name: (table column, factor) as geometry_gains_gaussian: conicity = N_Δr/2, k_gy = −N_F
    "conicity": ("delta_r", 0.5),
    "contact_angle_slope": ("contact_angle_difference", 1.0),
    "roll_slope": ("roll", 1.0),
    "gravitational_stiffness": ("lateral_force", -1.0),
}


def records(md: dict, files: list[Path]) -> dict[str, dict[str, np.ndarray]]:
    """Per nonlinear element, the pooled records of the seeds: coordinate d, rate, force [SI]."""
    out: dict[str, dict[str, list[np.ndarray]]] = {}
    for path in files:
        z = np.load(path)
        dofs = [str(n) for n in z["dof_names"]]
        names = [str(n) for n in z["element_names"]]
        wheels = [str(n) for n in z["wheel_names"]]
        q, qd, force = z["displacement"], z["velocity"], z["element_forces"]

        def comb(c: dict[str, float], x: np.ndarray, dofs: list[str] = dofs) -> np.ndarray:
            return sum(w * x[:, dofs.index(d)] for d, w in c.items())

        for e in md["elements"]:
            n = e["name"]
            if e["type"] == "wheel_rail":
                ya = z["alignment"][:, wheels.index(n)]
                d = comb(e["lateral"], q) - ya
                # relative rate ẏ − ẏ_a (the alignment's rate by central differences of its record)
                rate = comb(e["lateral"], qd) - np.gradient(ya, float(z["time"][1] - z["time"][0]))
            elif e["type"] in ("spring", "damper"):
                continue
            else:
                d, rate = comb(e["deflection"], q), comb(e["deflection"], qd)
            rec = out.setdefault(n, {"d": [], "rate": [], "f": []})
            rec["d"].append(d)
            rec["rate"].append(rate)
            rec["f"].append(force[:, names.index(n)])
    return {n: {k: np.concatenate(v) for k, v in r.items()} for n, r in out.items()}


def measured_gains(md: dict, rec: dict[str, dict[str, np.ndarray]]) -> dict[str, float]:
    """The equivalent gains of every nonlinear element on the simulated distributions (overrides)."""
    el = {e["name"]: e for e in md["elements"]}
    ov: dict[str, float] = {}
    for n, r in rec.items():
        d = r["d"] - r["d"].mean()
        if el[n]["type"] == "wheel_rail":
            g = el[n]["geometry"]
            y_tab = np.asarray(g["y"])
            for q, (col, fac) in WHEEL_RAIL_COLUMNS.items():
                # the table, linear between rows, held beyond its ends (the simulated wheelsets
                # stay inside it: peaks 12.4 mm against its 15 mm)
                f = np.interp(r["d"], y_tab, np.asarray(g[col]))
                ov[f"{n}.{q}"] = fac * float(np.mean(r["d"] * f) / np.mean(r["d"] ** 2))
            # The roll slope multiplies the relative rate u = ẏ − ẏ_a in the lateral creepage
            # (law.rs: roll_rate = σ(y)·u): its least-squares gain on u is E[σ(y)·u²]/E[u²], which
            # equals Booton's E[y·φ(y)]/E[y²] only for a Gaussian y independent of u (Stein).
            slope = np.diff(np.asarray(g["roll"])) / np.diff(y_tab)
            k = np.clip(np.searchsorted(y_tab, r["d"]) - 1, 0, slope.size - 1)
            u = r["rate"]
            ov[f"{n}.roll_slope"] = float(np.mean(slope[k] * u * u) / np.mean(u * u))
        else:
            f = r["f"] - r["f"].mean()
            v = r["rate"] - r["rate"].mean()
            ov[f"{n}.stiffness"] = float(np.mean(f * d) / np.mean(d * d))
            ov[f"{n}.damping"] = float(np.mean(f * v) / np.mean(v * v))
    return ov


def main() -> None:
    ap = argparse.ArgumentParser(formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--store", type=Path, required=True, help="directory of the stored simulations")
    ap.add_argument("--length", type=float, default=5000.0, help="track length per seed [m]")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--sims-only", action="store_true")
    ap.add_argument("--linear", action="store_true", help="only oracle L (the linear car)")
    ap.add_argument("--series", action="store_true", help="only the series-slider closure of the joints")
    args = ap.parse_args()
    args.store.mkdir(parents=True, exist_ok=True)
    model = vehicles.vehicle("ln-hopper", 6, "9dof")
    md = model.to_dict()
    spec = track.spectrum("fra-class-4")
    if args.series:
        for mph in SPEEDS_MPH:
            files = [run(model, md, spec, mph, args.length, s, args.store) for s in range(1, args.seeds + 1)]
            series_check(md, spec, mph, files)
        return
    if args.linear:
        for mph in SPEEDS_MPH:
            linear_path_check(md, spec, mph, args.length, args.seeds, args.store)
        return
    for mph in SPEEDS_MPH:
        files = [
            run(model, md, spec, mph, args.length, seed, args.store) for seed in range(1, args.seeds + 1)
        ]
        if not args.sims_only:
            oracle(model, md, spec, mph, files)


def banded(name: str, r: dict[str, np.ndarray], files: list[Path]) -> None:
    """Print k(ω) = Re S_fd/S_dd and c(ω) = −Im S_fd/(ω S_dd) of one element over frequency bands."""
    from scipy.signal import csd, welch

    z = np.load(files[0])
    fs = 1.0 / float(z["time"][1] - z["time"][0])
    n0 = z["time"].size  # the first seed's record (the records are pooled seed after seed)
    f_, d = r["f"][:n0] - r["f"][:n0].mean(), r["d"][:n0] - r["d"][:n0].mean()
    fr, sfd = csd(f_, d, fs=fs, nperseg=4096)
    _, sdd = welch(d, fs=fs, nperseg=4096)
    for lo, hi in ((0.0, 0.5), (0.5, 1.0), (1.0, 2.0), (2.0, 4.0), (4.0, 8.0), (8.0, 20.0)):
        m = (fr >= lo) & (fr < hi) & (fr > 0)
        w = 2 * np.pi * fr[m]
        share = float(sdd[m].sum() / sdd.sum())
        k = float(np.sum(sfd[m].real) / np.sum(sdd[m]))
        c = float(np.sum(-sfd[m].imag * w) / np.sum(w * w * sdd[m]))
        print(
            f"  {name:<36} {lo:4.1f}-{hi:4.1f} Hz: {100 * share:5.1f} % of var(d), k {k:11.3e}, c {c:11.3e}"
        )


def sim_rms(md: dict, files: list[Path]) -> dict[str, float]:
    """RMS of every DOF and nonlinear element coordinate, mean over the seeds [SI]."""
    per: dict[str, list[float]] = {}
    for path in files:
        z = np.load(path)
        for i, n in enumerate(z["dof_names"]):
            per.setdefault(str(n), []).append(float(np.std(z["displacement"][:, i])))
        for n, r in records(md, [path]).items():
            per.setdefault(n, []).append(float(np.std(r["d"])))
            per.setdefault(f"{n} rate", []).append(float(np.std(r["rate"])))
    return {n: float(np.mean(v)) for n, v in per.items()}


def oracle(model, md: dict, spec, mph: float, files: list[Path]) -> dict[str, object]:
    """Statlin against the oracles at one speed; prints the table and returns the numbers."""
    v = mph * MPH
    f = np.geomspace(v / BAND[1], v / BAND[0], 4000)
    rec = records(md, files)
    ov = measured_gains(md, rec)
    sims = sim_rms(md, files)
    wr = {k: x for k, x in ov.items() if k.rsplit(".", 1)[1] in WHEEL_RAIL_COLUMNS}
    fr = {k: x for k, x in ov.items() if k not in wr}
    runs = {}
    for label, o in (("statlin", {}), ("oracle A", ov), ("oracle W", wr), ("oracle F", fr)):
        try:
            runs[label] = statistical_linearization(
                model, v, spec, frequency=f, geometry_tail="hold", linearization=Linearization(overrides=o)
            )
        except ConvergenceError as exc:
            runs[label] = exc.partial
            print(f"  {label}: {exc}")
    base = runs["statlin"]
    # (b) the element library's Gaussian gains at the SIMULATED RMS values (every nonlinear
    # element held at its simulated RMS and rate/RMS frequency): the closure's own error,
    # separated from the error of the RMS it is evaluated at.
    ops = {n: Operating(amplitude=sims[n], frequency=sims[f"{n} rate"] / sims[n]) for n in base.elements}
    at_sim = statistical_linearization(
        model,
        v,
        spec,
        frequency=f,
        geometry_tail="hold",
        linearization=Linearization(elements=ops),
        hold=list(base.elements),
    )
    print(
        f"\n{mph:g} mph: gains: Gaussian at statlin's own RMS / Gaussian at the simulated RMS / "
        "measured in the simulations"
    )
    for n in base.elements:
        g, gs = base.gains[n], at_sim.gains[n]
        for q in sorted(g):
            key = f"{n}.{q}"
            if key in ov:
                print(f"  {key:<58} {g[q]:12.4e} {gs[q]:12.4e} {ov[key]:12.4e}")
    print(f"\n{mph:g} mph: measured gains of the front lateral wedge and warp joint by frequency band")
    for n in ("front_truck.lateral_friction_right", "front_truck.warp_friction"):
        banded(n, rec[n], files)
    print(f"\n{mph:g} mph: RMS, simulation and each run's difference from it [%]")
    print(f"  {'quantity':<40} {'simulation':>11}" + "".join(f" {k:>9}" for k in runs))
    names = [*base.elements, *(o for o in base.outputs if not o.endswith(" force"))]
    for n in names:
        b = sims[n]
        row = "".join(f" {100 * (r.rms_of(n) - b) / b:8.1f}%" for r in runs.values())
        print(f"  {n:<40} {b:11.4e}{row}")
    for n in base.elements:
        b = sims[f"{n} rate"]
        row = "".join(
            f" {100 * (r.element_rate_rms[r.elements.index(n)] - b) / b:8.1f}%" for r in runs.values()
        )
        print(f"  {n + ' rate':<40} {b:11.4e}{row}")
    return {"sims": sims, "gains": ov, "runs": runs}


def linear_car(md: dict, gains: dict[str, dict[str, float]]) -> dict:
    """The car with every nonlinear element replaced by a linear one with the given gains.

    Friction elements become a spring (``stiffness``) and a damper (``damping``) on the same
    coordinate; wheel/rail elements drop their geometry table and take the four numbers
    (conicity, gravitational stiffness, contact-angle slope, roll slope). The simulator then runs
    a linear model, so the linear random response (statlin, one solve) must reproduce its
    simulation up to sampling error: the check of the response path, the track input (delays,
    one spectrum at all wheelsets) and of the wheel/rail element's remaining terms.
    """
    out = {**md, "elements": []}
    for e in md["elements"]:
        g = gains.get(e["name"])
        if g is None:
            out["elements"].append(e)
        elif e["type"] == "wheel_rail":
            lin = {k: v for k, v in e.items() if k not in ("geometry", "contact")}
            lin.update({q: g[q] for q in WHEEL_RAIL_COLUMNS})
            out["elements"].append(lin)
        else:
            d = e["deflection"]
            k, c = max(g["stiffness"], 0.0), max(g["damping"], 0.0)
            out["elements"].append({"type": "spring", "name": e["name"], "deflection": d, "stiffness": k})
            out["elements"].append(
                {"type": "damper", "name": e["name"] + "_damper", "deflection": d, "damping": c}
            )
    return out


def linear_path_check(md: dict, spec, mph: float, length: float, seeds: int, store: Path) -> None:
    """Oracle L: statlin's linear response against simulations of the linearised car."""
    from freightdyn.models import Model

    v = mph * MPH
    f = np.geomspace(v / BAND[1], v / BAND[0], 4000)
    model = vehicles.vehicle("ln-hopper", 6, "9dof")
    r0 = statistical_linearization(model, v, spec, frequency=f, geometry_tail="hold")
    lin = Model.from_dict(linear_car(md, {n: dict(g) for n, g in r0.gains.items()}))
    lmd = lin.to_dict()
    r = statistical_linearization(lin, v, spec, frequency=f)
    sub = store / "linear"
    sub.mkdir(exist_ok=True)
    files = [run(lin, lmd, spec, mph, length, s, sub) for s in range(1, seeds + 1)]
    per: dict[str, list[float]] = {}
    for path in files:
        z = np.load(path)
        for i, n in enumerate(z["dof_names"]):
            per.setdefault(str(n), []).append(float(np.std(z["displacement"][:, i])))
    print(f"\n{mph:g} mph, oracle L (linear car with statlin's gains): response of one solve vs simulation")
    for n in r.outputs:
        if n in per:
            b = float(np.mean(per[n]))
            print(
                f"  {n:<40} {r.rms_of(n):11.4e} {b:11.4e} {100 * (r.rms_of(n) - b) / b:6.1f}%"
                f"  (seeds {min(per[n]):.4e}-{max(per[n]):.4e})"
            )


SLIDER_MODE = 2 * np.pi * 200.0  # [rad/s] the series slider's own mode, far above the input band


def series_sliders(md: dict) -> dict:
    """The car with every Jenkins joint written as its stick spring in series with a rigid slider.

    A Jenkins element (stick stiffness k_s, break-out F: f = k_s·(d − z), the slider z moving only
    at |f| = F) is exactly a spring k_s between its deflection d and a slider coordinate z, and a
    rigid Coulomb slider of break-out F on z, when z carries no inertia. Each joint gets a DOF z
    (its own body) with a small inertia m_z = k_s/ω_z² (ω_z = 2π·200 Hz, 15× above the highest
    input frequency; the inertia force is below 4e-3 of the spring's over the band). Statistical
    linearisation then linearises the *slider* by Booton's gain on its own rate,
    c = √(2/π)·F/σ_ż (the library's rigid-slider gain), and keeps the stick spring exact: stuck at
    high and slipping at low frequency by construction — the wide-band alternative to the
    narrow-band Rayleigh average of the whole hysteretic element, assuming a Gaussian ż.
    """
    out = {**md, "bodies": list(md["bodies"]), "elements": []}
    for e in md["elements"]:
        if e["type"] != "coulomb_friction" or not e.get("stick_stiffness"):
            out["elements"].append(e)
            continue
        ks = float(e["stick_stiffness"])
        body = e["name"].replace(".", "_") + "_slider"
        out["bodies"].append({"name": body, "dofs": [{"kind": "lateral", "inertia": ks / SLIDER_MODE**2}]})
        z = f"{body}.lateral"
        spring = {**e["deflection"], z: -1.0}
        out["elements"].append(
            {"type": "spring", "name": e["name"] + "_stick", "deflection": spring, "stiffness": ks}
        )
        slider = {k: v for k, v in e.items() if k not in ("stick_stiffness", "deflection")}
        out["elements"].append({**slider, "deflection": {z: 1.0}})
        # a probe of the joint's deflection d: a 1 N/m spring, whose force output is d [m] in N
        # (1e-6 or less of the joint's parallel stiffnesses)
        probe = {
            "type": "spring",
            "name": e["name"] + "_probe",
            "deflection": e["deflection"],
            "stiffness": 1.0,
        }
        out["elements"].append(probe)
    return out


def series_check(md: dict, spec, mph: float, files: list[Path]) -> None:
    """Statlin of the series-slider car against the simulations of the Jenkins car."""
    from freightdyn.models import Model

    v = mph * MPH
    f = np.geomspace(v / BAND[1], v / BAND[0], 4000)
    sims = sim_rms(md, files)
    ser = Model.from_dict(series_sliders(md))
    try:
        r = statistical_linearization(ser, v, spec, frequency=f, geometry_tail="hold", max_iterations=400)
        note = f"converged, {r.iterations} iterations"
    except ConvergenceError as exc:
        r, note = exc.partial, f"NOT CONVERGED: {exc}"
    print(f"\n{mph:g} mph, series sliders ({note}): statlin vs simulation of the Jenkins car")
    jen = {
        e["name"]: e for e in md["elements"] if e["type"] == "coulomb_friction" and e.get("stick_stiffness")
    }
    for n in [*(x for x in sims if " " not in x)]:
        if n in jen:
            # the Jenkins deflection d is the spring's coordinate plus the slider's: d = (d − z) + z
            body = n.replace(".", "_") + "_slider.lateral"
            a = r.rms_of(f"{n}_probe force")
            print(
                f"  {n:<40} {a:11.4e} {sims[n]:11.4e} {100 * (a - sims[n]) / sims[n]:6.1f}%  "
                f"slider {r.rms_of(body):.3e}"
            )
        elif n in r.outputs or n in r.elements:
            a = r.rms_of(n)
            print(f"  {n:<40} {a:11.4e} {sims[n]:11.4e} {100 * (a - sims[n]) / sims[n]:6.1f}%")


if __name__ == "__main__":
    main()
