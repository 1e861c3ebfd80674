"""The study registry: each named study is a function producing figures, tables and comparisons.

A study is registered with :func:`register` (a name, a title, the report's figure it reproduces
and the function) or, when the analysis it needs is not in the package yet, with
:func:`register_pending` naming the issue that brings it: the report then shows a clearly marked
"not yet available" section instead of a figure. Filling one in later is registering a function
under the same name (:func:`register` replaces the pending entry).

The function takes a :class:`Context` (the configuration, a progress callback and a ``map`` that
runs independent evaluations serially or through a Dask client) and returns a
:class:`StudyResult`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from freightdyn.errors import InvalidInputError
from freightdyn.study.config import StudyConfig
from freightdyn.units import MPH

__all__ = [
    "STUDIES",
    "Comparison",
    "Context",
    "FigureResult",
    "Study",
    "StudyResult",
    "Table",
    "register",
    "register_pending",
    "selected",
]

T = TypeVar("T")
R = TypeVar("R")


@dataclass
class FigureResult:
    """One figure and the data behind it.

    Attributes:
        name: file-name stem, unique within the study (``critical_speeds``).
        title: caption.
        png: the figure as PNG bytes.
        data: the plotted data as named columns of equal length (written as CSV); the column
            names carry their units (``speed_m_s``).
    """

    name: str
    title: str
    png: bytes
    data: dict[str, npt.NDArray[Any]]


@dataclass
class Table:
    """A table of the report: a title, column headings (with units) and rows."""

    title: str
    columns: list[str]
    rows: list[list[Any]]


@dataclass
class Comparison:
    """The report's statement beside our number.

    Attributes:
        figure: the report's figure or section (``Figure 3-1``).
        report: what the report says (quoted or paraphrased, with its page's wording).
        ours: our number(s), with units.
        agrees: whether the direction of effect agrees (``None``: no comparable statement).
        note: the explanation where it disagrees, or what limits the comparison.
    """

    figure: str
    report: str
    ours: str
    agrees: bool | None
    note: str = ""


@dataclass
class StudyResult:
    """What one study produced."""

    figures: list[FigureResult] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    comparisons: list[Comparison] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass
class Context:
    """What a study gets: the configuration, a progress callback, and ``map``.

    Attributes:
        config: the inputs.
        progress: called with one line of progress text (the CLI prints it on stderr).
        client: a ``dask.distributed.Client`` to run :meth:`map` on, or ``None`` (serial).
    """

    config: StudyConfig
    progress: Callable[[str], None] = lambda _line: None
    client: Any = None

    def map(self, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
        """``[fn(x) for x in items]``, through the Dask client when there is one (``fn`` picklable)."""
        if self.client is None or len(items) < 2:
            return [fn(x) for x in items]
        futures = self.client.map(fn, list(items), pure=False)
        return list(self.client.gather(futures))


@dataclass(frozen=True)
class Study:
    """A named study.

    Attributes:
        name: the name ``--only`` takes.
        title: heading in the report.
        figure: the report's figure(s) it reproduces (``Figure 3-1``).
        run: the function, or ``None`` for a study that needs an analysis still to come.
        needs: why it is not available yet (``"limit cycles (issue 17)"``), for pending studies.
        issue: the issue that brings the analysis, for pending studies.
    """

    name: str
    title: str
    figure: str
    run: Callable[[Context], StudyResult] | None
    needs: str = ""
    issue: int | None = None


#: The registry, in report order.
STUDIES: dict[str, Study] = {}


def register(
    name: str, title: str, figure: str
) -> Callable[[Callable[[Context], StudyResult]], Callable[[Context], StudyResult]]:
    """Decorator: register ``fn`` as the study ``name`` (replacing a pending entry of that name)."""

    def deco(fn: Callable[[Context], StudyResult]) -> Callable[[Context], StudyResult]:
        STUDIES[name] = Study(name, title, figure, fn)
        return fn

    return deco


def register_pending(name: str, title: str, figure: str, needs: str, issue: int) -> None:
    """Register a study whose analysis is not in the package yet (a marked section of the report)."""
    if name in STUDIES and STUDIES[name].run is not None:
        return
    STUDIES[name] = Study(name, title, figure, None, needs, issue)


def selected(only: Iterable[str] | None) -> list[Study]:
    """The studies to run: all, or those named in ``only`` (unknown names raise)."""
    if not only:
        return list(STUDIES.values())
    out = []
    for name in only:
        if name not in STUDIES:
            raise InvalidInputError(f"--only {name!r}: no such study; known: {', '.join(STUDIES)}")
        out.append(STUDIES[name])
    return out


def fmt_speed(v: float | None) -> str:
    """A critical speed [m/s] as text with mph: ``26.64 m/s (59.6 mph)``; ``stable`` for None/NaN."""
    if v is None or not math.isfinite(v):
        return "stable in range"
    return f"{v:.2f} m/s ({v / MPH:.1f} mph)"


def column(values: Iterable[float | None]) -> npt.NDArray[np.float64]:
    """Floats with ``None`` as NaN (stable in the range), for figure data."""
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)
