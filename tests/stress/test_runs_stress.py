"""Stress of the run machinery: solve_many, sweeps (any grid, interrupted anywhere, on any
scheduler) and Dask, with hypothesis drawing the cases.

* solve_many gives, row for row and in order, what solve gives each scene.
* A sweep interrupted after any number of points and resumed gives the uninterrupted table.
* serial, threads, local processes and a Dask cluster give the same table.
* The engine returns every item exactly once, whatever the chunking.
* The sweep's store-and-stream path holds a bounded amount of memory: ten times the points
  do not take ten times the memory.
"""

import math
import tempfile
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mixwet
import mixwet.analysis.sweep as SW
from mixwet.analysis.sweep import iter_map, parallel_map, sweep

SET = settings(max_examples=12, deadline=None)
GAMMA, RHO = 0.072, 1000.0   # water-like liquid [N/m], [kg/m^3]


def scene(theta, bond, V):
    g = bond * GAMMA / (RHO * V ** (2.0 / 3.0))
    return mixwet.Scene(volume=V, surface_tension=GAMMA, contact_angle=theta, density=RHO, gravity=g)


def _no_time(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "solve_seconds"}


@SET
@given(st.lists(st.tuples(st.floats(5.0, 175.0), st.floats(0.0, 3.0), st.floats(-12.0, -7.0)),
                min_size=0, max_size=6), st.sampled_from(["cap", "axisym", "auto"]))
def test_solve_many_is_solve_row_by_row(params, method):
    scenes = [scene(t, b, 10.0 ** e) for t, b, e in params]
    df = mixwet.solve_many(scenes, method=method, tol=1e-6)
    assert len(df) == len(scenes)
    for row, sc in zip(df.to_dict("records"), scenes, strict=True):
        one = mixwet.solve(sc, method=method, tol=1e-6).to_dict()
        assert _no_time(row) == {**_no_time(one), "label": sc.label}


def test_solve_many_batch_equals_scalars():
    thetas = np.linspace(10.0, 170.0, 9)
    batch = mixwet.Scene(volume=1e-9, surface_tension=GAMMA, contact_angle=thetas)
    a = mixwet.solve_many([batch], method="cap").drop(columns=["solve_seconds", "label"])
    b = mixwet.solve_many([mixwet.Scene(1e-9, GAMMA, float(t)) for t in thetas], method="cap")
    b = b.drop(columns=["solve_seconds", "label"])
    cols = ["base_diameter_m", "height_m", "energy_J", "contact_angle_deg"]
    # the batch is the vectorised closed form, the scalars one call each: round-off apart
    np.testing.assert_allclose(a[cols].to_numpy(), b[cols].to_numpy(), rtol=1e-13)


@settings(max_examples=25, deadline=None)
@given(n=st.integers(0, 60), cs=st.one_of(st.none(), st.integers(1, 70)),
       kind=st.sampled_from(["serial", "threads"]))
def test_engine_returns_each_item_once(n, cs, kind):
    got = list(iter_map(math.factorial, ((i, i) for i in range(n)), n, scheduler=kind,
                        workers=2, chunksize=cs))
    assert sorted(i for i, _ in got) == list(range(n))
    assert all(r == math.factorial(i) for i, r in got)


# a small cap grid for the sweep properties: 2 substrates x 2 volumes x 2 T x up to 3 x
XS = [0.0, 0.4, 0.9]
KW = dict(method="cap", tol=0.05)


@pytest.fixture(scope="module")
def full():
    return sweep("methanol-water", XS, [293.15, 298.15], [1e-9, 3e-9], ["polycarbonate", "ptfe"],
                 scheduler="serial", **KW)


class Stop(KeyboardInterrupt):
    pass


@SET
@given(data=st.data())
def test_sweep_interrupted_anywhere_resumes_identical(full, data):
    n = len(full)
    stops = data.draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=3))
    store = Path(tempfile.mkdtemp()) / "s.sqlite"
    real = SW._solve_point
    for k in stops:  # several interruptions in a row, each after k more points
        calls = {"n": 0}

        def solve(task, calls=calls, k=k):
            calls["n"] += 1
            if calls["n"] > k:
                raise Stop
            return real(task)

        SW._solve_point = solve
        try:
            sweep("methanol-water", XS, [293.15, 298.15], [1e-9, 3e-9], ["polycarbonate", "ptfe"],
                  scheduler="serial", checkpoint=store, **KW)
        except Stop:
            pass
        finally:
            SW._solve_point = real
    df = sweep("methanol-water", XS, [293.15, 298.15], [1e-9, 3e-9], ["polycarbonate", "ptfe"],
               scheduler="serial", checkpoint=store, **KW)
    cols = [c for c in full.columns if c != "solve_seconds"]
    pd.testing.assert_frame_equal(df[cols], full[cols], check_exact=True)


@pytest.mark.parametrize("scheduler", ["threads", "local"])
def test_sweep_schedulers_identical(full, scheduler, tmp_path):
    df = sweep("methanol-water", XS, [293.15, 298.15], [1e-9, 3e-9], ["polycarbonate", "ptfe"],
               scheduler=scheduler, workers=2, checkpoint=tmp_path / "s.sqlite", **KW)
    cols = [c for c in full.columns if c != "solve_seconds"]
    pd.testing.assert_frame_equal(df[cols], full[cols], check_exact=True)


def test_dask_threads_cluster_sweep_and_errors(full):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as c:
        df = sweep("methanol-water", XS, [293.15, 298.15], [1e-9, 3e-9], ["polycarbonate", "ptfe"],
                   scheduler=c, **KW)
        cols = [k for k in full.columns if k != "solve_seconds"]
        pd.testing.assert_frame_equal(df[cols], full[cols], check_exact=True)
        for chunksize in (1, 3, 50):
            assert parallel_map(math.factorial, range(30), scheduler=c, chunksize=chunksize) == \
                [math.factorial(i) for i in range(30)]
        with pytest.raises(ValueError):  # a task's own error is the task's error, not a lost cluster
            parallel_map(math.sqrt, [1.0, -1.0], scheduler=c)


def _fake_point(task):
    """A row shaped like a real sweep row, at no solving cost (the machinery is measured)."""
    p, o = task
    row = dict(system=p["system"], substrate=p["substrate"], basis=o["basis"], x1=p["x"],
               T_K=p["T"], volume_m3=p["volume"], model=o["model"], eos=o["eos"])
    row.update({f"q{j}_m": p["x"] * j + 0.1 for j in range(20)})
    row.update(tier="cap", reason="requested", converged=True, spreads=False, iterations=3,
               solve_seconds=1e-3, failure="")
    return row


def _peak_cli(n, tmp, monkeypatch) -> float:
    from mixwet.cli import main

    monkeypatch.setattr(SW, "_solve_point", _fake_point)
    tracemalloc.start()
    try:
        rc = main(["sweep", "--system", "methanol-water", "--x", f"0:1:{1 / (n - 1)!r}", "--scheduler",
                   "serial", "--out", str(tmp / f"t{n}.csv"), "--quiet"])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert rc == 0 and sum(1 for _ in open(tmp / f"t{n}.csv")) == n + 1
    return peak / 2**20


def test_memory_of_the_store_and_stream_path_is_bounded(tmp_path, monkeypatch):
    _peak_cli(50, tmp_path, monkeypatch)  # imports and first-call caches before measuring
    small, large = _peak_cli(1000, tmp_path, monkeypatch), _peak_cli(10000, tmp_path, monkeypatch)
    # holding the rows would take ~10x (the 10000 rows of 34 fields are ~30 MiB as dicts);
    # streamed, only a 500-row piece and the grid's axes grow
    print(f"peak MiB: 1000 points {small:.2f}, 10000 points {large:.2f}")
    assert large < 1.5 * small + 1.0, (small, large)
