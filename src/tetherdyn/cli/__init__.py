"""Command-line interface: ``tetherdyn SUBCOMMAND ...``.

Each subcommand lives in its own module ``tetherdyn.cli.<name>_cmd`` exposing
``register(subparsers)``; the handler it sets (``func``) returns an exit code.
Every failure prints one line on stderr and exits 2 (bad input) or 1 (computation or
system), never a traceback (:mod:`tetherdyn.cli.errors`; ``--debug`` shows one). Numeric
options are checked (finite, in range) by :mod:`tetherdyn.cli.options`.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys

from .errors import one_line, run_command
from .options import HelpFormatter, checked_type, epoch_type

#: subcommand modules, in the order of ``tetherdyn --help``
SUBCOMMANDS = [
    "propagate",
    "precession",
    "frozen",
    "tether",
    "paper",
    "sweep",
    "montecarlo",
    "covariance",
    "explore",
    "presets",
    "plot",
    "examples",
]


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def add_argument(self, *args, **kwargs):
        # every numeric option: finite and in the range of its unit (tetherdyn.cli.options);
        # every epoch option: on TDB, a Z or UTC epoch converted (tetherdyn.core.epochs)
        if kwargs.get("type") in (float, int):
            action = super().add_argument(*args, **{k: v for k, v in kwargs.items() if k != "type"})
            action.type = checked_type(action.dest, kwargs["type"])
            return action
        action = super().add_argument(*args, **kwargs)
        if kwargs.get("type") is None and (
            action.dest == "epoch" or action.dest.endswith("_epoch")
        ):
            action.type = epoch_type(
                action.option_strings[0] if action.option_strings else action.dest
            )
        return action

    def parse_known_args(self, args=None, namespace=None):
        ns, extra = super().parse_known_args(args, namespace)
        # an empty value is never a choice: `--out ""` was quietly the default name and
        # `--csv ""` no CSV; every option of every command (the subcommands' parsers too)
        for action in self._actions:
            value = getattr(ns, action.dest, None)
            values = value if isinstance(value, list) else [value]
            if action.option_strings and any(isinstance(v, str) and not v.strip() for v in values):
                self.error(
                    f"argument {'/'.join(action.option_strings)}: an empty value: give one, or "
                    "leave the option out for its default"
                )
        return ns, extra

    def error(self, message):  # argparse's own usage errors: exit 2 with one line
        self.exit(2, f"tetherdyn: error: {one_line(message)}\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``tetherdyn`` argument parser with every subcommand of :data:`SUBCOMMANDS`.

    Returns
    -------
    argparse.ArgumentParser
        The parser (a subcommand whose module is absent is left out).

    Raises
    ------
    ModuleNotFoundError
        A subcommand module whose own imports fail.
    """
    parser = _Parser(prog="tetherdyn", description="Rotating tethers around planetary satellites.")
    parser.add_argument(
        "--version",
        action="store_true",
        help="print the versions of tetherdyn, heyoka, NumPy, SciPy, xarray, netCDF4, Dask and Python",
    )
    parser.add_argument(
        "--debug", action="store_true", help="show a traceback on errors and warnings as they come"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in SUBCOMMANDS:
        try:
            mod = importlib.import_module(f"tetherdyn.cli.{name}_cmd")
        except ModuleNotFoundError as exc:
            if exc.name == f"tetherdyn.cli.{name}_cmd":
                continue
            raise
        mod.register(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``tetherdyn`` console script.

    Parameters
    ----------
    argv : list[str] or None
        Arguments; None: ``sys.argv[1:]`` (then the signal handlers stay for the process).

    Returns
    -------
    int
        Exit code: 0, 1 (failure of the computation), 2 (bad input) or 130 (interrupted).
    """
    from ..core import interrupts

    # SIGINT/SIGTERM from the first moment: stop once, then let the outputs be saved. As the
    # program (argv None) later signals are ignored from the return until exit, so a late second
    # Ctrl-C during the interpreter's shutdown cannot kill it; called with argv (tests, scripts)
    # the previous handlers are restored.
    if argv is None:
        interrupts.install()
        code = 130
        try:
            code = _main(argv)
            return code
        finally:  # the interpreter's shutdown (pool clean-up, ...) must not die of a late signal
            for s in interrupts.SIGNALS:
                signal.signal(s, signal.SIG_IGN)
            if interrupts.fired():
                # after a signal, CPython may still end the process by SIGINT (a KeyboardInterrupt
                # seen inside an extension's import marks it "unhandled"): the outputs are saved,
                # so leave with our exit code
                import gc
                import os

                # os._exit skips finalizers: collect first, so that a sweep pool's semaphores
                # are released (else multiprocessing's resource tracker prints a raw warning
                # about "leaked semaphore objects" once this process is gone)
                gc.collect()
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
    with interrupts.installed():
        return _main(argv)


def _main(argv) -> int:
    import warnings

    early: list = []  # warnings of the options' types (an epoch converted): under the policy
    try:
        parser = build_parser()
        with warnings.catch_warnings(record=True) as early:
            warnings.simplefilter("always")
            args = parser.parse_args(argv)
        if args.version:
            # --version stands alone: anything next to it is the usual one-line usage error
            # (argparse's own version action would print and exit before seeing the rest)
            others = [a for a in (sys.argv[1:] if argv is None else argv) if a != "--version"]
            if others:
                parser.error(f"unrecognized arguments next to --version: {' '.join(others)}")
    except SystemExit as exc:  # usage errors (already printed as one line), --help
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:
        print("tetherdyn: interrupted", file=sys.stderr)
        return 130
    if args.version:
        from ..core.provenance import version_text

        print(version_text())
        return 0
    if not getattr(args, "func", None):
        parser.print_help()
        return 2

    def command() -> int:
        for w in early:
            warnings.warn(str(w.message), w.category, stacklevel=1)
        return args.func(args)

    return run_command(command, debug=args.debug)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
