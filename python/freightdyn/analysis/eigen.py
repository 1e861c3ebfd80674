"""Linear stability: eigenvalues and modes of the linearised model versus speed.

For each speed V the Rust core (``crates/freightdyn-core/src/model/modal.rs``) forms the state
matrix A(V) of x = [q, q̇] and solves its eigenproblem (balancing, Hessenberg reduction, Francis
QR and back substitution in ``model/modal/real_eigen.rs``, checked against faer in the tests), giving
eigenvalues λ = σ ± iω_d [1/s] and unit-norm right eigenvectors. Reported per mode: frequency
abs(ω_d)/(2π) [Hz], damping ratio ζ = −σ/abs(λ) [-], time constant −1/σ [s] (overdamped modes), and
the displacement part of the eigenvector normalised to a largest entry of 1 (amplitudes and phases
per DOF).

Mode tracking across speeds (root loci) matches each mode to its continuation by an optimal
assignment on a cost combining the distance to the eigenvalue predicted by linear extrapolation and
the modal assurance criterion (MAC) between eigenvectors, so modes keep their identity through
close approaches and crossings. The critical speed is the first speed at which a root crosses into
the right half plane, located by bisection to a stated tolerance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from freightdyn import _args, _core
from freightdyn.errors import InvalidInputError
from freightdyn.models.description import Linearization, Model

__all__ = ["CriticalSpeed", "Modes", "critical_speed", "eigen", "track_modes"]

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True)
class Modes:
    """Eigen solution of a model over a set of speeds.

    Attributes:
        speeds: forward speeds V [m/s], shape (s,).
        eigenvalues: λ [1/s], shape (s, 2n); tracked so that column j is the same mode at every
            speed when computed with ``track=True``.
        eigenvectors: right eigenvectors (columns) of the state matrix, shape (s, 2n, 2n),
            unit 2-norm.
        dof_names: the n DOF names; rows 0..n of an eigenvector are displacements, n..2n velocities.
        residuals: ‖A·v − λ·v‖ / ‖A‖ (Frobenius) per mode, shape (s, 2n).
    """

    speeds: FloatArray
    eigenvalues: ComplexArray
    eigenvectors: ComplexArray
    dof_names: tuple[str, ...]
    residuals: FloatArray

    @property
    def frequency(self) -> FloatArray:
        """Damped natural frequency abs(Im λ)/(2π) [Hz], shape (s, 2n)."""
        return np.abs(self.eigenvalues.imag) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> FloatArray:
        """Damping ratio ζ = −Re λ / abs(λ) [-] (1 for overdamped real roots), shape (s, 2n)."""
        mag = np.abs(self.eigenvalues)
        ratio: FloatArray = np.where(mag > 0.0, -self.eigenvalues.real / np.where(mag > 0.0, mag, 1.0), 0.0)
        return ratio

    @property
    def time_constant(self) -> FloatArray:
        """Time constant −1/Re λ [s] (inf where Re λ = 0), shape (s, 2n)."""
        with np.errstate(divide="ignore"):
            tau: FloatArray = -1.0 / self.eigenvalues.real
        return tau

    def mode_shape(self, speed_index: int, mode: int) -> ComplexArray:
        """Displacement part of a mode, scaled so the largest entry is 1 (phase 0), shape (n,)."""
        n = len(self.dof_names)
        v: ComplexArray = np.array(self.eigenvectors[speed_index, :n, mode], dtype=np.complex128)
        k = int(np.argmax(np.abs(v)))
        if abs(v[k]) > 0.0:
            v = v / v[k]
        return v

    def least_damped(self) -> npt.NDArray[np.int64]:
        """Index of the oscillatory mode with the largest real part at each speed, shape (s,)."""
        osc = np.where(np.abs(self.eigenvalues.imag) > 1e-9, self.eigenvalues.real, -np.inf)
        idx: npt.NDArray[np.int64] = np.argmax(osc, axis=1).astype(np.int64)
        return idx


def track_modes(eigenvalues: ComplexArray, eigenvectors: ComplexArray) -> npt.NDArray[np.int64]:
    """Order modes consistently across a sequence of parameter values.

    Args:
        eigenvalues: shape (s, m).
        eigenvectors: shape (s, k, m), eigenvectors in columns.

    Returns:
        Permutations, shape (s, m): ``eigenvalues[i, perm[i]]`` lists the modes of step i in the
        order of step 0.
    """
    vals = np.ascontiguousarray(eigenvalues, dtype=np.complex128)
    vecs = np.ascontiguousarray(eigenvectors, dtype=np.complex128)
    if vals.ndim != 2 or vecs.ndim != 3:
        raise InvalidInputError("eigenvalues must be (s, m) and eigenvectors (s, k, m)")
    if vecs.shape[1] != vals.shape[1]:
        # Tracking compares whole eigenvectors; pad shorter ones (displacement parts) with zeros.
        pad = np.zeros((vecs.shape[0], vals.shape[1], vals.shape[1]), dtype=np.complex128)
        pad[:, : vecs.shape[1], :] = vecs
        vecs = pad
    return _core.track_modes(vals, vecs)


def _compiled(model: Model | _core.CompiledModel) -> _core.CompiledModel:
    """The compiled form of a description, or the compiled model itself."""
    return model if isinstance(model, _core.CompiledModel) else model.compile()


def _numpy_modes(
    model: Model | _core.CompiledModel,
    speeds: FloatArray,
    linearization: Linearization | None,
    track: bool,
) -> tuple[ComplexArray, ComplexArray, FloatArray]:
    """The eigenproblem by numpy's LAPACK driver (``geev``) on the Rust state matrices."""
    lin = (linearization or Linearization()).to_json()
    a = _core.model_state_matrices(_compiled(model), speeds, lin)
    lam, vec = np.linalg.eig(a)
    lam = lam.astype(np.complex128)
    vec = (vec / np.linalg.norm(vec, axis=1, keepdims=True)).astype(np.complex128)
    norm = np.linalg.norm(a, axis=(1, 2))
    res: FloatArray = np.linalg.norm(a @ vec - vec * lam[:, None, :], axis=1) / norm[:, None]
    if track:
        perm = track_modes(lam, vec)
        rows = np.arange(lam.shape[0])[:, None]
        lam, res = lam[rows, perm], res[rows, perm]
        vec = np.take_along_axis(vec, perm[:, None, :], axis=2)
    return lam, vec, res


def eigen(
    model: Model | _core.CompiledModel,
    speeds: Sequence[float] | FloatArray,
    linearization: Linearization | None = None,
    *,
    track: bool = True,
    solver: Literal["rust", "numpy"] = "rust",
) -> Modes:
    """Eigenvalues and modes of ``model`` at each forward speed [m/s].

    ``solver="rust"`` (default) uses the Rust core's real Schur solver, threaded over the speeds;
    ``"numpy"`` hands the same state matrices to numpy's LAPACK ``geev`` (slower, an independent
    check). Both report unit-norm eigenvectors and the residuals ‖A·v − λ·v‖/‖A‖.
    """
    try:
        v = np.atleast_1d(np.asarray(speeds, dtype=np.float64))
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"speeds must be numbers [m/s]: {exc}") from exc
    if v.ndim != 1 or v.size == 0:
        raise InvalidInputError("speeds must be a non-empty one-dimensional sequence")
    if not np.all(np.isfinite(v)):
        bad = v[~np.isfinite(v)][0]
        raise InvalidInputError(f"speeds: {bad} m/s: every speed must be finite")
    _args.work("speeds", v.size, _args.MAX_SPEEDS, "analyse fewer speeds (a coarser step)")
    m = 2 * len(model.dof_names)
    _args.work(
        f"eigenvector storage of {v.size} speeds x {m}x{m} [bytes]",
        16.0 * v.size * m * m,
        _args.MAX_EIGEN_BYTES,
        "analyse fewer speeds (a coarser step)",
    )
    if isinstance(model, Model):
        model.plausibility()  # impossible values raise; unusual ones are the caller's to ask for
    if solver == "numpy":
        lam, vec, res = _numpy_modes(model, np.ascontiguousarray(v), linearization, track)
    elif solver == "rust":
        lin = (linearization or Linearization()).to_json()
        lam, vec, res = _core.model_modes(_compiled(model), np.ascontiguousarray(v), lin, track)
    else:
        raise InvalidInputError(f"solver must be 'rust' or 'numpy', got {solver!r}")
    return Modes(speeds=v, eigenvalues=lam, eigenvectors=vec, dof_names=tuple(model.dof_names), residuals=res)


@dataclass(frozen=True)
class CriticalSpeed:
    """The linear critical speed and the mode that goes unstable there.

    Attributes:
        speed: critical speed V_c [m/s], located to ``tolerance``.
        tolerance: bracket width of the bisection [m/s].
        eigenvalue: the crossing root at V_c [1/s] (positive imaginary part).
        frequency: its frequency [Hz].
        mode_shape: its displacement shape per DOF, largest entry 1 (complex: amplitude and phase).
        dof_names: the DOF names of ``mode_shape``.
    """

    speed: float
    tolerance: float
    eigenvalue: complex
    frequency: float
    mode_shape: ComplexArray
    dof_names: tuple[str, ...]


def critical_speed(
    model: Model | _core.CompiledModel,
    *,
    v_min: float = 1.0,
    v_max: float = 100.0,
    step: float = 1.0,
    tolerance: float = 0.01,
    linearization: Linearization | None = None,
) -> CriticalSpeed | None:
    """First speed in [v_min, v_max] [m/s] where a root crosses into the right half plane.

    Scans at ``step`` [m/s], then bisects the first stable/unstable bracket to ``tolerance`` [m/s].

    Returns:
        The critical speed and its mode, or ``None`` when the model is stable over the whole range.

    Raises:
        InvalidInputError: bad bounds, or the model is already unstable at ``v_min``.
    """
    lo = _args.positive("v_min", v_min, "m/s")
    hi = _args.positive("v_max", v_max, "m/s")
    if not hi > lo:
        raise InvalidInputError(f"v_max = {hi:g} m/s: must be > v_min = {lo:g} m/s")
    h = _args.positive("step", step, "m/s")
    tol = _args.positive("tolerance", tolerance, "m/s")
    # Speeds near v_max are about 2.2e-16·v_max apart: a finer bracket cannot be bisected.
    resolution = 8 * np.finfo(np.float64).eps * hi
    if tol <= resolution:
        raise InvalidInputError(
            f"tolerance = {tol:g} m/s: below the floating-point resolution of the speeds "
            f"({resolution:.2g} m/s at v_max = {hi:g} m/s)"
        )
    if h <= resolution:
        raise InvalidInputError(f"step = {h:g} m/s: below the floating-point resolution of the speeds")
    _args.work("critical-speed scan speeds", (hi - lo) / h, 1e6, "use a larger step")
    if isinstance(model, Model):
        model.plausibility()  # impossible values raise; unusual ones are the caller's to ask for
    lin = (linearization or Linearization()).to_json()
    found = _core.model_critical_speed(_compiled(model), lin, lo, hi, h, tol)
    if found is None:
        return None
    speed, bracket, (re, im), shape = found
    lam = complex(re, im)
    k = int(np.argmax(np.abs(shape)))
    if abs(shape[k]) > 0.0:
        shape = shape / shape[k]
    return CriticalSpeed(
        speed=speed,
        tolerance=bracket,
        eigenvalue=lam,
        frequency=abs(lam.imag) / (2.0 * np.pi),
        mode_shape=np.asarray(shape, dtype=np.complex128),
        dof_names=tuple(model.dof_names),
    )
