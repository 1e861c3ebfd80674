"""The Bouc–Wen closure of the Jenkins joints in the statistical linearisation (issue 17 item 3).

A mass on a track spring with a viscous damper and a Jenkins joint to ground (stick stiffness k_s in
series with a slider of break-out F), driven through the spring by a first-order profile spectrum:

* ``jenkins_closure="bouc-wen"``, n = 1: the fixed point against an independent implementation of
  Wen's method (J. Appl. Mech. 47, 1980) written here — the augmented linear state [x, ẋ, z, u] with
  Wen's n = 1 closed-form coefficients, its covariance from scipy's Lyapunov solver, iterated to
  consistency — to the frequency grid's truncation (2e-3);
* the same closure (n = 1 and the default n = 5) against long simulations of the Bouc–Wen ODE
  itself, written independently here with numpy (RK4, many realisations of the Ornstein–Uhlenbeck
  input): the equivalent-linearisation error of Wen's method, within 10 % (measured below);
* the option's errors and the ``random-response`` command reaching it.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import scipy.linalg

from freightdyn.analysis import response
from freightdyn.analysis.statlin import DEFAULT_BOUC_WEN_EXPONENT, RandomResponse, statistical_linearization
from freightdyn.cli import main
from freightdyn.errors import InvalidInputError
from freightdyn.models import Model

M, K, C = 1000.0, 4.0e5, 2.0e3  # [kg], [N/m], [N·s/m]
KS, F = 1.0e6, 500.0  # stick stiffness [N/m], break-out [N]: yield deflection 0.5 mm
ALPHA, SIGMA, V = 0.5, 2e-3, 20.0  # [rad/m], [m], [m/s]
DY = F / KS


def oscillator() -> Model:
    m = Model("jenkins oscillator").add_body("m", vertical=M)
    m.add_spring("k", {"m.vertical": 1.0}, K)
    m.add_damper("c", {"m.vertical": 1.0}, C)
    m.add_element("coulomb_friction", "f", deflection={"m.vertical": 1.0}, break_out=F, stick_stiffness=KS)
    return m


class FirstOrder:
    """One channel: the first-order spatial spectrum 2ασ²/(π(Ω² + α²)) as a temporal PSD per rad/s."""

    def temporal_psd(self, channel: str, w: np.ndarray, speed: float) -> np.ndarray:
        big = np.asarray(w) / speed
        return np.asarray(2 * ALPHA * SIGMA**2 / math.pi / (big**2 + ALPHA**2) / speed)


Arr = np.ndarray  # a float array

GRID = np.geomspace(1e-4, 300.0, 20_000)  # [Hz]


def statlin(n: float) -> RandomResponse:
    return statistical_linearization(
        oscillator(),
        V,
        FirstOrder(),
        inputs=["profile"],
        profile_contacts=[("k", 0.0)],
        frequency=GRID,
        tolerance=1e-10,
        jenkins_closure="bouc-wen",
        bouc_wen_exponent=n,
    )


def wen_lyapunov() -> tuple[float, float, float, float]:
    """Wen's n = 1 fixed point from the augmented state's Lyapunov equation: σ_x, σ_ẋ, σ_z, ρ."""
    a, g2 = ALPHA * V, 2 * ALPHA * V * SIGMA**2
    beta = gamma = 1 / (2 * DY)
    ce, ke = 1.0, -1.0
    sx = sv = sz = rho = math.nan
    for _ in range(500):
        f = np.array(
            [
                [0.0, 1.0, 0.0, 0.0],
                [-K / M, -C / M, -KS / M, K / M],
                [0.0, ce, ke, 0.0],
                [0.0, 0.0, 0.0, -a],
            ]
        )
        p = scipy.linalg.solve_continuous_lyapunov(f, -np.diag([0.0, 0.0, 0.0, g2]))
        sx, sv, sz = math.sqrt(p[0, 0]), math.sqrt(p[1, 1]), math.sqrt(p[2, 2])
        evz = p[1, 2]
        rho = evz / (sv * sz)
        k2 = math.sqrt(2 / math.pi)
        ce_new = 1 - k2 * (beta * evz / sv + gamma * sz)
        ke_new = -k2 * (beta * sv + gamma * evz / sz)
        done = abs(ce_new - ce) < 1e-13 and abs(ke_new - ke) < 1e-13 * abs(ke_new)
        ce, ke = 0.5 * (ce + ce_new), 0.5 * (ke + ke_new)
        if done:
            break
    return sx, sv, sz, rho


def test_n1_fixed_point_matches_an_independent_wen_linearisation() -> None:
    r = statlin(1.0)
    assert r.converged and r.elements == ("f",)
    sx, sv, sz, rho = wen_lyapunov()
    g = r.gains["f"]
    assert g["stick_stiffness"] == KS and g["yield_deflection"] == pytest.approx(DY, rel=1e-15)
    assert r.rms_of("m.vertical") == pytest.approx(sx, rel=2e-3)
    assert r.element_rate_rms[0] == pytest.approx(sv, rel=2e-3)
    assert g["hysteretic_rms"] == pytest.approx(sz, rel=2e-3)
    assert g["correlation"] == pytest.approx(rho, abs=2e-3)
    # The joint's force output is k_s·z.
    assert r.rms_of("f force") == pytest.approx(KS * g["hysteretic_rms"], rel=2e-3)
    # The joint both sticks and slips here: sigma_z is a sizeable fraction of the yield deflection.
    assert 0.2 < sz / DY < 1.0


@functools.cache
def simulate_bouc_wen(
    n: float, realisations: int = 256, duration: float = 8.0, step: float = 1e-3
) -> tuple[float, float, float]:
    """RMS of x, ẋ, z of m ẍ + c ẋ + k (x − u) + k_s z = 0, ż = ẋ − β|ẋ||z|^(n−1)z − γẋ|z|^n
    (β = γ = 1/(2δ_y^n)), u an Ornstein–Uhlenbeck process (corner αV, variance σ²) advanced exactly
    and interpolated linearly within each RK4 step; 3 s discarded."""
    rng = np.random.default_rng(20261218)
    a = ALPHA * V
    beta = 0.5 / DY**n
    decay = math.exp(-a * step)
    kick = SIGMA * math.sqrt(1 - decay * decay)
    u = SIGMA * rng.standard_normal(realisations)
    x = u.copy()
    v = np.zeros(realisations)
    z = np.zeros(realisations)

    def rhs(x: Arr, v: Arr, z: Arr, uu: Arr) -> tuple[Arr, Arr, Arr]:
        az = np.abs(z)
        dz = v - beta * np.abs(v) * az ** (n - 1) * z - beta * v * az**n
        return v, (-K * (x - uu) - C * v - KS * z) / M, dz

    settle = int(3.0 / step)
    total = settle + int(duration / step)
    acc = np.zeros(3)
    count = 0
    for i in range(total):
        u1 = decay * u + kick * rng.standard_normal(realisations)
        um = 0.5 * (u + u1)
        k1 = rhs(x, v, z, u)
        k2 = rhs(x + 0.5 * step * k1[0], v + 0.5 * step * k1[1], z + 0.5 * step * k1[2], um)
        k3 = rhs(x + 0.5 * step * k2[0], v + 0.5 * step * k2[1], z + 0.5 * step * k2[2], um)
        k4 = rhs(x + step * k3[0], v + step * k3[1], z + step * k3[2], u1)
        x = x + step / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v = v + step / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        z = z + step / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        u = u1
        if i >= settle and i % 4 == 0:
            acc += [float(np.mean(x * x)), float(np.mean(v * v)), float(np.mean(z * z))]
            count += 1
    sx, sv, sz = (float(s) for s in np.sqrt(acc / count))
    return sx, sv, sz


def _compare(n: float, which: tuple[str, ...], rel: float) -> None:
    r = statlin(n)
    assert r.converged
    sim = dict(zip(("x", "xdot", "z"), simulate_bouc_wen(n), strict=True))
    got = {"x": r.rms_of("m.vertical"), "xdot": r.element_rate_rms[0], "z": r.gains["f"]["hysteretic_rms"]}
    for name in which:
        a, b = got[name], sim[name]
        assert a == pytest.approx(b, rel=rel), f"n = {n:g}: {name} statlin {a:.4e} simulation {b:.4e}"


def test_n1_closure_matches_simulations_in_displacement_and_rate() -> None:
    # Measured (256 realisations of 8 s): x +3.5 %, xdot -2.0 % (1024 of 10 s: +2.7 %, -2.7 %).
    _compare(1.0, ("x", "xdot"), 0.05)


@pytest.mark.xfail(
    strict=True,
    reason="issue 17 item 3, docs/validation/limit_cycles.md 'Hysteretic closure of the Jenkins joints': "
    "Wen's Gaussian closure misses the bounded hysteretic coordinate (n = 1: z -21 %) and degrades with n "
    "(n = 5: x +19 %, xdot +18 %, z -43 %)",
)
@pytest.mark.parametrize(
    ("n", "which"), [(1.0, ("z",)), (DEFAULT_BOUC_WEN_EXPONENT, ("x", "xdot", "z"))], ids=["n1-z", "n5"]
)
def test_closure_within_10_percent_of_simulations(n: float, which: tuple[str, ...]) -> None:
    _compare(n, which, 0.10)


def test_option_errors() -> None:
    filt = response.ShapingFilter(
        a=np.array([[-ALPHA]]), b=np.array([1.0]), c=np.array([SIGMA * math.sqrt(2 * ALPHA)])
    )
    with pytest.raises(InvalidInputError, match="frequency grid"):
        statistical_linearization(
            oscillator(),
            V,
            inputs=["profile"],
            shaping_filter=filt,
            profile_contacts=[("k", 0.0)],
            jenkins_closure="bouc-wen",
        )
    kw = {"inputs": ["profile"], "profile_contacts": [("k", 0.0)], "frequency": GRID[::100]}
    with pytest.raises(InvalidInputError, match="bouc_wen_exponent"):
        statistical_linearization(
            oscillator(),
            V,
            FirstOrder(),
            jenkins_closure="bouc-wen",
            bouc_wen_exponent=0.5,
            **kw,  # type: ignore[arg-type]
        )
    with pytest.raises(InvalidInputError, match="jenkins_closure"):
        statistical_linearization(oscillator(), V, FirstOrder(), jenkins_closure="wen", **kw)  # type: ignore[arg-type]


def test_random_response_command_reaches_the_closure(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "random-response",
            "--vehicle",
            "ln-hopper",
            "--config",
            "6",
            "--model",
            "9dof",
            "--speed",
            "30",
            "--units",
            "mph",
            "--geometry-tail",
            "hold",
            "--frequencies",
            "0.1:10:300",
            "--jenkins-closure",
            "bouc-wen",
            "--bouc-wen-exponent",
            "2",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0
    assert "front_truck.lateral_friction_right" in out and "rate_coefficient" in out
    assert "exponent 2" in out
