"""Sweeps over compositions x temperatures x volumes x substrates, run serially, in parallel on
this machine (the default) or on a Dask cluster (``dask.distributed``) given its address.

The three ways give identical results (same rows, same order, same numbers apart from the
``solve_seconds`` timing column): the points are cut into chunks, every chunk is solved by the
same function, and the results are put back in grid order.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from .._validate import choice, finite_array, in_range
from ..errors import ClusterError, ConvergenceError, InputError, MixwetError

__all__ = ["parallel_map", "iter_map", "sweep", "sweep_points", "sweep_store"]

_LOCAL = ("local", "processes")
SERIAL = ("serial", "none")   # the scheduler names that run in this process
MAX_CHUNK = 32          # points per task at most: what a killed run can lose per worker
DASK_RETRIES = 3        # resubmissions of a task whose workers kept dying


def parallel_map(fn: Callable[[Any], Any], items: Sequence, *, scheduler: Any = "local",
                 workers: int | None = None, chunksize: int | None = None,
                 progress: bool = False, desc: str = "sweep") -> list:
    """``[fn(item) for item in items]``, in order, serially, locally in parallel or on Dask.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one item.
    items : sequence
        The work items (picklable).
    scheduler : str or dask.distributed.Client
        ``"local"`` (default): a process pool on this machine; ``"serial"``: in this
        process; ``"threads"``: a thread pool; an address ``"tcp://host:port"`` (or any
        string with ``://``) or a ``dask.distributed.Client``: that Dask cluster.
    workers : int, optional
        Local workers, >= 1 (default: the number of CPUs, at most the number of chunks).
    chunksize : int, optional
        Items per task, >= 1 (default: about four tasks per worker, at most ``MAX_CHUNK``).
    progress : bool
        Show a tqdm progress bar on stderr.
    desc : str
        Label of the progress bar.

    Returns
    -------
    list
        ``fn(item)`` for every item, in the order of ``items``.

    Examples
    --------
    >>> parallel_map(abs, [-1, 2, -3], scheduler="serial")
    [1, 2, 3]
    """
    items = list(items)
    out: list = [None] * len(items)
    for i, r in iter_map(fn, enumerate(items), len(items), scheduler=scheduler, workers=workers,
                         chunksize=chunksize, progress=progress, desc=desc):
        out[i] = r
    return out


def iter_map(fn: Callable[[Any], Any], indexed: Iterable[tuple[int, Any]], n: int, *,
             scheduler: Any = "local", workers: int | None = None, chunksize: int | None = None,
             progress: bool = False, desc: str = "sweep", done: int = 0,
             in_flight: int = 2) -> Iterator[tuple[int, Any]]:
    """Yield ``(i, fn(item))`` for the pairs ``(i, item)`` of ``indexed`` as each completes
    (in any order), with at most a few tasks per worker in flight, so that neither the work
    items nor the results pile up in memory.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one item.
    indexed : iterable of (int, item)
        The work, numbered; read lazily.
    n : int
        How many pairs ``indexed`` holds (sizes the chunks and the progress bar).
    scheduler, workers, chunksize, progress, desc
        As in :func:`parallel_map`.
    done : int
        Items finished before (a resumed run): where the progress bar starts.
    in_flight : int
        Chunks per local worker submitted ahead (default 2). A chunk is submitted only
        after the results before it were yielded, so with 1 the item read next is read
        after every other finished result was taken (for work that starts from its
        neighbours' results).

    Raises
    ------
    ClusterError
        The Dask scheduler cannot be reached or went away, a task's workers kept dying
        (more than ``DASK_RETRIES`` resubmissions), or a local worker process died.

    Examples
    --------
    >>> sorted(iter_map(abs, enumerate([-1, 2, -3]), 3, scheduler="serial"))
    [(0, 1), (1, 2), (2, 3)]
    """
    if workers is not None and (int(workers) != workers or workers < 1):
        raise InputError("workers", workers, "an integer >= 1")
    if chunksize is not None and (int(chunksize) != chunksize or chunksize < 1):
        raise InputError("chunksize", chunksize, "an integer >= 1")
    if int(in_flight) != in_flight or in_flight < 1:
        raise InputError("in_flight", in_flight, "an integer >= 1")
    kind = _kind(scheduler)
    return _iter_map(fn, indexed, int(n), kind, scheduler, workers, chunksize, progress, desc, done,
                     int(in_flight))


def _iter_map(fn, indexed, n, kind, scheduler, workers, chunksize, progress, desc, done,
              in_flight=2):
    if n <= 0:
        return
    nw = int(workers or os.cpu_count() or 1)
    cs = int(chunksize or max(1, min(MAX_CHUNK, math.ceil(n / (4 * nw)))))
    chunks = _chunks(indexed, 1 if kind == "serial" else cs)
    bar = _bar(n + done, progress, desc, done)
    try:
        if kind == "serial":
            for c in chunks:
                for i, item in c:
                    yield i, fn(item)
                    bar.update(1)
        elif kind in ("local", "threads"):
            yield from _pool_map(fn, chunks, kind, min(nw, math.ceil(n / cs)), bar, in_flight)
        else:
            yield from _dask_map(fn, chunks, scheduler, bar)
    finally:
        bar.close()


def _chunks(indexed, cs):
    it = iter(indexed)
    while True:
        c = list(itertools.islice(it, cs))
        if not c:
            return
        yield c


def _kind(scheduler) -> str:
    if scheduler is None:
        return "local"
    if isinstance(scheduler, str):
        s = scheduler.lower()
        if s in _LOCAL:
            return "local"
        if s in SERIAL:
            return "serial"
        if s == "threads":
            return "threads"
        if "://" in s:
            return "dask"
        raise InputError("scheduler", scheduler, "'local', 'serial', 'threads', a Dask scheduler "
                         "address such as 'tcp://127.0.0.1:8786', or a dask.distributed.Client")
    if type(scheduler).__name__ == "Client" and hasattr(scheduler, "map"):
        return "dask"
    raise InputError("scheduler", scheduler, "'local', 'serial', 'threads', a Dask scheduler "
                     "address or a dask.distributed.Client")


def _pool_map(fn, chunks, kind, nw, bar, in_flight=2):
    """Process (or thread) pool, at most ``in_flight`` chunks per worker in flight; a finished
    chunk's results are yielded before the next chunk is read. On the way out (an
    error, Ctrl-C, SIGTERM turned into KeyboardInterrupt, or the consumer stopping) the queued
    chunks are cancelled and the worker processes ended at once, not waited for."""
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    if kind == "local":
        pool = ProcessPoolExecutor(max_workers=nw, initializer=_worker_init, initargs=(os.getpid(),))
    else:
        pool = ThreadPoolExecutor(max_workers=nw)
    pending: dict = {}
    finished = False
    try:
        for c in itertools.islice(chunks, in_flight * nw):
            pending[pool.submit(_run_chunk, fn, c)] = len(c)
        while pending:
            ready, _ = wait(pending, return_when=FIRST_COMPLETED)
            for f in ready:
                size = pending.pop(f)
                try:
                    res = f.result()
                except BrokenProcessPool:
                    raise ClusterError("a local worker process died (killed, or out of memory); "
                                       "rerun to resume from the checkpoint") from None
                yield from res
                bar.update(size)
                for c in itertools.islice(chunks, 1):
                    pending[pool.submit(_run_chunk, fn, c)] = len(c)
        finished = True
    finally:
        if finished:
            pool.shutdown(wait=True)
        else:
            pool.shutdown(wait=False, cancel_futures=True)
            for p in list((getattr(pool, "_processes", None) or {}).values()):
                p.terminate()


def _worker_init(parent: int) -> None:
    """In a local worker process: leave Ctrl-C to the parent (which ends the pool), and exit
    when the parent is gone (killed with SIGKILL), instead of lingering as an orphan."""
    import signal
    import threading
    import time

    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _dask_map(fn, chunks, scheduler, bar):
    """Dask: chunks as tasks, a few per worker thread in flight. A task whose worker died is
    rescheduled by Dask; one that exhausts Dask's own retries (KilledWorker) is resubmitted up
    to ``DASK_RETRIES`` times. A scheduler that cannot be reached or goes away raises
    ClusterError."""
    try:
        from dask.distributed import Client, as_completed
        from distributed.scheduler import KilledWorker
    except ImportError:  # pragma: no cover - dask is in the parallel extra
        raise InputError("scheduler", scheduler, "a Dask address needs dask[distributed] "
                         "installed (pip install 'mixwet[parallel]')") from None
    own = isinstance(scheduler, str)
    if own:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as e:
            raise ClusterError(f"cannot reach the Dask scheduler at {scheduler} ({_why(e)})") from None
    else:
        client = scheduler
    address = getattr(client.scheduler, "address", scheduler)
    try:
        try:
            window = max(4, 2 * sum(client.nthreads().values()))
        except (OSError, TimeoutError) as e:
            raise ClusterError(f"lost the Dask scheduler at {address} ({_why(e)})") from None
        ac = as_completed()
        work: dict = {}

        def submit(c, tries=0):
            f = client.submit(_run_chunk, fn, c, pure=False)
            work[f.key] = (c, tries)
            ac.add(f)

        for c in itertools.islice(chunks, window):
            submit(c)
        for f in ac:
            c, tries = work.pop(f.key)
            try:
                res = f.result()
            except KilledWorker:
                if tries >= DASK_RETRIES:
                    raise ClusterError(f"the Dask workers running a task kept dying ({tries + 1} "
                                       "attempts); rerun to resume from the checkpoint") from None
                f.release()
                submit(c, tries + 1)
                continue
            except MixwetError:
                raise
            except Exception as e:
                if _scheduler_lost(client, e):
                    raise ClusterError(f"lost the Dask scheduler at {address} ({_why(e)}); points "
                                       "solved before are in the checkpoint") from None
                raise
            f.release()
            for nxt in itertools.islice(chunks, 1):
                submit(nxt)
            yield from res
            bar.update(len(c))
    finally:
        if own:
            try:
                client.close(timeout=2)
            except Exception:  # closing a client whose scheduler is gone may itself fail
                pass


def _scheduler_lost(client, e) -> bool:
    """Is the error ``e`` of a task due to the scheduler connection (not to the task itself)?"""
    name = type(e).__name__
    if name in ("CancelledError", "FutureCancelledError", "CommClosedError", "StreamClosedError"):
        return True
    if isinstance(e, (OSError, TimeoutError)):
        return True
    return getattr(client, "status", "running") not in ("running", "connecting")


def _why(e) -> str:
    s = str(e).splitlines()[0] if str(e) else ""
    if "connection-lost" in s or type(e).__name__ in ("CancelledError", "FutureCancelledError"):
        return "connection lost"
    return f"{type(e).__name__}: {s}" if s else type(e).__name__


def _run_chunk(fn, chunk):
    return [(i, fn(item)) for i, item in chunk]


class _NoBar:
    def update(self, n=1):
        pass

    def close(self):
        pass


def _bar(total, progress, desc, initial=0):
    if not progress:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit="pt", file=sys.stderr, leave=False)


# --- the drop sweep ------------------------------------------------------------------------

def sweep_points(system: str, x, T, volume=9e-9, substrate="polycarbonate") -> list[dict]:
    """The grid of a sweep: every combination of compositions, temperatures, volumes and
    substrates, compositions varying fastest.

    Parameters
    ----------
    system : str
        Mixture name, recorded in every point.
    x : float or array
        Fractions of the first-named component [-].
    T : float or array
        Temperatures [K].
    volume : float or array
        Drop volumes [m^3].
    substrate : str, substrate object or list of them
        Substrates.

    Returns
    -------
    list of dict
        One dict per point: ``system, substrate, volume, T, x``.
    """
    return list(_grid(*_axes(x, T, volume, substrate), system))


def _axes(x, T, volume, substrate):
    xs = finite_array("x", x).ravel()
    Ts = finite_array("T", T).ravel()
    Vs = finite_array("volume", volume).ravel()
    subs = [substrate] if isinstance(substrate, str) or not isinstance(substrate, Iterable) \
        else list(substrate)
    if not subs:
        raise InputError("substrate", substrate, "a substrate name or a non-empty list of them")
    return xs, Ts, Vs, subs


def _grid(xs, Ts, Vs, subs, system) -> Iterator[dict]:
    """The points, lazily, in grid order."""
    for s, v, t, xi in itertools.product(subs, Vs, Ts, xs):
        yield dict(system=system, substrate=s, volume=float(v), T=float(t), x=float(xi))


def sweep(system: str, x, T, volume=9e-9, substrate="polycarbonate", *, basis: str = "mole",
          model: str = "ideal", eos: str = "neumann", method: str = "auto", tol: float = 1e-6,
          scheduler: Any = "local", workers: int | None = None, progress: bool = False,
          checkpoint=None, fresh: bool = False):
    """Solve equilibrium drops over compositions x temperatures x volumes x substrates.

    Parameters
    ----------
    system : str
        Mixture, e.g. ``"methanol-ethanol"`` (``x`` is the first-named component).
    x : float or array
        Fractions of the first-named component in ``basis`` [-], 0..1.
    T : float or array
        Temperatures [K].
    volume : float or array
        Drop volumes [m^3]; default 9e-9 (9 uL, the seed's).
    substrate : str, substrate object or list of them
        Catalogue names (e.g. ``"polycarbonate"``) or substrate objects.
    basis : {"mole", "mass", "volume"}
        Basis of ``x``; recorded in every row.
    model, eos : str
        Mixture surface-tension model and gamma_sl equation of state (property layer).
    method, tol
        Passed to :func:`mixwet.solve`.
    scheduler, workers, progress
        See :func:`parallel_map`; ``"local"`` (default) runs in parallel on this machine, a
        Dask address or Client on that cluster.
    checkpoint : str or path, optional
        A checkpoint store (SQLite file, see :mod:`mixwet.analysis.checkpoint`): every
        solved point is stored as it completes; a rerun with the same arguments solves only
        the points missing and returns the same table as an uninterrupted run (bit for bit;
        ``solve_seconds`` is the time of the run that solved the point). A store of a run
        with other arguments is replaced, with a :class:`~mixwet.errors.MixwetWarning`.
        Default: a temporary store, removed at the end.
    fresh : bool
        Ignore the points in ``checkpoint`` and solve everything again.

    Returns
    -------
    pandas.DataFrame
        One row per grid point: ``system, substrate, basis, x1, T_K, volume_m3, model, eos``,
        the solver's record (``base_diameter_m``, ``energy_J``, ``tier``, ``converged``, ...;
        its computed volume as ``solution_volume_m3``)
        and ``failure`` (empty, or why the point did not converge). An unconverged point is
        a row with ``converged=False`` and its reason, never a silent number.
        ``attrs["checkpoint"]`` says what was found in the store.

    Raises
    ------
    ClusterError
        The Dask scheduler went away (what was solved is kept in ``checkpoint``).
    """
    with sweep_store(system, x, T, volume, substrate, basis=basis, model=model, eos=eos,
                     method=method, tol=tol, scheduler=scheduler, workers=workers,
                     progress=progress, checkpoint=checkpoint, fresh=fresh) as ck:
        df = ck.table()
        df.attrs["unconverged"] = ck.count(ok=False)
        df.attrs["checkpoint"] = ck.message
        df.attrs["resumed_points"] = ck.resumed
    return df


def sweep_store(system: str, x, T, volume=9e-9, substrate="polycarbonate", *, basis: str = "mole",
                model: str = "ideal", eos: str = "neumann", method: str = "auto", tol: float = 1e-6,
                scheduler: Any = "local", workers: int | None = None, progress: bool = False,
                checkpoint=None, fresh: bool = False):
    """Solve a sweep into its checkpoint store and return the store, open, for reading the
    table in pieces (``frames()``) without holding it whole.

    Parameters
    ----------
    system, x, T, volume, substrate
        The grid, as in :func:`sweep`.
    basis, model, eos, method, tol
        The property models and solver options, as in :func:`sweep`.
    scheduler, workers, progress
        Where and how the points are solved, as in :func:`parallel_map`.
    checkpoint, fresh
        The store and whether to ignore its points, as in :func:`sweep`.

    Returns
    -------
    Checkpoint
        The store (:class:`~mixwet.analysis.checkpoint.Checkpoint`, a context manager that
        closes it) holding every point; ``store.resumed`` is the number of points found
        already solved.
    """
    from ..wetting.solve import METHODS
    from .checkpoint import Checkpoint

    method = choice("method", method, METHODS)
    tol = float(in_range("tol", tol, 0, 1, lo_open=True, hi_open=True))
    xs, Ts, Vs, subs = _axes(x, T, volume, substrate)
    _kind(scheduler)  # a bad scheduler is an input error before the store is touched
    opts = dict(basis=basis, model=model, eos=eos, method=method, tol=tol)
    spec = dict(system=system, x=xs, T=Ts, volume=Vs, substrate=subs, **opts)
    n = len(xs) * len(Ts) * len(Vs) * len(subs)
    _check_inputs(system, xs, Ts, Vs, subs, opts)
    ck = Checkpoint.open(checkpoint, "sweep", spec, fresh=fresh)
    try:
        done = ck.done() if ck.status == "resumed" else set()
        ck.resumed = len(done)
        keyed = ((i, p, _point_key(p, opts)) for i, p in enumerate(_grid(xs, Ts, Vs, subs, system)))
        todo = ((i, (p, opts, k)) for i, p, k in keyed if k not in done)
        for i, (key, row) in iter_map(_solve_keyed, todo, n - len(done), scheduler=scheduler,
                                      workers=workers, progress=progress,
                                      desc=f"{system} sweep", done=len(done)):
            ck.put(i, key, row, ok=bool(row["converged"]))
        del done
        if ck.count() != n:  # the store holds exactly this run's points, or it is not used
            raise MixwetError(f"checkpoint {ck.path}: {ck.count()} points stored for a grid of {n}; "
                              "rerun with fresh=True (--fresh)")
    except BaseException:
        ck.close()
        raise
    return ck


def _check_inputs(system, xs, Ts, Vs, subs, o) -> None:
    """Build the scene of one point per substrate (at the first x, T, volume), so that an
    unknown system, substrate, basis or model is an InputError before the store is created."""
    from ..scenes import scene_from_mixture

    for sub in subs:
        scene_from_mixture(system, float(xs[0]), float(Ts[0]), sub, float(Vs[0]), basis=o["basis"],
                           model=o["model"], eos=o["eos"])


def _point_key(p: dict, opts: dict) -> str:
    from .. import __version__
    from .checkpoint import digest

    return digest({"mixwet": __version__, "point": p, "opts": opts})


def _solve_keyed(task):
    p, o, key = task
    return key, _solve_point((p, o))


def _solve_point(task) -> dict:
    """Solve one sweep point; convergence failures become a row that says why."""
    p, o = task
    from ..scenes import scene_from_mixture
    from ..wetting.solve import solve

    sub = p["substrate"]
    row = dict(system=p["system"], substrate=sub if isinstance(sub, str) else
               getattr(sub, "name", type(sub).__name__), basis=o["basis"], x1=p["x"], T_K=p["T"],
               volume_m3=p["volume"], model=o["model"], eos=o["eos"])
    scene = scene_from_mixture(p["system"], p["x"], p["T"], sub, p["volume"], basis=o["basis"],
                               model=o["model"], eos=o["eos"])
    row.update(surface_tension_N_per_m=float(scene.surface_tension),
               young_contact_angle_deg=float(scene.contact_angle),
               density_kg_per_m3=float(scene.density), bond_number=float(scene.bond_number))
    try:
        res = solve(scene, method=o["method"], tol=o["tol"])
    except ConvergenceError as e:
        row.update(converged=False, failure=f"not converged: {e}", tier=o["method"])
        return row
    except MixwetError as e:  # a scene this tier cannot treat (options were checked up front)
        row.update(converged=False, failure=f"not solved: {e}", tier=o["method"])
        return row
    rec = res.to_dict()
    rec["solution_volume_m3"] = rec.pop("volume_m3")  # keep the requested volume as volume_m3
    row.update(rec)
    row["failure"] = "" if res.converged else (res.reason or "not converged")
    return row
