"""Kill a real ``mixwet sweep`` process (SIGINT, SIGTERM, SIGKILL) at a random moment inside its
solve, rerun it, and compare with an uninterrupted run: the store is never corrupt, the output
never half-written, no worker outlives its run, and the resumed table is identical."""

import random

import pytest

from ._harness import load

B = load()
RNG = random.Random()  # a new moment every run; the trial record (in the message) says which


@pytest.fixture(scope="module")
def ref(tmp_path_factory):
    text, seconds = B.reference(tmp_path_factory.mktemp("ref"))
    return text


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM", "SIGKILL"])
def test_kill_inside_the_solve_then_resume_serial(signame, ref, tmp_path):
    k = RNG.randint(1, 150)  # of the sweep's 202 points
    r = B.kill_resume_trial(signame, RNG.uniform(0, 0.1), tmp_path, ref, after_points=k)
    assert not r["finished_before_signal"], r  # else the trial killed nothing
    assert r["ok"], r
    assert r["output_after_kill"] == "absent" and r["points_stored"] >= k and r["points_resumed"] >= k, r
    assert r["rc_killed"] == (-9 if signame == "SIGKILL" else 130), r
    if signame != "SIGKILL":
        assert r["stderr_killed"] == ["error: interrupted"], r


@pytest.mark.slow
@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM", "SIGKILL"])
def test_kill_local_pool_then_resume(signame, ref, tmp_path):
    k = RNG.randint(1, 120)
    r = B.kill_resume_trial(signame, RNG.uniform(0, 0.1), tmp_path, ref, after_points=k,
                            scheduler="local")
    assert not r["finished_before_signal"], r
    assert r["ok"] and r["orphan_workers"] == 0, r


def test_kill_at_a_random_time_then_resume(ref, tmp_path):
    # any moment: start-up, solve or writing the output
    r = B.kill_resume_trial(RNG.choice(list(B.SIGNALS)), RNG.uniform(0.2, 6.0), tmp_path, ref)
    assert r["ok"], r
