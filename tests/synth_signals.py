"""Synthetic test records with known frequency and damping, made independently of freightdyn.

Random responses use the exact discretisation of the continuous linear system driven by
continuous white noise (Van Loan's matrix-exponential method, :func:`scipy.linalg.expm`): the
sampled states obey x[k+1] = Φ x[k] + w[k] with w ~ N(0, Q_d) exactly, so the samples have the
continuous process's autocorrelation at the sample times. Free decays and the Coulomb-friction
decay are closed forms.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy import linalg
from scipy import signal as sps

F64 = NDArray[np.float64]


def _sampled(a: F64, g: F64, c: F64, fs: float, n: int, seed: int) -> F64:
    """Outputs c·x of dx = a x dt + g dW sampled at fs, started in the stationary state."""
    ns = a.shape[0]
    dt = 1.0 / fs
    big = np.zeros((2 * ns, 2 * ns))
    big[:ns, :ns] = -a
    big[:ns, ns:] = g @ g.T
    big[ns:, ns:] = a.T
    e = linalg.expm(big * dt)
    phi = e[ns:, ns:].T
    qd = phi @ e[:ns, ns:]
    qd = 0.5 * (qd + qd.T)
    lq = np.linalg.cholesky(qd + 1e-300 * np.eye(ns))
    rng = np.random.default_rng(seed)
    w = rng.standard_normal((ns, n))
    # Stationary covariance P = Φ P Φᵀ + Q_d for the initial state.
    p0 = linalg.solve_discrete_lyapunov(phi, qd)
    x0 = np.linalg.cholesky(0.5 * (p0 + p0.T)) @ rng.standard_normal(ns)
    out = np.zeros((c.shape[0], n))
    for j in range(ns):
        num, den = sps.ss2tf(phi, lq[:, [j]], c, np.zeros((c.shape[0], 1)))
        for r in range(c.shape[0]):
            out[r] += sps.lfilter(num[r], den, w[j])
    # The free response to the initial state (decays within the first cycles).
    xs = x0.copy()
    for i in range(min(n, 20000)):
        out[:, i] += c @ xs
        xs = phi @ xs
    return np.asarray(out, dtype=np.float64)


def sdof_random(f_n: float, zeta: float, fs: float, n: int, seed: int) -> F64:
    """Displacement of m x'' + c x' + k x = white noise (f_n [Hz], ζ [-]); unit force intensity."""
    w = 2 * np.pi * f_n
    a = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    g = np.array([[0.0], [1.0]])
    return np.asarray(_sampled(a, g, np.array([[1.0, 0.0]]), fs, n, seed)[0], dtype=np.float64)


def sdof_autocorrelation(f_n: float, zeta: float, tau: F64) -> F64:
    """Normalised autocorrelation R(τ)/R(0) of :func:`sdof_random` (closed form), τ >= 0 [s]."""
    w = 2 * np.pi * f_n
    wd = w * math.sqrt(1 - zeta**2)
    return np.asarray(np.exp(-zeta * w * tau) * (np.cos(wd * tau) + zeta * w / wd * np.sin(wd * tau)))


def two_dof(f: tuple[float, float], zeta: tuple[float, float]) -> tuple[F64, F64, F64]:
    """Mass, stiffness, damping matrices of a 2-DOF chain with the given modal f [Hz] and ζ [-].

    Masses 1 and 0.5 kg; the modal matrix is built from a fixed shape pair, so the modes, their
    frequencies and (classical) modal damping are known exactly. Returns (M, K, C).
    """
    m = np.diag([1.0, 0.5])
    shapes = np.array([[1.0, 1.0], [0.8, -2.5]])  # columns: mode 1, mode 2 (M-orthogonal below)
    # M-orthogonalise mode 2 against mode 1, then mass-normalise.
    s1 = shapes[:, 0]
    s2 = shapes[:, 1] - (s1 @ m @ shapes[:, 1]) / (s1 @ m @ s1) * s1
    phi = np.column_stack([v / math.sqrt(v @ m @ v) for v in (s1, s2)])
    w = 2 * np.pi * np.asarray(f)
    minv = m @ phi
    k = minv @ np.diag(w**2) @ minv.T
    c = minv @ np.diag(2 * np.asarray(zeta) * w) @ minv.T
    return m, k, c


def two_dof_shape(mode: int) -> F64:
    """The exact shape of ``mode`` (0 or 1) of :func:`two_dof`, scaled to 1 at DOF 0."""
    m = np.diag([1.0, 0.5])
    shapes = np.array([[1.0, 1.0], [0.8, -2.5]])
    s1 = shapes[:, 0]
    s2 = shapes[:, 1] - (s1 @ m @ shapes[:, 1]) / (s1 @ m @ s1) * s1
    v = (s1, s2)[mode]
    return np.asarray(v / v[0])


def two_dof_random(f: tuple[float, float], zeta: tuple[float, float], fs: float, n: int, seed: int) -> F64:
    """Displacements (2, n) of the 2-DOF system of :func:`two_dof` with white-noise forces on both masses."""
    m, k, c = two_dof(f, zeta)
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-mi @ k, -mi @ c]])
    g = np.vstack([np.zeros((2, 2)), mi])
    cc = np.hstack([np.eye(2), np.zeros((2, 2))])
    return _sampled(a, g, cc, fs, n, seed)


def free_decay(f_n: float, zeta: float, fs: float, duration: float, amplitude: float = 1.0) -> F64:
    """Closed-form viscous free decay from x(0) = amplitude, x'(0) = 0."""
    t = np.arange(int(duration * fs)) / fs
    w = 2 * np.pi * f_n
    wd = w * math.sqrt(1 - zeta**2)
    return np.asarray(amplitude * np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t)))


def coulomb_decay(f_n: float, friction: float, x0: float, fs: float, duration: float) -> F64:
    """Exact free decay of m x'' + k x + F sgn(x') = 0 from rest at x0; ``friction`` = F/k [m].

    Each half cycle is a cosine of period 1/f_n about ±F/k; the amplitude loses 2F/k per half
    cycle and the mass sticks once |x| <= F/k at a turning point.
    """
    t = np.arange(int(duration * fs)) / fs
    x = np.empty_like(t)
    w = 2 * np.pi * f_n
    half = 0.5 / f_n
    start, xi = 0.0, x0
    done = np.zeros(t.size, dtype=bool)
    while abs(xi) > friction:
        centre = math.copysign(friction, xi)  # moving away from xi, friction opposes the motion
        sel = (t >= start) & (t < start + half) & ~done
        x[sel] = centre + (xi - centre) * np.cos(w * (t[sel] - start))
        done |= sel
        xi = 2 * centre - xi
        start += half
    x[~done] = xi
    return np.asarray(x, dtype=np.float64)
