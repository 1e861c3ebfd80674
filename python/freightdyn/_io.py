"""Output files that are either complete or absent: atomic writes (temp file + rename).

A result file is written to a temporary file in the same folder and renamed over the target
only when it is complete, so an interrupted or failed run (Ctrl-C, a full disk, an error half
way) never leaves a truncated file behind. :func:`check_output` checks an output path before
the computation starts, so that a missing folder or an unknown plot format is reported up front
rather than after minutes of work.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from os import PathLike
from pathlib import Path
from typing import IO

from freightdyn.errors import InvalidInputError

__all__ = ["PLOT_FORMATS", "atomic_path", "atomic_write", "check_output"]

#: Image formats matplotlib writes (by file extension).
PLOT_FORMATS = (
    "eps",
    "jpeg",
    "jpg",
    "pdf",
    "pgf",
    "png",
    "ps",
    "raw",
    "rgba",
    "svg",
    "svgz",
    "tif",
    "tiff",
    "webp",
)


def check_output(name: str, path: str | PathLike[str], *, plot: bool = False) -> Path:
    """Check before a computation that ``path`` can be written.

    Its folder must exist and be a folder, the path must not be a folder, and (``plot``) its
    extension must be an image format. ``name`` is the argument (``"--out"``) for the message.
    """
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise InvalidInputError(f"{name} = '{p}': is a folder, a file name is needed")
    if not folder.is_dir():
        raise InvalidInputError(f"{name} = '{p}': the folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK):
        raise InvalidInputError(f"{name} = '{p}': the folder '{folder}' is not writable")
    if plot:
        ext = p.suffix.lower().lstrip(".")
        if ext not in PLOT_FORMATS:
            raise InvalidInputError(
                f"{name} = '{p}': unknown image format '.{ext}'; use one of {', '.join(PLOT_FORMATS)}"
            )
    return p


@contextlib.contextmanager
def atomic_path(path: str | PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same extension) to write to.

    It is renamed over ``path`` when the block ends normally and removed when it raises (also
    on Ctrl-C).
    """
    target = Path(path)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=f".partial{target.suffix}", dir=target.parent
    )
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_write(path: str | PathLike[str], *, newline: str | None = None) -> Iterator[IO[str]]:
    """Open ``path`` for writing text (UTF-8) atomically.

    The file appears complete when the block ends normally and not at all when it raises.
    """
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline=newline) as fh:
        yield fh
        fh.flush()
        os.fsync(fh.fileno())
