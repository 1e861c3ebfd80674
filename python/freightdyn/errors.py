"""The freightdyn exception tree.

Every error that freightdyn raises on purpose derives from :class:`FreightDynError`. Errors from the
Rust core arrive as the subclass matching their kind (the mapping is in
``crates/freightdyn-py/src/errors.rs``, the only place where Rust errors become Python ones)::

    FreightDynError
    ├── InvalidInputError      (also a ValueError)   bad argument: NaN, out of domain, wrong shape
    ├── InvalidProfileError    (also a ValueError)   malformed wheel or rail profile
    ├── InvalidModelError      (also a ValueError)   inconsistent vehicle model description
    ├── ContactNotFoundError   (also a RuntimeError) no wheel/rail contact for the configuration
    ├── ConvergenceError       (also a RuntimeError) an iteration missed its tolerance
    ├── CancelledError                               a long run was interrupted; partial results kept
    └── InternalError          (also a RuntimeError) a bug in freightdyn (a caught Rust panic)

Warnings: :class:`PlausibilityWarning` (a ``UserWarning``) for a value outside its usual range
(the message names the quantity, value, unit and the usual range).
"""

from __future__ import annotations

__all__ = [
    "CancelledError",
    "ContactNotFoundError",
    "ConvergenceError",
    "FreightDynError",
    "InternalError",
    "InvalidInputError",
    "InvalidModelError",
    "InvalidProfileError",
    "PlausibilityWarning",
]


class FreightDynError(Exception):
    """Base class of every error freightdyn raises on purpose."""


class InvalidInputError(FreightDynError, ValueError):
    """An argument is outside its physical or numerical domain."""


class InvalidProfileError(FreightDynError, ValueError):
    """A wheel or rail profile cannot be read or used; the message names the point or line."""


class InvalidModelError(FreightDynError, ValueError):
    """A vehicle model description is inconsistent."""


class ContactNotFoundError(FreightDynError, RuntimeError):
    """No wheel/rail contact exists for the requested configuration."""


class ConvergenceError(FreightDynError, RuntimeError):
    """An iterative solver did not reach its tolerance; the message gives the residual.

    Attributes:
        partial: what was found before the failure, when the computation keeps it (the limit-cycle
            branch up to the failing point); ``None`` otherwise.
    """

    partial: object = None


class CancelledError(FreightDynError):
    """A long computation was cancelled (Ctrl-C); the results completed so far are kept.

    Attributes:
        partial: what the run had finished, in the form the function returns normally (for
            example the dict of arrays of a friction simulation, up to the last completed step);
            ``None`` when nothing is kept. The interrupt is the exception's ``__cause__``.
    """

    partial: object = None


class InternalError(FreightDynError, RuntimeError):
    """A bug inside freightdyn (a Rust panic caught at the boundary). Please report it."""


class PlausibilityWarning(UserWarning):
    """A value is possible but outside its usual range (a unit mistake?).

    The message names the quantity, its value and unit and the usual range.
    """
