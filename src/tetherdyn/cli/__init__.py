"""Command-line interface: ``tetherdyn SUBCOMMAND ...``.

Each subcommand lives in its own module ``tetherdyn.cli.<name>_cmd`` exposing
``register(subparsers)``; the handler it sets (``func``) returns an exit code.
Errors of the user's making (:class:`tetherdyn.errors.InputError`) print one
line on stderr and exit with code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import InputError

#: subcommand modules, in the order of ``tetherdyn --help``
SUBCOMMANDS = ["propagate", "precession", "frozen", "paper", "sweep", "explore", "presets", "plot"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's own usage errors: exit 2 with one line
        self.exit(2, f"tetherdyn: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="tetherdyn", description="Rotating tethers around planetary satellites.")
    parser.add_argument("--version", action="version", version=f"tetherdyn {__version__}")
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


def _sigterm_as_interrupt() -> None:
    """Treat SIGTERM like Ctrl-C, so long runs save what they computed."""
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        pass


def main(argv=None) -> int:
    _sigterm_as_interrupt()
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"tetherdyn: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tetherdyn: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
