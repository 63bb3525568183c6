"""Exceptions that glidelib raises, with messages meant for the person at the keyboard.

Every error that glidelib raises on purpose derives from :class:`GlidelibError`,
and those that complain about an argument also derive from :class:`ValueError`,
so ``except ValueError`` keeps working in user code.
"""

from __future__ import annotations

__all__ = [
    "GlidelibError",
    "DataFileError",
    "OutOfRangeError",
    "NoEquilibriumError",
    "UnknownGliderError",
]


class GlidelibError(Exception):
    """Base class of every error raised on purpose by glidelib."""


class DataFileError(GlidelibError, FileNotFoundError):
    """A reference data file is missing, unreadable or has the wrong content.

    The message names the file, the folder that was searched and the remedy.
    """


class OutOfRangeError(GlidelibError, ValueError):
    """An angle of attack (or a pitch) lies outside the range where the
    lift and drag curves are backed by data."""


class NoEquilibriumError(GlidelibError, ValueError):
    """No equilibrium glide exists in the valid range of angles of attack."""


class UnknownGliderError(GlidelibError, KeyError, ValueError):
    """A glider name that is not in the catalogue."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""
