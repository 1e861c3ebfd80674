"""Lazy access to matplotlib for the plotting functions (optional dependency ``freightdyn[plot]``).

Plot functions call :func:`pyplot` inside the function, so importing freightdyn never imports
matplotlib. The non-interactive Agg backend is selected when no display is available.
"""

from __future__ import annotations

import os
from types import ModuleType

from freightdyn.errors import FreightDynError

__all__ = ["pyplot", "require_matplotlib"]

#: The message when matplotlib is missing.
MISSING = "plotting needs matplotlib: pip install 'freightdyn[plot]'"


def require_matplotlib() -> None:
    """Raise :class:`FreightDynError` naming the extra to install unless matplotlib can be imported.

    Cheap (no import): commands call it before computing so that ``--plot`` fails up front.
    """
    import importlib.util

    if importlib.util.find_spec("matplotlib") is None:
        raise FreightDynError(MISSING)


def pyplot() -> ModuleType:
    """Return ``matplotlib.pyplot``, or raise :class:`FreightDynError` naming the extra to install."""
    try:
        import matplotlib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise FreightDynError(MISSING) from exc
    if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
