"""Error types. :class:`InputError` is what the CLI turns into a one-line message and exit code 2."""

from __future__ import annotations


class TetherdynError(Exception):
    """Base class of tetherdyn's own errors."""


class InputError(TetherdynError, ValueError):
    """Invalid user input: elements, masses, scenario keys, presets, ..."""


class NoteWarning(UserWarning):
    """Something the user should know before the work starts (the CLI prints it at once as
    ``tetherdyn: note: ...``): an assumption made, a conversion done, a fallback taken."""
