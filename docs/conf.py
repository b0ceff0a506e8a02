"""Sphinx configuration of the mixwet docs (built by the suite, tests/docs, warnings as errors).

    python -m sphinx -W -b html docs docs/_build/html

The notebooks are shown as tutorials without re-running them (the suite executes them in
tests/analysis/test_notebooks.py); ``MIXWET_DOCS_EXECUTE=1`` runs them for a site with
their figures. The API pages are generated from ``mixwet.__all__`` on every build.
"""

import os
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))

import mixwet  # noqa: E402

project = "mixwet"
author = "the mixwet developers"
copyright = "2026, the mixwet developers"
release = version = mixwet.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "jupyter_execute"]
html_theme = "alabaster"
html_static_path = []

# API reference: numpydoc renders the docstrings; one page per public name
autosummary_generate = True
autodoc_typehints = "none"          # the numpydoc Parameters sections carry the types and units
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# notebooks: shown as stored, executed only on request (the suite runs them already)
nb_execution_mode = "force" if os.environ.get("MIXWET_DOCS_EXECUTE") else "off"
nb_execution_raise_on_error = True
nb_execution_timeout = 600         # per cell; the grooved notebook took over 120 s on a loaded machine
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# the tutorials are the repository's notebooks/, copied in on each build (not kept in docs/)
_TUT = DOCS / "tutorials"
_TUT.mkdir(exist_ok=True)
for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
    if not (_TUT / nb.name).exists() or (_TUT / nb.name).read_bytes() != nb.read_bytes():
        shutil.copyfile(nb, _TUT / nb.name)

# autosummary's pages are rebuilt each time: a stale page of a removed name would be an orphan
shutil.rmtree(DOCS / "generated", ignore_errors=True)

# the API page, from the curated public API (mixwet._API: name -> defining module)
_LAYERS = [("Properties", "mixwet.properties"), ("Drops: scenes, tiers and results", "mixwet.wetting"),
           ("Scenes from the property layer", "mixwet.scenes"), ("Physics shared by the layers", "mixwet.physics"),
           ("Analysis", "mixwet.analysis"), ("Input and output", "mixwet.io"), ("Errors", "mixwet.errors")]


def _write_api():
    lines = ["API reference", "=============", "",
             "The public API is ``mixwet.__all__``: every name below is importable as ``mixwet.<name>``.",
             "Units are SI unless a docstring says otherwise (contact angles in degrees).", ""]
    names = sorted(mixwet._API.items())
    placed = set()
    for title, prefix in [*_LAYERS, ("Other", "")]:
        mine = [n for n, mod in names if n not in placed and (not prefix or mod == prefix or mod.startswith(prefix + "."))]
        placed.update(mine)
        if not mine:
            continue
        lines += [title, "-" * len(title), "", ".. currentmodule:: mixwet", "", ".. autosummary::",
                  "   :toctree: generated", ""] + [f"   {n}" for n in mine] + [""]
    text = "\n".join(lines)
    path = DOCS / "api.rst"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


_write_api()


def _write_extra_figures():
    # figures of the benchmark report that report.md itself does not show (e.g. a script's own plot)
    report = ROOT / "benchmarks" / "report"
    shown = (report / "report.md").read_text() if (report / "report.md").exists() else ""
    extra = sorted(p.relative_to(report).as_posix() for p in report.rglob("*.png")
                   if p.relative_to(report).as_posix() not in shown)
    lines = [f"![{name}](../benchmarks/report/{name})\n\n`{name}`\n" for name in extra]
    text = ("## Other figures of the report\n\n" + "\n".join(lines)) if extra else ""
    # other reports written beside report.md (e.g. a benchmark script's own Markdown page)
    for md in sorted(p for p in report.glob("*.md") if p.name != "report.md"):
        text += f"\n```{{include}} ../benchmarks/report/{md.name}\n:relative-images:\n```\n"
    path = DOCS / "_benchmark_figures.md"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


_write_extra_figures()


def _write_cli():
    # the command-line reference: each subcommand's own --help, as argparse renders it
    import argparse

    from mixwet.cli import build_parser

    os.environ["COLUMNS"] = "100"   # argparse wraps its help to the terminal width
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    lines = ["# Command line", "", "`mixwet COMMAND --help` prints each of these. Numbers are SI unless a unit "
             "is written (`9uL`, `5.2mm`); bad input is one line on stderr and exit code 2, a solve that "
             "misses its tolerance exit code 1.", "", "```text", parser.format_help().rstrip(), "```", ""]
    for name, p in sub.choices.items():
        lines += [f"## `mixwet {name}`", "", "```text", p.format_help().rstrip(), "```", ""]
    text = "\n".join(lines)
    path = DOCS / "cli.md"
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


_write_cli()
exclude_patterns.append("_benchmark_figures.md")


def _drop_missing_glob(app, docname, source):
    # docs/architecture.md is optional: without it, its glob entry would warn (and -W fail)
    if docname == "index" and not list(DOCS.glob("architecture*.md")):
        source[0] = source[0].replace("\narchitecture*\n", "\n")


def setup(app):
    app.connect("source-read", _drop_missing_glob)
