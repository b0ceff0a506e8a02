"""The sweep engine: serial, local processes, threads and a real Dask LocalCluster give the
same results in the same order."""

import math

import pytest

from mixwet.analysis.sweep import iter_map, parallel_map, sweep_points
from mixwet.errors import InputError

ITEMS = list(range(40))
EXPECTED = [math.factorial(i) for i in ITEMS]  # exact integers: any reordering or loss shows


@pytest.mark.parametrize("scheduler", ["serial", "local", "threads"])
def test_local_schedulers_keep_order(scheduler):
    assert parallel_map(math.factorial, ITEMS, scheduler=scheduler, workers=2, chunksize=3) == EXPECTED


def test_dask_local_cluster_same_as_serial():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        # by address, as a user passes --scheduler tcp://...
        out = parallel_map(math.factorial, ITEMS, scheduler=cluster.scheduler_address, chunksize=7)
        assert out == EXPECTED
        with distributed.Client(cluster) as client:  # and with a Client object
            assert parallel_map(math.factorial, ITEMS, scheduler=client) == EXPECTED


def test_empty_and_progress():
    assert parallel_map(abs, [], scheduler="serial") == []
    assert parallel_map(abs, [-1, -2], scheduler="serial", progress=True) == [1, 2]


def test_worker_errors_propagate():
    with pytest.raises(ValueError):
        parallel_map(math.sqrt, [1.0, -1.0], scheduler="threads")


@pytest.mark.parametrize("kw", [dict(scheduler="gpu"), dict(scheduler=3), dict(workers=0),
                                dict(chunksize=1.5)])
def test_bad_options(kw):
    with pytest.raises(InputError):
        parallel_map(abs, [1], **kw)


@pytest.mark.parametrize("scheduler", ["local", "threads"])
@pytest.mark.parametrize("in_flight", [1, 2])
def test_pool_reads_the_next_item_after_the_finished_results(scheduler, in_flight):
    # 2 workers, one item per chunk: the first 2 * in_flight items are read up front; every
    # later one only after the results before it were yielded (what a chained deviations run
    # needs to hand a freed worker a task whose neighbour is solved)
    taken = []

    def items():
        for k in range(8):
            yield k, len(taken)    # the number of results taken when item k was read

    for _, seen in iter_map(abs, items(), 8, scheduler=scheduler, workers=2, chunksize=1,
                            in_flight=in_flight):
        taken.append(seen)
    assert sorted(taken) == [0] * (2 * in_flight) + list(range(1, 9 - 2 * in_flight))


@pytest.mark.parametrize("in_flight", [0, 1.5])
def test_bad_in_flight(in_flight):
    with pytest.raises(InputError, match="in_flight"):
        list(iter_map(abs, [(0, 1)], 1, scheduler="serial", in_flight=in_flight))


def test_grid_order_and_size():
    pts = sweep_points("methanol-ethanol", [0.1, 0.2, 0.3], [293.15, 298.15], [1e-9, 9e-9],
                       ["polycarbonate", "glass"])
    assert len(pts) == 3 * 2 * 2 * 2
    assert [p["x"] for p in pts[:3]] == [0.1, 0.2, 0.3]  # compositions vary fastest
    assert pts[3]["T"] == 298.15 and pts[-1]["substrate"] == "glass"
    with pytest.raises(InputError):
        sweep_points("methanol-ethanol", [0.1, float("nan")], 298.15)
