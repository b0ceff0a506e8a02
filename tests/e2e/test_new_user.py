"""A new user's path, as the README tells it: the published package (a wheel built by
``python -m build``, not an editable checkout) installed into a clean virtual environment,
then the README's main job, one ``props`` and one ``drop`` query, run from a folder that is
not the checkout.

Marked ``newuser`` (it builds the package and installs its dependencies into a fresh venv;
pip's cache and the configured package index are used as any user's would be).
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

pytestmark = [pytest.mark.newuser, pytest.mark.slow]


def _readme_commands():
    text = (REPO / "README.md").read_text()
    block = re.search(r"```(?:bash)?\n(.*?)```", text, re.S).group(1)
    return [ln for ln in block.splitlines() if ln.strip()]


def test_readme_opens_with_two_commands():
    lines = _readme_commands()
    assert len(lines) == 2
    assert "pip install" in lines[0] and "mixwet" in lines[0]
    assert "pip install" in lines[1] and "pytest" in lines[1]


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_wheel_in_fresh_venv_runs_readme_main_job(tmp_path):
    if subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True).returncode:
        pytest.skip("no commit to clone")
    t0 = time.perf_counter()
    clone = tmp_path / "mixwet"
    subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "VIRTUAL_ENV", "MIXWET_"))}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"

    # sdist, then the wheel built from the sdist (so the sdist is complete too)
    r = subprocess.run([sys.executable, "-m", "build", "--outdir", str(tmp_path / "dist"), str(clone)],
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    wheels = list((tmp_path / "dist").glob("mixwet-*.whl"))
    assert len(wheels) == 1 and len(list((tmp_path / "dist").glob("mixwet-*.tar.gz"))) == 1
    t_build = time.perf_counter() - t0

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv)
    work = tmp_path / "work"   # not the checkout: nothing of the repository can help here
    work.mkdir()

    def sh(cmd):
        return subprocess.run(cmd, shell=True, cwd=work, env=env, capture_output=True, text=True,
                              timeout=1200)

    # --no-compile: skip byte-compiling the dependencies at install time (Python compiles what it imports)
    r = sh(f"pip install -q --no-compile {wheels[0]}")
    assert r.returncode == 0, r.stderr[-3000:]
    t_install = time.perf_counter() - t0 - t_build
    assert (venv / "bin" / "mixwet").exists()  # installed into the venv, not elsewhere
    r = sh("python -c 'import mixwet; from mixwet._paths import data_dir; print(mixwet.__file__); print(data_dir())'")
    # the package and its data both come from the venv (the data as package data, mixwet/_data)
    assert [ln.startswith(str(venv)) for ln in r.stdout.split()] == [True, True], r.stdout + r.stderr

    # the README's main job: its first line, past the install step
    install, main_job = _readme_commands()[0].split("&&", 1)
    assert "pip install" in install
    r = sh(main_job.strip())
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stdout.strip(), "main job printed nothing"
    out = work / re.search(r"--out\s+(\S+)", main_job).group(1)
    assert (out / "deviations.csv").exists() and (out / "summary.txt").exists()
    assert list(out.glob("*.png"))

    r = sh("mixwet props --system methanol-ethanol --x 0:1:0.25 --T 298.15 --basis mole "
           "--model ideal --format json")
    assert r.returncode == 0, r.stderr
    recs = json.loads(r.stdout)
    assert len(recs) == 5
    for rec in recs:
        assert rec["basis"] == "mole"
        # pure-component surface tensions of the alcohols are near 0.022 N/m at 25 C
        # (Mulero et al. 2012, shared/reference-data/pure_liquid_surface_tension_reference.csv)
        assert 0.020 < rec["sigma_ideal_N_per_m"] < 0.024

    r = sh("mixwet drop --volume 9uL --surface-tension 0.022 --contact-angle 30 --density 790 "
           "--format json")
    assert r.returncode == 0, r.stderr
    drop = json.loads(r.stdout)
    assert drop["converged"] is True
    # Spherical cap of 9 uL at 30 deg (closed form, V = pi a^3 (2 - 3c + c^3) / (3 s^3)):
    # a = 2.755 mm, d = 5.51 mm. Gravity (Bo ~ 1.5) flattens and widens the drop, by less than 10 %.
    t = math.radians(30.0)
    c, s = math.cos(t), math.sin(t)
    d_cap = 2 * (3 * 9e-9 * s**3 / (math.pi * (2 - 3 * c + c**3))) ** (1 / 3)
    assert d_cap < drop["base_diameter_m"] < 1.1 * d_cap
    assert abs(drop["volume_m3"] - 9e-9) < 1e-15

    # the benchmarks are not in the wheel: one line saying so, exit 2
    r = sh("mixwet bench --quick --out bench")
    assert r.returncode == 2 and "needs a source checkout" in r.stderr and r.stderr.count("\n") == 1, r.stderr
    print(f"build {t_build:.0f} s, install {t_install:.0f} s, total {time.perf_counter() - t0:.0f} s, "
          f"wheel {wheels[0].stat().st_size / 1024:.0f} KiB")
