"""Continuation against long simulations on the Cooperrider bogie with Vermeulen–Johnson creep (issue 17).

The model is the refdata's bogie (builder ``cooperrider_bogie`` with the wheel/rail contact set to
the Vermeulen–Johnson law, μ = 0.15, axle load 133.64 kN, and the dead-band flange δ = 9.1 mm,
k₀ = 14.6 MN/m): a subcritical Hopf point at V_c = 55.097 m/s and a fold of cycles at a finite
amplitude (about 53.25 m/s, 9.45 mm), which is what docs/validation/limit_cycles.md's subsection
"Cooperrider bogie with Vermeulen–Johnson creep: a fold at finite amplitude" compares:

1. the exact periodic orbits (``continuation``, shooting, 1000 RK4 steps per period), started at the
   amplitude of a cycle settled by simulation at 55.3 m/s and followed both ways in speed; the fold
   refined by a parabola V(A) through the four orbits of lowest speed beside it;
2. settled constant-speed simulations at stable orbits' speeds (amplitude and frequency);
3. ramp-downs from the settled cycle at 55.3 m/s through the fold at rates 0.064 … 0.00025 m/s²
   (ratio 4): collapse speed against rate, the exponent ``rate_extrapolation`` estimates from three
   rates against the fold's 2/3, the zero-rate extrapolation against the fold, and the slow-passage
   normal form (Riccati/Airy) with b/a from the continuation's V(A) and b from the simulated settling
   onto the two stable orbits nearest the fold;
4. the figure docs/validation/img/limit_cycles_cooperrider_vj_ramps.png.

Every simulation is cached (JSON, outside the repository; default
``~/.cache/freightdyn/cooperrider_vj_ramps.json``), so a rerun only redraws and reprints.

Usage::

    python benches/python/cooperrider_vj_ramps.py [--cache PATH] [--refresh]

(about 12 minutes of one core without the cache, half of it the slowest ramp; RK4 at 1e-4 s for the
constant-speed runs and 2e-4 s for the ramps, both finer than the continuation's 1000 steps per
period, 3.3e-4 s.)
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation
from freightdyn.errors import ConvergenceError
from freightdyn.hunting import cycle_measures, leading_wheelset, limit_cycle_ramp, rate_extrapolation
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie
from freightdyn.simulation import simulate

IMG = Path(__file__).resolve().parents[2] / "docs" / "validation" / "img"
DEFAULT_CACHE = Path.home() / ".cache" / "freightdyn" / "cooperrider_vj_ramps.json"

V_START = 55.3  # ramp start and the settled cycle everything starts from [m/s] (above V_c = 55.097)
A_INIT = 0.0115  # lateral disturbance of the leading wheelset that grows into that cycle [m]
SETTLE = 15.0  # settling time at V_START [s]
STEP_CONST = 1e-4  # constant-speed runs: min(STEP_CONST, T/1000) [s]
STEP_RAMP = 2e-4  # ramps [s]
DEC_RAMP = 5  # ramp recording every 5 steps (1 ms)
RATES = (0.064, 0.016, 0.004, 0.001, 0.00025)  # [m/s per s], ratio 4
THRESHOLDS = (9.0e-3, 8.0e-3, 7.0e-3, 5.0e-3, 3.0e-3, 1.0e-3)  # collapse thresholds [m]
AIRY_ZERO = 2.338107410459767  # |a₁|, the first zero of Ai


def vj_bogie() -> Model:
    """The refdata's Cooperrider bogie: the builder with the Vermeulen–Johnson creep law."""
    return cooperrider_bogie(creep_saturation=True)


def ramp_end(rate: float) -> float:
    """The ramp's end [m/s]: past the 1 mm collapse at every rate (lag ≲ 5 r^(2/3), decay ≲ 40 s)."""
    return 53.25 - 5.0 * rate ** (2.0 / 3.0) - 40.0 * rate - 0.02


def crossing(speed: np.ndarray, amp: np.ndarray, thr: float) -> float:
    """Speed where the per-cycle amplitude first falls below thr (linear between the two cycles)."""
    j = int(np.flatnonzero(amp < thr)[0])
    f = (amp[j - 1] - thr) / (amp[j - 1] - amp[j])
    return float(speed[j - 1] + f * (speed[j] - speed[j - 1]))


class Cache:
    def __init__(self, path: Path, refresh: bool) -> None:
        self.path = path
        self.data: dict[str, Any] = {}
        if path.exists() and not refresh:
            self.data = json.loads(path.read_text())

    def get(self, key: str) -> Any:
        return self.data.get(key)

    def put(self, key: str, value: Any) -> None:
        self.data[key] = value
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.data))
        tmp.replace(self.path)


def settled_start(model: Any, cache: Cache) -> dict[str, Any]:
    got = cache.get("start")
    if got is None:
        k, dof, coef = leading_wheelset(model)
        r = simulate(
            model, V_START, duration=SETTLE + 5.0, step=STEP_CONST, decimation=5, initial={dof: A_INIT / coef}
        )
        cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
        names = list(model.dof_names)
        got = {
            "amplitude": float(cm.amplitude[-1]),
            "frequency": float(cm.frequency[-1]),
            "drift": float(abs(cm.amplitude[-1] - cm.amplitude[-6]) / cm.amplitude[-1]),
            "initial": {n: float(x) for n, x in zip(names, r.displacement[-1], strict=True)},
            "initial_velocity": {n: float(x) for n, x in zip(names, r.velocity[-1], strict=True)},
        }
        cache.put("start", got)
    return got


def branch(model: Any, start_amplitude: float, cache: Cache) -> dict[str, Any]:
    got = cache.get("continuation")
    if got is None:
        t = time.perf_counter()
        try:
            b: LimitCycleBranch = continuation(
                model,
                start_amplitude=start_amplitude,
                speed_min=45.0,
                speed_max=75.0,
                steps_per_period=1000,
                max_points=60,
                step=0.05,
                directions=(-1, 1),
            )
        except ConvergenceError as exc:
            print(f"continuation stopped: {exc}")
            b = exc.partial
        got = {
            "speed": b.speed.tolist(),
            "amplitude": b.amplitude.tolist(),
            "frequency": b.frequency.tolist(),
            "stable": b.stable.tolist(),
            "floquet_max": b.floquet_max.tolist(),
            "folds": [list(f) for f in b.folds],
            "seconds": time.perf_counter() - t,
        }
        cache.put("continuation", got)
    return got


def refine_fold(ex: dict[str, Any]) -> dict[str, float]:
    """The fold and the curvature b/a of its normal form du/dt = a·ε − b·u² (u = A − A_f, ε = V − V_f).

    V(A) near the fold is a parabola through the four orbits of lowest speed within 0.5 mm of the
    locator's fold amplitude (V − V_f = (b/a)·u²). (A cubic through the orbits within 0.15 mm is not
    robust here: the fold is a corner, and the flat stable side pulls the cubic's extremum by up to
    0.01 mm depending on where the continuation placed its orbits.) Also b from the continuation's
    Floquet exponents λ = f·ln μ of the orbits within 0.2 mm (λ = −2 b u), for comparison only.
    """
    v, a = np.array(ex["speed"]), np.array(ex["amplitude"])
    f, mu = np.array(ex["frequency"]), np.array(ex["floquet_max"])
    a_f0 = float(np.mean([fo[1] for fo in ex["folds"] if abs(fo[1] - 9.45e-3) < 5e-4]))
    cand = np.flatnonzero(np.abs(a - a_f0) < 5e-4)
    near = cand[np.argsort(v[cand])[:4]]
    p = np.polyfit((a[near] - a_f0) * 1e3, v[near], 2)
    xr = -p[1] / (2.0 * p[0])
    v_f = float(np.polyval(p, xr))
    a_f = a_f0 + 1e-3 * xr
    b_over_a = float(p[0])  # [(m/s)/mm²]
    crit = (np.abs(a - a_f) < 2e-4) & (mu > 0.5)
    lam = f[crit] * np.log(mu[crit])
    b_floquet = -0.5 * float(np.polyfit((a[crit] - a_f) * 1e3, lam, 1)[0])  # [1/(s mm)]
    return {
        "speed": v_f,
        "amplitude": a_f,
        "b_over_a": b_over_a,
        "b_floquet": b_floquet,
        "n_fit": int(near.size),
        "n_floquet": int(crit.sum()),
    }


def constant_speed(
    model: Any, ex: dict[str, Any], start: dict[str, Any], cache: Cache
) -> list[dict[str, Any]]:
    got = cache.get("constant")
    if got is not None:
        return list(got)
    k = leading_wheelset(model)[0]
    v, a, f = np.array(ex["speed"]), np.array(ex["amplitude"]), np.array(ex["frequency"])
    st = np.array(ex["stable"])
    idx = np.flatnonzero(st)
    idx = idx[np.argsort(v[idx])]
    # The two stable orbits nearest the fold (the slowest to settle), then one every 2.5 m/s or more.
    pick = [int(i) for i in idx[:2]]
    for i in idx[2:]:
        if v[i] - v[pick[-1]] >= 2.5:
            pick.append(int(i))
    out = []
    for i in pick:
        h = min(STEP_CONST, 1.0 / (1000.0 * f[i]))
        h = 12.0 / math.ceil(12.0 / h)
        spec = {"initial": start["initial"], "initial_velocity": start["initial_velocity"]}
        total, t0 = 0.0, time.perf_counter()
        while True:
            r = simulate(model, float(v[i]), duration=12.0, step=h, decimation=5, **spec)
            total += 12.0
            cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
            drift = abs(cm.amplitude[-1] - cm.amplitude[-6]) / cm.amplitude[-1]
            if drift < 1e-5 or total >= 240.0:
                break
            names = list(model.dof_names)
            spec = {
                "initial": {n: float(x) for n, x in zip(names, r.displacement[-1], strict=True)},
                "initial_velocity": {n: float(x) for n, x in zip(names, r.velocity[-1], strict=True)},
            }
        row = {
            "speed": float(v[i]),
            "continuation_amplitude": float(a[i]),
            "continuation_frequency": float(f[i]),
            "floquet_max": float(ex["floquet_max"][i]),
            "amplitude": float(cm.amplitude[-1]),
            "frequency": float(cm.frequency[-1]),
            "drift": float(drift),
            "duration": total,
            "step": h,
            "seconds": time.perf_counter() - t0,
        }
        print(f"   constant speed {row['speed']:.4f} m/s: {total:g} s simulated", flush=True)
        out.append(row)
    cache.put("constant", out)
    return out


def relaxation(model: Any, ex: dict[str, Any], start: dict[str, Any], cache: Cache) -> list[dict[str, Any]]:
    """The critical Floquet exponent from simulation: how fast the cycle settles onto an orbit.

    At the two stable orbits nearest the fold an 80 s run from the cycle settled at 55.3 m/s; the
    per-cycle amplitude over t > 27 s fitted by A∞ + C·exp(λt) (scipy ``curve_fit``). On the normal
    form λ = −2·b·u, u = A∞ − A_f: b independent of the continuation's multipliers.
    """
    got = cache.get("relaxation")
    if got is not None:
        return list(got)
    from scipy.optimize import curve_fit

    k = leading_wheelset(model)[0]
    v, a, st = np.array(ex["speed"]), np.array(ex["amplitude"]), np.array(ex["stable"])
    idx = np.flatnonzero(st)
    out = []
    for i in idx[np.argsort(v[idx])][:2]:
        r = simulate(
            model,
            float(v[i]),
            duration=80.0,
            step=STEP_CONST,
            decimation=5,
            initial=start["initial"],
            initial_velocity=start["initial_velocity"],
        )
        cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
        m = cm.time > 27.0
        t0 = float(cm.time[m][0])

        def model_fn(t: np.ndarray, a_inf: float, c0: float, lam: float, t0: float = t0) -> np.ndarray:
            return a_inf + c0 * np.exp(lam * (t - t0))

        y = cm.amplitude[m] * 1e3
        p, _ = curve_fit(model_fn, cm.time[m], y, p0=(a[i] * 1e3, y[0] - a[i] * 1e3, -0.1))
        out.append(
            {
                "speed": float(v[i]),
                "orbit_amplitude": float(a[i]),
                "floquet_max": float(ex["floquet_max"][i]),
                "frequency": float(ex["frequency"][i]),
                "a_inf": float(p[0]) * 1e-3,
                "lambda": float(p[2]),
            }
        )
    cache.put("relaxation", out)
    return out


def ramps(model: Any, cache: Cache) -> dict[str, dict[str, Any]]:
    got: dict[str, dict[str, Any]] = cache.get("ramps") or {}
    for rate in RATES:
        if str(rate) in got:
            continue
        t = time.perf_counter()
        b = limit_cycle_ramp(
            model,
            V_START,
            ramp_end(rate),
            rate,
            settle=SETTLE,
            initial_amplitude=A_INIT,
            step=STEP_RAMP,
            decimation=DEC_RAMP,
        )
        assert b.time is not None
        got[str(rate)] = {
            "speed": b.speed.tolist(),
            "amplitude": b.amplitude.tolist(),
            "frequency": b.frequency.tolist(),
            "time": b.time.tolist(),
            "rate": b.rate,
            "cpu": time.perf_counter() - t,
        }
        print(f"   ramp {rate:g} m/s per s: {got[str(rate)]['cpu']:.0f} s", flush=True)
        cache.put("ramps", got)
    return got


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE, help="JSON cache (default: %(default)s)")
    ap.add_argument("--refresh", action="store_true", help="ignore the cache and recompute everything")
    args = ap.parse_args()
    cache = Cache(args.cache, args.refresh)
    model = vj_bogie().compile()

    start = settled_start(model, cache)
    print(
        f"settled cycle at {V_START} m/s: {start['amplitude'] * 1e3:.4f} mm, {start['frequency']:.4f} Hz "
        f"(change over the last five cycles {start['drift']:.1e})"
    )
    ex = branch(model, start["amplitude"], cache)
    v, a = np.array(ex["speed"]), np.array(ex["amplitude"])
    st = np.array(ex["stable"])
    print(
        f"continuation: {v.size} orbits in {ex['seconds']:.0f} s, speeds {v.min():.3f}..{v.max():.3f} m/s; "
        f"folds {[(round(s, 4), round(x * 1e3, 3)) for s, x in ex['folds']]} (m/s, mm)"
    )
    fold = refine_fold(ex)
    print(
        f"   fold refined (parabola V(A) through {fold['n_fit']} orbits): V_f = {fold['speed']:.5f} m/s, "
        f"A_f = {fold['amplitude'] * 1e3:.4f} mm; normal form b/a = {fold['b_over_a']:.4f} (m/s)/mm²; "
        f"b from the continuation's Floquet exponents ({fold['n_floquet']} orbits) {fold['b_floquet']:.4f} "
        "1/(s mm)"
    )
    v_f, a_f = fold["speed"], fold["amplitude"]

    print("constant-speed runs (from the settled cycle at 55.3 m/s) against the continuation's stable orbits")
    rows = constant_speed(model, ex, start, cache)
    for row in rows:
        da = row["amplitude"] / row["continuation_amplitude"] - 1.0
        df = row["frequency"] / row["continuation_frequency"] - 1.0
        row["da"], row["df"] = da, df
        print(
            f"   V {row['speed']:8.4f}  continuation {row['continuation_amplitude'] * 1e3:8.4f} mm "
            f"{row['continuation_frequency']:7.4f} Hz (floquet_max {row['floquet_max']:.3f})  simulation "
            f"{row['amplitude'] * 1e3:8.4f} mm {row['frequency']:7.4f} Hz  diff {100 * da:+.2e} % / "
            f"{100 * df:+.2e} %  settled to {row['drift']:.1e} after {row['duration']:g} s"
        )
    print(
        f"   {len(rows)} runs: max |diff| amplitude {100 * max(abs(r['da']) for r in rows):.2e} %, "
        f"frequency {100 * max(abs(r['df']) for r in rows):.2e} %"
    )

    print("critical Floquet exponent from simulation (settling onto the two stable orbits nearest the fold)")
    relax = relaxation(model, ex, start, cache)
    for x in relax:
        u = (x["a_inf"] - a_f) * 1e3
        x["b"] = -x["lambda"] / (2.0 * u)
        lam_c = x["frequency"] * math.log(x["floquet_max"])
        print(
            f"   V {x['speed']:.4f}: A∞ {x['a_inf'] * 1e3:.5f} mm (orbit {x['orbit_amplitude'] * 1e3:.5f}), "
            f"λ = {x['lambda']:.4f} 1/s (multiplier {math.exp(x['lambda'] / x['frequency']):.4f}; the "
            f"continuation's {x['floquet_max']:.4f}, λ = {lam_c:.4f}); u = {u:.4f} mm, "
            f"b = −λ/(2u) = {x['b']:.4f}"
        )
    # b from the slope of λ between the two orbits (λ = −2 b (A − A_f): no A_f needed).
    r0, r1 = relax[0], relax[1]
    b_sim = -(r1["lambda"] - r0["lambda"]) / (2.0 * (r1["a_inf"] - r0["a_inf"]) * 1e3)
    c_sim = AIRY_ZERO * (b_sim * b_sim / fold["b_over_a"]) ** (-1.0 / 3.0)
    c_flq = AIRY_ZERO * (fold["b_floquet"] ** 2 / fold["b_over_a"]) ** (-1.0 / 3.0)
    fold["b"], fold["c"], fold["c_floquet"] = b_sim, c_sim, c_flq
    print(
        f"   b = −Δλ/(2ΔA) between the two = {b_sim:.4f} 1/(s mm): "
        f"ab = {b_sim * b_sim / fold['b_over_a']:.4f}, "
        f"c = 2.3381 (ab)^(-1/3) = {c_sim:.4f} m/s per (m/s²)^(2/3); with the continuation's b = "
        f"{fold['b_floquet']:.4f}: c = {c_flq:.4f}"
    )

    print(f"ramp-downs from {V_START} m/s (settled {SETTLE:g} s), RK4 h = {STEP_RAMP:g} s")
    rp = ramps(model, cache)
    rates = np.array(RATES)
    table: dict[float, np.ndarray] = {}
    for thr in THRESHOLDS:
        vals = np.array(
            [crossing(np.array(rp[str(r)]["speed"]), np.array(rp[str(r)]["amplitude"]), thr) for r in RATES]
        )
        table[thr] = vals
        delta = a_f - thr
        pred = (
            v_f
            - fold["c"] * rates ** (2.0 / 3.0)
            + (rates / (fold["b"] * delta * 1e3) if delta < 1e-3 else 0)
        )
        print(f"   threshold {thr * 1e3:g} mm (A_f − {delta * 1e3:.2f} mm):")
        for r, x, pr in zip(RATES, vals, pred, strict=True):
            extra = f", normal form {pr:.4f} m/s" if delta < 1e-3 else ""
            print(f"      rate {r:8.5f}: collapse {x:.4f} m/s, lag {v_f - x:.4f} m/s{extra}")
        for j in range(len(RATES) - 2):
            rs, xs = rates[j : j + 3], vals[j : j + 3]
            v0, p = rate_extrapolation(rs, xs)
            m = np.column_stack([np.ones(3), rs ** (2.0 / 3.0), rs])
            co = np.linalg.solve(m, xs)
            v23, _ = rate_extrapolation(rs[1:], xs[1:], exponent=2.0 / 3.0)
            print(
                f"      rates {rs[0]:g}/{rs[1]:g}/{rs[2]:g}: exponent p = {p:.3f} "
                f"({100 * (p * 1.5 - 1):+.1f} % from 2/3), "
                f"v0 = {v0:.4f} m/s ({100 * (v0 / v_f - 1):+.4f} %); two slowest with p = 2/3: {v23:.4f} "
                f"({100 * (v23 / v_f - 1):+.4f} %); v0 − c r^(2/3) + d r: v0 = {co[0]:.4f} "
                f"({100 * (co[0] / v_f - 1):+.4f} %), c = {-co[1]:.3f}, d = {co[2]:.3f}"
            )
    # The 9 mm collapse with the normal form's O(r) term r/(bΔ) removed: the exponent left is 2/3's.
    delta9 = (a_f - 9.0e-3) * 1e3
    corrected = table[9.0e-3] - rates / (fold["b"] * delta9)
    for j in range(len(RATES) - 2):
        _, p = rate_extrapolation(rates[j : j + 3], corrected[j : j + 3])
        print(
            f"   9 mm less r/(bΔ) = {1.0 / (fold['b'] * delta9):.3f}·r, rates {RATES[j]:g}/{RATES[j + 1]:g}/"
            f"{RATES[j + 2]:g}: exponent {p:.3f} ({100 * (1.5 * p - 1):+.1f} % from 2/3)"
        )
    # The slowest ramp along the stable branch (above the fold and below the ramp's start).
    slow = rp[str(RATES[-1])]
    ss, sa = np.array(slow["speed"]), np.array(slow["amplitude"])
    o = np.argsort(ss)
    sel = st & (v > v_f + 1e-3) & (v < V_START - 0.1)
    sel_v = np.unique(np.round(v[sel], 6))
    print(f"   slowest ramp ({RATES[-1]:g} m/s per s) along the stable branch, {sel_v.size} orbits:")
    worst = 0.0
    for i in np.flatnonzero(sel):
        ra = float(np.interp(v[i], ss[o], sa[o]))
        e = ra / a[i] - 1.0
        worst = max(worst, abs(e))
        print(
            f"      V {v[i]:.4f}  continuation {a[i] * 1e3:.4f} mm  ramp {ra * 1e3:.4f} mm  "
            f"diff {100 * e:+.3f} %"
        )
    print(f"      max |diff| {100 * worst:.3f} %")
    figure(ex, fold, rows, rp, table)


def figure(
    ex: dict[str, Any],
    fold: dict[str, float],
    rows: list[dict[str, Any]],
    rp: dict[str, dict[str, Any]],
    table: dict[float, np.ndarray],
) -> None:
    from freightdyn._plotting import pyplot

    plt = pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.3))
    v, a, st = np.array(ex["speed"]), np.array(ex["amplitude"]) * 1e3, np.array(ex["stable"])
    for mask, style, label in ((st, "o", "continuation, stable"), (~st, "s", "continuation, unstable")):
        ax.plot(v[mask], a[mask], style, ms=3, mfc="none" if style == "s" else None, label=label)
    for r in RATES:
        d = rp[str(r)]
        ax.plot(d["speed"], np.array(d["amplitude"]) * 1e3, "-", lw=0.8, label=f"ramp-down {r:g} m/s²")
    ax.plot(
        [r["speed"] for r in rows],
        [r["amplitude"] * 1e3 for r in rows],
        "x",
        color="k",
        ms=7,
        label="simulation, settled at constant speed",
    )
    ax.axvline(fold["speed"], color="k", ls=":", lw=0.8)
    ax.set_xlim(52.0, 56.5)
    ax.set_ylim(0.0, 10.5)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("leading wheelset amplitude [mm]")
    ax.set_title(f"Cooperrider bogie, V–J creep: fold at {fold['speed']:.3f} m/s")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    rates = np.array(RATES)
    for thr in (9.0e-3, 5.0e-3, 1.0e-3):
        bx.loglog(rates, fold["speed"] - table[thr], "o-", ms=4, label=f"collapse below {thr * 1e3:g} mm")
    rr = np.geomspace(rates.min(), rates.max(), 50)
    bx.loglog(rr, fold["c"] * rr ** (2.0 / 3.0), "k--", lw=0.8, label="normal form 2.338 (ab)^(-1/3) r^(2/3)")
    d9 = 1.0 / (fold["b"] * (fold["amplitude"] - 9.0e-3) * 1e3)
    bx.loglog(rr, fold["c"] * rr ** (2.0 / 3.0) - d9 * rr, "k:", lw=0.8, label="normal form, 9 mm: − r/(bΔ)")
    bx.set_xlabel("ramp rate r [m/s²]")
    bx.set_ylabel("lag below the continuation's fold [m/s]")
    bx.set_title("collapse lag vs rate")
    bx.grid(True, which="both", alpha=0.3)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(IMG / "limit_cycles_cooperrider_vj_ramps.png", dpi=110)


if __name__ == "__main__":
    main()
