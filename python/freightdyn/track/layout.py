"""Track layout: tangents, circular curves and clothoid transitions with cant.

Signs: curvature κ [1/m] is positive for a curve to the right (centre on the +y side). Cant h [m]
is the elevation of the outer rail above the inner one over the contact spacing 2b [m] (1.5 m
for standard gauge), h ≥ 0; the cant angle is φ = asin(h/2b). At a speed V [m/s]:

* lateral acceleration in the track plane, uncompensated by cant, towards the outside of the curve:
  a = V²|κ|·cos φ − g·sin φ [m/s²];
* cant deficiency (equilibrium cant minus actual cant): h_d = 2b·V²|κ|/g − h [m], so that
  a ≈ g·h_d/2b for small angles (positive: the vehicle is pushed outwards).

A clothoid transition's curvature and cant vary linearly with distance between the values at the
ends of its neighbours (a tangent at either end of the layout), as in the usual linear cant ramp.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn._args import finite
from freightdyn.errors import InvalidInputError
from freightdyn.units import STANDARD_GRAVITY

__all__ = ["Layout", "Segment"]


@dataclass(frozen=True)
class Segment:
    """One piece of a layout.

    Parameters
    ----------
    kind : str
        ``"tangent"``, ``"curve"`` or ``"transition"`` (clothoid).
    length : float
        Length along the track [m].
    radius : float
        Curve radius [m], signed: positive for a right-hand curve (curves only).
    cant : float
        Cant of a curve [m] (elevation of the outer rail), ≥ 0 (curves only).
    """

    kind: str
    length: float
    radius: float = math.inf
    cant: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("tangent", "curve", "transition"):
            raise InvalidInputError(f"segment kind = {self.kind!r}: expected tangent, curve or transition")
        if not (finite("segment length", self.length) > 0):
            raise InvalidInputError(f"segment length = {self.length} m must be positive")
        if self.kind == "curve":
            r = float(self.radius)
            if math.isnan(r) or r == 0 or math.isinf(r):
                raise InvalidInputError(f"curve radius = {self.radius} m must be finite and non-zero")
            if not (finite("cant", self.cant) >= 0):
                raise InvalidInputError(f"cant = {self.cant} m must be non-negative")
        elif self.cant != 0.0 or not math.isinf(self.radius):
            raise InvalidInputError(
                f"a {self.kind} takes no radius or cant (they follow from its neighbours)"
            )


@dataclass(frozen=True)
class Layout:
    """A sequence of segments from distance 0 [m].

    Parameters
    ----------
    segments : Sequence[Segment]
        The pieces in order.
    contact_spacing : float
        2b, the lateral distance between the rails' contact points [m] (default 1.5).
    """

    segments: Sequence[Segment]
    contact_spacing: float = 1.5

    def __post_init__(self) -> None:
        if not self.segments:
            raise InvalidInputError("a layout needs at least one segment")
        if not (finite("contact_spacing", self.contact_spacing) > 0):
            raise InvalidInputError(f"contact_spacing = {self.contact_spacing} m must be positive")

    @classmethod
    def simple_curve(
        cls,
        *,
        radius: float,
        cant: float,
        transition_length: float,
        curve_length: float,
        tangent_length: float = 100.0,
        contact_spacing: float = 1.5,
    ) -> Layout:
        """Tangent, transition, curve, transition, tangent (lengths [m], radius [m] signed, cant [m])."""
        t, tr = Segment("tangent", tangent_length), Segment("transition", transition_length)
        c = Segment("curve", curve_length, radius=radius, cant=cant)
        return cls((t, tr, c, tr, t), contact_spacing)

    @property
    def length(self) -> float:
        """Total length [m]."""
        return float(sum(s.length for s in self.segments))

    def _ends(self) -> list[tuple[float, float, float, float]]:
        """(κ_start, κ_end, h_start, h_end) per segment."""
        own = [(1.0 / s.radius, s.cant) if s.kind == "curve" else (0.0, 0.0) for s in self.segments]
        out = []
        for i, s in enumerate(self.segments):
            if s.kind != "transition":
                k, h = own[i]
                out.append((k, k, h, h))
                continue
            prev = own[i - 1] if i > 0 else (0.0, 0.0)
            nxt = own[i + 1] if i + 1 < len(self.segments) else (0.0, 0.0)
            out.append((prev[0], nxt[0], prev[1], nxt[1]))
        return out

    def curvature_and_cant(self, distance: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """κ [1/m] and cant h [m] at each distance [m] (0 … length)."""
        x = np.atleast_1d(np.asarray(distance, dtype=np.float64))
        if np.any(~np.isfinite(x)) or np.any(x < 0) or np.any(x > self.length * (1 + 1e-12)):
            raise InvalidInputError(f"distance must lie in 0 .. {self.length} m")
        k = np.zeros_like(x)
        h = np.zeros_like(x)
        start = 0.0
        for s, (k0, k1, h0, h1) in zip(self.segments, self._ends(), strict=True):
            sel = (x >= start) & (x <= start + s.length)
            u = (x[sel] - start) / s.length
            k[sel] = k0 + u * (k1 - k0)
            h[sel] = h0 + u * (h1 - h0)
            start += s.length
        return k, h

    def at(self, distance: ArrayLike, speed: float) -> dict[str, NDArray[np.float64]]:
        """The layout's quantities at each distance [m] and a speed [m/s].

        Returns curvature [1/m], cant [m], cant_angle [rad], cant_deficiency [m] and
        lateral_acceleration [m/s²] (definitions in the module doc).
        """
        v = finite("speed", speed)
        if v < 0:
            raise InvalidInputError(f"speed = {v} m/s must be non-negative")
        k, h = self.curvature_and_cant(distance)
        two_b = float(self.contact_spacing)
        if np.any(h > two_b):
            raise InvalidInputError(f"cant exceeds the contact spacing {two_b} m")
        phi = np.arcsin(h / two_b)
        g = STANDARD_GRAVITY
        return {
            "curvature": k,
            "cant": h,
            "cant_angle": phi,
            "cant_deficiency": two_b * v * v * np.abs(k) / g - h,
            "lateral_acceleration": v * v * np.abs(k) * np.cos(phi) - g * np.sin(phi),
        }
