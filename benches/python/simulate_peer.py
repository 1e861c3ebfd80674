"""The 9 DOF hopper through scipy's ``solve_ivp`` (LSODA, RK45) against ours at equal accuracy.

Usage: ``python benches/python/simulate_peer.py [duration_s] [speed_m_per_s]`` (defaults 5 s and
20 m/s).

**The equations, the same on both sides.** The L&N hopper, configuration 6, 9 DOF model
(``vehicle_build("ln-hopper", 6, "9dof")``) with every friction element (the Jenkins
spring–sliders of the warp, lateral and roll snubbing and the centre plates) replaced by a linear
viscous damper on the same coordinate, c = F/v_ref with F the element's break-out force (moment)
at the static loads and v_ref = 0.1 m/s (rad/s): rigid or Jenkins sliders carry a discrete state
or a memory that ``solve_ivp`` cannot integrate faithfully, the dampers keep the model smooth.
The wheel/rail elements stay nonlinear: the tabulated constraint functions (rolling-radius
difference, contact-angle difference, roll, lateral gravitational force, 121 rows, piecewise
linear, the roll slope by segment) with linear creep (f11, f22, f23, f33) and the gravitational
yaw stiffness. That model description is exported once (``CompiledModel.to_json``); the
right-hand side below rebuilds M, the spring and damper matrices and the wheel/rail force law in
numpy from it and calls nothing of ours in the loop. Ours integrates the same description through
``ModelSystem`` (the elements' force laws).

**Accuracy.** Both sides are compared with a reference of our Dormand–Prince at rtol = 1e-12 at
11 check times; the error is the largest |y − y_ref| over the check times of each state divided by
that state's largest |y_ref|, maximised over the states. scipy's DOP853 at rtol = 1e-12 against
the same reference checks that the two right-hand sides are the same equations. Each peer
method's tolerance is tightened (rtol = 10^-k, atol = 1e-3·rtol) until its error is at most ours;
that run is timed. Times are CPU seconds (``time.process_time``, best of the repeats) because the
machine is shared; wall seconds beside them.
"""

from __future__ import annotations

import json
import platform
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.integrate import solve_ivp

from freightdyn import _core

Array = npt.NDArray[np.float64]

REFERENCE_VELOCITY = 0.1  # v_ref of the viscous variant [m/s] or [rad/s]


def friction_force(e: dict[str, Any]) -> float:
    """Break-out force [N] (moment [N·m]) of a friction element at its static loads."""
    if e["type"] == "centerplate_friction":
        # Uniform pressure on a flat disc: M = (2/3)·μ·W·R.
        return float(2.0 / 3.0 * e["friction_coefficient"] * e["load"] * e["radius"])
    force = float(e.get("break_out", 0.0))
    load = e.get("load")
    if load is not None:
        force += float(load["friction_coefficient"] * load["static_load"])
    return force


def viscous_variant(description: dict[str, Any]) -> dict[str, Any]:
    """The model with every friction element replaced by a damper c = F/v_ref on its coordinate."""
    out = dict(description)
    elements = []
    for e in description["elements"]:
        if e["type"] in ("coulomb_friction", "centerplate_friction"):
            c = friction_force(e) / REFERENCE_VELOCITY
            elements.append(
                {"type": "damper", "name": e["name"], "deflection": e["deflection"], "damping": c}
            )
        else:
            elements.append(e)
    out["elements"] = elements
    out["name"] = description["name"] + " (viscous variant)"
    return out


class PeerModel:
    """The right-hand side of the exported model in numpy (nothing of freightdyn in the loop)."""

    def __init__(self, description: dict[str, Any], dof_names: list[str], speed: float) -> None:
        n = len(dof_names)
        index = {name: i for i, name in enumerate(dof_names)}

        def row(coordinate: dict[str, float]) -> Array:
            r = np.zeros(n)
            for name, c in coordinate.items():
                r[index[name]] += c
            return r

        mass = np.zeros((n, n))
        for body in description["bodies"]:
            for dof in body["dofs"]:
                i = index[f"{body['name']}.{dof.get('name', dof['kind'])}"]
                mass[i, i] += dof["inertia"]
        for c in description.get("mass_coupling", []):
            i, j = index[c["a"]], index[c["b"]]
            mass[i, j] += c["value"]
            mass[j, i] += c["value"]
        self.minv = np.linalg.inv(mass)
        self.k = np.zeros((n, n))
        self.c = np.zeros((n, n))
        wheel_rail = []
        for e in description["elements"]:
            if e["type"] == "spring":
                r = row(e["deflection"])
                self.k += e["stiffness"] * np.outer(r, r)
            elif e["type"] == "damper":
                r = row(e["deflection"])
                self.c += e["damping"] * np.outer(r, r)
            elif e["type"] == "wheel_rail":
                wheel_rail.append(e)
            else:
                raise ValueError(f"element type {e['type']!r} is not in the peer's equations")
        first = wheel_rail[0]
        for e in wheel_rail:
            own = ("name", "lateral", "yaw", "position")
            same = {k: v for k, v in e.items() if k not in own}
            ref = {k: v for k, v in first.items() if k not in own}
            if same != ref or "torsion" in e or "contact" in e or e.get("flange") is not None:
                raise ValueError(
                    "the peer's vectorised law needs identical wheel/rail elements without contact data"
                )
        self.lateral = np.array([row(e["lateral"]) for e in wheel_rail])
        self.yaw = np.array([row(e["yaw"]) for e in wheel_rail])
        g = first["geometry"]
        self.ty = np.asarray(g["y"], dtype=float)
        self.delta_r = np.asarray(g["delta_r"], dtype=float)
        self.cad = np.asarray(g["contact_angle_difference"], dtype=float)
        self.roll = np.asarray(g["roll"], dtype=float)
        self.lateral_force = np.asarray(g["lateral_force"], dtype=float)
        cr = first["creep"]
        scale = first.get("creep_scale", 1.0)
        self.f11, self.f22 = scale * cr["f11"], scale * cr["f22"]
        self.f23, self.f33 = scale * cr.get("f23", 0.0), scale * cr.get("f33", 0.0)
        self.r0 = first["rolling_radius"]
        self.l = first["contact_half_spacing"]
        self.kgpsi = first["gravitational_yaw_stiffness"]
        self.speed = speed
        self.n = n
        self.evaluations = 0

    def _locate(self, x: Array) -> tuple[Array, Array, Array]:
        y = self.ty
        if np.any(x < y[0]) or np.any(x > y[-1]):
            raise ValueError("a wheelset's lateral displacement lies beyond the geometry table")
        k = np.clip(np.searchsorted(y, x, side="right"), 1, len(y) - 1)
        t = (x - y[k - 1]) / (y[k] - y[k - 1])
        node = (t == 0.0) & (k >= 2)
        return k, t, node

    @staticmethod
    def _value(f: Array, k: Array, t: Array) -> Array:
        return f[k - 1] + t * (f[k] - f[k - 1])

    def rhs(self, _t: float, state: Array) -> Array:
        """dx/dt of x = [q, q̇]."""
        self.evaluations += 1
        n, v_fwd = self.n, self.speed
        q, qd = state[:n], state[n:]
        force = -(self.k @ q) - (self.c @ qd)
        y, psi = self.lateral @ q, self.yaw @ q
        yd, psid = self.lateral @ qd, self.yaw @ qd
        k, t, node = self._locate(y)
        ty = self.ty
        slope = (self.roll[k] - self.roll[k - 1]) / (ty[k] - ty[k - 1])
        km = np.maximum(k - 1, 1)
        prev = (self.roll[km] - self.roll[km - 1]) / (ty[km] - ty[km - 1])
        slope = np.where(node, 0.5 * (slope + prev), slope)
        dr = self._value(self.delta_r, k, t)
        cad = self._value(self.cad, k, t)
        grav = self._value(self.lateral_force, k, t)
        roll_rate = slope * yd
        omega = v_fwd / self.r0
        q_lat = grav.copy()  # 2·(0.5·F_table) from the two wheels
        q_yaw = -self.kgpsi * psi
        for s in (1.0, -1.0):
            r = self.r0 + 0.5 * s * dr
            delta = 0.5 * s * cad
            sd, cd = np.sin(delta), np.cos(delta)
            e = s * self.l
            xi = 1.0 - omega * r / v_fwd - e * psid / v_fwd
            eta = (yd - r * roll_rate - v_fwd * psi) / (v_fwd * cd)
            phi = (psid * cd - s * omega * sd) / v_fwd
            fx = -self.f11 * xi
            fy = -self.f22 * eta - self.f23 * phi
            mz = self.f23 * eta - self.f33 * phi
            q_lat = q_lat + fy * cd
            q_yaw = q_yaw - e * fx + mz * cd
        force = force + self.lateral.T @ q_lat + self.yaw.T @ q_yaw
        return np.concatenate((qd, self.minv @ force))


def error(states: Array, reference: Array) -> float:
    """Largest |y − y_ref| over the check times, per state over its largest |y_ref|, maximised."""
    scale = np.max(np.abs(reference), axis=0)
    scale = np.where(scale > 0.0, scale, 1.0)
    return float(np.max(np.max(np.abs(states - reference), axis=0) / scale))


def best_of(repeats: int, run: Callable[[], Array]) -> tuple[Array, float, float]:
    """The result and the best CPU and wall seconds of ``repeats`` calls."""
    best_cpu, best_wall = float("inf"), float("inf")
    out = np.empty(0)
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        out = run()
        best_cpu = min(best_cpu, time.process_time() - c0)
        best_wall = min(best_wall, time.perf_counter() - w0)
    return out, best_cpu, best_wall


def main() -> None:
    """Run the comparison and print the table."""
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    speed = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    base = json.loads(_core.vehicle_build("ln-hopper", 6, "9dof"))
    compiled = _core.CompiledModel.from_json(json.dumps(viscous_variant(base)))
    text = compiled.to_json()  # exported once; both sides read this description
    description = json.loads(text)
    names = compiled.dof_names
    n = len(names)
    x0 = np.zeros(2 * n)
    for i, name in enumerate(names):
        if name.endswith(".lateral"):
            x0[i] = 3e-3
    times = np.linspace(0.0, duration, 11)
    print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(f"model {description['name']}, {n} DOF, V = {speed} m/s, {duration} s, x0: lateral DOFs 3 mm")

    def ours(method: str, **kw: float) -> dict[str, Any]:
        return _core.integrate_model(text, speed=speed, initial_state=x0, times=times, method=method, **kw)

    reference = ours("dopri5", rtol=1e-12, atol=1e-15)["states"]
    peer = PeerModel(description, names, speed)

    def scipy_run(method: str, rtol: float, atol: float) -> Array:
        sol = solve_ivp(peer.rhs, (0.0, duration), x0, method=method, t_eval=times, rtol=rtol, atol=atol)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp {method} failed: {sol.message}")
        return np.asarray(sol.y.T)

    same = error(scipy_run("DOP853", 1e-12, 1e-15), reference)
    print(f"same equations: scipy DOP853 (rtol 1e-12) vs our reference: error {same:.2e}")
    rows = []
    stats: dict[str, dict[str, Any]] = {}

    def ours_timed(label: str, method: str, repeats: int, **kw: float) -> tuple[float, float]:
        result: dict[str, Any] = {}

        def go() -> Array:
            result.update(ours(method, **kw))
            return np.asarray(result["states"])

        states, cpu, wall = best_of(repeats, go)
        err = error(states, reference)
        stats[label] = result
        rows.append((label, err, cpu, wall, result["rhs_evaluations"]))
        return err, cpu

    target, ours_cpu = ours_timed("ours dopri5 rtol 1e-6 atol 1e-9", "dopri5", 20, rtol=1e-6, atol=1e-9)
    ours_timed("ours rk4 dt 1e-4 s", "rk4", 5, step=1e-4)
    ratios = {}
    for method in ("RK45", "LSODA"):
        for k in range(5, 13):
            rtol = 10.0**-k
            peer.evaluations = 0
            states, cpu, wall = best_of(1, lambda m=method, r=rtol: scipy_run(m, r, 1e-3 * r))
            err = error(states, reference)
            if err <= target:
                evaluations = peer.evaluations
                _, cpu, wall = best_of(2, lambda m=method, r=rtol: scipy_run(m, r, 1e-3 * r))
                rows.append((f"scipy {method} rtol 1e-{k} atol 1e-{k + 3}", err, cpu, wall, evaluations))
                ratios[method] = cpu / ours_cpu
                break
        else:
            label = f"scipy {method}: no tolerance down to 1e-12 reached {target:.1e}"
            rows.append((label, np.nan, np.nan, np.nan, 0))
    print(f"{'run':44s} {'error':>9s} {'CPU s':>9s} {'wall s':>9s} {'f evals':>9s}")
    for label, err, cpu, wall, evals in rows:
        print(f"{label:44s} {err:9.2e} {cpu:9.4f} {wall:9.4f} {evals:9d}")
    for method, ratio in ratios.items():
        print(f"ratio scipy {method} / ours dopri5 at equal accuracy (CPU): {ratio:.0f}x")


if __name__ == "__main__":
    main()
