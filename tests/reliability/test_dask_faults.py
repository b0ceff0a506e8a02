"""Dask faults: a worker killed mid-sweep (the sweep completes with the serial run's table) and
a scheduler that goes away (a one-line ClusterError, the checkpoint keeps what was done, a
rerun completes the identical table)."""

import socket
import subprocess
import sys

import numpy as np
import pytest

from mixwet.analysis.sweep import sweep
from mixwet.errors import ClusterError

from ._harness import load

pytest.importorskip("dask.distributed")
B = load()


@pytest.fixture(scope="module")
def serial():
    a = dict(B.DASK_ARGS)
    return sweep(a.pop("system"), np.array(a.pop("x")), a.pop("T"), a.pop("volume"),
                 a.pop("substrate"), scheduler="serial", **a)


def test_worker_killed_mid_sweep_completes_identical(tmp_path, serial):
    r = B.worker_loss_trial(tmp_path, serial, kill_after=10)
    assert r["worker_killed"] and r["points"] == 120, r
    assert r["identical"], r


def test_killed_worker_given_up_by_dask_is_resubmitted(tmp_path, serial):
    # Dask allowed no failure: the killed worker's tasks come back as KilledWorker, and the
    # sweep resubmits them itself
    r = B.worker_loss_trial(tmp_path, serial, kill_after=10, allowed_failures=0)
    assert r["worker_killed"] and r["identical"], r


def test_scheduler_lost_is_one_line_and_keeps_the_points(tmp_path):
    ref, _ = B.reference(tmp_path)
    r = B.scheduler_loss_trial(tmp_path, ref, kill_after=5)
    assert r["rc"] == 2 and len(r["stderr"]) == 1, r
    assert r["stderr"][0].startswith("error: lost the Dask scheduler at tcp://127.0.0.1:"), r
    assert r["store_integrity"] == "ok" and r["points_kept"] >= 5, r
    assert r["identical_after_resume"], r


def test_unreachable_scheduler_is_a_cluster_error(tmp_path):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    with pytest.raises(ClusterError, match=f"cannot reach the Dask scheduler at tcp://127.0.0.1:{port}"):
        sweep("methanol-water", [0.1], 298.15, scheduler=f"tcp://127.0.0.1:{port}", method="cap")
    r = subprocess.run([sys.executable, "-m", "mixwet", "sweep", "--system", "methanol-water", "--x",
                        "0.1", "--scheduler", f"tcp://127.0.0.1:{port}", "--out",
                        str(tmp_path / "t.csv"), "--quiet"], capture_output=True, text=True,
                       env=B._env(), timeout=120)
    err = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(err) == 1 and "cannot reach the Dask scheduler" in err[0], r.stderr
