"""The help formatter of every subcommand: each option's default shown in its help line."""

from __future__ import annotations

import argparse

__all__ = ["Formatter"]


class Formatter(argparse.ArgumentDefaultsHelpFormatter):
    """Appends ``(default: X)`` to an option's help unless it states its default itself.

    Options whose default is ``None`` or ``False`` (unset, or a flag that is off) say nothing:
    their help describes what happens without them.
    """

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if (
            "default" in text
            or action.default in (None, False, argparse.SUPPRESS)
            or not action.option_strings
        ):
            return text
        return text + " (default: %(default)s)"
