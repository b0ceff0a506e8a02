"""The Sphinx site in docs/ builds with warnings as errors, and it holds what it promises: a
page per public name, every notebook as a tutorial, a page per tier and the benchmark report
with its figures."""

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import mixwet

REPO = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs")
    env = {k: v for k, v in os.environ.items() if k != "MIXWET_DOCS_EXECUTE"}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-E", "-q", "-b", "html",
                        "-d", str(out / "doctrees"), str(REPO / "docs"), str(out / "html")],
                       env=env, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (r.stdout + r.stderr)[-5000:]
    print(f"docs built in {time.perf_counter() - t:.1f} s")
    return out / "html"


def test_every_public_name_has_a_page(site):
    missing = [n for n in mixwet.__all__ if n != "__version__" and not (site / "generated" / f"mixwet.{n}.html").exists()]
    assert missing == []
    page = (site / "generated" / "mixwet.solve.html").read_text()
    assert "Parameters" in page and "Returns" in page   # numpydoc sections rendered


def test_notebooks_are_tutorials(site):
    names = sorted(p.stem for p in (REPO / "notebooks").glob("*.ipynb"))
    assert names and all((site / "tutorials" / f"{n}.html").exists() for n in names)


def test_cli_page_has_every_command(site):
    from mixwet.cli import SUBCOMMANDS

    page = (site / "cli.html").read_text()
    assert all(f"mixwet {name.replace('_', '-')}" in page for name in SUBCOMMANDS)


def test_methods_and_benchmark_pages(site):
    for tier in ("properties", "drops", "cap", "axisym", "mesh", "deviations"):
        assert (site / "methods" / f"{tier}.html").exists(), tier
    bench = (site / "benchmarks.html").read_text()
    assert "mixwet benchmark report" in bench
    # every figure of the committed report is on the page
    figs = sorted(p.name for p in (REPO / "benchmarks" / "report").rglob("*.png"))
    assert figs and all(f"_images/{name}" in bench for name in figs)
