"""The one validation layer of the Python face: every bad argument raises InvalidInputError.

Every public function converts its arguments here, so that every message has one form: the
argument's name, the value given, its unit and what was expected, e.g.
``y_step = 1e-12 m: gives 2.4e+10 table rows, more than the limit of 1e+06``. The same helpers
serve as ``argparse`` types for the command line (:func:`cli_float` and friends), where the
parser names the option.

Besides finite numbers and ranges, this module bounds the work a request may ask for
(:func:`grid_count`, :func:`work`): a request far beyond sense is refused up front with the
number it would need, before any memory is allocated.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Collection
from typing import SupportsFloat, SupportsIndex

from freightdyn.errors import InvalidInputError

__all__ = [
    "MAX_EIGEN_BYTES",
    "MAX_GEOMETRY_ROWS",
    "MAX_SPEEDS",
    "choice",
    "cli_finite",
    "cli_float",
    "cli_non_negative",
    "cli_positive",
    "cli_positive_int",
    "finite",
    "grid_count",
    "in_range",
    "integer",
    "non_negative",
    "positive",
    "real",
    "work",
]

#: Most rows of one constraint table (as the Rust core's ``geometry::MAX_TABLE_ROWS``).
MAX_GEOMETRY_ROWS = 1_000_000

#: Most speeds of one eigen analysis.
MAX_SPEEDS = 100_000

#: Most memory for the eigenvectors of one eigen analysis [bytes] (a 23-DOF model needs 34 kB
#: per speed: 1 GiB holds about 31 000 speeds).
MAX_EIGEN_BYTES = 2.0**30


def _u(unit: str) -> str:
    return f" {unit}" if unit and unit != "-" else ""


def real(name: str, value: object, unit: str = "") -> float:
    """``value`` as a float; booleans, strings and non-numbers raise :class:`InvalidInputError`."""
    if isinstance(value, (bool, str, bytes)) or not isinstance(value, (SupportsFloat, SupportsIndex)):
        raise InvalidInputError(f"{name} must be a real number{_bracket(unit)}, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError) as exc:
        raise InvalidInputError(f"{name} must be a real number{_bracket(unit)}, got {value!r}") from exc


def _bracket(unit: str) -> str:
    return f" [{unit}]" if unit else ""


def finite(name: str, value: object, unit: str = "") -> float:
    """Like :func:`real`, and NaN or infinity raise too."""
    v = real(name, value, unit)
    if not math.isfinite(v):
        raise InvalidInputError(f"{name} = {v}{_u(unit)}: must be finite")
    return v


def positive(name: str, value: object, unit: str = "") -> float:
    """A finite number > 0."""
    v = finite(name, value, unit)
    if not v > 0:
        raise InvalidInputError(f"{name} = {v:g}{_u(unit)}: must be > 0")
    return v


def non_negative(name: str, value: object, unit: str = "") -> float:
    """A finite number >= 0."""
    v = finite(name, value, unit)
    if not v >= 0:
        raise InvalidInputError(f"{name} = {v:g}{_u(unit)}: must be >= 0")
    return v


def in_range(name: str, value: object, lo: float, hi: float, unit: str = "", *, usual: str = "") -> float:
    """A finite number in [lo, hi]; ``usual`` (e.g. ``"1 to 1.2"``) is quoted in the message."""
    v = finite(name, value, unit)
    if not lo <= v <= hi:
        note = f" (usual {usual}{_u(unit)})" if usual else ""
        raise InvalidInputError(f"{name} = {v:g}{_u(unit)}: must be in [{lo:g}, {hi:g}]{note}")
    return v


def integer(name: str, value: object, lo: int, hi: int) -> int:
    """An integer (not a bool, not a float with a fraction) in [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, SupportsIndex):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise InvalidInputError(f"{name} must be an integer, got {value!r}")
    v = int(value)
    if not lo <= v <= hi:
        raise InvalidInputError(f"{name} = {v}: must be in [{lo}, {hi}]")
    return v


def choice(name: str, value: object, choices: Collection[str]) -> str:
    """One of the strings ``choices``."""
    if not isinstance(value, str) or value not in choices:
        raise InvalidInputError(f"{name} = {value!r}: must be one of {', '.join(map(repr, choices))}")
    return value


def work(what: str, count: float, limit: float, hint: str) -> int:
    """Refuse ``count`` items of work above ``limit`` up front, with the number it would need."""
    if not count <= limit:
        raise InvalidInputError(f"{what}: {count:.3g} needed, more than the limit of {limit:.3g}; {hint}")
    return int(count)


def grid_count(
    lo: tuple[str, object], hi: tuple[str, object], step: tuple[str, object], unit: str, limit: float
) -> int:
    """Number of points of lo, lo + step, … ≤ hi (each a (name, value) pair).

    Refused when a value is not finite, the step not positive or below the numbers'
    resolution, hi < lo, or the count above ``limit`` (with the count it would need).
    Computed in floating point: no overflow and no allocation before the check.
    """
    a, b, s = (finite(n, v, unit) for n, v in (lo, hi, step))
    if not s > 0:
        raise InvalidInputError(f"{step[0]} = {s:g}{_u(unit)}: must be > 0")
    if b < a:
        raise InvalidInputError(f"{hi[0]} = {b:g}{_u(unit)}: must be >= {lo[0]} = {a:g}{_u(unit)}")
    count = (b - a) / s + 1e-9 + 1.0  # float: may be inf for a step of 5e-324
    if not count <= limit + 1:
        raise InvalidInputError(
            f"{step[0]} = {s:g}{_u(unit)}: gives {math.floor(min(count, 1e308)):.3g} points from {a:g} to "
            f"{b:g}{_u(unit)}, more than the limit of {limit:.3g}; use a larger step"
        )
    n = math.floor(count)
    if n > limit:
        raise InvalidInputError(
            f"{step[0]} = {s:g}{_u(unit)}: gives {n:.3g} points from {a:g} to {b:g}{_u(unit)}, "
            f"more than the limit of {limit:.3g}; use a larger step"
        )
    if n > 1 and s <= 4 * 2.220446049250313e-16 * max(abs(a), abs(b)):
        raise InvalidInputError(
            f"{step[0]} = {s:g}{_u(unit)}: below the floating-point resolution of {lo[0]}..{hi[0]}"
        )
    return n


# -- argparse types: the parser reports "argument --x: invalid ... value: 'v'" (usage, status 2) --


def _cli(check: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(check)


def cli_float(text: str) -> float:
    """A number, ``inf`` allowed (where infinity means something, e.g. a flat radius), NaN not."""
    try:
        v = float(text)
    except ValueError:
        raise _cli(f"not a number: {text!r}") from None
    if math.isnan(v):
        raise _cli(f"must be a number, got {text!r}")
    return v


def cli_finite(text: str) -> float:
    """A finite number."""
    v = cli_float(text)
    if not math.isfinite(v):
        raise _cli(f"must be a finite number, got {text!r}")
    return v


def cli_positive(text: str) -> float:
    """A finite number > 0."""
    v = cli_finite(text)
    if not v > 0:
        raise _cli(f"must be > 0, got {text!r}")
    return v


def cli_non_negative(text: str) -> float:
    """A finite number >= 0."""
    v = cli_finite(text)
    if not v >= 0:
        raise _cli(f"must be >= 0, got {text!r}")
    return v


def cli_positive_int(text: str) -> int:
    """An integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise _cli(f"not an integer: {text!r}") from None
    if v < 1:
        raise _cli(f"must be >= 1, got {text!r}")
    return v
