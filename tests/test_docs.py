"""The docs cannot rot: the API reference builds, physics.md names real functions, and every
CLI command shown in the user guide parses with the real argument parser."""

from __future__ import annotations

import functools
import importlib
import importlib.util
import re
import shlex
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"

#: pages the API reference must contain (relative to its output folder)
KEY_PAGES = [
    "index.html",
    "tetherdyn.html",
    "tetherdyn/workflows/scenario.html",
    "tetherdyn/models/full_propagator.html",
    "tetherdyn/models/trajectory.html",
    "tetherdyn/models/full_model.html",
    "tetherdyn/environment/gravity.html",
    "tetherdyn/tether/loads.html",
    "tetherdyn/tether/properties.html",
    "tetherdyn/core/attitude.html",
    "tetherdyn/core/state.html",
    "tetherdyn/models/precession.html",
    "tetherdyn/models/averaged/closed_forms.html",
    "tetherdyn/models/averaged/engine.html",
    "tetherdyn/models/averaged/propagators.html",
    "tetherdyn/frozen/theory/families.html",
    "tetherdyn/workflows/sweep.html",
    "tetherdyn/io/oem.html",
    "tetherdyn/io/formats.html",
]


def _load_build_api():
    spec = importlib.util.spec_from_file_location("build_api", DOCS / "build_api.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_api_reference_builds(tmp_path):
    pytest.importorskip("pdoc")
    out, mods, failed = _load_build_api().build(tmp_path / "api")
    assert not failed, f"modules that do not import: {failed}"
    missing = [p for p in KEY_PAGES if not (out / p).is_file()]
    assert not missing, f"API pages not generated: {missing}"
    page = (out / "tetherdyn/environment/gravity.html").read_text(encoding="utf-8")
    assert "zonal_acceleration" in page  # docstrings made it in


def _resolve(dotted: str):
    """Import the longest importable module prefix of ``dotted`` and getattr the rest."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ModuleNotFoundError:
            continue
        for name in parts[k:]:
            obj = getattr(obj, name)  # AttributeError: the name does not exist
        return obj
    raise ModuleNotFoundError(dotted)


def physics_names() -> list[str]:
    text = (DOCS / "physics.md").read_text(encoding="utf-8")
    return sorted(set(re.findall(r"`(tetherdyn(?:\.[A-Za-z_]\w*)+)`", text)))


def test_physics_page_names_exist():
    names = physics_names()
    assert len(names) > 50  # the page is the map of the code
    bad = []
    for n in names:
        try:
            _resolve(n)
        except (ImportError, AttributeError) as exc:
            bad.append(f"{n}: {type(exc).__name__}: {exc}")
    assert not bad, "physics.md names that do not exist:\n" + "\n".join(bad)


def guide_commands() -> list[tuple[int, str, bool]]:
    """(line number, command, expected to fail) for every line starting with ``tetherdyn `` inside
    a fenced code block of guide.md. A trailing ``# parse error`` comment marks a command that
    must be rejected by the parser (an example of an error message)."""
    out, fenced = [], False
    for n, line in enumerate((DOCS / "guide.md").read_text(encoding="utf-8").splitlines(), 1):
        s = line.strip()
        if s.startswith("```"):
            fenced = not fenced
            continue
        if fenced and s.startswith("tetherdyn "):
            out.append((n, s, s.endswith("# parse error")))
    return out


def test_guide_commands_parse():
    from tetherdyn.cli import build_parser

    cmds = guide_commands()
    assert len(cmds) >= 20
    seen = set()
    bad = []
    for n, cmd, must_fail in cmds:
        words = shlex.split(cmd, comments=True)[1:]
        try:
            args = build_parser().parse_args(words)
            ok = getattr(args, "func", None) is not None
        except SystemExit:
            ok = False
        if ok == must_fail:
            bad.append(
                f"guide.md:{n}: {cmd}"
                + (" (parsed, but is marked as a parse error)" if must_fail else "")
            )
        if ok:
            seen.add(words[0] + (" " + words[1] if words[0] in ("frozen", "precession") else ""))
    assert not bad, "guide.md commands the CLI rejects:\n" + "\n".join(bad)
    # the guide shows every subcommand the brief asks for
    for c in (
        "propagate",
        "precession rate",
        "precession field",
        "precession period",
        "frozen solve",
        "frozen locus",
        "frozen find",
        "frozen design",
        "frozen lifetime",
        "sweep",
        "explore",
    ):
        assert c in seen, f"guide.md shows no '{c}' command"


def test_architecture_page_names_real_modules():
    """The layer table of docs/architecture.md is the import-linter layers contract of
    pyproject.toml (same packages, same order), every package it names exists, and every module
    of the package sits in one of them (a new module must be placed there)."""
    import tomllib

    text = (DOCS / "architecture.md").read_text(encoding="utf-8")
    rows = [ln for ln in text.splitlines() if re.match(r"\| \d\. ", ln)]
    table = [re.findall(r"`([a-z0-9_/]+)`", row.split(" | ")[1]) for row in rows]
    named = [n for row in table for n in row]
    assert len(named) == len(set(named)), "a module in two layers"
    src = Path(__file__).resolve().parents[1] / "src" / "tetherdyn"
    for name in named:
        target = src / name.rstrip("/") if name.endswith("/") else src / f"{name}.py"
        assert target.exists(), f"docs/architecture.md names {name}, which does not exist"
    contracts = tomllib.loads((DOCS.parent / "pyproject.toml").read_text(encoding="utf-8"))
    (layers,) = [
        c["layers"] for c in contracts["tool"]["importlinter"]["contracts"] if c["type"] == "layers"
    ]
    contract = [sorted(x.strip() for x in layer.split("|")) for layer in layers]
    page = [sorted(n.rstrip("/") for n in row if n != "_version") for row in table]
    assert page == contract, "the page's layers differ from pyproject.toml's layers contract"
    packages = {n.rstrip("/") for n in named if n.endswith("/")}
    root = []
    for py in src.rglob("*.py"):
        rel = py.relative_to(src).with_suffix("").as_posix()
        if "/" not in rel:
            root.append(rel)
        if py.name in ("__init__.py", "__main__.py") or rel.split("/")[0] in packages:
            continue
        assert rel in named, f"{rel} is in no layer of docs/architecture.md"
    assert len(root) <= 8, f"{len(root)} modules at the package root: {sorted(root)}"


def test_every_public_object_has_a_docstring():
    """Every public function and class of every public module has a docstring."""
    import inspect
    import pkgutil

    import tetherdyn

    missing = []
    for info in pkgutil.walk_packages(tetherdyn.__path__, "tetherdyn."):
        if info.name.split(".")[-1].startswith("_"):
            continue
        mod = importlib.import_module(info.name)
        names = getattr(mod, "__all__", None) or [n for n in vars(mod) if not n.startswith("_")]
        for name in names:
            obj = getattr(mod, name, None)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and (
                getattr(obj, "__module__", None) == mod.__name__ and not inspect.getdoc(obj)
            ):
                missing.append(f"{info.name}.{name}")
    assert not missing, f"public objects without a docstring: {missing}"


_FAST_SAMPLE = re.compile(
    r"^tetherdyn (frozen (solve|design)|precession rate)\b(?!.*--(plot|csv|out|map))"
)
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


def guide_samples() -> list[tuple[int, list[str], str]]:
    """(line, commands, shown output) for every ``sh`` block of guide.md that is directly followed
    by a ``text`` or ``json`` block and whose commands are all fast and write no files."""
    text = (DOCS / "guide.md").read_text(encoding="utf-8")
    out = []
    for m in re.finditer(
        r"```sh\n((?:(?!```).)*?)```\n\n```(?:text|json)\n((?:(?!```).)*?)```", text, re.S
    ):
        cmds = [c.strip() for c in m.group(1).splitlines() if c.strip()]
        if cmds and all(_FAST_SAMPLE.match(c) for c in cmds):
            out.append((text[: m.start()].count("\n") + 1, cmds, m.group(2)))
    return out


def _same_output(got: str, shown: str) -> bool:
    """Equal text with every number equal to 9 significant digits (libm may differ below)."""
    if _NUMBER.sub("#", got).split() != _NUMBER.sub("#", shown).split():
        return False
    a, b = _NUMBER.findall(got), _NUMBER.findall(shown)
    return all(abs(float(x) - float(y)) <= 1e-9 * max(1.0, abs(float(y))) for x, y in zip(a, b))


def test_guide_sample_outputs_are_what_the_commands_print(capsys):
    """The guide's sample outputs of the fast commands (frozen solve/design, precession rate) are
    what those commands print today (a changed output format must update the guide)."""
    from tetherdyn.cli import main

    samples = guide_samples()
    assert len(samples) >= 3
    bad = []
    for line, cmds, shown in samples:
        got = []
        for cmd in cmds:
            assert main(shlex.split(cmd)[1:]) == 0, cmd
            got.append(capsys.readouterr().out)
        if not _same_output("".join(got), shown):
            bad.append(f"guide.md:{line}: {cmds}\nshown:\n{shown}\nprinted:\n{''.join(got)}")
    assert not bad, "\n".join(bad)


# --- numpydoc sections (the decision is in docs/decisions.md, "numpydoc docstrings") ---

#: pydoclint codes enforced on every public function, method and class: every argument named in
#: ``Parameters`` with a type, in signature order (101-104, 109, 110); ``Returns`` exactly when
#: something is returned (201, 202); ``Yields`` for generators (402, 403); ``Raises`` naming the
#: exceptions the body raises (501, and 503 read as "every exception raised in the body is
#: named": the section may name more, e.g. the InputError of a validator the function calls,
#: which pydoclint cannot see; 502 is off for the same reason). Not enforced: docstring types
#: equal to the annotation
#: (105, 203: the core's formulas take floats, arrays and heyoka expressions alike and are not
#: annotated) and annotations on every argument (106, 107).
NUMPYDOC_CODES = {101, 102, 103, 104, 109, 110, 201, 202, 402, 403, 501, 503}

#: modules (relative to src/tetherdyn) whose numpydoc sections are not written yet (e.g. merged
#: from a branch older than the rule): NOT checked by the rule above while listed (only a
#: docstring is required there). A new module is written to the rule from the start.
NUMPYDOC_NOT_YET: set[str] = set()  # empty: every module is written to the rule

#: physics modules: each public function also names the equation or source it implements in a
#: ``References`` section (a paper equation, a textbook page, a section of docs/physics.md)
PHYSICS_MODULES = {
    "core/elements.py", "core/attitude.py", "core/frames.py", "core/epochs.py",
    "environment/gravity.py", "environment/bodies.py", "environment/moon_orientation.py",
    "environment/gravity_field.py", "tether/properties.py", "tether/loads.py",
    "models/precession.py",
}  # fmt: skip

SRC = Path(__file__).resolve().parents[1] / "src" / "tetherdyn"


def _public_modules() -> list[str]:
    return sorted(
        rel
        for rel in (p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py"))
        if not any(part.startswith("_") and part != "__init__.py" for part in rel.split("/"))
    )


def _public_defs(tree):
    """(line, node) of the module's public functions and classes and their public methods."""
    import ast

    out = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and not node.name.startswith("_"):
            out.append(node)
            if isinstance(node, ast.ClassDef):
                out += [
                    m
                    for m in node.body
                    if isinstance(m, ast.FunctionDef)
                    and (not m.name.startswith("_") or m.name == "__init__")
                ]
    return {n.lineno: n for n in out}


def _only_extra_raises(violation) -> bool:
    """A DOC503 whose docstring names every exception of the body, and more (allowed)."""
    if violation.code != 503:
        return False
    found = re.findall(r"Raised exceptions in the (docstring|body): \[([^\]]*)\]", violation.msg)
    names = {k: set(re.findall(r"'(\w+)'", v)) for k, v in found}
    return names.get("body", set()) <= names.get("docstring", set())


def test_not_yet_list_names_real_modules():
    assert NUMPYDOC_NOT_YET <= set(_public_modules())
    assert PHYSICS_MODULES <= set(_public_modules())


@pytest.mark.slow
@pytest.mark.parametrize(
    "rel", [m for m in _public_modules() if m not in NUMPYDOC_NOT_YET], ids=str
)
def test_numpydoc_sections(rel):
    """pydoclint (numpy style) on the public objects of one module, the codes above enforced;
    every public method has a docstring too (pydoclint skips those without one)."""
    import ast

    pydoclint_main = pytest.importorskip("pydoclint.main")
    tree = ast.parse((SRC / rel).read_text(encoding="utf-8"))
    defs = _public_defs(tree)
    # pydoclint's file check (it honours a noqa comment naming a DOC code on a docstring's closing line, for
    # an exception raised and caught inside the body)
    violations = pydoclint_main._checkFile(
        SRC / rel, style="numpy", skipCheckingShortDocstrings=False, checkClassAttributes=False
    )
    bad = [
        f"{rel}:{x.line}: {x.fullErrorCode} {x.msg}"
        for x in violations
        if x.code in NUMPYDOC_CODES and x.line in defs and not _only_extra_raises(x)
    ]
    bad += [
        f"{rel}:{ln}: {n.name} has no docstring"
        for ln, n in defs.items()
        if not ast.get_docstring(n) and n.name != "__init__"
    ]
    # "name : text" on one line reads to pydoclint as a name and a type: every parameter also
    # needs its description on the indented lines below (numpydoc's layout)
    from docstring_parser.numpydoc import parse as parse_numpydoc

    for line, node in defs.items():
        for p in parse_numpydoc(ast.get_docstring(node) or "").params:
            if p.args[0] == "param" and not (p.description or "").strip():
                bad.append(f"{rel}:{line}: {node.name}: parameter {p.arg_name} has no description")
    if rel in PHYSICS_MODULES:
        for line, node in defs.items():
            doc = ast.get_docstring(node) or ""
            if (
                node in tree.body
                and isinstance(node, ast.FunctionDef)
                and ("References\n----------" not in doc)
            ):
                bad.append(f"{rel}:{line}: {node.name} has no References section")
    assert not bad, "numpydoc sections missing:\n" + "\n".join(bad)


# --- every reference resolves inside the repository ---

ROOT = DOCS.parent

#: a file outside the repository or a history label; history lives in git and docs/decisions.md
#: (its section headings may name issues), nowhere else
_OUTSIDE_OR_HISTORY = re.compile(r"PHYSICS\.md|/work/[s]hared|[s]hared/paper/|\b[Ii]ssues? #?\d")
#: "docs/physics.md section 5", "sections 5-7", "sections 3 and 4", "§5-7"
_SECTION_CITE = re.compile(
    r"docs/(\w+)\.md,?\s+(?:sections?\s+|§\s*)(\d+(?:\s*(?:,|-|–|and|to)\s*\d+)*)"
)
#: 'docs/frozen.md, "The periodic orbit"': a heading (or a bold lead-in) of that file
_HEADING_CITE = re.compile(r'docs/(\w+)\.md,?\s+"([^"]+)"')
_FILE_CITE = re.compile(r"\bdocs/([\w/-]+\.md)\b")


def _project_text_files() -> list[Path]:
    """The package (less its vendored data), tests, benchmarks, tools, docs (less decisions.md
    and the generated API pages), README and pyproject: what must stand alone."""
    out = [ROOT / "README.md", ROOT / "pyproject.toml", *sorted((ROOT / ".ci").glob("*"))]
    for top, pattern in (
        ("src/tetherdyn", "*"),
        ("tests", "*.py"),
        ("benchmarks", "*.py"),
        ("tools", "*.py"),
        ("docs", "*.md"),
        ("docs", "*.toml"),
    ):
        for p in sorted((ROOT / top).rglob(pattern)):
            rel = p.relative_to(ROOT).as_posix()
            if (
                p.is_file()
                and "__pycache__" not in rel
                and not rel.startswith(("src/tetherdyn/data/", "docs/api/"))
                and rel != "docs/decisions.md"
                and p.suffix != ".pyc"
            ):
                out.append(p)
    return [p for p in out if p.is_file()]


def test_no_file_outside_the_repository_and_no_issue_numbers():
    """No module, example, test, benchmark or doc page cites the project's working notes outside
    the repository or "issue N": code cites docs/physics.md sections and the paper by its
    reference, history is in git and docs/decisions.md."""
    files = _project_text_files()
    assert any(p.name == "closed_forms.py" for p in files) and len(files) > 150
    bad = []
    for p in files:
        text = p.read_text(encoding="utf-8")
        for m in _OUTSIDE_OR_HISTORY.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            bad.append(f"{p.relative_to(ROOT)}:{line}: {m.group(0)!r}")
    assert not bad, "references outside the repository or to issues:\n" + "\n".join(bad)


@functools.cache
def _sections(page: str) -> tuple[set[int], list[str]]:
    """The numbered sections ("## 5. ...") and the heading and bold lead-in texts of a page."""
    text = (DOCS / page).read_text(encoding="utf-8")
    numbers = {int(n) for n in re.findall(r"^#+\s+(\d+)\.", text, re.M)}
    titles = [re.sub(r"^\d+\.\s*", "", h).strip() for h in re.findall(r"^#+\s+(.+)$", text, re.M)]
    titles += re.findall(r"^\s*(?:[-*]\s+)?\*\*(.+?)\*\*", text, re.M)
    return numbers, titles


def _cited_numbers(spec: str) -> set[int]:
    """{5, 6, 7} of "5-7", {3, 4} of "3 and 4"."""
    out: set[int] = set()
    for part in re.split(r"\s*(?:,|and)\s*", spec):
        ends = [int(x) for x in re.split(r"\s*(?:-|–|to)\s*", part)]
        out |= set(range(ends[0], ends[-1] + 1))
    return out


def test_every_docs_citation_names_a_section_that_exists():
    """Every "docs/<page>.md" named in the package, the tests and the docs exists; every
    "docs/<page>.md section N" (or "§N", "sections N-M") names a numbered section of that page,
    and every 'docs/<page>.md, "Heading"' the start of one of its headings or bold lead-ins."""
    files = [p for p in _project_text_files() if p.suffix in (".py", ".md", ".toml")]
    seen = {"file": 0, "section": 0, "heading": 0}
    bad = []
    for p in files:
        text = p.read_text(encoding="utf-8")
        where = p.relative_to(ROOT)
        for m in _FILE_CITE.finditer(text):
            seen["file"] += 1
            if not (DOCS / m.group(1)).is_file():
                bad.append(f"{where}: docs/{m.group(1)} does not exist")
        for m in _SECTION_CITE.finditer(text):
            seen["section"] += 1
            page = f"{m.group(1)}.md"
            if not (DOCS / page).is_file():
                continue  # reported above
            missing = _cited_numbers(m.group(2)) - _sections(page)[0]
            if missing:
                bad.append(f"{where}: {' '.join(m.group(0).split())}: no section {sorted(missing)}")
        for m in _HEADING_CITE.finditer(text):
            seen["heading"] += 1
            page, title = f"{m.group(1)}.md", " ".join(m.group(2).split())
            if (DOCS / page).is_file() and not any(
                " ".join(t.split()).startswith(title) for t in _sections(page)[1]
            ):
                bad.append(f'{where}: docs/{page}, "{title}": no such heading')
    assert seen["section"] > 40 and seen["heading"] > 10, seen  # the checks found the citations
    assert not bad, "citations that lead nowhere:\n" + "\n".join(bad)


def test_every_cited_file_path_exists():
    """Every ``tests/...py``, ``benchmarks/...py``, ``tools/...py``, ``src/tetherdyn/...`` or
    ``tetherdyn/...py`` path named in the docs (decisions.md, the history, apart), the README and
    the package's docstrings and comments is a file of the repository."""
    root = DOCS.parent
    pages = [root / "README.md", *sorted(DOCS.glob("*.md")), *sorted((root / "src").rglob("*.py"))]
    pattern = re.compile(
        r"(?<![\w/.-])((?:tests|benchmarks|tools)/[\w/]+\.py|(?:src/)?tetherdyn/[\w/]+\.(?:py|md|toml))"
    )
    bad = []
    for page in pages:
        if page.name == "decisions.md":
            continue
        for n, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
            for path in pattern.findall(line):
                target = root / path if not path.startswith("tetherdyn/") else root / "src" / path
                if not target.exists():
                    bad.append(f"{page.relative_to(root)}:{n}: {path}")
    assert not bad, "paths that do not exist:\n" + "\n".join(bad)
