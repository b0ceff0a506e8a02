"""Checkpointed deviation runs: interrupted (in-process, or a real `mixwet deviations` process
killed with SIGKILL or SIGINT inside its solve) and resumed, they give the uninterrupted table
exactly; other arguments start a fresh store and say so; --fresh solves everything again."""

import random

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


@pytest.mark.parametrize("signame", ["SIGKILL", "SIGINT", "SIGTERM"])
def test_cli_killed_inside_the_solve_then_resumed(tmp_path, signame):
    r = B.deviations_trial(signame, random.randint(1, 40), tmp_path, B.deviations_reference(tmp_path))
    assert r["ok"], r
