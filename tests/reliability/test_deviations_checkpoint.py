"""Checkpointed deviation runs: interrupted (in-process, or a real `mixwet deviations` process
killed with SIGKILL or SIGINT inside its solve) and resumed, they give the uninterrupted table
exactly; other arguments start a fresh store and say so; --fresh solves everything again."""

import os
import random
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

import mixwet.analysis.deviations as DV
from mixwet.analysis.deviations import run_deviations
from mixwet.errors import MixwetWarning

from ._harness import load

B = load()
# 26 compositions x 2 sides of axisymmetric drops, no measured data: ~50 solves
ARGS = dict(system="methanol-water", concentrations=[i / 25 for i in range(26)], measured=None)


class Stop(KeyboardInterrupt):
    pass


def _count_solves(monkeypatch, stop_after=None):
    real = DV._run_task
    calls = {"n": 0}

    def run(task):
        calls["n"] += 1
        if stop_after is not None and calls["n"] > stop_after:
            raise Stop
        return real(task)

    monkeypatch.setattr(DV, "_run_task", run)
    return calls


@pytest.fixture(scope="module")
def whole():
    return run_deviations(**ARGS).table


@pytest.mark.parametrize("k", [0, 9, 40])
def test_interrupted_run_resumes_to_the_same_table(tmp_path, monkeypatch, whole, k):
    store = tmp_path / "d.sqlite"
    _count_solves(monkeypatch, stop_after=k)
    with pytest.raises(Stop):
        run_deviations(**ARGS, checkpoint=store)
    monkeypatch.undo()
    calls = _count_solves(monkeypatch)
    tab = run_deviations(**ARGS, checkpoint=store).table
    total = calls["n"] + k
    pd.testing.assert_frame_equal(tab, whole, check_exact=True)
    calls["n"] = 0
    pd.testing.assert_frame_equal(run_deviations(**ARGS, checkpoint=store).table, whole, check_exact=True)
    assert calls["n"] == 0 and total >= 50  # nothing solved twice, nothing left out


def test_changed_arguments_and_fresh(tmp_path, monkeypatch):
    store = tmp_path / "d.sqlite"
    run_deviations(**ARGS, checkpoint=store)
    with pytest.warns(MixwetWarning, match=r"changed: gravity\); starting a fresh store"):
        run_deviations(**ARGS, gravity=5.0, checkpoint=store)
    calls = _count_solves(monkeypatch)
    run_deviations(**ARGS, gravity=5.0, checkpoint=store, normalise="max", k=2.0)  # not solve inputs
    assert calls["n"] == 0
    run_deviations(**ARGS, gravity=5.0, checkpoint=store, fresh=True)
    assert calls["n"] >= 50


def _cli(out, extra=()):
    return [sys.executable, "-m", "mixwet", "deviations", "--system", "methanol-water", "--measured",
            "none", "--concentrations", "0:100:4", "--no-figures", "--quiet", "--out", str(out), *extra]


@pytest.mark.parametrize("signame", ["SIGKILL", "SIGINT"])
def test_cli_killed_inside_the_solve_then_resumed(tmp_path, signame):
    ref = tmp_path / "ref"
    r = subprocess.run(_cli(ref), capture_output=True, text=True, env=B._env(), timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "run"
    store = out / "deviations.checkpoint.sqlite"
    p = subprocess.Popen(_cli(out), env=B._env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    k = random.randint(1, 40)
    t_end = time.time() + 120
    while p.poll() is None and B._count_objects(store) < k and time.time() < t_end:
        time.sleep(0.01)
    assert p.poll() is None, "the run ended before the signal: nothing was tested"
    os.kill(p.pid, getattr(signal, signame))
    p.communicate(timeout=120)
    state, n = B.store_state(store, table="objects")
    assert state == "ok" and n >= k, (state, n, k)
    assert not (out / "deviations.csv").exists()
    r = subprocess.run(_cli(out), capture_output=True, text=True, env=B._env(), timeout=300)
    assert r.returncode == 0, r.stderr
    assert (out / "deviations.csv").read_text() == (ref / "deviations.csv").read_text()
