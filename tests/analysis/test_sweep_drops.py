"""Drop sweeps over compositions x temperatures x volumes x substrates: serial, local processes
and a real Dask LocalCluster give identical tables."""

import numpy as np
import pandas as pd
import pytest

from mixwet import scene_from_mixture, solve
from mixwet.analysis.sweep import sweep
from mixwet.cli import main

ARGS = ("methanol-water", [0.0, 0.1, 0.2], [293.15, 298.15], [1e-9, 9e-9], ["polycarbonate", "ptfe"])


def same(a: pd.DataFrame, b: pd.DataFrame):
    cols = [c for c in a.columns if c != "solve_seconds"]  # wall time differs, nothing else
    pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=True)


@pytest.fixture(scope="module")
def serial():
    return sweep(*ARGS, scheduler="serial")


def test_grid_and_values(serial):
    assert len(serial) == 3 * 2 * 2 * 2 and serial["converged"].all()
    row = serial.iloc[5]  # x = 0.2, T = 298.15, V = 1 nL, polycarbonate
    assert (row.x1, row.T_K, row.volume_m3, row.substrate) == (0.2, 298.15, 1e-9, "polycarbonate")
    direct = solve(scene_from_mixture("methanol-water", 0.2, 298.15, "polycarbonate", 1e-9))
    assert row.base_diameter_m == direct.base_diameter
    assert (serial["basis"] == "mole").all()


def test_local_processes_identical(serial):
    same(sweep(*ARGS, scheduler="local", workers=2), serial)


def test_dask_local_cluster_identical(serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        same(sweep(*ARGS, scheduler=cluster.scheduler_address), serial)


def test_unconverged_point_says_which_and_why(monkeypatch):
    # make the solver fail at one point: the sweep reports it, it does not hide it
    import mixwet.wetting.solve as S
    from mixwet.errors import ConvergenceError

    real = S.solve

    def flaky(scene, method="auto", tol=1e-6, **kw):
        if abs(scene.volume - 9e-9) < 1e-15 and scene.contact_angle < 78:  # x=0.2 (ideal: ~76 deg), not water (81 deg)
            raise ConvergenceError("test-injected failure", 7, 1e-3)
        return real(scene, method=method, tol=tol, **kw)

    monkeypatch.setattr(S, "solve", flaky)
    df = sweep("methanol-water", [0.0, 0.2], 298.15, [1e-9, 9e-9], scheduler="serial")
    bad = df[~df["converged"]]
    assert len(bad) == 1 and bad["x1"].iloc[0] == 0.2 and "test-injected" in bad["failure"].iloc[0]
    assert np.isnan(bad["base_diameter_m"].iloc[0]) and df.attrs["unconverged"] == 1


def test_cli_sweep(tmp_path, capsys):
    out = tmp_path / "sweep.csv"
    rc = main(["sweep", "--system", "methanol-water", "--x", "0:0.2:0.1", "--T", "293.15,298.15",
               "--volume", "1uL,9uL", "--substrate", "polycarbonate", "--scheduler", "serial",
               "--out", str(out), "--quiet"])
    assert rc == 0
    df = pd.read_csv(out)
    assert len(df) == 12 and set(df["volume_m3"]) == {1e-9, 9e-9}
    assert "12 points" in capsys.readouterr().out
