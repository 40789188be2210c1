"""Progress of long runs on stderr, for a terminal and for a log.

* stderr is a terminal: one line redrawn in place (at most 5 times a second) with the
  progress in the run's own unit (simulated days for a propagation), the elapsed wall time
  and an ETA; at the end the final line stays on screen.
* stderr is not a terminal (a log file, CI, ``nohup``): one plain line every
  ``log_interval_s`` seconds of wall time (default 5 s), and a final line at the end.

Nothing is printed for runs shorter than ``delay_s`` (default 2 s) of wall time, and nothing
at all when disabled. The interface (``update``, ``set_description``, ``close``, ``n``) is the
part of tqdm's that tetherdyn used.
"""

from __future__ import annotations

import sys
import time

__all__ = ["Progress", "progress_bar", "format_duration", "counted"]


def counted(n: int, noun: str) -> str:
    """``1 chunk``, ``2 chunks``: a count with its noun, for progress and log lines.

    Parameters
    ----------
    n : int
        The count.
    noun : str
        The noun in the singular (its plural adds an ``s``).

    Returns
    -------
    str
        The text.
    """
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def format_duration(seconds: float) -> str:
    """``42 s``, ``3 min 05 s`` or ``1 h 02 min`` for a wall-clock duration.

    Parameters
    ----------
    seconds : float
        Duration (s).

    Returns
    -------
    str
        The text (``"?"`` for NaN or infinity).
    """
    if not seconds == seconds or seconds == float("inf"):
        return "?"
    s = int(round(max(seconds, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class Progress:
    """Progress of one run, written to ``stream`` (default stderr).

    Parameters
    ----------
    total : float
        Amount of work in the caller's unit (e.g. simulated seconds).
    desc : str
        What is running ("propagating", "sweep").
    unit : str
        The shown unit ("days", "points").
    scale : float
        Shown value = scale * internal value (e.g. 1/86400 for seconds -> days).
    initial : float
        Work already done at the start.
    stream : TextIO or None
        Text stream (None: ``sys.stderr``).
    tty : bool | None
        Override the terminal detection (None: ``stream.isatty()``).
    log_interval_s : float
        Wall time between lines when not a terminal (s).
    delay_s : float
        Print nothing before this much wall time (s).
    """

    def __init__(
        self,
        total: float,
        desc: str = "",
        unit: str = "",
        scale: float = 1.0,
        initial: float = 0.0,
        stream=None,
        tty: bool | None = None,
        log_interval_s: float = 5.0,
        delay_s: float = 2.0,
    ):
        self.total, self.desc, self.unit, self.scale = float(total), desc, unit, scale
        self.n = float(initial)
        self._n0 = float(initial)
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)()) if tty is None else tty
        self.interval = 0.2 if self.tty else log_interval_s
        self.delay = delay_s
        self._t0 = time.monotonic()
        self._last = -float("inf")
        self._shown = False
        self._width = 0
        self._closed = False

    def _line(self, final: bool = False) -> str:
        el = time.monotonic() - self._t0
        done, tot = self.n * self.scale, self.total * self.scale
        frac = self.n / self.total if self.total > 0 else 1.0
        rate = (self.n - self._n0) / el if el > 0 else 0.0
        eta = (self.total - self.n) / rate if rate > 0 else float("inf")
        whole = float(tot).is_integer() and float(done).is_integer()
        num = (
            f"{done:.0f} of {tot:.0f} {self.unit}"
            if whole
            else f"{done:.1f} of {tot:.1f} {self.unit}"
        )
        head = f"{self.desc}: " if self.desc else ""
        if final:
            return f"{head}{num} ({100 * frac:.0f} %) in {format_duration(el)}"
        left = format_duration(eta)
        return f"{head}{num} ({100 * frac:.1f} %), {format_duration(el)} elapsed, ETA {left}"

    def _emit(self, final: bool = False) -> None:
        text = self._line(final)
        if self.tty:
            pad = max(0, self._width - len(text))
            self.stream.write("\r" + text + " " * pad + ("\n" if final else ""))
            self._width = len(text)
        else:
            self.stream.write(f"tetherdyn: {text}\n")
        self.stream.flush()
        self._shown = True

    def update(self, x: float = 1.0) -> None:
        """Add ``x`` units of work done; print if the interval has passed.

        Parameters
        ----------
        x : float
            Work done since the last call, in the caller's unit.
        """
        self.n += x
        now = time.monotonic()
        if now - self._t0 >= self.delay and now - self._last >= self.interval:
            self._last = now
            self._emit()

    def set_description(self, desc: str) -> None:
        """Change what the line says is running.

        Parameters
        ----------
        desc : str
            The new description.
        """
        self.desc = desc

    def close(self) -> None:
        """Print the final line (kept on screen) if anything was shown or the run was long."""
        if self._closed:
            return
        self._closed = True
        if self._shown or time.monotonic() - self._t0 >= self.delay:
            self._emit(final=True)


class _Silent:
    """Stand-in with the same interface when progress is off."""

    def __init__(self, initial: float = 0.0):
        self.n = float(initial)

    def update(self, x: float = 1.0) -> None:
        self.n += x

    def set_description(self, desc: str) -> None:
        pass

    def close(self) -> None:
        pass


def progress_bar(
    enabled: bool,
    total: float,
    desc: str = "",
    unit: str = "",
    scale: float = 1.0,
    initial: float = 0.0,
    **options,
):
    """A :class:`Progress` on stderr, or a silent stand-in when ``enabled`` is false.

    Parameters
    ----------
    enabled : bool
        Show progress.
    total : float
        Amount of work in the caller's unit.
    desc : str
        What is running.
    unit : str
        The shown unit.
    scale : float
        Shown value = scale * internal value.
    initial : float
        Work already done.
    **options
        More :class:`Progress` arguments (``stream``, ``tty``, ``log_interval_s``, ``delay_s``).

    Returns
    -------
    Progress or _Silent
        An object with ``update``, ``set_description``, ``close`` and ``n``.
    """
    if not enabled:
        return _Silent(initial)
    return Progress(total, desc=desc, unit=unit, scale=scale, initial=initial, **options)
