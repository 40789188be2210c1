"""Build the API reference of tetherdyn from its docstrings with pdoc.

    python docs/build_api.py            # -> docs/api/index.html, docs/api/tetherdyn/*.html
    python docs/build_api.py -o DIR     # elsewhere (the tests build into a temporary folder)

Every importable module of the package is passed to pdoc explicitly: the package's
``__all__`` lists only the top-level API, and pdoc would otherwise hide the submodules.
``tetherdyn.__main__`` (which runs the CLI on import) is skipped; a module that fails to
import is reported and skipped, so one broken module does not block the reference.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import warnings
from pathlib import Path

DEFAULT_OUT = Path(__file__).resolve().parent / "api"
SKIP = {"tetherdyn.__main__"}


def module_names() -> tuple[list[str], dict[str, str]]:
    """(importable tetherdyn modules, {module: error} of those that failed to import)."""
    import tetherdyn

    names = ["tetherdyn"] + sorted(
        m.name
        for m in pkgutil.walk_packages(tetherdyn.__path__, "tetherdyn.")
        if m.name not in SKIP
    )
    ok, failed = [], {}
    for name in names:
        try:
            importlib.import_module(name)
        except Exception as exc:  # noqa: BLE001 - report any import failure and go on
            failed[name] = f"{type(exc).__name__}: {exc}"
        else:
            ok.append(name)
    return ok, failed


def build(out_dir: Path | str = DEFAULT_OUT) -> tuple[Path, list[str], dict[str, str]]:
    """Write the HTML reference into ``out_dir``; returns (out_dir, modules, failed imports)."""
    import pdoc
    import pdoc.render

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    mods, failed = module_names()
    pdoc.render.configure(
        docformat="numpy",
        show_source=True,
        footer_text="tetherdyn API reference (generated from docstrings by docs/build_api.py)",
    )
    with warnings.catch_warnings():
        # packages without __all__ (tetherdyn.cli) make pdoc add their submodules itself;
        # listing them as well is harmless and only warns
        warnings.filterwarnings("ignore", message="The module specification", category=UserWarning)
        pdoc.pdoc(*mods, output_directory=out)
    return out, mods, failed


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "-o", "--out", default=str(DEFAULT_OUT), help=f"output folder (default {DEFAULT_OUT})"
    )
    args = ap.parse_args(argv)
    out, mods, failed = build(args.out)
    for name, err in failed.items():
        print(f"build_api: skipped {name} (import failed: {err})", file=sys.stderr)
    print(f"build_api: {len(mods)} modules -> {out / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
