"""The CLI's one error policy: every failure is one line ``tetherdyn: error: ...``.

* exit 2: bad input (:class:`~tetherdyn.core.errors.InputError`, argparse usage errors, malformed
  files, an output path that cannot be written, checked before any computation);
* exit 1: a failure of the computation or of the system (:class:`TetherdynError` other than
  bad input, :class:`OSError` such as a full disk or a permission refused while writing,
  :class:`MemoryError`, and anything unexpected);
* exit 130: interrupted (SIGINT, SIGTERM), after what was computed has been saved.

Never a traceback unless ``--debug`` is given. Warnings raised during a command are held
back and printed after its result, never before an error line (with ``--debug`` they are
printed as they come). A :class:`~tetherdyn.core.errors.NoteWarning` (an assumption made, a
conversion done, a fallback taken) is printed as ``tetherdyn: note: ...`` before the work starts
when there is a :class:`~tetherdyn.core.validation.CostWarning` (a long run ahead, given after
every input check passed, right before the work: it and the notes held so far are printed at
once), else with the result; a failed command prints its error line alone.
Long messages (a huge echoed value) are cut to
:data:`MAX_MESSAGE_CHARS` characters and kept on one line.
"""

from __future__ import annotations

import errno
import sys
import traceback
import warnings
from collections.abc import Callable

from ..core.errors import InputError, TetherdynError

__all__ = ["MAX_MESSAGE_CHARS", "one_line", "run_command"]

#: longest error message printed (characters); the rest is elided
MAX_MESSAGE_CHARS = 400

_INPUT_ERRNOS = {errno.ENOENT, errno.ENOTDIR, errno.EISDIR, errno.ENAMETOOLONG}


def one_line(message: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """``message`` on one line (whitespace runs collapsed), cut to ``limit`` characters.

    Parameters
    ----------
    message : str
        The message.
    limit : int
        Longest text kept (characters).

    Returns
    -------
    str
        The line.
    """
    text = " ".join(str(message).split())
    if len(text) > limit:
        text = text[: limit - 30] + f"... [{len(text) - limit + 30} more characters]"
    return text


def _describe_os_error(exc: OSError) -> str:
    from ..io.atomic import WRITE_FAILURES  # the one table of causes of a failed write

    where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
    if exc.errno in WRITE_FAILURES:
        return f"{WRITE_FAILURES[exc.errno]} ({exc.strerror or exc}){where}"
    return f"{exc.strerror or exc}{where}"


def classify(exc: BaseException) -> tuple[int, str]:
    """Exit code and message for an exception escaping a command handler.

    Parameters
    ----------
    exc : BaseException
        The exception.

    Returns
    -------
    code : int
        2 for bad input (InputError, too deep nesting, a missing file), 1 otherwise.
    message : str
        The text printed after ``tetherdyn: error:``.
    """
    if isinstance(exc, InputError):
        return 2, str(exc)
    if isinstance(exc, RecursionError):
        return 2, "input nested too deeply"
    if isinstance(exc, MemoryError):
        return 1, "out of memory (reduce the grid, the number of samples or the duration)"
    if isinstance(exc, TetherdynError):  # first: an OutputWriteError is an OSError too
        return 1, str(exc)
    if isinstance(exc, OSError):
        code = 2 if exc.errno in _INPUT_ERRNOS else 1
        return code, _describe_os_error(exc)
    if isinstance(exc, (OverflowError, ZeroDivisionError, FloatingPointError)):
        return 1, f"numerical failure ({type(exc).__name__}: {exc})"
    return 1, f"internal error ({type(exc).__name__}: {exc}); run with --debug for a traceback"


def run_command(func: Callable[[], int], debug: bool = False) -> int:
    """Run a command handler under the error policy and return its exit code.

    Cost warnings are printed before the run as notes, other warnings after it; an exception
    becomes one line and its exit code (:func:`classify`), Ctrl-C exit code 130.

    Parameters
    ----------
    func : Callable[[], int]
        The handler, called without arguments.
    debug : bool
        Show tracebacks and warnings as they come.

    Returns
    -------
    int
        The exit code.

    Raises
    ------
    SystemExit
        Passed on (argparse's exits).
    """
    from ..core.errors import NoteWarning
    from ..core.validation import CostWarning

    held: list[str] = []
    notes: list[str] = []  # said before the work starts (the cost note), else with the result
    noted: set[str] = set()

    def say_notes() -> None:
        for text in notes:
            print(f"tetherdyn: note: {text}", file=sys.stderr, flush=True)
        notes.clear()

    def show(message, category, filename, lineno, file=None, line=None):
        text = one_line(f"{category.__name__}: {message}")
        if issubclass(category, NoteWarning):  # an assumption, a fallback, a long run ahead
            note = one_line(str(message))
            if note not in noted:
                noted.add(note)
                notes.append(note)
            if issubclass(category, CostWarning):  # given right before the work: say all now
                say_notes()
        elif text not in held:
            held.append(text)

    code = 0
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            # as Python's own filters: a file left open by an import that a Ctrl-C cut short
            # is no news for the user (tests and --debug still see ResourceWarning)
            if not debug:
                warnings.simplefilter("ignore", ResourceWarning)
                warnings.showwarning = show
            code = int(func() or 0)
    except KeyboardInterrupt:
        print("tetherdyn: interrupted", file=sys.stderr)
        return 130
    except SystemExit:
        raise
    except BaseException as exc:  # noqa: BLE001 - the one place that turns exceptions into exit codes
        from ..core import interrupts

        if interrupts.fired() and interrupts.cli_installed():
            # a consequence of the signal (e.g. an extension module whose import it broke)
            print("tetherdyn: interrupted", file=sys.stderr)
            return 130
        code, msg = classify(exc)
        if debug:
            traceback.print_exc()
        print(f"tetherdyn: error: {one_line(msg)}", file=sys.stderr)
        return code
    say_notes()
    for text in held:
        print(f"tetherdyn: warning: {text}", file=sys.stderr)
    return code
