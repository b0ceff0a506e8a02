"""Packaging: the wheel's package list is complete, and a missing or unreadable data file is
an error that names the file (not the user's input)."""

import json
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import mixwet
from mixwet._paths import data_dir, read_data_text
from mixwet.errors import DataFileError, InputError

REPO = Path(__file__).resolve().parents[2]


def test_pyproject_lists_every_package():
    # the data mapping (data/ -> mixwet._data) needs an explicit package list; a subpackage
    # missing from it would be missing from the wheel
    cfg = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = sorted(".".join(p.relative_to(REPO).parent.parts)
                   for p in (REPO / "mixwet").rglob("__init__.py"))
    assert sorted(set(cfg["packages"]) - {"mixwet._data"}) == found
    assert cfg["package-dir"] == {"mixwet._data": "data"}


def test_every_data_file_is_package_data():
    # every file that data/ holds for the package (not the build script) matches a package-data pattern
    import fnmatch

    cfg = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    pats = cfg["package-data"]["mixwet._data"]
    files = [p.relative_to(REPO / "data").as_posix() for p in (REPO / "data").rglob("*")
             if p.is_file() and p.suffix != ".py" and "__pycache__" not in p.parts]
    assert files
    assert [f for f in files if not any(fnmatch.fnmatch(f, pat) for pat in pats)] == []


def test_mixwet_data_overrides(tmp_path, monkeypatch):
    monkeypatch.setenv("MIXWET_DATA", str(tmp_path))
    assert Path(data_dir()) == tmp_path
    with pytest.raises(DataFileError, match="substrates.csv: missing file"):
        read_data_text("substrates.csv")
    monkeypatch.delenv("MIXWET_DATA")
    assert data_dir().joinpath("substrates.csv").is_file()


def test_data_file_error_is_not_an_input_error():
    # callers that reword InputErrors (e.g. "system = ... is invalid") must not catch it
    assert not issubclass(DataFileError, InputError)


def _cli(args, data):
    env = {k: v for k, v in os.environ.items() if k != "MIXWET_DATA"}
    env["MIXWET_DATA"] = str(data)
    env["PYTHONPATH"] = str(Path(mixwet.__file__).parents[1])
    return subprocess.run([sys.executable, "-m", "mixwet", *args], env=env, capture_output=True, text=True)


def test_missing_data_file_names_the_file_not_the_system(tmp_path):
    # the wheel-install bug: with constants.json missing, `props` blamed --system
    r = _cli(["props", "--system", "methanol-ethanol", "--x", "0.5", "--T", "298.15"], tmp_path)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and "constants.json: missing file" in r.stderr, r.stderr
    assert "system" not in r.stderr


def test_unreadable_data_file_names_the_file(tmp_path):
    data = tmp_path / "data"
    shutil.copytree(Path(data_dir()), data, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    text = (data / "constants.json").read_text()
    json.loads(text)
    (data / "constants.json").write_text(text[: len(text) // 2])    # truncated
    (data / "substrates.csv").write_bytes(b"name,source\n\xff\xfe,x\n")   # not UTF-8
    r = _cli(["props", "--system", "methanol-ethanol", "--x", "0.5", "--T", "298.15"], data)
    assert r.returncode == 2 and "constants.json: not valid JSON" in r.stderr, r.stderr
    (data / "constants.json").write_text(text)
    r = _cli(["props", "--system", "methanol-ethanol", "--x", "0.5", "--T", "298.15",
              "--substrate", "ptfe"], data)
    assert r.returncode == 2 and "substrates.csv: unreadable" in r.stderr, r.stderr
